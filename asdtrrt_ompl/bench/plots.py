"""Plots from any OMPL benchmark database (``benchmark/plot.py`` is its command line).

Works on databases written by ``ompl_benchmark_statistics`` / ``ompl.tools.readBenchmarkLog``
(ours, C++ OMPL's, MoveIt's): the schema (experiments, plannerConfigs, runs, progress) is read
generically, column names are looked up from a list of known spellings, and whatever is
missing is skipped.  Per experiment: box plots of planning time, solution length and
end-effector path length per planner, success bars, and progress over time (mean over runs)
for every progress property that has data.
"""

from __future__ import annotations

import re
import sqlite3
import warnings
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pandas as pd

from asdtrrt_ompl.outputs.plots import agg_pyplot

# Known spellings (OMPL first, then MoveIt's) of what the box plots show.
BOX_METRICS = (
    ("time", "planning time [s]", ("time", "total_time", "process_time", "solve_time")),
    ("length", "solution length", ("solution_length", "path_length", "path_plan_length")),
    ("ee_path", "end-effector path [mm]", ("ee_path_length_mm",)),
    ("duration", "trajectory duration [s]", ("trajectory_duration",)),
)
_PREFIXES = ("geometric_", "control_", "multilevel_")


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
    """Runs (with ``experiment`` and ``planner`` names) and progress rows of a database.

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
        runs = pd.read_sql_query("SELECT * FROM runs", conn)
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
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", str(text)).strip("_") or "x"


def _box(ax, groups: dict[str, np.ndarray], ylabel: str, title: str) -> None:
    names = list(groups)
    data = [groups[n] if len(groups[n]) else np.array([np.nan]) for n in names]
    ax.boxplot(data, showmeans=True)
    ax.set_xticks(range(1, len(names) + 1), names, rotation=30, ha="right")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(axis="y", alpha=0.3)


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
    for experiment, sub in runs.groupby("experiment", sort=True):
        planners = sorted(sub["planner"].unique())
        tag = _slug(experiment)
        for key, label, spellings in BOX_METRICS:
            column = next((c for c in spellings if c in sub and sub[c].notna().any()), None)
            if column is None:
                continue
            # Time over every run (a timeout's time is its limit); path metrics over solutions.
            rows = sub if key == "time" else sub[ok.loc[sub.index]]
            groups = {p: pd.to_numeric(rows.loc[rows["planner"] == p, column],
                                       errors="coerce").dropna().to_numpy() for p in planners}
            if not any(len(v) for v in groups.values()):
                continue
            fig, ax = plt.subplots(figsize=(1.2 * len(planners) + 3, 4.5))
            _box(ax, groups, label, f"{experiment}: {label}")
            written.append(_save(fig, out / f"{tag}_{key}.png", claim))
        fig, ax = plt.subplots(figsize=(1.2 * len(planners) + 3, 4.0))
        counts = [int(ok.loc[sub.index][sub["planner"] == p].sum()) for p in planners]
        totals = [int((sub["planner"] == p).sum()) for p in planners]
        ax.bar(planners, totals, color="0.85", label="runs")
        ax.bar(planners, counts, color="tab:green", label="exact solutions")
        for i, (k, n) in enumerate(zip(counts, totals, strict=True)):
            ax.text(i, k, f"{k}/{n}", ha="center", va="bottom")
        ax.set_ylabel("runs")
        ax.set_title(f"{experiment}: successes")
        ax.tick_params(axis="x", rotation=30)
        ax.legend(loc="lower right")
        written.append(_save(fig, out / f"{tag}_success.png", claim))
        written += _progress_plots(sub, progress, experiment, out / f"{tag}_progress", claim)
    return written


def _progress_plots(sub: pd.DataFrame, progress: pd.DataFrame, experiment: str,
                    stem: Path, claim: Callable[[Path], Path]) -> list[Path]:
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
        fig, ax = plt.subplots(figsize=(6.5, 4.5))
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
            ax.plot(grid, mean, label=f"{planner} ({len(curves)} runs)")
        ax.set_xlabel("time [s]")
        ax.set_ylabel(prop.replace("_", " "))
        ax.set_title(f"{experiment}: {prop.replace('_', ' ')} over time (mean)")
        ax.grid(alpha=0.3)
        ax.legend()
        written.append(_save(fig, Path(f"{stem}_{_slug(prop)}.png"), claim))
    return written


def _save(fig, path: Path, claim: Callable[[Path], Path]) -> Path:
    fig.tight_layout()
    try:
        path = claim(path)
        fig.savefig(path, dpi=120)
    finally:
        agg_pyplot().close(fig)
    return path
