"""Named tolerances and defaults of motion planning, in one place.

Units are in each comment: [rad] for joint quantities, [m] for Cartesian ones, [s] for times.
"""

from __future__ import annotations

import math

# ------------------------------------------------------------------ timing (TOPP-RA)
WAYPOINT_MERGE_TOL = 1e-6  # [rad] consecutive waypoints closer than this (max-norm) are one waypoint
MIN_PATH_LENGTH = 1e-7  # [rad] a path shorter than this is a hold, not a motion
COLLINEAR_TOL = 1e-9  # corners whose unit directions differ by less than this (norm) need no blend
GRID_POINTS = 50  # TOPP-RA gridpoints spread over a path in proportion to length (blend pieces get more)
GRID_POINTS_PER_BLEND = 10  # minimum gridpoints inside one corner blend
GRID_POINTS_PER_LINE = 4  # minimum gridpoints on one straight piece
GENTLE_TURN = 0.1  # |u_out - u_in| below which a blend gets only the straight piece's minimum of gridpoints
LIMIT_REL_TOL = 1e-3  # relative tolerance of the after-sampling check: |qd| <= v (1 + tol), |qdd| <= a (1 + tol)
LIMIT_ABS_TOL = 1e-6  # [rad/s] or [rad/s^2] absolute slack of the same check (numeric noise near zero)
LIMIT_RETRY_SCALES = (1.0, 0.97, 0.92, 0.85)  # attempts; after the first exact correction, further back-offs
TOPPRA_ACCEL_HEADROOM = 0.995  # acceleration limits handed to TOPP-RA first: between its gridpoints the sampled
# trajectory exceeds them by up to ~0.6 %, and a retry costs a whole parametrization
DESIGN_TIMING_SLACK = 0.02  # a shaped path is timed by its design instead when TOPP-RA's timing is longer than the
# (stretched) design's by more than this fraction (its limit retry scaled the limits down at a sharp bend)
DESIGN_TIMING_STRETCH = 1.0 / math.sqrt(TOPPRA_ACCEL_HEADROOM)  # a design used as the timing is stretched by this:
# its accelerations keep TOPP-RA's headroom below the limits (the design itself is at them)
LIMIT_RETRY_ROOM = 2e-4  # relative room left below a limit when re-timing a path that exceeded it
REST_TANGENT_TOL = 1e-9  # [rad per unit s] a path whose tangent is below this at an end starts/ends at rest itself
KNOT_MERGE_S = 0.002  # [s] profile phase boundaries closer than this share one TOPP-RA gridpoint
DEFAULT_BLEND = 0.5  # default corner blend: this fraction of each adjacent segment

# ------------------------------------------------------------------ kinematics / paths
VERTICAL_TOL = 1e-3  # [m] lateral deviation allowed from the vertical line on the straight approach/lift parts
VERTICAL_CHECK_POINTS = 6  # FK samples per straight vertical segment when checking that it is straight
VERTICAL_PIECES = 2  # IK waypoints per straight vertical part (a joint-space line bows off the vertical)
VERTICAL_BLEND = 0.25  # blend of the nearly collinear corners inside a vertical part
ABOVE_CACHE_SIZE = 4096  # remembered IK solutions of points straight above a stop
IK_FAST_SEEDS = 2  # nearest-neighbour seeds tried before the robot's full seed set
IK_BRANCH_ITERATIONS = 20  # IK iterations from a branch seed turned toward a goal (converging ones take ~5)
BRANCH_DISTINCT = 1e-3  # [rad] two IK solutions farther apart than this (max-norm, yaw joint left out) are two branches
GOAL_POSITION_TOL = 1e-5  # [m] a grasp / place goal's tool frame is this close to its target (checked by FK)
GOAL_DOWN_TOL = 1e-6  # a goal's approach axis has a vertical component below -1 + this (~1.4 mrad of tilt at most)

