"""The whole task's trials as tables: the paper's Table 3 layout and why trials failed.

* :func:`task_table` — the trials in the paper's Table 3 layout, with AS-DTRRT's change
  against each peer in percent beside the paper's;
* :func:`failure_table` — why each failed trial failed, by stage and planner status.

Both read a trials table with the current column names or the old ones of committed
results (:data:`asdtrrt_ompl.names.OLD_NAMES`).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from asdtrrt_ompl.bench import ASDTRRT, markdown_table, plus_minus
from asdtrrt_ompl.names import current_name


def failure_table(results: pd.DataFrame) -> str:
    """Why each failed trial failed, for every planner: Markdown, one row per planner and
    (stage, status, message), with the count."""
    if not len(results):
        return ""
    failed = results[~results["success"].astype(bool)].copy()
    if not len(failed):
        return "Every trial succeeded."
    for column in ("failure_stage", "failure_status", "failure"):
        failed[column] = (failed[column].fillna("").astype(str) if column in failed
                          else "(not recorded)")
    rows = []
    totals = results.groupby("planner", sort=False).size()
    for (planner, stage, status, message), group in failed.groupby(
            ["planner", "failure_stage", "failure_status", "failure"], sort=False):
        rows.append([planner, f"{len(group)}/{totals[planner]}", stage or "—", status or "—",
                     message[:200] or "—"])
    return ("**Why trials failed** (stage, planner status, message)\n\n"
            + markdown_table(["planner", "failed trials", "stage", "status", "message"], rows))


#: The paper's Table 3 changes of AS-DTRRT against its baselines (time %, path %), by the
#: planner of this suite that stands in for each baseline (A-RRT has none).
PAPER_TABLE3_CHANGE = {"RRTstar": ("RRT*", -20.22, -21.17), "DTRRT": ("D-RRT", -15.48, -13.78),
                       "AORRTC": ("Bi-RRT*", -4.69, -6.85)}

#: Retimings of the whole-task table: (title, time column, path column).
TASK_RETIMINGS = (("TOPP-RA (time-optimal under the joint limits)", "duration_s",
                   "ee_path_length_mm"),
                  ("quintic segments, the paper's retiming (eqs (19)-(20)), same joint path",
                   "quintic_duration_s", "quintic_ee_path_length_mm"))


def task_table(results: pd.DataFrame) -> str:
    """Markdown in the paper's Table 3 layout from whole-task results, one table per retiming.

    ``results`` has one row per planner and trial: ``planner``, ``success`` (bool),
    ``duration_s`` and ``ee_path_length_mm`` (TOPP-RA) and, where present,
    ``quintic_duration_s`` and ``quintic_ee_path_length_mm`` (or their old names,
    :data:`asdtrrt_ompl.names.OLD_NAMES`).  μ ± σ are over successful trials;
    below each table, AS-DTRRT's change against each peer, ``(ours − peer) / peer`` in
    percent, beside the paper's Table 3 change against the baseline the peer stands in for.
    """
    results = results.rename(columns=current_name)
    parts = []
    for title, time_col, path_col in TASK_RETIMINGS:
        if time_col not in results or results[time_col].isna().all():
            continue
        parts.append(f"**{title}**\n\n" + _task_table(results, time_col, path_col))
    if parts and "AORRTC" in set(results["planner"]):
        parts.append(AORRTC_NOTE)
    return "\n\n".join(parts)


#: Said under the table wherever AORRTC is in it: the upstream defect and what is done.
AORRTC_NOTE = ("AORRTC (the stand-in for Bi-RRT*): in ompl 2.0.1 it returns a zero-length path "
               "(the goal twice, INVALID_GOAL) when one motion joins a segment's ends, as on "
               "f -> d; the first-solution wrapper it runs in returns that motion, checked by "
               "si.checkMotion, instead (docs/upstream-limitations.md).")


def _task_table(results: pd.DataFrame, time_col: str, path_col: str) -> str:
    stats = {}
    for planner, group in results.groupby("planner", sort=False):
        ok = group[group["success"].astype(bool)]
        stats[planner] = {
            "n": len(group), "k": len(ok),
            "t": (ok[time_col].mean(), ok[time_col].std(ddof=1)),
            "p": (ok[path_col].mean(), ok[path_col].std(ddof=1)),
        }
    header = ["planner", "operation time s (μ ± σ)", "end-effector path mm (μ ± σ)",
              "successful trials"]
    rows = [[name, plus_minus(*s["t"], 2), plus_minus(*s["p"], 1), f"{s['k']}/{s['n']}"]
            for name, s in stats.items()]
    out = markdown_table(header, rows)
    if ASDTRRT in stats:
        mine = stats[ASDTRRT]
        change = []
        for name, s in stats.items():
            if name == ASDTRRT:
                continue
            paper = PAPER_TABLE3_CHANGE.get(name)
            change.append([name, _percent(mine["t"][0], s["t"][0]),
                           _percent(mine["p"][0], s["p"][0]),
                           f"{paper[0]}: {paper[1]:+.2f} % / {paper[2]:+.2f} %" if paper
                           else "—"])
        if change:
            out += ("\n\nAS-DTRRT's change against each peer (negative: AS-DTRRT is lower)\n\n"
                    + markdown_table(["peer", "operation time", "end-effector path",
                                      "paper (baseline: time / path)"], change))
    return out


def _percent(mine: float, peer: float) -> str:
    if not (np.isfinite(mine) and np.isfinite(peer)) or peer == 0:
        return "—"
    return f"{100.0 * (mine - peer) / peer:+.2f} %"


__all__ = ["AORRTC_NOTE", "PAPER_TABLE3_CHANGE", "TASK_RETIMINGS", "failure_table", "task_table"]
