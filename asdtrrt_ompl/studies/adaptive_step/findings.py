"""``findings.md`` of the adaptive-step study, generated from the database (no typed numbers).

Every adaptive variant is compared with the fixed-step variant of the same corner cutting,
run by run: the study pairs seeds (:mod:`asdtrrt_ompl.studies.adaptive_step.variants`), so run ``r``
of both started from one seed.  Per metric it reports the pairs (runs both solved), the
median of the per-run ratio variant / fixed, the share of runs where the variant was
lower, and the two-sided Wilcoxon signed-rank p-value of the paired differences.

The rules, fixed before any run and never tuned:

* a metric is **lower** (or **higher**) when the median ratio is at most ``1 - tol`` (at
  least ``1 + tol``) and p < :data:`P_LEVEL`; otherwise there is **no clear difference**.
  ``tol`` is :data:`TOLERANCE` (10 % for nodes and time, 2 % for path length);
* the step **does not act** when every paired run is identical to the fixed step's (same
  node count and path length) or no accepted step of any run is longer than
  ``(1 +`` :data:`NEGLIGIBLE` ``) S0``: a step setting that leaves every run as the fixed
  step left it, or changes a step by less than 1 %, does nothing, whatever its formula
  says (a change that small still makes some runs differ, as any perturbation of a random
  search does, but not by a longer step).  Otherwise it **acts** when at least
  :data:`ACTS_SHARE` of the accepted steps are longer than 1.25 S0 (the fixed step has
  none), and **acts weakly** when fewer are (the step grows, but by less than a quarter of
  S0 almost everywhere).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pandas as pd

from asdtrrt_ompl.bench import successful
from asdtrrt_ompl.studies.adaptive_step.variants import PAPER_FIG7, Variant

#: Significance level of the paired test.
P_LEVEL = 0.05
#: Relative change a median ratio must reach to count, per metric.
TOLERANCE = {"nodes": 0.10, "time": 0.10, "solution_length": 0.02}
#: Share of accepted steps longer than 1.25 S0 from which the step counts as acting.
ACTS_SHARE = 0.05
#: Relative growth of the longest step below which the step counts as not acting.
NEGLIGIBLE = 0.01
#: Metric column -> words.
METRIC_WORDS = {"nodes": "nodes", "time": "time", "solution_length": "path length"}


@dataclass(frozen=True)
class Paired:
    """One metric of one variant against the fixed step, run by run."""

    metric: str
    pairs: int
    ratio: float        # median of variant / fixed over the pairs
    lower_share: float  # share of pairs where the variant was lower
    p_value: float      # two-sided Wilcoxon signed-rank (1.0 when every difference is 0)

    @property
    def verdict(self) -> str:
        tol = TOLERANCE[self.metric]
        if self.pairs == 0 or not math.isfinite(self.ratio):
            return "no pairs"
        if self.p_value < P_LEVEL and self.ratio <= 1.0 - tol:
            return "lower"
        if self.p_value < P_LEVEL and self.ratio >= 1.0 + tol:
            return "higher"
        return "no clear difference"


def _solved(runs: pd.DataFrame, name: str) -> pd.DataFrame:
    group = runs[(runs["planner"] == name) & successful(runs)]
    return group.assign(run=pd.to_numeric(group["run"], errors="coerce")).set_index("run")


def wilcoxon_p(diff: np.ndarray) -> float:
    """Two-sided Wilcoxon signed-rank p-value; 1.0 when every difference is zero."""
    from scipy.stats import wilcoxon

    diff = diff[np.isfinite(diff)]
    if not len(diff) or np.all(diff == 0):
        return 1.0
    return float(wilcoxon(diff, zero_method="wilcox").pvalue)


def paired(runs: pd.DataFrame, variant: str, reference: str, metric: str) -> Paired:
    """``metric`` of ``variant`` against ``reference``, over the runs both solved."""
    a, b = _solved(runs, variant), _solved(runs, reference)
    both = a.index.intersection(b.index)
    if metric not in runs or not len(both):
        return Paired(metric, 0, math.nan, math.nan, math.nan)
    x = pd.to_numeric(a.loc[both, metric], errors="coerce").to_numpy(float)
    y = pd.to_numeric(b.loc[both, metric], errors="coerce").to_numpy(float)
    keep = np.isfinite(x) & np.isfinite(y) & (y > 0)
    x, y = x[keep], y[keep]
    if not len(x):
        return Paired(metric, 0, math.nan, math.nan, math.nan)
    return Paired(metric, len(x), float(np.median(x / y)), float(np.mean(x < y)),
                  wilcoxon_p(x - y))


def identical_runs(runs: pd.DataFrame, variant: str, reference: str) -> tuple[int, int]:
    """(runs with the same node count and path length as the reference's, pairs)."""
    a, b = _solved(runs, variant), _solved(runs, reference)
    both = a.index.intersection(b.index)
    if not len(both):
        return 0, 0
    same = 0
    for r in both:
        na, nb = (float(pd.to_numeric(t.loc[r, "nodes"], errors="coerce")) for t in (a, b))
        la, lb = (float(pd.to_numeric(t.loc[r, "solution_length"], errors="coerce"))
                  for t in (a, b))
        same += int(na == nb and math.isclose(la, lb, rel_tol=1e-6))
    return same, len(both)


def _control(runs: pd.DataFrame, v: Variant, same: int, pairs: int) -> str:
    """What timing alone varies: a variant that grew (nearly always) the fixed step's trees."""
    t = paired(runs, v.name, v.reference, "time")
    trees = ("the very trees of the fixed step" if same == pairs else
             f"the fixed step's very trees in {same}/{pairs} runs")
    return (f" Growing {trees}, its time ratio {_r(t.ratio)} (p {_p(t.p_value)}) is what "
            "timing noise and its extra N_obs queries (eq (11)) alone make of a time "
            "comparison here.")


def acts_word(long_share: float, max_step: float, identical: int, pairs: int) -> str:
    """"acts", "acts weakly" or "does not act" (module docstring)."""
    if (pairs and identical == pairs) or not max_step > 1.0 + NEGLIGIBLE:
        return "does not act"
    return "acts" if long_share >= ACTS_SHARE else "acts weakly"


def _p(x: float) -> str:
    return "—" if not math.isfinite(x) else (f"{x:.2g}" if x >= 1e-3 else "< 0.001")


def _r(x: float) -> str:
    return "—" if not math.isfinite(x) else f"{x:.3f}"


def _cell(c: Paired) -> str:
    if not c.pairs:
        return "— (no pairs)"
    return (f"{_r(c.ratio)} (p {_p(c.p_value)}, lower in {100 * c.lower_share:.0f} %): "
            f"**{c.verdict}**")


def findings_markdown(runs: pd.DataFrame, rows: list[dict], variants: list[Variant],
                      experiment: str, command: str, paper_alpha: float) -> str:
    """The findings text (module docstring) for ``experiment``."""
    runs = runs[runs["experiment"] == experiment]
    by_name = {r["variant"]: r for r in rows}
    lines = [f"# Findings: does the adaptive step act? ({experiment})", "",
             f"Command: `{command}`", "",
             "Generated from the study's database; every number below is computed from it. "
             "Each adaptive variant is compared with the fixed step S0 of the same corner "
             "cutting, run by run (paired seeds). Rules fixed in advance: a metric is lower "
             f"(higher) when the median per-run ratio is <= 1 - tol (>= 1 + tol) and the "
             f"two-sided Wilcoxon signed-rank p < {P_LEVEL:g}; tol = "
             + ", ".join(f"{100 * t:.0f} % for {METRIC_WORDS[m]}" for m, t in TOLERANCE.items())
             + ". The step does not act when every paired run is identical to the fixed "
             f"step's or no step is longer than {1 + NEGLIGIBLE:g} S0; else it acts when >= "
             f"{100 * ACTS_SHARE:.0f} % of the accepted steps are longer than 1.25 S0, and "
             "acts weakly when fewer are.",
             "", "## Does the step vary?", ""]
    acting: dict[str, bool] = {}
    for v in variants:
        if v.cut or not v.setting.adaptive or v.name not in by_name:
            continue
        row = by_name[v.name]
        same, pairs = identical_runs(runs, v.name, v.reference)
        share = row["share of steps > 1.25 S0"]
        word = acts_word(share, row["max step / S0"], same, pairs)
        acting[v.setting.label] = word != "does not act"
        lines.append(
            f"- **{v.name}** ({v.setting.describe(paper_alpha)}): mean step "
            f"{_r(row['mean step / S0'])} S0, longest {_r(row['max step / S0'])} S0, "
            f"{100 * share:.1f} % of the steps longer than 1.25 S0; {same}/{pairs} paired "
            f"runs identical to the fixed step's. The step **{word}**."
            + (_control(runs, v, same, pairs) if word == "does not act" else ""))
    ref = by_name.get(variants[0].reference) if variants else None
    if ref is not None:
        lines.append(f"- Reference {ref['variant']}: mean step {_r(ref['mean step / S0'])} S0 "
                     "(shorter than S0 where a sample is nearer than S0, a blocked step is "
                     "shrunk, or the connect's last step reaches its target).")
    verdicts: dict[str, dict[str, str]] = {}
    for cut, title, metrics in (
            (False, "raw search (cut_corners off): nodes, time, raw path",
             ("nodes", "time", "solution_length")),
            (True, "with AS-DTRRT's corner cutting: time (search + cutting), cut path",
             ("time", "solution_length"))):
        chosen = [v for v in variants if v.cut == cut and v.setting.adaptive
                  and v.name in by_name and v.reference in by_name]
        if not chosen:
            continue
        lines += ["", f"## Against the fixed step: {title}", "",
                  "| variant | pairs | " + " | ".join(f"{METRIC_WORDS[m]} ratio" for m in metrics)
                  + " |", "|---|---|" + "---|" * len(metrics)]
        for v in chosen:
            cells = [paired(runs, v.name, v.reference, m) for m in metrics]
            verdicts[v.name] = {m: c.verdict for m, c in zip(metrics, cells, strict=True)}
            lines.append(f"| {v.name} | {max(c.pairs for c in cells)} | "
                         + " | ".join(_cell(c) for c in cells) + " |")
    lines += ["", "## Summary", ""]
    lines += _summary(variants, verdicts, acting, by_name)
    return "\n".join(lines) + "\n"


def _x(a: float, b: float) -> str:
    return f"{a / b:.2f}" if b and math.isfinite(a) and math.isfinite(b) else "—"


def _summary(variants, verdicts, acting, by_name) -> list[str]:
    out = []
    raw = [v for v in variants if not v.cut and v.name in verdicts]
    cut = {v.setting.label: v for v in variants if v.cut and v.name in verdicts}
    for v in raw:
        d = verdicts[v.name]
        c = verdicts.get(cut[v.setting.label].name, {}) if v.setting.label in cut else {}
        parts = [f"nodes {d['nodes']}", f"search time {d['time']}",
                 f"raw path {d['solution_length']}"]
        if c:
            parts += [f"time with corner cutting {c['time']}",
                      f"cut path {c['solution_length']}"]
        helps = d["nodes"] == "lower" or d["time"] == "lower" or c.get("time") == "lower"
        worse = "higher" in (d["nodes"], d["time"], c.get("time"), c.get("solution_length"))
        if not acting.get(v.setting.label, True):
            word = ("does not act, yet costs (its extra N_obs queries)" if worse
                    else "does not act, so it cannot help")
        elif helps and not worse:
            word = "helps"
        elif helps:
            word = "helps in part and costs elsewhere"
        elif worse:
            word = "does not help (it costs)"
        else:
            word = "does not help measurably"
        out.append(f"- {v.setting.label}: the adaptive step {word} ({', '.join(parts)} "
                   "against the fixed step).")
    default = by_name.get("AS-printed-query") or by_name.get("AS-printed-query+cut")
    fixed = by_name.get("AS-fixed") or by_name.get("AS-fixed+cut")
    if default and fixed:
        d = verdicts.get(default["variant"], {})
        n_paper, t_paper = PAPER_FIG7["nodes"], PAPER_FIG7["time s"]
        out.append(
            f"- The paper's Fig 7 claims {n_paper[0]} -> {n_paper[1]} nodes (x "
            f"{n_paper[1] / n_paper[0]:.2f}) and {t_paper[0]} -> {t_paper[1]} s (x "
            f"{t_paper[1] / t_paper[0]:.2f}); here the planner's default adaptive step "
            f"({default['variant']}) against {fixed['variant']}: median nodes "
            f"{fixed['median nodes']:.0f} -> {default['median nodes']:.0f} (x "
            f"{_x(default['median nodes'], fixed['median nodes'])}), median time "
            f"{fixed['median time s']:.4f} -> {default['median time s']:.4f} s (x "
            f"{_x(default['median time s'], fixed['median time s'])}); run by run: nodes "
            f"{d.get('nodes', '—')}, time {d.get('time', '—')}.")
    return out


__all__ = ["ACTS_SHARE", "NEGLIGIBLE", "P_LEVEL", "TOLERANCE", "Paired", "acts_word",
           "findings_markdown", "identical_runs", "paired", "wilcoxon_p"]
