"""The command line on bad input: one line, exit 2, fast; ``check`` on both kinds of problem."""

from __future__ import annotations

import copy
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml

from asdtrrt_ompl.cli.main import main

#: Seconds within which a bad input must be refused: a guard against the hangs of
#: 30-40 s seen before (not a speed test; the work takes a fraction of a second).
HANG = 10.0

ROOT = Path(__file__).resolve().parents[2]
PLANE2D = ROOT / "problems" / "plane2d.yaml"


def _bomb(tmp_path: Path, roadway_path: Path) -> Path:
    lines = ["a0: &a0 [x, x, x, x, x, x, x, x, x, x]"]
    lines += [f"a{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * 10) + "]" for i in range(1, 9)]
    path = tmp_path / "bomb.yaml"
    path.write_text(roadway_path.read_text() + "\n".join(lines) + "\nextra: *a8\n")
    return path


def _one_error_line(capsys) -> str:
    err = [line for line in capsys.readouterr().err.splitlines() if line.strip()]
    assert len(err) == 1, err
    assert "Traceback" not in err[0] and len(err[0]) < 400, err[0]
    return err[0]


def test_check_on_a_2d_map_summarises_it(capsys):
    assert main(["check", str(PLANE2D)]) == 0
    out = capsys.readouterr().out
    assert "bounds   [0.0, 0.0] .. [100.0, 100.0]" in out
    assert "obstacle 5 rectangles, 4 circles, 12 points (discs of radius 1.5)" in out
    assert "start    [10.0, 10.0] free, clearance" in out
    assert "goal     [90.0, 90.0] free, clearance" in out
    assert "straight start -> goal is blocked" in out
    assert "check passed" in out


def test_check_on_a_map_without_obstacles(tmp_path, capsys):
    data = yaml.safe_load(PLANE2D.read_text())
    del data["obstacles"]
    empty = tmp_path / "empty.yaml"
    empty.write_text(yaml.safe_dump(data))
    assert main(["check", str(empty)]) == 0
    out = capsys.readouterr().out
    assert "(an empty map)" in out and "clearance no obstacle" in out
    assert "straight start -> goal is free" in out


@pytest.mark.parametrize("command", ["plan", "workspace", "export"])
def test_roadway_commands_on_a_2d_map_say_so_in_one_line(tmp_path, capsys, command):
    argv = [command, str(PLANE2D), "--out", str(tmp_path / "out")]
    assert main(argv) == 2
    line = _one_error_line(capsys)
    assert line.startswith(f"error: {PLANE2D}: <top level>: this is a 2-D map")
    assert "roadway problem" in line and "plan, workspace and export take only roadway" in line
    assert not (tmp_path / "out").exists()


def test_check_on_a_heavy_pipe_is_refused_not_derated_below_zero(tmp_path, capsys, roadway_path):
    data = yaml.safe_load(roadway_path.read_text())
    data["pipe"]["mass"] = 1000
    heavy = tmp_path / "heavy.yaml"
    heavy.write_text(yaml.safe_dump(data, sort_keys=False))
    assert main(["check", str(heavy)]) == 2
    captured = capsys.readouterr()
    assert "derated" not in captured.out
    assert "pipe.mass: 1000 kg is not below" in captured.err


def test_an_alias_bomb_through_check_and_plan_is_one_short_line(tmp_path, capsys, roadway_path):
    bomb = _bomb(tmp_path, roadway_path)
    for argv in (["check", str(bomb)], ["plan", str(bomb), "--out", str(tmp_path / "o")]):
        start = time.monotonic()
        assert main(argv) == 2
        assert time.monotonic() - start < HANG
        line = _one_error_line(capsys)
        assert line.startswith(f"error: {bomb}: ") and "aliases are expanded" in line


BAD_FLAGS = [
    (["plan", "--time", "0"], "argument --time: must be a positive finite number"),
    (["plan", "--time", "-5"], "argument --time: must be a positive finite number"),
    (["plan", "--time", "nan"], "argument --time: must be a positive finite number"),
    (["plan", "--time", "inf"], "argument --time: must be a positive finite number"),
    (["plan", "--time", "soon"], "argument --time: expected a number of seconds"),
    (["plan", "--seed", "-1"], "argument --seed: must be in 0..4294967295"),
    (["plan", "--seed", "4294967296"], "argument --seed: must be in 0..4294967295"),
    (["plan", "--seed", "9" * 5000], "argument --seed: expected a whole number"),
    (["plan", "--seed", "1.5"], "argument --seed: expected a whole number"),
    (["workspace", "--samples", "0"], "argument --samples: must be in 1..1000000"),
    (["workspace", "--samples", "10000000"], "argument --samples: must be in 1..1000000"),
    (["workspace", "--seed", "-5"], "argument --seed: must be in 0..4294967295"),
]


