"""A full disk (or a quota, or any ``OSError`` while writing outputs) is one line.

The failure is injected, never made by filling a disk: the one place a file's bytes are
written (``asdtrrt_ompl.files._write_all``, under every atomic write and the manifest), the
lock's record, and the database build raise ``OSError(ENOSPC)`` (or ``EDQUOT``, or
sqlite's "database or disk is full").  Each test checks the exit status (1: the job failed,
the input was fine), the one line naming the file, and what is left in ``--out``: nothing
finished lost, nothing marked complete that is not, no lock and no temporary file.
"""

from __future__ import annotations

import errno
import io
import json
import os
import sqlite3
from contextlib import redirect_stderr, redirect_stdout
from pathlib import Path

import pytest

import asdtrrt_ompl.files as files
from asdtrrt_ompl.cli import bench as cli_bench
from asdtrrt_ompl.cli.main import main
from asdtrrt_ompl.outputs import dir_lock
from asdtrrt_ompl.outputs.manifest import MANIFEST

ROOT = Path(__file__).resolve().parents[2]
ROADWAY = ROOT / "problems" / "roadway.yaml"
PLANE2D = ROOT / "problems" / "plane2d.yaml"
BENCH = [str(PLANE2D), "--planners", "RRTConnect", "--runs", "2", "--time", "1", "--no-plots",
         "--quiet"]


def _full(code: int = errno.ENOSPC) -> OSError:
    return OSError(code, os.strerror(code))


def fail_writes(monkeypatch, name: str | None = None, code: int = errno.ENOSPC,
                after: int = 0) -> None:
    """Make writing a file named ``name`` (any file if None) fail with ``code``, after
    ``after`` such writes went through."""
    real = files._write_all
    seen = [0]

    def write_all(fd, raw, target):
        if name is None or Path(target).name == name:
            seen[0] += 1
            if seen[0] > after:
                os.close(fd)
                raise _full(code)
        real(fd, raw, target)
    monkeypatch.setattr(files, "_write_all", write_all)


def _leftovers(root: Path) -> list[str]:
    """Locks and temporary files anywhere under ``root``."""
    if not root.exists():
        return []
    return sorted(str(p.relative_to(root)) for p in root.rglob("*")
                  if p.name.startswith((dir_lock.LOCK, files.TMP_PREFIX, ".asdtrrt-staging-"))
                  or p.name.endswith(".tmp") or ".tmp-" in p.name)


def _status(root: Path) -> str | None:
    return json.loads((root / MANIFEST).read_text(encoding="utf-8")).get("status")


def _main(argv) -> tuple[int, list[str]]:
    err = io.StringIO()
    with redirect_stdout(io.StringIO()), redirect_stderr(err):
        code = main(argv)
    return code, err.getvalue().strip().splitlines()


def _bench(argv) -> tuple[int, list[str]]:
    err = io.StringIO()
    with redirect_stdout(io.StringIO()), redirect_stderr(err):
        code = cli_bench.main(argv, prog="run.py")
    return code, err.getvalue().strip().splitlines()


# -- plan -----------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def planned(tmp_path_factory):
    """One real plan's task result, so that each failure below costs no planning."""
    import asdtrrt_ompl.task.plan as task_plan

    results = []
    real = task_plan.run_task

    def keep(*args, **kwargs):
        results.append(real(*args, **kwargs))
        return results[-1]
    task_plan.run_task = keep
    try:
        code, err = _main(["plan", str(ROADWAY), "--out",
                           str(tmp_path_factory.mktemp("planned") / "plan")])
    finally:
        task_plan.run_task = real
    assert code == 0, err
    return results[0]


def _replay_plan(monkeypatch, planned) -> None:
    import asdtrrt_ompl.task.plan as task_plan

    monkeypatch.setattr(task_plan, "run_task", lambda *args, **kwargs: planned)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["summary.json", "command.txt", MANIFEST])
@pytest.mark.parametrize("existed", [False, True])
def test_plan_on_a_full_disk_is_one_line_and_leaves_out_as_it_was(
        tmp_path, monkeypatch, planned, name, existed):
    out = tmp_path / "plan"
    if existed:
        out.mkdir()
    _replay_plan(monkeypatch, planned)
    fail_writes(monkeypatch, name)
    code, err = _main(["plan", str(ROADWAY), "--out", str(out)])
    assert code == 1, err
    assert err[-1].startswith("error: cannot write ") and \
        err[-1].endswith(f"{name}: No space left on device"), err
    assert not any("Traceback" in line for line in err)
    assert (sorted(p.name for p in out.iterdir()) == [] if existed else not out.exists())


