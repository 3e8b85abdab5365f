"""The problem loader: the shipped file loads; every kind of bad file gets a one-line error."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
from edited_problem import write_edited

from asdtrrt_ompl.errors import ProblemError
from asdtrrt_ompl.problem.roadway import load_problem

#: Seconds within which a bad input must be refused: a guard against the hangs of
#: 30-40 s seen before (not a speed test; the work takes a fraction of a second).
HANG = 10.0


def test_shipped_problem_loads_in_si_units(roadway_path):
    p = load_problem(roadway_path)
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


def _write_modified(tmp_path: Path, roadway_path: Path, edit) -> Path:
    return write_edited(roadway_path, edit, tmp_path / "bad.yaml")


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
                                                                   expected, roadway_path):
    bad = _write_modified(tmp_path, roadway_path, edit)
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


# -- hardened reading: every malformed file is one short line, fast -------------------------
def _refused(path: Path, loader=load_problem) -> str:
    """The one-line message of a refused file (read in well under a second)."""
    import time

    start = time.monotonic()
    with pytest.raises(ProblemError) as info:
        loader(path)
    assert time.monotonic() - start < HANG
    message = str(info.value)
    assert "\n" not in message and len(message) < 400, message
    assert message.startswith(str(path)), message
    return message


def _alias_bomb(levels: int = 9) -> str:
    lines = ["a0: &a0 [x, x, x, x, x, x, x, x, x, x]"]
    lines += [f"a{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * 10) + "]" for i in range(1, levels)]
    return "\n".join(lines) + f"\nname: *a{levels - 1}\n"


def test_an_alias_bomb_is_refused_at_once_with_a_short_line(tmp_path, roadway_path):
    bomb = tmp_path / "bomb.yaml"
    bomb.write_text(roadway_path.read_text() + _alias_bomb())
    assert bomb.stat().st_size < 12_000             # 10**9 values once expanded
    assert "aliases are expanded" in _refused(bomb)


def test_values_in_messages_are_cut_to_about_80_characters(tmp_path, roadway_path):
    bad = _write_modified(tmp_path, roadway_path, _set("name", list(range(10_000))))
    message = _refused(bad)
    assert "name: expected a string, got [0, 1, 2" in message and len(message) < len(
        str(bad)) + 120


def test_aliases_and_merge_keys_still_work(tmp_path, roadway_path):
    text = roadway_path.read_text().replace("max_velocity: 20,  max_acceleration: 20}",
                                       "<<: *rate}", 1)
    text = text.replace("robot:\n", "rate: &rate {max_velocity: 20, max_acceleration: 20}\n"
                        "robot:\n", 1)
    good = tmp_path / "anchors.yaml"
    good.write_text(text)
    with pytest.raises(ProblemError, match="rate: unknown field"):  # merged fine, then
        load_problem(good)                                         # the extra key is caught


@pytest.mark.parametrize("label, content, expected", [
    ("binary", b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR", "not a text file"),
    ("latin-1", "name: caf\u00e9\n".encode("latin-1"), "not UTF-8 text"),
    ("empty", b"", "the file is empty"),
    ("400-digit integer", ("name: x\nrobot: " + "9" * 400 + "\n").encode(),
     "robot: an integer of 400 digits is too large"),
    ("4301-digit integer", ("pipe:\n  length: " + "7" * 4301 + "\n").encode(),
     "pipe.length: an integer of 4301 digits"),
    ("recursive alias", b"name: &n [1, *n]\n", "recursive structure"),
    ("deep nesting", ("name: " + "[" * 45 + "]" * 45 + "\n").encode(), "nested more than"),
    ("python tag", b"name: !!python/object/apply:os.system [ls]\n", "could not determine"),
    ("two documents", b"name: a\n---\nname: b\n", "invalid YAML"),
])
def test_unreadable_files_give_one_line(tmp_path, label, content, expected):
    bad = tmp_path / "bad.yaml"
    bad.write_bytes(content)
    assert expected in _refused(bad)


def test_duplicate_keys_are_refused_naming_the_key(tmp_path, roadway_path):
    text = roadway_path.read_text().replace("  mass: 200 ", "  mass: 200\n  mass: 100 ", 1)
    bad = tmp_path / "dup.yaml"
    bad.write_text(text)
    message = _refused(bad)
    assert "pipe.mass: duplicate key" in message and "line" in message
    flow = tmp_path / "dup_flow.yaml"
    flow.write_text(roadway_path.read_text().replace("{name: j1, lower: -180,",
                                                "{name: j1, lower: -180, lower: -90,", 1))
    assert "robot.joints[0].lower: duplicate key" in _refused(flow)


def test_oversized_file_is_refused_before_parsing(tmp_path):
    from asdtrrt_ompl.problem.fields import MAX_FILE_BYTES

    big = tmp_path / "big.yaml"
    big.write_text("name: x\n" + "# padding\n" * (MAX_FILE_BYTES // 10 + 1))
    assert "file too large" in _refused(big)


IMPOSSIBLE = [
    ("pipe as heavy as the payload", _set("pipe.mass", 800),
     "pipe.mass: 800 kg is not below the arm's robot.payload_capacity 800 kg"),
    ("pipe heavier than the payload", _set("pipe.mass", 5000), "pipe.mass: 5000 kg"),
    ("resolution 1e-6 mm", _set("scene.point_cloud.resolution", 1e-6),
     "scene.point_cloud.resolution: 1e-06 mm is too fine for the roadway"),
    ("4e8 points", _set("scene.point_cloud.count", 400_000_000),
     "scene.point_cloud.count: must be at most 1e+06"),
    ("float seed 1e300", _set("scene.point_cloud.seed", 1e300), "is too large"),
    ("roadway of 1e300 mm", _set("scene.roadway.length", 1e300),
     "scene.roadway.length: must be at most 100000"),
    ("carry axis that overflows", _set("task.carry_axis", [1e308, 1e308, 0]),
     "task.carry_axis[0]: must be at most"),
    ("vehicle through the wall", _set("scene.vehicle.xyz", [2900, 2000, 500]),
     "scene.vehicle: does not fit in scene.roadway"),
    ("vehicle under the floor", _set("scene.vehicle.xyz", [2900, -800, 0]),
     "spans z -500..500 mm"),
    ("joint limit of 1e300 deg", _set("robot.joints.0.upper", 1e300),
     "robot.joints[0].upper: must be at most 3600"),
    ("obstacle 1 km away", _set("scene.obstacles.6.xyz", [1200, 99_000, 2070]),
     "scene.obstacles[6].xyz: [1200.0, 99000.0, 2070.0] mm is not inside the roadway"),
    ("mount in the rock", _set("robot.mount.xyz", [2900, -2000, -900]),
     "robot.mount.xyz: [2900.0, -2000.0, -900.0] mm is not inside the scene.roadway"),
    ("600 obstacles",
     lambda d: d["scene"]["obstacles"].extend(
         {"name": f"rock{i}", "type": "sphere", "size": [10], "xyz": [100 + i, -2900, 100]}
         for i in range(600)),
     "scene.obstacles: 622 obstacles (at most 500"),
    ("scene sizes in metres",
     lambda d: d["scene"].update(roadway={"length": 5.8, "width": 6, "height": 4.8,
                                          "wall_thickness": 0.2},
                                 vehicle={"xyz": [2.9, -0.8, 0.5], "size": [5.2, 3.8, 1.0]}),
     "scene.vehicle: the point-cloud scanner, 800 mm above the deck at 1 mm, would be at or "
     "above the roof (4.8 mm): are the sizes in mm?"),
]


@pytest.mark.slow
@pytest.mark.parametrize("label, edit, expected", IMPOSSIBLE, ids=[b[0] for b in IMPOSSIBLE])
def test_impossible_values_are_refused_at_load(tmp_path, label, edit, expected, roadway_path):
    assert expected in _refused(_write_modified(tmp_path, roadway_path, edit))


def test_a_2d_map_given_to_the_roadway_loader_names_the_kind(plane2d_path):
    message = _refused(plane2d_path)
    assert "this is a 2-D map (plane2d)" in message and "roadway problem" in message
    assert "missing required field" not in message
