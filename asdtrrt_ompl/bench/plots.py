"""Plots from any OMPL benchmark database (``benchmark/plot.py`` is its command line).

Works on databases written by ``ompl_benchmark_statistics`` / ``ompl.tools.readBenchmarkLog``
(ours, C++ OMPL's, MoveIt's): the schema (experiments, plannerConfigs, runs, progress) is read
generically, column names are looked up from a list of known spellings, and whatever is
missing is skipped.  Per experiment: box plots of planning time, solution length and
end-effector path length per planner, raw planners and pipelines in separate panels as in
``summary.md`` (:func:`~asdtrrt_ompl.bench.summary.is_pipeline`; each panel on its own
y-axis, as its label says, and a legend of what the median line, the mean triangle, the
box, the whiskers and the outliers are), success bars, and progress
over time (mean over runs) for every progress property that has data.  An end-effector path
that only repeats the path length (the 2-D map's) gets no plot of its own.

Every planner keeps one colour in every plot of a database (:func:`planner_colours`: up to
20 distinct colours of a qualitative map, by the planner's place in the sorted names), and
legends sit outside the axes, so no curve is hidden.
"""

from __future__ import annotations

import re
import sqlite3
import warnings
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pandas as pd

from asdtrrt_ompl.bench.summary import is_pipeline, repeats
from asdtrrt_ompl.files import fit_name
from asdtrrt_ompl.names import current_name
from asdtrrt_ompl.outputs.plots import agg_pyplot, save_claimed

# Known spellings (OMPL first, then MoveIt's) of what the box plots show.
BOX_METRICS = (
    ("time", "planning time [s]", ("time", "total_time", "process_time", "solve_time")),
    ("length", "solution length", ("solution_length", "path_length", "path_plan_length")),
    ("ee_path", "end-effector path [mm]", ("ee_path_length_mm",)),
    ("duration", "trajectory duration [s]", ("trajectory_duration",)),
)
_PREFIXES = ("geometric_", "control_", "multilevel_")

#: 20 qualitative colours: matplotlib's tab20, its ten strong hues first, then their light
#: companions, so up to ten planners get clearly different hues and twenty stay distinct.
PALETTE = (
    "#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
    "#bcbd22", "#17becf", "#aec7e8", "#ffbb78", "#98df8a", "#ff9896", "#c5b0d5", "#c49c94",
    "#f7b6d2", "#c7c7c7", "#dbdb8d", "#9edae5")


def planner_colours(planners) -> dict[str, str]:
    """A colour per planner name, by its place among the sorted names (the same name gets
    the same colour in every plot of a database); beyond 20 planners colours repeat."""
    return {p: PALETTE[i % len(PALETTE)] for i, p in enumerate(sorted(set(map(str, planners))))}


def _columns(conn: sqlite3.Connection, table: str) -> list[str]:
    return [r[1] for r in conn.execute(f"PRAGMA table_info({table})")]


def _tables(conn: sqlite3.Connection) -> set[str]:
    return {r[0] for r in conn.execute("SELECT name FROM sqlite_master WHERE type='table'")}


def _short(name) -> str:
    name = str(name)
    for prefix in _PREFIXES:
        if name.startswith(prefix):
            return name[len(prefix):]
    return name


def _named(runs: pd.DataFrame, conn: sqlite3.Connection, tables: set[str], table: str,
           key: str, column: str) -> pd.DataFrame:
    """``runs`` with ``column``: the ``name`` of the row of ``table`` that ``runs[key]``
    points at (the column's own name where the database has no such table or key)."""
    if table in tables and key in runs:
        names = pd.read_sql_query(f"SELECT id, name FROM {table}", conn)
        runs = runs.merge(names.rename(columns={"id": key, "name": column}), on=key,
                          how="left")
    if column not in runs:
        runs[column] = column
    return runs


