"""Names that end up in file names, logs, CSV headers and the database refuse control
characters (a planner named with a newline once ran, then broke the database build with
``ValueError``), and ``view`` checks every field of summary.json it reads (a string
``duration_s`` once printed a traceback).  Each is one line naming the file and the field,
exit status 2.
"""

from __future__ import annotations

import io
import json
from contextlib import redirect_stderr, redirect_stdout
from pathlib import Path

import pytest
import yaml

from asdtrrt_ompl.cli.main import main
from asdtrrt_ompl.errors import ProblemError
from asdtrrt_ompl.planners.configs import load_planner_config
from asdtrrt_ompl.problem.plane2d import load_plane2d
from asdtrrt_ompl.problem.roadway import load_problem

ROOT = Path(__file__).resolve().parents[2]
ROADWAY = ROOT / "problems" / "roadway.yaml"
PLANE2D = ROOT / "problems" / "plane2d.yaml"

#: Names no output can hold, and the character each message must point at.
BAD_NAMES = {
    "a newline": ("run\nfast", "'\\n' (U+000A) at character 4"),
    "a carriage return": ("run\rfast", "(U+000D)"),
    "a NUL": ("run\x00fast", "(U+0000)"),
    "an escape sequence": ("\x1b[2Jclear", "(U+001B) at character 1"),
    "a tab": ("run\tfast", "(U+0009)"),
    "DEL": ("run\x7f", "(U+007F)"),
    "a C1 control": ("run\x85", "(U+0085)"),
    "a line separator": ("run\u2028fast", "(U+2028)"),
    "a right-to-left override": ("run\u202efast", "(U+202E)"),
    "blank": ("   ", "a name must not be empty"),
}


def _cli(argv) -> tuple[int, list[str]]:
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        code = main(argv)
    return code, err.getvalue().splitlines()


@pytest.mark.parametrize("case", sorted(BAD_NAMES))
def test_a_planner_file_name_with_a_control_character_is_refused(tmp_path, case):
    name, expected = BAD_NAMES[case]
    path = tmp_path / "fast.yaml"
    path.write_text(yaml.safe_dump({"planner": "RRTConnect", "name": name}))
    with pytest.raises(ProblemError) as info:
        load_planner_config(path)
    text = str(info.value)
    assert text.startswith(f"{path}: name: ") and expected in text and "\n" not in text, text


def _roadway(tmp_path: Path, change) -> Path:
    data = yaml.safe_load(ROADWAY.read_text())
    data["scene"].pop("point_cloud")
    change(data)
    path = tmp_path / "p.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False, allow_unicode=False))
    return path


def _set(*keys):
    def change(data, value):
        node = data
        for k in keys[:-1]:
            node = node[k]
        node[keys[-1]] = value
    return change


def _rename_key_pose(data, value):
    data["task"]["key_poses"][value] = data["task"]["key_poses"]["f"] \
        if "f" in data["task"]["key_poses"] else data["task"]["key_poses"]["e"]


#: Name fields of a roadway problem, how to set one, and the field the message names.
ROADWAY_NAMES = {
    "name": (_set("name"), "name"),
    "robot.name": (_set("robot", "name"), "robot.name"),
    "a joint's name": (_set("robot", "joints", 2, "name"), "robot.joints[2].name"),
    "an obstacle's name": (_set("scene", "obstacles", 0, "name"), "scene.obstacles[0].name"),
    "a key pose's name": (_rename_key_pose, "task.key_poses."),
}


@pytest.mark.parametrize("field", sorted(ROADWAY_NAMES))
@pytest.mark.parametrize("case", ["a newline", "an escape sequence", "a line separator",
                                  "a right-to-left override"])
def test_a_problem_name_with_a_control_character_is_refused(tmp_path, field, case):
    name, expected = BAD_NAMES[case]
    change, where = ROADWAY_NAMES[field]
    path = _roadway(tmp_path, lambda data: change(data, name))
    code, err = _cli(["check", str(path)])
    assert code == 2 and len(err) == 1, err
    assert err[0].startswith(f"error: {path}: {where}") and expected in err[0], err[0]


@pytest.mark.parametrize("case", ["a newline", "a NUL", "blank"])
def test_a_plane2d_name_with_a_control_character_is_refused(tmp_path, case):
    name, expected = BAD_NAMES[case]
    data = yaml.safe_load(PLANE2D.read_text())
    data["name"] = name
    path = tmp_path / "map.yaml"
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(ProblemError, match=r"map\.yaml: name: "):
        load_plane2d(path)


@pytest.mark.parametrize("case", ["an escape sequence", "a NUL", "a tab"])
def test_a_scene_object_name_with_a_control_character_is_refused(tmp_path, case):
    name, expected = BAD_NAMES[case]
    (tmp_path / "objects.scene").write_text(
        f"s\n* {name}\n1 0 1\n0 0 0 1\n1\nbox\n0.1 0.1 0.1\n0 0 0\n0 0 0 1\n0 0 0 0\n0\n.\n")
    path = _roadway(tmp_path, lambda data: _set("scene", "moveit_scene")(data, "objects.scene"))
    code, err = _cli(["check", str(path)])
    assert code == 2 and len(err) == 1, err
    assert f"{tmp_path / 'objects.scene'}: line 2: object name: " in err[0]
    assert expected in err[0], err[0]


