# The sorting cell of the original course task. Cell frame: x forward, y left, z up; metres; table top z = 0;
# the origin is where the wx250s stands (each robot's robot.yaml places its base in this frame).
version: 1
robot: wx250s                      # the default robot: data/robots/<robot>/ (--robot chooses another)
table:                             # wide enough for the bins beside the pile container (containers: below)
  x: [-0.15, 0.45]
  y: [-0.45, 0.45]
  thickness: 0.02
  rgba: [0.78, 0.77, 0.74, 1.0]
recognition_area:                  # 18 x 30 cm
  x: [0.13, 0.31]
  y: [-0.15, 0.15]
colors:                            # cube and pad colours (linear RGBA as rendered); add one here to add a colour
  red:   {rgba: [0.80, 0.10, 0.10, 1.0]}
  green: {rgba: [0.10, 0.62, 0.18, 1.0]}
  blue:  {rgba: [0.10, 0.22, 0.80, 1.0]}
  yellow: {rgba: [0.85, 0.72, 0.08, 1.0]}   # no pad: the colour wsort teach never teaches (issue 15's unknown colour)
pads:                              # placement areas, 10 cm along x, 9 cm along y
  blue:  {center: [0.12, 0.245], size: [0.10, 0.09]}
  red:   {center: [0.12, -0.245], size: [0.10, 0.09]}
  green: {center: [0.40, 0.0], size: [0.10, 0.09]}
pad_thickness: 0.001
pad_color_scale: 0.55              # pads are drawn darker than the cubes of their colour
cube:
  edge: 0.02
  mass: 0.010                      # kg; a sponge cube, weighted so the simulation stays stable
  lateral_friction: 1.2
  rolling_friction: 0.0001
  spinning_friction: 0.001
objects:                           # object kinds besides the cube above (a scenario names them with kind:)
  ball:                            # the published sorting work's 60 mm plastic ball (a hollow pit ball)
    shape: ball
    diameter: 0.06
    mass: 0.02                     # kg
    lateral_friction: 0.8
    rolling_friction: 0.02         # soft plastic: a ball comes to rest in a few cm, and a pile holds
    spinning_friction: 0.005
  can:                             # an upright cylinder (a bottle cap-like can)
    shape: cylinder
    diameter: 0.03
    height: 0.03
    mass: 0.012
    lateral_friction: 1.0
containers:                        # boxes with walls that a scenario stands on the table (inner size along x, y)
  pile: {center: [0.22, 0.0], size: [0.23, 0.38], wall_height: 0.04}        # the published 380 x 230 mm container
  bin_a: {center: [0.125, 0.3725], size: [0.19, 0.125], wall_height: 0.06}  # the published 190 x 125 mm targets,
  bin_b: {center: [0.14, -0.3725], size: [0.19, 0.125], wall_height: 0.06}   # as deep as a ball (a ball dropped on
  bin_c: {center: [-0.05, -0.3725], size: [0.19, 0.125], wall_height: 0.06}  # another does not roll over a wall)
points:                            # named points of the course task (x, y)
  A: [0.17, 0.10]
  B: [0.27, 0.10]
  C: [0.17, -0.10]
  D: [0.27, -0.10]
  E: [0.22, 0.00]
scene_camera:                      # fixed, eye-to-hand: watches the whole table (wsort teach, calibrate --camera scene)
  eye: [0.62, 0.0, 0.88]           # m, optical centre in the cell frame: above the front edge, facing the robot
  target: [0.13, 0.0, 0.0]         # m, the point on the table it looks at
  up: [-1.0, 0.0, 0.0]             # the far side (towards the robot) is up in the image
  width: 960                       # px
  height: 720                      # px
  hfov_deg: 52.0                   # deg, horizontal field of view
  near: 0.05                       # m
  far: 3.0                         # m
simulation:
  rate_hz: 240
  # Constraint-solver iterations per step (the residual threshold is ~0, so all of them run). The arm
  # alone converges in a few; the closed contact loop finger-cube-finger does not: with 150 the wrist lagged
  # a step at lift-off and caught up (measured |qdd| up to 10x the limit over 100 random runs). 500 while
  # gripping, with the gripper's gentle 1 N squeeze (its robot.yaml), keeps it within a few percent. See wsort/sim/world.py.
  solver_iterations: 40
  solver_iterations_gripping: 500
