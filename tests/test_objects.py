"""Objects as data (issue 15): kinds and containers in the cell file, shapes told apart on rendered images,
sizes and heights through the calibration, a ball held by the suction cup, the pile's drop."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml

from wsort.calibration import load_calibration
from wsort.calibration.camera_pose import CameraPose
from wsort.config import CubePlacement, get_scenario, load_cell, load_scenarios
from wsort.config.objects import ObjectKind
from wsort.config.rules import load_rules
from wsort.errors import ConfigError
from wsort.motion.kinematics import arm_kinematics
from wsort.motion.timing import rest_to_rest
from wsort.resources import calib_path, data_path
from wsort.sim import SimWorld
from wsort.sim.cell import SimCell
from wsort.sim.pile import stacked
from wsort.sim.scenarios import placements
from wsort.sort.objects import ObjectPlanning, top_first
from wsort.sort.placing import Placing
from wsort.tools import SuctionCup
from wsort.vision import Detection, detect, load_detections, load_vision, save_detections
from wsort.vision.sizes import measure

ROBOT = "iiwa14"  # the suction cup; its wrist camera sees the recognition area from 0.35 m


@pytest.fixture(scope="module")
def cell() -> Any:
    return load_cell(robot=ROBOT)


@pytest.fixture(scope="module")
def seeing(cell: Any) -> tuple[Any, Any, CameraPose]:
    """The vision configuration over the whole image, the iiwa's calibration and the camera pose it implies."""
    vision = dataclasses.replace(load_vision(calib_path("vision.yaml")), roi=(0, 0, 640, 480))
    cal = load_calibration(calib_path(f"calibration-{ROBOT}.yaml"))
    return vision, cal, CameraPose.from_homography(cal.model, cell.cube.edge)


def _look(world: SimWorld, settle: int = 120) -> np.ndarray:
    world.step(settle)
    world.set_arm(world.capture_configuration())
    world.step(1)
    return world.capture().image


def _truth(world: SimWorld) -> list[tuple[str, str, np.ndarray]]:
    return [(c.color, c.shape, world.body_pose(c.body)[:3, 3]) for c in world.cubes]


# ---------------------------------------------------------------------------------------------- the file model


def test_kinds_and_containers_are_data_and_the_cube_is_the_cube_block(cell: Any) -> None:
    cube, ball, can = cell.kind("cube"), cell.kind("ball"), cell.kind("can")
    assert (cube.shape, cube.size, cube.height, cube.mass) == ("cube", cell.cube.edge, cell.cube.edge, cell.cube.mass)
    assert (ball.shape, ball.size, ball.height) == ("ball", 0.06, 0.06)
    assert (can.shape, can.size, can.height) == ("cylinder", 0.03, 0.03)
    assert cell.containers["pile"].size == (0.23, 0.38)  # the published 380 x 230 mm container
    assert all(cell.containers[b].size == (0.19, 0.125) for b in ("bin_a", "bin_b", "bin_c"))


def test_every_existing_scenario_places_cubes_as_before(cell: Any) -> None:
    scenarios = load_scenarios(cell)
    for name in ("ABC", "BCD", "E", "random"):
        pls = placements(cell, scenarios[name], seed=3)
        assert pls and all(p.kind == "cube" and p.z is None for p in pls), name
    # the random draw is the one it always was: colour then yaw per cube, the kind drawn only when there is a choice
    rng = np.random.default_rng(3)
    a = cell.recognition_area
    m = scenarios["random"].border + cell.cube.edge * math.sqrt(2) / 2
    x = rng.uniform(a.x[0] + m, a.x[1] - m)
    assert placements(cell, scenarios["random"], seed=3)[0].x == x


def _cell_doc() -> dict[str, Any]:
    return yaml.safe_load(data_path("cell.yaml").read_text())


