"""The headless PyBullet simulation of the sorting cell."""

from wsort.sim.world import SimCube, SimWorld

__all__ = ["SimCube", "SimWorld"]