def read_database(db: str | Path) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Runs (with ``experiment`` and ``planner`` names; an old column under its current
    name, :func:`asdtrrt_ompl.names.current_name`) and progress rows of a database.

    Raises
    ------
    ValueError
        If the file is not an OMPL benchmark database (no ``runs`` table).
    """
    db = Path(db)
    if not db.is_file():
        raise ValueError(f"{db}: file not found")
    with sqlite3.connect(f"file:{db}?mode=ro", uri=True) as conn:
        tables = _tables(conn)
        if "runs" not in tables:
            raise ValueError(f"{db}: not an OMPL benchmark database (no 'runs' table)")
        runs = pd.read_sql_query("SELECT * FROM runs", conn).rename(columns=current_name)
        runs = _named(runs, conn, tables, "experiments", "experimentid", "experiment")
        runs = _named(runs, conn, tables, "plannerConfigs", "plannerid", "planner")
        runs["planner"] = runs["planner"].map(_short)
        progress = pd.DataFrame()
        if "progress" in tables and "runid" in _columns(conn, "progress"):
            progress = pd.read_sql_query("SELECT * FROM progress", conn)
    return runs, progress


def success_mask(runs: pd.DataFrame) -> pd.Series:
    """Exact solutions: status 'Exact solution' (6) if recorded, else solved and not approximate."""
    if "status" in runs and runs["status"].notna().any():
        return pd.to_numeric(runs["status"], errors="coerce") == 6
    if "solved" in runs:
        solved = pd.to_numeric(runs["solved"], errors="coerce").fillna(0) > 0
        if "approximate_solution" in runs:
            solved &= ~(pd.to_numeric(runs["approximate_solution"], errors="coerce")
                        .fillna(0) > 0)
        return solved
    return pd.Series(True, index=runs.index)


def _slug(text: str) -> str:
    """``text`` as a short part of a file name (a long experiment name is cut, with a hash)."""
    return fit_name(re.sub(r"[^A-Za-z0-9_.-]+", "_", str(text)).strip("_") or "x")


#: What the box plots' legend says each mark is (matplotlib's ``boxplot`` defaults:
#: whiskers at 1.5 interquartile ranges, the mean a triangle).
BOX_KEY = ("median", "mean", "box: middle half of the runs (quartiles)",
           "whiskers: farthest runs within 1.5 × the box's height",
           "outliers: runs beyond the whiskers")
#: The legend's title where raw planners and pipelines are in two panels.
SEPARATE_AXES = "each panel has its own y-axis"


def _box(ax, groups: dict[str, np.ndarray], ylabel: str, title: str,
         colours: dict[str, str]) -> dict:
    """One panel of box plots; matplotlib's artists (``boxplot``'s dict)."""
    names = list(groups)
    data = [groups[n] if len(groups[n]) else np.array([np.nan]) for n in names]
    # A black median: the default orange would vanish in an orange planner's box.
    parts = ax.boxplot(data, showmeans=True, patch_artist=True,
                       medianprops={"color": "black", "linewidth": 1.5})
    for name, patch in zip(names, parts["boxes"], strict=True):
        patch.set_facecolor(colours[name])
        patch.set_alpha(0.75)
    ax.set_xticks(range(1, len(names) + 1), names, rotation=30, ha="right")
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=10)
    ax.grid(axis="y", alpha=0.3)
    return parts


def _box_key(ax, parts: dict, separate: bool) -> None:
    """The legend of the marks (:data:`BOX_KEY`), outside the last panel; its title says
    when the panels do not share their y-axis."""
    from matplotlib.patches import Patch

    handles = [parts["medians"][0], parts["means"][0],
               Patch(facecolor="0.85", edgecolor="black"), parts["whiskers"][0],
               parts["fliers"][0]]
    ax.legend(handles, BOX_KEY, loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8,
              title=SEPARATE_AXES if separate else None, title_fontsize=8)


def _box_figure(plt, groups: dict[str, np.ndarray], label: str, experiment: str,
                colours: dict[str, str]):
    """Raw planners and pipelines side by side (one panel where only one kind ran), each
    panel on its own y-axis (a pipeline's path is often far shorter than a raw one's), as
    the legend says, with what its marks are."""
    kinds = [(title, {p: v for p, v in groups.items() if is_pipeline(p) == pipe})
             for title, pipe in (("raw paths", False), ("pipelines", True))]
    kinds = [(t, g) for t, g in kinds if g]
    widths = [len(g) for _, g in kinds]
    fig, axes = plt.subplots(1, len(kinds), figsize=(1.0 * sum(widths) + 2.5 * len(kinds) + 3.0,
                                                     4.8),
                             squeeze=False, gridspec_kw={"width_ratios": widths})
    separate = len(kinds) > 1
    for ax, (title, g) in zip(axes[0], kinds, strict=True):
        ylabel = f"{label}, own y-axis" if separate else label
        parts = _box(ax, g, ylabel, f"{experiment}: {label}, {title}", colours)
    _box_key(axes[0][-1], parts, separate)
    return fig


def make_plots(db: str | Path, out_dir: str | Path,
               claim: Callable[[Path], Path] | None = None) -> list[Path]:
    """Draw every plot the database supports into ``out_dir``; return the files written.

    ``claim(path) -> path`` is called before each file is written (a command's
    :class:`~asdtrrt_ompl.outputs.safe_dir.OutputDir` records it, or refuses to replace a
    file it did not write).
    """
    plt = agg_pyplot()
    runs, progress = read_database(db)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    claim = claim or (lambda path: path)
    written: list[Path] = []
    ok = success_mask(runs)
    colours = planner_colours(runs["planner"])
    for experiment, sub in runs.groupby("experiment", sort=True):
        planners = sorted(sub["planner"].unique())
        tag = _slug(experiment)
        for key, label, spellings in BOX_METRICS:
            column = next((c for c in spellings if c in sub and sub[c].notna().any()), None)
            if column is None:
                continue
            if key == "ee_path" and any(repeats(sub, column, c) for c in BOX_METRICS[1][2]
                                        if c in sub):
                continue            # the path length again (the 2-D map's point paths)
            # Time over every run (a timeout's time is its limit); path metrics over solutions.
            rows = sub if key == "time" else sub[ok.loc[sub.index]]
            groups = {p: pd.to_numeric(rows.loc[rows["planner"] == p, column],
                                       errors="coerce").dropna().to_numpy() for p in planners}
            if not any(len(v) for v in groups.values()):
                continue
            fig = _box_figure(plt, groups, label, experiment, colours)
            written.append(save_claimed(fig, out / f"{tag}_{key}.png", claim))
        fig, ax = plt.subplots(figsize=(0.9 * len(planners) + 3, 4.0))
        counts = [int(ok.loc[sub.index][sub["planner"] == p].sum()) for p in planners]
        totals = [int((sub["planner"] == p).sum()) for p in planners]
        ax.bar(planners, totals, color="0.85", label="runs")
        ax.bar(planners, counts, color=[colours[p] for p in planners], label="exact solutions")
        for i, (k, n) in enumerate(zip(counts, totals, strict=True)):
            ax.text(i, k, f"{k}/{n}", ha="center", va="bottom", fontsize=8)
        ax.set_ylabel("runs")
        ax.set_title(f"{experiment}: successes (coloured: exact solutions, grey: all runs)")
        ax.set_xticks(range(len(planners)), planners, rotation=30, ha="right")
        written.append(save_claimed(fig, out / f"{tag}_success.png", claim))
        written += _progress_plots(sub, progress, experiment, out / f"{tag}_progress", claim,
                                   colours)
    return written


def _progress_plots(sub: pd.DataFrame, progress: pd.DataFrame, experiment: str,
                    stem: Path, claim: Callable[[Path], Path],
                    colours: dict[str, str]) -> list[Path]:
    if progress.empty or "id" not in sub or "time" not in progress:
        return []
    rows = progress[progress["runid"].isin(sub["id"])]
    if rows.empty:
        return []
    rows = rows.merge(sub[["id", "planner"]].rename(columns={"id": "runid"}), on="runid")
    plt = agg_pyplot()
    written = []
    for prop in [c for c in progress.columns if c not in ("runid", "time")]:
        data = rows[["runid", "planner", "time", prop]].copy()
        data[prop] = pd.to_numeric(data[prop], errors="coerce")
        data = data.dropna(subset=[prop])
        if data.empty:
            continue
        fig, ax = plt.subplots(figsize=(9.5, 4.8))
        grid = np.linspace(0.0, float(data["time"].max()), 200)
        for planner, pdata in data.groupby("planner", sort=True):
            curves = []
            for _, run in pdata.groupby("runid"):
                run = run.sort_values("time")
                # Step-wise: a value holds until the next sample; nothing before the first.
                idx = np.searchsorted(run["time"].to_numpy(), grid, side="right") - 1
                vals = run[prop].to_numpy()[np.clip(idx, 0, None)]
                curves.append(np.where(idx >= 0, vals, np.nan))
            with np.errstate(all="ignore"), warnings.catch_warnings():
                warnings.simplefilter("ignore", RuntimeWarning)  # all-NaN before 1st sample
                mean = np.nanmean(np.array(curves), axis=0)
            dashed = "--" if is_pipeline(planner) else "-"
            ax.plot(grid, mean, dashed, color=colours[planner],
                    label=f"{planner} ({len(curves)} runs)")
        ax.set_xlabel("time [s]")
        ax.set_ylabel(prop.replace("_", " "))
        ax.set_title(f"{experiment}: {prop.replace('_', ' ')} over time (mean)")
        ax.grid(alpha=0.3)
        # Outside the axes, so no curve is hidden; dashed: pipelines.
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8,
                  title="solid: raw, dashed: pipeline", title_fontsize=8)
        written.append(save_claimed(fig, Path(f"{stem}_{_slug(prop)}.png"), claim))
    return written
