"""A headless PyBullet world of the sorting cell: table, pads, arm, cubes, wrist and scene cameras.

The world is deterministic for a given scenario and seed. Ground truth (``ground_truth``) is for
scoring and tests only; the decision path sees the world through :meth:`SimWorld.capture` alone.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from wsort.camera import CubeTruth, Frame, PinholeCamera
from wsort.config import Cell, CubePlacement, Lighting, Scenario, load_lighting
from wsort.config.objects import ObjectKind
from wsort.motion.kinematics import arm_kinematics, capture_configuration
from wsort.sim._pybullet import p
from wsort.sim.objects import create_container, create_object
from wsort.sim.scenarios import placements
from wsort.sim.tools import SimTool, make_tool

# The solver stops iterating once its residual drops below this. PyBullet's default (1e-7) stops early and
# leaves ~5e-6 rad of noise on the arm joints, which second differences at 240 Hz turn into up to 8 % of the
# acceleration limit; at 1e-12 (with cell.yaml's 150 iterations) the arm lands within ~2e-8 rad of its set
# points, also while it lifts a squeezed cube off the table (100 iterations: 1e-5 rad spikes there).
SOLVER_RESIDUAL_THRESHOLD = 1e-12
SETTLE_STEPS = 24  # physics steps to let freshly placed cubes settle before a capture
ARM_FORCE = 200.0  # [N m] position-control force limit of the arm joints (the servos are far stronger than needed)
# PyBullet's joint motor asks the solver for the joint velocity
#     v_next = kp * (q_target - q) / dt + qd + kd * (qd_target - qd)     (qd: the current velocity)
# so with kd = 1 the current velocity drops out and with kp = 1 the position error is removed in one step:
# the joint ends the step at q_target + dt * qd_target. wsort.sim.executor feeds q(t_k) and the secant velocity
# (q(t_k+1) - q(t_k)) / dt, so the arm lands on every 240 Hz sample of the trajectory (measured error ~2e-8 rad)
# and the measured motion keeps the trajectory's velocity and acceleration bounds (see tests/test_robot.py).
ARM_POSITION_GAIN = 1.0
ARM_VELOCITY_GAIN = 1.0


@dataclass
class SimCube:
    """An object's body in the world (a cube, a ball or a cylinder: ``kind``)."""

    body: int
    color: str
    placement: CubePlacement
    kind: ObjectKind | None = None  # None: the cell's cube

    @property
    def shape(self) -> str:
        return "cube" if self.kind is None else self.kind.shape


