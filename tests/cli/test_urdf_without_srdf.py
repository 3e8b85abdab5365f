"""A URDF given without an SRDF: ``check`` prints the self-collision matrix it computed and
passes, and ``plan`` completes the task at the problem's default safety, for our own export's
URDF alone and for a hand-written arm whose links overlap by design."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from asdtrrt_ompl.cli.export import write_export
from asdtrrt_ompl.cli.main import main

ROOT = Path(__file__).resolve().parents[2]
HAND = ROOT / "tests" / "data" / "hand_arm.urdf"


@pytest.fixture(scope="module")
def urdf_alone(roadway_problem, tmp_path_factory) -> Path:
    """The unchanged export's ``robot.urdf`` in a directory of its own (no SRDF beside it)."""
    first = tmp_path_factory.mktemp("export") / "export"
    write_export(roadway_problem, first, warn=lambda line: None)
    alone = tmp_path_factory.mktemp("alone") / "robot.urdf"
    alone.write_bytes((first / "robot.urdf").read_bytes())
    return alone


def hand_problem(tmp_path: Path, roadway_path: Path) -> Path:
    """The roadway task (without its point cloud, for time) with ``hand_arm.urdf`` and no
    SRDF: its retracted inner boom reaches into the wrist housing, its gripper box into the
    boom's end, by design."""
    data = yaml.safe_load(roadway_path.read_text())
    data["robot"] = {"urdf": "hand_arm.urdf", "max_acceleration": [20, 20, 250, 20, 20, 20],
                     "payload_capacity": 800}
    data["scene"].pop("point_cloud")
    (tmp_path / "hand_arm.urdf").write_text(HAND.read_text())
    path = tmp_path / "hand.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def plan(problem: Path, out: Path, *extra: str) -> dict:
    done = subprocess.run([sys.executable, "-m", "asdtrrt_ompl", "plan", str(problem),
                           "--seed", "1", "--out", str(out), *extra],
                          capture_output=True, text=True, timeout=900, cwd=ROOT)
    assert done.returncode == 0, done.stdout + done.stderr
    return json.loads((out / "summary.json").read_text())


def matrix_lines(out: str) -> dict[tuple[str, str], str]:
    """The (link1, link2) -> reason lines ``check`` printed under ``self``."""
    lines = out.splitlines()
    start = next(i for i, s in enumerate(lines) if s.startswith("self     no SRDF"))
    pairs = {}
    for s in lines[start + 1:]:
        if not s.startswith("         "):
            break
        a, _, b, reason, *_ = s.split()
        pairs[(a, b)] = reason
    return pairs


@pytest.mark.slow
def test_check_passes_with_the_exported_urdf_alone(urdf_alone, capsys, roadway_path):
    assert main(["check", str(roadway_path), "--robot-urdf", str(urdf_alone)]) == 0
    out = capsys.readouterr().out
    assert f"from {urdf_alone}," in out                       # no "+ robot.srdf"
    pairs = matrix_lines(out)
    assert pairs[("column", "outer_boom")] == "Adjacent"
    assert pairs[("inner_boom", "gripper")] == "Adjacent"    # through the empty wrist links
    # The inner boom slides in the outer boom, hinged on the column (prismatic j3).
    assert pairs[("column", "inner_boom")] == "Adjacent"
    assert pairs[("column", "gripper")] == "Never"
    assert ("outer_boom", "gripper") not in pairs            # it can collide: checked
    assert "Never    still checked here" in out
    assert "check passed" in out


@pytest.mark.slow
def test_plan_completes_the_task_with_the_exported_urdf_alone(urdf_alone, tmp_path,
                                                              roadway_path):
    summary = plan(roadway_path, tmp_path / "plan", "--robot-urdf", str(urdf_alone))
    assert summary["robot_urdf"] == str(urdf_alone)
    assert summary["collision_free"] is True
    assert summary["self_clearance_m"] == pytest.approx(0.010)        # the default safety
    assert all(t["pass"] for t in summary["targets"])


@pytest.mark.slow
def test_a_hand_written_arm_overlapping_by_design_checks_and_plans(tmp_path, capsys,
                                                                   roadway_path):
    problem = hand_problem(tmp_path, roadway_path)
    assert main(["check", str(problem)]) == 0
    pairs = matrix_lines(capsys.readouterr().out)
    assert pairs[("inner_boom", "gripper")] == "Adjacent"
    # The pairs its hand-written SRDF disables, and no other.
    assert {k for k, r in pairs.items() if r != "Never"} == {
        ("turret", "outer_boom"), ("turret", "inner_boom"), ("outer_boom", "inner_boom"),
        ("inner_boom", "gripper")}
    assert pairs[("turret", "gripper")] == "Never"                  # kept checked
    summary = plan(problem, tmp_path / "plan")
    assert summary["collision_free"] is True
