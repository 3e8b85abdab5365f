"""The safety-clearance study: how each planner degrades as eq (21)'s clearance ε grows.

``benchmark/clearance_study.py`` is its front end.  For every ε of the list one benchmark
campaign (:func:`~asdtrrt_ompl.bench.run_campaign`) runs every planner on the roadway
experiments under the same protocol and seeds, with ``RunProtocol.clearance = ε``: every
planner and pipeline keeps the same ε (and the problem's self clearance and pipe swing),
and the database records it in every planner's settings.  Each campaign writes into its
own ``eps-<ε>/`` (``logs/``, ``benchmark.db``); the study then writes ``summary.csv`` (one row
per ε, experiment and planner: successes, median planning time, end-effector path and
TOPP-RA duration of the path, μ ± σ over the successful runs), ``summary.md``
(:mod:`.report`) and ``clearance.png`` (:mod:`.plots`: those four against ε, one line per
planner).

Before any run every ε is checked: one whose key poses or straight lines cannot keep it
is refused (the world's one-line reason), not run.
"""

from __future__ import annotations

import sys
from dataclasses import replace
from pathlib import Path

import pandas as pd

from asdtrrt_ompl.bench import (
    Campaign,
    ExperimentSource,
    load_experiments,
    planner_summary,
    quiet_ompl,
    read_runs,
    run_campaign,
    select_planners,
)
from asdtrrt_ompl.errors import AsdtrrtError, UsageError
from asdtrrt_ompl.outputs.safe_dir import OutputDir
from asdtrrt_ompl.studies.campaign_dir import run_in_outputs
from asdtrrt_ompl.studies.clearance.plots import draw
from asdtrrt_ompl.studies.clearance.report import summary_markdown
from asdtrrt_ompl.studies.clearance.study import PROG, ClearanceStudy, eps_dir, layout


def campaigns(study: ClearanceStudy, out: Path) -> list[tuple[float, Campaign]]:
    """One campaign per clearance, every one checked before any runs (UsageError naming
    the clearance that cannot be kept, the experiment that does not exist)."""
    from asdtrrt_ompl.planners.configs import default_planner_dir, load_planner_configs

    if not study.clearances:
        raise UsageError("--clearance: give at least one clearance")
    configs = tuple(select_planners(load_planner_configs(default_planner_dir()),
                                    list(study.planners)))
    out_list = []
    for eps in study.clearances:
        try:
            defaults, experiments = load_experiments(study.problem, eps)
            for experiment in experiments:
                experiment.make_setup()
        except AsdtrrtError as exc:
            raise UsageError(f"--clearance {eps:g}: {str(exc).splitlines()[0]}") from None
        names = [e.name for e in experiments]
        wanted = study.experiments or tuple(names)
        unknown = [n for n in wanted if n not in names]
        if unknown:
            raise UsageError(f"--experiment {unknown[0]}: not an experiment of "
                             f"{study.problem} (it has: {', '.join(names)})")
        protocol = replace(defaults.protocol, runs=study.runs or defaults.protocol.runs,
                           time_limit=study.time_limit or defaults.protocol.time_limit,
                           seed=study.seed, clearance=float(eps))
        out_list.append((eps, Campaign(
            source=ExperimentSource(argument=str(Path(study.problem).resolve())),
            experiments=tuple(wanted), planners=configs, protocol=protocol,
            out_dir=str(out / eps_dir(eps)), jobs=study.jobs)))
    return out_list


def run_in(study: ClearanceStudy, out: Path, force: bool) -> int:
    """Run ``study`` into the directory ``out`` (new or empty; ``force``:
    replace this study's earlier outputs there); the exit status."""
    outputs = OutputDir(out, PROG, layout(study.clearances),
                        mode="force" if force else "new",
                        hint="give a new or empty directory, or --force to replace this "
                        "tool's own outputs there").check()
    quiet_ompl()
    return run_in_outputs(outputs, study.command,
                          lambda stop: run_clearance_study(study, outputs, stop))


def run_clearance_study(study: ClearanceStudy, outputs, stop) -> int:
    """Run every campaign and write the study's files; the exit status (0, or the
    signal's)."""
    out = outputs.root
    planned = campaigns(study, out)
    outputs.write_text("command.txt", study.command + "\n")
    tables = []
    for eps, campaign in planned:
        if stop.flag.is_set():
            break
        print(f"clearance_study.py: clearance {eps:g} mm", file=sys.stderr, flush=True)
        outputs.claim(f"{eps_dir(eps)}/benchmark.db")
        result = run_campaign(campaign, show_progress=True, stop=stop, outputs=outputs)
        for failure in result.failures:
            print(f"clearance_study.py: {failure}", file=sys.stderr)
        if result.database is not None:
            table = planner_summary(read_runs(result.database))
            table.insert(0, "clearance_mm", eps)
            tables.append(table)
    if not tables:
        print("clearance_study.py: no run finished; nothing written", file=sys.stderr)
        return stop.exit_status() if stop.flag.is_set() else 1
    summary = pd.concat(tables, ignore_index=True)
    outputs.write_text("summary.csv", summary.to_csv(index=False))
    outputs.write_text("summary.md", summary_markdown(summary, study, stop.flag.is_set()))
    draw(summary, outputs.claim("clearance.png"), study.command)
    print(f"wrote {out}/", file=sys.stderr)
    return stop.exit_status() if stop.flag.is_set() else 0


__all__ = ["campaigns", "run_clearance_study", "run_in"]
