"""A benchmark job's report, once its campaign is done: ``benchmark.db`` from every log of
the campaign (earlier parts included), ``summary.csv``, ``summary.md`` (with the sections of
the job's follow-ups) and ``plots/``; the lines for the user and the job's exit status."""

from __future__ import annotations

import io
from collections.abc import Sequence
from dataclasses import replace

from asdtrrt_ompl.bench.follow_up import FinishedJob, FollowUp, run_follow_ups
from asdtrrt_ompl.bench.job_protocol import campaign_logs
from asdtrrt_ompl.bench.spec import ProtocolDefaults
from asdtrrt_ompl.outputs.safe_dir import OutputDir


def run_counts(runs_df, names: Sequence[str]) -> tuple[tuple[str, int], ...]:
    """Finished runs of each planner in ``names`` (over every experiment) in the database."""
    have = runs_df["planner"].value_counts() if len(runs_df) else {}
    return tuple((name, int(have.get(name, 0))) for name in names)


def write_csv(outputs: OutputDir, rel: str, table) -> None:
    """Write the DataFrame ``table`` as ``rel`` in ``outputs`` (no index column)."""
    buffer = io.StringIO()
    table.to_csv(buffer, index=False)
    outputs.write_text(rel, buffer.getvalue())


def finish(done: FinishedJob, defaults: ProtocolDefaults, stop, result, command: str,
           follow_ups: Sequence[FollowUp], shared: str = "") -> int:
    """Write the job's report and run its follow-ups (unless stopped); the exit status (0,
    1 for failed runs or a failed job, 2 for bad input found late, 128 + signal when
    stopped).

    ``result`` is the campaign's :class:`~asdtrrt_ompl.bench.campaign.CampaignResult`,
    ``shared`` the settings every experiment shares (a line of ``summary.md``).
    """
    from asdtrrt_ompl.bench.database import build_database, read_runs
    from asdtrrt_ompl.bench.plots import make_plots
    from asdtrrt_ompl.bench.problem_file import problem_kind
    from asdtrrt_ompl.bench.report import summary_document
    from asdtrrt_ompl.bench.summary import planner_summary

    req, outputs, say = done.request, done.outputs, done.say
    logs = campaign_logs(outputs)
    stopped = stop.flag.is_set()
    if not logs:
        _say_errors(result, say)
        say("no run finished; nothing recorded")
        return stop.exit_status() if stopped else 1
    with stop.deferred():
        db = build_database(outputs.root / "benchmark.db", logs, claim=outputs.claim)
    runs_df = read_runs(db)
    summary = planner_summary(runs_df)
    write_csv(outputs, "summary.csv", summary)
    info = _campaign_info(done, defaults, runs_df, command, stopped, shared)
    failures = list(result.failures)
    outputs.write_text("summary.md", summary_document(info, summary, runs_df, failures))
    outputs.remove_own_in("plots")  # plots of the database before this part are stale
    if not req.no_plots:
        make_plots(db, outputs.root / "plots", claim=outputs.claim)
    if not stopped:
        sections, leading = run_follow_ups(done, follow_ups, problem_kind(req.problem))
        if stop.flag.is_set():  # stopped during the follow-ups: their sections are partial
            info = replace(info, stopped=True)
            sections.append("(stopped by a signal during this work: the sections above hold "
                            "what finished)")
        if sections or leading:
            outputs.write_text("summary.md", summary_document(info, summary, runs_df,
                                                              failures, sections, leading))
    _say_errors(result, say)
    say(f"wrote {outputs.root}/ (benchmark.db: {len(runs_df)} runs)")
    if stop.flag.is_set():
        return stop.exit_status()
    if result.errors:
        return 2 if all(bad for _, _, bad in result.errors) else 1
    return 1 if failures else 0


def _campaign_info(done: FinishedJob, defaults: ProtocolDefaults, runs_df, command: str,
                   stopped: bool, shared: str):
    """What ``summary.md`` says of the campaign; a campaign with fewer runs than planned (a
    stop, now or in an earlier part) lists each planner's."""
    from asdtrrt_ompl.bench.report import CampaignInfo

    req, job = done.request, done.job
    counts = run_counts(runs_df, [c.display_name for c in job.configs])
    expected = job.total_runs * max(1, runs_df["experiment"].nunique())
    short = any(n < expected for _, n in counts)
    return CampaignInfo(problem_name=req.problem.name, command=command,
                        equal_time=req.equal_time, protocol=job.protocol,
                        total_runs=job.total_runs, initial_step=defaults.initial_step,
                        jobs=req.jobs, scheduler=req.scheduler, stopped=stopped or short,
                        earlier=job.commands,
                        run_counts=counts if (stopped or short) else (),
                        expected_runs=expected, shared=shared)


def _say_errors(result, say) -> None:
    """One line per distinct error of the campaign."""
    for _, message, _ in dict.fromkeys(result.errors):
        say(f"error: {message}")


__all__ = ["finish", "run_counts", "write_csv"]
