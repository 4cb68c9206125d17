"""A calibration marker the arm carries: a coloured ball held at the tool (simulation's rendering of it)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from wsort.sim._pybullet import p
from wsort.sim.world import SimWorld

MARKER_RGBA = (0.05, 0.75, 0.80, 1.0)  # cyan: no object, container, hand or robot link has this hue
MARKER_RADIUS = 0.015  # [m]
MARKER_BELOW = 0.02  # [m] the ball's centre beyond the tool frame along the approach axis ...
MARKER_AHEAD = 0.06  # [m] ... and along the tool's reference axis: held out in front of the fingers or the cup


class ToolMarker:
    """A visual-only ball that follows the tool frame (no collision: it changes nothing the arm does).

    Args:
        world: The simulated cell.
        offset: The ball's centre in the tool frame [m], shape (3,).
    """

    def __init__(self, world: SimWorld, offset: Sequence[float], radius: float = MARKER_RADIUS,
                 rgba: Sequence[float] = MARKER_RGBA) -> None:
        self.world = world
        self.offset = np.asarray(offset, dtype=float)
        vis = p.createVisualShape(p.GEOM_SPHERE, radius=radius, rgbaColor=list(rgba), physicsClientId=world.client)
        self.body = p.createMultiBody(0, -1, vis, [0.0, 0.0, -1.0], physicsClientId=world.client)

    def sync(self) -> None:
        """Put the ball where the tool is now (before a render)."""
        T = self.world.link_pose(self.world.cell.robot.tool_frame)
        pos = T[:3, :3] @ self.offset + T[:3, 3]
        p.resetBasePositionAndOrientation(self.body, pos.tolist(), [0, 0, 0, 1], physicsClientId=self.world.client)

    def remove(self) -> None:
        p.removeBody(self.body, physicsClientId=self.world.client)


__all__ = ["MARKER_AHEAD", "MARKER_BELOW", "MARKER_RADIUS", "MARKER_RGBA", "ToolMarker"]
