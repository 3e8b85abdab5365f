"""The progress line's time left, on a fake clock: no start-up-inflated estimate at the
first run, the time limits' budget until the rate is measured, then the measured rate; and
the whole-task stage counts its trials."""

from __future__ import annotations

import io
import re
from types import SimpleNamespace

from asdtrrt_ompl.bench.status_line import MEASURED_GAPS, StatusLine
from asdtrrt_ompl.studies.whole_task import trials


class FakeClock:
    def __init__(self) -> None:
        self.now = 0.0

    def __call__(self) -> float:
        return self.now


def _event(run: int):
    return SimpleNamespace(status=6, experiment="roadway", planner="ASDTRRT", run=run,
                           time=0.5)


def _left(line: str) -> str:
    return re.search(r"left (\S+(?: \(time limits\))?)", line).group(1)


def test_a_slow_start_does_not_inflate_the_first_estimate():
    """100 runs of about 1 s after a 30 s start-up (workers, problem, first estimates):
    the old estimate at the first run was 30 s x 99 = 49:30; the budget says 1:39."""
    clock = FakeClock()
    status = StatusLine(100, stream=io.StringIO(), budget_s=100 * 1.0, clock=clock)
    assert _left(status.line()) == "~1:40 (time limits)"
    clock.now = 30.0
    status.update(_event(0))
    assert _left(status.line(_event(0))) == "~1:39 (time limits)"
    for k in range(1, MEASURED_GAPS):
        clock.now += 1.0
        status.update(_event(k))
        assert status.left()[1] is False            # not measured yet: the budget
    clock.now += 1.0
    status.update(_event(MEASURED_GAPS))
    seconds, measured = status.left()
    assert measured and seconds == 1.0 * (100 - MEASURED_GAPS - 1)
    assert _left(status.line()) == "~1:36"


def test_runs_at_once_are_measured_at_their_rate_and_share_the_budget():
    clock = FakeClock()
    status = StatusLine(40, stream=io.StringIO(), budget_s=40 * 2.0, parallel=4, clock=clock)
    assert status.left() == (20.0, False)          # 40 runs x 2 s over 4 at once
    clock.now = 10.0
    for k in range(4):                              # the first four finish together
        status.update(_event(k))
    assert status.left()[1] is False                # gaps of 0 s would say nothing is left
    for k in range(4, 4 + MEASURED_GAPS + 1):
        clock.now += 0.5                            # then one every 0.5 s (2 s / 4)
        status.update(_event(k))
    assert status.left() == (0.5 * (40 - 4 - MEASURED_GAPS - 1), True)


def test_without_a_budget_nothing_is_guessed_before_the_rate_is_measured():
    clock = FakeClock()
    status = StatusLine(10, stream=io.StringIO(), clock=clock)
    clock.now = 5.0
    status.update(_event(0))
    assert status.left() is None and "left ~?" in status.line()


def test_the_whole_task_stage_counts_its_trials(monkeypatch):
    def fake_isolated(job, deadline, should_stop, on_result=None):
        for _, config, trial, seed in job.items:
            on_result({"planner": config, "trial": trial, "seed": seed, "success": True,
                       "failure_stage": "", "failure_status": ""})
        return SimpleNamespace(ended="done")

    monkeypatch.setattr(trials, "run_isolated", fake_isolated)
    monkeypatch.setattr(trials, "TaskTrials",
                        lambda items, *args, **kwargs: SimpleNamespace(items=items))
    items = [("p.yaml", name, trial, trial) for trial in range(2) for name in ("A", "B")]
    lines: list[str] = []
    trials.run_trials(items, 1.0, report=lines.append)
    assert lines == [f"whole task [{k + 1}/4]: {name} trial {trial}: success"
                     for k, (_, name, trial, _) in enumerate(items)]
