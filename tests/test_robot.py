"""Executing trajectories and grasping in physics: wsort.sim.executor on SimWorld.

The trajectories here are simple stand-ins for the planner's: straight joint-space segments between IK
waypoints, each timed rest-to-rest by the time-optimal synchronized trapezoid (bang-bang when short) at
the cell's limits (1.5 rad/s, 3 rad/s^2), sampled at the simulation rate.

Run ``pytest tests/test_robot.py -s`` to print the measured tracking and limit ratios.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

from wsort.cell import ExecutionResult, JointLog, StepEvent
from wsort.config import Cell, CubePlacement, load_cell
from wsort.errors import ExecutionError
from wsort.motion.kinematics import top_down_pose
from wsort.motion.trajectory import Trajectory
from wsort.sim.executor import Robot
from wsort.sim.scoring import contacts, cube_in_tool, cube_on_pad, inside_margin
from wsort.sim.world import SimWorld

Z_ABOVE = 0.07  # [m] tool height above a cube or pad
Z_GRASP = 0.012  # [m] tool height of a grasp: pad tips ~3 mm above the table
Z_PLACE = 0.016  # [m] tool height of a release: the held cube ~3 mm above the pad
VELOCITY_SLACK = 1.02  # measured |qd| may exceed the limit by 2 %
ACCELERATION_SLACK = 1.05  # measured |qdd| may exceed the limit by 5 %
SLIP_TOLERANCE = 0.001  # [m] a held cube may move this much in the tool frame while carried
FINGER_LINKS = ("left_finger_link", "right_finger_link")


# ---------------------------------------------------------------------------------------- timing helper


def _rest_to_rest(dq: np.ndarray, vmax: np.ndarray, amax: np.ndarray) -> tuple[float, Callable[[float], tuple]]:
    """Time-optimal rest-to-rest profile of q0 + dq * s(t), s from 0 to 1, under per-joint limits.

    The path parameter's limits are the tightest joint's: vs = min vmax/|dq|, as = min amax/|dq| (so the
    limiting joint runs at its limits and the others in proportion). Accelerating at as until vs takes
    vs/as and covers vs^2/(2 as); both halves fit into s = 1 when vs^2/as <= 1 (trapezoid with a cruise at vs),
    otherwise the profile is a triangle (bang-bang) peaking at sqrt(as) after 1/sqrt(as).

    Returns:
        Duration [s] and s(t) -> (s, sd, sdd).
    """
    adq = np.abs(dq)
    moving = adq > 1e-12
    vs = float(np.min(vmax[moving] / adq[moving]))
    a_s = float(np.min(amax[moving] / adq[moving]))
    if vs * vs / a_s > 1.0:
        ta, tc = math.sqrt(1.0 / a_s), 0.0
    else:
        ta, tc = vs / a_s, 1.0 / vs - vs / a_s
    vp, T = a_s * ta, 2 * ta + tc

    def s_of_t(t: float) -> tuple[float, float, float]:
        if t <= 0:
            return 0.0, 0.0, 0.0
        if t < ta:
            return 0.5 * a_s * t * t, a_s * t, a_s
        if t < ta + tc:
            return 0.5 * a_s * ta * ta + vp * (t - ta), vp, 0.0
        if t < T:
            r = T - t
            return 1.0 - 0.5 * a_s * r * r, a_s * r, -a_s
        return 1.0, 0.0, 0.0

    return T, s_of_t


def timed_waypoints(qs: list[np.ndarray], cell: Cell, dt: float) -> Trajectory:
    """Stop-at-every-waypoint trajectory through ``qs`` [rad] at the cell's limits, sampled every ``dt`` [s]."""
    vmax, amax = np.array(cell.limits.velocity), np.array(cell.limits.acceleration)
    segments = []
    t0 = 0.0
    for a, b in zip(qs[:-1], qs[1:], strict=True):
        if np.max(np.abs(b - a)) < 1e-12:
            continue
        T, s_of_t = _rest_to_rest(b - a, vmax, amax)
        segments.append((t0, T, a, b - a, s_of_t))
        t0 += T
    if not segments:
        return Trajectory.hold(qs[0])
    times = [k * dt for k in range(int(math.floor(t0 / dt + 1e-9)) + 1)]
    if t0 - times[-1] > 1e-9:
        times.append(t0)
    q, qd, qdd = [], [], []
    i = 0
    for t in times:
        while i < len(segments) - 1 and t >= segments[i][0] + segments[i][1]:
            i += 1
        start, _, a, d, s_of_t = segments[i]
        s, sd, sdd = s_of_t(t - start)
        q.append(a + d * s)
        qd.append(d * sd)
        qdd.append(d * sdd)
    return Trajectory(np.array(times), np.array(q), np.array(qd), np.array(qdd))


