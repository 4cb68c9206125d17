"""The tools' physics in PyBullet: a geared two-finger gripper, and a suction cup held by a bounded force.

Neither welds an object to the arm. The gripper squeezes it under its force limit and carries it by
friction; the suction cup pulls a sealed object toward itself with at most ``area * vacuum`` (a force applied
every step while the cup lies flat on it), so a move whose load exceeds that loses the object, as on a
real cell. Each tool reads its own sensor the way the real one would: the finger joints' positions, or a
vacuum switch that sees the seal.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from wsort.cell.results import ToolReading
from wsort.sim._pybullet import p
from wsort.tools import SuctionCup, TwoFingerGripper

if TYPE_CHECKING:
    from wsort.sim.world import SimWorld

# The real gripper drives both fingers from one servo. Without that coupling two force-limited fingers
# squeezing a cube float freely along the closing axis and the arm's accelerations shake the cube loose.
FINGER_COUPLING_FORCE = 100.0  # [N] force limit of the gear constraint that mirrors the fingers
SEAL_CONTACT_FORCE = 1e-4  # [N] a contact pushing at least this hard counts for the seal


class SimTwoFinger:
    """A two-finger gripper on the world's robot: both finger joints geared to mirror each other."""

    kind = "two_finger"

    def __init__(self, world: SimWorld, spec: TwoFingerGripper) -> None:
        self.world, self.spec = world, spec
        c = world.client
        self.ids = [world.joint_index[n] for n in spec.joints]
        self.links = {world.link_name(j) for j in self.ids}  # the links allowed to touch the gripped object
        for j in self.ids:
            # friction anchors keep the static-friction contact points in place from step to step; without them a
            # squeezed cube creeps in the grasp under the arm's accelerations (~9 mm over a carry, then drops)
            p.changeDynamics(world.robot, j, lateralFriction=world.cell.cube.lateral_friction, frictionAnchor=1,
                             physicsClientId=c)
        left, right = self.ids
        gear = p.createConstraint(world.robot, left, world.robot, right, p.JOINT_GEAR, [0, 1, 0], [0, 0, 0],
                                  [0, 0, 0], physicsClientId=c)
        p.changeConstraint(gear, gearRatio=-spec.sign[1] / spec.sign[0], maxForce=FINGER_COUPLING_FORCE, erp=0.2,
                           physicsClientId=c)
        self.command = spec.open_gap  # commanded pad-to-pad opening [m]
        self.set(self.command, instant=True)

    # the commanded opening, as logged (joints.csv's last column)
    @property
    def log_value(self) -> float:
        return self.command

    def set(self, gap: float, instant: bool = False) -> None:
        """Command the pad-to-pad opening [m]; the fingers move under the force and speed limits."""
        w = self.world
        self.command = gap
        # the finger-cube-finger contact loop needs far more solver iterations than the free arm
        gripping = gap < w.cell.cube.edge
        w.set_solver_iterations(w.cell.solver_iterations_gripping if gripping else w.cell.solver_iterations)
        for j, t in zip(self.ids, self.spec.finger_positions(gap), strict=True):
            if instant:
                p.resetJointState(w.robot, j, t, 0.0, physicsClientId=w.client)
            p.setJointMotorControl2(w.robot, j, p.POSITION_CONTROL, targetPosition=t, force=self.spec.force,
                                    maxVelocity=self.spec.speed, physicsClientId=w.client)

    def grip(self) -> None:
        self.set(self.closed_gap)

    def reset(self) -> None:
        """Open at once (set-up only)."""
        self.set(self.spec.open_gap, instant=True)

    def release(self) -> None:
        self.set(self.spec.open_gap)

    @property
    def closed_gap(self) -> float:
        """Pad-to-pad opening [m] of the fully closed gripper (fingers at their joint limits)."""
        w = self.world
        closed = []
        for j, sign in zip(self.ids, self.spec.sign, strict=True):
            lower, upper = p.getJointInfo(w.robot, j, physicsClientId=w.client)[8:10]
            closed.append(min(sign * lower, sign * upper))
        return sum(closed) - 2 * self.spec.pad_offset

    def gap(self) -> float:
        """Measured pad-to-pad opening [m]."""
        w = self.world
        states = p.getJointStates(w.robot, self.ids, physicsClientId=w.client)
        return sum(s[0] * sg for s, sg in zip(states, self.spec.sign, strict=True)) - 2 * self.spec.pad_offset

    def reading(self, object_width: float) -> ToolReading:
        """The finger gap, and whether it says an object is held (closed, stopped on the object)."""
        gap = self.gap()
        closing = self.command <= self.closed_gap + 1e-9
        holds = closing and self.spec.gap_holds(gap, self.closed_gap, object_width)
        return ToolReading(gap_m=gap, sealed=None, holds=holds)

    def before_step(self) -> None:
        """Nothing to apply: the finger motors act through the joints."""


