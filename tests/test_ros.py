"""ROS 2 out and back in: export a run's motion as messages (YAML, bag), replay it in physics, and the refusals."""

from __future__ import annotations

import dataclasses
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from wsort.config import Cell
from wsort.errors import InputError, TrajectoryRefused
from wsort.motion.kinematics import arm_kinematics, capture_configuration
from wsort.motion.timing import rest_to_rest
from wsort.motion.trajectory import Trajectory
from wsort.ros import (
    RecordingCell,
    RobotProgram,
    ToolCommand,
    TrajectoryCommand,
    export_program,
    load_driver,
    load_program,
    program_messages,
    read_messages,
    replay,
    ros_joint_names,
    run_metadata,
)
from wsort.ros.bag import read_bag, write_bag
from wsort.sim.episode import run_sort
from wsort.tools import SuctionCup

DISPLACEMENT_MM = 2.0  # the tolerance on every cube's final position
ABC_MOVES, ABC_TOOL = 7, 6  # ABC: 3 picks, 3 places, the return to the capture pose; 3 grips, 3 releases


@pytest.fixture(scope="module")
def abc_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """One ``wsort sort --scenario ABC`` with every output: results, joint log, trajectory YAML and bag."""
    from wsort.cli import main

    d = tmp_path_factory.mktemp("abc")
    code = main(["sort", "--scenario", "ABC", "--out", str(d / "results.yaml"), "--log", str(d / "joints.csv"),
                 "--trajectory-out", str(d / "run.yaml"), "--bag", str(d / "run_bag"), "--json"])
    assert code == 0
    return d


def replay_doc(run_cli, source: Path, out: Path) -> dict:
    r = run_cli("replay", source, "--out", out, "--json")
    assert r.exit_code == 0, r.output
    return yaml.safe_load(out.read_text())


def assert_reproduces(doc: dict, recorded: dict, moves: int, dt: float) -> None:
    assert doc["success"], doc["cubes"]
    assert doc["worst_displacement_mm"] is not None and doc["worst_displacement_mm"] < DISPLACEMENT_MM, doc["cubes"]
    assert abs(doc["task_time_s"] - recorded["task_time_s"]) <= moves * dt + 1e-4, (doc["task_time_s"], recorded)
    assert doc["lower_bound_s"] == pytest.approx(recorded["lower_bound_s"], abs=1e-3)
    assert doc["collisions"] == []


@pytest.mark.parametrize("form", ["run.yaml", "run_bag"])
def test_export_then_replay_puts_every_cube_in_the_same_place_in_the_same_time(run_cli, abc_run: Path, cell: Cell,
                                                                                form: str) -> None:
    recorded = yaml.safe_load((abc_run / "results.yaml").read_text())
    doc = replay_doc(run_cli, abc_run / form, abc_run / f"replay-{form}.yaml")
    assert (doc["trajectories"], doc["tool_commands"]) == (ABC_MOVES, ABC_TOOL)
    assert_reproduces(doc, recorded, ABC_MOVES, 1 / cell.sim_rate_hz)
    assert doc["late_s"] < 1e-6  # every command started at its recorded time
    # the planned set points, step for step: the same physics, to rounding
    assert doc["worst_displacement_mm"] < 1e-3 and abs(doc["task_time_difference_s"]) < 1e-9


def test_a_results_folder_exports_from_its_joint_log_and_replays_the_same(run_cli, abc_run: Path, cell: Cell) -> None:
    out = abc_run / "from-csv.yaml"
    r = run_cli("export", abc_run, "--out", out)
    assert r.exit_code == 0, r.output
    msgs, meta = read_messages(out)
    assert (meta["scenario"], meta["seed"], meta["source"]) == ("ABC", 0, str(abc_run / "joints.csv"))
    recorded = yaml.safe_load((abc_run / "results.yaml").read_text())
    doc = replay_doc(run_cli, out, abc_run / "replay-csv.yaml")
    assert_reproduces(doc, recorded, ABC_MOVES, 1 / cell.sim_rate_hz)


