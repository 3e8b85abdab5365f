"""Pictures of the adaptive-step study: ``steps.png`` (does the step vary?) and
``fig7_trees.png`` (the paper's Fig 7: trees with and without the adaptive step).

* :func:`draw_steps` — per step setting, the share of accepted steps in each bin of
  step / S0 (counters ``step hist 0..``, summed over every run; if two bins meet at
  exactly S0 drawn as one), the fixed step's as an outline in every panel;
* :func:`fig7_captures`, :func:`draw_fig7` — one run of each chosen variant repeated
  in-process (:func:`~asdtrrt_ompl.bench.replay_run`; the study's seeds are paired,
  so every variant's run ``r`` starts from one seed), drawn on the 2-D map: both trees
  with every edge coloured by its length / S0, the raw path (dashed) and the corner-cut
  path.  The database cannot hold a tree, hence the repetition; a repeated path that
  differs from the recorded one (a run cut by the time limit) is said in the title.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from asdtrrt_ompl.bench import RunProtocol, replay_run
from asdtrrt_ompl.outputs.map_plot import draw_map
from asdtrrt_ompl.outputs.plots import agg_pyplot
from asdtrrt_ompl.planners.asdtrrt import STEP_HIST_EDGES
from asdtrrt_ompl.planners.configs import PlannerConfig
from asdtrrt_ompl.studies.adaptive_step.variants import N_BINS, REFERENCE, bin_labels


def draw_steps(out_png: Path, rows: list[dict], title: str) -> Path:
    """``steps.png`` from the table rows (one panel per step setting; raw variants' counts,
    or the corner-cut ones' where a setting has no raw variant)."""
    plt = agg_pyplot()
    panels: dict[str, dict] = {}
    for r in rows:  # raw rows come first: they win
        panels.setdefault(r["step"], r)
    if not panels:
        raise ValueError("no variant has runs: nothing to draw")
    ref = panels.get(REFERENCE)
    # Bins 3 and 4 meet at exactly S0, where every unenlarged step lands: rounding sends a
    # step of S0 to either side (a fixed step of S0 falls half below), so they are one bar.
    k = STEP_HIST_EDGES.index(1.0) if 1.0 in STEP_HIST_EDGES else None
    merged = [(i,) for i in range(N_BINS) if k is None or i not in (k - 1, k)]
    if k is not None:
        merged.insert(k - 1, (k - 1, k))
    labels = bin_labels()
    labels = [labels[g[0]] if len(g) == 1 else
              f"{labels[g[0]].split(',')[0]}, {labels[g[-1]].split(', ')[1]}" for g in merged]
    centres = np.arange(len(merged))
    fig, axes = plt.subplots(1, len(panels), figsize=(3.3 * len(panels), 3.4), sharey=True,
                             squeeze=False)

    def shares(row):
        counts = np.array([sum(row[f"step hist {i}"] for i in g) for g in merged], dtype=float)
        return counts / counts.sum() if counts.sum() else counts

    for ax, row in zip(axes[0], panels.values(), strict=True):
        ax.bar(centres, shares(row), width=0.85, color="tab:blue" if row["adaptive"]
               else "0.55")
        if ref is not None and row is not ref:
            ax.step(np.append(centres - 0.5, len(merged) - 0.5), np.append(shares(ref), 0.0),
                    where="post", color="k", lw=1, label=f"{ref['variant']}")
            ax.legend(fontsize=7, loc="upper left")
        ax.set_xticks(centres, labels, rotation=60, fontsize=7)
        long = row["share of steps > 1.25 S0"]
        ax.set_title(f"{row['variant']}\nmean {row['mean step / S0']:.3f} S0, "
                     f"{100 * long:.1f} % > 1.25 S0", fontsize=8)
        ax.set_xlabel("step / S0", fontsize=8)
    axes[0][0].set_ylabel("share of accepted steps", fontsize=8)
    fig.suptitle(title, fontsize=8)
    fig.tight_layout()
    fig.savefig(out_png, dpi=110)
    plt.close(fig)
    return out_png


@dataclass(frozen=True)
class Capture:
    """One repeated run: trees (edge arrays), S0, the paths, and what the database says."""

    name: str
    run: int
    seed: int
    trees: tuple[np.ndarray, ...]
    s0: float
    raw: np.ndarray | None
    path: np.ndarray | None
    counters: dict
    recorded: dict


def _length(p: np.ndarray | None) -> float:
    if p is None or len(p) < 2:
        return math.nan
    return float(np.sum(np.linalg.norm(np.diff(p, axis=0), axis=1)))


def fig7_captures(experiment, configs: list[PlannerConfig], protocol: RunProtocol, run: int,
                  runs: pd.DataFrame | None = None) -> list[Capture]:
    """Repeat run ``run`` of every config (AS-DTRRT variants) under the campaign's
    ``protocol`` and keep its trees."""
    out = []
    for config in configs:
        planner, _, _ = replay_run(experiment, config, protocol, run)
        record = planner.last_solve
        trees = tuple(t.edges() for t in (record.start_tree, record.goal_tree)
                      if t is not None)
        recorded: dict = {}
        if runs is not None:
            rec = runs[(runs["planner"] == config.display_name)
                       & (pd.to_numeric(runs["run"], errors="coerce") == run)]
            if not rec.empty:
                recorded = {k: float(pd.to_numeric(rec[k], errors="coerce").iloc[0])
                            for k in ("time", "nodes", "solution_length") if k in rec}
        counters = dict(planner.counters)
        out.append(Capture(config.display_name, run, int(planner.seed), trees,
                           float(counters.get("S0", math.nan)), record.raw_path, record.path,
                           counters, recorded))
    return out


def draw_fig7(out_png: Path, problem, captures: list[Capture], title: str,
              labels: dict[str, str] | None = None) -> Path:
    """``fig7_trees.png``: one panel per capture on the 2-D map (module docstring);
    ``labels`` adds a line per variant name to its panel's title."""
    plt = agg_pyplot()
    from matplotlib.collections import LineCollection

    cmap = plt.get_cmap("viridis")
    norm = plt.Normalize(0.0, STEP_HIST_EDGES[-1])
    fig, axes = plt.subplots(1, len(captures), figsize=(5.2 * len(captures), 5.6),
                             squeeze=False)
    for ax, cap in zip(axes[0], captures, strict=True):
        draw_map(ax, problem, colour="0.35")
        for k, edges in enumerate(cap.trees):
            if not len(edges):
                continue
            lengths = np.linalg.norm(edges[:, 1] - edges[:, 0], axis=1) / cap.s0
            ax.add_collection(LineCollection(edges[:, :, :2], colors=cmap(norm(lengths)),
                                             linewidths=2.2))
            ax.plot(edges[:, 1, 0], edges[:, 1, 1], "o" if k == 0 else "^", ms=2.5,
                    color=("tab:blue", "tab:green")[k % 2], ls="none",
                    label=("start tree nodes", "goal tree nodes")[k % 2])
        if cap.raw is not None:
            ax.plot(cap.raw[:, 0], cap.raw[:, 1], "--", color="tab:red", lw=1.2,
                    label=f"raw path {_length(cap.raw):.1f} mm")
        if cap.path is not None and (cap.raw is None or not np.array_equal(cap.path, cap.raw)):
            ax.plot(cap.path[:, 0], cap.path[:, 1], "-", color="tab:red", lw=2.2,
                    label=f"cut path {_length(cap.path):.1f} mm")
        c = cap.counters
        text = (f"{cap.name}: run {cap.run}, seed {cap.seed}\n"
                + (f"{labels[cap.name]}\n" if labels and cap.name in labels else "")
                + f"{c.get('nodes', math.nan):.0f} nodes, mean step "
                f"{c.get('step mean', math.nan) / cap.s0:.2f} S0")
        if "time" in cap.recorded:
            text += f", recorded time {cap.recorded['time']:.4f} s"
        recorded_len = cap.recorded.get("solution_length")
        if recorded_len is not None and not math.isclose(recorded_len, _length(cap.path),
                                                         rel_tol=1e-5):
            text += f"\n(repeat differs from the recorded run: {recorded_len:.2f} mm)"
        ax.set_title(text, fontsize=8)
        ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=2)
    sm = plt.cm.ScalarMappable(norm=norm, cmap=cmap)
    fig.colorbar(sm, ax=axes[0].tolist(), shrink=0.8, label="tree edge length / S0")
    fig.suptitle(title, fontsize=8)
    fig.savefig(out_png, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return out_png


__all__ = ["Capture", "draw_fig7", "draw_steps", "fig7_captures"]
