"""The roadway family's report as a follow-up of the benchmark job (``benchmark/run.py
problems/roadway-family.yaml``): after the campaign it reads the database and the family's
index (``scenes/family.json``) and writes ``family_ratios.csv`` (per scene, query and peer),
``family_summary.csv`` (over the scenes), ``plots/family_ratios.png``,
``plots/family_tightness.png`` and the family section that leads ``summary.md``
(:mod:`asdtrrt_ompl.studies.family_report`).
"""

from __future__ import annotations

import json

from asdtrrt_ompl.bench import SCENES, FinishedJob, FollowUp, JobRequest, read_runs, write_csv
from asdtrrt_ompl.studies.family_plots import ratio_plot, tightness_plot
from asdtrrt_ompl.studies.family_report import report_markdown

RATIOS, SUMMARY = "family_ratios.csv", "family_summary.csv"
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
        index = json.loads((out.root / SCENES / INDEX).read_text())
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
        text, ratios, agg = report_markdown(runs, index, note)
        write_csv(out, RATIOS, ratios)
        write_csv(out, SUMMARY, agg)
        if not done.request.no_plots:
            ratio_plot(ratios, out.root / "plots" / "family_ratios.png", out.claim)
            tightness_plot(ratios, out.root / "plots" / "family_tightness.png", out.claim)
        return text


__all__ = ["RATIOS", "SUMMARY", "FamilyReport", "task_note"]