def test_the_yaml_is_ros2_topic_pub_syntax_with_the_drivers_names(abc_run: Path, cell: Cell) -> None:
    doc = yaml.safe_load((abc_run / "run.yaml").read_text())
    msgs = doc["messages"]
    trajs = [m for m in msgs if m["topic"] == "/wx250s/arm_controller/joint_trajectory"]
    tools = [m for m in msgs if m["topic"] == "/wx250s/gripper_controller/joint_trajectory"]
    assert (len(trajs), len(tools)) == (ABC_MOVES, ABC_TOOL) and len(msgs) == ABC_MOVES + ABC_TOOL
    assert {m["type"] for m in msgs} == {"trajectory_msgs/msg/JointTrajectory"}
    # close on the cube (the finger joint's lower limit), open (its upper limit), per cube, over the actuation time
    assert [m["msg"]["points"][-1]["positions"] for m in tools] == [[0.015], [0.037]] * 3
    assert all(m["msg"]["joint_names"] == ["left_finger"] for m in tools)
    assert tools[0]["msg"]["points"][-1]["time_from_start"] == {"sec": 0, "nanosec": round(cell.tool.actuation_time * 1e9)}
    t = trajs[0]["msg"]
    assert t["joint_names"] == list(ros_joint_names(cell.robot))
    assert set(t) == {"header", "joint_names", "points"}
    p = t["points"][1]
    assert set(p) == {"positions", "velocities", "accelerations", "effort", "time_from_start"}
    assert p["time_from_start"] == {"sec": 0, "nanosec": round(1e9 / cell.sim_rate_hz)}
    ts = [m["t"] for m in msgs]
    assert ts == sorted(ts) and ts[0] == 0.0
    # publication time of each tool command: when the previous move ended, on the physics step
    assert all(abs(m["t"] * cell.sim_rate_hz - round(m["t"] * cell.sim_rate_hz)) < 1e-6 for m in msgs)


