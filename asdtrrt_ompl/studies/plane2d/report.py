"""The paper's Table 2 report on the 2-D map, from a campaign's database (``benchmark/plane2d.py``).

* :func:`table_rows`, :func:`table_lines` — ``table.md`` / ``table.csv``
  (:func:`~asdtrrt_ompl.studies.tables.write_tables`): Table 2's columns (mean time, mean
  path, successes) plus medians, standard deviations and nodes;
* :data:`TABLE2_TARGETS`, :func:`plane2d_targets`, :func:`write_targets` — ``targets.md``:
  the targets (fixed in advance, never tuned) as ratios, PASS, MISS or N/A;
* :func:`first_run_trees`, :func:`draw_trees` — ``trees.png``: both trees and the path of
  each AS-DTRRT variant's first run, as the paper's Fig 7/8.  The database cannot hold a
  tree, so the run is repeated in-process with the seed the campaign derived for it
  (:func:`~asdtrrt_ompl.bench.replay_run`).

Statistics are over the successful runs (exact and correct solutions); successes are counted
over all runs.
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from asdtrrt_ompl.bench import (
    RunProtocol,
    Target,
    Verdict,
    check_targets,
    is_pipeline,
    ratio,
    replay_run,
    run_seed,
    successful,
)
from asdtrrt_ompl.outputs.map_plot import draw_map
from asdtrrt_ompl.outputs.plots import agg_pyplot
from asdtrrt_ompl.planners.configs import PlannerConfig

#: AS-DTRRT and its ablations whose trees are drawn (display names of packaged planner files).
OURS = ("ASDTRRT", "ASDTRRT-noAPF", "ASDTRRT-fixedStep", "DTRRT")
#: Table 2's planners: every packaged planner file -- AS-DTRRT, its ablations (the paper's
#: D-RRT is DTRRT), its raw search, the stock planners (RRT* stopped at its first solution,
#: RRTConnect, BiTRRT, AORRTC: the stand-in for the paper's Bi-RRT*) and the pipelines.
TABLE2_PLANNERS = ("ASDTRRT", "ASDTRRT-noAPF", "ASDTRRT-fixedStep", "ASDTRRT-noRetry",
                   "ASDTRRT-eager", "DTRRT", "ASDTRRT-raw", "RRTstar", "RRTConnect", "BiTRRT",
                   "AORRTC", "RRTConnect+simplify", "RRTConnect+cut", "BiTRRT+simplify")
#: RRT* optimising for AS-DTRRT's median time (the equal-time phase).
SAME_TIME = "RRTstar-sameTime"

PAPER_TABLE2 = ("Paper's Table 2 (MATLAB, its own map): RRT* 17.661 s / 120.344 mm / 45; "
                "D-RRT 4.263 / 127.852 / 50; Bi-RRT* 1.172 / 118.326 / 50; "
                "A-RRT 10.364 / 110.314 / 48; AS-DTRRT 0.696 / 114.436 / 50.")


# -- the table ----------------------------------------------------------------------------
def _stat(fn, a: np.ndarray) -> float:
    return float(fn(a)) if len(a) else math.nan


def table_rows(runs: pd.DataFrame, order: list[str]) -> list[dict]:
    """One row per planner of ``order`` that has runs in ``runs`` (``read_runs`` of the DB).

    Nodes are our planners' ``nodes`` counter (both trees), else OMPL's ``graph states``.
    """
    ok_all = successful(runs)
    if "correct_solution" in runs:
        ok_all &= pd.to_numeric(runs["correct_solution"], errors="coerce") == 1
    rows = []
    for name in order:
        group = runs[runs["planner"] == name]
        if group.empty:
            continue
        ok = group[ok_all.loc[group.index]]
        t = pd.to_numeric(ok["time"], errors="coerce").to_numpy(float)
        length = pd.to_numeric(ok["solution_length"], errors="coerce").to_numpy(float)
        nodes = pd.Series(np.nan, index=ok.index)
        if "nodes" in ok:
            nodes = pd.to_numeric(ok["nodes"], errors="coerce")
        if "graph_states" in ok:
            nodes = nodes.fillna(pd.to_numeric(ok["graph_states"], errors="coerce"))
        nodes = nodes.dropna().to_numpy(float)
        rows.append({
            "planner": name,
            "mean time s": _stat(np.mean, t),
            "mean path mm": _stat(np.mean, length),
            "successes": len(ok),
            "runs": len(group),
            "median time s": _stat(np.median, t),
            "median path mm": _stat(np.median, length),
            "std time s": _stat(np.std, t),
            "std path mm": _stat(np.std, length),
            "median nodes": _stat(np.median, nodes),
        })
    return rows


def table_lines(rows: list[dict]) -> list[str]:
    """``table.md`` below its command and note (:func:`~asdtrrt_ompl.studies.tables.write_tables`):
    raw paths and pipelines in separate tables, then the paper's Table 2."""
    lines: list[str] = []
    pipelines = [r for r in rows if is_pipeline(r["planner"])]
    raw = [r for r in rows if not is_pipeline(r["planner"])]
    for title, part in (("Raw paths (the search's own path)", raw),
                        ("Pipelines (search + post-processing, timed together)", pipelines)):
        if not part:
            continue
        lines += ["", f"### {title}", "",
                  "| Search algorithm | Average time /s | Average path /mm | Successful "
                  "trials | Median time /s | Median path /mm | Median nodes |",
                  "|---|---|---|---|---|---|---|"]
        for r in part:
            lines.append(f"| {r['planner']} | {r['mean time s']:.4f} | "
                         f"{r['mean path mm']:.3f} | {r['successes']}/{r['runs']} | "
                         f"{r['median time s']:.4f} | {r['median path mm']:.3f} | "
                         f"{r['median nodes']:.0f} |")
    lines += ["", PAPER_TABLE2]
    return lines


