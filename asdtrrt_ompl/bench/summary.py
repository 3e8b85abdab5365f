"""Summaries computed from the benchmark database (never typed by hand).

* :func:`planner_summary` — per experiment and planner: successes out of runs, time μ ± σ
  and median, path length, end-effector path (mm) and trajectory duration μ ± σ;
* :func:`summary_markdown` — those rows as two tables per experiment that are never mixed:
  **raw paths** (what a planner's search returns: stock planners, ``ASDTRRT-raw``) and
  **pipelines** (search plus post-processing, all inside the timed solve: AS-DTRRT with its
  corner cutting, ``RRTConnect+simplify``, ``RRTConnect+cut``, ``BiTRRT+simplify``, ...);
  :func:`is_pipeline` says which is which.

The targets checked against these medians are in :mod:`asdtrrt_ompl.bench.targets`.

Statistics of time and path are over the successful runs (exact solutions), as the paper
reports them; successes are counted over all runs.
"""

from __future__ import annotations

import math
from collections.abc import Iterable

import numpy as np
import pandas as pd

STATUS_EXACT = 6
ASDTRRT = "ASDTRRT"

# Column (DB name) -> label of the μ ± σ columns of the summary.
_METRICS = (("time", "time s"), ("solution_length", "path length"),
            ("ee_path_length_mm", "ee path mm"), ("trajectory_duration", "trajectory duration s"),
            ("simplified_solution_length", "simplified path length"))


def successful(runs: pd.DataFrame) -> pd.Series:
    """Runs that ended with an exact solution."""
    if "status" in runs:
        return pd.to_numeric(runs["status"], errors="coerce") == STATUS_EXACT
    solved = pd.to_numeric(runs.get("solved", 0), errors="coerce").fillna(0) > 0
    approx = pd.to_numeric(runs.get("approximate_solution", 0), errors="coerce").fillna(0) > 0
    return solved & ~approx


def repeats(runs: pd.DataFrame, column: str, other: str) -> bool:
    """True when ``column`` holds ``other``'s values on every run having both (to the six
    significant digits OMPL's log keeps): e.g. the 2-D map's ee path, its path length."""
    if column not in runs or other not in runs:
        return column not in runs
    a = pd.to_numeric(runs[column], errors="coerce")
    b = pd.to_numeric(runs[other], errors="coerce")
    both = a.notna() & b.notna()
    return bool(np.allclose(a[both], b[both], rtol=1e-5, atol=0.0)) and not (
        a.notna() & ~b.notna()).any()


def planner_summary(runs: pd.DataFrame) -> pd.DataFrame:
    """One row per (experiment, planner); see the module docstring.  The ee path is left
    out where it :func:`repeats` the path length."""
    rows = []
    ok_all = successful(runs)
    skip = {e for e, g in runs.groupby("experiment")
            if repeats(g, "ee_path_length_mm", "solution_length")}
    for (experiment, planner), group in runs.groupby(["experiment", "planner"], sort=True):
        ok = group[ok_all.loc[group.index]]
        row = {"experiment": experiment, "planner": planner, "runs": len(group),
               "successes": len(ok)}
        for column, label in _METRICS:
            repeated = column == "ee_path_length_mm" and experiment in skip
            if repeated or column not in group or group[column].isna().all():
                continue
            values = pd.to_numeric(ok[column], errors="coerce").dropna()
            row[f"{label} mean"] = values.mean() if len(values) else math.nan
            row[f"{label} std"] = values.std(ddof=1) if len(values) > 1 else math.nan
            row[f"{label} median"] = values.median() if len(values) else math.nan
        rows.append(row)
    return pd.DataFrame(rows)


def plus_minus(mean: float, std: float, digits: int) -> str:
    """``mean ± std`` with ``digits`` decimals (``mean`` alone without a std, — for nan)."""
    if mean != mean:
        return "—"
    return f"{mean:.{digits}f} ± {std:.{digits}f}" if std == std else f"{mean:.{digits}f}"


def markdown_table(header: list[str], rows: Iterable[list[str]]) -> str:
    """A Markdown table of ``rows`` under ``header``."""
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)


#: Planners of this suite whose path is their search's raw path (no post-processing).
RAW_VARIANTS = frozenset({"ASDTRRT-raw"})


def is_pipeline(planner: str) -> bool:
    """Whether a planner's recorded path and time include post-processing.

    Pipelines are named ``<planner>+<post-processor>``; AS-DTRRT and its ablations cut
    corners inside their solve (all but ``ASDTRRT-raw`` and any name ending in ``-raw``).
    Stock planners return their raw path (the benchmark does not let OMPL simplify).
    """
    if "+" in planner:
        return True
    if planner in RAW_VARIANTS or planner.endswith("-raw"):
        return False
    return planner == ASDTRRT or planner.startswith(ASDTRRT + "-") or planner == "DTRRT"


def summary_markdown(summary: pd.DataFrame) -> str:
    """The per-planner summary as Markdown, per experiment a raw-path and a pipeline table."""
    parts = []
    for experiment, group in summary.groupby("experiment", sort=True):
        pipe = group["planner"].map(is_pipeline)
        for title, part in (("raw paths (the search's own path)", group[~pipe]),
                            ("pipelines (search + post-processing, timed together)",
                             group[pipe])):
            if len(part):
                parts.append(f"### {experiment}: {title}\n\n" + _summary_table(part))
    return "\n\n".join(parts)


def _summary_table(group: pd.DataFrame) -> str:
    header = ["planner", "successes", "time s (μ ± σ)", "time s (median)"]
    labels = [(lbl, 1 if "mm" in lbl else 3) for _, lbl in _METRICS[1:]
              if f"{lbl} mean" in group and group[f"{lbl} mean"].notna().any()]
    header += [f"{lbl} (μ ± σ)" for lbl, _ in labels]
    rows = []
    for _, r in group.iterrows():
        row = [r["planner"], f"{r['successes']}/{r['runs']}",
               plus_minus(r.get("time s mean", math.nan), r.get("time s std", math.nan), 3),
               plus_minus(r.get("time s median", math.nan), math.nan, 3)]
        row += [plus_minus(r.get(f"{lbl} mean", math.nan), r.get(f"{lbl} std", math.nan), d)
                for lbl, d in labels]
        rows.append(row)
    return markdown_table(header, rows)


__all__ = ["ASDTRRT", "RAW_VARIANTS", "STATUS_EXACT", "is_pipeline", "markdown_table",
           "planner_summary", "plus_minus", "repeats", "successful", "summary_markdown"]
