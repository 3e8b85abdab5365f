"""A benchmark log cut short at any byte is refused in one line naming it, by every reader
of logs (the database build, ``--resume``), never read half or answered with a traceback.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from asdtrrt_ompl.bench.database import build_database, read_runs
from asdtrrt_ompl.bench.log_check import log_damage
from asdtrrt_ompl.bench.logfile import LogHeader, write_log
from asdtrrt_ompl.bench.records import PlannerRecord
from asdtrrt_ompl.errors import CommandError

ROOT = Path(__file__).resolve().parents[2]


def _run(run: int, time: str) -> dict[str, str]:
    return {"status ENUM": "6", "time REAL": time, "run INTEGER": str(run)}


def _log(path: Path) -> Path:
    """A log of two planners, the first with progress rows."""
    first = PlannerRecord(name="geometric_A", common={"planner": "A", "range": "0.5"},
                          runs=[_run(0, "0.25"), _run(1, "0.5")],
                          progress_names=["iterations INTEGER", "time REAL"],
                          progress=[[{"iterations INTEGER": "1", "time REAL": "0.1"}], []])
    second = PlannerRecord(name="geometric_B", common={"planner": "B"},
                           runs=[_run(0, "0.75")])
    write_log(str(path), "exp", LogHeader("host", "cpu", "setup\n", LogHeader.fallback()
                                          .start_time), [first, second], [1.0, 1.0], 3, 1.0)
    return path


def test_the_whole_log_passes_and_builds(tmp_path):
    log = _log(tmp_path / "whole.log")
    assert log_damage(log) is None
    runs = read_runs(build_database(tmp_path / "db.sqlite", [log]))
    assert sorted(runs["planner"]) == ["A", "A", "B"]


def test_a_log_cut_at_any_byte_is_named_as_damaged(tmp_path):
    data = _log(tmp_path / "whole.log").read_bytes()
    cut = tmp_path / "cut.log"
    for size in range(len(data)):
        cut.write_bytes(data[:size])
        assert log_damage(cut) is not None, (size, data[:size][-40:])


@pytest.mark.parametrize("where", ["Starting at", "time REAL\n", "0; 6; 0.", "geometric_B\n",
                                   "2 runs\n", "1,0.1,"])
def test_the_database_build_refuses_a_cut_log_in_one_line(tmp_path, where):
    """Cut mid-header, in the property list, mid-run-line, between planners, after a run
    count, in the progress rows."""
    whole = _log(tmp_path / "whole.log")
    data = whole.read_bytes()
    at = data.index(where.encode()) + len(where) // 2 + 1
    cut = tmp_path / "cut.log"
    cut.write_bytes(data[:at])
    with pytest.raises(CommandError) as err:
        build_database(tmp_path / "db.sqlite", [whole, cut])
    line = str(err.value)
    assert "\n" not in line and str(cut) in line and "damaged OMPL log" in line
    assert not (tmp_path / "db.sqlite").exists()


@pytest.mark.parametrize("junk", [b"", b"\xff\xfe\n", b"OMPL version 2.0.1\n",
                                  b"1 planners\ngeometric_A\n0 common properties\n"])
def test_other_damaged_logs_are_refused(tmp_path, junk):
    bad = tmp_path / "bad.log"
    bad.write_bytes(junk)
    assert log_damage(bad) is not None


def _bench(out: Path, *argv: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(ROOT / "benchmark" / "run.py"),
                           str(ROOT / "problems" / "plane2d.yaml"), "--planners", "RRTConnect",
                           "--time", "1", "--jobs", "1", "--no-plots", "--quiet", "--out",
                           str(out), *argv], cwd=ROOT, capture_output=True, text=True,
                          timeout=300)


@pytest.mark.slow
def test_resume_after_a_cut_log_says_which_file_in_one_line(tmp_path):
    out = tmp_path / "out"
    assert _bench(out, "--runs", "2").returncode == 0
    log = out / "logs" / "plane2d.s0.log"
    data = log.read_bytes()
    for at in (40, data.index(b"\n0; ") + 3, len(data) - 3):  # header, a run line, the end
        log.write_bytes(data[:at])
        done = _bench(out, "--resume", "--runs", "1")
        assert done.returncode == 1, done.stderr[-2000:]
        lines = done.stderr.strip().splitlines()
        assert len(lines) == 1 and "Traceback" not in done.stderr, done.stderr[-2000:]
        assert str(log) in lines[0] and "damaged OMPL log" in lines[0]
