"""``--robot-urdf`` on the commands: check and export take the URDF arm, bad input is one
line with exit 2, and the benchmark's workers rebuild the replaced arm."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from asdtrrt_ompl.bench.problem_file import load_experiments_with_robot, robot_source_argument
from asdtrrt_ompl.cli.export import write_export
from asdtrrt_ompl.cli.main import main
from asdtrrt_ompl.errors import ProblemError

ROOT = Path(__file__).resolve().parents[2]
PLANE2D = ROOT / "problems" / "plane2d.yaml"
HAND = ROOT / "tests" / "data" / "hand_arm.urdf"


@pytest.fixture(scope="module")
def exported(roadway_problem, tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("arm") / "export"
    write_export(roadway_problem, out, warn=lambda line: None)
    return out


@pytest.mark.slow
def test_check_with_the_exported_arm_passes(exported, capsys, roadway_path):
    assert main(["check", str(roadway_path), "--robot-urdf", str(exported / "robot.urdf")]) == 0
    out = capsys.readouterr().out
    assert f"from {exported / 'robot.urdf'} + robot.srdf" in out
    assert "check passed: every key pose is reachable and keeps its clearance" in out


def test_export_with_a_urdf_arm_writes_it_as_given(exported, tmp_path, capsys, roadway_path):
    out = tmp_path / "again"
    assert main(["export", str(roadway_path), "--robot-urdf", str(exported / "robot.urdf"),
                 "--out", str(out)]) == 0
    assert (out / "robot.urdf").read_text() == (exported / "robot.urdf").read_text()
    assert (out / "robot.srdf").read_text() == (exported / "robot.srdf").read_text()
    attach = json.loads((out / "scene.json").read_text())["attach"]
    first = json.loads((exported / "scene.json").read_text())["attach"]
    assert attach["link"] == first["link"] == "gripper"
    assert sorted(attach["touch_links"]) == sorted(first["touch_links"])
    for key in ("xyz", "rpy"):
        assert attach["pose_in_link"][key] == pytest.approx(first["pose_in_link"][key])


def _one_line(capsys) -> str:
    err = [line for line in capsys.readouterr().err.splitlines() if line.strip()]
    assert len(err) == 1, err
    return err[0]


@pytest.mark.parametrize("command", ["check", "plan", "export"])
def test_a_missing_robot_urdf_is_one_line_exit_2(command, tmp_path, capsys, roadway_path):
    argv = [command, str(roadway_path), "--robot-urdf", str(tmp_path / "nope.urdf")]
    if command != "check":
        argv += ["--out", str(tmp_path / "out")]
    assert main(argv) == 2
    assert "--robot-urdf: file not found" in _one_line(capsys)
    assert not (tmp_path / "out").exists()


def test_check_refuses_a_urdf_with_five_joints_in_one_line(tmp_path, capsys, roadway_path):
    bad = tmp_path / "five.urdf"
    bad.write_text(HAND.read_text().replace('<joint name="yaw" type="revolute">',
                                            '<joint name="yaw" type="fixed">'))
    assert main(["check", str(roadway_path), "--robot-urdf", str(bad)]) == 2
    assert "has 5 actuated joints, expected 6" in _one_line(capsys)


def test_benchmark_workers_rebuild_the_replaced_arm(exported, tmp_path, roadway_path):
    defaults, experiments = load_experiments_with_robot(
        robot_source_argument(roadway_path, exported / "robot.urdf"))
    assert experiments and defaults.protocol.runs > 0
    bad = tmp_path / "five.urdf"
    bad.write_text(HAND.read_text().replace('<joint name="yaw" type="revolute">',
                                            '<joint name="yaw" type="fixed">'))
    with pytest.raises(ProblemError, match="--robot-urdf: .*has 5 actuated joints"):
        load_experiments_with_robot(robot_source_argument(roadway_path, bad))
    with pytest.raises(ProblemError, match="only a roadway problem has an arm"):
        load_experiments_with_robot(robot_source_argument(PLANE2D, bad))
