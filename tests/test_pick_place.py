"""Pick and place with the real planner, executed and judged in physics (issue: motion)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from wsort.config import Cell, CubePlacement, load_cell
from wsort.motion.planner import MotionPlanner
from wsort.sim import SimWorld
from wsort.sim.executor import Robot
from wsort.sim.scoring import ContactAudit, cube_in_tool, cube_on_pad, inside_margin

POINTS = ["A", "B", "C", "D", "E"]
PADS = ["blue", "red", "green"]


def pick_and_place(cell: Cell, x: float, y: float, yaw: float, pad: str, obstacle: tuple | None = None):
    """Spawn a cube, pick it from the capture pose and place it on ``pad``; return what physics says."""
    with SimWorld(cell) as world:
        planner = MotionPlanner(cell)
        extra = []
        if obstacle is not None:
            center, size = obstacle
            world.add_obstacle(center, size)
            from wsort.motion.collision import Obstacle

            extra = [Obstacle("wall", tuple(center), tuple(size))]
        cube = world.spawn_cube(CubePlacement("red", x, y, yaw))
        world.set_arm(planner.capture_configuration())
        world.step(24)
        audit = ContactAudit(world)
        robot = Robot(world, on_step=audit)
        obstacles = planner.obstacles(extra=extra)
        pick = planner.plan_pick(world.arm_q(), x, y, yaw, obstacles)
        robot.execute(pick.trajectory)
        robot.grip()
        held = robot.holds()
        T_cube_in_tool = cube_in_tool(world, cube)
        place = planner.plan_place(world.arm_q(), pad, obstacles)
        robot.execute(place.trajectory)
        robot.release()
        tx, ty, _, tyaw = place.tool_target
        back = planner.plan_to(world.arm_q(), planner.capture_configuration(), obstacles, released=(tx, ty, tyaw))
        robot.execute(back.trajectory)
        robot.hold(0.3)
        return {"held": held, "pad": cube_on_pad(world, cube), "inside": inside_margin(world, cube),
                "violations": audit.summary, "T_cube_in_tool": T_cube_in_tool, "pick": pick, "place": place,
                "log": robot.log}


@pytest.mark.parametrize("pad", PADS)
@pytest.mark.parametrize("point", POINTS)
def test_cube_at_each_point_is_placed_on_each_pad(point: str, pad: str) -> None:
    cell = load_cell()
    x, y = cell.points[point]
    out = pick_and_place(cell, x, y, 0.0, pad)
    assert out["held"]
    assert out["pad"] == pad and out["inside"], out["pad"]  # resting, centre >= 1 cm inside every edge
    assert out["violations"] == [], out["violations"]
    qd, qdd = out["log"].finite_differences()
    assert np.max(np.abs(qd) / np.array(cell.limits.velocity)) <= 1.02
    assert np.max(np.abs(qdd) / np.array(cell.limits.acceleration)) <= 1.05


def test_a_cube_turned_37_degrees_is_gripped_squarely(cell: Cell) -> None:
    x, y = cell.points["E"]
    out = pick_and_place(cell, x, y, math.radians(37.0), "red")
    assert out["held"] and out["pad"] == "red" and out["violations"] == []
    R = out["T_cube_in_tool"][:3, :3]
    # the cube's faces are square to the fingers: its axes are the tool's, up to a quarter turn
    closing_axis_in_cube = R.T @ np.array([0.0, 1.0, 0.0])
    assert np.max(np.abs(closing_axis_in_cube)) > math.cos(math.radians(2.0)), closing_axis_in_cube
    # and the planner turned the wrist by the best of 37 + k 90 degrees
    tool_yaw = out["pick"].tool_target[3]
    off = (math.degrees(tool_yaw) - 37.0) % 90.0
    assert min(off, 90.0 - off) < 0.5


def test_a_blocked_path_is_replanned_and_still_succeeds_without_contact(cell: Cell) -> None:
    # a 12 cm tall wall between the cube at C and the red pad
    wall = ((0.15, -0.17, 0.06), (0.12, 0.01, 0.12))
    x, y = cell.points["C"]
    out = pick_and_place(cell, x, y, 0.0, "red", obstacle=wall)
    assert out["place"].route != "direct", out["place"].route
    assert out["held"] and out["pad"] == "red" and out["inside"]
    assert out["violations"] == [], out["violations"]


def test_a_released_cube_does_not_stay_on_an_open_finger(run_cli, tmp_path) -> None:
    """Random 9 with 6 cubes (2026-12-25): the fourth cube, released 3 mm over the blue pad, stayed stuck to the
    open left finger by its friction anchor, touching nothing else; the finger-gap check passed, the arm carried
    it off and knocked the next cube off the table (2 cubes lost, 1 skipped). An opening finger keeps no anchor."""
    import yaml

    out = tmp_path / "r.yaml"
    r = run_cli("sort", "--scenario", "random", "--seed", "9", "--cubes", "6", "--out", out)
    assert r.exit_code == 0, r.output
    doc = yaml.safe_load(out.read_text())
    assert doc["success"] and doc["collisions"] == [] and doc["retries"] == 0
    assert [c["fate"] for c in doc["cubes"]] == ["sorted"] * 6
