"""Bad input found after ``--out`` was opened leaves nothing behind.

``run.py plane2d --equal-time`` with a planner set the equal-time protocol refuses once
wrote a manifest and ``command.txt`` first, and the corrected command was then refused as
"not empty".  The generic tests make every campaign step fail with bad input in turn and
check that ``--out`` is exactly as before.
"""

from __future__ import annotations

import importlib.util
import io
import sys
from contextlib import redirect_stderr, redirect_stdout
from pathlib import Path

import pytest

import asdtrrt_ompl.bench as bench
from asdtrrt_ompl.bench import campaign as campaign_module
from asdtrrt_ompl.cli import bench as cli_bench
from asdtrrt_ompl.errors import CommandError, UsageError

ROOT = Path(__file__).resolve().parents[2]
PLANE2D = ROOT / "problems" / "plane2d.yaml"


def _run(argv) -> tuple[int, list[str]]:
    err = io.StringIO()
    with redirect_stdout(io.StringIO()), redirect_stderr(err):
        code = cli_bench.main(argv, prog="run.py")
    return code, err.getvalue().strip().splitlines()


def _listing(path: Path):
    return sorted(str(p.relative_to(path)) for p in path.rglob("*")) if path.exists() else None


def test_equal_time_without_asdtrrt_writes_nothing_and_the_fix_runs(tmp_path):
    out = tmp_path / "equal_time"
    code, err = _run([str(PLANE2D), "--equal-time", "--planners", "RRTConnect", "--quick",
                      "--out", str(out)])
    assert code == 2 and "--equal-time needs the planner ASDTRRT" in err[-1]
    assert not out.exists()
    code, err = _run([str(PLANE2D), "--equal-time", "--planners", "ASDTRRT", "--runs", "1",
                      "--time", "1", "--no-plots", "--quiet", "--out", str(out)])
    assert code in (0, 1), err  # ran (1: a target missed on one run is fine)
    assert (out / "benchmark.db").is_file()


def _raise(error):
    def fail(*args, **kwargs):
        raise error
    return fail


@pytest.mark.parametrize("error", [UsageError("late bad input"), CommandError("late failure")])
@pytest.mark.parametrize("existed", [False, True])
def test_any_late_error_of_a_campaign_leaves_out_as_it_was(tmp_path, monkeypatch, error,
                                                           existed):
    out = tmp_path / "out"
    if existed:
        out.mkdir()
    before = _listing(out)
    monkeypatch.setattr(campaign_module, "run_campaign", _raise(error))
    code, err = _run([str(PLANE2D), "--planners", "RRTConnect", "--quick", "--out", str(out)])
    assert code in (1, 2) and err[-1].endswith(str(error)), err
    assert _listing(out) == before


def _plane2d_script():
    spec = importlib.util.spec_from_file_location("_plane2d_script", ROOT / "benchmark" /
                                                  "plane2d.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


@pytest.mark.parametrize("existed", [False, True])
def test_plane2d_script_leaves_out_as_it_was_on_a_late_error(tmp_path, monkeypatch, existed):
    script = _plane2d_script()
    out = tmp_path / "out"
    if existed:
        out.mkdir()
    before = _listing(out)
    monkeypatch.setattr(bench, "run_campaign", _raise(UsageError("late bad input")),
                        raising=False)
    err = io.StringIO()
    with redirect_stdout(io.StringIO()), redirect_stderr(err):
        code = script.main(["--runs", "1", "--time", "1", "--planners", "RRTConnect",
                            "--out", str(out)])
    assert code == 2 and "late bad input" in err.getvalue()
    assert _listing(out) == before
