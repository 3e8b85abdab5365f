"""The roadway family's report as a follow-up of the benchmark job (``benchmark/run.py
problems/roadway-family.yaml``): after the campaign it reads the database and the family's
index (``scenes/family.json``) and writes ``family_ratios.csv`` (per scene, query and peer),
``family_summary.csv`` (over the scenes), ``plots/family_ratios.png``,
``plots/family_tightness.png`` and the family section that leads ``summary.md``
(:mod:`asdtrrt_ompl.studies.family.report`).  :func:`report_again` makes the same files
again from a campaign directory (``benchmark/family_report.py``: a stopped campaign, whose
follow-ups do not run, lacks them).
"""

from __future__ import annotations

import json
from pathlib import Path

from asdtrrt_ompl.bench import SCENES, FinishedJob, FollowUp, JobRequest, read_runs, write_csv
from asdtrrt_ompl.errors import UsageError
from asdtrrt_ompl.outputs.safe_dir import Layout, OutputDir
from asdtrrt_ompl.studies.family.plots import ratio_plot, tightness_plot
from asdtrrt_ompl.studies.family.report import report_markdown

RATIOS, SUMMARY = "family_ratios.csv", "family_summary.csv"


def write_family_report(outputs, report: tuple, plots: bool = True,
                        section: str | None = None) -> str:
    """Write the family's ``report`` (what :func:`~.report.report_markdown` returns) into
    ``outputs``: with ``section`` its text under that name, :data:`RATIOS`, :data:`SUMMARY`
    and with ``plots`` the two plots; its text."""
    text, ratios, agg = report
    if section is not None:
        outputs.write_text(section, text)
    write_csv(outputs, RATIOS, ratios)
    write_csv(outputs, SUMMARY, agg)
    if plots:
        ratio_plot(ratios, outputs.root / "plots" / "family_ratios.png", outputs.claim)
        tightness_plot(ratios, outputs.root / "plots" / "family_tightness.png", outputs.claim)
    return text


def report_again(campaign: Path, out: Path) -> str:
    """The family report of a finished (or stopped) family campaign's directory again,
    into the new or empty directory ``out``: ``family.md``, the CSVs and the plots; its
    text.  UsageError when the campaign lacks its database or index."""
    from asdtrrt_ompl.task.family import INDEX

    db, index = campaign / "benchmark.db", campaign / SCENES / INDEX
    for path in (db, index):
        if not path.is_file():
            raise UsageError(f"{path}: file not found")
    outputs = OutputDir(out, "family_report.py", Layout(exclusive=True), "new").check()
    report = report_markdown(read_runs(db), json.loads(index.read_text(encoding="utf-8")),
                             "Made again from the campaign's database.")
    outputs.open()
    text = write_family_report(outputs, report, section="family.md")
    outputs.set_status("complete")
    return text


def task_note(request: JobRequest, task: bool = True) -> str:
    """Where the whole task (paper Table 3's measure) of the family is, for this run
    (``task``: not ``--no-task``)."""
    from asdtrrt_ompl.problem.family import load_family

    b = load_family(request.problem).benchmark
    trials = b.quick_task_trials if request.quick else b.task_trials
    if not task:
        return "The whole task in every scene is skipped (--no-task)."
    if trials:
        return ("The whole task in every scene (plan and retime all segments) follows the "
                "campaign's tables below (`family_task_runs.csv`).")
    return ("The whole task in every scene is not part of this run (the family file's "
            "`benchmark.task_trials` is 0): `python benchmark/family_task.py DIR --out NEW` "
            "runs it on the finished campaign.")


class FamilyReport(FollowUp):
    """The family section of ``summary.md`` and its files (module docstring)."""

    files = (RATIOS, SUMMARY)
    leads = True

    def __init__(self, task: bool = True):
        #: Whether the whole task may run after the campaign (not ``--no-task``).
        self.task = task

    def wanted(self, request: JobRequest, kind: str) -> bool:
        return kind == "family" and not request.equal_time

    def run(self, done: FinishedJob) -> str:
        from asdtrrt_ompl.task.family import INDEX

        out = done.outputs
        runs = read_runs(out.root / "benchmark.db")
        index = json.loads((out.root / SCENES / INDEX).read_text(encoding="utf-8"))
        from asdtrrt_ompl.planners.configs import default_planner_dir, load_planner_configs

        p = done.job.protocol
        ran = [c.display_name for c in done.job.configs]
        files = load_planner_configs(done.request.planner_dir or default_planner_dir())
        left = sorted(c.display_name for c in files if c.display_name not in ran)
        note = (f"{done.job.total_runs} run(s) per planner and scene-query, {p.time_limit:g} s "
                f"limit per run, every planner to its first solution. Planners: "
                f"{', '.join(ran)}."
                + (f" Left out (the family file's planner list says why; --planners adds "
                   f"them): {', '.join(left)}." if left else "")
                + f" Medians over exact runs. {task_note(done.request, self.task)}")
        return write_family_report(out, report_markdown(runs, index, note),
                                   plots=not done.request.no_plots)


__all__ = ["RATIOS", "SUMMARY", "FamilyReport", "report_again", "task_note",
           "write_family_report"]
