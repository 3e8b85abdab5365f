"""The safety-clearance study's ``summary.md``: per experiment, planners × clearances, and
how each planner changes from the smallest clearance to the largest."""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

import pandas as pd

from asdtrrt_ompl.bench import markdown_table, plus_minus, ratio
from asdtrrt_ompl.studies.clearance.study import ClearanceStudy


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


__all__ = ["summary_markdown"]
