"""The adaptive-step study from start to finish (``benchmark/adaptive_step.py`` is its front end).

:func:`run_study` runs the variants of :mod:`asdtrrt_ompl.studies.adaptive_step.variants` as one
campaign (:func:`~asdtrrt_ompl.bench.run_campaign`: the logs, ``benchmark.db``), then writes
from the database ``table.md`` / ``table.csv``, ``steps.png``, ``findings.md``
(:mod:`~asdtrrt_ompl.studies.adaptive_step.findings`) and, on a 2-D map, ``fig7_trees.png``
(:mod:`~asdtrrt_ompl.studies.adaptive_step.plots`).  Every file is claimed in the output
directory's manifest before it is written (:class:`~asdtrrt_ompl.outputs.safe_dir.OutputDir`).
"""

from __future__ import annotations

import sys
from dataclasses import dataclass, replace
from pathlib import Path

from asdtrrt_ompl.bench import (
    Campaign,
    ExperimentSource,
    RunProtocol,
    StopSignal,
    load_experiments,
    problem_kind,
    quiet_ompl,
    read_runs,
    run_campaign,
)
from asdtrrt_ompl.errors import UsageError
from asdtrrt_ompl.outputs.safe_dir import Layout, OutputDir
from asdtrrt_ompl.studies.adaptive_step.findings import findings_markdown
from asdtrrt_ompl.studies.adaptive_step.plots import draw_fig7, draw_steps, fig7_captures
from asdtrrt_ompl.studies.adaptive_step.variants import (
    paper_alpha_for,
    study_configs,
    study_variants,
    table_lines,
    variant_rows,
)
from asdtrrt_ompl.studies.campaign_dir import run_in_outputs
from asdtrrt_ompl.studies.tables import write_tables

#: The experiment studied on a roadway problem unless another is named.
ROADWAY_DEFAULT = "roadway-transport"
#: Prefix of the study's shard logs (``logs/adaptive-step-<experiment>.s<k>.log``).
LOG_PREFIX = "adaptive-step-"
#: Fig 7 compares these variants (fixed, and eq (12) as printed with either alpha); all with
#: corner cutting, so both the raw and the cut path exist.
FIG7_VARIANTS = ("AS-fixed+cut", "AS-printed-paper+cut", "AS-printed-query+cut")
#: Where the study writes (for the output directory's checks).
LAYOUT = Layout(files=("table.md", "table.csv", "steps.png", "fig7_trees.png", "findings.md",
                       "command.txt", "benchmark.db"), dirs=("logs",))


@dataclass(frozen=True)
class StudyRequest:
    """What the command line asked for (``None``: the problem's protocol)."""

    problem: Path
    experiment: str | None
    runs: int | None
    time_limit: float | None
    seed: int
    jobs: int
    fig_run: int
    command: str


@dataclass(frozen=True)
class StudyPlan:
    """The request resolved against the problem file: the campaign's protocol and what the
    study's outputs need."""

    kind: str
    experiment: object
    protocol: RunProtocol
    initial_step: float
    paper_alpha: float


def resolve(req: StudyRequest) -> StudyPlan:
    """Read the problem and check the request against it (UsageError, one line)."""
    kind = problem_kind(req.problem)
    defaults, experiments = load_experiments(req.problem)
    names = [e.name for e in experiments]
    wanted = req.experiment or (ROADWAY_DEFAULT if kind == "roadway" else names[0])
    if wanted not in names:
        raise UsageError(f"--experiment {wanted}: not an experiment of {req.problem} "
                         f"(it has: {', '.join(names)})")
    protocol = replace(defaults.protocol, runs=req.runs or defaults.protocol.runs,
                       time_limit=req.time_limit or defaults.protocol.time_limit, seed=req.seed)
    if not 0 <= req.fig_run < protocol.runs:
        raise UsageError(f"--fig-run must be a run index in 0..{protocol.runs - 1}, got "
                         f"{req.fig_run}")
    return StudyPlan(kind, next(e for e in experiments if e.name == wanted), protocol,
                     defaults.initial_step, paper_alpha_for(req.problem, kind))


def run_in(req: StudyRequest, out: Path, force: bool, tool: str) -> int:
    """Resolve ``req`` and run the study into the directory ``out`` (new or empty;
    ``force``: replace ``tool``'s earlier outputs there); the exit status."""
    if not req.problem.is_file():
        raise UsageError(f"--problem {req.problem}: file not found")
    plan = resolve(req)
    outputs = OutputDir(out, tool, LAYOUT, mode="force" if force else "new",
                        hint="give a new or empty directory, or --force to replace this "
                        "tool's own outputs there").check()
    quiet_ompl()
    return run_in_outputs(outputs, req.command, lambda stop: run_study(req, plan, outputs, stop))


