"""Output directories: nothing of the user's is ever deleted or replaced (run.py, plot.py,
plan), --force replaces only our own outputs, --resume extends a campaign, normal modes."""

from __future__ import annotations

import json
import os
import signal
import sqlite3
import stat
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pytest

from asdtrrt_ompl.errors import UsageError
from asdtrrt_ompl.outputs.safe_dir import LOCK, MANIFEST, Layout, OutputDir

ROOT = Path(__file__).resolve().parents[2]
PLANE2D = str(ROOT / "problems" / "plane2d.yaml")
FAST = ["--planners", "RRTConnect", "--runs", "2", "--time", "1", "--quiet"]


def _run_py(*args, cwd=ROOT, timeout=240):
    return subprocess.run([sys.executable, str(ROOT / "benchmark" / "run.py"), *args],
                          cwd=cwd, capture_output=True, text=True, timeout=timeout)


def _one_error_line(done, *words):
    lines = done.stderr.strip().splitlines()
    assert done.returncode == 2, done.stderr[-2000:]
    assert len(lines) == 1 and lines[0].startswith("run.py: error: "), done.stderr
    for word in words:
        assert word in lines[0], lines[0]


def _db_runs(db) -> list[tuple]:
    with sqlite3.connect(db) as conn:
        return conn.execute("SELECT run, shard FROM runs ORDER BY run").fetchall()


def _read_only_dir(tmp_path: Path) -> Path:
    """A directory nobody may write in (root ignores permission bits: use sysfs)."""
    if os.geteuid() == 0:
        if not Path("/sys/kernel").is_dir():
            pytest.skip("no read-only directory available to root")
        return Path("/sys/kernel")
    d = tmp_path / "ro"
    d.mkdir()
    d.chmod(0o555)
    return d


# -- the shared rules ---------------------------------------------------------------------
def test_output_dir_modes_ownership_and_force(tmp_path):
    old = os.umask(0o022)
    try:
        out = OutputDir(tmp_path / "a" / "b", "tool", Layout(files=("x.txt",), dirs=("d",)))
        out.check().open()
        out.write_text("x.txt", "1\n")
        out.claim("d/y.txt").write_text("2\n")
    finally:
        os.umask(old)
    root = tmp_path / "a" / "b"
    assert stat.S_IMODE(root.stat().st_mode) == 0o755
    assert stat.S_IMODE((root / "d").stat().st_mode) == 0o755
    assert stat.S_IMODE((root / "x.txt").stat().st_mode) == 0o644
    (root / "thesis.tex").write_text("mine")
    # Not empty: refused without force; force keeps the user's file and removes ours.
    with pytest.raises(UsageError, match="not empty"):
        OutputDir(root, "tool", Layout(files=("x.txt",))).check()
    again = OutputDir(root, "tool", Layout(files=("x.txt",), dirs=("d",)), "force").check()
    again.open()
    assert sorted(p.name for p in root.iterdir()) == [LOCK, MANIFEST, "thesis.tex"]  # open: locked
    assert (root / "thesis.tex").read_text() == "mine"
    # A file of the user's where an output goes: refused, and nothing is touched.
    (root / "x.txt").write_text("user's")
    with pytest.raises(UsageError, match="did not write.*x.txt"):
        OutputDir(root, "tool", Layout(files=("x.txt",)), "force").check()
    with pytest.raises(UsageError, match="exists and was not written"):
        again.claim("x.txt")
    assert (root / "x.txt").read_text() == "user's"
    # Another tool's directory is not ours to replace; a file is not a directory.
    with pytest.raises(UsageError, match="holds the outputs of tool"):
        OutputDir(root, "other", Layout(), "force").check()
    with pytest.raises(UsageError, match="not a directory"):
        OutputDir(root / "thesis.tex", "tool").check()
    with pytest.raises(UsageError, match="nothing to resume"):
        OutputDir(tmp_path / "new", "tool", mode="resume").check()
    with pytest.raises(UsageError, match="not writable|cannot be created"):
        OutputDir(_read_only_dir(tmp_path), "tool").check()


def test_a_killed_writer_leaves_its_files_recognisable(tmp_path):
    out = OutputDir(tmp_path / "o", "tool", Layout(dirs=("logs",))).check().open()
    log = out.claim("logs/a.log")
    log.write_text("partial")  # ... and the writer is killed here
    # While a writer lives, nobody else writes there.
    manifest = tmp_path / "o" / MANIFEST
    data = json.loads(manifest.read_text())
    other = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)"])
    try:
        data["writer"]["pid"] = other.pid
        manifest.write_text(json.dumps(data))
        with pytest.raises(UsageError, match=f"another process \\(pid {other.pid}\\)"):
            OutputDir(tmp_path / "o", "tool", Layout(dirs=("logs",)), "force").check()
    finally:
        other.kill()
        other.wait()
    # Dead: a second run refuses to mix into it, --force replaces it.
    with pytest.raises(UsageError, match="not empty"):
        OutputDir(tmp_path / "o", "tool", Layout(dirs=("logs",))).check()
    OutputDir(tmp_path / "o", "tool", Layout(dirs=("logs",)), "force").check().open()
    assert not log.exists()


