"""A planner followed by a path post-processor, as one ``ompl.base.Planner``.

What a user runs is rarely a planner's raw path: RRTConnect is usually followed by OMPL's
``PathSimplifier`` (what ``SimpleSetup.simplifySolution`` does).  :class:`PostProcessed`
runs an inner planner and then a post-processor inside its own ``solve``, so OMPL's
Benchmark times the whole pipeline — everything the user waits for — and Planner Arena
shows it as one planner (``RRTConnect+simplify``, ``RRTConnect+cut``, ...).

Post-processors (:data:`POSTPROCESSORS`):

* ``"simplify"`` — ``og.PathSimplifier(si).simplify(path, budget)``, as
  ``SimpleSetup.simplifySolution(budget)`` calls it (at least one pass of its shortcutting,
  B-spline smoothing and vertex collapsing, then more while the budget lasts).  OMPL checks
  the budget only between passes, and with long swept motion checks a pass can take far
  longer than a small budget, so the real elapsed time is what the benchmark records (it
  times ``solve``), and what :attr:`PostProcessed.post_time` holds.
* ``"cut"`` — :func:`asdtrrt_ompl.planners.cuts.shorten`, AS-DTRRT's cuts applied to
  any path, stopping within the budget (a motion check in progress finishes).

Both accept a change only where ``si.checkMotion`` (the problem's strongest validator, the
swept certificate on the arm) accepts the new motions, so the post-processed path is exactly
as valid as the planner's; its motions are not checked a second time.  If the result does not
start and end where the planner's path does (or the post-processor raises), the planner's own
path is kept.
"""

from __future__ import annotations

import time
from collections.abc import Callable

import ompl.base as ob
import ompl.geometric as og

from asdtrrt_ompl.ompl_bridge.convert import path_values
from asdtrrt_ompl.planners.base import WrappingPlanner, crash_status, termination_condition
from asdtrrt_ompl.planners.cuts import shorten


def _simplify(si: ob.SpaceInformation, path: og.PathGeometric, budget: float
              ) -> og.PathGeometric:
    out = og.PathGeometric(path)
    og.PathSimplifier(si).simplify(out, float(budget))
    return out


def _cut(si: ob.SpaceInformation, path: og.PathGeometric, budget: float
         ) -> og.PathGeometric:
    return shorten(si, path, time_budget=budget)


#: Post-processors by name: ``post(si, path, budget_s) -> new path`` (the budget alone bounds
#: them: the planner's ``ptc`` has already fired or been met when they start).
POSTPROCESSORS: dict[str, Callable] = {"simplify": _simplify, "cut": _cut}


class PostProcessed(WrappingPlanner):
    """Run ``inner``, then post-process its exact solution, inside one ``solve``.

    Parameters
    ----------
    inner : ompl.base.Planner
        The planner (stock or Python); it keeps its own name and parameters.
    method : {"simplify", "cut"}
        The post-processor (module docstring).
    budget : float
        Seconds given to the post-processor.
    name : str, optional
        Name of the pipeline (default ``"<inner>+<method>"``).

    Attributes
    ----------
    post_time : float
        Real seconds the last post-processing took.
    counters : dict
        The inner planner's counters (if it has any) plus ``post time``,
        ``post length before``, ``post length after``, ``post kept`` (1 when the result
        replaced the planner's path).
    """

    def __init__(self, inner: ob.Planner, method: str, budget: float, name: str | None = None):
        if method not in POSTPROCESSORS:
            raise ValueError(f"post-processor must be one of {sorted(POSTPROCESSORS)}, "
                             f"got {method!r}")
        if not budget > 0:
            raise ValueError(f"post-processing budget must be positive, got {budget!r}")
        super().__init__(inner, name or f"{inner.getName()}+{method}")
        self.method = method
        self.budget = float(budget)
        self.post_time = 0.0
        self.counters: dict[str, float] = {}
        self.last_error: str | None = None

    def clear(self):
        super().clear()
        self.counters = {}

    def solve(self, ptc):
        try:
            return self._solve(ptc)
        except Exception as exc:  # noqa: BLE001 - must never escape into OMPL's Benchmark
            return crash_status(self, exc)

    def _solve(self, ptc):
        ptc = termination_condition(ptc)
        pdef = self.getProblemDefinition()
        self.inner.setProblemDefinition(pdef)
        status = self.inner.solve(ptc)
        self.counters = dict(getattr(self.inner, "counters", {}) or {})
        self.post_time = 0.0
        if not pdef.hasExactSolution():
            return status
        si = self.getSpaceInformation()
        path = pdef.getSolutionPath()
        before = og.PathGeometric(path)
        t0 = time.perf_counter()
        kept = False
        try:
            after = POSTPROCESSORS[self.method](si, before, self.budget)
            dim = si.getStateDimension()
            ends_ok = (after.getStateCount() >= 2
                       and (path_values(after, dim)[[0, -1]]
                            == path_values(before, dim)[[0, -1]]).all())
            kept = bool(ends_ok)
        except Exception as exc:  # noqa: BLE001 - keep the planner's own (valid) path
            self.last_error = f"post-processing {type(exc).__name__}: {exc}"
        self.post_time = time.perf_counter() - t0
        self.counters.update({"post time": self.post_time,
                              "post length before": before.length(),
                              "post kept": float(kept)})
        if kept:
            pdef.clearSolutionPaths()
            pdef.addSolutionPath(after, False, 0.0, self.getName())
            self.counters["post length after"] = after.length()
        else:
            self.counters["post length after"] = before.length()
        return status
