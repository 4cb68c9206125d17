"""A photo-like test set drawn with OpenCV and numpy, not with the simulator's TinyRenderer.

Each scene is a pinhole camera looking straight down at a table (640x480, 60 deg horizontal field of
view, image up = +x, image left = +y, like the capture pose) with 2 cm cubes in the recognition area, and
whatever a real first photo holds: a textured or coloured table (grey, white, wood, a green cutting mat),
light gradients and vignetting, the arm's soft shadow, cube drop shadows, specular highlights, sponge
speckle, sensor noise, motion blur and JPEG; distractors of the cubes' hues (a red pen, green tape, a
blue bottle cap, a sticky note), fingers and paper over cubes, touching cubes, crowded tables, closer and
farther cameras, warm, cold and dim light, pastel and faded cubes, and scenes that lack a colour.

Geometry is exact: every polygon (top face, visible side faces) is the projection of the cube's corners,
rasterised 8x supersampled and box-filtered (the centroid of a drawn square is within 0.04 px of the
projected centre). The ground truth is the projected top-face centre of every cube and whether its top
face is whole in view (``visible``: a finger or paper over a third or more of it makes it not a cube's
face any more, and reporting it would be a spurious detection).

Everything follows from ``(kind, index)`` through a seeded generator (:data:`SEED`), so the set is the
same on every machine; ``tests/data/photoset_truth.yaml`` holds its ground truth (regenerate it with
``python tests/photoset.py --write-truth``; a test checks the generator still matches it).
"""

from __future__ import annotations

import math
import zlib
from dataclasses import dataclass, field
from pathlib import Path

import cv2
import numpy as np

from wsort.camera import Frame, PinholeCamera

SEED = 14  # the number; every scene's generator is seeded from it, the kind and the index
SCENES_PER_KIND = 4
WIDTH, HEIGHT = 640, 480  # [px]
HFOV_DEG = 60.0
EDGE = 0.02  # cube edge [m]
AREA_X, AREA_Y = (0.13, 0.31), (-0.15, 0.15)  # the cell's recognition area [m]
CENTRE_XY = (0.22, 0.0)  # the camera looks down at the area's centre [m]
DEFAULT_HEIGHT = 0.366  # camera above the table [m]: a top face of 32 px, as from the capture pose
SUPERSAMPLE = 8  # polygon rasterisation [px per px]
SHIFT = 4  # fixed-point bits of fillPoly
TRUTH_PATH = Path(__file__).parent / "data" / "photoset_truth.yaml"
COLOURS = ("red", "green", "blue")

# the cubes' colours as a camera sees them under white light (RGB, 0-1), and their hue family
CUBE_RGB = {"red": (0.80, 0.10, 0.10), "green": (0.10, 0.62, 0.18), "blue": (0.10, 0.22, 0.80)}
# light colour after the camera's (partial) white balance, and exposure
LIGHTS = {"neutral": ((1.0, 1.0, 1.0), 1.0), "warm": ((1.0, 0.84, 0.66), 1.0),
          "cold": ((0.76, 0.88, 1.0), 1.0), "dim": ((0.95, 0.93, 0.90), 0.36)}


@dataclass(frozen=True)
class TruthCube:
    """One cube of a scene: colour, table pose, projected top-face centre, and whether it is whole in view."""

    color: str
    x: float  # [m]
    y: float  # [m]
    yaw: float  # [rad]
    u: float  # [px]
    v: float  # [px]
    visible: bool = True


@dataclass(frozen=True)
class Kind:
    """What a kind of scene varies (everything else is the default)."""

    table: str = "grey"
    light: str = "neutral"
    cubes: tuple[int, int] = (5, 8)  # count range, inclusive
    colours: tuple[str, ...] = COLOURS
    height: tuple[float, float] = (DEFAULT_HEIGHT - 0.01, DEFAULT_HEIGHT + 0.01)  # [m]
    jpeg: tuple[int, int] = (82, 92)  # JPEG quality range
    blur_px: tuple[float, float] = (0.0, 1.5)  # motion blur length
    noise: float = 1.5  # sensor noise [grey levels]
    gradient: float = 0.12  # light falloff across the image (fraction)
    shadow: bool = False  # the arm's soft shadow
    highlights: int = 0  # specular highlights on the table
    distractors: bool = False
    touching: int = 0  # groups of touching cubes
    covered: int = 0  # cubes with a finger or paper over them
    pastel: float = 0.0  # mix of the cube colours with white
    faded: float = 0.0  # mix of the cube colours with grey