def test_a_urdf_joint_name_with_a_control_character_is_refused(tmp_path):
    hand = (ROOT / "tests" / "data" / "hand_arm.urdf").read_text()
    (tmp_path / "arm.urdf").write_text(hand.replace('name="yaw"', 'name="yaw&#10;2"'))
    code, err = _cli(["check", str(ROADWAY), "--robot-urdf", str(tmp_path / "arm.urdf")])
    assert code == 2 and len(err) == 1, err
    assert "name 'yaw\\n2': a name must not contain control characters" in err[0], err[0]


def test_ordinary_names_still_load():
    problem = load_problem(ROADWAY)
    assert problem.name == "roadway" and problem.robot.joints[0].name


# -- view: every field of summary.json it reads --------------------------------------------
#: Field, a wrong value, and what the line says about it.
WRONG_SUMMARY = [
    ("duration_s", "15.5", "expected a number, got the string '15.5'"),
    ("duration_s", None, "expected a number, got null"),
    ("duration_s", True, "expected a number, got true"),
    ("duration_s", -1.0, "expected a finite number at least 0, got -1.0"),
    ("duration_s", float("nan"), "got nan"),
    ("duration_s", [1], "expected a number, got a list"),
    ("ee_path_length_mm", {"mm": 1}, "expected a number, got an object"),
    ("ee_path_length_mm", float("inf"), "got inf"),
    ("seed", "1", "expected a whole number at least 0, got the string '1'"),
    ("seed", 1.5, "got 1.5"),
    ("seed", -3, "got -3"),
    ("problem_path", 5, "expected a string, got 5"),
    ("problem_path", "/tmp/a\x00b.yaml", "control characters"),
    ("problem", ["roadway.yaml"], "expected a string, got a list"),
    ("robot_urdf", 7, "expected a string, got 7"),
    ("problem_sha256", 12, "expected 64 hexadecimal digits, got 12"),
    ("problem_sha256", "abc", "expected 64 hexadecimal digits"),
    ("planner", {"name": "x"}, "expected a string, got an object"),
    ("retime", 3, "expected a string, got 3"),
    ("min_clearance_m", "0.1", "expected a number, got the string '0.1'"),
    ("min_clearance_at", "pipe", "expected an object {time_s, body, obstacle}"),
    ("min_clearance_at", {"time_s": "a", "body": "pipe", "obstacle": "wall"},
     "min_clearance_at: time_s: expected a number"),
    ("min_clearance_at", {"time_s": 1.0, "obstacle": "wall"}, "body: missing"),
    ("min_clearance_at", {"time_s": 1.0, "body": 3, "obstacle": "wall"},
     "body: expected a string, got 3"),
]


@pytest.mark.parametrize(("key", "value", "expected"), WRONG_SUMMARY,
                         ids=[f"{k}={v!r}" for k, v, _ in WRONG_SUMMARY])
def test_view_refuses_a_summary_field_of_the_wrong_type_or_range(tmp_path, key, value,
                                                                   expected):
    plan = tmp_path / "plan"
    plan.mkdir()
    summary = {"problem": "roadway.yaml", "problem_path": str(ROADWAY), "planner": "ASDTRRT",
               "retime": "toppra", "seed": 1, "duration_s": 15.5, "ee_path_length_mm": 3677.0,
               key: value}
    (plan / "summary.json").write_text(json.dumps(summary))
    code, err = _cli(["view", str(plan)])
    assert code == 2 and len(err) == 1, err
    assert err[0].startswith(f"error: {plan / 'summary.json'}: {key}: "), err[0]
    assert expected in err[0], err[0]


def test_view_refuses_a_summary_that_is_too_large_unread(tmp_path):
    plan = tmp_path / "plan"
    plan.mkdir()
    with (plan / "summary.json").open("wb") as fh:
        fh.truncate(2**31)
    code, err = _cli(["view", str(plan)])
    assert code == 2 and len(err) == 1 and "file too large" in err[0], err


def test_view_refuses_deeply_nested_json_in_one_line(tmp_path):
    plan = tmp_path / "plan"
    plan.mkdir()
    (plan / "summary.json").write_text("[" * 200_000 + "]" * 200_000)
    code, err = _cli(["view", str(plan)])
    assert code == 2 and len(err) == 1 and "summary.json: not valid JSON" in err[0], err


def test_bench_refuses_a_planner_dir_with_a_control_character_in_a_name(tmp_path):
    """Before any run (the newline once broke the database build after every run)."""
    planners = tmp_path / "planners"
    planners.mkdir()
    (planners / "fast.yaml").write_text(yaml.safe_dump({"planner": "RRTConnect",
                                                        "name": "fast\nline"}))
    out = tmp_path / "bench"
    code, err = _cli(["bench", str(PLANE2D), "--quick", "--planner-dir", str(planners),
                      "--out", str(out)])
    assert code == 2 and len(err) == 1, err
    assert f"{planners / 'fast.yaml'}: name: " in err[0] and "(U+000A)" in err[0], err[0]
    assert not out.exists()