@pytest.mark.parametrize("flags, expected", BAD_FLAGS, ids=[" ".join(f)[:40] for f, _ in BAD_FLAGS])
def test_bad_flags_get_argparse_one_line_error(tmp_path, capsys, flags, expected, roadway_path):
    argv = [flags[0], str(roadway_path), *flags[1:], "--out", str(tmp_path / "out")]
    with pytest.raises(SystemExit) as info:
        main(argv)
    assert info.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err[-1].startswith(f"asdtrrt {flags[0]}: error: {expected}"), err
    assert "Traceback" not in "\n".join(err)
    assert not (tmp_path / "out").exists()


def _module(*args, timeout=60):
    return subprocess.run([sys.executable, "-m", "asdtrrt_ompl", *args], capture_output=True,
                          text=True, timeout=timeout)


def test_subprocess_bomb_and_binary_files_exit_2_with_one_line(tmp_path, roadway_path):
    binary = tmp_path / "photo.yaml"
    binary.write_bytes(b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR" + bytes(range(256)))
    for path, words in ((_bomb(tmp_path, roadway_path), "aliases are expanded"),
                        (binary, "not a text file")):
        start = time.monotonic()
        done = _module("check", str(path))
        assert time.monotonic() - start < 3 * HANG
        lines = done.stderr.strip().splitlines()
        assert done.returncode == 2, done.stderr
        assert len(lines) == 1 and "Traceback" not in done.stderr, done.stderr
        assert lines[0].startswith(f"error: {path}: ") and words in lines[0]


@pytest.mark.slow
def test_subprocess_plan_on_a_2d_map_exits_2_with_one_line(tmp_path):
    done = _module("plan", str(PLANE2D), "--time", "1", "--out", str(tmp_path / "out"))
    assert done.returncode == 2
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and "needed here" in lines[0], done.stderr
    assert not (tmp_path / "out").exists()


def test_impossible_2d_maps_through_check(tmp_path, capsys):
    base = yaml.safe_load(PLANE2D.read_text())
    cases = [({"collision_resolution": 5}, "collision_resolution: 5 mm is coarser"),
             ({"cloud_spacing": 1e-7}, "cloud_spacing: 1e-07 mm would sample"),
             ({"bounds": {"low": [0, 0], "high": [1e300, 1e300]}}, "bounds.high[0]")]
    for change, words in cases:
        data = copy.deepcopy(base)
        data.update(change)
        path = tmp_path / "map.yaml"
        path.write_text(yaml.safe_dump(data, sort_keys=False))
        assert main(["check", str(path)]) == 2
        line = _one_error_line(capsys)
        assert line.startswith(f"error: {path}: ") and words in line, line


def test_plan_refuses_a_wrong_planner_name_before_any_work(tmp_path, capsys, monkeypatch,
                                                           roadway_path):
    # The problem is never loaded: a wrong name costs no straight-line or planning work.
    import asdtrrt_ompl.problem.roadway as roadway

    def fail(*args, **kwargs):
        raise AssertionError("the problem was loaded before the planner name was checked")

    monkeypatch.setattr(roadway, "load_problem", fail)
    out = tmp_path / "plan"
    assert main(["plan", str(roadway_path), "--planner", "DTRR", "--out", str(out)]) == 2
    line = _one_error_line(capsys)
    assert "unknown planner 'DTRR' (did you mean DTRRT?)" in line
    # Display names of the planner files and registry names are both listed.
    for name in ("DTRRT", "RRTConnect+cut", "ASDTRRT-raw", "RRTConnect", "AORRTC"):
        assert f" {name}," in line or line.endswith(f" {name}")
    assert not out.exists()


@pytest.mark.parametrize("name", ["DTRRT", "RRTConnect"])
def test_plan_accepts_display_and_registry_names(name):
    from asdtrrt_ompl.cli.plan import planner_config_or_refuse

    assert planner_config_or_refuse(name).display_name == name