@pytest.mark.parametrize(("key", "value", "problem"), [
    ("shape", "sphere", "objects.ball.shape: "),
    ("edge", 0.06, "objects.ball.edge: a ball gives its diameter, not its edge"),
    ("mass", "light", "objects.ball.mass: expected a number"),
    ("colour", "red", "objects.ball.colour: unknown key"),
])
def test_a_bad_object_kind_is_one_line_and_exit_2(run_cli: Callable[..., Any], tmp_path: Path, key: str, value: Any,
                                                  problem: str) -> None:
    doc = _cell_doc()
    doc["objects"]["ball"][key] = value
    path = tmp_path / "cell.yaml"
    path.write_text(yaml.safe_dump(doc, sort_keys=False))
    r = run_cli("capture", "--cell", path, "--out", tmp_path / "out.png")
    assert r.exit_code == 2, r.output
    assert r.err.strip().count("\n") == 0 and "Traceback" not in r.output, r.err
    assert f"{path}: {problem}" in r.err, r.err
    assert not (tmp_path / "out.png").exists()


def test_a_scenario_naming_an_unknown_kind_or_container_names_the_known_ones(cell: Any, tmp_path: Path) -> None:
    doc = yaml.safe_load(data_path("scenarios.yaml").read_text())
    doc["scenarios"]["ABC"]["cubes"][0]["kind"] = "pyramid"
    path = tmp_path / "scenarios.yaml"
    path.write_text(yaml.safe_dump(doc))
    with pytest.raises(ConfigError, match="'pyramid' is not one of the cell's object kinds: cube, ball, can"):
        load_scenarios(cell, path)
    doc["scenarios"]["ABC"]["cubes"][0]["kind"] = "ball"
    doc["scenarios"]["pile"]["robots"]["iiwa14"]["container"] = "bucket"
    path.write_text(yaml.safe_dump(doc))
    with pytest.raises(ConfigError, match="'bucket' is not one of the cell's containers: pile, bin_a"):
        load_scenarios(cell, path)


def test_the_pile_scenario_is_the_robots_own(cell: Any) -> None:
    iiwa = get_scenario(cell, "pile")
    wx = get_scenario(load_cell(), "pile")
    assert (iiwa.kinds, iiwa.count, iiwa.container) == (("ball",), 8, "pile")
    assert (wx.kinds, wx.container) == (("cube",), None)  # the wx250s: 2 cm cubes in its recognition area


# ---------------------------------------------------------------------------------------------- shapes and sizes


def test_cubes_balls_and_cylinders_are_told_apart_with_their_sizes(cell: Any, seeing: Any) -> None:
    vision, cal, pose = seeing
    with SimWorld(cell) as world:
        world.spawn_cube(CubePlacement("red", 0.17, 0.10, 0.4))
        world.spawn_cube(CubePlacement("red", 0.27, -0.10, 0.0, "ball"))
        world.spawn_cube(CubePlacement("blue", 0.22, 0.0, 0.0, "can"))  # under the camera: its top hides its side
        image = _look(world)
        truth = _truth(world)
    dets = measure(detect(image, vision, cal.pixel_to_table), pose, cell.kinds)
    got = {(d.color, d.shape): d for d in dets}
    assert set(got) == {("red", "cube"), ("red", "ball"), ("blue", "cylinder")}, dets
    expect = {"cube": 0.02, "ball": 0.06, "cylinder": 0.03}
    for color, shape, P in truth:
        d = got[(color, shape)]
        assert d.size_m == pytest.approx(expect[shape], abs=0.003), d
        assert d.table_xy is not None and math.dist(d.table_xy, P[:2]) < 0.004, (d, P)


def test_touching_balls_are_separated_and_measured(cell: Any, seeing: Any) -> None:
    vision, cal, pose = seeing
    with SimWorld(cell) as world:
        for y in (-0.06, 0.0, 0.06):  # one green blob of three balls in a row
            world.spawn_cube(CubePlacement("green", 0.24, y, 0.0, "ball"))
        image = _look(world)
        truth = _truth(world)
    dets = measure(detect(image, vision, cal.pixel_to_table), pose, cell.kinds)
    balls = [d for d in dets if d.shape == "ball"]
    assert len(balls) == 3, dets
    for _, _, P in truth:
        d = min(balls, key=lambda b: math.dist(b.table_xy or (9, 9), P[:2]))
        assert d.table_xy is not None and math.dist(d.table_xy, P[:2]) < 0.003
        assert d.size_m == pytest.approx(0.06, abs=0.002) and d.height_m == pytest.approx(0.06, abs=0.002)


