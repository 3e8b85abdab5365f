"""The generic benchmark: its report follows the numbers of the database, and
``benchmark/generic.py`` runs its campaign through the benchmark machinery."""

from __future__ import annotations

import sqlite3
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

from asdtrrt_ompl.studies.generic.report import (
    family_of,
    guidance_findings,
    guidance_rows,
    stats,
    summary_markdown,
    world_targets,
)

ROOT = Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "benchmark" / "generic.py"


def runs_frame(rows):
    """A runs table as ``read_runs`` gives it: one row per (experiment, planner, time,
    path, clipping segments)."""
    return pd.DataFrame([{"experiment": e, "planner": p, "status": 6, "time": t,
                          "solution_length": length, "exact_clipping_segments": clip}
                         for e, p, t, length, clip in rows])


def test_targets_follow_the_medians_world_by_world():
    runs = runs_frame([
        ("circles2d-w0", "ASDTRRT", 0.5, 0.8, 0), ("circles2d-w0", "ASDTRRT", 0.7, 0.8, 0),
        ("circles2d-w0", "RRTConnect+simplify", 1.0, 1.0, 1),
        ("circles2d-w0", "ASDTRRT-noGuidance", 1.2, 1.0, 0),
        ("boxes4d-w0", "ASDTRRT", 1.2, 0.95, 1),
        ("boxes4d-w0", "RRTConnect+simplify", 1.0, 1.0, 0),
        ("plane2d", "ASDTRRT", 0.02, 120.0, 0), ("plane2d", "RRTConnect", 0.01, 150.0, 0),
    ])
    table = stats(runs)
    lines = [v.line for v in world_targets(table, ["circles2d-w0", "boxes4d-w0", "plane2d"])]
    time, path, clipping, own, moonshot = lines
    assert time.startswith("MISS") and "boxes4d-w0 1.20" in time and "circles" not in \
        time.split(";")[1]
    assert path.startswith("MISS") and "boxes4d-w0 0.95" in path
    assert clipping.startswith("MISS") and "1 of 4 paths in 3 worlds" in clipping
    assert own.startswith("MISS") and "<= 1.5 x" in own and "plane2d 2.00" in own
    assert moonshot.startswith("MISS") and "plane2d 2.00" in moonshot
    rows = guidance_rows(table, ["circles2d-w0", "boxes4d-w0"])
    assert rows == [["circles2d-w0", "2/2", "1/1", "0.500", "0.800"]]
    assert guidance_findings(rows)[0].startswith("circles2d: median time ratio 0.500")
    assert family_of("boxes7d-w12") == "boxes7d" and family_of("plane2d") == "plane2d"
    text = summary_markdown(runs, "python benchmark/generic.py", "note")
    assert "## Targets" in text and "| boxes4d-w0 | ASDTRRT | 1/1 |" in text


def test_a_target_passes_only_when_every_world_meets_it():
    runs = runs_frame([("w-w0", "ASDTRRT", 0.5, 0.8, 0),
                       ("w-w0", "RRTConnect+simplify", 1.0, 1.0, 0)])
    time, path, clipping, own, moonshot = (v.line for v in world_targets(stats(runs), ["w-w0"]))
    assert time.startswith("PASS") and path.startswith("PASS")
    assert clipping.startswith("PASS") and own.startswith("N/A") and moonshot.startswith("N/A")


def _script(*args):
    return subprocess.run([sys.executable, str(SCRIPT), *map(str, args)], cwd=ROOT,
                          capture_output=True, text=True, timeout=600)


@pytest.mark.slow
def test_script_runs_a_campaign_and_reports_from_its_database(tmp_path):
    out = tmp_path / "generic"
    done = _script("--runs", 2, "--time", 5, "--jobs", 1, "--worlds", "circles2d=1",
                   "--no-plane2d", "--no-approach", "--out", out)
    assert done.returncode == 0, done.stderr[-2000:]
    summary = (out / "summary.md").read_text()
    assert "Targets (fixed in advance" in summary and "ASDTRRT-noGuidance" in summary
    assert (out / "command.txt").read_text().startswith("python benchmark/generic.py --runs 2")
    with sqlite3.connect(out / "benchmark.db") as conn:
        planners = {r[0] for r in conn.execute("SELECT name FROM plannerConfigs")}
        clips = conn.execute("SELECT exact_clipping_segments, clearance_guidance FROM runs "
                             "JOIN plannerConfigs ON runs.plannerid = plannerConfigs.id "
                             "WHERE plannerConfigs.name = 'geometric_ASDTRRT'").fetchall()
    assert {"geometric_ASDTRRT", "geometric_ASDTRRT-noGuidance", "geometric_RRTConnect",
            "geometric_RRTConnect+simplify", "geometric_BiTRRT+simplify",
            "geometric_RRTstar"} <= planners
    assert clips == [(0.0, 1.0), (0.0, 1.0)]


@pytest.mark.slow
@pytest.mark.parametrize("args,message", [
    (("--worlds", "spheres=2"), "--worlds: bad entry 'spheres=2'"),
    (("--worlds", "circles2d=0", "--no-plane2d", "--no-approach"), "nothing to run"),
])
def test_script_refuses_bad_input_in_one_line(tmp_path, args, message):
    done = _script(*args, "--out", tmp_path / "x")
    assert done.returncode == 2 and message in done.stderr
    assert len(done.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "x").exists()


@pytest.mark.slow
def test_script_refuses_a_bad_number_with_the_shared_argument_type(tmp_path):
    done = _script("--runs", 0, "--out", tmp_path / "x")
    assert done.returncode == 2 and "argument --runs: must be at least 1" in done.stderr
    assert not (tmp_path / "x").exists()