# -- the targets --------------------------------------------------------------------------
#: Table 2's targets on the 2-D map, each with its wording (the first column of targets.md).
TABLE2_TARGETS = (
    Target("median time s", "RRTConnect", 1.5, unit=" s", label="median time <= 1.5 x "
           "RRTConnect's (AS-DTRRT's corner cutting included)"),
    Target("median time s", "RRTConnect", unit=" s", label="median time <= RRTConnect's "
           "(AS-DTRRT's corner cutting included)"),
    Target("median path mm", "RRTConnect+simplify",
           label="median path <= RRTConnect+simplify's (pipelines)"),
    Target("median time s", "RRTConnect+cut", unit=" s",
           label="median time <= RRTConnect+cut's (pipelines)"),
    Target("median path mm", "RRTConnect", 0.8, mine="ASDTRRT-raw",
           label="raw search: median path <= 0.8 x RRTConnect's (raw paths)"),
    Target("median path mm", SAME_TIME, label="median path <= RRT* given the same time"),
    Target("median nodes", "ASDTRRT-fixedStep", strict=True,
           label="adaptive step: fewer nodes than fixed step"),
    Target("median time s", "ASDTRRT-fixedStep", strict=True, unit=" s",
           label="adaptive step: less time than fixed step"),
    Target("median time s", "DTRRT", strict=True, unit=" s",
           label="AS-DTRRT: less time than the paper's D-RRT (DTRRT)"),
    Target("median path mm", "DTRRT", strict=True,
           label="AS-DTRRT: shorter path than the paper's D-RRT (DTRRT)"),
)


def plane2d_targets(rows: list[dict]) -> list[Verdict]:
    """AS-DTRRT's targets on the 2-D map (medians over successful runs); N/A where a planner
    was not run or has no successful run.  Paths are compared like with like: AS-DTRRT's
    cut path with pipelines and with RRT* given the same time, its raw search
    (ASDTRRT-raw) with raw peers; times always include everything inside the solve
    (AS-DTRRT's corner cutting included)."""
    r = {row["planner"]: row for row in rows}
    a = r.get("ASDTRRT")
    first = Verdict("AS-DTRRT succeeds in every run", *(
        ("ASDTRRT not run", None) if a is None
        else (f"{a['successes']}/{a['runs']}", a["successes"] == a["runs"])))

    def median(planner: str, column: str) -> float | None:
        return r[planner][column] if planner in r else None

    def measured(t: Target, mine: float, peer: float) -> str:
        return f"{mine:.4g}{t.unit} / {peer:.4g}{t.unit} = {ratio(mine, peer):.3f}"

    return [first, *check_targets(TABLE2_TARGETS, median, measured, missing_join=", ")]


def write_targets(out: Path, verdicts: list[Verdict], command: str) -> list[str]:
    """``targets.md``; returns one ``PASS/MISS/N/A  target: measured`` line per check."""
    lines = [f"Command: `{command}`", "",
             "Targets (fixed in advance, never tuned) as ratios from this one run "
             "(medians over successful runs; paths compared like with like: pipelines with "
             "pipelines, raw paths with raw paths).", "",
             "| Target | Measured | Result |", "|---|---|---|"]
    lines += [f"| {v.text} | {v.measured} | {v.status} |" for v in verdicts]
    (out / "targets.md").write_text("\n".join(lines) + "\n", encoding="utf-8")
    return [v.line for v in verdicts]


