"""Where AS-DTRRT loses on a family's transport: its time split and its trees beside
RRTConnect's, per scene, from the family database alone.

For every scene where AS-DTRRT's median transport time is above RRTConnect's: the medians
(over exact runs) of AS-DTRRT's time, of ``ASDTRRT-raw``'s (the same search without corner
cutting, its own seeds: the search's share of the time), its iterations, the sizes of its
start and goal trees, the states of its raw path and the motions it checked while searching
and while cutting; RRTConnect's time and the states of its graph; and the scene's corridor
opening.  An iteration count of one with a goal tree as long as the raw path is a query the
trees connect in one greedy connect, step after step, which RRTConnect does as well but at a
lower cost per step (C++ against Python).
"""

from __future__ import annotations

import math

import pandas as pd

from asdtrrt_ompl.bench import ASDTRRT, markdown_table, successful
from asdtrrt_ompl.studies.tables import column_median, number_text

PEER, RAW = "RRTConnect", f"{ASDTRRT}-raw"
#: AS-DTRRT's counters in the table: (column in the database, heading).
COUNTERS = (("iterations", "iterations"), ("start_tree_size", "start tree"),
            ("goal_tree_size", "goal tree"), ("path_states_raw", "raw path states"),
            ("search_motion_checks", "search checks"),
            ("cut_motion_checks", "cut checks"))


def loss_table(runs: pd.DataFrame, gaps: dict[str, float]) -> pd.DataFrame:
    """One row per scene whose transport AS-DTRRT solves slower than RRTConnect (medians
    over exact runs; module docstring), slowest ratio first."""
    frame = runs[runs["experiment"].astype(str).str.endswith("-transport")].copy()
    frame = frame[successful(frame)]
    frame["scene"] = frame["experiment"].astype(str).str.removesuffix("-transport")
    rows = []
    for scene, g in frame.groupby("scene", sort=True):
        mine, peer = g[g["planner"] == ASDTRRT], g[g["planner"] == PEER]
        if not len(mine) or not len(peer):
            continue
        t_mine, t_peer = float(mine["time"].median()), float(peer["time"].median())
        if t_mine <= t_peer:
            continue
        raw = g[g["planner"] == RAW]
        row = {"scene": scene, "opening_mm": gaps.get(scene, math.nan),
               "ratio": t_mine / t_peer, "time_s": t_mine,
               "search_time_s": float(raw["time"].median()) if len(raw) else math.nan,
               "peer_time_s": t_peer,
               "peer_graph_states": column_median(peer, "graph_states")}
        for column, _ in COUNTERS:
            row[column] = column_median(mine, column)
        rows.append(row)
    return (pd.DataFrame(rows).sort_values("ratio", ascending=False, kind="stable")
            if rows else pd.DataFrame(rows))



def loss_markdown(table: pd.DataFrame) -> str:
    """The table as a section of ``summary.md``."""
    head = (f"### transport: where {ASDTRRT} is slower than {PEER}\n\n"
            f"Medians over exact runs; search alone: `{RAW}` (no corner cutting, its own "
            "seeds); checks: motions AS-DTRRT certified while searching and while cutting "
            "corners.\n\n")
    if not len(table):
        return head + f"None: {ASDTRRT} is at least as fast as {PEER} in every scene.\n"
    rows = [[r["scene"], _int(r["opening_mm"]), f"{r['ratio']:.2f}", f"{r['time_s']:.3f}",
             number_text(r["search_time_s"]), *(_int(r[c]) for c, _ in COUNTERS),
             f"{r['peer_time_s']:.3f}", _int(r["peer_graph_states"])]
            for _, r in table.iterrows()]
    return head + markdown_table(
        ["scene", "opening mm", f"time / {PEER}", f"{ASDTRRT} s", "search alone s",
         *(h for _, h in COUNTERS), f"{PEER} s", f"{PEER} graph states"], rows) + "\n"



def _int(v: float) -> str:
    return "—" if v != v else f"{v:.0f}"


__all__ = ["COUNTERS", "loss_markdown", "loss_table"]