def test_the_ball_on_top_has_the_largest_apparent_radius_and_its_height(cell: Any, seeing: Any) -> None:
    vision, cal, pose = seeing
    with SimWorld(cell) as world:
        r = 0.03
        for k in range(3):  # three touching balls, a fourth resting on them
            a = 2 * math.pi * k / 3
            world.spawn_cube(CubePlacement("green", 0.22 + 2 * r / math.sqrt(3) * math.cos(a),
                                           2 * r / math.sqrt(3) * math.sin(a), 0.0, "ball"))
        world.spawn_cube(CubePlacement("red", 0.22, 0.0, 0.0, "ball", z=r + 2 * r * math.sqrt(2 / 3) + 0.002))
        image = _look(world, settle=240)
        top_z = float(world.body_pose(world.cubes[-1].body)[2, 3])
    assert top_z > 0.07, "the top ball rolled off: the scene is not a stack"
    dets = measure(detect(image, vision, cal.pixel_to_table), pose, cell.kinds)
    planning = ObjectPlanning(cell)
    first = top_first(dets, planning.top_of)[0]
    assert first.color == "red" and first.size_px == max(d.size_px for d in dets)
    assert first.height_m == pytest.approx(top_z + r, abs=0.004)


def test_detections_files_keep_shape_and_size(tmp_path: Path) -> None:
    d = Detection("red", 100.0, 120.0, 7000.0, 0.0, (0.25, -0.08), "ball", 50.3, 0.0599, 0.061)
    path = save_detections(tmp_path / "d.yaml", [d, Detection("blue", 1.0, 2.0, 1000.0, 12.0)])
    back = load_detections(path)
    assert back[0] == dataclasses.replace(d, u=100.0) and back[1].shape == "cube" and back[1].size_m is None


# ---------------------------------------------------------------------------------------------- loop's side


def test_a_rule_by_shape_sends_cubes_and_balls_to_their_bins(cell: Any) -> None:
    rules = load_rules(data_path("rules", "shapes.yaml"), tuple(cell.colors))
    planning = ObjectPlanning(cell, placing=Placing.of(cell, rules),
                              containers=[cell.containers[n] for n in ("bin_a", "bin_b")])
    cube, ball = planning.place_for("red", "cube"), planning.place_for("red", "ball")
    assert cube is not None and ball is not None
    assert planning.container_at(cube.area) is cell.containers["bin_a"]
    assert planning.container_at(ball.area) is cell.containers["bin_b"]
    assert planning.place_for("blue", "ball") is None
    # a ball is released over the walls and over a ball already in the bin; a cube on a pad as before
    ball_kind = cell.kind("ball")
    pl = planning.planner(ball_kind, ball)
    assert pl.z_release - (ball_kind.height - cell.tool.grasp_depth) >= 0.06 + 0.02


# ---------------------------------------------------------------------------------------------- physics


def test_the_cup_seals_on_a_60_mm_ball_not_on_a_marble() -> None:
    cup = SuctionCup(link="c", diameter=0.018, vacuum_kpa=60, actuation_time=0.1, lip_compliance=0.002)
    assert cup.sphere_sagitta(0.03) == pytest.approx(0.03 - math.sqrt(0.03**2 - 0.009**2))
    assert cup.seals_on_sphere(0.03) and not cup.seals_on_sphere(0.01)


