"""Kinematics: the URDF's published geometry, Pinocchio against PyBullet, IK to the course's poses."""

from __future__ import annotations

import math

import numpy as np
import pytest

from wsort.config import Cell
from wsort.errors import UnreachableError
from wsort.motion.kinematics import arm_kinematics, capture_pose, top_down_pose
from wsort.robots.model import camera_frame_name
from wsort.sim import SimWorld
from wsort.sim._pybullet import p


def test_zero_configuration_puts_the_tool_where_the_published_model_does(cell: Cell) -> None:
    kin = arm_kinematics(cell.robot)
    T = kin.T_tool_to_base(np.zeros(kin.nq))
    np.testing.assert_allclose(T[:3, 3], [0.458325, 0.0, 0.36065], atol=1e-9)
    np.testing.assert_allclose(T[:3, :3], np.eye(3), atol=1e-12)


def test_pinocchio_and_pybullet_agree_on_tool_and_camera_frames(cell: Cell) -> None:
    kin = arm_kinematics(cell.robot)
    rng = np.random.default_rng(0)
    with SimWorld(cell) as world:
        tool = world.link_index[cell.robot.tool_frame]
        cam = world.link_index[camera_frame_name(cell.robot)]
        worst = 0.0
        for _ in range(100):
            q = rng.uniform(kin.lower, kin.upper)
            world.set_arm(q)
            for link, T in ((tool, kin.T_tool_to_base(q)), (cam, kin.T_camera_to_base(q))):
                state = p.getLinkState(world.robot, link, computeForwardKinematics=True, physicsClientId=world.client)
                pos, quat = np.array(state[4]), state[5]
                R = np.array(p.getMatrixFromQuaternion(quat)).reshape(3, 3)
                worst = max(worst, float(np.linalg.norm(pos - T[:3, 3])))
                np.testing.assert_allclose(R, T[:3, :3], atol=1e-6)
    assert worst < 1e-6, f"worst position disagreement {worst:.2e} m"


def _targets(cell: Cell) -> list[tuple[str, np.ndarray]]:
    out = [("capture", capture_pose(cell, arm_kinematics(cell.robot)))]
    for name, (px, py) in cell.points.items():
        for yaw_deg in (0.0, 37.0, -60.0):
            out.append((f"{name}@{yaw_deg:g}", top_down_pose(px, py, 0.03, math.radians(yaw_deg))))
    return out


@pytest.mark.parametrize("name_T", _targets(__import__("wsort.config").config.load_cell()), ids=lambda t: t[0])
def test_ik_reaches_the_capture_pose_and_every_named_point(cell: Cell, name_T: tuple[str, np.ndarray]) -> None:
    _, T = name_T
    kin = arm_kinematics(cell.robot)
    q = kin.ik(T, np.array(cell.robot.home))
    assert kin.within_limits(q)
    reached = kin.T_tool_to_base(q)
    assert np.linalg.norm(reached[:3, 3] - T[:3, 3]) < 1e-4
    # pointing down: the approach axis is the base's -z
    np.testing.assert_allclose(reached[:3, 0], [0, 0, -1], atol=1e-4)
    np.testing.assert_allclose(reached[:3, :3], T[:3, :3], atol=1e-4)


def test_ik_returns_several_branches_and_all_are_exact(cell: Cell) -> None:
    kin = arm_kinematics(cell.robot)
    T = top_down_pose(0.22, 0.0, 0.03, 0.3)
    sols = kin.solve_all(T)
    assert len(sols) >= 2
    for s in sols:
        assert kin.within_limits(s.q)
        assert np.linalg.norm(kin.T_tool_to_base(s.q)[:3, 3] - T[:3, 3]) < 1e-6


def test_unreachable_pose_raises_a_clear_error(cell: Cell) -> None:
    kin = arm_kinematics(cell.robot)
    with pytest.raises(UnreachableError, match=r"unreachable: cube at \(0\.900, 0\.000, 0\.030\)"):
        kin.ik(top_down_pose(0.9, 0.0, 0.03, 0.0), target="cube")
