"""The problem loader: the shipped file loads; every kind of bad file gets a one-line error."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
import yaml

from asdtrrt_ompl.errors import ProblemError
from asdtrrt_ompl.problem.roadway import load_problem

ROOT = Path(__file__).resolve().parents[2]
ROADWAY = ROOT / "problems" / "roadway.yaml"


def test_shipped_problem_loads_in_si_units():
    p = load_problem(ROADWAY)
    assert p.name == "roadway"
    assert p.robot.dh[0].d == pytest.approx(0.659)
    assert p.robot.dh[2].a == pytest.approx(0.025)
    assert p.robot.dh[5].d == pytest.approx(0.035)
    assert p.robot.dh[2].joint_type == "prismatic"
    assert p.robot.joints[0].max_velocity == pytest.approx(math.radians(20))
    assert p.robot.joints[2].max_velocity == pytest.approx(0.25)
    assert p.robot.joints[2].lower < 3.833 < p.robot.joints[2].upper  # the paper's d3
    assert p.pipe.length == pytest.approx(4.0)
    assert p.pipe.radius == pytest.approx(0.075)
    assert p.scene.roadway_length == pytest.approx(5.8)
    assert p.scene.vehicle_size == pytest.approx((5.2, 3.8, 1.0))
    assert p.benchmark.runs == 10 and p.benchmark.time_limit == 200
    assert p.benchmark.initial_step == pytest.approx(0.1)
    assert set(p.task.key_poses) >= {"home", "a1", "c1", "f", "d", "e"}


def _write_modified(tmp_path: Path, edit) -> Path:
    data = yaml.safe_load(ROADWAY.read_text())
    edit(data)
    out = tmp_path / "bad.yaml"
    out.write_text(yaml.safe_dump(data, sort_keys=False))
    return out


def _set(path: str, value):
    def edit(data):
        node = data
        keys = path.split(".")
        for k in keys[:-1]:
            node = node[int(k)] if isinstance(node, list) else node[k]
        last = keys[-1]
        if isinstance(node, list):
            node[int(last)] = value
        else:
            node[last] = value
    return edit


def _delete(path: str):
    def edit(data):
        node = data
        keys = path.split(".")
        for k in keys[:-1]:
            node = node[int(k)] if isinstance(node, list) else node[k]
        del node[keys[-1]]
    return edit


BAD = [
    ("unknown key", _set("pipe.lenght", 4000), "pipe.lenght: unknown field"),
    ("wrong type", _set("pipe.mass", "heavy"), "pipe.mass: expected a number"),
    ("negative length", _set("pipe.length", -4000), "pipe.length: must be positive"),
    ("zero step", _set("benchmark.initial_step", 0), "benchmark.initial_step: must be positive"),
    ("limits reversed", _set("robot.joints.1.lower", 170), "robot.joints[1].lower: lower limit"),
    ("NaN", _set("scene.roadway.width", float("nan")), "scene.roadway.width: must be finite"),
    ("missing field", _delete("pipe.mass"), "pipe.mass: missing required field"),
    ("bad obstacle type", _set("scene.obstacles.0.type", "torus"),
     "scene.obstacles[0].type: must be one of"),
    ("short size", _set("scene.obstacles.0.size", [1, 2]),
     "scene.obstacles[0].size: expected 3 numbers"),
    ("missing point file", _set("scene.point_cloud", {"file": "nope.npy", "resolution": 50}),
     "scene.point_cloud.file: file not found"),
    ("dh rows", _set("robot.dh", [{"alpha": 0, "a": 0, "d": 0, "theta": 0, "type": "revolute"}]),
     "robot.dh: expected 6 rows"),
    ("bad joint type", _set("robot.dh.2.type", "telescopic"), "robot.dh[2].type: must be one of"),
    ("missing key pose", _delete("task.key_poses.e"), "task.key_poses.e: missing required"),
    ("joint pose out of limits",
     _set("task.key_poses.home", {"joints": [0, 400, 3000, 0, 0, 0]}),
     "task.key_poses.home.joints[1]: value 400 is outside"),
    ("tilted carry axis", _set("task.carry_axis", [1, 0, 1]), "task.carry_axis: must be"),
    ("bool as number", _set("benchmark.runs", True), "benchmark.runs: expected a number"),
    ("float runs", _set("benchmark.runs", 2.5), "benchmark.runs: expected an integer"),
]


@pytest.mark.parametrize("label, edit, expected", BAD, ids=[b[0] for b in BAD])
def test_bad_problem_file_gets_one_line_error_naming_file_and_field(tmp_path, label, edit,
                                                                   expected):
    bad = _write_modified(tmp_path, edit)
    with pytest.raises(ProblemError) as info:
        load_problem(bad)
    message = str(info.value)
    assert "\n" not in message
    assert message.startswith(str(bad)), message
    assert expected in message, message


def test_missing_file_and_bad_yaml(tmp_path):
    with pytest.raises(ProblemError, match="file not found"):
        load_problem(tmp_path / "absent.yaml")
    broken = tmp_path / "broken.yaml"
    broken.write_text("robot: [1, 2\n")
    with pytest.raises(ProblemError) as info:
        load_problem(broken)
    assert "invalid YAML" in str(info.value) and "\n" not in str(info.value)
    top_list = tmp_path / "list.yaml"
    top_list.write_text("- 1\n- 2\n")
    with pytest.raises(ProblemError, match="expected a mapping"):
        load_problem(top_list)
