"""OMPL adapters of the arm's collision checker: validity checker, swept motion validator,
and the 6-D joint space with both installed.

Besides OMPL's ``checkMotion`` (the swept certificate: the whole motion, not samples), the
motion validators of this package offer what a lazy planner needs (see
:class:`~asdtrrt_ompl.planners.asdtrrt.ASDTRRT`'s ``lazy``):

* ``exact = True``: ``checkMotion`` judges the whole motion, so a planner that cuts paths
  cannot slip through gaps between samples;
* ``cheap_check(a, b)`` on coordinate arrays: a cheap *necessary* condition — collision checks
  of configurations along the motion (at most :data:`CHEAP_CHECK_STEP` apart in the reach-bound
  metric), midpoint first, stopping at the first collision.  False means the motion is
  certainly invalid; True means only that no sample collides, and ``checkMotion`` must
  still certify what a planner returns.

A validator whose ``cheap_check_first`` is True runs the cheap check inside ``checkMotion`` before
the certificate and returns False at its first collision.  The carried motion validator
does (its certificate takes the chords of the mapped curve from one end, so a collision in
the middle is met last, and the cheap check's samples are mapped anyway); the joint-space one
does not: most joint-space motions pass the cheap check, and on those it rejects the
certificate (which starts at the ends and then the middle) fails about as soon, so the
cheap check's dense samples only add to the time (``benchmark/bench_checker.py`` times both).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable

import numpy as np
from ompl import base as ob

from asdtrrt_ompl.collision.checker import CollisionChecker
from asdtrrt_ompl.ompl_bridge.convert import bounded_space, state_values

#: Largest displacement [m] of any point of the robot between two configurations of a
#: cheap check (a tenth of the protocol's 100 mm step; the certificate closes the gaps).
CHEAP_CHECK_STEP = 0.02

#: Most segments of the joint-space cheap check: its ends, middle and quarter points.  A
#: joint-space certificate is cheap (clearances let it skip free space), so a dense
#: cheap check costs more than it saves; a few samples catch a motion through an obstacle
#: (measured on the roadway approach: 4 segments 0.090 s, 8: 0.106 s, 20 mm spacing:
#: 0.135 s, median AS-DTRRT solve).
JOINT_PRECHECK_SEGMENTS = 4


def _default_state_to_q(state) -> np.ndarray:
    return state_values(state, 6)


def bisection_order(n: int) -> np.ndarray:
    """Indices 0..n-1 in breadth-first bisection order: middle first, then the quarters...

    A collision in a motion's middle is found after one check, and every check halves an
    unchecked gap, as OMPL's discrete motion validator orders its samples.
    """
    if n <= 0:
        return np.zeros(0, dtype=int)
    order, queue = [], [(0, n - 1)]
    while queue:
        nxt = []
        for lo, hi in queue:
            if lo > hi:
                continue
            mid = (lo + hi) // 2
            order.append(mid)
            nxt += [(lo, mid - 1), (mid + 1, hi)]
        queue = nxt
    return np.array(order, dtype=int)


@functools.lru_cache(maxsize=512)
def _bisection_tuple(n: int) -> tuple[int, ...]:
    return tuple(bisection_order(n).tolist())


def cheap_check_configurations(checker: CollisionChecker, Q: np.ndarray) -> bool:
    """Whether no configuration of ``Q`` (K, 6) collides, checked in bisection order."""
    is_valid = checker.is_valid
    return all(is_valid(Q[i]) for i in _bisection_tuple(len(Q)))


def joint_samples(checker: CollisionChecker, qa: np.ndarray, qb: np.ndarray,
                  step: float = CHEAP_CHECK_STEP, most: int | None = None) -> np.ndarray:
    """Configurations on the straight joint-space motion qa -> qb, at most ``step`` apart
    in the reach-bound metric (both ends included), or ``most + 1`` evenly spaced ones if
    that is fewer."""
    n = max(1, math.ceil(checker.reach_bound(qb - qa) / step))
    if most is not None:
        n = min(n, most)
    t = np.linspace(0.0, 1.0, n + 1)[:, None]
    return qa[None, :] + t * (qb - qa)[None, :]


class ArmValidityChecker(ob.StateValidityChecker):
    """OMPL validity checker: collision-free within limits; clearance = signed distance.

    Parameters
    ----------
    si : ompl.base.SpaceInformation
    checker : CollisionChecker
    state_to_q : callable, optional
        Maps an OMPL state to the 6 joint values (default: the state's 6 values).
    """

    def __init__(self, si, checker: CollisionChecker,
                 state_to_q: Callable[[object], np.ndarray] | None = None):
        super().__init__(si)
        self.checker = checker
        self.state_to_q = state_to_q or _default_state_to_q

    def isValid(self, state) -> bool:  # noqa: N802 (OMPL's name)
        q = self.state_to_q(state)
        return q is not None and self.checker.is_valid(q)

    def clearance(self, state) -> float:
        q = self.state_to_q(state)
        return -math.inf if q is None else self.checker.clearance(q)


class SweptMotionValidator(ob.MotionValidator):
    """OMPL motion validator certifying the whole motion (not samples along it).

    Parameters
    ----------
    si : ompl.base.SpaceInformation
    checker : CollisionChecker
    state_to_q : callable, optional
        OMPL state → joint values (default: the state's 6 values).
    interpolate : callable, optional
        ``interpolate(s1, s2, t) -> q``: the joint-space curve of the motion when the
        planning space is not the joint space (e.g. a reduced carrying space).  Given,
        the curve is certified by :meth:`CollisionChecker.check_path`, assuming the
        mapping is smooth between its dense samples; without it the straight
        joint-space segment between the mapped end states is certified.

    Notes
    -----
    OMPL's ``checkMotion(s1, s2, lastValid)`` overload is not forwarded to Python
    (see docs/ompl-2.0.1-notes.md); planners that need it fall back on the boolean form.
    """

    exact = True

    #: Run :meth:`cheap_check` before certifying in :meth:`checkMotion` (module docstring).
    cheap_check_first = False

    def __init__(self, si, checker: CollisionChecker,
                 state_to_q: Callable[[object], np.ndarray] | None = None,
                 interpolate: Callable[[object, object, float], np.ndarray] | None = None):
        super().__init__(si)
        self.checker = checker
        self.state_to_q = state_to_q or _default_state_to_q
        self.interpolate = interpolate

    def cheap_check(self, a: np.ndarray, b: np.ndarray) -> bool:
        """Cheap necessary condition of the joint-space motion a -> b (module docstring)."""
        if self.interpolate is not None or self.state_to_q is not _default_state_to_q:
            return True  # a custom map: nothing cheap to say, the certificate decides
        return cheap_check_configurations(self.checker, joint_samples(
            self.checker, a, b, most=JOINT_PRECHECK_SEGMENTS))

    def checkMotion(self, s1, s2) -> bool:  # noqa: N802 (OMPL's name)
        if self.interpolate is not None:
            return self.checker.check_path(lambda t: self.interpolate(s1, s2, t))
        q1, q2 = self.state_to_q(s1), self.state_to_q(s2)
        if q1 is None or q2 is None:
            return False
        if self.cheap_check_first and not self.cheap_check(q1, q2):
            return False                          # a sampled configuration collides
        return self.checker.check_motion(q1, q2)


def setup_space(checker: CollisionChecker, robot) -> tuple[object, object]:
    """A 6-D RealVectorStateSpace with the joint limits, the validity checker and the
    swept motion validator installed.

    Returns
    -------
    (ompl.base.RealVectorStateSpace, ompl.base.SpaceInformation)
    """
    space = bounded_space(robot.lower[:6], robot.upper[:6])
    si = ob.SpaceInformation(space)
    vc = ArmValidityChecker(si, checker)
    mv = SweptMotionValidator(si, checker)
    si.setStateValidityChecker(vc)
    si.setMotionValidator(mv)
    si.setup()
    # Keep the Python objects alive as long as the space information.
    si._asdtrrt_keepalive = (vc, mv)
    return space, si


__all__ = ["CHEAP_CHECK_STEP", "ArmValidityChecker", "SweptMotionValidator", "bisection_order",
           "joint_samples", "cheap_check_configurations", "setup_space"]