# -- run.py -------------------------------------------------------------------------------
@pytest.mark.slow
def test_run_py_refuses_unusable_outputs_before_any_work(tmp_path):
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "thesis.tex").write_text("chapter 1")
    t0 = time.monotonic()
    _one_error_line(_run_py(PLANE2D, *FAST, "--out", str(mine)), str(mine), "not empty")
    _one_error_line(_run_py(PLANE2D, *FAST, "--out", str(mine / "thesis.tex")),
                    "not a directory")
    _one_error_line(_run_py(PLANE2D, *FAST, "--out", ".", cwd=mine), "--out .: not empty")
    _one_error_line(_run_py(PLANE2D, *FAST, "--out", str(_read_only_dir(tmp_path) / "x")),
                    "cannot be created")
    assert time.monotonic() - t0 < 60  # refused before planning anything
    assert [p.name for p in mine.iterdir()] == ["thesis.tex"]
    assert (mine / "thesis.tex").read_text() == "chapter 1"


@pytest.mark.slow
def test_run_py_force_replaces_only_its_own_outputs(tmp_path):
    out = tmp_path / "out"
    first = _run_py(PLANE2D, *FAST, "--jobs", "2", "--out", str(out))
    assert first.returncode == 0, first.stderr[-2000:]
    assert sorted(p.name for p in (out / "logs").iterdir()) == ["plane2d.s0.log",
                                                               "plane2d.s1.log"]
    (out / "notes.txt").write_text("keep me")
    (out / "plots" / "figure.png").write_bytes(b"mine")
    refused = _run_py(PLANE2D, *FAST, "--out", str(out), "--force")
    _one_error_line(refused, "plots/figure.png")
    (out / "plots" / "figure.png").unlink()
    again = _run_py(PLANE2D, *FAST, "--runs", "1", "--out", str(out), "--force")
    assert again.returncode == 0, again.stderr[-2000:]
    # The earlier campaign's logs are gone (no stale s1), the user's file is kept.
    assert sorted(p.name for p in (out / "logs").iterdir()) == ["plane2d.s0.log"]
    assert (out / "notes.txt").read_text() == "keep me"
    assert _db_runs(out / "benchmark.db") == [(0, 0)]
    assert (out / "command.txt").read_text().count("\n") == 1


@pytest.mark.slow
def test_run_py_resume_after_sigkill_continues_the_campaign(tmp_path):
    out = tmp_path / "out"
    cmd = [sys.executable, str(ROOT / "benchmark" / "run.py"), PLANE2D, "--planners",
           "RRTConnect", "--runs", "400", "--time", "1", "--out", str(out), "--quiet"]
    proc = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    log = out / "logs" / "plane2d.s0.log"
    deadline = time.monotonic() + 60
    while not log.exists() and time.monotonic() < deadline and proc.poll() is None:
        time.sleep(0.05)
    time.sleep(0.5)
    proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=30)
    time.sleep(1.0)  # the orphaned worker sees its supervisor gone and ends
    assert log.exists()
    # No new campaign mixes into the killed one; --resume extends it.
    _one_error_line(_run_py(PLANE2D, *FAST, "--out", str(out)), "not empty")
    wrong = _run_py(PLANE2D, "--planners", "RRTConnect", "--time", "2", "--out", str(out),
                    "--resume", "--quiet")
    _one_error_line(wrong, "--resume: the time limit")
    done = _run_py(PLANE2D, "--planners", "RRTConnect", "--runs", "2", "--out", str(out),
                   "--resume", "--quiet", "--no-plots")
    assert done.returncode == 0, done.stderr[-2000:]
    runs = [r for r, _ in _db_runs(out / "benchmark.db")]
    # The killed part kept its finished runs; the new ones are numbered after all 400.
    assert runs[-2:] == [400, 401] and len(runs) > 2
    assert runs[:-2] == list(range(len(runs) - 2))
    assert (out / "logs" / "part1-plane2d.s0.log").exists()
    assert len((out / "command.txt").read_text().splitlines()) == 2