def test_the_bag_opens_with_rosbags_in_another_process_with_the_declared_types_and_counts(abc_run: Path) -> None:
    script = (
        "import json, sys\n"
        "from rosbags.rosbag2 import Reader\n"
        "from rosbags.typesys import Stores, get_typestore\n"
        "ts = get_typestore(Stores.ROS2_JAZZY)\n"
        "with Reader(sys.argv[1]) as r:\n"
        "    out = {c.topic: [c.msgtype, c.msgcount] for c in r.connections}\n"
        "    first = [ts.deserialize_cdr(raw, c.msgtype) for c, t, raw in r.messages()][0]\n"
        "    out['first'] = [list(first.joint_names), len(first.points), first.points[-1].time_from_start.sec]\n"
        "print(json.dumps(out))\n")
    res = subprocess.run([sys.executable, "-c", script, str(abc_run / "run_bag")], capture_output=True, text=True,
                         timeout=60, check=False)
    assert res.returncode == 0, res.stderr
    got = json.loads(res.stdout)
    meta = yaml.safe_load((abc_run / "run_bag" / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    declared = {t["topic_metadata"]["name"]: [t["topic_metadata"]["type"], t["message_count"]]
                for t in meta["topics_with_message_count"]}
    assert declared == {"/wx250s/arm_controller/joint_trajectory": ["trajectory_msgs/msg/JointTrajectory", ABC_MOVES],
                        "/wx250s/gripper_controller/joint_trajectory": ["trajectory_msgs/msg/JointTrajectory", ABC_TOOL]}
    assert {k: v for k, v in got.items() if k != "first"} == declared
    assert got["first"][0] == ["waist", "shoulder", "elbow", "forearm_roll", "wrist_angle", "wrist_rotate"]
    assert got["first"][1] > 100 and got["first"][2] == 1  # 240 Hz points over a move of 1-2 s
    assert meta["storage_identifier"] == "sqlite3" and meta["version"] == 8


def run_and_export(cell: Cell, tmp: Path, scenario: str, seed: int, planner: str = "wsort", cubes: int | None = None):
    from wsort.motion.baselines import planner_options

    rec: list[RecordingCell] = []
    res = run_sort(cell, scenario, seed=seed, cubes=cubes, planner=planner_options(planner),
                   wrap_cell=lambda sim: rec.append(RecordingCell(sim)) or rec[-1])
    meta = run_metadata(cell, res, planner=planner, cubes=cubes, source="test")
    program = rec[0].program(meta)
    export_program(program, cell, yaml_path=tmp / "run.yaml", bag_path=tmp / "bag")
    return res, program


@pytest.mark.parametrize("seed", [3, 7])
def test_random_scenes_replay_from_the_bag_in_the_same_place_and_time(cell: Cell, tmp_path: Path, seed: int) -> None:
    res, program = run_and_export(cell, tmp_path, "random", seed, cubes=1)
    back = load_program(tmp_path / "bag", cell)
    assert len(back.trajectories) == len(program.trajectories) and len(back.tool_commands) == len(program.tool_commands)
    for a, b in zip(program.trajectories, back.trajectories, strict=True):  # float64 round trip, times to the ns
        assert np.array_equal(a.trajectory.q, b.trajectory.q) and np.array_equal(a.trajectory.qdd, b.trajectory.qdd)
        assert np.abs(a.trajectory.t - b.trajectory.t).max() <= 0.5e-9 and abs(a.t_s - b.t_s) <= 0.5e-9
    r = replay(back, cell, scenario="random", seed=seed, cubes=1)
    assert r.success == res.success and r.worst_displacement_mm is not None
    assert r.worst_displacement_mm < DISPLACEMENT_MM
    assert abs(r.task_time_s - res.task_time_s) <= len(program.trajectories) / cell.sim_rate_hz + 1e-9
    assert r.lower_bound_s == pytest.approx(res.lower_bound_s, abs=1e-6)


def test_a_stop_and_go_trajectory_replays_and_is_scored_against_the_same_bound(cell: Cell, tmp_path: Path,
                                                                               abc_run: Path) -> None:
    res, program = run_and_export(cell, tmp_path, "ABC", 0, planner="stop-and-go")
    r = replay(load_program(tmp_path / "run.yaml", cell), cell, scenario="ABC", seed=0)
    wsort_run = yaml.safe_load((abc_run / "results.yaml").read_text())
    assert r.success and r.worst_displacement_mm is not None and r.worst_displacement_mm < DISPLACEMENT_MM
    assert abs(r.task_time_s - res.task_time_s) <= len(program.trajectories) / cell.sim_rate_hz + 1e-9
    # the same stops as wsort's plan, so the same bound; the baseline is slower against it
    assert r.lower_bound_s == pytest.approx(wsort_run["lower_bound_s"], abs=1e-3)
    assert r.ratio > wsort_run["ratio"] + 0.3


# ---------------------------------------------------------------------------------------------- refusals, no physics
def move(cell: Cell, scale: float = 1.0) -> Trajectory:
    """From the capture pose, the waist 0.5 rad there and back at ``scale`` x the acceleration limit."""
    q0 = capture_configuration(cell, arm_kinematics(cell.robot))
    q1 = q0.copy()
    q1[0] += 0.5
    vmax, amax = np.asarray(cell.limits.velocity), np.asarray(cell.limits.acceleration)
    return rest_to_rest(np.stack([q0, q1, q0]), vmax, scale * amax, cell.sim_rate_hz)


def write_program(cell: Cell, path: Path, program: RobotProgram, names: list[str] | None = None) -> Path:
    from wsort.ros.yaml_io import write_program_yaml

    msgs = program_messages(program, load_driver(cell.robot), names or list(ros_joint_names(cell.robot)),
                            cell.tool.actuation_time)
    return write_program_yaml(path, msgs, {"scenario": "ABC", "seed": 0})


def test_a_trajectory_over_the_limits_is_refused_on_the_way_out_and_by_replay(run_cli, cell: Cell, tmp_path: Path) -> None:
    fast = RobotProgram((TrajectoryCommand(0.0, move(cell, 1.2)), ToolCommand(2.0, "grip")))
    with pytest.raises(TrajectoryRefused, match="acceleration limit of waist"):
        export_program(fast, cell, yaml_path=tmp_path / "out.yaml")
    assert not (tmp_path / "out.yaml").exists()
    path = write_program(cell, tmp_path / "fast.yaml", fast)
    r = run_cli("replay", path)
    assert r.exit_code == 2 and r.err.strip().count("\n") == 0, r.output
    assert "fast.yaml" in r.err and "exceeds the acceleration limit of waist" in r.err and "Traceback" not in r.output
    ok = run_cli("replay", path, "--amax", "3.7")  # within higher limits: runs (nothing is gripped: exit 1)
    assert ok.exit_code == 1, ok.output


def test_a_resampled_export_is_checked_again_at_its_rate(cell: Cell, tmp_path: Path) -> None:
    prog = RobotProgram((TrajectoryCommand(0.0, move(cell)),))
    s = export_program(prog, cell, yaml_path=tmp_path / "100.yaml", rate_hz=100.0)
    assert s.rate_hz == 100.0 and s.limits.acceleration_ratio <= 1.001
    back = load_program(tmp_path / "100.yaml", cell)
    t = back.trajectories[0].trajectory
    assert np.allclose(np.diff(t.t)[:-1], 0.01) and t.duration == pytest.approx(prog.trajectories[0].trajectory.duration)
    with pytest.raises(InputError, match="--rate"):
        export_program(prog, cell, yaml_path=tmp_path / "x.yaml", rate_hz=0.0)


def test_joint_names_the_robot_does_not_have_are_refused(run_cli, cell: Cell, tmp_path: Path) -> None:
    prog = RobotProgram((TrajectoryCommand(0.0, move(cell)),))
    names = ["joint_1", "shoulder", "elbow", "forearm_roll", "wrist_angle", "wrist_rotate"]
    r = run_cli("replay", write_program(cell, tmp_path / "names.yaml", prog, names))
    assert r.exit_code == 2 and r.err.strip().count("\n") == 0, r.output
    assert "joint_1" in r.err and "not on the robot" in r.err and "waist" in r.err
    # another order of the right names is fine: the columns are mapped
    order = ["wrist_rotate", "waist", "shoulder", "elbow", "forearm_roll", "wrist_angle"]
    path = write_program(cell, tmp_path / "perm.yaml", RobotProgram((TrajectoryCommand(0.0, move(cell)),)))
    doc = yaml.safe_load(path.read_text())
    pts = doc["messages"][0]["msg"]["points"]
    perm = [list(ros_joint_names(cell.robot)).index(n) for n in order]
    for p in pts:
        for key in ("positions", "velocities", "accelerations"):
            p[key] = [p[key][i] for i in perm]
    doc["messages"][0]["msg"]["joint_names"] = order
    path.write_text(yaml.safe_dump(doc))
    back = load_program(path, cell)
    assert np.array_equal(back.trajectories[0].trajectory.q, move(cell).q)


def test_bad_files_are_one_line_and_exit_2(run_cli, cell: Cell, tmp_path: Path) -> None:
    (tmp_path / "v.yaml").write_text("version: 7\nmessages: []\n")
    (tmp_path / "t.yaml").write_text("version: 1\nmessages:\n- {topic: /a, type: std_msgs/msg/Bool, t: -1, msg: {}}\n")
    (tmp_path / "notabag").mkdir()
    nometa = write_program(cell, tmp_path / "nometa.yaml", RobotProgram((TrajectoryCommand(0.0, move(cell)),)))
    doc = yaml.safe_load(nometa.read_text())
    doc["wsort"] = {}
    nometa.write_text(yaml.safe_dump(doc))
    for args, needle in (((tmp_path / "missing.yaml",), "missing.yaml"), ((tmp_path / "v.yaml",), "version"),
                         ((tmp_path / "t.yaml",), "messages[0].t"), ((tmp_path / "notabag",), "metadata.yaml"),
                         ((nometa,), "--scenario")):
        r = run_cli("replay", *args)
        assert r.exit_code == 2 and needle in r.err and r.err.strip().count("\n") == 0, (args, r.output)
    r = run_cli("export", tmp_path / "notabag")
    assert r.exit_code == 2 and "joints.csv" in r.err, r.output


def test_a_bag_is_replaced_whole_and_a_folder_that_is_not_a_bag_is_left_alone(cell: Cell, tmp_path: Path) -> None:
    prog = RobotProgram((TrajectoryCommand(0.0, move(cell)), ToolCommand(1.5, "grip")))
    msgs = program_messages(prog, load_driver(cell.robot), ros_joint_names(cell.robot), cell.tool.actuation_time)
    write_bag(tmp_path / "b", msgs, {"scenario": "ABC"})
    write_bag(tmp_path / "b", msgs[:1], {"scenario": "BCD"})
    back, meta = read_bag(tmp_path / "b")
    assert len(back) == 1 and meta["scenario"] == "BCD"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["b"]
    (tmp_path / "keep").mkdir()
    (tmp_path / "keep" / "notes.txt").write_text("mine")
    with pytest.raises(InputError, match="not a bag folder"):
        write_bag(tmp_path / "keep", msgs, {})
    assert (tmp_path / "keep" / "notes.txt").read_text() == "mine"


def test_a_suction_cup_robot_without_ros_yaml_gets_a_bool_on_an_io_topic(cell: Cell) -> None:
    cup = SuctionCup(link="cup", diameter=0.02, vacuum_kpa=60.0, actuation_time=0.2)
    robot = dataclasses.replace(cell.robot, file=cell.robot.file.model_copy(update={"tool": cup}),
                                folder=Path("/nonexistent"))
    driver = load_driver(robot)
    assert driver.trajectory_topic == "/joint_trajectory_controller/joint_trajectory"
    prog = RobotProgram((ToolCommand(0.0, "grip"), ToolCommand(1.0, "release")))
    msgs = program_messages(prog, driver, ros_joint_names(robot), cup.actuation_time)
    assert [(m.topic, m.type, dict(m.msg)) for m in msgs] == [("/vacuum", "std_msgs/msg/Bool", {"data": True}),
                                                             ("/vacuum", "std_msgs/msg/Bool", {"data": False})]
    assert msgs[1].t_ns == 1_000_000_000 and not math.isnan(driver.tool.grip)
