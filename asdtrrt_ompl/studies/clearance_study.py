"""The safety-clearance study: how each planner degrades as eq (21)'s clearance ε grows.

``benchmark/clearance_study.py`` is its front end.  For every ε of the list one benchmark
campaign (:func:`~asdtrrt_ompl.bench.run_campaign`) runs every planner on the roadway
experiments under the same protocol and seeds, with ``RunProtocol.clearance = ε``: every
planner and pipeline keeps the same ε (and the problem's self clearance and pipe swing),
and the database records it in every planner's settings.  Each campaign writes into its
own ``eps-<ε>/`` (``logs/``, ``benchmark.db``); the study then writes ``summary.csv`` (one row
per ε, experiment and planner: successes, median planning time, end-effector path and
TOPP-RA duration of the path, μ ± σ over the successful runs), ``summary.md`` and
``clearance.png`` (those four against ε, one line per planner).

Before any run every ε is checked: one whose key poses or straight lines cannot keep it
is refused (the world's one-line reason), not run.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Sequence
from dataclasses import dataclass, replace
from pathlib import Path

import pandas as pd

from asdtrrt_ompl.bench import (
    Campaign,
    ExperimentSource,
    load_experiments,
    markdown_table,
    planner_summary,
    plus_minus,
    ratio,
    read_runs,
    run_campaign,
    select_planners,
)
from asdtrrt_ompl.errors import AsdtrrtError, UsageError
from asdtrrt_ompl.outputs.plots import agg_pyplot
from asdtrrt_ompl.outputs.safe_dir import Layout

#: The main planners and pipelines of the study (display names of the planner files).
MAIN_PLANNERS = ("ASDTRRT", "RRTConnect", "RRTConnect+simplify", "RRTConnect+cut",
                 "BiTRRT+simplify", "RRTstar")
#: The clearances [mm] studied unless others are asked for.
DEFAULT_CLEARANCES = (0.0, 25.0, 50.0, 100.0)
#: The files of the study (besides one directory per clearance).
FILES = ("command.txt", "summary.md", "summary.csv", "clearance.png")


def eps_dir(clearance_mm: float) -> str:
    """The directory of one clearance's campaign (``eps-50``)."""
    return f"eps-{clearance_mm:g}"


def layout(clearances: Sequence[float]) -> Layout:
    """Where the study writes."""
    return Layout(files=FILES, dirs=tuple(eps_dir(c) for c in clearances))


@dataclass(frozen=True)
class ClearanceStudy:
    """What to run.

    Attributes
    ----------
    problem : Path
        A roadway problem file.
    clearances : tuple of float
        ε [mm], each a campaign.
    planners : tuple of str
        Display names of the planner files.
    experiments : tuple of str
        Experiment names (empty: every experiment of the problem).
    runs : int or None
        Runs per planner, experiment and ε (None: the problem's).
    time_limit : float or None
        Per run [s] (None: the problem's).
    seed : int
        The campaign seed (the same for every ε: paired seeds).
    jobs : int
        Shards at once.
    command : str
        The command line, for ``command.txt`` and the report.
    """

    problem: Path
    clearances: tuple[float, ...] = DEFAULT_CLEARANCES
    planners: tuple[str, ...] = MAIN_PLANNERS
    experiments: tuple[str, ...] = ("roadway-transport",)
    runs: int | None = None
    time_limit: float | None = None
    seed: int = 1
    jobs: int = 1
    command: str = ""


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


def _cell(row, label: str, digits: int) -> str:
    return plus_minus(row.get(f"{label} mean", math.nan), row.get(f"{label} std", math.nan),
                      digits)


