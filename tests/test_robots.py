"""Every robot folder under data/robots/, checked the same way (a robot is data: adding one adds its checks).

For each robot: it loads; the facts derived from its kinematics are sane; Pinocchio and PyBullet agree on the
tool and camera frames; IK reaches the capture pose, every point of the recognition area and every pad slot
with the tool pointing down at every yaw its tool allows; the wrist camera sees the whole recognition area
from the capture pose; and ``wsort sort --scenario ABC --robot R`` sorts all three cubes in physics with no arm
contact but the tool's on its cube, within the robot's limits as measured from the joint log.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import yaml

from wsort.config import Cell, load_cell
from wsort.errors import UnreachableError
from wsort.motion.kinematics import arm_kinematics, capture_configuration
from wsort.motion.planner import MotionPlanner
from wsort.robots import load_robot, robot_names
from wsort.robots.model import camera_frame_name
from wsort.sim import SimWorld

ROBOTS = robot_names()
VEL_TOL, ACC_TOL = 1.02, 1.05  # measured joint velocity / acceleration over the limit (the 2 % / 5 %)
AREA_GRID = (4, 5)  # points along x, y of the recognition area checked for reach
AREA_INSET = 0.015  # [m] inside the area's edge (cube centres lie at least this far in)
REACH_HEIGHTS = (0.01, 0.06)  # [m] tool heights checked (grasp and above)
YAWS_DEG = (0.0, 30.0, 60.0)  # tool yaws checked (with the tool's symmetry: k x 90 deg for a gripper on a cube)


@pytest.fixture(scope="module", params=ROBOTS)
def robot_cell(request: pytest.FixtureRequest) -> Cell:
    return load_cell(robot=request.param)


def test_every_installed_robot_is_listed(run_cli) -> None:
    r = run_cli("robots", "--json")
    assert r.exit_code == 0, r.output
    listed = [row["name"] for row in yaml.safe_load(r.out)]
    assert listed == ROBOTS and "wx250s" in listed
    for row in yaml.safe_load(r.out):
        assert row["dof"] >= 6 and row["reach_m"] > 0.3 and row["tool"] in ("two_finger", "suction")


def test_the_derived_facts_are_those_of_an_arm(robot_cell: Cell) -> None:
    kin = arm_kinematics(robot_cell.robot)
    f = kin.facts
    assert f.yaw_joint == kin.nq - 1 and abs(f.yaw_sign) == 1.0
    assert f.azimuth_joint < kin.nq - 1
    assert f.wrist_joints and f.yaw_joint in f.wrist_joints and f.azimuth_joint not in f.wrist_joints
    cx, cy = robot_cell.recognition_area.center
    assert len(kin.branches().q) >= 1


def test_pinocchio_and_pybullet_agree_on_the_tool_and_camera_frames(robot_cell: Cell) -> None:
    kin = arm_kinematics(robot_cell.robot)
    rng = np.random.default_rng(0)
    lo, hi = np.maximum(kin.lower, -math.pi), np.minimum(kin.upper, math.pi)
    worst = 0.0
    with SimWorld(robot_cell) as world:
        for _ in range(100):
            q = rng.uniform(lo, hi)
            world.set_arm(q)
            for frame, T in ((robot_cell.robot.tool_frame, kin.T_tool_to_base(q)),
                             (camera_frame_name(robot_cell.robot), kin.T_camera_to_base(q))):
                got = world.link_pose(frame)
                worst = max(worst, float(np.linalg.norm(got[:3, 3] - T[:3, 3])))
                np.testing.assert_allclose(got[:3, :3], T[:3, :3], atol=1e-6)
    assert worst < 1e-6, f"worst position disagreement {worst:.2e} m"


def _area_points(cell: Cell) -> list[tuple[float, float]]:
    a = cell.recognition_area
    xs = np.linspace(a.x[0] + AREA_INSET, a.x[1] - AREA_INSET, AREA_GRID[0])
    ys = np.linspace(a.y[0] + AREA_INSET, a.y[1] - AREA_INSET, AREA_GRID[1])
    return [(float(x), float(y)) for x in xs for y in ys]


def test_ik_reaches_the_area_and_every_pad_slot_pointing_down_at_every_yaw_the_tool_allows(robot_cell: Cell) -> None:
    planner = MotionPlanner(robot_cell)
    q0 = planner.capture_configuration()
    missed = []
    for x, y in _area_points(robot_cell):
        for z in REACH_HEIGHTS:
            for yaw in YAWS_DEG:
                try:
                    planner.grasp_goals(q0, x, y, z, math.radians(yaw))
                except UnreachableError:
                    missed.append(f"({x:.3f}, {y:.3f}, {z}) yaw {yaw}")
    for color, pad in robot_cell.pads.items():
        for dx in (-0.03, 0.0, 0.03):
            for dy in (-0.03, 0.0, 0.03):
                x, y = pad.area.center[0] + dx, pad.area.center[1] + dy
                try:
                    planner.release_goals(q0, x, y)
                except UnreachableError:
                    missed.append(f"{color} pad slot ({x:.3f}, {y:.3f})")
    assert not missed, f"{robot_cell.robot.name} cannot reach: {'; '.join(missed[:8])}"


def test_the_wrist_camera_sees_the_whole_recognition_area_from_the_capture_pose(robot_cell: Cell) -> None:
    kin = arm_kinematics(robot_cell.robot)
    q = capture_configuration(robot_cell, kin)
    assert kin.within_limits(q)
    with SimWorld(robot_cell) as world:
        world.set_arm(q)
        frame = world.capture()
    a = robot_cell.recognition_area
    top = robot_cell.cube.edge
    corners = np.array([(x, y, top) for x in a.x for y in a.y])
    assert frame.T_camera_to_base is not None
    uv = frame.camera.project(corners, frame.T_camera_to_base)
    assert np.all((uv[:, 0] > 0) & (uv[:, 0] < frame.camera.width - 1)), uv
    assert np.all((uv[:, 1] > 0) & (uv[:, 1] < frame.camera.height - 1)), uv


def test_sort_abc_puts_every_cube_on_its_pad_within_the_limits_without_contact(robot_cell: Cell, run_cli, tmp_path) -> None:
    from wsort.cell import JointLog

    name = robot_cell.robot.name
    out, log = tmp_path / "r.yaml", tmp_path / "j.csv"
    r = run_cli("sort", "--scenario", "ABC", "--robot", name, "--out", out, "--log", log)
    assert r.exit_code == 0, r.output
    doc = yaml.safe_load(out.read_text())
    assert doc["success"] and all(c["sorted"] for c in doc["cubes"]) and len(doc["cubes"]) == 3
    assert doc["collisions"] == [], doc["collisions"]
    qd, qdd = JointLog.read_csv(log).finite_differences()
    v, a = np.asarray(robot_cell.limits.velocity), np.asarray(robot_cell.limits.acceleration)
    assert float(np.max(np.abs(qd) / v)) <= VEL_TOL
    assert float(np.max(np.abs(qdd) / a)) <= ACC_TOL
    assert doc["lower_bound_s"] > 0 and doc["ratio"] >= 1.0


def test_a_robot_folder_given_by_path_loads_like_one_by_name(tmp_path) -> None:
    wx = load_robot("wx250s")
    same = load_robot(str(wx.folder))
    assert same.file == wx.file and same.urdf == wx.urdf
