"""The closed sorting loop: an explicit state machine over a :class:`~wsort.cell.interface.CellInterface`.

    CAPTURE -> DETECT -> CHOOSE -> PICK -> VERIFY_GRASP -> PLACE -> VERIFY_PLACE -> (PICK | CAPTURE) ... DONE
                                    PICK -> PUSH -> CAPTURE  (every cube left blocked: :mod:`wsort.sort.singulate`)

The controller decides from what the camera sees (detections mapped to the table by the calibration)
and from the arm's and gripper's own readings. It never reads the simulator's ground truth; scoring
(:mod:`wsort.sim.scoring`) does that afterwards.
"""

from __future__ import annotations

import dataclasses
import functools
import logging
import math
import time
from collections.abc import Callable, Sequence

import numpy as np

from wsort.calibration import Calibration
from wsort.cell.interface import CellInterface, CellStopped
from wsort.cell.watchdog import with_timeout
from wsort.config import Box2D, Cell
from wsort.config.objects import Container
from wsort.errors import PlanningError, UnreachableError
from wsort.motion import constants as K
from wsort.motion.best_bound import BoundSolver
from wsort.motion.collision import Obstacle, cube_obstacle
from wsort.motion.planner import MotionPlanner, Move
from wsort.motion.viewing import ViewPose, describe_view
from wsort.sort.objects import ObjectPlanning, camera_pose_of, top_first
from wsort.sort.ordering import best_order
from wsort.sort.outcome import (
    DEFAULT_COMMAND_TIMEOUT_S,
    DEFAULT_MAX_PUSHES,
    REPLAN_MARGINS,
    SAME_CUBE_TOL,
    Event,
    PickRecord,
    PushRecord,
    SortOptions,
    SortOutcome,
    State,
    fmt_xy,
    same_object,
    xy_of,
)
from wsort.sort.placing import Placing, shape_of
from wsort.sort.push_steps import PushSteps
from wsort.sort.singulate import PushChoice, Singulator
from wsort.sort.tool_stops import tool_stop
from wsort.sort.viewpoints import Viewpoints
from wsort.vision import Detection, VisionConfig, detect
from wsort.vision.sizes import measure

log = logging.getLogger(__name__)

CAREFUL_ACCEL_SCALE = 0.5  # share of the acceleration limits planned after a held object was lost on the way