KINDS: dict[str, Kind] = {
    "grey": Kind(),
    "white-cold": Kind(table="white", light="cold"),
    "wood-warm": Kind(table="wood", light="warm"),
    "green-mat": Kind(table="mat"),
    "gradient-shadow": Kind(gradient=0.35, shadow=True, highlights=3),
    "dim": Kind(light="dim", noise=3.0),
    "jpeg-blur": Kind(jpeg=(35, 50), blur_px=(4.0, 8.0)),
    "distractors": Kind(distractors=True, cubes=(5, 7)),
    "touching": Kind(touching=3, cubes=(8, 11)),
    "covered": Kind(covered=2, cubes=(6, 8)),
    "crowded": Kind(cubes=(12, 15)),
    "closer": Kind(height=(0.255, 0.27), cubes=(5, 8)),
    "farther": Kind(height=(0.47, 0.50), cubes=(6, 10)),
    "pastel-warm": Kind(table="white", light="warm", pastel=0.38),
    "faded-dim-wood": Kind(table="wood", light="dim", faded=0.35, noise=2.5),
    "missing-colour": Kind(colours=("red", "blue")),
}


@dataclass(frozen=True)
class Scene:
    """One generated image and its ground truth."""

    kind: str
    index: int
    image: np.ndarray  # RGB uint8, shape (480, 640, 3)
    K: np.ndarray  # (3, 3) [px]
    T_camera_to_base: np.ndarray  # (4, 4)
    cubes: tuple[TruthCube, ...]
    colours: tuple[str, ...]  # colours of the cubes in view
    notes: tuple[str, ...] = field(default_factory=tuple)

    @property
    def name(self) -> str:
        return f"{self.kind}-{self.index}"

    def frame(self) -> Frame:
        """The scene as a wsort frame (the sidecar a capture would have: intrinsics and camera pose)."""
        return Frame(self.image, PinholeCamera(WIDTH, HEIGHT, self.K), self.T_camera_to_base, source="photoset")


# ------------------------------------------------------------------------------------------- geometry


