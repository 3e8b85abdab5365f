"""OMPL adapters of the 2-D map: its validity checker and the SimpleSetup of its query."""

from __future__ import annotations

import numpy as np
import ompl.base as ob
import ompl.geometric as og

from asdtrrt_ompl.problem.plane2d import Plane2DGeometry, Plane2DProblem


class Plane2DValidityChecker(ob.StateValidityChecker):
    """Valid = outside every obstacle (boundaries count as obstacle); clearance in mm.

    ``clearance`` is the signed distance to the nearest obstacle: positive outside, negative
    inside, so it serves :class:`~asdtrrt_ompl.planners.environment.ClearanceEnvironment`
    and the benchmark's solution-clearance column.
    """

    def __init__(self, si: ob.SpaceInformation, problem: Plane2DProblem):
        super().__init__(si)
        self._geometry = Plane2DGeometry(problem)
        self._p = np.empty(2)

    def isValid(self, state) -> bool:  # noqa: N802 - OMPL's name
        self._p[0], self._p[1] = state[0], state[1]
        return self._geometry.is_free(self._p)

    def clearance(self, state) -> float:
        self._p[0], self._p[1] = state[0], state[1]
        return self._geometry.signed_distance(self._p)


# Python objects handed to C++ (validity checkers) must outlive the setup that uses them.
_KEEP_ALIVE: list = []


def make_setup(problem: Plane2DProblem) -> og.SimpleSetup:
    """A SimpleSetup over the map: 2-D RealVectorStateSpace in mm, checker, start and goal.

    Motions are checked by OMPL's discrete motion validator every
    ``problem.collision_resolution`` mm.  The planner is left for the caller to set.
    """
    space = ob.RealVectorStateSpace(2)
    bounds = ob.RealVectorBounds(2)
    for i in range(2):
        bounds.setLow(i, problem.low[i])
        bounds.setHigh(i, problem.high[i])
    space.setBounds(bounds)
    ss = og.SimpleSetup(space)
    si = ss.getSpaceInformation()
    checker = Plane2DValidityChecker(si, problem)
    _KEEP_ALIVE.append(checker)
    ss.setStateValidityChecker(checker)
    si.setStateValidityCheckingResolution(problem.collision_resolution / space.getMaximumExtent())
    start, goal = space.allocState(), space.allocState()
    for i in range(2):
        start[i], goal[i] = problem.start[i], problem.goal[i]
    ss.setStartAndGoalStates(start, goal)
    # Before setup the motion validator has no resolution and accepts every motion: set up
    # now so that si.checkMotion is meaningful for callers that check before solving.
    si.setup()
    return ss