# ---------------------------------------------------------------------------------------- pick and place


@dataclass
class PickPlaceRun:
    """Everything a pick-and-place run measured."""

    world: SimWorld
    robot: Robot
    results: list[ExecutionResult]  # per move
    holds: list[bool]  # holds() after each grip
    slip_m: list[float]  # max displacement of each held cube in the tool frame while carried [m]
    bad_contacts: set[tuple[str, str]]  # contacts other than the fingers on the held cube
    events: list[StepEvent]


def _move(robot: Robot, qs: list[np.ndarray], results: list[ExecutionResult]) -> None:
    traj = timed_waypoints([robot.world.arm_q(), *qs], robot.world.cell, robot.world.dt)
    results.append(robot.execute(traj))


def pick_and_place(picks: list[tuple[int, tuple[float, float]]], extra: list[CubePlacement]) -> PickPlaceRun:
    """Pick each cube (index, place xy) top-down and release it over its place point."""
    cell = load_cell()
    world = SimWorld(cell)
    for pl in extra:
        world.spawn_cube(pl)
    world.step(24)
    events: list[StepEvent] = []
    robot = Robot(world, on_step=events.append)
    kin = world.kin
    held: list[int | None] = [None]
    bad: set[tuple[str, str]] = set()
    slip: list[float] = []
    ref: list[np.ndarray | None] = [None]

    def watch(ev: StepEvent) -> None:
        events.append(ev)
        for link, other in contacts(world):
            allowed = held[0] is not None and link in FINGER_LINKS and other == f"cube:{held[0]}"
            if not allowed:
                bad.add((link, other))
        if ref[0] is not None and held[0] is not None:
            p = cube_in_tool(world, world.cubes[held[0]])[:3, 3]
            slip[-1] = max(slip[-1], float(np.linalg.norm(p - ref[0])))

    robot.on_step = watch
    results: list[ExecutionResult] = []
    holds: list[bool] = []
    for i, (px, py) in picks:
        (cx, cy, _), yaw = world.cube_pose(world.cubes[i])
        q_above = kin.ik(top_down_pose(cx, cy, Z_ABOVE, yaw), world.arm_q())
        q_grasp = kin.ik(top_down_pose(cx, cy, Z_GRASP, yaw), q_above)
        _move(robot, [q_above, q_grasp], results)
        held[0] = i  # fingers may touch this cube from now on
        robot.grip()
        holds.append(robot.holds())
        ref[0] = cube_in_tool(world, world.cubes[i])[:3, 3]
        slip.append(0.0)
        q_lift = kin.ik(top_down_pose(cx, cy, Z_ABOVE, yaw), q_grasp)
        q_over = kin.ik(top_down_pose(px, py, Z_ABOVE, 0.0), q_lift)
        q_place = kin.ik(top_down_pose(px, py, Z_PLACE, 0.0), q_over)
        _move(robot, [q_lift, q_over, q_place], results)
        ref[0] = None
        robot.release()
        _move(robot, [q_over], results)
        held[0] = None
    _move(robot, [np.array(cell.robot.home)], results)
    robot.hold(0.5)  # let released cubes settle
    return PickPlaceRun(world, robot, results, holds, slip, bad, events)


RED_PAD = (0.12, -0.245)
PLACES = {0: (RED_PAD[0] - 0.02, RED_PAD[1]), 1: (RED_PAD[0] + 0.02, RED_PAD[1])}  # two cubes side by side


@pytest.fixture(scope="module")
def run() -> Iterator[PickPlaceRun]:
    cell = load_cell()
    a, e = cell.points["A"], cell.points["E"]
    r = pick_and_place([(0, PLACES[0]), (1, PLACES[1])],
                       [CubePlacement("red", a[0], a[1]), CubePlacement("red", e[0], e[1])])
    yield r
    r.world.close()


def test_cubes_from_a_and_e_rest_inside_the_red_pad(run: PickPlaceRun) -> None:
    w = run.world
    for i in (0, 1):
        pos, _ = w.cube_pose(w.cubes[i])
        print(f"\ncube {i} released over {PLACES[i]} rests at ({pos[0]:.4f}, {pos[1]:.4f}, {pos[2]:.4f}) m")
        assert cube_on_pad(w, w.cubes[i]) == "red", pos
        assert inside_margin(w, w.cubes[i]), pos


