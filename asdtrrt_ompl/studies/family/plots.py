"""Plots of the roadway family benchmark, from its per-scene ratios
(:func:`asdtrrt_ompl.studies.family.report.ratio_rows`).

* ``family_ratios.png``: per query (columns) and metric (rows), the distribution over the
  scenes of AS-DTRRT's median over each peer's (box and the scenes as points, log scale);
* ``family_tightness.png``: the transport's ratios against the scene's corridor opening
  (the vertical gap the carried pipe must pass), for the targets' peers.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np
import pandas as pd

from asdtrrt_ompl.outputs.plots import agg_pyplot, save_claimed
from asdtrrt_ompl.studies.family.report import PATH_PEER, QUERIES, TIME_PEER

METRICS = (("time_ratio", "median time: AS-DTRRT / peer"),
           ("path_ratio", "median ee path: AS-DTRRT / peer"))


def ratio_plot(ratios: pd.DataFrame, path: Path, claim: Callable[[Path], Path]) -> Path:
    """``family_ratios.png`` (module docstring)."""
    plt = agg_pyplot()
    peers = sorted(set(ratios["peer"]))
    fig, axes = plt.subplots(len(METRICS), len(QUERIES), figsize=(6.5 * len(QUERIES), 8),
                             squeeze=False)
    rng = np.random.default_rng(0)  # jitter of the points only
    for j, query in enumerate(QUERIES):
        for i, (column, label) in enumerate(METRICS):
            ax = axes[i][j]
            sel = ratios[ratios["query"] == query]
            data = [sel[sel["peer"] == p][column].dropna().to_numpy(float) for p in peers]
            shown = [(p, d) for p, d in zip(peers, data, strict=True) if len(d)]
            if shown:
                ax.boxplot([d for _, d in shown], showfliers=False)
                for k, (_, d) in enumerate(shown, start=1):
                    ax.scatter(k + rng.uniform(-0.15, 0.15, len(d)), d, s=10, alpha=0.6)
                ax.set_xticks(range(1, len(shown) + 1), [p for p, _ in shown], rotation=40,
                              ha="right", fontsize=8)
                ax.set_yscale("log")
            ax.axhline(1.0, color="grey", lw=0.8, ls="--")
            ax.set_title(f"{query}: {label}", fontsize=9)
    return save_claimed(fig, path, claim)


def tightness_plot(ratios: pd.DataFrame, path: Path, claim: Callable[[Path], Path]) -> Path:
    """``family_tightness.png`` (module docstring)."""
    plt = agg_pyplot()
    panels = ((TIME_PEER, "time_ratio"), (PATH_PEER, "time_ratio"), (PATH_PEER, "path_ratio"))
    fig, axes = plt.subplots(1, len(panels), figsize=(5 * len(panels), 4), squeeze=False)
    sel = ratios[ratios["query"] == "transport"]
    for ax, (peer, column) in zip(axes[0], panels, strict=True):
        s = sel[sel["peer"] == peer].dropna(subset=[column, "gap_mm"])
        ax.scatter(s["gap_mm"], s[column], s=18)
        for _, r in s.iterrows():
            ax.annotate(r["scene"].rsplit("-", 1)[-1], (r["gap_mm"], r[column]), fontsize=6,
                        xytext=(2, 2), textcoords="offset points")
        ax.axhline(1.0, color="grey", lw=0.8, ls="--")
        if len(s):
            ax.set_yscale("log")
        what = "time" if column == "time_ratio" else "ee path"
        ax.set_title(f"transport {what}: AS-DTRRT / {peer}", fontsize=9)
        ax.set_xlabel("corridor opening [mm] (smaller: tighter)")
    return save_claimed(fig, path, claim)




__all__ = ["ratio_plot", "tightness_plot"]