@pytest.mark.slow
@pytest.mark.parametrize("after", [1, 3, 6])
def test_plan_whose_manifest_fills_the_disk_midway_is_never_complete(
        tmp_path, monkeypatch, planned, after):
    out = tmp_path / "plan"
    _replay_plan(monkeypatch, planned)
    fail_writes(monkeypatch, MANIFEST, after=after)
    code, err = _main(["plan", str(ROADWAY), "--out", str(out)])
    assert code == 1 and "No space left on device" in err[-1], err
    assert _leftovers(out) == []
    if out.exists():
        assert _status(out) != "complete"
        # A rerun with --force takes the directory over (the writer is gone).
        monkeypatch.setattr(files, "_write_all", _real_write_all)
        code, err = _main(["plan", str(ROADWAY), "--force", "--out", str(out)])
        assert code == 0, err
        assert _status(out) == "complete" and (out / "summary.json").is_file()


_real_write_all = files._write_all


@pytest.mark.parametrize("code_", [errno.ENOSPC, errno.EDQUOT])
def test_a_lock_that_cannot_be_written_is_one_line_before_any_planning(tmp_path, monkeypatch,
                                                                       code_):
    def full(path, text):
        raise _full(code_)
    monkeypatch.setattr(dir_lock, "_write_new", full)
    out = tmp_path / "plan"
    code, err = _main(["plan", str(ROADWAY), "--out", str(out)])
    assert code == 1 and err == [f"error: cannot write {out / dir_lock.LOCK}: "
                                 f"{os.strerror(code_)}"], err
    assert not out.exists()


# -- bench ----------------------------------------------------------------------------------
def test_bench_whose_database_fills_the_disk_keeps_its_runs_and_is_not_complete(
        tmp_path, monkeypatch):
    import ompl.tools as ot

    def full(*args, **kwargs):
        raise sqlite3.OperationalError("database or disk is full")
    monkeypatch.setattr(ot, "readBenchmarkLog", full)
    out = tmp_path / "bench"
    code, err = _bench([*BENCH, "--out", str(out)])
    assert code == 1, err
    assert err[-1] == f"run.py: error: cannot write {out / 'benchmark.db'}: database or disk " \
                      "is full", err
    assert _status(out) == "stopped"
    assert not (out / "benchmark.db").exists() and not (out / "summary.md").exists()
    logs = sorted((out / "logs").glob("*.log"))
    assert logs and all(p.stat().st_size for p in logs)   # the finished runs are kept
    assert _leftovers(out) == []
    # The runs kept are taken up again: --resume builds the report from them.
    monkeypatch.undo()
    code, err = _bench([*BENCH[:-1], "--quiet", "--resume", "--out", str(out)])
    assert code == 0, err
    assert _status(out) == "complete" and (out / "summary.md").is_file()


@pytest.mark.parametrize("name", ["summary.md", "summary.csv"])
@pytest.mark.parametrize("code_", [errno.ENOSPC, errno.EDQUOT])
def test_bench_whose_report_fills_the_disk_is_one_line_and_not_complete(tmp_path, monkeypatch,
                                                                        name, code_):
    fail_writes(monkeypatch, name, code_)
    out = tmp_path / "bench"
    code, err = _bench([*BENCH, "--out", str(out)])
    assert code == 1, err
    assert err[-1] == f"run.py: error: cannot write {out / name}: {os.strerror(code_)}", err
    assert _status(out) == "stopped"
    assert (out / "benchmark.db").is_file() and not (out / name).exists()
    assert _leftovers(out) == []


# -- export and workspace --------------------------------------------------------------------
@pytest.mark.parametrize("name", ["kinematics.yaml", "scene.json", "robot.urdf"])
@pytest.mark.parametrize("existed", [False, True])
def test_export_on_a_full_disk_is_one_line_and_leaves_nothing(tmp_path, monkeypatch, name,
                                                              existed):
    out = tmp_path / "ros"
    if existed:
        out.mkdir()
    fail_writes(monkeypatch, name)
    code, err = _main(["export", str(ROADWAY), "--out", str(out)])
    assert code == 1, err
    assert err == [f"error: cannot write {out / name}: No space left on device"], err
    assert sorted(p.name for p in tmp_path.iterdir()) == (["ros"] if existed else [])
    assert not existed or list(out.iterdir()) == []


@pytest.mark.parametrize("code_", [errno.ENOSPC, errno.EROFS])
def test_workspace_on_a_full_disk_is_one_line_and_leaves_nothing(tmp_path, monkeypatch,
                                                                 code_):
    from asdtrrt_ompl.outputs import workspace_plot

    def full(*args, **kwargs):
        raise OSError(code_, os.strerror(code_), str(args[0]))
    monkeypatch.setattr(workspace_plot, "write_workspace_csv", full)
    out = tmp_path / "ws"
    code, err = _main(["workspace", str(ROADWAY), "--samples", "10", "--out", str(out)])
    assert code == 1, err
    assert err == [f"error: cannot write {out / 'workspace.csv'}: {os.strerror(code_)}"], err
    assert list(tmp_path.iterdir()) == []
