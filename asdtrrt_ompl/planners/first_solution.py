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

    It also repairs a defect of AORRTC in ompl 2.0.1: when the start and the goal are joined
    by one valid motion, AORRTC's first search connects them at once, but the path it keeps
    holds the goal twice (``[goal, goal]``, length 0), and AORRTC then reports "Zero-length
    path found. May have a common start/goal" and ``INVALID_GOAL``.  The same happens on an
    empty 2-D plane with plain OMPL (``docs/upstream-limitations.md`` has the reproduction).
    On that status, with a zero-length solution and a start that is not the goal, the
    direct motion it found is checked with ``si.checkMotion`` and, if valid, returned as the
    exact solution ``[start, goal]``; :attr:`repaired` counts the solves it repaired.
    """

    def __init__(self, inner: ob.Planner, name: str | None = None):
        super().__init__(inner, name)
        self.repaired = 0

    def solve(self, ptc):
        pdef = self.getProblemDefinition()
        self.inner.setProblemDefinition(pdef)
        stop = ob.plannerOrTerminationCondition(ptc, ob.exactSolnPlannerTerminationCondition(pdef))
        status = self.inner.solve(stop)
        if status == ob.PlannerStatus.INVALID_GOAL and self._direct_path_lost(pdef):
            self.repaired += 1
            return ob.PlannerStatus(ob.PlannerStatus.EXACT_SOLUTION)
        return status

    def _direct_path_lost(self, pdef) -> bool:
        """Replace a zero-length solution by the valid direct motion it stands for."""
        if not pdef.hasSolution() or pdef.getSolutionPath().length() != 0.0:
            return False
        if pdef.getStartStateCount() != 1 or not isinstance(pdef.getGoal(), ob.GoalState):
            return False
        si = self.getSpaceInformation()
        # Read through PlannerInputStates: getStartState(i) hands Python a state OMPL owns.
        states = ob.PlannerInputStates()
        states.use(pdef)
        start = states.nextStart()
        end = states.nextGoal(ob.timedPlannerTerminationCondition(1.0))
        if (start is None or end is None or si.distance(start, end) == 0.0
                or not si.checkMotion(start, end)):
            return False
        path = og.PathGeometric(si)
        path.append(start)
        path.append(end)
        pdef.clearSolutionPaths()
        pdef.addSolutionPath(path, False, 0.0, self.getName())
        return True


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
