"""The paper's protocol for optimizing planners: stop at the first solution.

The paper runs every planner to its first solution.  OMPL's optimizing planners (RRT*,
AORRTC, ...) keep improving until the time limit unless their objective's cost threshold is
met, so they are given a path-length objective whose threshold is +inf (every solution
meets it).  Some ignore the threshold (AORRTC in ompl 2.0.1 runs to the limit); those are
wrapped in :class:`FirstSolution`, which adds an exact-solution termination condition.
The benchmark and the task both use :func:`first_solution_planner`, so a planner stops the
same way wherever it runs.
"""

from __future__ import annotations

import math

import ompl.base as ob
import ompl.geometric as og

from asdtrrt_ompl.planners.base import WrappingPlanner

#: Stock planners that optimise the path: under the first-solution protocol their objective's
#: cost threshold is set to +inf; under ``--equal-time`` they get AS-DTRRT's median time.
OPTIMIZING_PLANNERS = frozenset({
    "RRTstar", "InformedRRTstar", "SORRTstar", "AORRTC", "BITstar", "ABITstar", "AITstar",
    "EITstar", "FMT", "BFMT", "PRMstar", "LazyPRMstar", "RRTXstatic", "LBTRRT", "SST",
    "CForest", "LazyLBTRRT",
})
#: Optimizing planners that keep optimising after a solution that satisfies the threshold
#: (checked on ompl 2.0.1: AORRTC runs to the time limit with threshold +inf).
IGNORES_COST_THRESHOLD = frozenset({"AORRTC"})


def set_path_length_objective(ss: og.SimpleSetup, threshold: float) -> None:
    """Give ``ss`` a path-length objective (or keep its own) with cost ``threshold``.

    ``threshold = inf``: any solution satisfies it (first-solution protocol); ``0``: none
    does, so the planner optimises for its whole time.
    """
    pdef = ss.getProblemDefinition()
    si = ss.getSpaceInformation()
    obj = (pdef.getOptimizationObjective() if pdef.hasOptimizationObjective()
           else ob.PathLengthOptimizationObjective(si))
    if threshold == math.inf or threshold == 0.0:
        obj.setCostThreshold(ob.Cost(float(threshold)))
    else:
        raise ValueError(f"threshold must be inf or 0, got {threshold}")
    pdef.setOptimizationObjective(obj)
    ss.setOptimizationObjective(obj)


class FirstSolution(WrappingPlanner):
    """Runs a planner until its first exact solution (or the caller's limit).

    ``solve`` ORs the caller's condition with an exact-solution condition.
    """

    def solve(self, ptc):
        pdef = self.getProblemDefinition()
        self.inner.setProblemDefinition(pdef)
        stop = ob.plannerOrTerminationCondition(ptc, ob.exactSolnPlannerTerminationCondition(pdef))
        return self.inner.solve(stop)


def first_solution_planner(planner: ob.Planner, algorithm: str) -> tuple[ob.Planner, str]:
    """``(planner to run, how it stops)`` under the first-solution protocol.

    The setup of an optimizing ``algorithm`` must have an objective with threshold +inf
    (:func:`set_path_length_objective`); this wraps the planner if it ignores that.
    """
    if algorithm not in OPTIMIZING_PLANNERS:
        return planner, "n/a"
    if algorithm in IGNORES_COST_THRESHOLD:
        return FirstSolution(planner), "exact-solution termination condition"
    return planner, "objective cost threshold +inf"
