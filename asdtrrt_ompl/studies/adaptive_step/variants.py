"""Does AS-DTRRT's adaptive step (paper eqs (10)-(12)) act? The variants, their table and findings.

The paper's Fig 7 claims the adaptive step cuts nodes (85 -> 14) and time (0.6 -> 0.2 s).
This study runs AS-DTRRT (APF guidance and the shrink-retry of §3.1.2 on) with five step
settings — the fixed step S0, and eq (12) as printed and in the form the paper's prose
describes, each with the query-scaled ``alpha`` (the planner's default) and with the paper's
literal ``alpha`` (0.8 per mm, converted to the planning space's units) — each once with the
raw path (``cut_corners: false``) and once with AS-DTRRT's corner cutting (name ``+cut``), as
one campaign of the benchmark machinery (:func:`asdtrrt_ompl.bench.run_campaign`).

Paired seeds.  The runner derives each run's seed from the planner's display name, so
variants would draw different random streams.  Every variant's setup belongs to the seed
group ``ASDTRRT`` (:attr:`~asdtrrt_ompl.planners.configs.PlannerConfig.seed_group`), so the
runner derives its seeds from that name: run ``r`` of every variant starts from one seed
(the one the main benchmark's ASDTRRT uses for run ``r`` under the same campaign seed), and
the comparison is paired.  The database's ``seed`` column is that seed.  A raw and a ``+cut``
variant of one step setting grow the same trees unless lazy certification repairs one of
them (``lazy repairs``): the raw path is fully checked edge by edge, the cut path only on
its own edges, so a raw edge that fails its full check prunes the raw variant's tree and
its search goes on (on the arm, where the swept certificate is the full check), while the
cut variant never checks that edge.

Variant names are chosen so that :func:`asdtrrt_ompl.bench.is_pipeline` classifies
them right (``+cut``: search and corner cutting timed together; no ``+``: the raw search).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from asdtrrt_ompl.bench import successful
from asdtrrt_ompl.planners.asdtrrt import STEP_HIST_EDGES
from asdtrrt_ompl.planners.configs import PlannerConfig

#: The seed group of every variant: the display name whose derived seeds they all use.
COMMON_SEED_NAME = "ASDTRRT"
#: Suffix of the variants with AS-DTRRT's corner cutting (a pipeline in the summary's sense).
CUT_SUFFIX = "+cut"
#: Number of step-histogram bins (counters ``step hist 0`` ...).
N_BINS = len(STEP_HIST_EDGES) - 1
#: The paper's Fig 7 (its own 50 x 50 mm map, MATLAB): fixed -> adaptive step.
PAPER_FIG7 = {"nodes": (85, 14), "time s": (0.6, 0.2), "path mm": (96, 92)}


@dataclass(frozen=True)
class StepSetting:
    """One way of choosing the step: ``adaptive`` off (fixed S0) or eq (12) in a form."""

    label: str
    adaptive: bool
    rho_form: str = "printed"
    alpha: str = "query"  # "query" (alpha = 0: ln(10)/D) or "paper" (the literal 0.8/mm)

    def brief(self, paper_alpha: float) -> str:
        """A few words for a picture's title."""
        if not self.adaptive:
            return "fixed step S0"
        alpha = "query alpha" if self.alpha == "query" else f"paper alpha {paper_alpha:.4g}"
        return f"{'eq (12) as printed' if self.rho_form == 'printed' else 'prose rho'}, {alpha}"

    def describe(self, paper_alpha: float) -> str:
        if not self.adaptive:
            return "fixed step S0 (eqs (10)-(12) off)"
        alpha = ("query-scaled alpha = ln(10)/D" if self.alpha == "query"
                 else f"paper's alpha = {paper_alpha:.6g} per state unit")
        form = ("eq (12) as printed, rho = 1 - exp(-alpha d)" if self.rho_form == "printed"
                else "prose form, rho = exp(-alpha d)")
        return f"{form}, {alpha}"


#: The study's step settings; the first is the reference every other is compared with.
STEP_SETTINGS = (
    StepSetting("AS-fixed", adaptive=False),
    StepSetting("AS-printed-query", adaptive=True, rho_form="printed", alpha="query"),
    StepSetting("AS-printed-paper", adaptive=True, rho_form="printed", alpha="paper"),
    StepSetting("AS-prose-query", adaptive=True, rho_form="prose", alpha="query"),
    StepSetting("AS-prose-paper", adaptive=True, rho_form="prose", alpha="paper"),
)
REFERENCE = STEP_SETTINGS[0].label


