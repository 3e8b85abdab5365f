"""``plan`` writes the replay and the ROS trajectory quietly; ``view`` re-creates the replay."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest
import yaml

from asdtrrt_ompl.cli.main import main
from asdtrrt_ompl.outputs.trajectory_csv import read_trajectory_csv

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def plan_dir(roadway_plan_dir):
    """One plan of the roadway task, run as a user runs it, and everything it printed."""
    return roadway_plan_dir


def test_plan_prints_progress_but_no_ompl_info_lines(plan_dir):
    _, printed = plan_dir
    assert "segment a2-f" in printed and "wrote " in printed
    assert "Info:" not in printed


def test_plan_writes_replay_and_joint_trajectory(plan_dir, roadway_path):
    out, _ = plan_dir
    page = (out / "replay.html").read_text()
    assert 0.5e6 < len(page) < 5e6 and "MeshCat.Viewer" in page
    msg = json.loads((out / "joint_trajectory.json").read_text())
    table = read_trajectory_csv(out / "trajectory.csv")
    assert msg["joint_names"] == ["j1", "j2", "j3", "j4", "j5", "j6"]
    assert msg["header"]["frame_id"] == "world"
    assert len(msg["points"]) == len(table.times)
    t = np.array([p["time_from_start"]["sec"] + 1e-9 * p["time_from_start"]["nanosec"]
                  for p in msg["points"]])
    np.testing.assert_allclose(t, table.times, atol=1e-9)
    for key, col in (("positions", table.q), ("velocities", table.qd),
                     ("accelerations", table.qdd)):
        np.testing.assert_allclose([p[key] for p in msg["points"]], col, rtol=1e-10,
                                   atol=1e-10)
    assert all(p["effort"] == [] for p in msg["points"])
    assert yaml.safe_load((out / "joint_trajectory.json").read_text()) == msg   # YAML too
    summary = json.loads((out / "summary.json").read_text())
    assert Path(summary["problem_path"]) == roadway_path.resolve()


def test_view_recreates_the_replay_byte_for_byte_and_never_replaces_a_file(plan_dir,
                                                                           tmp_path, capsys,
                                                                           monkeypatch,
                                                                           roadway_path):
    out, _ = plan_dir
    before = (out / "replay.html").read_bytes()
    assert main(["view", str(out)]) == 2                  # replay.html is there: refused
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "never overwrites" in err[0]
    assert (out / "replay.html").read_bytes() == before
    again = tmp_path / "again.html"
    assert main(["view", str(out), "--out", str(again)]) == 0
    assert again.read_bytes() == before
    # A directory copied elsewhere: --problem names the problem file.
    moved = tmp_path / "moved"
    moved.mkdir()
    for name in ("trajectory.csv", "summary.json"):
        shutil.copy(out / name, moved / name)
    doc = json.loads((moved / "summary.json").read_text())
    doc["problem_path"] = str(tmp_path / "gone" / "roadway.yaml")
    (moved / "summary.json").write_text(json.dumps(doc))
    capsys.readouterr()
    monkeypatch.chdir(tmp_path)              # no problems/roadway.yaml here either
    assert main(["view", str(moved)]) == 2
    err = capsys.readouterr().err
    assert "problem_path" in err and "--problem" in err
    assert main(["view", str(moved), "--problem", str(roadway_path)]) == 0
    assert (moved / "replay.html").read_bytes() == before
    assert sorted(p.name for p in moved.iterdir()) == ["replay.html", "summary.json",
                                                       "trajectory.csv"]


def test_view_reads_a_committed_plan_written_before_each_key_appeared_once(tmp_path,
                                                                           roadway_path):
    committed = ROOT / "results" / "roadway-plan" / "quintic"
    again = tmp_path / "again.html"
    assert main(["view", str(committed), "--problem", str(roadway_path), "--out",
                 str(again)]) == 0
    assert again.read_bytes() == (committed / "replay.html").read_bytes()


def test_view_refuses_bad_directories_with_one_line(plan_dir, tmp_path, capsys,
                                                    roadway_path):
    out, _ = plan_dir
    assert main(["view", str(tmp_path / "nothing")]) == 2
    assert "not a directory" in capsys.readouterr().err
    empty = tmp_path / "empty"
    empty.mkdir()
    assert main(["view", str(empty)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "summary.json: not found" in err[0]
    # A problem whose arm stands elsewhere: the trajectory is not its plan.
    data = yaml.safe_load(roadway_path.read_text())
    data["robot"]["mount"]["xyz"] = [2800, -2000, 1000]
    other = tmp_path / "other.yaml"
    other.write_text(yaml.safe_dump(data, sort_keys=False))
    assert main(["view", str(out), "--problem", str(other),
                 "--out", str(tmp_path / "x.html")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "not a plan of this problem" in err[0]
    assert not (tmp_path / "x.html").exists()
