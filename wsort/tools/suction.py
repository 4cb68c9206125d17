"""The suction cup: any yaw, a seal that needs the cup flat on a face, a holding force that is bounded.

A vacuum cup holds with at most ``F = area * vacuum`` (cup area [m^2] times the vacuum [Pa] below ambient).
It seals only when its rim lies flat on a face, within ``tilt_tolerance_deg`` of the face's normal, or on a
sphere's top when the rim can flex round it (:meth:`SuctionCup.seals_on_sphere`); its
vacuum sensor (the published human-robot sorting work's grasp detector) says whether it is sealed. A held
object whose load (weight plus inertia under the arm's acceleration) exceeds ``F`` breaks the seal and is
lost, exactly as on a real cell; the simulation models that from contact and a bounded force, never a weld
(:mod:`wsort.sim.tools`).
"""

from __future__ import annotations

import math
from typing import Literal

from pydantic import Field

from wsort.config.validate import FileModel


class SuctionCup(FileModel):
    """``tool:`` of a robot.yaml with ``kind: suction``.

    Attributes:
        link: The URDF link of the cup (its contacts with an object are the seal's).
        diameter: Cup diameter [m] (its rim must fit on the object's face).
        vacuum_kpa: Vacuum below ambient [kPa].
        tilt_tolerance_deg: Largest angle between the cup axis and a face's normal that still seals [deg].
        seal_distance: Gap [m] between the cup and the face beyond which the seal is lost.
        actuation_time: Time to build up or release the vacuum [s].
        grasp_depth: How far below the object's top face the tool frame is at a grasp [m] (cup compression).
        reach: How far past the tool frame the cup or a held object can reach [m] (collision lever bound).
        lip_compliance: How far the lip's rim flexes out of its plane and still seals [m] (on a curved face).
    """

    kind: Literal["suction"] = "suction"
    link: str
    diameter: float = Field(gt=0)
    vacuum_kpa: float = Field(gt=0, le=101.325)
    tilt_tolerance_deg: float = Field(10.0, gt=0, lt=90)
    seal_distance: float = Field(0.002, gt=0)
    actuation_time: float = Field(ge=0)
    grasp_depth: float = Field(0.001, ge=0)
    reach: float = Field(0.07, gt=0)
    lip_compliance: float = Field(0.002, gt=0)

    @property
    def locked_joints(self) -> tuple[str, ...]:
        return ()

    @property
    def top_contact_depth(self) -> float:
        """How far into an object's top the cup presses at a grasp [m]: its compression, ``grasp_depth``."""
        return self.grasp_depth

    def lock_positions(self) -> dict[str, float]:
        return {}

    @property
    def holding_force(self) -> float:
        """The most the cup can pull [N]: area x vacuum."""
        return math.pi * (self.diameter / 2) ** 2 * self.vacuum_kpa * 1e3

    def let_go(self, gap_m: float | None, sealed: bool | None) -> bool:
        """Whether a reading after a release says the cup let go (the vacuum switch sees no seal)."""
        return not sealed

    def yaw_period(self, object_shape: str) -> float | None:
        """A round cup grasps at any yaw."""
        return None

    def sphere_sagitta(self, radius: float) -> float:
        """How far [m] a sphere of ``radius`` [m] falls away from the lip's plane at the rim, the cup centred on its
        top: ``h = R - sqrt(R^2 - a^2)`` with ``a`` the cup's radius (``inf`` when the cup is wider than the
        sphere)."""
        a = self.diameter / 2
        return math.inf if a >= radius else radius - math.sqrt(radius**2 - a**2)

    def seals_on_sphere(self, radius: float) -> bool:
        """Whether the lip seals on the top of a sphere of ``radius`` [m]: its rim must flex by the sagitta
        (:meth:`sphere_sagitta`) to close all round, at most ``lip_compliance``. A 18 mm cup on a 60 mm ball:
        1.4 mm, it seals; on a 20 mm ball: 5.6 mm, it does not."""
        return self.sphere_sagitta(radius) <= self.lip_compliance