class SortController(PushSteps):
    """Runs the loop on a cell.

    Args:
        cell: The cell description (geometry, limits, pads).
        iface: The cell to drive.
        vision: HSV thresholds.
        calibration: Pixel -> table map valid at the capture pose.
        options: Loop options.
        on_state: Called with every event (for a progress display).
        placing: Where each object goes (default: the pad of its colour) and what to do with one that has no
            place (:mod:`wsort.sort.placing`).
    """

    def __init__(self, cell: Cell, iface: CellInterface, vision: VisionConfig, calibration: Calibration,
                 options: SortOptions | None = None, on_state: Callable[[Event], None] | None = None,
                 placing: Placing | None = None, containers: Sequence[Container] = (),
                 pick_area: Box2D | None = None) -> None:
        self.cell = cell
        self.options = options or SortOptions()
        self.iface = with_timeout(iface, self.options.command_timeout_s)
        self.vision = vision
        self.calibration = calibration
        self.placing = placing if placing is not None else Placing.of(cell)
        self.planner = MotionPlanner(cell, self.options.planner, self.placing.places)
        self._bounds = BoundSolver(self.planner)
        self.objects = ObjectPlanning(cell, self.options.planner, self.placing, containers)
        self.pick_area = pick_area if pick_area is not None else cell.recognition_area
        self.pose = camera_pose_of(calibration, cell)
        self.on_state = on_state
        self.q_capture = np.array(calibration.capture_q) if calibration.capture_q else None
        self.outcome = SortOutcome()
        self._attempts: dict[tuple[str, int, int], int] = {}
        self._skip: list[tuple[str, np.ndarray]] = []
        # a cube lost on the way lands elsewhere: its attempts go with its colour to the next pick of that colour,
        # and one lost max_attempts times is given up at its next sighting
        self._lost_attempts: dict[str, int] = {}
        self._lost_give_up: set[str] = set()
        # cubes whose pick found no path since the last pick: put behind the others; given up only when every cube
        # left is blocked too (nothing left to pick could change their way)
        self._deferred: set[tuple[str, int, int]] = set()
        self._still_there: list[Detection] = []  # cubes given up in this view: still on the table, still obstacles
        self._picked: list[Detection] = []  # cubes taken off the table (they leave the view, as expected)
        self._released: list[tuple[str, float, float, float]] = []  # cubes put on pads: (name, x, y, yaw)
        self._last_release: tuple[float, float, float] | None = None
        self._viewpoints = Viewpoints(self.planner, calibration, vision, self.options.watch_xy)
        self._view: ViewPose | None = None  # where the last image was taken (None: the capture pose)
        self._placed_since_capture = False  # a release since the last image: only the watched point can have changed
        self._singulator = Singulator(cell, lambda: self.planner, self._obstacles)

    # ------------------------------------------------------------------ helpers
    def _event(self, state: State, message: str) -> None:
        ev = Event(self.iface.time, state.value, message)
        self.outcome.events.append(ev)
        log.info("[t=%6.2f s] %-12s %s", ev.t, ev.state, message)
        if self.on_state:
            self.on_state(ev)

    def _key(self, d: Detection) -> tuple[str, int, int]:
        assert d.table_xy is not None
        return (d.color, round(d.table_xy[0] / SAME_CUBE_TOL), round(d.table_xy[1] / SAME_CUBE_TOL))

    def _skipped(self, d: Detection) -> bool:
        assert d.table_xy is not None
        near = min(2 * SAME_CUBE_TOL, 0.9 * self.cell.cube.edge)  # two cubes are an edge apart at least (touching)
        return any(c == d.color and np.linalg.norm(xy - d.table_xy) < near for c, xy in self._skip)

    def _give_up(self, state: State, d: Detection, reason: str) -> None:
        """Skip a cube for the rest of the run and report it (once per cube)."""
        if self._skipped(d):
            return
        self._event(state, f"{d.color} {d.shape} at {fmt_xy(d.table_xy)}: {reason}; skipped")
        self.outcome.skipped.append(f"{d.color} at {fmt_xy(d.table_xy)}: {reason}")
        self.outcome.skips.append((d.color, xy_of(d), reason, (d.u, d.v)))
        self._skip.append((d.color, np.asarray(d.table_xy)))

    def _unknown(self, state: State, d: Detection) -> None:
        """An object no rule covers: skipped and reported, or (``--on-unknown stop``) the run ends, reported."""
        if self._skipped(d) or self.outcome.stopped is not None:
            return
        shape = shape_of(d)
        reason = self.placing.unknown_reason(d.color, shape)
        if not self.placing.from_pads:
            self.outcome.unknown.append(f"{d.color} {shape} at {fmt_xy(d.table_xy)}")
        if self.placing.on_unknown == "stop":
            self._event(state, f"{d.color} {shape} at {fmt_xy(d.table_xy)}: {reason}; stopping (--on-unknown stop)")
            self.outcome.stopped = f"an unknown object: {d.color} {shape} at {fmt_xy(d.table_xy)}"
            return
        self._give_up(state, d, reason)

    def _obstacles(self, others: Sequence[Detection], margin: float | None = None,
                   released: tuple[float, float, float] | None = None) -> list[Obstacle]:
        """Table, pads, the other cubes seen (inflated by ``margin`` [m], default the planner's) and the cubes
        this run already released on pads, but for ``released``, the one still at the tool (the planner models
        it as the move's released cube)."""
        edge = self.cell.cube.edge
        m = self.planner.options.inflation if margin is None else margin
        others = [*others, *(d for d in self._still_there if not any(d is e for e in others))]
        others = [d for d in others if not any(d is e for e in self._picked)]  # (taken off the table)
        cubes = self.objects.object_obstacles(others, m) + self.objects.wall_obstacles()
        last = released if released is not None else self._last_release
        placed = [cube_obstacle(n, x, y, yaw, edge, K.PLACED_CUBE_MARGIN, z_bottom=self.cell.pad_thickness)
                  for n, x, y, yaw in self._released if last is None or (x, y, yaw) != last]  # not the one at the tool
        return self.planner.obstacles((), extra=cubes + placed)

    def _run_move(self, move: Move) -> None:
        if self.outcome.first_motion_t is None:
            self.outcome.first_motion_t = self.iface.time
            self.outcome.stops.append(np.asarray(move.trajectory.start))
        self.outcome.moves.append(move)
        self.outcome.planning_s.append(move.planning_time_s)
        self.iface.execute(move.trajectory)

    def _gripper_stop(self, close: bool, state: State) -> None:
        """Close or open the tool, its opening checked (:func:`~wsort.sort.tool_stops.tool_stop`)."""
        tool_stop(self.iface, self.cell.tool, self.outcome, close, lambda message: self._event(state, message))

    def _by_height(self, dets: Sequence[Detection]) -> bool:
        """Pick the top first (a pile, other shapes, a rule's places) rather than in the best bound's order
        (cubes on the table to the cell's pads)."""
        return not self.placing.from_pads or any(
            d.shape != "cube" or self.objects.top_of(d) > self.objects.kind_of(d).height * 1.5 for d in dets)

    def _take_release(self) -> tuple[float, float, float] | None:
        """The cube just released between the open fingers (if the arm is still there), once."""
        r, self._last_release = self._last_release, None
        return r

    def _plan_pick(self, q: np.ndarray, target: Detection, others: Sequence[Detection]) -> Move:
        """A pick from where the arm is; straight from a pad, the arm first retreats off the released cube."""
        x, y = xy_of(target)
        released = self._take_release()
        planner = self.objects.pick_planner(target)
        return self._with_margins(State.PICK, others, lambda obs: planner.plan_pick(
            q, x, y, math.radians(target.yaw_deg), obs, released=released), released)

    def _with_margins(self, state: State, others: Sequence[Detection],
                      plan: Callable[[list[Obstacle]], Move], released: tuple[float, float, float] | None = None
                      ) -> Move:
        """``plan(obstacles)`` with the neighbours inflated by the planner's margin, then by the smaller
        :data:`REPLAN_MARGINS` when no path clears them (two cubes close together leave the open fingers
        less room than 1 cm on every side)."""
        margins = [None, *REPLAN_MARGINS]
        for i, m in enumerate(margins):
            try:
                return plan(self._obstacles(others, m, released))
            except PlanningError as exc:
                if i == len(margins) - 1:
                    raise
                self._event(state, f"no path with neighbours inflated by {self._margin_mm(m)} mm; re-planning "
                            f"with {self._margin_mm(margins[i + 1])} mm ({str(exc)[:80]}...)")
        raise AssertionError("unreachable")

    def _carry_carefully(self) -> None:
        """After a held object was lost on the way (the tool's own sensor says so), plan the rest of the run at
        :data:`CAREFUL_ACCEL_SCALE` of the acceleration limits: a grip that a move's load defeated once (a
        suction seal, a slippery cube) is not asked as much again. The bounds keep the full limits."""
        o = self.planner.options
        if o.acceleration_scale <= CAREFUL_ACCEL_SCALE + 1e-12:
            return
        self.planner = MotionPlanner(self.cell, dataclasses.replace(o, acceleration_scale=o.acceleration_scale
                                                                    * CAREFUL_ACCEL_SCALE), self.placing.places)
        self.objects = self.objects.with_options(self.planner.options)
        self._event(State.VERIFY_PLACE, f"planning at {CAREFUL_ACCEL_SCALE:.0%} of the acceleration limits from now "
                    "on (a held object was lost)")

    def _margin_mm(self, m: float | None) -> str:
        return f"{1000 * (self.planner.options.inflation if m is None else m):.0f}"

    # ------------------------------------------------------------------ the loop
    def run(self) -> SortOutcome:
        """Run the loop to the end; a cell that stops or stops answering ends it, reported (not raised)."""
        try:
            return self._run()
        except CellStopped as exc:
            self.outcome.stopped = str(exc)
            self._event(State.DONE, f"the run stopped: {exc}")
            o = self.outcome
            self._event(State.DONE, f"{sum(r.placed for r in o.picks)} cubes placed, {len(o.skipped)} skipped")
            return o

    def _run(self) -> SortOutcome:
        o, opts, iface, area = self.outcome, self.options, self.iface, self.pick_area
        state = State.CAPTURE
        queue: list[Detection] = []
        seen_last: list[Detection] = []
        target: Detection | None = None
        push: PushChoice | None = None
        empty = 0
        frame = None
        for _ in range(opts.max_cycles):
            if state is State.CAPTURE:
                q = iface.arm_q()
                if self.q_capture is None:
                    self.q_capture = self.planner.capture_configuration(q)
                self._view = self._viewpoints.choose(q, self.q_capture, self._placed_since_capture)
                q_view = self.q_capture if self._view is None else self._view.q
                if np.max(np.abs(q - q_view)) > 1e-3:
                    released = self._take_release()
                    move = self._with_margins(state, seen_last, functools.partial(
                        self.planner.plan_to, q, q_view, name="to capture", released=released), released)
                    where = "the capture pose" if self._view is None else describe_view(self._view)
                    self._event(state, f"to {where} ({move.duration_s:.2f} s)")
                    self._run_move(move)
                self._placed_since_capture = False
                if o.first_motion_t is not None:  # the arm stands still for an image: a stop of the bound too
                    o.stops.append(iface.arm_q())
                frame = iface.capture()
                self._event(state, "image taken")
                state = State.DETECT
            elif state is State.DETECT:
                assert frame is not None
                vision, to_table = ((self.vision, self.calibration.pixel_to_table) if self._view is None
                                    else (self._view.vision, self._view.model.pixel_to_table))
                dets = detect(frame.image, vision, to_table=to_table)
                pose = self.pose if self._view is None else camera_pose_of(self._view, self.cell)  # (its model's)
                if pose is not None:
                    dets = measure(dets, pose, self.cell.kinds)
                o.detections.append(dets)
                inside = [d for d in dets if d.table_xy is not None and area.contains(*d.table_xy, margin=-0.01)]
                for d in dets:
                    if d.table_xy is not None and d not in inside:
                        self._give_up(state, d, "outside the recognition area")
                    elif d.table_xy is not None and self.objects.unknown_kind(d) is not None:
                        self._give_up(state, d, str(self.objects.unknown_kind(d)))
                    elif d.table_xy is not None and self.placing.target(d.color, shape_of(d)) is None:
                        self._unknown(state, d)
                for d in seen_last if self._view is None else ():  # a view sees only part of the area
                    if not any(same_object(e, d) for e in dets) and not any(same_object(p, d) for p in self._picked):
                        self._event(state, f"{d.color} cube last seen at {fmt_xy(d.table_xy)} has disappeared")
                        o.losses.append((d.color, xy_of(d), "disappeared between captures"))
                for color in sorted(self._lost_give_up):
                    seen = [d for d in inside if d.color == color and not self._skipped(d)]
                    if seen:
                        self._give_up(state, seen[0], f"lost on the way {opts.max_attempts} times")
                    self._lost_give_up.discard(color)
                if o.stopped is not None:  # an unknown object, --on-unknown stop
                    state = State.DONE
                    continue
                todo = [d for d in inside if not self._skipped(d)]
                self._measure_push(dets)
                given_up = [d for d in dets if d.table_xy is not None and self._skipped(d)]
                self._still_there = given_up if self._view is None else self._still_there + [
                    d for d in given_up if not any(same_object(d, e) for e in self._still_there)]
                seen_last = inside
                self._event(state, f"{len(dets)} cubes seen, {len(todo)} to sort: " +
                            ", ".join(f"{d.color} {fmt_xy(d.table_xy)}" for d in todo))
                if not todo and self._view is not None:  # only the capture pose sees the whole area: look there
                    state = State.CAPTURE
                    continue
                if not todo:
                    empty += 1
                    if empty >= opts.empty_captures:
                        state = State.DONE
                    else:
                        iface.wait(opts.empty_wait_s)
                        state = State.CAPTURE
                    continue
                empty = 0
                state = State.CHOOSE
                queue = todo
            elif state is State.CHOOSE:
                if self._by_height(queue):
                    queue = top_first(queue, self.objects.top_of)
                    self._event(state, "order, top first: " + " -> ".join(
                        f"{d.color} {d.shape} (r {d.size_px:.1f} px, top {1000 * self.objects.top_of(d):.0f} mm)"
                        for d in queue))
                else:
                    queue = best_order(self.planner, self._bounds, self.placing, iface.arm_q(), queue)
                    self._event(state, "order: " + " -> ".join(d.color for d in queue))
                state = State.PICK
            elif state is State.PICK:
                if not queue:
                    state = State.CAPTURE
                    continue
                target = queue.pop(0)
                key = self._key(target)
                self._attempts[key] = max(self._attempts.get(key, 0), self._lost_attempts.pop(target.color, 0)) + 1
                x, y = xy_of(target)
                try:
                    self._singulator.check_room(target, [*queue, *self._still_there])  # touching: no pick lifts it
                    move = self._plan_pick(iface.arm_q(), target, queue)
                except PlanningError as exc:
                    self._deferred.add(key)
                    self._attempts[key] -= 1  # (no pick was made)
                    if any(self._key(d) not in self._deferred for d in queue):  # blocked now: the others first
                        self.outcome.deferrals += 1
                        self.outcome.deferred.append((target.color, (x, y)))
                        queue.append(target)
                        self._event(state, f"{target.color} cube at {fmt_xy(target.table_xy)}: no path now; deferred "
                                    f"until the others are picked ({str(exc)[:80]}...)")
                        continue
                    push = self._plan_push([target, *queue])  # every cube left is blocked: push one apart
                    if push is not None:
                        state = State.PUSH
                        continue
                    self._attempts[key] += 1
                    self._give_up(state, target, str(exc))  # nothing left that could change its way
                    self._still_there.append(target)
                    continue
                except UnreachableError as exc:
                    self._give_up(state, target, str(exc))
                    self._still_there.append(target)
                    continue
                self._deferred.clear()  # a pick changes the neighbourhood of every deferred cube
                place = self.objects.place_for(target.color, target.shape)
                rec = PickRecord(target.color, (x, y), target.yaw_deg, self._attempts[key], False, False, pick_move=move,
                                 shape=target.shape, size_px=target.size_px, height_m=target.height_m,
                                 place=None if place is None else place.name)
                o.picks.append(rec)
                self._event(state, f"{target.color} {target.shape} at {fmt_xy(target.table_xy)}, yaw {target.yaw_deg:.1f} deg "
                            f"(attempt {rec.attempt}, {move.duration_s:.2f} s, bound {move.lower_bound_s:.2f} s)")
                self._run_move(move)
                self._gripper_stop(close=True, state=state)
                state = State.VERIFY_GRASP
            elif state is State.VERIFY_GRASP:
                rec = o.picks[-1]
                assert target is not None  # set by PICK, which always precedes this state
                rec.held = iface.holds()
                if rec.held:
                    self._picked.append(target)
                    self._event(state, "holding the cube")
                    state = State.PLACE
                    continue
                self._event(state, "grasp failed: nothing between the fingers")
                self._gripper_stop(close=False, state=state)
                # the open fingers straddle where the cube was believed to be: leave it like a released cube
                self._last_release = (*xy_of(target), math.radians(target.yaw_deg))
                seen_last = [d for d in seen_last if d is not target]
                o.losses.append((target.color, xy_of(target), "grasp failed: nothing between the fingers"))
                if self._attempts[self._key(target)] >= opts.max_attempts:
                    self._give_up(state, target, f"grasp failed {opts.max_attempts} times")
                queue = []
                state = State.CAPTURE  # look again: the cube may have moved
            elif state is State.PLACE:
                rec = o.picks[-1]
                assert target is not None  # the object held, picked in PICK
                place = self.objects.place_for(target.color, target.shape)
                assert place is not None  # (DETECT gave up objects without one)
                under = self.objects.supports(target, queue)  # it lifts straight off them first
                t_then = time.perf_counter()  # (its planning time: the next grasp's IK is part of it)
                then = self.objects.next_grasps(queue, iface.arm_q(), place.name)
                t_then = time.perf_counter() - t_then
                plan = self.objects.place_plan(target, place, iface.arm_q(), then)
                try:
                    try:
                        move = self._with_margins(state, [d for d in queue if not any(d is u for u in under)], plan)
                    except PlanningError as exc:
                        if not self._by_height([target, *queue]):
                            raise
                        # a pile's view is old by now and the lift clears the objects (and a wall) it leans on
                        self._event(state, f"no path around the objects seen; planning without them ({str(exc)[:80]}...)")
                        move = plan([ob for ob in self._obstacles([]) if not self.objects.leans_on(target, ob)])
                except (UnreachableError, PlanningError) as exc:  # (e.g. a full pad): put it back down, skip it
                    assert target is not None
                    self._event(state, f"cannot reach {self.placing.describe(place.name)}: {exc}; the object is put "
                                "back down")
                    self._gripper_stop(close=False, state=state)
                    self._last_release = (*rec.xy, math.radians(rec.yaw_deg))  # between the open fingers
                    self._picked = [d for d in self._picked if d is not target]
                    self._give_up(state, target, f"no place on {self.placing.describe(place.name)} ({str(exc)[:100]})")
                    self._still_there.append(target)
                    state = State.PICK
                    continue
                move = dataclasses.replace(move, planning_time_s=move.planning_time_s + t_then)
                rec.place_move = move
                tx, ty, _, tyaw = move.tool_target
                self._pending_release = (f"{rec.color} cube released at ({tx:.3f}, {ty:.3f})", tx, ty, tyaw)
                self._event(state, f"to {self.placing.describe(place.name)} ({move.duration_s:.2f} s, bound "
                            f"{move.lower_bound_s:.2f} s)")
                self._run_move(move)
                state = State.VERIFY_PLACE
            elif state is State.VERIFY_PLACE:
                rec = o.picks[-1]
                still = iface.holds()
                self._gripper_stop(close=False, state=state)
                o.last_release_t = iface.time
                o.span_stops, o.span_actuations = len(o.stops), o.actuations
                rec.placed = still
                if not still:
                    o.losses.append((rec.color, rec.xy, "lost on the way to the pad"))
                self._placed_since_capture = still
                if still and not self.objects.drops_into(rec.place):
                    name, tx, ty, tyaw = self._pending_release  # on a pad: it stays where it was let go
                    self._released.append(self._pending_release)
                    self._last_release = (tx, ty, tyaw)
                self._event(state, f"released over {'the pad' if self.placing.from_pads else 'its box'}" if still
                            else "the cube was lost on the way")
                if not still:
                    self._carry_carefully()
                    tries = self._attempts.get(self._key(target), 1) if target is not None else 1
                    if tries >= opts.max_attempts:
                        self._lost_give_up.add(rec.color)
                    else:
                        self._lost_attempts[rec.color] = tries
                # a pile changes with every pick (and a rule's places are any shape's): look again first
                state = State.PICK if queue and still and not self._by_height(queue) else State.CAPTURE
                if not still:
                    queue = []
            elif state is State.PUSH:
                assert push is not None
                self._run_push(push)
                queue, seen_last, state = [], [d for d in seen_last if d is not push.target], State.CAPTURE
            elif state is State.DONE:
                break
        else:
            self._event(state, f"stopped after {opts.max_cycles} steps")
        self._event(State.DONE, f"{sum(r.placed for r in o.picks)} cubes placed, {len(o.skipped)} skipped")
        return o

    def viewing_configurations(self) -> np.ndarray:
        """Every configuration [rad] the loop may take an image from between a release and the next grasp,
        shape (k, n): the capture configuration, then the watched point's viewing poses (for the task's bound)."""
        return self._viewpoints.configurations(self.q_capture if self.q_capture is not None
                                               else self.planner.capture_configuration())

    def lower_bound_s(self) -> float:
        """The bound of the run's own stops [s] (:meth:`~wsort.sort.outcome.SortOutcome.lower_bound_s`)."""
        return self.outcome.lower_bound_s(self.cell.limits.velocity, self.cell.limits.acceleration,
                                          self.cell.tool.actuation_time)


__all__ = ["CAREFUL_ACCEL_SCALE", "DEFAULT_COMMAND_TIMEOUT_S", "DEFAULT_MAX_PUSHES", "REPLAN_MARGINS", "SAME_CUBE_TOL",
           "Event", "PickRecord", "PushRecord", "SortController", "SortOptions", "SortOutcome", "State"]
