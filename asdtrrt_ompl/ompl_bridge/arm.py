"""OMPL adapters of the arm's collision checker: validity checker, swept motion validator,
and the 6-D joint space with both installed."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from ompl import base as ob

from asdtrrt_ompl.collision.checker import CollisionChecker
from asdtrrt_ompl.ompl_bridge.convert import state_values


def _default_state_to_q(state) -> np.ndarray:
    return state_values(state, 6)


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
    (see NOTES-ompl.md); planners that need it fall back on the boolean form.
    """

    def __init__(self, si, checker: CollisionChecker,
                 state_to_q: Callable[[object], np.ndarray] | None = None,
                 interpolate: Callable[[object, object, float], np.ndarray] | None = None):
        super().__init__(si)
        self.checker = checker
        self.state_to_q = state_to_q or _default_state_to_q
        self.interpolate = interpolate

    def checkMotion(self, s1, s2) -> bool:  # noqa: N802 (OMPL's name)
        if self.interpolate is not None:
            return self.checker.check_path(lambda t: self.interpolate(s1, s2, t))
        q1, q2 = self.state_to_q(s1), self.state_to_q(s2)
        if q1 is None or q2 is None:
            return False
        return self.checker.check_motion(q1, q2)

def setup_space(checker: CollisionChecker, robot) -> tuple[object, object]:
    """A 6-D RealVectorStateSpace with the joint limits, the validity checker and the
    swept motion validator installed.

    Returns
    -------
    (ompl.base.RealVectorStateSpace, ompl.base.SpaceInformation)
    """
    space = ob.RealVectorStateSpace(6)
    bounds = ob.RealVectorBounds(6)
    for i in range(6):
        bounds.setLow(i, float(robot.lower[i]))
        bounds.setHigh(i, float(robot.upper[i]))
    space.setBounds(bounds)
    si = ob.SpaceInformation(space)
    vc = ArmValidityChecker(si, checker)
    mv = SweptMotionValidator(si, checker)
    si.setStateValidityChecker(vc)
    si.setMotionValidator(mv)
    si.setup()
    # Keep the Python objects alive as long as the space information.
    si._asdtrrt_keepalive = (vc, mv)
    return space, si



__all__ = ["ArmValidityChecker", "SweptMotionValidator", "setup_space"]