@pytest.mark.slow
def test_run_py_quick_writes_a_scratch_directory_not_results(tmp_path):
    results = ROOT / "results" / "plane2d"
    before = sorted((p.name, p.stat().st_mtime) for p in results.iterdir()) \
        if results.is_dir() else []
    done = _run_py(PLANE2D, "--quick", "--planners", "RRTConnect", "--no-plots", "--quiet")
    assert done.returncode == 0, done.stderr[-2000:]
    line = next(s for s in done.stderr.splitlines() if "scratch directory" in s)
    scratch = Path(line.split("scratch directory ", 1)[1].strip())
    try:
        assert scratch.is_relative_to(Path(tempfile.gettempdir()))
        assert (scratch / "benchmark.db").is_file()
    finally:
        for p in sorted(scratch.rglob("*"), reverse=True):  # made by this test's run
            p.rmdir() if p.is_dir() else p.unlink()
        scratch.rmdir()
    after = sorted((p.name, p.stat().st_mtime) for p in results.iterdir()) \
        if results.is_dir() else []
    assert after == before


# -- plot.py and plan ---------------------------------------------------------------------
@pytest.mark.slow
def test_plot_py_never_replaces_a_file_it_did_not_draw(tmp_path):
    out = tmp_path / "out"
    assert _run_py(PLANE2D, *FAST, "--runs", "1", "--out", str(out)).returncode == 0
    plot = [sys.executable, str(ROOT / "benchmark" / "plot.py"), str(out / "benchmark.db")]
    # The default place (next to the database) holds run.py's plots: only --force redraws.
    refused = subprocess.run(plot, capture_output=True, text=True, timeout=120)
    assert refused.returncode == 2 and "not empty" in refused.stderr
    forced = subprocess.run(plot + ["--force"], capture_output=True, text=True, timeout=120)
    assert forced.returncode == 0, forced.stderr
    other = tmp_path / "figures"
    other.mkdir()
    (other / "plane2d_time.png").write_bytes(b"the user's own figure")
    for extra in ([], ["--force"]):
        done = subprocess.run(plot + ["--out", str(other), *extra], capture_output=True,
                              text=True, timeout=120)
        assert done.returncode == 2, done.stderr
    assert (other / "plane2d_time.png").read_bytes() == b"the user's own figure"


def test_plan_refuses_a_busy_out_before_planning(tmp_path, capsys, roadway_path):
    from asdtrrt_ompl.cli.main import main

    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "thesis.tex").write_text("chapter 1")
    problem = str(roadway_path)
    t0 = time.monotonic()
    assert main(["plan", problem, "--out", str(mine)]) == 2
    assert main(["plan", problem, "--out", str(mine / "thesis.tex")]) == 2
    assert time.monotonic() - t0 < 30  # nothing was planned
    err = capsys.readouterr().err
    assert "not empty" in err and "not a directory" in err
    assert [p.name for p in mine.iterdir()] == ["thesis.tex"]
    assert (mine / "thesis.tex").read_text() == "chapter 1"


def test_plan_writes_normal_modes_and_never_over_an_earlier_plan(roadway_plan_dir, capsys,
                                                                   roadway_path):
    from asdtrrt_ompl.cli.main import main

    out, _ = roadway_plan_dir        # planned under umask 022
    files = [p for p in out.rglob("*") if p.is_file()]
    modes = {p.relative_to(out).as_posix(): stat.S_IMODE(p.stat().st_mode) for p in files}
    dirs = [out, *(p for p in out.rglob("*") if p.is_dir())]     # the bag's rosbag/ too
    assert {stat.S_IMODE(d.stat().st_mode) for d in dirs} == {0o755}, dirs
    assert "trajectory.csv" in modes and "rosbag/metadata.yaml" in modes
    assert set(modes.values()) == {0o644}, modes
    assert MANIFEST in modes
    before = {p: p.read_bytes() for p in files}
    assert main(["plan", str(roadway_path), "--out", str(out)]) == 2
    assert "not empty" in capsys.readouterr().err
    assert {p: p.read_bytes() for p in out.rglob("*") if p.is_file()} == before


def test_a_relative_out_claims_paths_made_from_its_root(tmp_path, monkeypatch):
    """``outputs.root / "plots" / name`` lands in ``<out>/plots``, not ``<out>/<out>/plots``,
    when ``--out`` is a path relative to the current directory."""
    from asdtrrt_ompl.outputs.safe_dir import Layout, OutputDir

    monkeypatch.chdir(tmp_path)
    outputs = OutputDir("results/x", "test-tool", Layout(dirs=("plots",))).check()
    outputs.open()
    path = outputs.claim(outputs.root / "plots" / "a.png")
    path.write_text("png")
    assert path == tmp_path / "results" / "x" / "plots" / "a.png"
    assert not (tmp_path / "results" / "x" / "results").exists()


def test_a_path_built_from_a_relative_out_as_given_is_claimed_once(tmp_path, monkeypatch):
    from asdtrrt_ompl.outputs.safe_dir import Layout, OutputDir

    monkeypatch.chdir(tmp_path)
    outputs = OutputDir("results/y", "test-tool", Layout(files=("benchmark.db",))).check()
    outputs.open()
    assert outputs.claim("results/y/benchmark.db") == tmp_path / "results" / "y" / "benchmark.db"
    assert not (tmp_path / "results" / "y" / "results").exists()
