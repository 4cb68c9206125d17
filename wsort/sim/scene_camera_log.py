"""The fixed scene camera in a Rerun recording: its pose, intrinsics and what it sees at each capture (issue 21)."""

from __future__ import annotations

from typing import Any

from wsort.sim.world import SimWorld

JPEG_QUALITY = 80


def log_scene_camera(rr: Any, rec: Any, world: SimWorld) -> bool:
    """Log ``world/scene_camera`` (pose in the cell frame, pinhole, image) now; ``False`` when the cell has none."""
    spec = world.cell.scene_camera
    if spec is None:
        return False
    frame = world.capture_scene()
    T = spec.T_camera_to_cell()
    from wsort.sim.recording import _quat_xyzw

    rec.log("world/scene_camera", rr.Transform3D(translation=T[:3, 3], quaternion=_quat_xyzw(T[:3, :3])))
    rec.log("world/scene_camera", rr.Pinhole(image_from_camera=frame.camera.K,
                                             resolution=[frame.camera.width, frame.camera.height],
                                             image_plane_distance=0.1))
    rec.log("world/scene_camera/image", rr.Image(frame.image).compress(jpeg_quality=JPEG_QUALITY))
    return True


__all__ = ["log_scene_camera"]