@dataclass(frozen=True)
class Variant:
    """A step setting with (``cut``) or without AS-DTRRT's corner cutting."""

    setting: StepSetting
    cut: bool

    @property
    def name(self) -> str:
        return self.setting.label + (CUT_SUFFIX if self.cut else "")

    @property
    def reference(self) -> str:
        """The fixed-step variant this one is compared with (same corner cutting)."""
        return REFERENCE + (CUT_SUFFIX if self.cut else "")


def study_variants(settings=STEP_SETTINGS) -> list[Variant]:
    """Raw variants first, then the corner-cut ones, each in ``settings`` order."""
    return [Variant(s, cut) for cut in (False, True) for s in settings]


def variant_params(variant: Variant, paper_alpha: float) -> dict:
    """AS-DTRRT keywords of a variant (APF and shrink-retry always on)."""
    s = variant.setting
    params = {"apf": True, "shrink_retry": True, "adaptive_step": s.adaptive,
              "cut_corners": variant.cut}
    if s.adaptive:
        params["rho_form"] = s.rho_form
        params["alpha"] = 0.0 if s.alpha == "query" else float(paper_alpha)
    return params


def study_configs(variants: list[Variant], paper_alpha: float) -> tuple[PlannerConfig, ...]:
    """One :class:`PlannerConfig` per variant, all in the seed group
    :data:`COMMON_SEED_NAME` (paired seeds)."""
    return tuple(
        PlannerConfig(display_name=v.name, planner="ASDTRRT",
                      source="asdtrrt_ompl.studies.adaptive_step.variants",
                      params=tuple(sorted(variant_params(v, paper_alpha).items())),
                      seed_group=COMMON_SEED_NAME)
        for v in variants)


def paper_alpha_for(problem_path: str | Path, kind: str) -> float:
    """The paper's alpha (0.8 per mm) in the planning space's units of the problem.

    The 2-D map's states are in mm; on the arm it converts through the lever arm
    (:func:`asdtrrt_ompl.task.planned.paper_alpha`), which needs the world (Pinocchio).
    """
    from asdtrrt_ompl.task.planned import PAPER_ALPHA_PER_MM

    if kind == "plane2d":
        return PAPER_ALPHA_PER_MM
    from asdtrrt_ompl.collision.world import build_world
    from asdtrrt_ompl.problem.roadway import load_problem
    from asdtrrt_ompl.task.planned import paper_alpha

    return paper_alpha(build_world(load_problem(problem_path)))


# -- the table ----------------------------------------------------------------------------
def _num(df: pd.DataFrame, column: str) -> pd.Series:
    if column not in df:
        return pd.Series(np.nan, index=df.index, dtype=float)
    return pd.to_numeric(df[column], errors="coerce")


def _median(s: pd.Series) -> float:
    s = s.dropna()
    return float(s.median()) if len(s) else math.nan


def _mean(s: pd.Series) -> float:
    s = s.dropna()
    return float(s.mean()) if len(s) else math.nan


def step_histogram(group: pd.DataFrame) -> np.ndarray:
    """Accepted steps per bin of :data:`STEP_HIST_EDGES` (x S0), summed over ``group``."""
    return np.array([np.nansum(_num(group, f"step_hist_{i}").to_numpy(float))
                     for i in range(N_BINS)])


def variant_rows(runs: pd.DataFrame, variants: list[Variant], experiment: str) -> list[dict]:
    """One row per variant with runs in ``experiment``.

    Time, nodes and path statistics are over the successful runs; the step statistics
    (mean step / S0, the histogram) over every run, since each run's steps were taken.
    """
    runs = runs[runs["experiment"] == experiment]
    ok_all = successful(runs)
    rows = []
    for v in variants:
        group = runs[runs["planner"] == v.name]
        if group.empty:
            continue
        ok = group[ok_all.loc[group.index]]
        hist = step_histogram(group)
        total = hist.sum()
        ratio = _num(group, "step_mean") / _num(group, "S0")
        row = {
            "variant": v.name, "step": v.setting.label, "corner cutting": v.cut,
            "adaptive": v.setting.adaptive,
            "rho form": v.setting.rho_form if v.setting.adaptive else "-",
            "alpha": v.setting.alpha if v.setting.adaptive else "-",
            "alpha value": _mean(_num(group, "alpha")) if v.setting.adaptive else math.nan,
            "runs": len(group), "successes": len(ok),
            "median nodes": _median(_num(ok, "nodes")), "mean nodes": _mean(_num(ok, "nodes")),
            "median time s": _median(_num(ok, "time")),
            "median path": _median(_num(ok, "solution_length")),
            "median ee path mm": _median(_num(ok, "ee_path_length_mm")),
            "median environment queries": _median(_num(ok, "environment_queries")),
            "mean lazy repairs": _mean(_num(ok, "lazy_repairs")),
            "mean pruned nodes": _mean(_num(ok, "pruned_nodes")),
            "mean step / S0": _mean(ratio),
            "max step / S0": float((_num(group, "step_max") / _num(group, "S0")).max()),
            "share of steps > 1.25 S0": float(hist[5:].sum() / total) if total else math.nan,
        }
        row.update({f"step hist {i}": int(c) for i, c in enumerate(hist)})
        rows.append(row)
    if _ee_repeats_path(rows):       # table.csv and table.md without the repeated column
        for row in rows:
            row.pop("median ee path mm")
    return rows