def _camera(height: float, roll: float, offset: tuple[float, float]) -> tuple[np.ndarray, np.ndarray]:
    f = (WIDTH / 2) / math.tan(math.radians(HFOV_DEG) / 2)
    K = np.array([[f, 0.0, (WIDTH - 1) / 2], [0.0, f, (HEIGHT - 1) / 2], [0.0, 0.0, 1.0]])
    # optical x = -y (image right), optical y = -x (image down), optical z = -z (looking down)
    R = np.array([[0.0, -1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])
    c, s = math.cos(roll), math.sin(roll)
    R = R @ np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = (CENTRE_XY[0] + offset[0], CENTRE_XY[1] + offset[1], height)
    return K, T


def _project(K: np.ndarray, T: np.ndarray, pts: np.ndarray) -> np.ndarray:
    Tinv = np.linalg.inv(T)
    pc = pts @ Tinv[:3, :3].T + Tinv[:3, 3]
    return (pc[:, :2] / pc[:, 2:3]) * [K[0, 0], K[1, 1]] + [K[0, 2], K[1, 2]]


def _square(x: float, y: float, yaw: float, half: float, z: float) -> np.ndarray:
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([(x + c * a - s * b, y + s * a + c * b, z) for a, b in
                     ((half, half), (-half, half), (-half, -half), (half, -half))])


# ------------------------------------------------------------------------------------------- drawing


def coverage(poly: np.ndarray) -> tuple[np.ndarray, tuple[int, int]]:
    """Coverage (0-1, float32) of a polygon (N, 2) [px] over its bounding box, and the box's corner (x, y)."""
    p = np.asarray(poly, float)
    x0, y0 = max(int(np.floor(p[:, 0].min())) - 1, 0), max(int(np.floor(p[:, 1].min())) - 1, 0)
    x1, y1 = min(int(np.ceil(p[:, 0].max())) + 2, WIDTH), min(int(np.ceil(p[:, 1].max())) + 2, HEIGHT)
    if x1 <= x0 or y1 <= y0:
        return np.zeros((0, 0), np.float32), (0, 0)
    m = np.zeros(((y1 - y0) * SUPERSAMPLE, (x1 - x0) * SUPERSAMPLE), np.uint8)
    q = (p - [x0, y0]) * SUPERSAMPLE + (SUPERSAMPLE - 1) / 2
    cv2.fillPoly(m, [np.round(q * (1 << SHIFT)).astype(np.int32)], 255, cv2.LINE_8, SHIFT)
    a = cv2.resize(m, (x1 - x0, y1 - y0), interpolation=cv2.INTER_AREA).astype(np.float32) / 255.0
    return a, (x0, y0)


def _full_coverage(poly: np.ndarray) -> np.ndarray:
    """:func:`coverage` over the whole image, shape (480, 640)."""
    out = np.zeros((HEIGHT, WIDTH), np.float32)
    a, (x0, y0) = coverage(poly)
    out[y0:y0 + a.shape[0], x0:x0 + a.shape[1]] = a
    return out


def _paint(img: np.ndarray, poly: np.ndarray, rgb: np.ndarray | tuple[float, ...], cover: np.ndarray | None = None) -> None:
    """Paint a polygon of one colour over ``img`` (float32, 0-1); records its coverage in ``cover``."""
    a, (x0, y0) = coverage(poly)
    if a.size == 0:
        return
    h, w = a.shape
    sub = img[y0:y0 + h, x0:x0 + w]
    sub += (np.asarray(rgb, np.float32) - sub) * a[..., None]
    if cover is not None:
        cs = cover[y0:y0 + h, x0:x0 + w]
        np.maximum(cs, a, out=cs)


def _smooth_noise(rng: np.random.Generator, sigma_px: float, amplitude: float) -> np.ndarray:
    n = rng.standard_normal((HEIGHT, WIDTH)).astype(np.float32)
    n = cv2.GaussianBlur(n, (0, 0), sigma_px)
    return n / (float(n.std()) + 1e-9) * amplitude


def _table(rng: np.random.Generator, kind: str) -> np.ndarray:
    vv, uu = np.mgrid[0:HEIGHT, 0:WIDTH].astype(np.float32)
    if kind == "grey":
        base = np.array([0.56, 0.56, 0.54]) * (1 + rng.uniform(-0.1, 0.1))
        img = np.ones((HEIGHT, WIDTH, 3), np.float32) * base
        img *= (1 + _smooth_noise(rng, 30, 0.03))[..., None]
    elif kind == "white":
        img = np.ones((HEIGHT, WIDTH, 3), np.float32) * np.array([0.88, 0.87, 0.85])
        img *= (1 + _smooth_noise(rng, 40, 0.02))[..., None]
    elif kind == "wood":
        ang = rng.uniform(0, math.pi)
        t = uu * math.cos(ang) + vv * math.sin(ang)
        warp = _smooth_noise(rng, 25, 6.0)
        period = rng.uniform(9, 16)
        grain = 0.5 + 0.5 * np.sin(2 * math.pi * (t + warp) / period)
        tone = np.array([0.62, 0.42, 0.24]) * (1 + rng.uniform(-0.08, 0.08))
        dark = np.array([0.46, 0.29, 0.15])
        img = tone + (dark - tone) * (0.6 * grain ** 3)[..., None]
        img = img.astype(np.float32) * (1 + _smooth_noise(rng, 60, 0.05))[..., None]
    elif kind == "mat":
        img = np.ones((HEIGHT, WIDTH, 3), np.float32) * np.array([0.13, 0.36, 0.30])
        img *= (1 + _smooth_noise(rng, 30, 0.03))[..., None]
        step = rng.uniform(28, 34)
        ox, oy = rng.uniform(0, step, 2)
        lines = ((np.abs(((uu - ox) % step) - step / 2) > step / 2 - 0.8) |
                 (np.abs(((vv - oy) % step) - step / 2) > step / 2 - 0.8))
        img[lines] = img[lines] * 0.4 + np.array([0.55, 0.75, 0.65], np.float32) * 0.6
    else:
        raise ValueError(kind)
    return img.astype(np.float32)


def _cube_rgb(colour: str, k: Kind, rng: np.random.Generator) -> np.ndarray:
    rgb = np.array(CUBE_RGB[colour]) * (1 + rng.uniform(-0.06, 0.06, 3))
    if k.pastel:
        rgb = rgb + (1.0 - rgb) * k.pastel
    if k.faded:
        rgb = rgb + (0.45 - rgb) * k.faded
    return np.clip(rgb, 0, 1)


# ------------------------------------------------------------------------------------------- placement


def _place(rng: np.random.Generator, k: Kind, n: int, bounds: tuple[tuple[float, float], tuple[float, float]]
           ) -> list[tuple[str, float, float, float]]:
    """Cubes (colour, x, y, yaw): ``k.touching`` groups of 2-3 touching ones, the others apart."""
    (xa, xb), (ya, yb) = bounds
    border = EDGE
    out: list[tuple[str, float, float, float]] = []
    colours = [k.colours[i % len(k.colours)] for i in range(n)]
    rng.shuffle(colours)

    def free(x: float, y: float, others: list[tuple[str, float, float, float]]) -> bool:
        return all(math.hypot(x - o[1], y - o[2]) > EDGE * math.sqrt(2) + 0.008 for o in others)

    i = 0
    for _ in range(k.touching):
        if i >= n - 1:
            break
        size = 3 if rng.random() < 0.35 and i + 2 < n else 2
        for _try in range(200):
            yaw = rng.uniform(0, math.pi / 2)
            x, y = rng.uniform(xa + border + EDGE, xb - border - EDGE), rng.uniform(ya + border + EDGE, yb - border - EDGE)
            c, s = math.cos(yaw), math.sin(yaw)
            gap = EDGE + rng.uniform(0.0, 0.0004)
            offs = [(0, 0), (1, 0), (2, 0)] if rng.random() < 0.5 else [(0, 0), (1, 0), (0, 1)]
            group = [(x + gap * (c * a - s * b), y + gap * (s * a + c * b)) for a, b in offs[:size]]
            if all(xa + border < gx < xb - border and ya + border < gy < yb - border for gx, gy in group) and all(
                    free(gx, gy, out) for gx, gy in group):
                same = rng.random() < 0.6
                for j, (gx, gy) in enumerate(group):
                    col = colours[i] if same else colours[i + j]
                    out.append((col, gx, gy, yaw))
                i += size
                break
    while i < n:
        for _try in range(500):
            x, y = rng.uniform(xa + border, xb - border), rng.uniform(ya + border, yb - border)
            if free(x, y, out):
                out.append((colours[i], x, y, rng.uniform(0, math.pi / 2)))
                break
        i += 1
    return out


# ------------------------------------------------------------------------------------------- scenes


def _scene_rng(kind: str, index: int) -> np.random.Generator:
    return np.random.default_rng([SEED, zlib.crc32(kind.encode()), index])


def make_scene(kind: str, index: int) -> Scene:
    """Draw scene ``index`` of a kind (deterministic)."""
    k = KINDS[kind]
    rng = _scene_rng(kind, index)
    height = rng.uniform(*k.height)
    K, T = _camera(height, rng.uniform(-0.08, 0.08), (rng.uniform(-0.01, 0.01), rng.uniform(-0.01, 0.01)))
    cam = T[:3, 3]
    # the part of the recognition area in view (a closer camera sees less of it)
    half_x = (HEIGHT / 2 - 8) / K[1, 1] * (height - EDGE)
    half_y = (WIDTH / 2 - 8) / K[0, 0] * (height - EDGE)
    bounds = ((max(AREA_X[0], cam[0] - half_x), min(AREA_X[1], cam[0] + half_x)),
              (max(AREA_Y[0], cam[1] - half_y), min(AREA_Y[1], cam[1] + half_y)))
    n = int(rng.integers(k.cubes[0], k.cubes[1] + 1))
    placed = _place(rng, k, n, bounds)

    img = _table(rng, k.table)
    light_dir = np.array([rng.uniform(-0.6, 0.6), rng.uniform(-0.6, 0.6), 1.0])
    light_dir /= np.linalg.norm(light_dir)
    notes: list[str] = []

    # drop shadows of the cubes, soft, on the table only
    shade = np.ones((HEIGHT, WIDTH), np.float32)
    for _col, x, y, yaw in placed:
        sx, sy = x - light_dir[0] / light_dir[2] * EDGE * 0.8, y - light_dir[1] / light_dir[2] * EDGE * 0.8
        poly = _project(K, T, _square(sx, sy, yaw, EDGE / 2 * 1.05, 0.0))
        tmp = np.zeros_like(shade)
        _paint(tmp[..., None], poly, (1.0,))
        shade -= 0.35 * cv2.GaussianBlur(tmp, (0, 0), 2.5)

    # distractors on the table (before the cubes: they lie flat, the cubes stand on the table)
    if k.distractors:
        notes += _distractors(rng, img, K, T, placed, bounds)

    # cubes: visible side faces first, then the top faces (the highest surfaces)
    sides: list[tuple[np.ndarray, np.ndarray]] = []
    tops: list[tuple[np.ndarray, np.ndarray]] = []
    truth: list[TruthCube] = []
    for col, x, y, yaw in placed:
        rgb = _cube_rgb(col, k, rng)
        top3 = _square(x, y, yaw, EDGE / 2, EDGE)
        bot3 = _square(x, y, yaw, EDGE / 2, 0.0)
        top, bot = _project(K, T, top3), _project(K, T, bot3)
        for j in range(4):
            a, b = j, (j + 1) % 4
            mid = (top3[a] + top3[b]) / 2 - [x, y, EDGE]
            normal = np.array([mid[0], mid[1], 0.0]) / np.linalg.norm(mid[:2])
            centre = (top3[a] + top3[b] + bot3[a] + bot3[b]) / 4
            if np.dot(normal, cam - centre) > 0:
                lit = 0.5 + 0.25 * max(float(np.dot(normal, light_dir)) / 0.6, 0.0)
                sides.append((np.array([top[a], top[b], bot[b], bot[a]]), rgb * min(lit, 0.75)))
        tops.append((top, rgb))
        u, v = _project(K, T, np.array([[x, y, EDGE]]))[0]
        truth.append(TruthCube(col, round(x, 6), round(y, 6), round(yaw, 6), float(u), float(v)))
    for poly, rgb in sides:
        _paint(img, poly, rgb)
    cube_cover = np.zeros((HEIGHT, WIDTH), np.float32)
    for poly, rgb in tops:
        _paint(img, poly, rgb, cube_cover)
    # sponge speckle on the cubes
    speckle = cv2.GaussianBlur(rng.standard_normal((HEIGHT, WIDTH)).astype(np.float32), (0, 0), 0.7) * 0.06
    img *= (1 + speckle * cube_cover)[..., None]
    img *= np.where(cube_cover > 0, 1.0, shade)[..., None]

    if k.covered:
        truth = _cover(rng, img, truth, tops, k.covered, notes)

    # light: gradient and vignetting, the arm's shadow, highlights, colour and exposure
    vv, uu = np.mgrid[0:HEIGHT, 0:WIDTH].astype(np.float32)
    ga = rng.uniform(0, 2 * math.pi)
    t = ((uu - WIDTH / 2) * math.cos(ga) + (vv - HEIGHT / 2) * math.sin(ga)) / (WIDTH / 2)
    light = (1 + k.gradient / 2 * t) * (1 - 0.18 * (((uu - WIDTH / 2) ** 2 + (vv - HEIGHT / 2) ** 2) / (WIDTH / 2) ** 2))
    if k.shadow:
        arm = np.zeros((HEIGHT, WIDTH), np.float32)
        c0 = (rng.uniform(150, 490), rng.uniform(120, 360))
        cv2.ellipse(arm, (int(c0[0]), int(c0[1])), (int(rng.uniform(60, 110)), int(rng.uniform(160, 260))),
                    float(rng.uniform(0, 180)), 0, 360, 1.0, -1)
        light = light * (1 - 0.28 * cv2.GaussianBlur(arm, (0, 0), 40))
    colour, exposure = LIGHTS[k.light]
    img = img * (light * exposure)[..., None] * np.array(colour, np.float32)
    for _ in range(k.highlights):
        spot = np.zeros((HEIGHT, WIDTH), np.float32)
        cv2.circle(spot, (int(rng.uniform(60, 580)), int(rng.uniform(60, 420))), int(rng.uniform(10, 25)), 1.0, -1)
        spot = cv2.GaussianBlur(spot, (0, 0), 12) * rng.uniform(0.25, 0.4)
        img = img + (spot * (1 - 0.8 * cube_cover))[..., None]

    # the camera: noise, motion blur, 8 bits, JPEG
    img = img * 255.0 + rng.normal(0, k.noise, img.shape).astype(np.float32)
    blur = rng.uniform(*k.blur_px)
    if blur >= 1.0:
        ln = int(round(blur)) | 1
        kern = np.zeros((ln, ln), np.float32)
        kern[ln // 2, :] = 1.0
        rot = cv2.getRotationMatrix2D(((ln - 1) / 2, (ln - 1) / 2), float(rng.uniform(0, 180)), 1.0)
        kern = cv2.warpAffine(kern, rot, (ln, ln))
        img = cv2.filter2D(img, -1, kern / kern.sum())
    out = np.clip(img + 0.5, 0, 255).astype(np.uint8)
    q = int(rng.integers(k.jpeg[0], k.jpeg[1] + 1))
    ok, buf = cv2.imencode(".jpg", cv2.cvtColor(out, cv2.COLOR_RGB2BGR), [cv2.IMWRITE_JPEG_QUALITY, q])
    assert ok
    out = cv2.cvtColor(cv2.imdecode(buf, cv2.IMREAD_COLOR), cv2.COLOR_BGR2RGB)
    present = tuple(c for c in COLOURS if any(t.color == c and t.visible for t in truth))
    return Scene(kind, index, out, K, T, tuple(truth), present, tuple(notes))


def _distractors(rng: np.random.Generator, img: np.ndarray, K: np.ndarray, T: np.ndarray,
                 placed: list[tuple[str, float, float, float]],
                 bounds: tuple[tuple[float, float], tuple[float, float]]) -> list[str]:
    """A red pen, a strip of green tape, a blue bottle cap and a sticky note, away from the cubes."""
    f = K[0, 0] / (T[2, 3] - 0.002)  # [px per m] at the table
    notes = []
    items = [("pen", (0.78, 0.07, 0.14)), ("tape", (0.14, 0.60, 0.24)), ("cap", (0.10, 0.26, 0.78)),
             ("sticky", (0.95, 0.84, 0.25))]
    (xa, xb), (ya, yb) = bounds
    for name, rgb in items:
        for _try in range(300):
            x, y = rng.uniform(xa + 0.01, xb - 0.01), rng.uniform(ya + 0.01, yb - 0.01)
            reach = {"pen": 0.07, "tape": 0.05, "cap": 0.014, "sticky": 0.045}[name]
            if all(math.hypot(x - o[1], y - o[2]) > reach + 0.02 for o in placed):
                break
        else:
            continue
        uv = _project(K, T, np.array([[x, y, 0.0]]))[0]
        ang = rng.uniform(0, math.pi)
        d = np.array([math.cos(ang), math.sin(ang)])
        rgb_a = np.asarray(rgb) * (1 + rng.uniform(-0.05, 0.05, 3))
        if name == "pen":  # 12 cm long, 9 mm thick, rounded
            half, r = 0.06 * f, 0.0045 * f
            a, b = uv - d * half, uv + d * half
            n = np.array([-d[1], d[0]]) * r
            _paint(img, np.array([a + n, b + n, b - n, a - n]), rgb_a)
            for c in (a, b):
                _paint(img, np.array([c + r * np.array([math.cos(t), math.sin(t)]) for t in np.linspace(0, 2 * math.pi, 24)]), rgb_a)
        elif name == "tape":  # 8 cm of 1.8 cm tape: as wide as a cube
            half, r = 0.04 * f, 0.009 * f
            n = np.array([-d[1], d[0]]) * r
            _paint(img, np.array([uv - d * half + n, uv + d * half + n, uv + d * half - n, uv - d * half - n]), rgb_a)
        elif name == "cap":  # a 2.3 cm bottle cap: as wide as a cube, round
            r = 0.0115 * f * 1.05
            circle = np.array([uv + r * np.array([math.cos(t), math.sin(t)]) for t in np.linspace(0, 2 * math.pi, 48)])
            _paint(img, circle, rgb_a * 0.8)
            _paint(img, uv + (circle - uv) * 0.82, rgb_a)
        else:  # a 7.6 cm square sticky note
            s = 0.038 * f
            c, sn = math.cos(ang), math.sin(ang)
            _paint(img, np.array([uv + [c * a - sn * b, sn * a + c * b] for a, b in ((s, s), (-s, s), (-s, -s), (s, -s))]), rgb_a)
        notes.append(f"{name} at ({uv[0]:.0f}, {uv[1]:.0f})")
    return notes


def _cover(rng: np.random.Generator, img: np.ndarray, truth: list[TruthCube],
           tops: list[tuple[np.ndarray, np.ndarray]], count: int, notes: list[str]) -> list[TruthCube]:
    """A finger or a sheet of paper over a third to a half of ``count`` cubes' top faces."""
    out = list(truth)
    order = rng.permutation(len(truth))[:count]
    covers = np.zeros((HEIGHT, WIDTH), np.float32)
    for i in order:
        top = tops[i][0]
        c = top.mean(axis=0)
        edge_px = float(np.linalg.norm(top[0] - top[1]))
        ang = rng.uniform(0, 2 * math.pi)
        d = np.array([math.cos(ang), math.sin(ang)])
        frac = rng.uniform(0.38, 0.55)  # of the face covered, measured along d
        # the cover's edge is perpendicular to d, at (0.5 - frac) edges from the centre, towards -d
        n = np.array([-d[1], d[0]])
        near = c + d * (0.5 - frac) * edge_px * 1.414
        far = near + d * 3.5 * edge_px
        if rng.random() < 0.5:  # a finger: a rounded tip, skin-coloured
            w = 0.55 * edge_px
            tip = [near + w * (math.cos(t) * n - math.sin(t) * d) for t in np.linspace(0, math.pi, 16)]
            poly = np.array(tip + [far - w * n, far + w * n])
            rgb = np.array([0.86, 0.62, 0.50]) * rng.uniform(0.9, 1.05)
            what = "finger"
        else:  # paper
            w = 1.6 * edge_px
            poly = np.array([near + w * n, far + w * n, far - w * n, near - w * n])
            rgb = np.array([0.93, 0.93, 0.91])
            what = "paper"
        _paint(img, poly, rgb)
        np.maximum(covers, _full_coverage(poly), out=covers)
        notes.append(f"{what} over the {out[i].color} cube at ({out[i].u:.0f}, {out[i].v:.0f})")
    # how much of each face is left (a cover may reach a neighbour too): a cube only when almost all of it is
    for i, t in enumerate(out):
        face = _full_coverage(tops[i][0])
        kept = float((face * (1 - covers)).sum() / max(face.sum(), 1e-9))
        if kept < 0.999:
            out[i] = TruthCube(t.color, t.x, t.y, t.yaw, t.u, t.v, visible=kept > 0.9)
            notes.append(f"the {t.color} cube at ({t.u:.0f}, {t.v:.0f}): {100 * (1 - kept):.0f} % of its face covered")
    return out


def all_scenes() -> list[tuple[str, int]]:
    """Every (kind, index) of the set."""
    return [(k, i) for k in KINDS for i in range(SCENES_PER_KIND)]


def truth_document() -> dict[str, object]:
    """The ground truth of the whole set, as written to :data:`TRUTH_PATH`."""
    scenes = []
    for kind, i in all_scenes():
        s = make_scene(kind, i)
        scenes.append({"scene": s.name, "kind": kind, "colours": list(s.colours),
                       "camera_height_m": round(float(s.T_camera_to_base[2, 3]), 5),
                       "cubes": [{"color": c.color, "u": round(c.u, 3), "v": round(c.v, 3), "visible": c.visible}
                                 for c in s.cubes]})
    return {"seed": SEED, "scenes": scenes}


if __name__ == "__main__":  # python tests/photoset.py [--write-truth] [--out DIR]
    import argparse

    import yaml

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--write-truth", action="store_true", help=f"write {TRUTH_PATH}")
    ap.add_argument("--out", type=Path, help="folder to write every scene's PNG into")
    args = ap.parse_args()
    if args.write_truth:
        TRUTH_PATH.write_text("# photo-like test set (tests/photoset.py): top-face centres [px] per scene\n"
                              + yaml.safe_dump(truth_document(), sort_keys=False, default_flow_style=None, width=110))
    if args.out:
        args.out.mkdir(parents=True, exist_ok=True)
        for kind, i in all_scenes():
            s = make_scene(kind, i)
            cv2.imwrite(str(args.out / f"{s.name}.png"), cv2.cvtColor(s.image, cv2.COLOR_RGB2BGR))
