"""Summaries computed from the benchmark database (never typed by hand).

* :func:`planner_summary` — per experiment and planner: successes out of runs, time μ ± σ
  and median, path length, end-effector path (mm) and trajectory duration μ ± σ;
* :func:`summary_markdown` — those rows as two tables per experiment that are never mixed:
  **raw paths** (what a planner's search returns: stock planners, ``ASDTRRT-raw``) and
  **pipelines** (search plus post-processing, all inside the timed solve: AS-DTRRT with its
  corner cutting, ``RRTConnect+simplify``, ``RRTConnect+cut``, ``BiTRRT+simplify``, ...);
  :func:`is_pipeline` says which is which;
* :func:`check_targets` — the targets (fixed in advance, never tuned): AS-DTRRT's ratios
  against its peers, one PASS / MISS / N/A line each, every one reported.

Statistics of time and path are over the successful runs (exact solutions), as the paper
reports them; successes are counted over all runs.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass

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


# -- targets ------------------------------------------------------------------------------
@dataclass(frozen=True)
class Target:
    """``mine``'s median ``metric`` compared with ``factor x`` a peer's median.

    Attributes
    ----------
    metric : str
        ``"time"`` (the run's solve time, post-processing included) or
        ``"ee_path_length_mm"``.
    peer : str
        The peer planner's name.
    factor : float
        The bound is ``factor x`` the peer's median.
    strict : bool
        ``<`` instead of ``<=``.
    mine : str
        Our planner of the comparison (``ASDTRRT``, or ``ASDTRRT-raw`` against raw peers).
    note : str
        Where the target comes from (e.g. the paper's number).
    """

    metric: str
    peer: str
    factor: float
    strict: bool = False
    mine: str = ASDTRRT
    note: str = ""


#: Targets of the first-solution protocol on the roadway transport query.  Paths are
#: compared like with like (AS-DTRRT's cut path with pipelines, its raw path with raw
#: peers); times always include everything the user waits for (AS-DTRRT's corner cutting,
#: a pipeline's post-processing), so AS-DTRRT's time against a raw peer's is the time to
#: a better path.
TRANSPORT_TARGETS = (
    Target("time", "RRTConnect", 0.6, note="pipeline vs raw search"),
    Target("time", "RRTConnect+simplify", 0.25),
    Target("ee_path_length_mm", "RRTConnect+simplify", 0.8),
    Target("time", "RRTConnect+cut", 1.0),
    Target("ee_path_length_mm", "RRTConnect+cut", 1.02),
    Target("time", "RRTstar", 0.8, note="paper: -20.22 %; RRT* to its first solution"),
    Target("ee_path_length_mm", "RRTstar", 0.79, mine="ASDTRRT-raw",
           note="paper: -21.17 %; raw paths"),
    Target("time", "BiTRRT+simplify", 1.0, strict=True),
    Target("ee_path_length_mm", "BiTRRT+simplify", 1.0, strict=True),
    Target("ee_path_length_mm", "BiTRRT", 1.0, strict=True, mine="ASDTRRT-raw",
           note="raw paths"),
)
#: The free-arm approach query and the 2-D map: time only (1.5 x the raw search; 1 x is the
#: moonshot).
APPROACH_TARGETS = (Target("time", "RRTConnect", 1.5, note="pipeline vs raw search"),
                    Target("time", "RRTConnect", 1.0, note="moonshot; pipeline vs raw search"))
PLANE2D_TARGETS = APPROACH_TARGETS
#: Under ``--equal-time``: AS-DTRRT's path no longer than RRT*'s (RRT* optimising for
#: AS-DTRRT's median time).
EQUAL_TIME_TARGETS = (Target("ee_path_length_mm", "RRTstar", 1.0),)


def targets_for(experiment: str, equal_time: bool = False) -> tuple[Target, ...]:
    """The targets of an experiment, by its name."""
    if equal_time:
        return EQUAL_TIME_TARGETS
    if "transport" in experiment:
        return TRANSPORT_TARGETS
    return APPROACH_TARGETS if "approach" in experiment else PLANE2D_TARGETS


def _median(runs: pd.DataFrame, planner: str, metric: str) -> float:
    sel = runs[(runs["planner"] == planner) & successful(runs)]
    if metric not in sel:
        return math.nan
    values = pd.to_numeric(sel[metric], errors="coerce").dropna()
    return float(values.median()) if len(values) else math.nan


def check_targets(runs: pd.DataFrame, equal_time: bool = False) -> list[str]:
    """PASS / MISS / N/A lines for every experiment and each of its targets.

    The lines say what was measured; a MISS is reported, never hidden or tuned away, and a
    target whose planners were not run says N/A.
    """
    lines = []
    for experiment in sorted(runs["experiment"].unique()):
        sub = runs[runs["experiment"] == experiment]
        lines.append(f"{experiment}:")
        mine = sub[sub["planner"] == ASDTRRT]
        if mine.empty:
            lines.append(f"  N/A   {ASDTRRT} was not run")
            continue
        if not equal_time:
            ok = int(successful(mine).sum())
            verdict = "PASS" if ok == len(mine) else "MISS"
            lines.append(f"  {verdict}  {ASDTRRT} succeeds in every run: {ok}/{len(mine)}")
        for target in targets_for(experiment, equal_time):
            lines.append("  " + _target_line(sub, target))
    return lines


def _target_line(runs: pd.DataFrame, t: Target) -> str:
    what = "median time" if t.metric == "time" else "median ee path"
    rel = "<" if t.strict else "<="
    bound = f"{t.factor:g} x {t.peer}" if t.factor != 1.0 else t.peer
    text = f"{t.mine} {what} {rel} {bound}"
    if t.note:
        text += f" ({t.note})"
    planners = set(runs["planner"])
    missing = [n for n in (t.mine, t.peer) if n not in planners]
    if missing:
        return f"N/A   {text}: {' and '.join(missing)} not run"
    mine, peer = _median(runs, t.mine, t.metric), _median(runs, t.peer, t.metric)
    if mine != mine or peer != peer:
        return (f"N/A   {text}: no successful run to compare ({t.mine} {mine:g}, "
                f"{t.peer} {peer:g})")
    limit = t.factor * peer
    passed = mine < limit if t.strict else mine <= limit
    ratio = mine / peer if peer else math.inf
    return (f"{'PASS' if passed else 'MISS'}  {text}: {mine:.4g} vs {peer:.4g} "
            f"(ratio {ratio:.3f}, limit {t.factor:g})")


__all__ = ["APPROACH_TARGETS", "ASDTRRT", "EQUAL_TIME_TARGETS", "PLANE2D_TARGETS",
           "RAW_VARIANTS", "STATUS_EXACT", "TRANSPORT_TARGETS", "Target", "check_targets",
           "is_pipeline", "markdown_table", "planner_summary", "plus_minus", "repeats",
           "successful", "summary_markdown", "targets_for"]