def summary_markdown(summary: pd.DataFrame, study: ClearanceStudy, stopped: bool) -> str:
    """``summary.md``: per experiment, one table of planners × clearances, and how each
    planner's median time and mean path change from the smallest clearance to the largest."""
    lines = [f"# Safety clearance study: {Path(study.problem).name}", "",
             f"Command: `{study.command}`", "",
             "Every planner and pipeline keeps the same safety clearance ε in each campaign "
             "(the problem's self clearance and pipe swing too); seeds are the same for every "
             "ε. Time: median planning time [s] (search and post-processing); path: the "
             "end-effector path [mm] and the TOPP-RA duration [s] of the planner's path "
             "(derated limits for the transport), μ ± σ over the successful runs.", ""]
    if stopped:
        lines += ["STOPPED EARLY: only finished runs are counted.", ""]
    header = ["planner", "ε mm", "successes", "median time s", "ee path mm",
              "TOPP-RA duration s"]
    for experiment, group in summary.groupby("experiment", sort=True):
        lines += [f"## {experiment}", ""]
        rows = []
        for planner in _planner_order(group, study.planners):
            for _, row in group[group["planner"] == planner].sort_values(
                    "clearance_mm").iterrows():
                rows.append([planner, f"{row['clearance_mm']:g}",
                             f"{int(row['successes'])}/{int(row['runs'])}",
                             f"{row.get('time s median', math.nan):.3f}",
                             _cell(row, "ee path mm", 0), _cell(row, "trajectory duration s",
                                                                2)])
        lines += [markdown_table(header, rows), ""]
        change = []
        for planner in _planner_order(group, study.planners):
            g = group[group["planner"] == planner].sort_values("clearance_mm")
            if len(g) < 2:
                continue
            lo, hi = g.iloc[0], g.iloc[-1]
            change.append([planner, f"{lo['clearance_mm']:g} → {hi['clearance_mm']:g}",
                           _ratio(hi.get("time s median"), lo.get("time s median")),
                           _ratio(hi.get("ee path mm mean"), lo.get("ee path mm mean")),
                           f"{int(lo['successes'])}/{int(lo['runs'])} → "
                           f"{int(hi['successes'])}/{int(hi['runs'])}"])
        if change:
            lines += ["From the smallest to the largest ε:", "",
                      markdown_table(["planner", "ε mm", "median time ×", "mean ee path ×",
                                      "successes"], change), ""]
    return "\n".join(lines)


def _ratio(a, b) -> str:
    """The ratio with two decimals, "—" where :func:`~asdtrrt_ompl.bench.ratio` has none."""
    value = ratio(a, b)
    return "—" if value != value else f"{value:.2f}"


def _planner_order(group: pd.DataFrame, wanted: Sequence[str]) -> list[str]:
    present = list(dict.fromkeys(group["planner"]))
    return [p for p in wanted if p in present] + [p for p in present if p not in wanted]


#: The panels of clearance.png: (summary column, axis label, log scale).
PANELS = (("success rate", "successes / runs", False),
          ("time s median", "median planning time / s", True),
          ("ee path mm mean", "end-effector path / mm (mean)", False),
          ("trajectory duration s mean", "TOPP-RA duration / s (mean)", False))


def draw(summary: pd.DataFrame, path: Path, command: str) -> Path:
    """``clearance.png``: each panel of :data:`PANELS` against ε, one line per planner, one
    row of panels per experiment."""
    plt = agg_pyplot()
    data = summary.assign(**{"success rate": summary["successes"] / summary["runs"]})
    experiments = sorted(data["experiment"].unique())
    fig, axes = plt.subplots(len(experiments), len(PANELS), squeeze=False,
                             figsize=(4.2 * len(PANELS), 3.6 * len(experiments)))
    for row, experiment in enumerate(experiments):
        group = data[data["experiment"] == experiment]
        for col, (column, label, log) in enumerate(PANELS):
            ax = axes[row][col]
            for planner in dict.fromkeys(group["planner"]):
                g = group[group["planner"] == planner].sort_values("clearance_mm")
                if column in g:
                    ax.plot(g["clearance_mm"], g[column], marker="o", label=planner)
            ax.set_xlabel("safety clearance ε / mm")
            ax.set_ylabel(label)
            if log:
                ax.set_yscale("log")
            if column == "success rate":
                ax.set_ylim(-0.05, 1.05)
            ax.set_title(experiment, fontsize=9)
            ax.grid(alpha=0.3)
    axes[0][0].legend(fontsize=7)
    fig.suptitle(f"How the planners degrade as the safety clearance grows\n{command}",
                 fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


__all__ = ["DEFAULT_CLEARANCES", "FILES", "MAIN_PLANNERS", "PANELS", "ClearanceStudy",
           "campaigns", "draw", "eps_dir", "layout", "run_clearance_study",
           "summary_markdown"]