def test_grasps_hold_and_cubes_do_not_slip(run: PickPlaceRun) -> None:
    assert run.holds == [True, True]
    assert max(run.slip_m) < SLIP_TOLERANCE, run.slip_m


def test_only_the_fingers_touch_only_the_held_cube(run: PickPlaceRun) -> None:
    assert not run.bad_contacts, sorted(run.bad_contacts)


def test_tracking_is_tight(run: PickPlaceRun) -> None:
    worst = max(r.max_tracking_error_rad for r in run.results)
    final = max(r.final_error_rad for r in run.results)
    print(f"\nmax tracking error {worst:.2e} rad, max final error {final:.2e} rad")
    assert worst < 1e-3
    assert final < 1e-3


def test_measured_motion_stays_within_the_limits(run: PickPlaceRun) -> None:
    cell = run.world.cell
    qd, qdd = run.robot.log.finite_differences()
    v_ratio = np.abs(qd).max(axis=0) / np.array(cell.limits.velocity)
    a_ratio = np.abs(qdd).max(axis=0) / np.array(cell.limits.acceleration)
    print(f"\nmax |qd|/vmax {v_ratio.max():.4f} per joint {np.round(v_ratio, 4)}"
          f"\nmax |qdd|/amax {a_ratio.max():.4f} per joint {np.round(a_ratio, 4)}")
    assert v_ratio.max() <= VELOCITY_SLACK
    assert a_ratio.max() <= ACCELERATION_SLACK
    assert v_ratio.max() > 0.99  # the moves do run at the limits


def test_log_csv_has_a_header_and_one_row_per_step(run: PickPlaceRun, tmp_path: Path) -> None:
    path = run.robot.log.write_csv(tmp_path / "joints.csv")
    lines = path.read_text().splitlines()
    assert lines[0] == "t," + ",".join(run.world.cell.robot.arm_joints) + ",gripper"
    assert len(lines) - 1 == run.robot.steps == len(run.events)
    back = JointLog.read_csv(path)
    assert np.allclose(back.q, run.robot.log.q, atol=1e-9)
    assert np.allclose(np.diff(back.t), run.world.dt, atol=2e-6)
    assert set(np.round(back.gripper, 4)) == {round(run.world.closed_gap, 4), run.world.cell.tool.open_gap}


def test_gripper_actuation_takes_the_configured_time(run: PickPlaceRun) -> None:
    cell = run.world.cell
    steps = round(cell.tool.actuation_time * cell.sim_rate_hz)
    phases = [e.phase for e in run.events]
    assert phases.count("grip") == 2 * steps
    assert phases.count("release") == 2 * steps


def test_closing_centres_an_offset_cube_without_shoving_or_tipping_it() -> None:
    cell = load_cell()
    with SimWorld(cell) as world:
        cube = world.spawn_cube(CubePlacement("red", 0.17, 0.104))  # 4 mm off along the closing axis (base y)
        world.step(24)
        robot = Robot(world)
        q_above = world.kin.ik(top_down_pose(0.17, 0.10, Z_ABOVE, 0.0), world.arm_q())
        q_grasp = world.kin.ik(top_down_pose(0.17, 0.10, Z_GRASP, 0.0), q_above)
        robot.execute(timed_waypoints([world.arm_q(), q_above, q_grasp], cell, world.dt))
        robot.grip()
        assert robot.holds()
        T = world.body_pose(cube.body)
        assert T[0, 3] == pytest.approx(0.17, abs=3e-4)  # not pushed along the approach direction
        assert T[1, 3] == pytest.approx(0.10, abs=5e-4)  # centred between the pads
        assert T[2, 3] == pytest.approx(cell.cube.edge / 2, abs=3e-4)  # still on the table
        assert abs(T[2, 2]) > math.cos(math.radians(1))  # not tipped
        robot.execute(timed_waypoints([world.arm_q(), q_above], cell, world.dt))
        assert world.body_pose(cube.body)[2, 3] > Z_ABOVE - 0.01  # carried up by friction


def test_closing_on_nothing_is_not_a_hold() -> None:
    with SimWorld(load_cell()) as world:
        robot = Robot(world)
        assert not robot.holds()  # open
        gap = robot.grip().gap_m
        assert gap == pytest.approx(world.closed_gap, abs=5e-4)
        assert not robot.holds()


def test_a_trajectory_must_start_where_the_arm_is() -> None:
    with SimWorld(load_cell()) as world:
        q = world.arm_q() + 0.05
        with pytest.raises(ExecutionError, match="trajectory starts at"):
            Robot(world).execute(Trajectory.hold(q, 0.1))
