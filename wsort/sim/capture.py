"""Taking an image: from the simulated cell at the capture pose, or from a real camera or video file."""

from __future__ import annotations

from wsort.camera import Frame
from wsort.config import Cell, get_scenario


def capture_sim(cell: Cell, scenario: str = "ABC", seed: int = 0, lighting: str = "neutral",
                cubes: int | None = None, distortion: tuple[float, float] = (0.0, 0.0), noise: float = 0.0) -> Frame:
    """Populate the simulated cell, move the arm to the capture pose and take a wrist-camera image."""
    from wsort.sim import SimWorld

    scn = get_scenario(cell, scenario)
    with SimWorld(cell, lighting, scn, seed=seed, cubes=cubes, distortion=distortion, noise=noise) as world:
        world.set_arm(world.capture_configuration())
        world.step(4)
        return world.capture()
