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
#: Why the whole task (paper Table 3) is not part of the family benchmark.
NO_TASK = ("The whole task (plan and retime all segments, paper Table 3) is not included: a "
           "trial takes 5-10 s per planner, so one trial per planner and scene would about "
           "double the family's 25-minute budget on 2 cores; `python benchmark/run.py "
           "SCENE.yaml` on any written scene (`scenes/`) runs it for that scene.")


class FamilyReport(FollowUp):
    """The family section of ``summary.md`` and its files (module docstring)."""

    files = (RATIOS, SUMMARY)
    leads = True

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
                + f" Medians over exact runs. {NO_TASK}")
        text, ratios, agg = report_markdown(runs, index, note)
        write_csv(out, RATIOS, ratios)
        write_csv(out, SUMMARY, agg)
        if not done.request.no_plots:
            ratio_plot(ratios, out.root / "plots" / "family_ratios.png", out.claim)
            tightness_plot(ratios, out.root / "plots" / "family_tightness.png", out.claim)
        return text


__all__ = ["NO_TASK", "RATIOS", "SUMMARY", "FamilyReport"]
