"""The suction cup in physics: it holds only while sealed, a load past its holding force loses the object, and
the loop notices the loss through the vacuum switch alone and recovers."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest
import yaml

from wsort.config import CubePlacement, load_cell
from wsort.motion.kinematics import arm_kinematics
from wsort.motion.timing import rest_to_rest
from wsort.resources import calib_path, data_path
from wsort.robots import load_robot
from wsort.sim import SimWorld
from wsort.sim.cell import SimCell
from wsort.sim.episode import run_sort
from wsort.tools import SuctionCup

SUCTION = [name for name in ("iiwa14",) if isinstance(load_robot(name).tool, SuctionCup)]


def _weak_variant(tmp_path: Path, robot: str, vacuum_kpa: float, cube_mass: float) -> tuple[Path, Path]:
    """A copy of ``robot``'s folder with a weaker vacuum, and a cell whose cubes weigh ``cube_mass`` [kg]."""
    folder = tmp_path / robot
    shutil.copytree(load_robot(robot).folder, folder)
    doc = yaml.safe_load((folder / "robot.yaml").read_text())
    doc["tool"]["vacuum_kpa"] = vacuum_kpa
    (folder / "robot.yaml").write_text(yaml.safe_dump(doc))
    cell = yaml.safe_load(data_path("cell.yaml").read_text())
    cell["cube"]["mass"] = cube_mass
    cell_path = tmp_path / "cell.yaml"
    cell_path.write_text(yaml.safe_dump(cell))
    return folder, cell_path


@pytest.mark.parametrize("robot", SUCTION)
def test_the_cup_holds_only_while_sealed(robot: str) -> None:
    cell = load_cell(robot=robot)
    kin = arm_kinematics(cell.robot)
    edge = cell.cube.edge
    with SimWorld(cell) as world:
        world.spawn_cube(CubePlacement("red", 0.22, 0.0, 0.0))
        world.step(24)
        sim = SimCell(world)
        q_above = kin.ik(kin.top_down(0.22, 0.0, edge + 0.03, 0.0), np.array(cell.robot.home))
        world.set_arm(q_above)
        assert not sim.grip().holds  # vacuum on, 3 cm above the cube: no seal
        assert sim.tool_reading().sealed is False
        sim.release()
        q_on = kin.ik(kin.top_down(0.22, 0.0, edge - cell.tool.grasp_depth, 0.0), q_above)
        world.set_arm(q_on)
        world.step(4)
        assert not sim.holds()  # on the face, vacuum off: nothing held
        reading = sim.grip()
        assert reading.holds and reading.sealed and reading.gap_m is None
        v, a = np.asarray(cell.limits.velocity) * 0.3, np.asarray(cell.limits.acceleration) * 0.3
        sim.execute(rest_to_rest(np.stack([q_on, q_above]), v, a, cell.sim_rate_hz))  # the bounded lip carries it up
        world.step(24)
        z = world.cube_pose(world.cubes[0])[0][2]
        assert sim.holds() and z > edge / 2 + 0.02, z
        sim.release()
        world.step(120)
        assert not sim.holds() and world.cube_pose(world.cubes[0])[0][2] == pytest.approx(edge / 2, abs=2e-3)


@pytest.mark.parametrize("robot", SUCTION)
def test_a_load_past_the_holding_force_loses_the_object_and_the_loop_recovers(robot: str, tmp_path: Path) -> None:
    # 50 g cubes on 2.6 kPa: the seal holds them at rest (0.66 N against 0.49 N) but not under the transfer's
    # accelerations at the full limits; at half of them it does
    folder, cell_path = _weak_variant(tmp_path, robot, vacuum_kpa=2.6, cube_mass=0.05)
    cell = load_cell(cell_path, robot=str(folder))
    res = run_sort(cell, "random", seed=1, cubes=2, calibration_path=calib_path(f"calibration-{robot}.yaml"))
    messages = [e.message for e in res.events]
    assert "the cube was lost on the way" in messages
    i = messages.index("the cube was lost on the way")
    assert any("50% of the acceleration limits" in m for m in messages[i:])
    assert res.success and res.sorted_count == 2
    assert res.collisions == ()
