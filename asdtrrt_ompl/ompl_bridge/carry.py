"""OMPL adapters of the pipe-level carrying space: its motion validator and state space."""

from __future__ import annotations

from ompl import base as ob

from asdtrrt_ompl.collision.carry import DIM, CarrySpace
from asdtrrt_ompl.ompl_bridge.arm import ArmValidityChecker
from asdtrrt_ompl.ompl_bridge.convert import state_values


class CarryMotionValidator(ob.MotionValidator):
    """OMPL motion validator of the reduced space (see :meth:`CarrySpace.check_motion`).

    Parameters
    ----------
    si : ompl.base.SpaceInformation
    checker : asdtrrt_ompl.collision.checker.CollisionChecker
        With the pipe attached.
    carry : CarrySpace
    """

    def __init__(self, si, checker, carry: CarrySpace):
        super().__init__(si)
        self.checker = checker
        self.carry = carry

    def checkMotion(self, s1, s2) -> bool:  # noqa: N802 (OMPL's name)
        return self.carry.check_motion(self.checker, state_values(s1, DIM), state_values(s2, DIM))


def setup_carry_space(checker, carry: CarrySpace):
    """4-D RealVectorStateSpace over s with the pipe-level validity and motion checks.

    Returns
    -------
    (ompl.base.RealVectorStateSpace, ompl.base.SpaceInformation)
        ``si.setup()`` has been called (before it OMPL's checkMotion accepts anything).
    """
    space = ob.RealVectorStateSpace(DIM)
    bounds = ob.RealVectorBounds(DIM)
    for i in range(DIM):
        bounds.setLow(i, float(carry.low[i]))
        bounds.setHigh(i, float(carry.high[i]))
    space.setBounds(bounds)
    si = ob.SpaceInformation(space)
    vc = ArmValidityChecker(si, checker,
                            state_to_q=lambda st: carry.state_to_q(state_values(st, DIM)))
    mv = CarryMotionValidator(si, checker, carry)
    si.setStateValidityChecker(vc)
    si.setMotionValidator(mv)
    si.setup()
    si._asdtrrt_keepalive = (vc, mv, carry)
    return space, si


__all__ = ["CarryMotionValidator", "setup_carry_space"]
