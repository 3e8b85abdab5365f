"""The targets, fixed in advance and never tuned: what they say, how they are checked, and
the one way their verdicts are written.

* :class:`Target` — ``mine``'s median of a metric against ``factor x`` a peer's median;
* :class:`Verdict` — one target's outcome: its wording, what was measured, PASS (True),
  MISS (False) or N/A (None), and its line ``PASS  wording: measured``;
* :func:`ratio` — the one ratio of two medians, with one rule for bad input;
* :func:`check_targets` — the verdicts of a list of targets, from a function that gives a
  planner's median;
* :data:`TRANSPORT_TARGETS`, :data:`APPROACH_TARGETS`, :data:`EQUAL_TIME_TARGETS` and
  :func:`target_lines` — the benchmark campaign's own targets, one block of lines per
  experiment (``summary.md``).

A MISS is reported, never hidden or tuned away; a target whose planners were not run, or
that has no successful run to compare, says N/A.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable
from dataclasses import dataclass

import pandas as pd

from asdtrrt_ompl.bench.summary import ASDTRRT, successful


def ratio(top: float | None, bottom: float | None) -> float:
    """``top / bottom`` of two finite numbers with a positive ``bottom``; NaN otherwise.

    The one rule for bad input: a missing value (None or NaN), an infinite one, or a bottom
    that is zero or negative gives NaN, which tables print as "—" and targets count as
    unknown (never as a pass).
    """
    if top is None or bottom is None or not (math.isfinite(top) and math.isfinite(bottom)):
        return math.nan
    return top / bottom if bottom > 0 else math.nan


@dataclass(frozen=True)
class Target:
    """``mine``'s median ``metric`` compared with ``factor x`` a peer's median.

    Attributes
    ----------
    metric : str
        The measured quantity: ``"time"`` (the run's solve time, post-processing included),
        ``"ee_path_length_mm"``, or a study table's column (e.g. ``"median nodes"``).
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
    label : str
        The target's wording; empty: made from the fields (:attr:`text`).
    unit : str
        Written after each measured median (e.g. ``" s"``).
    """

    metric: str
    peer: str
    factor: float = 1.0
    strict: bool = False
    mine: str = ASDTRRT
    note: str = ""
    label: str = ""
    unit: str = ""

    @property
    def text(self) -> str:
        """What the target says, e.g. ``ASDTRRT median time <= 0.6 x RRTConnect (...)``."""
        if self.label:
            return self.label
        what = "median time" if self.metric == "time" else "median ee path"
        bound = f"{self.factor:g} x {self.peer}" if self.factor != 1.0 else self.peer
        text = f"{self.mine} {what} {'<' if self.strict else '<='} {bound}"
        return f"{text} ({self.note})" if self.note else text

    def holds(self, mine: float, peer: float) -> bool:
        """Whether ``mine`` is within the bound ``factor x peer``."""
        limit = self.factor * peer
        return mine < limit if self.strict else mine <= limit


@dataclass(frozen=True)
class Verdict:
    """One target's outcome: its wording, what was measured, and PASS (True) / MISS
    (False) / N/A (None)."""

    text: str
    measured: str
    passed: bool | None

    @property
    def status(self) -> str:
        return "N/A" if self.passed is None else ("PASS" if self.passed else "MISS")

    @property
    def line(self) -> str:
        """``PASS  wording: measured`` (the status padded to one width)."""
        return f"{self.status:5s} {self.text}: {self.measured}"


def medians_text(target: Target, mine: float, peer: float) -> str:
    """``mine vs peer (ratio r, limit f)``: how the campaign's targets say what was
    measured."""
    return (f"{mine:.4g} vs {peer:.4g} (ratio {ratio(mine, peer):.3f}, limit "
            f"{target.factor:g})")


def check_targets(targets: Iterable[Target], median: Callable[[str, str], float | None],
                  measured: Callable[[Target, float, float], str] = medians_text, *,
                  missing_join: str = " and ") -> list[Verdict]:
    """The verdict of each target.

    Parameters
    ----------
    targets : iterable of Target
    median : callable
        ``median(planner, metric)``: the planner's median over its successful runs (NaN
        when it has none), or None when the planner was not run.
    measured : callable
        ``measured(target, mine, peer)``: what the verdict says was measured.
    missing_join : str
        Joins the names of planners that were not run.
    """
    verdicts = []
    for t in targets:
        values = {name: median(name, t.metric) for name in (t.mine, t.peer)}
        missing = [name for name, value in values.items() if value is None]
        if missing:
            verdicts.append(Verdict(t.text, f"{missing_join.join(missing)} not run", None))
            continue
        mine, peer = values[t.mine], values[t.peer]
        if mine != mine or peer != peer:
            verdicts.append(Verdict(t.text, f"no successful run to compare ({t.mine} "
                                    f"{mine:g}, {t.peer} {peer:g})", None))
            continue
        verdicts.append(Verdict(t.text, measured(t, mine, peer), t.holds(mine, peer)))
    return verdicts


# -- the benchmark campaign's targets -----------------------------------------------------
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


def _median_of(runs: pd.DataFrame) -> Callable[[str, str], float | None]:
    """``median(planner, metric)`` over the successful runs of ``runs``."""
    planners = set(runs["planner"])

    def median(planner: str, metric: str) -> float | None:
        if planner not in planners:
            return None
        sel = runs[(runs["planner"] == planner) & successful(runs)]
        if metric not in sel:
            return math.nan
        values = pd.to_numeric(sel[metric], errors="coerce").dropna()
        return float(values.median()) if len(values) else math.nan

    return median


def target_lines(runs: pd.DataFrame, equal_time: bool = False) -> list[str]:
    """For every experiment, its name and one PASS / MISS / N/A line per target (AS-DTRRT's
    success in every run first, except under ``--equal-time``)."""
    lines = []
    for experiment in sorted(runs["experiment"].unique()):
        sub = runs[runs["experiment"] == experiment]
        lines.append(f"{experiment}:")
        mine = sub[sub["planner"] == ASDTRRT]
        if mine.empty:
            lines.append(f"  N/A   {ASDTRRT} was not run")
            continue
        verdicts = check_targets(targets_for(experiment, equal_time), _median_of(sub))
        if not equal_time:
            ok = int(successful(mine).sum())
            verdicts.insert(0, Verdict(f"{ASDTRRT} succeeds in every run", f"{ok}/{len(mine)}",
                                       ok == len(mine)))
        lines += ["  " + v.line for v in verdicts]
    return lines


__all__ = ["APPROACH_TARGETS", "EQUAL_TIME_TARGETS", "PLANE2D_TARGETS", "TRANSPORT_TARGETS",
           "Target", "Verdict", "check_targets", "medians_text", "ratio", "target_lines",
           "targets_for"]
