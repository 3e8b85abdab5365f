"""The roadway family benchmark's report, from its database and the family's index alone.

Experiments are named ``<scene>-<query>`` (``roadway-family-07-transport``).  Per scene and
query every planner gets its median time and median end-effector path over its exact runs;
AS-DTRRT's are divided by each peer's (:func:`ratio_rows`), and over the scenes
:func:`aggregate` gives the geometric mean, the median, the worst scene (named) and the
share of scenes AS-DTRRT wins (ratio < 1).  A scene where either planner has no exact run
has no ratio: it is counted apart (``missing``), and its failures are listed.

The targets, fixed in advance and never tuned (:func:`family_targets`):

1. AS-DTRRT solves every scene-query that any planner solves (a scene-query is solved by a
   planner when at least one of its runs ends with an exact solution);
2. transport: AS-DTRRT's time ≤ 0.6 × RRTConnect's as a geometric mean over the scenes,
   and ≤ 2 × in the worst scene (its corner cutting included, RRTConnect's raw search);
3. transport: AS-DTRRT's end-effector path ≤ 0.8 × RRTConnect+simplify's as a geometric
   mean over the scenes.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from asdtrrt_ompl.bench import ASDTRRT, Verdict, markdown_table, ratio, successful
from asdtrrt_ompl.studies.family.losses import loss_markdown, loss_table
from asdtrrt_ompl.studies.tables import column_median, number_text

PATH = "ee_path_length_mm"
QUERIES = ("transport", "approach")
#: OMPL's PlannerStatus values as names (7: our CRASH record).
STATUS_NAMES = {0: "UNKNOWN", 1: "INVALID_START", 2: "INVALID_GOAL",
                3: "UNRECOGNIZED_GOAL_TYPE", 4: "TIMEOUT", 5: "APPROXIMATE_SOLUTION",
                6: "EXACT_SOLUTION", 7: "CRASH", 8: "ABORT"}
#: Target limits (module docstring).
TIME_PEER, TIME_GEOMEAN, TIME_WORST = "RRTConnect", 0.6, 2.0
PATH_PEER, PATH_GEOMEAN = "RRTConnect+simplify", 0.8


def split_experiment(name: str) -> tuple[str, str]:
    """``(scene, query)`` of an experiment name ``<scene>-<query>``."""
    scene, _, query = str(name).rpartition("-")
    return scene, query


def medians(runs: pd.DataFrame) -> pd.DataFrame:
    """One row per scene, query and planner: runs, exact runs, median time and path."""
    frame = runs.copy()
    frame["scene"], frame["query"] = zip(*frame["experiment"].map(split_experiment),
                                         strict=True)
    frame["ok"] = successful(frame)
    rows = []
    for (scene, query, planner), g in frame.groupby(["scene", "query", "planner"], sort=True):
        ok = g[g["ok"]]
        rows.append({"scene": scene, "query": query, "planner": planner, "runs": len(g),
                     "exact": int(len(ok)),
                     "time": column_median(ok, "time"), "path": column_median(ok, PATH)})
    return pd.DataFrame(rows)



def ratio_rows(med: pd.DataFrame, gaps: dict[str, float]) -> pd.DataFrame:
    """AS-DTRRT's median time and path over each peer's, per scene and query, with the
    scene's corridor opening ``gaps[scene]`` [mm] (NaN where either has no exact run)."""
    rows = []
    for (scene, query), g in med.groupby(["scene", "query"], sort=True):
        by = g.set_index("planner")
        if ASDTRRT not in by.index:
            continue
        mine = by.loc[ASDTRRT]
        for peer in by.index:
            if peer == ASDTRRT:
                continue
            other = by.loc[peer]
            rows.append({"scene": scene, "query": query, "peer": peer,
                         "gap_mm": gaps.get(scene, math.nan),
                         "time_ratio": ratio(mine["time"], other["time"]),
                         "path_ratio": ratio(mine["path"], other["path"])})
    return pd.DataFrame(rows, columns=["scene", "query", "peer", "gap_mm", "time_ratio",
                                       "path_ratio"])


