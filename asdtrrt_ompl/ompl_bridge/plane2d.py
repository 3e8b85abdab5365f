"""OMPL adapters of the 2-D map: validity checker, motion validator, the SimpleSetup of its query.

The motion validator decides exactly what OMPL's ``DiscreteMotionValidator`` decides (the
end state and the interior states at ``i / n`` of the motion, ``n`` = the number of valid
segments at the map's ``collision_resolution``), but tests all of a motion's states in one
vectorised call instead of one Python ``isValid`` call per state; every planner of a
comparison uses it.
"""

from __future__ import annotations

import math

import numpy as np
import ompl.base as ob
import ompl.geometric as og

from asdtrrt_ompl.ompl_bridge.convert import bounded_space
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


class Plane2DMotionValidator(ob.MotionValidator):
    """OMPL's discrete motion check of the map, vectorised over the motion's states.

    Parameters
    ----------
    si : ompl.base.SpaceInformation
        Set up, so that the longest valid segment is known.
    geometry : Plane2DGeometry

    Attributes
    ----------
    exact : bool
        False: the motion is judged at samples (``collision_resolution`` apart), not as a
        whole; a planner that cuts paths must not exploit the gaps between samples.
    """

    exact = False

    def __init__(self, si: ob.SpaceInformation, geometry: Plane2DGeometry):
        super().__init__(si)
        self._si_ref = si
        self._geometry = geometry
        self._longest = si.getStateSpace().getLongestValidSegmentLength()
        self._fractions: dict[int, np.ndarray] = {}
        self._a = np.empty(2)
        self._b = np.empty(2)

    def motion_points(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """The states OMPL's discrete validator tests on ``a -> b``: ``b``, then ``i / n``."""
        d = b - a
        n = max(1, math.ceil(math.sqrt(float(d @ d)) / self._longest))
        fractions = self._fractions.get(n)
        if fractions is None:  # i / n for i = 1 .. n-1, as a column (computed once per n)
            fractions = self._fractions[n] = (np.arange(1, n, dtype=float) / float(n))[:, None]
        out = np.empty((n, len(a)))
        out[0] = b
        out[1:] = a + d * fractions
        return out

    def check_points(self, a: np.ndarray, b: np.ndarray) -> bool:
        """The motion check on two coordinate arrays."""
        return bool(self._geometry.free_mask(self.motion_points(a, b)).all())

    def full_check(self, a: np.ndarray, b: np.ndarray) -> bool:
        """The whole segment tested against the obstacles exactly (no samples); it implies
        :meth:`checkMotion` (every sample lies on the segment).

        For motions a planner that cuts paths creates (see
        :mod:`asdtrrt_ompl.planners.motion_checks`): they must not slip
        between the samples of the ordinary check past an obstacle's corner.
        """
        return self._geometry.segment_free(a, b)

    def check_values(self, a: np.ndarray, b: np.ndarray) -> bool:
        """:meth:`checkMotion` on coordinate arrays (no OMPL states needed)."""
        return self.check_points(a, b)

    def checkMotion(self, s1, s2) -> bool:  # noqa: N802 - OMPL's name
        self._a[0], self._a[1] = s1[0], s1[1]
        self._b[0], self._b[1] = s2[0], s2[1]
        return self.check_points(self._a, self._b)


# Python objects handed to C++ (validity checkers) must outlive the setup that uses them.
_KEEP_ALIVE: list = []


def make_setup(problem: Plane2DProblem) -> og.SimpleSetup:
    """A SimpleSetup over the map: 2-D RealVectorStateSpace in mm, checker, start and goal.

    Motions are checked at OMPL's discrete samples every ``problem.collision_resolution``
    mm (:class:`Plane2DMotionValidator`).  The planner is left for the caller to set.
    """
    space = bounded_space(problem.low[:2], problem.high[:2])
    ss = og.SimpleSetup(space)
    si = ss.getSpaceInformation()
    checker = Plane2DValidityChecker(si, problem)
    ss.setStateValidityChecker(checker)
    si.setStateValidityCheckingResolution(problem.collision_resolution / space.getMaximumExtent())
    start, goal = space.allocState(), space.allocState()
    for i in range(2):
        start[i], goal[i] = problem.start[i], problem.goal[i]
    ss.setStartAndGoalStates(start, goal)
    # Before setup the space has no valid-segment length: set up now so that si.checkMotion
    # is meaningful for callers that check before solving.
    si.setup()
    motion = Plane2DMotionValidator(si, checker._geometry)
    si.setMotionValidator(motion)
    _KEEP_ALIVE.append((checker, motion))
    return ss