@pytest.mark.parametrize(("diameter", "holds"), [(0.06, True), (0.02, False)])
def test_a_ball_is_lifted_by_suction_from_its_top(cell: Any, diameter: float, holds: bool) -> None:
    kind = ObjectKind("testball", "ball", diameter, diameter, 0.02, 0.8, 0.02, 0.005)
    c = dataclasses.replace(cell, kinds={**cell.kinds, "testball": kind})
    kin = arm_kinematics(c.robot)
    with SimWorld(c) as world:
        world.spawn_cube(CubePlacement("red", 0.22, 0.0, 0.0, "testball"))
        world.step(60)
        sim = SimCell(world)
        q_above = kin.ik(kin.top_down(0.22, 0.0, diameter + 0.05, 0.0), np.array(c.robot.home))
        q_on = kin.ik(kin.top_down(0.22, 0.0, diameter - c.tool.grasp_depth, 0.0), q_above)
        world.set_arm(q_above)
        v, a = np.asarray(c.limits.velocity) * 0.3, np.asarray(c.limits.acceleration) * 0.3
        sim.execute(rest_to_rest(np.stack([q_above, q_on]), v, a, c.sim_rate_hz))
        assert sim.grip().holds is holds
        sim.execute(rest_to_rest(np.stack([q_on, q_above]), v, a, c.sim_rate_hz))
        world.step(48)
        z = float(world.body_pose(world.cubes[0].body)[2, 3])
        if holds:
            assert sim.holds() and z > diameter / 2 + 0.04, z
        else:
            assert not sim.holds() and z == pytest.approx(diameter / 2, abs=0.002)


def test_the_pile_is_dropped_in_physics_with_balls_on_others(cell: Any) -> None:
    with SimWorld(cell, scenario=get_scenario(cell, "pile"), seed=4) as world:
        assert len(world.cubes) == 8 and len(stacked(world)) >= 2
        box = cell.containers["pile"]
        for c in world.cubes:
            x, y = world.body_pose(c.body)[:2, 3]
            assert box.contains(float(x), float(y), margin=0.028)
        colors = sorted(c.color for c in world.cubes)
        assert all(colors.count(col) in (2, 3) for col in ("red", "green", "blue"))


def test_a_disc_is_a_round_object_only_where_the_vision_file_looks_for_them() -> None:
    import cv2

    from wsort.sim.capture import capture_sim

    f = capture_sim(load_cell(), "ABC", 0, "neutral")
    img = f.image.copy()
    cv2.circle(img, (320, 300), 18, (200, 25, 25), -1)  # a red bottle cap, as wide as a cube
    cubes_only = dataclasses.replace(load_vision(calib_path("vision.yaml")), shapes=("cube",))
    assert [d.shape for d in detect(img, cubes_only)] == ["cube"] * 3  # rejected, as before there were balls
    every = dataclasses.replace(cubes_only, shapes=("cube", "ball", "cylinder"))
    cap = [d for d in detect(img, every) if d.shape != "cube"]
    assert len(cap) == 1 and (cap[0].u, cap[0].v) == pytest.approx((320, 300), abs=0.5)
    assert cap[0].size_px == pytest.approx(18.5, abs=1.0) and cap[0].shape == "cylinder"  # flat: no limb
    balls = dataclasses.replace(cubes_only, shapes=("cube", "ball"))
    assert [d.shape for d in detect(img, balls) if d.shape != "cube"] == ["ball"]


def test_the_vision_file_names_the_shapes_it_looks_for(tmp_path: Path) -> None:
    from wsort.vision import save_vision

    doc = yaml.safe_load(calib_path("vision.yaml").read_text())
    assert doc["shapes"] == ["cube", "ball", "cylinder"]
    doc["shapes"] = ["cube", "pyramid"]
    bad = tmp_path / "v.yaml"
    bad.write_text(yaml.safe_dump(doc))
    with pytest.raises(ConfigError, match="shapes: 'pyramid' is not one of: cube, ball, cylinder"):
        load_vision(bad)
    del doc["shapes"]
    bad.write_text(yaml.safe_dump(doc))
    cfg = load_vision(bad)
    assert cfg.shapes == ("cube",)
    again = load_vision(save_vision(dataclasses.replace(cfg, shapes=("cube", "ball")), tmp_path / "w.yaml"))
    assert again.shapes == ("cube", "ball")
