"""OMPL adapters of the pipe-level carrying space: its motion validator and state space.

The motion validator is exact (the mapped curve is swept-certified) and offers the cheap
``cheap_check`` of :mod:`asdtrrt_ompl.ompl_bridge.arm`: the continuity test of the mapped motion
(itself exact: a wrist that has no solution or jumps makes the motion invalid), then
collision checks of the mapped samples, midpoint first.  ``checkMotion`` runs that cheap check
first and certifies only the motions that pass it (the samples are mapped once for both).
"""

from __future__ import annotations

import numpy as np
from ompl import base as ob

from asdtrrt_ompl.collision.carry import DIM, CarrySpace, continuity_parameters
from asdtrrt_ompl.ompl_bridge.arm import (
    CHEAP_CHECK_STEP,
    ArmValidityChecker,
    cheap_check_configurations,
)
from asdtrrt_ompl.ompl_bridge.convert import bounded_space, state_values


class CarryMotionValidator(ob.MotionValidator):
    """OMPL motion validator of the reduced space (see :meth:`CarrySpace.check_motion`).

    Parameters
    ----------
    si : ompl.base.SpaceInformation
    checker : asdtrrt_ompl.collision.checker.CollisionChecker
        With the pipe attached.
    carry : CarrySpace
    """

    exact = True

    #: :meth:`checkMotion` runs :meth:`cheap_check` first (see :mod:`asdtrrt_ompl.ompl_bridge.arm`).
    cheap_check_first = True

    def __init__(self, si, checker, carry: CarrySpace):
        super().__init__(si)
        self.checker = checker
        self.carry = carry

    def cheap_check(self, a: np.ndarray, b: np.ndarray) -> bool:
        """Cheap necessary condition of the carried motion a -> b (module docstring)."""
        Q = self.carry.motion_samples(a, b)
        if Q is None:
            return False
        return cheap_check_configurations(self.checker, Q[spaced_samples(self.checker, Q)])

    def checkMotion(self, s1, s2) -> bool:  # noqa: N802 (OMPL's name)
        a, b = state_values(s1, DIM), state_values(s2, DIM)
        self._map_ahead(a, b)
        if self.cheap_check_first and not self.cheap_check(a, b):
            return False                          # no wrist, a jump, or a sample collides
        return self.carry.check_motion(self.checker, a, b)

    def _map_ahead(self, a: np.ndarray, b: np.ndarray) -> None:
        """Map together (and so remember) the states of a -> b the cheap check and the
        certificate will ask for first: the continuity samples and the curve's first
        samples (``MotionCertificate.path_parameters``)."""
        d = b - a
        ends, ok = self.carry.states_to_q(np.stack([a, a + 1.0 * d]))
        if ok.all():
            t = np.union1d(continuity_parameters(a, b),
                           self.checker.certificate.path_parameters(ends[0], ends[1]))
            self.carry.states_to_q(a + t[:, None] * d)


def spaced_samples(checker, Q: np.ndarray, step: float = CHEAP_CHECK_STEP) -> list[int]:
    """Indices of the rows of ``Q`` kept at least ``step`` apart (reach-bound metric): the
    first, each next one at least ``step`` from the last kept, and the last (the
    continuity samples are denser than the cheap check needs)."""
    n = len(Q)
    keep, last = [0], 0
    # Look a window ahead at a time (the next kept row is usually near).
    width = 8
    while last < n - 2:
        lo = last + 1
        hi = min(n - 1, lo + width)
        far = np.flatnonzero(checker.reach_bounds_of(Q[lo:hi] - Q[last]) >= step)
        if len(far):
            last = lo + int(far[0])
            keep.append(last)
            width = 8
        elif hi >= n - 1:
            break
        else:
            width *= 2                            # not within the window: look further
    keep.append(n - 1)
    return keep


def setup_carry_space(checker, carry: CarrySpace):
    """4-D RealVectorStateSpace over s with the pipe-level validity and motion checks.

    Returns
    -------
    (ompl.base.RealVectorStateSpace, ompl.base.SpaceInformation)
        ``si.setup()`` has been called (before it OMPL's checkMotion accepts anything).
    """
    space = bounded_space(carry.low[:DIM], carry.high[:DIM])
    si = ob.SpaceInformation(space)
    vc = ArmValidityChecker(si, checker,
                            state_to_q=lambda st: carry.state_to_q(state_values(st, DIM)))
    mv = CarryMotionValidator(si, checker, carry)
    si.setStateValidityChecker(vc)
    si.setMotionValidator(mv)
    si.setup()
    si._asdtrrt_keepalive = (vc, mv, carry)
    return space, si


__all__ = ["CarryMotionValidator", "setup_carry_space", "spaced_samples"]