def aggregate(ratios: pd.DataFrame) -> pd.DataFrame:
    """Per query, peer and metric over the scenes: scenes with a ratio, scenes without,
    geometric mean, median, worst ratio and its scene, share of scenes won (ratio < 1)."""
    rows = []
    for (query, peer), g in ratios.groupby(["query", "peer"], sort=False):
        for metric in ("time", "path"):
            values = g[f"{metric}_ratio"]
            have = g[values.notna()]
            v = have[f"{metric}_ratio"].to_numpy(float)
            worst = int(np.argmax(v)) if len(v) else None
            rows.append({
                "query": query, "peer": peer, "metric": metric, "scenes": len(v),
                "missing": int(values.isna().sum()),
                "geomean": float(np.exp(np.mean(np.log(v)))) if len(v) else math.nan,
                "median": float(np.median(v)) if len(v) else math.nan,
                "worst": float(v[worst]) if worst is not None else math.nan,
                "worst_scene": str(have["scene"].iloc[worst]) if worst is not None else "",
                "won_share": float(np.mean(v < 1.0)) if len(v) else math.nan})
    # Without peers (a campaign of AS-DTRRT alone) there is nothing to aggregate: the
    # columns still exist, so the report says so rather than failing.
    return pd.DataFrame(rows, columns=["query", "peer", "metric", "scenes", "missing",
                                       "geomean", "median", "worst", "worst_scene",
                                       "won_share"])


def success_rows(med: pd.DataFrame) -> pd.DataFrame:
    """Per planner over every scene-query: exact runs of all runs, scene-queries solved
    (at least one exact run) and solved in every run, per query and in all."""
    rows = []
    for planner, g in med.groupby("planner", sort=False):
        row = {"planner": planner, "exact runs": f"{int(g['exact'].sum())}/{int(g['runs'].sum())}"}
        for query in QUERIES:
            q = g[g["query"] == query]
            row[f"{query} solved"] = f"{int((q['exact'] > 0).sum())}/{len(q)}"
        row["every run"] = f"{int((g['exact'] == g['runs']).sum())}/{len(g)}"
        rows.append(row)
    order = {ASDTRRT: 0}
    return pd.DataFrame(rows).sort_values("planner", key=lambda s: s.map(
        lambda p: (order.get(p, 1), p))).reset_index(drop=True)


def failure_lines(runs: pd.DataFrame) -> list[str]:
    """Every run without an exact solution: scene, query, planner, run, status, time."""
    frame = runs[~successful(runs)].sort_values(["experiment", "planner", "run"])
    lines = []
    for _, r in frame.iterrows():
        scene, query = split_experiment(r["experiment"])
        status = pd.to_numeric(r.get("status"), errors="coerce")
        name = STATUS_NAMES.get(int(status), str(status)) if status == status else "?"
        lines.append(f"{scene} {query}: {r['planner']} run {int(r['run'])}: {name} "
                     f"({float(r['time']):.2f} s)")
    return lines


def family_targets(med: pd.DataFrame, agg: pd.DataFrame) -> list[Verdict]:
    """The verdict of each target of the module docstring."""
    lines = []
    solved = med[med["exact"] > 0]
    any_solved = solved.groupby(["scene", "query"]).size().index
    mine = set(map(tuple, solved[solved["planner"] == ASDTRRT][["scene", "query"]].to_numpy()))
    every = f"{ASDTRRT} solves every scene-query any planner solves"
    if ASDTRRT not in set(med["planner"]):
        lines.append(Verdict(every, "not run", None))
    else:
        lost = [f"{s} {q}" for s, q in any_solved if (s, q) not in mine]
        lines.append(Verdict(every, f"{len(any_solved) - len(lost)}/{len(any_solved)}"
                             + (f" (not: {', '.join(lost)})" if lost else ""), not lost))

    def row(peer: str, metric: str):
        sel = agg[(agg["query"] == "transport") & (agg["peer"] == peer)
                  & (agg["metric"] == metric)]
        return None if sel.empty or not sel["scenes"].iloc[0] else sel.iloc[0]

    for peer, metric, what, limit, worst_limit in (
            (TIME_PEER, "time", "median time", TIME_GEOMEAN, TIME_WORST),
            (PATH_PEER, "path", "median ee path", PATH_GEOMEAN, None)):
        r = row(peer, metric)
        text = f"transport: {ASDTRRT} {what} <= {limit:g} x {peer} (geometric mean over scenes)"
        if r is None:
            lines.append(Verdict(text, "no scene with both solved", None))
            continue
        lines.append(Verdict(text, f"{r['geomean']:.3f} over {r['scenes']} scenes",
                             r["geomean"] <= limit))
        if worst_limit is not None:
            lines.append(Verdict(f"transport: {ASDTRRT} {what} <= {worst_limit:g} x {peer} in "
                                 "the worst scene", f"{r['worst']:.3f} ({r['worst_scene']})",
                                 r["worst"] <= worst_limit))
    return lines


