"""``asdtrrt bench`` and ``benchmark/run.py``: one parser, one-line errors, signals."""

from __future__ import annotations

import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml

from asdtrrt_ompl.cli.bench import build_parser
from asdtrrt_ompl.cli.main import build_parser as asdtrrt_parser

ROOT = Path(__file__).resolve().parents[2]
PLANE2D = str(ROOT / "problems" / "plane2d.yaml")


def _options(parser) -> dict[str, str | None]:
    return {opt: action.help for action in parser._actions for opt in action.option_strings}


def test_asdtrrt_bench_has_exactly_run_py_options_each_with_help():
    sub = next(a for a in asdtrrt_parser()._actions if hasattr(a, "choices")
               and isinstance(a.choices, dict) and "bench" in a.choices).choices["bench"]
    ours, theirs = _options(build_parser()), _options(sub)
    assert ours == theirs
    assert {"--force", "--resume", "--jobs", "--scheduler", "--quick"} <= set(ours)
    assert all(text for opt, text in ours.items()), ours
    positional = [a for a in sub._actions if not a.option_strings]
    assert [a.dest for a in positional] == ["problem"] and positional[0].help


@pytest.mark.slow
def test_asdtrrt_bench_runs_as_an_installed_command(tmp_path):
    out = tmp_path / "out"
    done = subprocess.run([sys.executable, "-m", "asdtrrt_ompl", "bench", PLANE2D,
                           "--planners", "RRTConnect", "--runs", "1", "--time", "1",
                           "--out", str(out), "--no-plots", "--quiet"],
                          capture_output=True, text=True, timeout=240)
    assert done.returncode == 0, done.stderr[-2000:]
    assert (out / "benchmark.db").is_file()
    assert (out / "command.txt").read_text().startswith("asdtrrt bench ")
    assert "leaked" not in done.stderr


@pytest.mark.slow
def test_an_unreachable_key_pose_is_one_line_and_writes_nothing(tmp_path, roadway_path):
    data = yaml.safe_load(roadway_path.read_text())
    data["task"]["key_poses"]["e"]["tcp"] = [2400, 2720, 4500]  # above reach, under roof
    bad = tmp_path / "unreachable.yaml"
    bad.write_text(yaml.safe_dump(data, sort_keys=False))
    out = tmp_path / "out"
    done = subprocess.run([sys.executable, str(ROOT / "benchmark" / "run.py"), str(bad),
                           "--quick", "--out", str(out)], capture_output=True, text=True,
                          timeout=240)
    lines = done.stderr.strip().splitlines()
    assert done.returncode == 1, done.stderr[-2000:]
    assert len(lines) == 1 and lines[0].startswith("run.py: error: "), done.stderr
    assert "key pose e" in lines[0]
    assert not out.exists()


@pytest.mark.slow
def test_an_unreachable_scheduler_fails_fast_in_one_line(tmp_path):
    t0 = time.monotonic()
    done = subprocess.run([sys.executable, str(ROOT / "benchmark" / "run.py"), PLANE2D,
                           "--planners", "RRTConnect", "--scheduler", "tcp://127.0.0.1:9",
                           "--out", str(tmp_path / "out")], capture_output=True, text=True,
                          timeout=120)
    assert time.monotonic() - t0 < 25
    lines = done.stderr.strip().splitlines()
    assert done.returncode == 1 and len(lines) == 1, done.stderr
    assert lines[0].startswith("run.py: error: --scheduler tcp://127.0.0.1:9: cannot reach")
    assert not (tmp_path / "out").exists()


def _start(out: Path, *extra):
    cmd = [sys.executable, str(ROOT / "benchmark" / "run.py"), PLANE2D, "--planners",
           "RRTConnect,ASDTRRT", "--runs", "400", "--out", str(out), "--no-plots", "--quiet",
           *extra]
    proc = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                            text=True)
    log = out / "logs" / "plane2d.s0.log"
    deadline = time.monotonic() + 60
    while not log.exists() and time.monotonic() < deadline and proc.poll() is None:
        time.sleep(0.05)
    assert log.exists(), proc.stderr.read() if proc.poll() is not None else "no log"
    time.sleep(0.3)
    return proc


@pytest.mark.slow
def test_sigterm_exits_143_and_keeps_the_finished_runs(tmp_path):
    proc = _start(tmp_path / "out")
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 143, err[-2000:]
    assert "STOPPED EARLY" in (tmp_path / "out" / "summary.md").read_text()
    assert "leaked" not in err


@pytest.mark.slow
def test_a_double_signal_stops_at_once_and_leaves_no_temporary_file(tmp_path):
    out = tmp_path / "out"
    proc = _start(out, "--jobs", "2")
    proc.send_signal(signal.SIGINT)
    time.sleep(0.1)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err[-2000:]
    assert "leaked" not in err and "Traceback" not in err
    assert not [p for p in out.rglob("*") if ".tmp" in p.name]
    assert (out / "benchmark.db").is_file()