def run_study(req: StudyRequest, plan: StudyPlan, outputs, stop: StopSignal) -> int:
    """Run the campaign and write every output; the exit status (0, or the signal's)."""
    out = outputs.root
    experiment = plan.experiment
    protocol = plan.protocol
    variants = study_variants()
    configs = study_configs(variants, plan.paper_alpha)
    outputs.write_text("command.txt", req.command + "\n")
    campaign = Campaign(source=ExperimentSource(argument=str(req.problem.resolve())),
                        experiments=(experiment.name,), planners=configs, protocol=protocol,
                        out_dir=str(out), jobs=req.jobs, log_prefix=LOG_PREFIX)
    outputs.claim("benchmark.db")  # run_campaign claims the logs and the database's tmp
    result = run_campaign(campaign, show_progress=True, stop=stop, outputs=outputs)
    for failure in result.failures:
        print(f"adaptive_step.py: {failure}", file=sys.stderr)
    if result.database is None:
        print("adaptive_step.py: no run finished; no table written", file=sys.stderr)
        return stop.exit_status() if stop.flag.is_set() else 1
    stopped = stop.flag.is_set()
    runs = read_runs(result.database)
    rows = variant_rows(runs, variants, experiment.name)
    note = (f"{experiment.name}: {protocol.runs} runs per variant, {protocol.time_limit:g} s "
            f"limit, at most {protocol.max_iterations} iterations, S0 = {plan.initial_step:g} "
            f"(problem units), campaign seed {protocol.seed}; seeds paired: run r of every "
            "variant uses the seed the runner derives for ASDTRRT's run r. All variants: APF "
            "guidance and shrink-retry on; no suffix = raw path (cut_corners: false), +cut = "
            "AS-DTRRT's corner cutting. The paper's alpha = 0.8 per mm = "
            f"{plan.paper_alpha:.6g} per state unit here; the query-scaled alpha is ln(10)/D, "
            "D the start-goal distance (column alpha: its value). Time, nodes and path over "
            "successful runs; steps over all runs."
            + (" STOPPED EARLY: only finished runs are counted." if stopped else ""))
    outputs.claim("table.md")
    outputs.claim("table.csv")
    write_tables(out, rows, req.command, note, table_lines(rows), empty_header="variant")
    for r in rows:
        print(f"{r['variant']:22s} {r['successes']}/{r['runs']}  nodes {r['median nodes']:.0f} "
              f"(mean {r['mean nodes']:.1f})  time {r['median time s']:.4f} s  path "
              f"{r['median path']:.4g}  step {r['mean step / S0']:.3f} S0  "
              f"> 1.25 S0: {100 * r['share of steps > 1.25 S0']:.1f} %")
    if rows:
        draw_steps(outputs.claim("steps.png"), rows,
                   f"{experiment.name}: accepted steps per bin of step / S0, all runs "
                   f"(outline: the fixed step)\n{req.command}")
    outputs.write_text("findings.md", findings_markdown(runs, rows, variants, experiment.name,
                                                        req.command, plan.paper_alpha))
    if plan.kind == "plane2d" and not stopped:
        _fig7(req, plan, outputs, variants, configs, runs)
    print(f"wrote {out}/ (benchmark.db: {len(runs)} runs)", file=sys.stderr)
    return stop.exit_status() if stopped else 0


def _fig7(req: StudyRequest, plan: StudyPlan, outputs, variants, configs, runs) -> None:
    from asdtrrt_ompl.problem.plane2d import load_plane2d

    chosen = [c for name in FIG7_VARIANTS for c in configs if c.display_name == name]
    captures = fig7_captures(plan.experiment, chosen, plan.protocol, req.fig_run, runs)
    draw_fig7(outputs.claim("fig7_trees.png"), load_plane2d(req.problem), captures,
              "Fig 7 analogue: one run, one seed, three step settings (edges coloured by "
              "length / S0; start tree o, goal tree ^; red: raw path dashed, cut path "
              f"solid)\n{req.command}",
              labels={c.display_name: v.setting.brief(plan.paper_alpha)
                      for c, v in zip(configs, variants, strict=True)})


__all__ = ["FIG7_VARIANTS", "LAYOUT", "LOG_PREFIX", "ROADWAY_DEFAULT", "StudyPlan",
           "StudyRequest", "resolve", "run_in", "run_study"]
