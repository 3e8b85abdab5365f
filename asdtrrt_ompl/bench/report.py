"""The report of a ``benchmark/run.py`` campaign: ``summary.md`` and the whole-task table.

``summary.md`` holds the command, the protocol line, the per-planner tables
(:func:`~asdtrrt_ompl.bench.summary.summary_markdown`), the targets check, failures and,
for the roadway, the whole task in the paper's Table 3 layout (:func:`whole_task_markdown`,
which also writes ``task_runs.csv``).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from asdtrrt_ompl.bench.summary import check_targets, summary_markdown, task_table
from asdtrrt_ompl.bench.whole_task import run_whole_task


@dataclass(frozen=True)
class CampaignInfo:
    """What ``summary.md`` says about how the campaign ran.

    Attributes
    ----------
    problem_name : str
        The problem file's name.
    command : str
        The command line that ran it.
    equal_time : bool
        The equal-time protocol (else first solution).
    runs, time_limit, initial_step, max_iterations, seed, jobs : protocol and execution
    scheduler : str, optional
        Dask scheduler address.
    stopped : bool
        Stopped early by a signal (only finished runs are counted).
    earlier : tuple of str
        Commands of the campaign's earlier parts (``--resume`` adds runs to them).
    """

    problem_name: str
    command: str
    equal_time: bool
    runs: int
    time_limit: float
    initial_step: float
    max_iterations: int
    seed: int
    jobs: int
    scheduler: str | None = None
    stopped: bool = False
    earlier: tuple[str, ...] = ()


def protocol_line(info: CampaignInfo) -> str:
    return (f"Protocol: {'equal time' if info.equal_time else 'first solution'}; "
            f"{info.runs} runs, {info.time_limit:g} s per run, initial step "
            f"{info.initial_step:g}, max iterations {info.max_iterations}, seed {info.seed}, "
            f"jobs {info.jobs}"
            + (f", scheduler {info.scheduler}" if info.scheduler else "")
            + (" — STOPPED EARLY: only finished runs are counted" if info.stopped else ""))


def summary_document(info: CampaignInfo, summary: pd.DataFrame, runs: pd.DataFrame,
                     failures: Iterable[str] = (), task_md: str = "") -> str:
    """The text of ``summary.md``.

    Parameters
    ----------
    info : CampaignInfo
    summary : DataFrame
        :func:`~asdtrrt_ompl.bench.summary.planner_summary` of ``runs``.
    runs : DataFrame
        :func:`~asdtrrt_ompl.bench.database.read_runs` of the database.
    failures : iterable of str
        Shards that failed (one line each).
    task_md : str
        The whole-task section (:func:`whole_task_markdown`), if it ran.
    """
    md = [f"# Benchmark: {info.problem_name}", "", f"Command: `{info.command}`", ""]
    if info.earlier:
        md += ["Runs added to the campaign of: "
               + "; ".join(f"`{c}`" for c in info.earlier), ""]
    md += [protocol_line(info), "",
          "Statistics over successful (exact) runs; successes over all runs.", "",
          summary_markdown(summary), "", "## Targets (fixed in advance, never tuned)", "",
          "```", *check_targets(runs, equal_time=info.equal_time), "```"]
    failures = list(failures)
    if failures:
        md += ["", "## Failures", ""] + [f"- {f}" for f in failures]
    if task_md:
        md += ["", "## Whole task (paper Table 3 layout)", "", task_md]
    return "\n".join(md) + "\n"


def whole_task_markdown(problem: str | Path, configs, trials: int, seed: int,
                        time_limit: float, should_stop: Callable[[], bool] = lambda: False,
                        report: Callable[[str], None] | None = None, first_trial: int = 0,
                        previous: pd.DataFrame | None = None) -> tuple[pd.DataFrame, str]:
    """Run the whole task per planner (:func:`~asdtrrt_ompl.bench.whole_task.run_whole_task`)
    for trials ``first_trial`` … and return ``(table, Markdown)``: every trial (``previous``
    ones first, as ``task_runs.csv`` holds them) and the Table 3 layout of them."""
    table = run_whole_task(str(problem), configs, trials, seed, time_limit,
                           should_stop=should_stop, report=report, first_trial=first_trial)
    if previous is not None and len(previous):
        table = pd.concat([previous, table], ignore_index=True)
    return table, (task_table(table) if len(table) else "(no whole-task trial finished)")
