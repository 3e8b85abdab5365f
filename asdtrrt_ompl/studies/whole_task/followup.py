"""The whole task as a follow-up (:class:`~asdtrrt_ompl.bench.FollowUp`) of the main job.

After a roadway campaign, :class:`WholeTask` runs the trials (:mod:`.trials`) and writes
``task_runs.csv`` and the "Whole task" section of ``summary.md`` (:mod:`.table`); a
resumed campaign continues the trial numbering (the manifest's ``task trials``).
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import pandas as pd

from asdtrrt_ompl.bench import (
    FinishedJob,
    FollowUp,
    JobRequest,
    local_workers,
    write_csv,
)
from asdtrrt_ompl.names import current_name
from asdtrrt_ompl.studies.whole_task.table import failure_table, task_table
from asdtrrt_ompl.studies.whole_task.trials import TASK_RUNS, run_whole_task, task_planners

#: The manifest entry holding the next trial index of a campaign.
TRIALS_KEY = "task trials"


def whole_task_markdown(problem: str | Path, configs, trials: int, seed: int,
                        time_limit: float, should_stop: Callable[[], bool] = lambda: False,
                        report: Callable[[str], None] | None = None, first_trial: int = 0,
                        previous: pd.DataFrame | None = None, clearance: float | None = None,
                        robot_urdf: str | None = None, workers: int = 1
                        ) -> tuple[pd.DataFrame, str]:
    """Run the whole task per planner (:func:`run_whole_task`) for trials ``first_trial`` …
    and return ``(table, Markdown)``: every trial (``previous`` ones first, as
    ``task_runs.csv`` holds them) and the Table 3 layout of them."""
    table = run_whole_task(str(problem), configs, trials, seed, time_limit,
                           should_stop=should_stop, report=report, first_trial=first_trial,
                           clearance=clearance, robot_urdf=robot_urdf, workers=workers)
    if previous is not None and len(previous):
        table = pd.concat([previous, table], ignore_index=True)
    if not len(table):
        return table, "(no whole-task trial finished)"
    return table, task_table(table) + "\n\n" + failure_table(table)


class TaskFollowUp(FollowUp):
    """A whole-task follow-up of the campaigns of one problem :attr:`kind`; off with
    ``enabled=False`` (``--no-task``) and under ``--equal-time``."""

    kind = ""

    def __init__(self, enabled: bool = True):
        self.enabled = enabled

    def wanted(self, request: JobRequest, kind: str) -> bool:
        return self.enabled and kind == self.kind and not request.equal_time


class WholeTask(TaskFollowUp):
    """The whole task after a roadway campaign of the main job (module docstring).

    Its trials are one per run of the job, at most the problem's ``benchmark.task_trials``
    (:func:`wanted_trials`), under the job's seed and time limit, for the planners
    :func:`task_planners` keeps.  Off with ``enabled=False``
    (``--no-task``) and under ``--equal-time``.
    """

    files = (TASK_RUNS,)
    kind = "roadway"

    def run(self, done: FinishedJob) -> str:
        protocol, outputs = done.job.protocol, done.outputs
        first = int(done.meta.get(TRIALS_KEY, 0))
        previous = None
        if first and (outputs.root / TASK_RUNS).is_file():
            previous = pd.read_csv(outputs.root / TASK_RUNS).rename(columns=current_name)
        # As many trials as the campaign has runs per planner, at most the problem's
        # benchmark.task_trials: a resumed campaign that filled a stopped part's runs
        # catches up on that part's trials too.
        trials = max(0, wanted_trials(done) - first)
        table, text = whole_task_markdown(
            done.request.problem, task_planners(done.job.configs), trials,
            protocol.seed, protocol.time_limit, should_stop=done.should_stop,
            report=done.say, first_trial=first, previous=previous,
            clearance=protocol.clearance,
            robot_urdf=None if done.request.robot_urdf is None
            else str(Path(done.request.robot_urdf).resolve()),
            workers=local_workers(done.request))
        write_csv(outputs, TASK_RUNS, table)
        if len(table):
            outputs.set_meta(**{TRIALS_KEY: int(table["trial"].max()) + 1})
        return (f"## Whole task (paper Table 3 layout), {_clearance_label(done)}\n\n" + text)


def wanted_trials(done: FinishedJob) -> int:
    """The campaign's whole-task trials per planner: one per run per planner, at most the
    problem's ``benchmark.task_trials``."""
    from asdtrrt_ompl.problem.roadway import load_problem

    cap = load_problem(done.request.problem).benchmark.task_trials
    return done.job.total_runs if cap is None else min(cap, done.job.total_runs)


def _clearance_label(done: FinishedJob) -> str:
    """Which safety clearance the trials kept (the paper's Table 3 is at 0)."""
    from asdtrrt_ompl.problem.roadway import load_problem

    clearance = done.job.protocol.clearance
    if clearance is None:
        clearance = load_problem(done.request.problem).safety.clearance * 1000.0
    paper = "the paper's setting" if clearance == 0 else "the paper's setting is 0"
    return f"safety clearance {clearance:g} mm ({paper}: --clearance 0)"


__all__ = ["TRIALS_KEY", "TaskFollowUp", "WholeTask", "wanted_trials", "whole_task_markdown"]
