"""Numbers past what a campaign can hold are refused in one line at every entry point:
``--runs`` (the problem files' limit, a resumed campaign's total too) and a time limit by
one rule (``--time`` of ``bench``, ``plan`` and the scripts, the problem files, the API).
"""

from __future__ import annotations

import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import pytest

from asdtrrt_ompl.api import plan_task
from asdtrrt_ompl.bench.job_protocol import JobRequest, config_record, resolve
from asdtrrt_ompl.bench.spec import ProtocolDefaults, RunProtocol, protocol_record
from asdtrrt_ompl.errors import ProblemError, UsageError
from asdtrrt_ompl.planners.configs import PlannerConfig
from asdtrrt_ompl.problem.limits import MAX_RUNS, MAX_TIME_LIMIT, time_limit_error
from asdtrrt_ompl.problem.plane2d import load_plane2d

ROOT = Path(__file__).resolve().parents[2]
ROADWAY = ROOT / "problems" / "roadway.yaml"
PLANE2D = ROOT / "problems" / "plane2d.yaml"
BAD_TIMES = ["1e10", "1e20", "inf", "nan", "-1", "0", "1000001"]


def _command(*argv: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "asdtrrt_ompl", *argv], cwd=ROOT,
                          capture_output=True, text=True, timeout=120)


def _one_line(done: subprocess.CompletedProcess, flag: str) -> str:
    assert done.returncode == 2, done.stderr[-2000:]
    last = done.stderr.strip().splitlines()[-1]
    assert "Traceback" not in done.stderr and f"argument {flag}:" in last, done.stderr
    return last


@pytest.mark.parametrize("runs", ["1000000000", str(MAX_RUNS + 1), "10" * 20])
def test_bench_refuses_more_runs_than_a_campaign_holds(tmp_path, runs):
    line = _one_line(_command("bench", str(PLANE2D), "--runs", runs, "--out",
                              str(tmp_path / "o")), "--runs")
    assert f"must be at most {MAX_RUNS}" in line or "whole number" in line
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize("command", ["bench", "plan"])
@pytest.mark.parametrize("value", BAD_TIMES[:4])
def test_bench_and_plan_refuse_the_same_time_limits(tmp_path, command, value):
    problem = PLANE2D if command == "bench" else ROADWAY
    line = _one_line(_command(command, str(problem), "--time", value, "--out",
                              str(tmp_path / "o")), "--time")
    assert f"at most {MAX_TIME_LIMIT:g}" in line and repr(value) in line


@pytest.mark.parametrize("value", [float("inf"), float("nan"), -1, 0, 1e10, 1e20, "10", True,
                                   "ten"])
def test_the_api_refuses_a_bad_time_limit_before_any_work(value):
    with pytest.raises(UsageError, match=r"^time_limit: (must be a positive finite number of "
                       r"seconds of at most 1e\+06|expected a number of seconds)"):
        plan_task(ROADWAY, time_limit=value)


PROBLEM_FILES = [("plane2d.yaml", "  time_limit: 20", "benchmark.time_limit"),
                 ("roadway.yaml", "  time_limit: 200", "benchmark.time_limit"),
                 ("roadway.yaml", "quick: {runs: 2, time_limit: 20}",
                  "benchmark.quick.time_limit"),
                 ("roadway-family.yaml", "  time_limit: 10", "benchmark.time_limit"),
                 ("roadway-family.yaml", "quick: {scenes: 4, runs: 1, time_limit: 10}",
                  "benchmark.quick.time_limit")]


def _load(path: Path):
    from asdtrrt_ompl.problem.family import load_family
    from asdtrrt_ompl.problem.roadway import load_problem

    if path.name.startswith("plane2d"):
        return load_plane2d(path)
    return (load_family if "family" in path.name else load_problem)(path)


@pytest.mark.parametrize("name, line, field", PROBLEM_FILES)
@pytest.mark.parametrize("text", ["1.0e+10", "1.0e+20", ".inf", ".nan", "-1", "0", "1000001",
                                  "'10'", "1" + "0" * 400])
def test_problem_files_take_the_same_rule(tmp_path, name, line, field, text):
    for other in (ROOT / "problems").glob("*.yaml"):  # a family names its base problem
        (tmp_path / other.name).write_text(other.read_text())
    src = (ROOT / "problems" / name).read_text()
    assert line in src
    bad = tmp_path / name
    bad.write_text(src.replace(line, line.replace(line.split("time_limit: ")[1].rstrip("}"),
                                                  text), 1))
    (tmp_path / "robot.urdf").write_text("")  # a file the roadway problems name, unread
    with pytest.raises(ProblemError) as err:
        _load(bad)
    message = str(err.value)
    assert "\n" not in message and message.startswith(f"{bad}: {field}: ")
    assert any(words in message for words in (f"at most {MAX_TIME_LIMIT:g}",
                                              "expected a number", "too large")), message


def test_one_rule_for_every_entry_point():
    """The API's and the command line's rule is the problem files' (the same function)."""
    for value in (1e6, 0.5, 3):
        assert time_limit_error(value) is None
    for text in BAD_TIMES:
        assert time_limit_error(float(text)) is not None
    assert time_limit_error(10**400) is not None


DEFAULTS = ProtocolDefaults(RunProtocol(runs=10, time_limit=20.0, max_iterations=5000, seed=0),
                            initial_step=10.0, quick_runs=2, quick_time_limit=5.0)
CONFIGS = [PlannerConfig("RRTConnect", "RRTConnect")]


@pytest.mark.parametrize("done, more", [(MAX_RUNS - 1, 2), (MAX_RUNS, 1), (3, MAX_RUNS)])
def test_a_resumed_campaign_holds_at_most_the_same_runs(done, more):
    recorded = replace(DEFAULTS.protocol, runs=done)
    previous = {"problem sha256": "sha", "planners": [config_record(c) for c in CONFIGS],
                **protocol_record(recorded), "equal time": False, "runs": [done],
                "next run": done, "commands": ["first"]}
    req = JobRequest(problem=Path("map.yaml"), resume=True, protocol=(("runs", more),))
    with pytest.raises(UsageError, match=f"at most {MAX_RUNS} runs per planner"):
        resolve(req, DEFAULTS, previous, "sha", CONFIGS, "out")
    ok = replace(req, protocol=(("runs", MAX_RUNS - done),)) if done < MAX_RUNS else None
    if ok is not None:
        assert resolve(ok, DEFAULTS, previous, "sha", CONFIGS, "out").total_runs == MAX_RUNS
