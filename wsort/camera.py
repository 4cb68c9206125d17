"""The pinhole camera model and captured frames.

Pixel coordinates follow OpenCV: ``u`` to the right, ``v`` down, integer values at pixel centres.
The optical frame has z forward (viewing direction), x right, y down.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from wsort.config import CameraSpec, atomic_write_bytes, write_yaml
from wsort.errors import ArgumentError, ConfigError, InputError


@dataclass(frozen=True)
class PinholeCamera:
    """Intrinsics of an ideal pinhole camera with optional radial distortion.

    Attributes:
        width, height: Image size [px].
        K: Intrinsic matrix, shape (3, 3) [px].
        dist: Radial distortion (k1, k2) of the normalised image radius.
    """

    width: int
    height: int
    K: np.ndarray
    dist: tuple[float, float] = (0.0, 0.0)

    @classmethod
    def from_spec(cls, spec: CameraSpec, dist: tuple[float, float] = (0.0, 0.0)) -> PinholeCamera:
        f = (spec.width / 2) / math.tan(math.radians(spec.hfov_deg) / 2)
        # PyBullet's TinyRenderer samples each pixel at its corner and stores rows top-down, so in OpenCV's
        # convention (integer coordinates at pixel centres) the optical axis lands at (W/2, H/2 - 1)
        K = np.array([[f, 0.0, spec.width / 2], [0.0, f, spec.height / 2 - 1.0], [0.0, 0.0, 1.0]])
        return cls(spec.width, spec.height, K, dist)

    @property
    def vfov_deg(self) -> float:
        return math.degrees(2 * math.atan((self.height / 2) / self.K[1, 1]))

    @property
    def dist_coeffs(self) -> np.ndarray:
        """OpenCV distortion vector (k1, k2, p1, p2, k3)."""
        return np.array([self.dist[0], self.dist[1], 0.0, 0.0, 0.0])

    def project(self, points_base: np.ndarray, T_camera_to_base: np.ndarray, distort: bool = False) -> np.ndarray:
        """Pixels (u, v) of 3-D points in the base frame, shape (N, 2), from points of shape (N, 3)."""
        pts = np.atleast_2d(np.asarray(points_base, dtype=float))
        T_base_to_camera = np.linalg.inv(T_camera_to_base)
        pc = pts @ T_base_to_camera[:3, :3].T + T_base_to_camera[:3, 3]
        xn = pc[:, :2] / pc[:, 2:3]
        if distort and any(self.dist):
            r2 = np.sum(xn**2, axis=1, keepdims=True)
            xn = xn * (1 + self.dist[0] * r2 + self.dist[1] * r2**2)
        return xn * np.array([self.K[0, 0], self.K[1, 1]]) + np.array([self.K[0, 2], self.K[1, 2]])

    def undistort_pixels(self, uv: np.ndarray) -> np.ndarray:
        """Remove the lens distortion from pixel coordinates, shape (N, 2) -> (N, 2)."""
        import cv2

        uv = np.atleast_2d(np.asarray(uv, dtype=float))
        if not any(self.dist):
            return uv
        out = cv2.undistortPoints(uv.reshape(-1, 1, 2), self.K, self.dist_coeffs, P=self.K)
        return out.reshape(-1, 2)

    def distort_image(self, image: np.ndarray) -> np.ndarray:
        """Warp an ideal pinhole image into what a lens with ``dist`` would see."""
        import cv2

        if not any(self.dist):
            return image
        h, w = image.shape[:2]
        # for every distorted output pixel, find the ideal pixel that lands there
        vv, uu = np.mgrid[0:h, 0:w].astype(np.float32)
        pts = np.stack([uu.ravel(), vv.ravel()], axis=1)
        ideal = cv2.undistortPoints(pts.reshape(-1, 1, 2), self.K, self.dist_coeffs, P=self.K).reshape(h, w, 2)
        return cv2.remap(image, ideal[..., 0], ideal[..., 1], interpolation=cv2.INTER_LINEAR,
                         borderMode=cv2.BORDER_REPLICATE)


@dataclass(frozen=True)
class CubeTruth:
    """Ground truth of one cube, from physics (used for scoring and tests only)."""

    color: str
    position: tuple[float, float, float]  # centre [m], base frame
    yaw: float  # [rad], modulo 90 deg in [0, pi/2)


@dataclass(frozen=True)
class Frame:
    """One captured image and what is known about how it was taken.

    Attributes:
        image: RGB image, shape (H, W, 3), uint8.
        camera: Intrinsics.
        T_camera_to_base: Pose of the optical frame in the base frame, shape (4, 4), or ``None`` for an
            external camera of unknown pose.
        q: Arm configuration at capture [rad], or ``None``.
        lighting: Lighting preset name (simulation) or ``"real"``.
        truth: Ground-truth cubes (simulation only; never read by the decision path).
    """

    image: np.ndarray
    camera: PinholeCamera
    T_camera_to_base: np.ndarray | None = None
    T_tool_to_base: np.ndarray | None = None
    q: np.ndarray | None = None
    lighting: str = "real"
    scenario: str | None = None
    seed: int | None = None
    truth: tuple[CubeTruth, ...] = field(default_factory=tuple)
    source: str = "simulation"

    def sidecar(self, image_name: str) -> dict[str, Any]:
        d: dict[str, Any] = {
            "version": 1,
            "image": image_name,
            "source": self.source,
            "size": [self.camera.width, self.camera.height],
            "K": self.camera.K.round(6).tolist(),
            "distortion": list(self.camera.dist),
            "lighting": self.lighting,
        }
        if self.scenario is not None:
            d["scenario"] = self.scenario
            d["seed"] = self.seed
        if self.T_camera_to_base is not None:
            d["T_camera_to_base"] = np.round(self.T_camera_to_base, 9).tolist()
        if self.T_tool_to_base is not None:
            d["T_tool_to_base"] = np.round(self.T_tool_to_base, 9).tolist()
        if self.q is not None:
            d["q"] = np.round(self.q, 9).tolist()
        if self.truth:
            d["ground_truth"] = [
                {"color": c.color, "position": [round(v, 6) for v in c.position], "yaw_deg": round(math.degrees(c.yaw), 4)}
                for c in self.truth]
        return d

    def save(self, png_path: str | Path) -> tuple[Path, Path]:
        """Write the PNG and its sidecar ``<stem>.yaml`` atomically.

        Raises:
            ArgumentError: ``png_path`` does not end in .png (argument ``"image"``).
            InputError: The PNG cannot be encoded or written.
        """
        import cv2

        png_path = Path(png_path)
        if png_path.suffix.lower() != ".png":
            raise ArgumentError("image", f"expected a .png path, got {png_path}")
        ok, buf = cv2.imencode(".png", cv2.cvtColor(self.image, cv2.COLOR_RGB2BGR))
        if not ok:
            raise InputError(f"{png_path}: PNG encoding failed")
        side = png_path.with_suffix(".yaml")
        atomic_write_bytes(png_path, buf.tobytes())
        write_yaml(side, self.sidecar(png_path.name), header="wsort capture sidecar: how the image was taken")
        return png_path, side


MAX_IMAGE_SIDE = 4096  # [px] larger images are refused: the vision file's ROI and cube area are in a camera's pixels


def decode_image(data: bytes, name: str | Path) -> np.ndarray:
    """Decode image file contents as RGB uint8, shape (H, W, 3) (``name`` is for messages only).

    Raises:
        InputError: Not an image, a grayscale or 16-bit one, or larger than :data:`MAX_IMAGE_SIDE` per side.
    """
    import cv2

    buf = np.frombuffer(data, dtype=np.uint8)
    img = cv2.imdecode(buf, cv2.IMREAD_UNCHANGED) if len(buf) else None
    if img is None:
        raise InputError(f"{_shown(name)}: not a readable image")
    if img.ndim == 2 or (img.ndim == 3 and img.shape[2] in (1, 2)):
        raise InputError(f"{_shown(name)}: a grayscale image; cubes are found by colour, give an RGB image")
    if img.ndim != 3 or img.shape[2] not in (3, 4):
        raise InputError(f"{_shown(name)}: expected an RGB image, got {img.shape} channels")
    if img.dtype != np.uint8:
        raise InputError(f"{_shown(name)}: expected 8 bits per channel, got {img.dtype}")
    h, w = img.shape[:2]
    if max(h, w) > MAX_IMAGE_SIDE:
        raise InputError(f"{_shown(name)}: a {w}x{h} image; at most {MAX_IMAGE_SIDE} px per side (the vision file's "
                         "ROI and cube area are in the camera's pixels: resize it to the camera's size)")
    code = cv2.COLOR_BGRA2RGB if img.shape[2] == 4 else cv2.COLOR_BGR2RGB
    return cv2.cvtColor(img, code)


def read_image(path: str | Path) -> np.ndarray:
    """Read an image file as RGB uint8, shape (H, W, 3).

    The bytes are read by Python and decoded by ``cv2.imdecode``: OpenCV never sees the file name (its
    ``imread`` crashes on names that are not UTF-8).

    Raises:
        InputError: Missing, unreadable, not an image, grayscale, or too large (see :func:`decode_image`).
    """
    p = Path(path)
    try:
        data = p.read_bytes()
    except FileNotFoundError:
        raise InputError(f"{_shown(p)}: image file not found") from None
    except OSError as exc:
        raise InputError(f"{_shown(p)}: cannot read ({exc.strerror})") from None
    return decode_image(data, p)


def _shown(name: str | Path) -> str:
    """A file name printable on any terminal (bytes that are not UTF-8 shown as \\xNN)."""
    return os.fsencode(str(name)).decode("utf-8", "backslashreplace")


def load_frame(path: str | Path) -> Frame:
    """Read an image and, when present, its sidecar YAML (same stem).

    Raises:
        InputError: The image is missing or unreadable.
        ConfigError: The sidecar is invalid (file and key named), or its ``size`` is not the image's.
    """
    from wsort.config.capture import CaptureSidecar
    from wsort.config.validate import load_model

    p = Path(path)
    image = read_image(p)
    side = p.with_suffix(".yaml")
    h, w = image.shape[:2]
    if not side.exists():
        f = (w / 2) / math.tan(math.radians(30.0))
        K = np.array([[f, 0, w / 2 - 0.5], [0, f, h / 2 - 0.5], [0, 0, 1.0]])
        return Frame(image, PinholeCamera(w, h, K), source="file")
    s = load_model(side, CaptureSidecar)
    if s.size is not None and tuple(s.size) != (w, h):
        raise ConfigError(side, "size", f"{list(s.size)} is not the size of {p.name} ({w} x {h} px)")
    T = np.array(s.T_camera_to_base) if s.T_camera_to_base is not None else None
    Tt = np.array(s.T_tool_to_base) if s.T_tool_to_base is not None else None
    q = np.array(s.q, dtype=float) if s.q is not None else None
    truth = tuple(CubeTruth(c.color, (c.position[0], c.position[1], c.position[2]), math.radians(c.yaw_deg))
                  for c in s.ground_truth)
    return Frame(image, PinholeCamera(w, h, np.array(s.K), (s.distortion[0], s.distortion[1])), T, Tt, q, s.lighting,
                 s.scenario, s.seed, truth, s.source)
