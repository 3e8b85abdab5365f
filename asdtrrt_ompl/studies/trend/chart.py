"""The paper's Fig 9 from any benchmark database: time, path and success across the planners.

The paper plots its algorithms side by side, one trend line per measure.
:func:`trend_chart` draws the same from an OMPL benchmark database (any: the roadway
benchmark's, the 2-D map's, the adaptive-step study's): three panels — solve time, path
length (the end-effector path in mm where the experiment records one, else the planner's
own path length) and successes — with the planners along the x axis.  Time and path are
means ± one standard deviation over the successful runs (as the paper's Table 2 reports
means), the medians drawn as open circles.

Raw-path planners and pipelines are never mixed (see
:func:`asdtrrt_ompl.bench.is_pipeline`): a pipeline's time includes its
post-processing and its path is the post-processed one, so the two groups are drawn as two
separate trend lines, in two colours, on either side of a divider.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from pathlib import Path

import numpy as np
import pandas as pd

from asdtrrt_ompl.bench import is_pipeline, read_runs, successful
from asdtrrt_ompl.outputs.plots import agg_pyplot

#: Colours of the two groups.
GROUP_COLOURS = {"raw": "tab:blue", "pipeline": "tab:orange"}


def _stats(values: pd.Series) -> tuple[float, float, float]:
    v = pd.to_numeric(values, errors="coerce").dropna().to_numpy(float)
    if not len(v):
        return math.nan, math.nan, math.nan
    return float(v.mean()), float(v.std(ddof=1)) if len(v) > 1 else 0.0, float(np.median(v))


def path_column(runs: pd.DataFrame) -> tuple[str, str]:
    """``(column, axis label)``: the ee path in mm where recorded, else the path length."""
    if "ee_path_length_mm" in runs:
        ee = pd.to_numeric(runs["ee_path_length_mm"], errors="coerce")
        if ee.notna().any():
            return "ee_path_length_mm", "end-effector path / mm"
    return "solution_length", "path length (state units)"


def trend_rows(runs: pd.DataFrame, experiment: str, planners: Sequence[str] | None = None,
               raw: Iterable[str] = ()) -> list[dict]:
    """One row per planner of ``experiment``: group, runs, successes, time and path stats.

    ``planners`` chooses and orders them (default: every planner, raw ones first, each
    group in the database's order); ``raw`` names planners to count as raw whatever their name says.

    Raises
    ------
    ValueError
        An unknown experiment or planner (one line, listing what the database holds).
    """
    experiments = sorted(runs["experiment"].dropna().unique())
    if experiment not in experiments:
        raise ValueError(f"experiment {experiment!r} is not in the database (it holds: "
                         + (", ".join(experiments) or "none") + ")")
    sub = runs[runs["experiment"] == experiment]
    if "plannerid" in sub:  # the database's order: the order the campaign listed them
        present = list(dict.fromkeys(sub.sort_values("plannerid", kind="stable")["planner"]
                                     .dropna()))
    else:
        present = sorted(sub["planner"].dropna().unique())
    raw = set(raw)

    def group(name: str) -> str:
        return "raw" if name in raw or not is_pipeline(name) else "pipeline"

    if planners:
        unknown = [p for p in planners if p not in present]
        if unknown:
            raise ValueError(f"planner(s) {', '.join(unknown)} not in experiment {experiment} "
                             f"(it has: {', '.join(present)})")
        order = list(dict.fromkeys(planners))
    else:
        order = present
    order = [p for p in order if group(p) == "raw"] + [p for p in order
                                                        if group(p) == "pipeline"]
    column, _ = path_column(sub)
    ok_all = successful(sub)
    rows = []
    for name in order:
        g = sub[sub["planner"] == name]
        ok = g[ok_all.loc[g.index]]
        t_mean, t_std, t_med = _stats(ok["time"])
        p_mean, p_std, p_med = _stats(ok[column]) if column in ok else (math.nan,) * 3
        rows.append({"planner": name, "group": group(name), "runs": len(g),
                     "successes": len(ok), "time mean": t_mean, "time std": t_std,
                     "time median": t_med, "path mean": p_mean, "path std": p_std,
                     "path median": p_med})
    return rows


def trend_chart(db: str | Path, experiment: str, out_png: str | Path,
                planners: Sequence[str] | None = None, *, raw: Iterable[str] = (),
                title: str | None = None) -> Path:
    """Draw the Fig 9 analogue of ``experiment`` in database ``db`` to ``out_png``.

    See :func:`trend_rows` for ``planners`` and ``raw``.  Returns the written path.
    """
    plt = agg_pyplot()
    runs = read_runs(db)
    rows = trend_rows(runs, experiment, planners, raw)
    if not rows:
        raise ValueError(f"experiment {experiment!r} has no planner to draw")
    _, path_label = path_column(runs[runs["experiment"] == experiment])
    n_raw = sum(r["group"] == "raw" for r in rows)
    gap = 1 if 0 < n_raw < len(rows) else 0
    x = np.array([i + (gap if r["group"] == "pipeline" else 0) for i, r in enumerate(rows)],
                 dtype=float)
    fig, axes = plt.subplots(3, 1, figsize=(max(6.0, 0.9 * (len(rows) + gap) + 2.0), 8.5),
                             sharex=True)
    panels = (("time", "solve time / s"), ("path", path_label), ("success", "successes / %"))
    for ax, (key, label) in zip(axes, panels, strict=True):
        for grp, colour in GROUP_COLOURS.items():
            idx = [i for i, r in enumerate(rows) if r["group"] == grp]
            if not idx:
                continue
            xs = x[idx]
            name = "raw paths" if grp == "raw" else "pipelines (post-processing timed in)"
            if key == "success":
                ys = [100.0 * rows[i]["successes"] / rows[i]["runs"] for i in idx]
                ax.plot(xs, ys, "-s", color=colour, label=name)
                for xi, yi, i in zip(xs, ys, idx, strict=True):
                    ax.annotate(f"{rows[i]['successes']}/{rows[i]['runs']}", (xi, yi),
                                textcoords="offset points", xytext=(0, 6), ha="center",
                                fontsize=7)
                continue
            mean = np.array([rows[i][f"{key} mean"] for i in idx])
            std = np.array([rows[i][f"{key} std"] for i in idx])
            med = np.array([rows[i][f"{key} median"] for i in idx])
            ax.errorbar(xs, mean, yerr=std, fmt="-s", color=colour, capsize=3, label=name)
            ax.plot(xs, med, "o", mfc="none", color=colour, ms=7)
        if gap:
            ax.axvline(n_raw, color="0.4", ls="--", lw=0.8)
        ax.set_ylabel(label, fontsize=9)
        ax.grid(alpha=0.3)
    axes[2].set_ylim(0, 112)
    axes[0].legend(fontsize=8, loc="best")
    axes[-1].set_xticks(x, [r["planner"] for r in rows], rotation=35, ha="right", fontsize=8)
    fig.suptitle(title or (f"{experiment}: time, path and successes across the planners "
                           f"(mean ± std over successful runs; open circle: median)\n{db}"),
                 fontsize=9)
    fig.tight_layout()
    out_png = Path(out_png)
    fig.savefig(out_png, dpi=110)
    plt.close(fig)
    return out_png


def experiments_in(db: str | Path) -> list[str]:
    """The experiment names of a database, sorted."""
    return sorted(read_runs(db)["experiment"].dropna().unique())


__all__ = ["GROUP_COLOURS", "experiments_in", "path_column", "trend_chart", "trend_rows"]
