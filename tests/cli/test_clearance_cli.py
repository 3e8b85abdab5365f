"""--clearance on plan, check and the benchmark, and what check says about clearances."""

from __future__ import annotations

import json
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml

from asdtrrt_ompl.cli.main import main

ROOT = Path(__file__).resolve().parents[2]
#: "Within a few seconds" on a loaded 2-core machine (the work is a file read).
FEW_SECONDS = 20.0


def _run(*argv, timeout=120):
    start = time.monotonic()
    done = subprocess.run([sys.executable, *argv], capture_output=True, text=True,
                          timeout=timeout, cwd=ROOT)
    return done, time.monotonic() - start


@pytest.mark.slow
@pytest.mark.parametrize("argv", [
    ["-m", "asdtrrt_ompl", "plan", "PROBLEM", "--clearance", "3000", "--out", "OUT"],
    ["-m", "asdtrrt_ompl", "check", "PROBLEM", "--clearance", "3000"],
    [str(ROOT / "benchmark" / "run.py"), "PROBLEM", "--clearance", "3000", "--out", "OUT"],
])
def test_an_impossible_clearance_is_refused_in_one_line_within_seconds(tmp_path, argv,
                                                                       roadway_path):
    argv = [{"OUT": str(tmp_path / "out"), "PROBLEM": str(roadway_path)}.get(a, a)
            for a in argv]
    done, seconds = _run(*argv)
    assert done.returncode == 2, done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1, done.stderr
    assert "safety.clearance (--clearance): 3000 mm cannot be kept anywhere" in lines[0]
    assert "roadway.yaml" in lines[0]
    assert seconds < FEW_SECONDS
    assert not (tmp_path / "out").exists()


@pytest.mark.slow
def test_check_prints_each_key_pose_and_line_with_its_clearance(capsys, roadway_path):
    assert main(["check", str(roadway_path)]) == 0
    out = capsys.readouterr().out
    assert "safety   clearance 50 mm, self clearance 10 mm, pipe swing 0.5 deg" in out
    for name in ("home", "a1", "c1", "c2", "a2", "f", "d", "e"):
        line = next(row for row in out.splitlines() if row.startswith(f"task     {name} "))
        assert " ok " in line and "clearance" in line and "least margin" in line
    c2 = next(row for row in out.splitlines() if row.startswith("task     c2 "))
    assert "pipe 5.0 mm from bin_floor, exempt contact" in c2
    f = next(row for row in out.splitlines() if row.startswith("task     f "))
    assert "(pipe - drill_mast)" in f
    for line in ("a1-c1", "c2-a2", "d-e"):
        assert f"line     {line}" in out


def test_check_names_the_pose_body_obstacle_and_distance_that_fall_short(capsys, roadway_path):
    assert main(["check", str(roadway_path), "--clearance", "300"]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1
    assert err[0].startswith("check failed: key pose c1: outer_boom is 125 mm from "
                             "bin_side_near (safety.clearance 300 mm"), err[0]


def test_plan_refuses_a_key_pose_closer_than_the_clearance_at_once(tmp_path, capsys, roadway_path):
    data = yaml.safe_load(roadway_path.read_text())
    data["task"]["key_poses"]["f"]["tcp"][2] = 2120   # the pipe 45 mm above the drill mast
    path = tmp_path / "tight.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    start = time.monotonic()
    assert main(["plan", str(path), "--out", str(tmp_path / "out")]) == 1
    assert time.monotonic() - start < 60           # refused before any planning
    err = capsys.readouterr().err.strip().splitlines()[-1]
    assert err.startswith(f"error: {path}: key pose f: pipe is 45 mm from drill_mast "
                          "(safety.clearance 50 mm + 17.5 mm pipe swing"), err
    assert not (tmp_path / "out").exists()


@pytest.mark.slow
def test_plan_records_the_clearance_it_kept(tmp_path, capsys, roadway_path):
    out = tmp_path / "plan"
    assert main(["plan", str(roadway_path), "--clearance", "25", "--seed", "2",
                 "--out", str(out)]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["safety_clearance_m"] == pytest.approx(0.025)
    assert summary["self_clearance_m"] == pytest.approx(0.010)
    assert summary["min_clearance_m"] >= 0.025 - 1e-5
    assert summary["min_self_clearance_m"] >= 0.010 - 1e-5
    assert set(summary["min_clearance_at"]) == {"time_s", "body", "obstacle"}
    assert 0.0 <= summary["min_clearance_at"]["time_s"] <= summary["duration_s"]
    safety = summary["safety"]
    assert set(safety) == {"pipe_swing_deg", "pipe_swing_allowance_m", "exempt"}
    assert safety["pipe_swing_allowance_m"] == pytest.approx(0.01747, abs=1e-5)
    pairs = {tuple(e["pair"]): e["where"] for e in safety["exempt"]}
    assert set(pairs) == {("column", "vehicle"), ("gripper", "grasp_pipe"),
                          ("pipe", "bin_floor"), ("pipe", "vehicle"), ("pipe", "bracket_arm_1"),
                          ("pipe", "bracket_arm_2")}
    assert "d -> e" in pairs[("pipe", "bracket_arm_1")]
    assert "--clearance 25" in (out / "command.txt").read_text()
