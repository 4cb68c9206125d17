"""The demo view of the cell: the arm drawn from its URDF, joined at its joints, framed whole with the cell.

The physics world is not touched: a second, display-only PyBullet client holds a copy of the robot (the same
URDF) and of every other body (table, pads, cubes, obstacles, as their visual shapes), synced from the physics
world before each render. A URDF's visual shapes are often a link's middle part only (the wx250s's boxes stop
2-3 cm short of each joint, so the arm looks like floating boxes). The view adds, per link, *connectors*: a
bar from the link's frame to each joint it carries (through frame-only links joined by fixed joints), as thick
as the link's largest shape, and a hub along each revolute joint's axis. Where the shapes already reach a
joint (meshes, e.g. the Panda's) nothing is added.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np

from wsort.sim._pybullet import p
from wsort.sim.urdf_geometry import Joint, RobotGeometry, Shape, covers, load_robot_geometry, thickness
from wsort.sim.world import SimWorld

VIEW_AZIMUTH_DEG = -38.0  # direction from the scene's centre to the eye, from the cell's +x toward +y
VIEW_ELEVATION_DEG = 28.0  # above the table plane
VIEW_HFOV_DEG = 50.0  # horizontal field of view
VIEW_MARGIN = 0.06  # [m] kept around the framed points (the arm's shapes around its link origins)
FRAME_FILL = 0.92  # the framed points span at most this fraction of the image (half-width from the centre)
CONNECTOR_SCALE = 0.85  # a connector's thickness / its link's
HUB_SCALE = 1.15
RAIL_SCALE = 0.8  # a prismatic joint's rail: its thickness / the slide's  # a revolute joint's hub: its diameter / the thicker of its two links
MIN_CONNECTOR = 0.004  # [m] shorter connectors are not drawn
DARK = (0.16, 0.16, 0.17, 1.0)


@dataclass(frozen=True)
class Connector:
    """A shape drawn with a link: ``T_shape_to_link``, box size (x along the bar) or hub (radius, length)."""

    link: str
    shape: Shape


def connectors(geom: RobotGeometry) -> list[Connector]:
    """The bars and hubs that join each link's primitive shapes to its joints (none for mesh links)."""
    children: dict[str, list[Joint]] = {}
    for j in geom.joints:
        children.setdefault(j.parent, []).append(j)
    out: list[Connector] = []
    rails: set[tuple[float, ...]] = set()

    def targets(link: str, T: np.ndarray) -> Iterable[tuple[np.ndarray, Joint, str]]:
        """Joint origins (in the starting link's frame) reached from ``link`` through fixed frame-only links."""
        for j in children.get(link, []):
            Tj = T @ j.T_child_to_parent
            if j.kind == "fixed" and not geom.links.get(j.child):
                yield from targets(j.child, Tj)
            else:
                yield Tj, j, j.child

    for link, shapes in geom.links.items():
        if not shapes or any(s.kind == "mesh" for s in shapes):
            continue
        rgba = shapes[0].rgba
        for Tj, j, child in targets(link, np.eye(4)):
            end = Tj[:3, 3]
            length = float(np.linalg.norm(end))
            if length >= MIN_CONNECTOR and not all(covers(shapes, end * s) for s in np.linspace(0, 1, 9)):
                d = end / length
                w = CONNECTOR_SCALE * (thickness(shapes, d) or 0.02)
                out.append(Connector(link, Shape("box", (length, w, w), _frame_along(d, end / 2), rgba)))
            axis = Tj[:3, :3] @ np.asarray(j.axis)
            if j.kind in ("revolute", "continuous") and (length < MIN_CONNECTOR or abs(axis @ end) < 0.9 * length):
                # a hinge across its link (a roll or turn about the link's own direction gets none)
                kids = geom.links.get(child, [])
                t = min(thickness(shapes, axis) or 0.02, thickness(kids, axis) or 0.02)
                hub = Shape("cylinder", (HUB_SCALE * t / 2, HUB_SCALE * t), _frame_along(axis, end, along=2), DARK)
                out.append(Connector(link, hub))
            if j.kind == "prismatic":  # the rail a slide runs on (one per place and axis: fingers share it)
                reach = max(abs(j.limits[0]), abs(j.limits[1]))
                key = (*np.round(end, 4), *np.round(np.abs(axis), 3))
                t = thickness(shapes, axis) or 0.02
                if reach > 0 and key not in rails:
                    rails.add(key)
                    kids = geom.links.get(child, [])
                    w = RAIL_SCALE * (thickness(kids, axis) or t)
                    out.append(Connector(link, Shape("box", (2 * reach + w, w, w), _frame_along(axis, end), DARK)))
    return out