# ------------------------------------------------------------------ collision checking
CHECK_RESOLUTION = 0.001  # [m] least step of the path check: its resolution where clearances are smaller
CUBE_INFLATION = 0.010  # [m] margin by which other cubes are inflated
PLACED_CUBE_MARGIN = 0.005  # [m] margin of cubes the arm released on a pad: known from the release, but they settle
# a little as they drop (with 3 mm a finger touched a neighbour, released 1 cm away at another yaw, in 1 of 100 runs)
TABLE_MARGIN = 0.0005  # [m] margin of the table and the pads
TARGET_SHRINK = 0.001  # [m] the cube being picked is shrunk by this per side (the open fingers straddle it)
RELEASED_MARGIN = 0.004  # [m] sideways margin of a cube just released between the open fingers (1 cm each side on
# the wx250s, 6 mm on the Panda). 3 mm until 2026-12-20: a released cube settles about 1.3 mm off where it was let go,
# and a Panda pick passed 0.3 mm outside the 3 mm box (1.2 mm from the cube's model): its finger pushed the cube off
# the pad (1 of 60 random runs)
CARRIED_SHRINK = 0.001  # [m] the carried cube is shrunk by this per side (it rests on the table when gripped)

# ------------------------------------------------------------------ pick and place
RELEASE_CLEARANCE = 0.002  # [m] cube bottom above the pad top at the release
LIFT_STRAIGHT = 0.003  # [m] straight vertical lift of a gripped cube: it leaves the table before moving sideways
RELEASE_STRAIGHT = 0.003  # [m] straight vertical descent of a carried cube onto a pad
RETREAT_STRAIGHT = 0.004  # [m] straight vertical retreat of open fingers from a released cube (the fingers stand 1 cm
# off its faces and the check keeps 3 mm to it; 8 mm until 2026-12-19: 4 mm is 1 % faster over 116 runs of four robots,
# with no contact and no acceleration over 1.05x in any joint log; shortening the 12 mm descent onto a cube instead
# made a finger touch it in 8 of 53 runs)
STRAIGHT_HEIGHTS = (0.005, 0.008, 0.012, 0.016, 0.02, 0.03, 0.05)  # [m] longer straight vertical parts tried in turn on a collision
STRAIGHT_SLANT = 0.25  # [m per m] the lean of the leaning variant of the straight parts of open fingers (a pick's
# retreat from a released cube): toward where the arm goes, a cone from the stop, so the waist turns while the tool
# is still near the table. The shaped search's winner is shaped again leaning, and the leaning design is kept when it
# is faster and free. The descent onto a cube to grasp leans only along the fingers' faces (APPROACH_SLANT): leaning
# this way toward the start, the Panda's fingers (6 mm off the faces) touched the cube in 1 of 63 runs, and a 6 mm
# vertical descent instead of 12 mm made the wx250s's touch it in 8 of 53, though the collision check passed both
CARRY_STRAIGHT_SLANT = 2.0  # [m per m] the same for a place's lift and descent (a gripped cube; its check keeps the
# carried cube off the table and the pad's cubes): 0.25 until 2026-12-20, as for open fingers; at 2.0 the make-bench
# set's tasks took 1.2-3.7 % less time (ABC 3.7 %, random 1.2 %), no contact, no joint-log acceleration over 1.002x
APPROACH_SLANT = 1.0  # [m per m] the same for the descent of open fingers onto a cube to grasp, along the
# fingers' faces only (square to the closing axis): they slide past the cube's faces, never toward them. Over 120
# picks from a release (A-E, every pad): 0.5 / 1.0 / 2.0 / 4.0 took 0.8 / 1.5 / 1.1 / 0.2 % less time (2026-12-20)
VIA_AT = 0.5  # where in a shaped transfer (fraction of its time) the tool is raised to the transfer height
VIA_SHIFT = 0.1  # step by which a contact near an end moves the via toward that end
VIA_RANGE = (0.2, 0.8)  # fractions the via may move to
HINT_OFFSETS = (0.0, -0.01, 0.01, -0.02, 0.02)  # fractions of a changed route's path probed first, around where
# the route it changes collided
ROUTE_END_SHARE = 0.3  # a contact in this first / last share of a shaped path lengthens that end's straight part
ROUTE_CHANGES = 8  # route changes per candidate before it is dropped
SHAPED_CHECKS = 40  # collision checks of shaped paths per move before the search gives up (then blended routes, RRT)
SHAPED_SHAPES = 200  # shaped (candidate, route) pairs per move, likewise
SHAPING_JERK = 300.0  # [rad/s^3] jerk limit of the shaping profiles while carrying (smooth accelerations for the
# gripped cube, for ~1 % of a place's time; moves without a cube keep steps of acceleration)
CARRY_WRIST_ACCEL_SCALE = 0.9  # the wrist joints' acceleration limit while carrying, as planned (the wrist joints are
# derived from the kinematics: wsort.robots.derived; for the wx250s forearm roll, wrist angle, wrist rotation). PyBullet's finger-cube contact
# adds single-step noise to these joints' measured acceleration; planned at the limit, 5-7 of 100 random runs went
# over +5 % in the joint log (worst +20 %, at jerk limits 150-300 rad/s^3 or none); with 10 % room, none of them
CLEAR_HEIGHT = 0.05  # [m] least tool height at the middle of a shaped transfer's first route, open fingers (a pick)
CARRY_CLEAR_HEIGHT = 0.03  # [m] the same while carrying a cube (a place): an inflated cube's top (2 + 1 cm); a route
# whose middle meets a cube is raised (TRANSFER_HEIGHTS). At 0.05, as for picks, places over the open table climbed
# needlessly (2026-12-20: 0.9 % longer random tasks, 2.7 % BCD). Picks stay at 0.05: at 0.03 the Panda's open
# fingers, low over a pad, knocked the cube just released off it in 3 of 20 random runs (its held cube also touched
# a neighbour in a fourth, a place then at 0.03 too; at 0.03 for places only, 63 of 63 sorted, no contact)
APPROACH_STRAIGHT_MIN = 0.012  # [m] straight descent onto a cube (above it the collision check guards the 10 mm finger clearance)
BLEND_HEIGHT = 0.02  # [m] extra vertical travel above the straight part in which the corner blend may turn
TRANSFER_HEIGHTS = (0.08, 0.12, 0.17, 0.24)  # [m] tool heights of the up-over-down detours, tried in turn
NEAR_TABLE_Z = 0.06  # [m] a start whose tool is lower than this and pointing down retreats vertically first
RETREAT_HEIGHT = 0.03  # [m] vertical retreat from such a start
CANDIDATES_TIMED = 2  # grasp/place candidates (ranked by lower bound) that are fully planned and timed
PAD_SLOT_MARGIN = 0.004  # [m] a pad's 3 x 3 grid of places: its centre and, per axis, the places where a cube's
# footprint stays this far inside the pad's edges (the task's best bound releases at the edges: 3 cm from the centre
# of the 10 x 9 cm pads instead of 3.6 / 3.1 cm made the chosen stops' bound 2.3 % over the best in ABC and BCD)
PLACE_WRIST_TURNS = (0.0, math.pi / 8, -math.pi / 8, math.pi / 4, -math.pi / 4, math.pi / 2, -math.pi / 2, math.pi)
# [rad] wrist turns tried at a release: the yaw on a pad is free, and beside placed cubes the open fingers may
# fit only turned (the cube's 90 deg symmetry makes the last three the same fingers for the joint limits)
DENSE_SLOT_STEP = 0.0125  # [m] pitch of the denser grid of pad places tried when every place of the 3 x 3 grid is taken
# or blocked (a pad of 10 x 9 cm held 5 cubes on that grid; 7 of one colour in a 10-cube scene then crashed the run)
DENSE_SLOT_INSET = 0.002  # [m] the denser grid keeps a cube's footprint this far inside the pad's edges
PAD_SLOTS_RANKED = 12  # pad slots (nearest by waist turn; the 3 x 3 grid's nine) whose goals are ranked by lower bound
PAD_SLOTS_SOLVED = 4  # free pad slots (the best ranked) whose goals are planned
RRT_MAX_ITERATIONS = 1500
RRT_STEP = 0.15  # [rad] RRT-Connect extension step (max-norm)
RRT_SEED = 0
