"""The tools' physics in PyBullet: a geared two-finger gripper, and a suction cup held by a bounded force.

Neither welds an object to the arm. The gripper squeezes it under its force limit and carries it by
friction; the suction cup's lip holds a sealed face by forces bounded by ``area * vacuum`` in all, so a move
whose load exceeds that loses the object, as on a real cell. Each tool reads its own sensor the way the real one would: the finger joints' positions, or a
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
LIP_POINTS = 3  # points of the cup's lip tied to a sealed face (three hold a face flat)
LIP_RADIUS_SHARE = 0.8  # their circle's radius, a share of the cup's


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
        self._unanchored: set[int] = set()  # bodies whose friction anchor the last release took off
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
        self._anchor(True)
        self.set(self.closed_gap)

    def reset(self) -> None:
        """Open at once (set-up only)."""
        self.set(self.spec.open_gap, instant=True)

    def release(self) -> None:
        self._anchor(False)
        self.set(self.spec.open_gap)

    def _anchor(self, on: bool) -> None:
        """Friction anchors on the fingers and the objects they touch while gripping; off while they open.

        An anchor keeps a static contact point where it was (it holds a squeezed cube still); an opening finger
        slides off the object, which a kept point would not let it do: in random 9 with 6 cubes (2026-12-25) a
        released cube stayed stuck to the open left finger, touching nothing else, and the arm carried it off.
        Anchors return with the next grip (an object released and at rest keeps its own anchor on the table
        from then on)."""
        w = self.world
        objects = {c.body for c in w.cubes}
        touching = set() if on else {cp[2] for j in self.ids
                                     for cp in p.getContactPoints(bodyA=w.robot, linkIndexA=j, physicsClientId=w.client)
                                     if cp[2] in objects}
        for j in self.ids:
            p.changeDynamics(w.robot, j, frictionAnchor=int(on), physicsClientId=w.client)
        for body in (touching if not on else self._unanchored):
            p.changeDynamics(body, -1, frictionAnchor=int(on), physicsClientId=w.client)
        self._unanchored = set() if on else touching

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
    """A suction cup on the world's robot: a lip held by bounded forces, a vacuum switch as its sensor.

    Seal. With the vacuum on, the cup seals on an object it touches (closest points within ``seal_distance``)
    when the contact normal lies within the tilt tolerance of the cup's axis: the cup is flat on a face. On a
    ball the normal at the closest point is the radius through it, so the tilt tolerance keeps the cup's axis
    within ``R sin(tol)`` of the ball's centre (5 mm on a 60 mm ball), and the lip must flex round the sphere's
    curvature: its sagitta under the rim at most ``lip_compliance`` (:meth:`SuctionCup.seals_on_sphere`).

    Hold. The vacuum presses the cup's lip on the face with at most ``F_max = area * vacuum``. The lip is
    modelled as :data:`LIP_POINTS` points spread on a circle of :data:`LIP_RADIUS_SHARE` of the cup's radius,
    each tied to the face by a point-to-point constraint of PyBullet's solver whose force is bounded by
    ``F_max / LIP_POINTS``: no weld (no point holds more than its share, and the object can turn about each),
    but, solved implicitly with the contacts, together they hold the face flat on the lip against the load's
    force and moment, as the vacuum does. A move whose load needs more than the bounded forces can give pulls
    the face away: when a lip point drifts farther than ``seal_distance`` from its place on the face, or the face
    tilts past the tolerance, the seal breaks and the constraints go, and the object falls, as on a real cell.
    The vacuum switch reads whether the seal holds.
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
        self._face_in_body = np.zeros(3)  # the sealed face's outward normal in the object's frame
        self._lip: list[tuple[int, np.ndarray, np.ndarray]] = []  # (constraint, point in cup COM frame, in object)
        self._cos_tol = math.cos(math.radians(spec.tilt_tolerance_deg))
        self.force_n = spec.holding_force  # [N]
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
        self._unseal()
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

    def _closest(self, body: int) -> tuple[float, np.ndarray, np.ndarray] | None:
        """The closest point pair of the cup and ``body`` within the seal distance: (distance [m], the object's
        outward normal there, the point on the object), or ``None``."""
        w = self.world
        pts = p.getClosestPoints(w.robot, body, self.spec.seal_distance, linkIndexA=self.link,
                                 physicsClientId=w.client)
        if not pts:
            return None
        cp = min(pts, key=lambda c: c[8])
        return float(cp[8]), np.asarray(cp[7]), np.asarray(cp[6])  # contactNormalOnB points from B to A

    def _com_frames(self, body: int) -> tuple[np.ndarray, np.ndarray]:
        """T_cupCOM_to_world and T_objectCOM_to_world (PyBullet's constraint frames), shape (4, 4) each."""
        w = self.world
        pos, orn = p.getLinkState(w.robot, self.link, computeForwardKinematics=True, physicsClientId=w.client)[0:2]
        bpos, born = p.getBasePositionAndOrientation(body, physicsClientId=w.client)
        out = []
        for t, q in ((pos, orn), (bpos, born)):
            T = np.eye(4)
            T[:3, :3] = np.array(p.getMatrixFromQuaternion(q)).reshape(3, 3)
            T[:3, 3] = t
            out.append(T)
        return out[0], out[1]

    def _seal(self, body: int, up: np.ndarray) -> None:
        """Tie the lip to the face of ``body`` under it."""
        w = self.world
        self.sealed_body = body
        self._face_in_body = w.body_pose(body)[:3, :3].T @ up
        T_tool = w.link_pose(w.cell.robot.tool_frame)
        T_cup, T_obj = self._com_frames(body)
        ref = T_tool[:3, :3] @ w.cell.robot.reference
        side = np.cross(-up, ref)
        r = LIP_RADIUS_SHARE * self.spec.diameter / 2
        for k in range(LIP_POINTS):
            a = 2 * math.pi * k / LIP_POINTS
            pw = T_tool[:3, 3] + r * (math.cos(a) * ref + math.sin(a) * side)  # on the lip, in the world
            in_cup = np.linalg.solve(T_cup, np.append(pw, 1.0))[:3]
            in_obj = np.linalg.solve(T_obj, np.append(pw, 1.0))[:3]
            cid = p.createConstraint(w.robot, self.link, body, -1, p.JOINT_POINT2POINT, [0, 0, 0], in_cup.tolist(),
                                     in_obj.tolist(), physicsClientId=w.client)
            p.changeConstraint(cid, maxForce=self.force_n / LIP_POINTS, physicsClientId=w.client)
            self._lip.append((cid, in_cup, in_obj))

    def _unseal(self) -> None:
        for cid, _a, _b in self._lip:
            p.removeConstraint(cid, physicsClientId=self.world.client)
        self._lip = []
        self.sealed_body = None

    def _drift(self) -> float:
        """The largest distance [m] between a lip point and its place on the sealed face."""
        assert self.sealed_body is not None
        T_cup, T_obj = self._com_frames(self.sealed_body)
        return max(float(np.linalg.norm((T_cup[:3, :3] @ a + T_cup[:3, 3]) - (T_obj[:3, :3] @ b + T_obj[:3, 3])))
                   for _c, a, b in self._lip)

    def before_step(self) -> None:
        """Keep or break the seal (drift, tilt), or make one where the cup lies flat on a face."""
        if not self.vacuum:
            if self.sealed_body is not None:
                self._unseal()
            return
        w = self.world
        up = -self._cup_axis()  # from the object back toward the cup
        if self.sealed_body is not None:
            R = w.body_pose(self.sealed_body)[:3, :3]
            if self._drift() > self.spec.seal_distance or float(np.dot(R @ self._face_in_body, up)) < self._cos_tol:
                self._unseal()  # pulled off, or tilted off the lip: the seal breaks
            return
        for body in w.object_bodies():
            near = self._closest(body)
            if near is not None and float(np.dot(near[1], up)) >= self._cos_tol and self._lip_closes(body):
                self._seal(body, up)  # flat on a face, or centred on a sphere the lip can flex round
                return

    def _lip_closes(self, body: int) -> bool:
        """A flat face always; a ball's top when the lip flexes over its curvature (``seals_on_sphere``)."""
        kind = next((c.kind for c in self.world.cubes if c.body == body), None)
        return kind is None or kind.shape != "ball" or self.spec.seals_on_sphere(kind.radius)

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