def report_markdown(runs: pd.DataFrame, index: dict, note: str) -> tuple[str, pd.DataFrame,
                                                                          pd.DataFrame]:
    """The family section of ``summary.md``, the per-scene ratios and their aggregate."""
    gaps = {s["name"]: float(s["gap_mm"]) for s in index.get("scenes", [])}
    med = medians(runs)
    ratios = ratio_rows(med, gaps)
    agg = aggregate(ratios)
    scenes = index.get("scenes", [])
    md = ["## The roadway family", "",
          f"{len(set(med['scene']))} scenes of `{index.get('file', '?')}` (seed "
          f"{index.get('seed', '?')}; {index.get('redraws', 0)} refused draws redrawn), "
          "each with its transport and approach query. " + note, "",
          "### Targets (fixed in advance, never tuned)", "", "```",
          *(v.line for v in family_targets(med, agg)), "```", "",
          "### Success over all scene-queries", "",
          "A scene-query is solved when at least one run ends with an exact solution.", "",
          _table(success_rows(med)), ""]
    for query in QUERIES:
        sel = agg[agg["query"] == query]
        if sel.empty:
            continue
        md += [f"### {query}: {ASDTRRT}'s median over each peer's, per scene", "",
               "Ratios < 1 favour AS-DTRRT. Over the scenes with an exact run of both; "
               "'no ratio': scenes where one of them has none.", ""]
        rows = []
        for _, r in sel.iterrows():
            rows.append([r["peer"], r["metric"], str(r["scenes"]), str(r["missing"]),
                         number_text(r["geomean"]), number_text(r["median"]),
                         f"{number_text(r['worst'])} ({r['worst_scene']})"
                         if r["worst_scene"] else "—",
                         f"{100 * r['won_share']:.0f} %" if r["won_share"] == r["won_share"]
                         else "—"])
        md += [markdown_table(["peer", "metric", "scenes", "no ratio", "geometric mean",
                               "median", "worst (scene)", "scenes won"], rows), ""]
    md += [loss_markdown(loss_table(runs, gaps))]
    md += ["### Scenes", "", "Corridor opening: the vertical gap between the vehicle and the "
           "bracket wall the carried pipe must pass (lowest hanging bottom minus highest "
           "standing top).", ""]
    rows = []
    for s in scenes:
        p = s["params"]
        t = ratios[(ratios["scene"] == s["name"]) & (ratios["query"] == "transport")
                   & (ratios["peer"] == TIME_PEER)]
        rows.append([s["name"], f"{p['roadway_width']} x {p['roadway_height']} x "
                     f"{p['roadway_length']}", p["bracket_side"], str(p["bracket_height"]),
                     str(p["pipe_length"]), f"{s['gap_mm']:.0f}", str(s["redraws"]),
                     number_text(t["time_ratio"].iloc[0]) if len(t) else "—"])
    md += [markdown_table(["scene", "W x H x L mm", "bracket", "bracket z mm", "pipe mm",
                           "opening mm", "redraws", f"transport time / {TIME_PEER}"], rows), ""]
    fails = failure_lines(runs)
    md += ["### Failures by scene and status", ""]
    md += [f"- {line}" for line in fails] if fails else ["None: every run found an exact "
                                                         "solution."]
    return "\n".join(md) + "\n", ratios, agg



def _table(frame: pd.DataFrame) -> str:
    return markdown_table(list(frame.columns),
                          [[str(v) for v in row] for row in frame.itertuples(index=False)])


__all__ = ["PATH_GEOMEAN", "PATH_PEER", "STATUS_NAMES", "TIME_GEOMEAN", "TIME_PEER",
           "TIME_WORST", "aggregate", "family_targets", "failure_lines", "medians",
           "ratio_rows", "report_markdown", "split_experiment", "success_rows"]