class SimWorld:
    """The simulated cell.

    Args:
        cell: The cell description.
        lighting: Lighting preset name or object.
        scenario: Scenario to populate the table with (``None``: empty table).
        seed: Seed of random scenarios and of image noise.
        cubes: Cube count for random scenarios (default: the scenario's).
        distortion: Radial lens distortion (k1, k2) of the wrist camera.
        noise: Standard deviation of Gaussian pixel noise [grey levels].
    """

    def __init__(self, cell: Cell, lighting: str | Lighting = "neutral", scenario: Scenario | None = None,
                 seed: int = 0, cubes: int | None = None, distortion: tuple[float, float] = (0.0, 0.0),
                 noise: float = 0.0) -> None:
        layout = None
        if scenario is not None and scenario.mode == "teach":  # containers instead of the pads
            from wsort.sim.teach_scene import scene_cell, teach_layout

            cell = scene_cell(cell, scenario)
            layout = teach_layout(cell, scenario, seed)
        self.cell = cell
        self.lighting = load_lighting(lighting) if isinstance(lighting, str) else lighting
        self.seed = seed
        self.noise = noise
        self.camera = PinholeCamera.from_spec(cell.camera, distortion)
        self.kin = arm_kinematics(cell.robot)
        self.dt = 1.0 / cell.sim_rate_hz  # [s]
        self.time = 0.0  # simulated [s]
        self._rng = np.random.default_rng(seed + 7919)
        self.client = p.connect(p.DIRECT)
        c = self.client
        p.setTimeStep(self.dt, physicsClientId=c)
        p.setGravity(0, 0, -9.81, physicsClientId=c)
        p.setPhysicsEngineParameter(numSolverIterations=cell.solver_iterations, deterministicOverlappingPairs=1,
                                    solverResidualThreshold=SOLVER_RESIDUAL_THRESHOLD, physicsClientId=c)
        self.table = self._static_box(cell.table.center, cell.table.size, cell.table_thickness,
                                      -cell.table_thickness, cell.table_rgba)
        self.pads: dict[str, int] = {}
        for name, pad in cell.pads.items():
            rgba = list(cell.colors[name])
            rgba[:3] = [v * cell.pad_color_scale for v in rgba[:3]]
            self.pads[name] = self._static_box(pad.area.center, pad.area.size, cell.pad_thickness, 0.0, rgba)
        robot = cell.robot
        if robot.package_dirs:
            p.setAdditionalSearchPath(str(robot.package_dirs[-1]), physicsClientId=c)
        T_base = robot.T_base_to_cell()
        base_quat = p.getQuaternionFromEuler([0.0, 0.0, math.atan2(T_base[1, 0], T_base[0, 0])])
        self.robot = p.loadURDF(str(robot.urdf), basePosition=T_base[:3, 3].tolist(), baseOrientation=base_quat,
                                useFixedBase=True, flags=p.URDF_USE_INERTIA_FROM_FILE, physicsClientId=c)
        self.joint_index: dict[str, int] = {}
        self.link_index: dict[str, int] = {p.getBodyInfo(self.robot, physicsClientId=c)[0].decode(): -1}
        for j in range(p.getNumJoints(self.robot, physicsClientId=c)):
            info = p.getJointInfo(self.robot, j, physicsClientId=c)
            self.joint_index[info[1].decode()] = j
            self.link_index[info[12].decode()] = j
            p.changeDynamics(self.robot, j, linearDamping=0, angularDamping=0, physicsClientId=c)
        self._mounts = self._frame_mounts()
        self.arm_ids = [self.joint_index[n] for n in robot.arm_joints]
        self.cubes: list[SimCube] = []
        self.tool: SimTool = make_tool(self)
        self.set_arm(np.array(robot.home))
        self.obstacles: list[int] = []  # bodies added by add_obstacle
        self.mats: list[int] = []  # flat container mats added by add_container (a teaching scene's)
        self._queue: list[CubePlacement] = []
        self.scenario = scenario
        self.layout = layout  # a teaching scene's containers and assignment (ground truth: scoring only)
        if layout is not None:
            from wsort.sim.teach_scene import CONTAINER_RGBA

            for box in layout.containers:
                self.add_container(box, CONTAINER_RGBA)
        self.containers: dict[str, list[int]] = {}  # container name -> its wall bodies
        self.pile_draw: int | None = None  # a pile scenario: the draw the pile kept (wsort.sim.pile)
        if scenario is not None:
            for name in scenario.containers:
                self.containers[name] = create_container(c, cell.containers[name])
            if scenario.mode == "pile":
                from wsort.sim.pile import drop_pile

                drop_pile(self, scenario, seed, cubes)
                return
            todo = list(layout.sort) if layout is not None else placements(cell, scenario, seed, cubes)
            if scenario.mode == "sequential":
                self._queue = todo[1:]
                todo = todo[:1]
            for pl in todo:
                self.spawn_cube(pl)
            self.step(SETTLE_STEPS)

    # ------------------------------------------------------------------ building
    def _static_box(self, center_xy: Sequence[float], size_xy: Sequence[float], thickness: float, z_bottom: float,
                    rgba: Sequence[float]) -> int:
        c = self.client
        half = [size_xy[0] / 2, size_xy[1] / 2, thickness / 2]
        col = p.createCollisionShape(p.GEOM_BOX, halfExtents=half, physicsClientId=c)
        vis = p.createVisualShape(p.GEOM_BOX, halfExtents=half, rgbaColor=list(rgba), physicsClientId=c)
        return p.createMultiBody(0, col, vis, [center_xy[0], center_xy[1], z_bottom + thickness / 2],
                                 physicsClientId=c)

    def spawn_cube(self, pl: CubePlacement) -> SimCube:
        """Put an object of ``pl.kind`` at ``pl``: resting on the table, or with its centre at ``pl.z`` [m]."""
        kind = self.cell.kind(pl.kind)
        orn = p.getQuaternionFromEuler([0, 0, pl.yaw])
        z = kind.height / 2 if pl.z is None else pl.z
        body = create_object(self.client, kind, self.cell.colors[pl.color], [pl.x, pl.y, z], orn)
        cube = SimCube(body, pl.color, pl, None if pl.kind == "cube" else kind)
        self.cubes.append(cube)
        return cube

    def object_kind(self, cube: SimCube) -> ObjectKind:
        """The kind of an object of the world."""
        return self.cell.kind("cube") if cube.kind is None else cube.kind

    def remove_cube(self, cube: SimCube) -> None:
        """Take a cube off the table (a person removing it)."""
        p.removeBody(cube.body, physicsClientId=self.client)
        self.cubes.remove(cube)

    def set_cube_friction(self, cube: SimCube, lateral_friction: float | None = None) -> None:
        """Change a cube's lateral friction (``None``: back to the cell's, with its friction anchor); fault
        injection only. The anchor goes with a changed friction: anchored contact points would still hold."""
        mu = self.cell.cube.lateral_friction if lateral_friction is None else lateral_friction
        p.changeDynamics(cube.body, -1, lateralFriction=mu, frictionAnchor=1 if lateral_friction is None else 0,
                         physicsClientId=self.client)

    def set_tool_collision(self, cube: SimCube, enabled: bool) -> None:
        """Let a cube pass through the tool's links (``enabled=False``) or collide with them again (fault
        injection only: a cube slipping out of the fingers, whose contacts friction anchors would otherwise keep)."""
        for link in self.tool.links:
            p.setCollisionFilterPair(self.robot, cube.body, self.link_index[link], -1, int(enabled),
                                     physicsClientId=self.client)

    def tool_clearance(self, cube: SimCube, within: float = 0.01) -> float:
        """Ground truth: the smallest distance [m] between a cube and the tool's links, capped at ``within``."""
        d = within
        for link in self.tool.links:
            for cp in p.getClosestPoints(self.robot, cube.body, within, linkIndexA=self.link_index[link],
                                         physicsClientId=self.client):
                d = min(d, float(cp[8]))
        return d

    def move_cube(self, cube: SimCube, x: float, y: float) -> None:
        """Put a cube elsewhere on the table, at rest, keeping its yaw (a push; fault injection only)."""
        _, orn = p.getBasePositionAndOrientation(cube.body, physicsClientId=self.client)
        p.resetBasePositionAndOrientation(cube.body, [x, y, self.object_kind(cube).height / 2], orn,
                                          physicsClientId=self.client)
        p.resetBaseVelocity(cube.body, [0, 0, 0], [0, 0, 0], physicsClientId=self.client)

    def cube_speed(self, cube: SimCube) -> float:
        """Ground truth: a cube's linear speed [m/s] (scoring, tests and fault injection only)."""
        v, _ = p.getBaseVelocity(cube.body, physicsClientId=self.client)
        return float(np.linalg.norm(v))

    def object_contacts(self) -> list[tuple[str, str]]:
        """Ground truth: pairs of cubes in contact after the last step, by :meth:`body_name` (scoring only)."""
        out = []
        for i, a in enumerate(self.cubes):
            for cp in p.getContactPoints(bodyA=a.body, physicsClientId=self.client):
                other = cp[2]
                if any(other == b.body for b in self.cubes[i + 1:]):
                    out.append((self.body_name(a.body), self.body_name(other)))
        return sorted(set(out))

    def add_obstacle(self, center: Sequence[float], size: Sequence[float], rgba: Sequence[float] = (0.5, 0.5, 0.5, 1)) -> int:
        """A static box obstacle [m] (for tests of re-planning)."""
        c = self.client
        half = [s / 2 for s in size]
        col = p.createCollisionShape(p.GEOM_BOX, halfExtents=half, physicsClientId=c)
        vis = p.createVisualShape(p.GEOM_BOX, halfExtents=half, rgbaColor=list(rgba), physicsClientId=c)
        body = p.createMultiBody(0, col, vis, list(center), physicsClientId=c)
        self.obstacles.append(body)
        return body

    # ------------------------------------------------------------------ state
    def set_arm(self, q: np.ndarray) -> None:
        """Teleport the arm to ``q`` [rad] at rest and hold it there (set-up only, never during a task)."""
        for j, v in zip(self.arm_ids, q, strict=True):
            p.resetJointState(self.robot, j, float(v), 0.0, physicsClientId=self.client)
        self.command_arm(q, np.zeros(len(q)))

    def command_arm(self, q: np.ndarray, qd: np.ndarray) -> None:
        """Position-control set point of the arm joints: positions [rad] and feed-forward velocities [rad/s]."""
        n = len(self.arm_ids)
        p.setJointMotorControlArray(self.robot, self.arm_ids, p.POSITION_CONTROL, targetPositions=list(map(float, q)),
                                    targetVelocities=list(map(float, qd)), forces=[ARM_FORCE] * n,
                                    positionGains=[ARM_POSITION_GAIN] * n, velocityGains=[ARM_VELOCITY_GAIN] * n,
                                    physicsClientId=self.client)

    def set_solver_iterations(self, iterations: int) -> None:
        """Constraint-solver iterations per step (more while the tool holds an object: see cell.yaml)."""
        p.setPhysicsEngineParameter(numSolverIterations=iterations, physicsClientId=self.client)

    def set_gripper(self, gap: float, instant: bool = False) -> None:
        """Command a two-finger tool's pad-to-pad opening [m] (a suction cup: releases)."""
        self.tool.set(gap, instant)

    @property
    def gripper_gap(self) -> float:
        """The tool's commanded state as logged: the opening [m] of a gripper, 1/0 for a cup's vacuum."""
        return self.tool.log_value

    @property
    def closed_gap(self) -> float:
        """Pad-to-pad opening [m] of the fully closed gripper (0 for a suction cup)."""
        return self.tool.closed_gap

    def finger_gap(self) -> float:
        """Measured pad-to-pad opening [m] (0 for a suction cup)."""
        return self.tool.gap()

    def object_bodies(self) -> list[int]:
        """The bodies of the objects on the table (what a tool may hold)."""
        return [c.body for c in self.cubes]

    def link_name(self, joint: int) -> str:
        """The name of the link that joint index ``joint`` moves."""
        return p.getJointInfo(self.robot, joint, physicsClientId=self.client)[12].decode()

    def arm_q(self) -> np.ndarray:
        """Measured arm joint positions [rad]."""
        states = p.getJointStates(self.robot, self.arm_ids, physicsClientId=self.client)
        return np.array([s[0] for s in states])

    def arm_qd(self) -> np.ndarray:
        """Measured arm joint velocities [rad/s]."""
        states = p.getJointStates(self.robot, self.arm_ids, physicsClientId=self.client)
        return np.array([s[1] for s in states])

    def step(self, n: int = 1) -> None:
        for _ in range(n):
            self.tool.before_step()
            p.stepSimulation(physicsClientId=self.client)
            self.time += self.dt
        if self._queue:
            self._release_next()

    def _release_next(self) -> None:
        """Sequential scenarios: the next cube appears once the previous one has left the recognition area."""
        last = self.cubes[-1]
        (x, y, _), _ = p.getBasePositionAndOrientation(last.body, physicsClientId=self.client)
        if not self.cell.recognition_area.contains(x, y, -self.cell.cube.edge / 2):
            self.spawn_cube(self._queue.pop(0))

    @property
    def pending_placements(self) -> tuple[CubePlacement, ...]:
        """Cubes of a sequential scenario not yet on the table (scoring only)."""
        return tuple(self._queue)

    @property
    def pending(self) -> int:
        """Cubes of a sequential scenario not yet on the table."""
        return len(self._queue)

    def cube_pose(self, cube: SimCube) -> tuple[np.ndarray, float]:
        """Ground-truth centre [m] and yaw [rad] of a cube (scoring and tests only)."""
        pos, orn = p.getBasePositionAndOrientation(cube.body, physicsClientId=self.client)
        yaw = p.getEulerFromQuaternion(orn)[2]
        return np.array(pos), yaw

    def _frame_mounts(self) -> dict[str, tuple[str, np.ndarray]]:
        """Frames robot.yaml mounts on links (a tool frame, a camera): name -> (parent link, T_frame_to_parent)."""
        out = {}
        r = self.cell.robot.file
        mounts: list[tuple[str, Any]] = [(r.tool_frame, r.tool_mount)]
        if r.cameras.wrist.parent is not None:
            from wsort.robots.model import CAMERA_FRAME

            mounts.append((CAMERA_FRAME, r.cameras.wrist))
        for name, m in mounts:
            if m is None:
                continue
            T = np.eye(4)
            T[:3, :3] = np.array(p.getMatrixFromQuaternion(p.getQuaternionFromEuler(list(m.rpy)))).reshape(3, 3)
            T[:3, 3] = m.xyz
            out[name] = (str(m.parent), T)
        return out

    def link_pose(self, link: str) -> np.ndarray:
        """Ground-truth T_link_to_cell [m] of a robot link (URDF link frame) or mounted frame, shape (4, 4)."""
        if link in self._mounts:
            parent, T_frame_to_parent = self._mounts[link]
            return self.link_pose(parent) @ T_frame_to_parent
        if link not in self.link_index:
            raise ValueError(f"unknown robot link {link!r}; links: {', '.join(self.link_index)}")
        i = self.link_index[link]
        if i < 0:
            pos, orn = p.getBasePositionAndOrientation(self.robot, physicsClientId=self.client)
        else:
            pos, orn = p.getLinkState(self.robot, i, computeForwardKinematics=True, physicsClientId=self.client)[4:6]
        T = np.eye(4)
        T[:3, :3] = np.array(p.getMatrixFromQuaternion(orn)).reshape(3, 3)
        T[:3, 3] = pos
        return T

    def body_pose(self, body: int) -> np.ndarray:
        """Ground-truth T_body_to_base [m] of a body's base, shape (4, 4)."""
        pos, orn = p.getBasePositionAndOrientation(body, physicsClientId=self.client)
        T = np.eye(4)
        T[:3, :3] = np.array(p.getMatrixFromQuaternion(orn)).reshape(3, 3)
        T[:3, 3] = pos
        return T

    def body_name(self, body: int) -> str:
        """``robot``, ``table``, ``pad:<color>``, ``cube:<i>`` (index in :attr:`cubes`, any kind of object),
        ``container:<name>``, ``obstacle:<i>``."""
        if body == self.robot:
            return "robot"
        if body == self.table:
            return "table"
        for color, pad in self.pads.items():
            if body == pad:
                return f"pad:{color}"
        for i, cube in enumerate(self.cubes):
            if body == cube.body:
                return f"cube:{i}"
        for name, walls in self.containers.items():
            if body in walls:
                return f"container:{name}"
        if body in self.obstacles:
            return f"obstacle:{self.obstacles.index(body)}"
        if body in self.mats:
            return f"mat:{self.mats.index(body)}"
        return f"body:{body}"

    def robot_contacts(self) -> list[tuple[str, str, float]]:
        """Ground truth: contacts of the robot after the last step (scoring and tests only).

        Returns:
            (robot link name, other body name, normal force [N]) per contact point, the other body's
            name as :meth:`body_name` gives it (``robot`` for a self-contact).
        """
        names = {i: n for n, i in self.link_index.items()}
        out = []
        for cp in p.getContactPoints(bodyA=self.robot, physicsClientId=self.client):
            out.append((names[cp[3]], self.body_name(cp[2]), float(cp[9])))
        return out

    def ground_truth(self) -> tuple[CubeTruth, ...]:
        out = []
        for cube in self.cubes:
            pos, yaw = self.cube_pose(cube)
            out.append(CubeTruth(cube.color, (float(pos[0]), float(pos[1]), float(pos[2])), yaw % (math.pi / 2)))
        return tuple(out)

    # ------------------------------------------------------------------ cameras
    def capture_configuration(self) -> np.ndarray:
        """The arm configuration of the capture pose (IK, closest to home)."""
        return capture_configuration(self.cell, self.kin)

    def render(self, T_camera_to_base: np.ndarray, camera: PinholeCamera,
               clip: tuple[float, float] | None = None) -> np.ndarray:
        """Render an RGB image (H, W, 3) uint8 with the TinyRenderer from an optical-frame pose (``clip``: the
        near and far planes [m], default the wrist camera's)."""
        # OpenGL's camera looks along its -z with +y up: the optical frame turned half a turn about x
        T_gl_to_base = T_camera_to_base @ np.diag([1.0, -1.0, -1.0, 1.0])
        view = np.linalg.inv(T_gl_to_base).flatten(order="F").tolist()
        near, far = clip if clip is not None else (self.cell.camera.near, self.cell.camera.far)
        proj = p.computeProjectionMatrixFOV(camera.vfov_deg, camera.width / camera.height, near, far)
        L = self.lighting
        d = np.array(L.direction) / np.linalg.norm(L.direction)
        _, _, rgba, _, _ = p.getCameraImage(
            camera.width, camera.height, view, proj, lightDirection=d.tolist(), lightColor=list(L.color),
            lightDistance=2.0, shadow=0, lightAmbientCoeff=L.ambient, lightDiffuseCoeff=L.diffuse,
            lightSpecularCoeff=L.specular, renderer=p.ER_TINY_RENDERER, flags=p.ER_NO_SEGMENTATION_MASK,
            physicsClientId=self.client)
        return np.asarray(rgba, dtype=np.uint8).reshape(camera.height, camera.width, 4)[:, :, :3].copy()

    def capture(self) -> Frame:
        """What the wrist camera sees now (with the lens distortion and noise of this world)."""
        q = self.arm_q()
        T_cam = self.kin.T_camera_to_base(q)
        ideal = PinholeCamera(self.camera.width, self.camera.height, self.camera.K)
        image = self.camera.distort_image(self.render(T_cam, ideal))
        if self.noise > 0:
            noisy = image.astype(np.float64) + self._rng.normal(0.0, self.noise, image.shape)
            image = np.clip(np.rint(noisy), 0, 255).astype(np.uint8)
        return Frame(image=image, camera=self.camera, T_camera_to_base=T_cam, T_tool_to_base=self.kin.T_tool_to_base(q),
                     q=q, lighting=self.lighting.name, scenario=self.scenario.name if self.scenario else None,
                     seed=self.seed, truth=self.ground_truth(), source="simulation")

    @property
    def scene_camera(self) -> PinholeCamera:
        """The intrinsics of the cell's fixed scene camera.

        Raises:
            ConfigError: The cell has no ``scene_camera``.
        """
        from wsort.errors import ConfigError

        if self.cell.scene_camera is None:
            raise ConfigError(self.cell.source, "scene_camera", "missing: the cell has no fixed scene camera")
        return PinholeCamera.from_spec(self.cell.scene_camera.camera)

    def capture_scene(self) -> Frame:
        """What the fixed scene camera sees now (its design pose; with this world's pixel noise)."""
        cam = self.scene_camera
        spec = self.cell.scene_camera
        assert spec is not None  # scene_camera raised otherwise
        T_cam = spec.T_camera_to_cell()
        image = self.render(T_cam, cam, (spec.camera.near, spec.camera.far))
        if self.noise > 0:
            noisy = image.astype(np.float64) + self._rng.normal(0.0, self.noise, image.shape)
            image = np.clip(np.rint(noisy), 0, 255).astype(np.uint8)
        return Frame(image=image, camera=cam, T_camera_to_base=T_cam, q=self.arm_q(), lighting=self.lighting.name,
                     scenario=self.scenario.name if self.scenario else None, seed=self.seed,
                     truth=self.ground_truth(), source="simulation scene camera")

    def add_container(self, area: Any, rgba: Sequence[float]) -> int:
        """A flat container mat [m] (a :class:`~wsort.config.Box2D`, as thick as a pad) on the table."""
        body = self._static_box(area.center, area.size, self.cell.pad_thickness, 0.0, rgba)
        self.mats.append(body)
        return body

    def render_scene(self, width: int = 640, height: int = 480) -> np.ndarray:
        """A fixed scene camera's view of the whole cell (for videos)."""
        eye, target = np.array([0.75, -0.55, 0.65]), np.array([0.15, 0.0, 0.05])
        z = eye - target
        z /= np.linalg.norm(z)
        x = np.cross([0.0, 0.0, 1.0], z)
        x /= np.linalg.norm(x)
        y = np.cross(z, x)
        T_gl = np.eye(4)
        T_gl[:3, 0], T_gl[:3, 1], T_gl[:3, 2], T_gl[:3, 3] = x, y, z, eye
        f = (width / 2) / math.tan(math.radians(25))
        cam = PinholeCamera(width, height, np.array([[f, 0, width / 2], [0, f, height / 2], [0, 0, 1]]))
        return self.render(T_gl @ np.diag([1.0, -1.0, -1.0, 1.0]), cam)

    def close(self) -> None:
        if p.isConnected(self.client):
            p.disconnect(self.client)

    def __enter__(self) -> SimWorld:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
