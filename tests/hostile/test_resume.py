"""``--resume`` after SIGTERM fills the runs the stop left out: no gaps in the run numbers,
the same count for every planner, and a summary that says what it has.
"""

from __future__ import annotations

import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PLANE2D = str(ROOT / "problems" / "plane2d.yaml")
PLANNERS = ("RRTConnect", "ASDTRRT")
RUNS = 40


def _bench(*argv, out: Path):
    return [sys.executable, str(ROOT / "benchmark" / "run.py"), PLANE2D, "--out", str(out),
            "--no-plots", "--quiet", *argv]


def _runs(db: Path) -> dict[str, list[int]]:
    with sqlite3.connect(db) as conn:
        rows = conn.execute("SELECT p.name, r.run FROM runs r JOIN plannerConfigs p "
                            "ON r.plannerid = p.id").fetchall()
    out: dict[str, list[int]] = {}
    for name, run in rows:
        out.setdefault(name.removeprefix("geometric_"), []).append(int(run))
    return {k: sorted(v) for k, v in out.items()}


def _stopped_campaign(out: Path) -> None:
    proc = subprocess.Popen(_bench("--planners", ",".join(PLANNERS), "--runs", str(RUNS),
                                   "--jobs", "2", out=out),
                            cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                            text=True)
    logs = [out / "logs" / f"plane2d.s{k}.log" for k in range(2)]
    deadline = time.monotonic() + 240
    while not all(p.exists() for p in logs) and proc.poll() is None and \
            time.monotonic() < deadline:
        time.sleep(0.05)  # polling for the marker (both shards have a run), not a wait
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=240)
    assert proc.returncode == 143, err[-2000:]


@pytest.mark.slow
def test_resume_after_sigterm_fills_every_run_with_no_gap(tmp_path):
    out = tmp_path / "out"
    _stopped_campaign(out)
    first = _runs(out / "benchmark.db")
    assert sum(map(len, first.values())) < RUNS * len(PLANNERS)
    summary = (out / "summary.md").read_text()
    assert "STOPPED EARLY" in summary and "finished runs per planner" in summary
    for name in PLANNERS:
        assert f"{name} {len(first.get(name, []))}" in summary
    done = subprocess.run(_bench("--resume", out=out), cwd=ROOT, capture_output=True,
                          text=True, timeout=600)
    assert done.returncode in (0, 1), done.stderr[-2000:]
    assert "runs the earlier stop left out" in done.stderr
    after = _runs(out / "benchmark.db")
    assert after == {name: list(range(RUNS)) for name in PLANNERS}, after
    summary = (out / "summary.md").read_text()
    assert "STOPPED EARLY" not in summary and f"{RUNS} runs" in summary
    # More runs afterwards continue the numbering where the campaign ends.
    done = subprocess.run(_bench("--resume", "--runs", "2", out=out), cwd=ROOT,
                          capture_output=True, text=True, timeout=600)
    assert done.returncode in (0, 1), done.stderr[-2000:]
    assert _runs(out / "benchmark.db") == {name: list(range(RUNS + 2)) for name in PLANNERS}
    assert f"{RUNS + 2} runs" in (out / "summary.md").read_text()


@pytest.mark.slow
def test_a_second_bench_into_a_running_campaign_is_refused(tmp_path):
    out = tmp_path / "out"
    first = subprocess.Popen(_bench("--planners", ",".join(PLANNERS), "--runs", "400",
                                    out=out), cwd=ROOT, stdout=subprocess.DEVNULL,
                             stderr=subprocess.PIPE, text=True)
    try:
        log = out / "logs" / "plane2d.s0.log"
        deadline = time.monotonic() + 240
        while not log.exists() and first.poll() is None and time.monotonic() < deadline:
            time.sleep(0.05)
        for extra in ((), ("--resume",), ("--force",)):
            second = subprocess.run(_bench("--planners", "RRTConnect", "--runs", "1", *extra,
                                           out=out), cwd=ROOT, capture_output=True,
                                    text=True, timeout=240)
            lines = second.stderr.strip().splitlines()
            assert second.returncode == 2, (extra, second.stderr[-1000:])
            assert lines[-1].endswith(f"another process (pid {first.pid}) is writing into "
                                      "it"), (extra, lines)
    finally:
        first.send_signal(signal.SIGTERM)
        first.communicate(timeout=240)
    assert first.returncode == 143