def _frame_along(d: np.ndarray, origin: np.ndarray, along: int = 0) -> np.ndarray:
    """A frame at ``origin`` whose axis ``along`` (0: x, 2: z) is the unit vector ``d``."""
    d = np.asarray(d, dtype=float) / np.linalg.norm(d)
    helper = np.array([0.0, 0.0, 1.0]) if abs(d[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    a = np.cross(helper, d)
    a /= np.linalg.norm(a)
    b = np.cross(d, a)
    T = np.eye(4)
    cols = [d, a, b] if along == 0 else [a, b, d]
    T[:3, 0], T[:3, 1], T[:3, 2] = cols
    T[:3, 3] = origin
    return T


def position_quaternion(T: np.ndarray) -> tuple[list[float], list[float]]:
    """Position and PyBullet quaternion (x, y, z, w) of a 4x4 transform."""
    R = T[:3, :3]
    w = math.sqrt(max(0.0, 1.0 + R[0, 0] + R[1, 1] + R[2, 2])) / 2
    if w > 1e-6:
        q = [(R[2, 1] - R[1, 2]) / (4 * w), (R[0, 2] - R[2, 0]) / (4 * w), (R[1, 0] - R[0, 1]) / (4 * w), w]
    else:  # a half turn: take the largest diagonal
        i = int(np.argmax(np.diag(R)))
        j, k = (i + 1) % 3, (i + 2) % 3
        s = math.sqrt(max(0.0, 1.0 + R[i, i] - R[j, j] - R[k, k])) * 2
        q = [0.0, 0.0, 0.0, (R[k, j] - R[j, k]) / s]
        q[i], q[j], q[k] = s / 4, (R[j, i] + R[i, j]) / s, (R[k, i] + R[i, k]) / s
    return T[:3, 3].tolist(), q


def _matrix(pos: Sequence[float], orn: Sequence[float]) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = np.array(p.getMatrixFromQuaternion(orn)).reshape(3, 3)
    T[:3, 3] = pos
    return T


def frame_camera(points: np.ndarray, azimuth_deg: float = VIEW_AZIMUTH_DEG, elevation_deg: float = VIEW_ELEVATION_DEG,
                 hfov_deg: float = VIEW_HFOV_DEG, aspect: float = 4 / 3, fill: float = FRAME_FILL) -> np.ndarray:
    """T_camera_to_cell (optical frame: z forward, x right, y down) of a camera looking from the given azimuth
    and elevation whose view holds every point (N, 3) [m], each within ``fill`` of the half-image from its centre.

    For a point at offset r from the view's target, right/up components x = r·e_x, y = r·e_y and depth
    z = D - r·d (d: unit vector from the target to the eye, D: the eye's distance), the point is in view when
    |x| <= k_x z and |y| <= k_y z, k = fill · tan(fov / 2); so D >= max(|x| / k_x, |y| / k_y) + r·d. The target
    is then moved to centre the points' projection and D recomputed.
    """
    az, el = math.radians(azimuth_deg), math.radians(elevation_deg)
    d = np.array([math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), math.sin(el)])
    ex = np.cross([0.0, 0.0, 1.0], d)
    ex /= np.linalg.norm(ex)
    ey = np.cross(d, ex)  # image up
    kx = fill * math.tan(math.radians(hfov_deg) / 2)
    ky = fill * math.tan(math.radians(hfov_deg) / 2) / aspect
    target = points.mean(axis=0)
    dist = 1.0
    for _ in range(4):
        r = points - target
        x, y, along = r @ ex, r @ ey, r @ d
        dist = float(np.max(np.maximum(np.abs(x) / kx, np.abs(y) / ky) + along))
        z = dist - along
        u, v = x / z, y / z  # normalised image coordinates: shift the target to centre them
        zc = float(np.median(z))
        target = target + ex * zc * (u.max() + u.min()) / 2 + ey * zc * (v.max() + v.min()) / 2
    eye = target + d * dist
    T = np.eye(4)
    T[:3, 0], T[:3, 1], T[:3, 2], T[:3, 3] = ex, -ey, -d, eye
    return T


class SceneView:
    """Renders the world as the demo shows it.

    Args:
        world: The physics world to show (read only).
        width, height: Image size [px].
        configurations: Arm configurations [rad] the view must frame whole (default: home and the capture pose).
    """

    def __init__(self, world: SimWorld, width: int = 640, height: int = 480,
                 configurations: Sequence[np.ndarray] | None = None) -> None:
        from wsort.camera import PinholeCamera

        self.world = world
        self.width, self.height = width, height
        robot = world.cell.robot
        self.client = c = p.connect(p.DIRECT)
        if robot.package_dirs:
            p.setAdditionalSearchPath(str(robot.package_dirs[-1]), physicsClientId=c)
        pos, orn = p.getBasePositionAndOrientation(world.robot, physicsClientId=world.client)
        self.robot = p.loadURDF(str(robot.urdf), basePosition=pos, baseOrientation=orn, useFixedBase=True, physicsClientId=c)
        n = p.getNumJoints(self.robot, physicsClientId=c)
        self._joints = [j for j in range(n) if p.getJointInfo(world.robot, j, physicsClientId=world.client)[2] != p.JOINT_FIXED]
        self._links = {p.getJointInfo(self.robot, j, physicsClientId=c)[12].decode(): j for j in range(n)}
        self._connectors: list[tuple[int, np.ndarray, int]] = []  # (link index, T_shape_to_link, body)
        for con in connectors(load_robot_geometry(robot.urdf, robot.package_dirs)):
            body = self._visual_body(con.shape)
            self._connectors.append((self._links.get(con.link, -1), con.shape.T_shape_to_link, body))
        self._mirrors: dict[int, int] = {}  # physics body -> display body
        f = (width / 2) / math.tan(math.radians(VIEW_HFOV_DEG) / 2)
        self.camera = PinholeCamera(width, height, np.array([[f, 0, width / 2], [0, f, height / 2], [0, 0, 1]]))
        qs = list(configurations) if configurations is not None else [np.array(robot.home), world.capture_configuration()]
        self.T_camera_to_cell = frame_camera(self._framing_points(qs), aspect=width / height)
        self.sync()

    # ------------------------------------------------------------------ building
    def _visual_body(self, shape: Shape) -> int:
        c = self.client
        if shape.kind == "box":
            vis = p.createVisualShape(p.GEOM_BOX, halfExtents=[s / 2 for s in shape.size], rgbaColor=list(shape.rgba),
                                      physicsClientId=c)
        else:
            vis = p.createVisualShape(p.GEOM_CYLINDER, radius=shape.size[0], length=shape.size[1],
                                      rgbaColor=list(shape.rgba), physicsClientId=c)
        return p.createMultiBody(0, -1, vis, physicsClientId=c)

    def _mirror(self, body: int) -> int | None:
        """A display copy of a physics body made of its visual shapes (a box, a cube, a pad)."""
        w, c = self.world, self.client
        data = p.getVisualShapeData(body, physicsClientId=w.client)
        shapes, frames, orns = [], [], []
        for d in data:
            if d[1] != -1:
                continue
            kind, dims, rgba = d[2], d[3], list(d[7])
            if kind == p.GEOM_BOX:
                vis = p.createVisualShape(p.GEOM_BOX, halfExtents=[v / 2 for v in dims], rgbaColor=rgba, physicsClientId=c)
            elif kind == p.GEOM_SPHERE:
                vis = p.createVisualShape(p.GEOM_SPHERE, radius=dims[0], rgbaColor=rgba, physicsClientId=c)
            elif kind == p.GEOM_CYLINDER:
                vis = p.createVisualShape(p.GEOM_CYLINDER, radius=dims[1], length=dims[0], rgbaColor=rgba, physicsClientId=c)
            elif kind == p.GEOM_MESH and d[4]:
                vis = p.createVisualShape(p.GEOM_MESH, fileName=d[4].decode(), meshScale=list(dims), rgbaColor=rgba,
                                          physicsClientId=c)
            else:
                continue
            shapes.append(vis)
            frames.append(list(d[5]))
            orns.append(list(d[6]))
        if not shapes:
            return None
        if len(shapes) == 1 and not any(frames[0]):
            return p.createMultiBody(0, -1, shapes[0], physicsClientId=c)
        return p.createMultiBody(0, -1, -1, linkMasses=[0] * len(shapes), linkCollisionShapeIndices=[-1] * len(shapes),
                                 linkVisualShapeIndices=shapes, linkPositions=frames, linkOrientations=orns,
                                 linkInertialFramePositions=[[0, 0, 0]] * len(shapes),
                                 linkInertialFrameOrientations=[[0, 0, 0, 1]] * len(shapes),
                                 linkParentIndices=[0] * len(shapes), linkJointTypes=[p.JOINT_FIXED] * len(shapes),
                                 linkJointAxis=[[0, 0, 1]] * len(shapes), physicsClientId=c)

    def _framing_points(self, qs: Sequence[np.ndarray]) -> np.ndarray:
        """The recognition area, the pads, the robot's footprint, and its link origins (with a margin around
        them) at ``qs``."""
        cell = self.world.cell
        boxes = [cell.recognition_area, *(pad.area for pad in cell.pads.values())]
        pts = [(x, y, 0.0) for b in boxes for x in b.x for y in b.y]
        fp = cell.robot.file.footprint
        if fp is not None:
            pts += [(x, y, 0.0) for x in fp.x for y in fp.y]
        for q in qs:
            for j, v in zip(self.world.arm_ids, q, strict=True):
                p.resetJointState(self.robot, j, float(v), physicsClientId=self.client)
            for s in p.getLinkStates(self.robot, list(self._links.values()), computeForwardKinematics=True,
                                     physicsClientId=self.client):
                o = np.asarray(s[4])
                pts += [tuple(o + VIEW_MARGIN * np.asarray(e)) for e in
                        ((1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1))]
        return np.asarray(pts, dtype=float)

    # ------------------------------------------------------------------ per frame
    def sync(self) -> None:
        """Copy the joint positions and every other body's pose from the physics world."""
        w, c = self.world, self.client
        states = p.getJointStates(w.robot, self._joints, physicsClientId=w.client)
        for j, s in zip(self._joints, states, strict=True):
            p.resetJointState(self.robot, j, s[0], physicsClientId=c)
        if self._connectors:
            idx = sorted({i for i, _, _ in self._connectors if i >= 0})
            link_T = {i: _matrix(*s[4:6]) for i, s in zip(idx, p.getLinkStates(
                self.robot, idx, computeForwardKinematics=True, physicsClientId=c), strict=True)}
            base = _matrix(*p.getBasePositionAndOrientation(self.robot, physicsClientId=c))
            for i, T_shape, body in self._connectors:
                pos, orn = position_quaternion(link_T.get(i, base) @ T_shape)
                p.resetBasePositionAndOrientation(body, pos, orn, physicsClientId=c)
        bodies = {p.getBodyUniqueId(i, physicsClientId=w.client) for i in range(p.getNumBodies(physicsClientId=w.client))}
        bodies.discard(w.robot)
        for gone in set(self._mirrors) - bodies:
            p.removeBody(self._mirrors.pop(gone), physicsClientId=c)
        for b in bodies:
            if b not in self._mirrors:
                m = self._mirror(b)
                self._mirrors[b] = -1 if m is None else m
            if self._mirrors[b] >= 0:
                pos, orn = p.getBasePositionAndOrientation(b, physicsClientId=w.client)
                p.resetBasePositionAndOrientation(self._mirrors[b], pos, orn, physicsClientId=c)

    def render(self) -> np.ndarray:
        """The view now: RGB (height, width, 3) uint8 (synced first)."""
        self.sync()
        T_gl = self.T_camera_to_cell @ np.diag([1.0, -1.0, -1.0, 1.0])  # OpenGL camera: -z forward, +y up
        view = np.linalg.inv(T_gl).flatten(order="F").tolist()
        proj = p.computeProjectionMatrixFOV(self.camera.vfov_deg, self.width / self.height, 0.02, 5.0)
        L = self.world.lighting
        d = np.array(L.direction) / np.linalg.norm(L.direction)
        _, _, rgba, _, _ = p.getCameraImage(
            self.width, self.height, view, proj, lightDirection=d.tolist(), lightColor=list(L.color), lightDistance=2.0,
            shadow=1, lightAmbientCoeff=L.ambient, lightDiffuseCoeff=L.diffuse, lightSpecularCoeff=L.specular,
            renderer=p.ER_TINY_RENDERER, flags=p.ER_NO_SEGMENTATION_MASK, physicsClientId=self.client)
        return np.asarray(rgba, dtype=np.uint8).reshape(self.height, self.width, 4)[:, :, :3].copy()

    def project(self, points: np.ndarray) -> np.ndarray:
        """Pixel coordinates (N, 2) of cell points (N, 3) [m] in this view (OpenCV convention)."""
        T = np.linalg.inv(self.T_camera_to_cell)
        pc = (T[:3, :3] @ np.asarray(points, dtype=float).T).T + T[:3, 3]
        uv = (self.camera.K @ pc.T).T
        return uv[:, :2] / uv[:, 2:3]

    def close(self) -> None:
        if p.isConnected(self.client):
            p.disconnect(self.client)


__all__ = ["Connector", "SceneView", "connectors", "frame_camera", "position_quaternion"]