def _fmt(x, digits: int) -> str:
    if isinstance(x, float) and not math.isfinite(x):
        return "—"
    return f"{x:.{digits}f}"


def bin_labels() -> list[str]:
    e = STEP_HIST_EDGES
    return [f"[{e[i]:g}, {min(e[i + 1], 2.0):g}{']' if i == N_BINS - 1 else ')'}"
            for i in range(N_BINS)]


def _ee_repeats_path(rows: list[dict]) -> bool:
    """True when the ee path column says nothing new: missing, or the path length itself
    (on the 2-D map the state is the point, in mm, so its path is the "end-effector" path)."""
    for r in rows:
        ee, path = r.get("median ee path mm", math.nan), r["median path"]
        # OMPL's log keeps 6 significant digits of the solution length.
        if math.isfinite(ee) and not (math.isfinite(path) and math.isclose(ee, path,
                                                                            rel_tol=1e-5)):
            return False
    return True


def table_lines(rows: list[dict]) -> list[str]:
    """``table.md`` below its command and note (:func:`~asdtrrt_ompl.studies.tables.write_tables`):
    the variants' table, their step histograms, the paper's Fig 7 numbers.  The column
    ``median ee path mm`` is left out where it repeats ``median path`` (the 2-D map)."""
    ee = not _ee_repeats_path(rows)
    heads = ["variant", "rho form", "alpha", "successes", "median nodes", "mean nodes",
             "median time s", "median path", *(["median ee path mm"] if ee else []),
             "median env queries", "mean lazy repairs", "mean pruned nodes",
             "mean step / S0", "max step / S0", "steps > 1.25 S0"]
    lines = ["", "| " + " | ".join(heads) + " |", "|" + "---|" * len(heads)]
    for r in rows:
        alpha = r["alpha"] if r["alpha"] == "-" else f"{r['alpha']} ({r['alpha value']:.4g})"
        cells = [r["variant"], r["rho form"], alpha, f"{r['successes']}/{r['runs']}",
                 _fmt(r["median nodes"], 0), _fmt(r["mean nodes"], 1),
                 _fmt(r["median time s"], 4), _fmt(r["median path"], 4),
                 *([_fmt(r["median ee path mm"], 1)] if ee else []),
                 _fmt(r["median environment queries"], 0), _fmt(r["mean lazy repairs"], 2),
                 _fmt(r["mean pruned nodes"], 1), _fmt(r["mean step / S0"], 3),
                 _fmt(r["max step / S0"], 3), f"{_fmt(100 * r['share of steps > 1.25 S0'], 1)} %"]
        lines.append("| " + " | ".join(cells) + " |")
    labels = bin_labels()
    lines += ["", f"Accepted steps per bin of step / S0, all runs (counters "
              f"`step hist 0..{N_BINS - 1}`).",
              "", "| variant | " + " | ".join(labels) + " |",
              "|---|" + "---|" * len(labels)]
    for r in rows:
        lines.append(f"| {r['variant']} | "
                     + " | ".join(str(r[f"step hist {i}"]) for i in range(N_BINS)) + " |")
    fixed, adaptive = PAPER_FIG7["nodes"], PAPER_FIG7["time s"]
    lines += ["", f"The paper's Fig 7 (its own map): fixed step {fixed[0]} nodes / "
              f"{adaptive[0]} s / {PAPER_FIG7['path mm'][0]} mm, adaptive step {fixed[1]} "
              f"nodes / {adaptive[1]} s / {PAPER_FIG7['path mm'][1]} mm."]
    return lines


__all__ = ["COMMON_SEED_NAME", "CUT_SUFFIX", "PAPER_FIG7", "REFERENCE", "STEP_SETTINGS",
           "StepSetting", "Variant", "bin_labels", "paper_alpha_for", "step_histogram",
           "study_configs", "study_variants", "table_lines", "variant_params", "variant_rows"]
