"""The report of a ``benchmark/run.py`` campaign: ``summary.md``.

``summary.md`` holds the command, the protocol line, the per-planner tables
(:func:`~asdtrrt_ompl.bench.summary.summary_markdown`), the targets check, failures and the
sections the job's follow-ups add (:class:`~asdtrrt_ompl.bench.follow_up.FollowUp`: for the
roadway, the whole task in the paper's Table 3 layout).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import pandas as pd

from asdtrrt_ompl.bench.spec import RunProtocol
from asdtrrt_ompl.bench.summary import summary_markdown
from asdtrrt_ompl.bench.targets import target_lines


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
    protocol : RunProtocol
        The protocol of the campaign (of its last part, if resumed).
    total_runs : int
        Runs per planner and experiment over every part of the campaign.
    initial_step : float
        The problem's initial step S0.
    jobs : int
        Shards run at once.
    scheduler : str, optional
        Dask scheduler address.
    stopped : bool
        Stopped early by a signal (only finished runs are counted).
    earlier : tuple of str
        Commands of the campaign's earlier parts (``--resume`` adds runs to them).
    run_counts : tuple of (planner, finished runs)
        Given when the campaign is short of runs (stopped, or resumed without filling
        them): what each planner really has, over every experiment.
    expected_runs : int
        Runs each planner should have over every experiment.
    """

    problem_name: str
    command: str
    equal_time: bool
    protocol: RunProtocol
    total_runs: int
    initial_step: float
    jobs: int
    scheduler: str | None = None
    stopped: bool = False
    earlier: tuple[str, ...] = ()
    run_counts: tuple[tuple[str, int], ...] = ()
    expected_runs: int = 0
    #: What every run shares beyond the protocol (the experiments' settings: the roadway's
    #: safety clearances), for the protocol line.
    shared: str = ""


def protocol_line(info: CampaignInfo) -> str:
    p = info.protocol
    return (f"Protocol: {'equal time' if info.equal_time else 'first solution'}; "
            f"{info.total_runs} runs, {p.time_limit:g} s per run, initial step "
            f"{info.initial_step:g}, max iterations {p.max_iterations}, seed {p.seed}, "
            f"jobs {info.jobs}"
            + (f", scheduler {info.scheduler}" if info.scheduler else "")
            + (f"; every run: {info.shared}" if info.shared else "")
            + (" — STOPPED EARLY: only finished runs are counted" if info.stopped else "")
            + (" (finished runs per planner: " + ", ".join(f"{name} {n}" for name, n in
                                                         info.run_counts)
               + f", of {info.expected_runs} each)" if info.run_counts else ""))


def summary_document(info: CampaignInfo, summary: pd.DataFrame, runs: pd.DataFrame,
                     failures: Iterable[str] = (), sections: Sequence[str] = (),
                     leading: Sequence[str] = ()) -> str:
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
    sections : sequence of str
        Sections (Markdown, each with its heading) the job's follow-ups added.
    leading : sequence of str
        Follow-up sections that go before the campaign's tables (a family's report).
    """
    md = [f"# Benchmark: {info.problem_name}", "", f"Command: `{info.command}`", ""]
    if info.earlier:
        md += ["Runs added to the campaign of: "
               + "; ".join(f"`{c}`" for c in info.earlier), ""]
    md += [protocol_line(info), ""]
    for section in leading:
        md += [section, "", "## Every experiment", ""]
    md += ["Statistics over successful (exact) runs; successes over all runs.", "",
          summary_markdown(summary), "", "## Targets (fixed in advance, never tuned)", "",
          "```", *target_lines(runs, equal_time=info.equal_time), "```"]
    failures = list(failures)
    if failures:
        md += ["", "## Failures", ""] + [f"- {f}" for f in failures]
    for section in sections:
        md += ["", section]
    return "\n".join(md) + "\n"


__all__ = ["CampaignInfo", "protocol_line", "summary_document"]