# -- the trees ----------------------------------------------------------------------------
@dataclass(frozen=True)
class RunTrees:
    """One repeated run: its seed, trees (edge arrays) and their node count, the path and
    the path before corner cutting, and the path's length."""

    run: int
    seed: int | None
    trees: tuple[np.ndarray, ...]
    nodes: int
    path: np.ndarray | None
    raw: np.ndarray | None
    length: float


def first_run_trees(experiment, configs: list[PlannerConfig], protocol: RunProtocol,
                    runs: pd.DataFrame | None = None, run: int = 0) -> dict[str, RunTrees]:
    """Repeat run ``run`` of every AS-DTRRT variant in ``configs`` under the campaign's
    ``protocol`` and keep its trees.

    With ``runs`` (the database's), a repeated path length that differs from the recorded
    one is reported on stderr: the run was cut by the time limit and is not repeatable.
    """
    out = {}
    for config in configs:
        if config.planner != "ASDTRRT":
            continue
        planner, _, _ = replay_run(experiment, config, protocol, run)
        record = planner.last_solve
        snapshots = [t for t in (record.start_tree, record.goal_tree) if t is not None]
        trees = tuple(t.edges() for t in snapshots)
        nodes = sum(len(t) for t in snapshots)
        path = record.path
        length = (float(np.sum(np.linalg.norm(np.diff(path, axis=0), axis=1)))
                  if path is not None and len(path) > 1 else math.nan)
        seed = (run_seed(protocol.seed, experiment.name, config.seed_name, run)
                if hasattr(planner, "seed") else None)
        out[config.display_name] = RunTrees(run, seed, trees, nodes, path, record.raw_path,
                                           length)
        if runs is not None:
            _compare(runs, config.display_name, run, length)
    return out


def _compare(runs: pd.DataFrame, name: str, run: int, length: float) -> None:
    rec = runs[(runs["planner"] == name) & (runs["run"] == run)]
    if rec.empty or "solution_length" not in rec:
        return
    recorded = float(pd.to_numeric(rec["solution_length"], errors="coerce").iloc[0])
    same = (math.isnan(recorded) and math.isnan(length)) or math.isclose(
        recorded, length, rel_tol=1e-5)  # the log keeps 6 significant digits
    if not same:
        print(f"trees.png: {name} run {run} repeated with path {length:.4f}, recorded "
              f"{recorded:.4f} (cut by the time limit?)", file=sys.stderr)


def draw_trees(out: Path, problem, captures: dict[str, RunTrees], rows: list[dict],
               command: str) -> Path:
    """``trees.png``: the map, both trees (start blue, goal green) and the path of each run
    in ``captures`` (red; dashed before corner cutting)."""
    plt = agg_pyplot()
    names = [r["planner"] for r in rows if r["planner"] in captures]
    names += [n for n in captures if n not in names]
    cols = min(3, max(1, len(names)))
    nrows = max(1, math.ceil(len(names) / cols))
    fig, axes = plt.subplots(nrows, cols, figsize=(5 * cols, 5 * nrows), squeeze=False)
    by_name = {r["planner"]: r for r in rows}
    for ax, name in zip(np.ravel(axes), names, strict=False):
        draw_map(ax, problem, colour="0.3")
        cap = captures[name]
        for k, edges in enumerate(cap.trees):
            colour = ("tab:blue", "tab:green")[k % 2]
            for e in edges:
                ax.plot(e[:, 0], e[:, 1], color=colour, lw=0.6)
        if cap.raw is not None:
            ax.plot(cap.raw[:, 0], cap.raw[:, 1], "--", color="tab:red", lw=1)
        if cap.path is not None:
            ax.plot(cap.path[:, 0], cap.path[:, 1], "-o", color="tab:red", lw=2, ms=3)
        title = (f"{name}: run {cap.run} (seed {cap.seed}), {cap.nodes} nodes, "
                 f"{cap.length:.1f} mm")
        if name in by_name:
            row = by_name[name]
            title += (f"\nmedian of all runs {row['median time s']:.3f} s, "
                      f"{row['median path mm']:.1f} mm")
        ax.set_title(title, fontsize=9)
    for ax in np.ravel(axes)[len(names):]:
        ax.axis("off")
    fig.suptitle("plane2d: start tree blue, goal tree green, path red "
                 f"(dashed: before corner cutting)\n{command}", fontsize=8)
    fig.tight_layout(rect=(0.0, 0.0, 1.0, 1.0 - 0.35 / (5 * nrows)))  # room for the suptitle
    path = out / "trees.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