class SimSuction:
    """A suction cup on the world's robot: a bounded pull on a sealed object, a vacuum switch as its sensor.

    Each step with the vacuum on, the cup seals on the object it touches when the contact normal lies within
    the tilt tolerance of the cup's axis; the object is then pulled toward the cup with the holding force
    ``area * vacuum``, applied at the contact. The contact pushes back, so a held object follows the cup as long
    as its load stays below that force; past it the object separates, the seal is lost and the pull stops.
    """

    kind = "suction"

    def __init__(self, world: SimWorld, spec: SuctionCup) -> None:
        self.world, self.spec = world, spec
        if spec.link not in world.link_index:
            raise ValueError(f"suction cup link {spec.link!r} is not a link of {world.cell.robot.urdf}")
        self.link = world.link_index[spec.link]
        self.links = {spec.link}
        self.vacuum = False
        self.sealed_body: int | None = None
        self._cos_tol = math.cos(math.radians(spec.tilt_tolerance_deg))
        self.force_n = spec.holding_force
        p.changeDynamics(world.robot, self.link, lateralFriction=world.cell.cube.lateral_friction,
                         physicsClientId=world.client)

    @property
    def log_value(self) -> float:
        return 1.0 if self.vacuum else 0.0

    def grip(self) -> None:
        self.vacuum = True
        self.world.set_solver_iterations(self.world.cell.solver_iterations_gripping)

    def release(self) -> None:
        self.vacuum = False
        self.sealed_body = None
        self.world.set_solver_iterations(self.world.cell.solver_iterations)

    def reset(self) -> None:
        """Vacuum off (set-up only)."""
        self.release()

    def set(self, gap: float, instant: bool = False) -> None:  # (the world's tool API; a cup has no opening)
        """A cup has no opening: ``set`` only releases."""
        self.release()

    def _cup_axis(self) -> np.ndarray:
        """The cup's approach axis in the world, shape (3,)."""
        w = self.world
        T = w.link_pose(w.cell.robot.tool_frame)
        return T[:3, :3] @ w.cell.robot.approach

    def before_step(self) -> None:
        """Update the seal from the contacts, and pull a sealed object toward the cup."""
        if not self.vacuum:
            self.sealed_body = None
            return
        w = self.world
        axis = self._cup_axis()  # pointing from the cup to the object
        best = None
        for body in w.object_bodies():
            for cp in p.getClosestPoints(w.robot, body, self.spec.seal_distance, linkIndexA=self.link,
                                         physicsClientId=w.client):
                # contactNormalOnB is the object's outward normal, pointing toward the cup: the seal needs it
                # along -axis (back at the cup) within the tilt tolerance
                facing = float(np.dot(np.asarray(cp[7]), -axis))
                if facing >= self._cos_tol and (best is None or cp[8] < best[1]):
                    best = (body, cp[8], np.asarray(cp[6]))
        if best is None:
            self.sealed_body = None
            return
        body, _dist, at = best
        self.sealed_body = body
        pull = -axis * self.force_n  # toward the cup
        p.applyExternalForce(body, -1, pull.tolist(), at.tolist(), p.WORLD_FRAME, physicsClientId=w.client)

    def reading(self, object_width: float) -> ToolReading:
        sealed = self.vacuum and self.sealed_body is not None
        return ToolReading(gap_m=None, sealed=sealed, holds=sealed)

    def gap(self) -> float:
        return 0.0

    @property
    def closed_gap(self) -> float:
        return 0.0


SimTool = SimTwoFinger | SimSuction


def make_tool(world: SimWorld) -> SimTool:
    """The simulated tool of the world's robot."""
    spec = world.cell.robot.tool
    if isinstance(spec, TwoFingerGripper):
        return SimTwoFinger(world, spec)
    return SimSuction(world, spec)
