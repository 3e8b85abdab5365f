"""The motion-check service (planners.motion_checks): two levels, lazy or eager, and nothing
checked twice."""

from __future__ import annotations

import numpy as np
import ompl.base as ob

from asdtrrt_ompl.planners.motion_checks import (
    CHEAP,
    FINE_DENSITY,
    FULL,
    motion_checks,
)

_ALIVE: list = []  # Python validators handed to C++ must outlive their setups


class CheapCheckValidator(ob.MotionValidator):
    """Whole-motion validator (``exact``) with a cheap ``cheap_check``: the full check refuses
    every motion that ends beyond x = 0.5, the cheap check only those beyond x = 0.8."""

    exact = True

    def __init__(self, si):
        super().__init__(si)
        self.full = self.pre = 0

    def checkMotion(self, s1, s2):  # noqa: N802 - OMPL's name
        self.full += 1
        return s2[0] <= 0.5

    def cheap_check(self, a, b) -> bool:
        self.pre += 1
        return b[0] <= 0.8


class CountingChecker(ob.StateValidityChecker):
    """Valid outside the disc of radius 0.2 at (0.5, 0.5); remembers every state asked."""

    def __init__(self, si):
        super().__init__(si)
        self.asked: list[tuple[float, float]] = []

    def isValid(self, state):  # noqa: N802 - OMPL's name
        self.asked.append((state[0], state[1]))
        return (state[0] - 0.5) ** 2 + (state[1] - 0.5) ** 2 > 0.04


def unit_square(validator_type=None):
    """The unit square's SpaceInformation, a :class:`CountingChecker`, and a motion validator
    of ``validator_type`` if given (set up)."""
    space = ob.RealVectorStateSpace(2)
    space.setBounds(0.0, 1.0)
    si = ob.SpaceInformation(space)
    checker = CountingChecker(si)
    _ALIVE.append(checker)
    si.setStateValidityChecker(checker)
    mv = None
    if validator_type is not None:
        mv = validator_type(si)
        _ALIVE.append(mv)
        si.setMotionValidator(mv)
    si.setup()
    return si, mv, checker


def space_information(validator: bool):
    return unit_square(CheapCheckValidator if validator else None)


def test_lazy_checks_cheap_then_full_once_each():
    si, mv, _ = space_information(validator=True)
    checks = motion_checks(si, lazy=True)
    assert checks.lazy and checks.kind == "whole-motion"
    # cuts decided by the sampling cheap check back off by one sample spacing
    assert checks.margin == si.getStateSpace().getLongestValidSegmentLength()
    a, b = np.array([0.1, 0.1]), np.array([0.7, 0.1])
    assert checks(a, b) and checks(b, a)  # cheap check, remembered both ways
    assert (mv.pre, mv.full) == (1, 0)
    assert not checks.full(a, b)  # the full check refuses it ...
    assert not checks(a, b)  # ... and the search never proposes it again
    assert (mv.pre, mv.full, checks.full_calls) == (1, 1, 1)


def test_eager_checks_are_the_full_check():
    si, mv, _ = space_information(validator=True)
    checks = motion_checks(si, lazy=False)
    a, b = np.array([0.1, 0.1]), np.array([0.7, 0.1])
    assert not checks(a, b) and not checks(b, a)  # remembered both ways
    assert (mv.pre, mv.full) == (1, 1)
    # OMPL's discrete validator, eager: shortcuts back off by one sample spacing, and every
    # question gets the denser check.
    si, _, checker = space_information(validator=False)
    checks = motion_checks(si, lazy=False)
    assert checks.kind == "discrete"
    assert checks.margin == si.getStateSpace().getLongestValidSegmentLength()
    assert checks(a, b) and checks.level(a, b) == FULL


def test_the_discrete_check_asks_the_validators_states_in_its_order():
    si, _, checker = space_information(validator=False)
    checks = motion_checks(si, lazy=True)
    a, b = np.array([0.1, 0.1]), np.array([0.9, 0.15])
    assert checks(a, b)
    ours = list(checker.asked)
    checker.asked.clear()
    sa, sb = si.allocState(), si.allocState()
    sa[0], sa[1], sb[0], sb[1] = *a, *b
    assert si.checkMotion(sa, sb)
    np.testing.assert_allclose(ours, checker.asked)  # the same states, the same order


def test_no_state_or_motion_is_checked_twice():
    si, _, checker = space_information(validator=False)
    checks = motion_checks(si, lazy=True)
    a, b, c = np.array([0.1, 0.1]), np.array([0.9, 0.15]), np.array([0.1, 0.9])
    checks.add_valid_state(a)
    assert checks(a, b) and checks(b, a) and checks.full(b, a) and checks.full(a, b)
    assert checks(a, c) and checks(c, a)
    n = si.getStateSpace().validSegmentCount
    sa, sb, sc = (si.allocState() for _ in range(3))
    sa[0], sa[1], sb[0], sb[1], sc[0], sc[1] = *a, *b, *c
    samples_ab, samples_ac = n(sa, sb), n(sa, sc)
    # each motion's cheap samples once, the full check only its denser samples, a known
    # end never again
    assert len(checker.asked) == FINE_DENSITY * samples_ab + samples_ac
    assert len(set(checker.asked)) == len(checker.asked)
    assert checks.validity_checks == len(checker.asked)
    assert (checks.cheap_calls, checks.full_calls) == (2, 1)
    assert checks.verification_cost(np.array([a, b])) == 1 + FINE_DENSITY * samples_ab


def test_a_blocked_motion_fails_early_and_stays_blocked():
    si, _, checker = space_information(validator=False)
    checks = motion_checks(si, lazy=True)
    a, b = np.array([0.1, 0.5]), np.array([0.9, 0.5])  # through the disc's middle
    assert not checks(a, b)
    asked = len(checker.asked)
    assert asked <= 3  # the end, then the middle: in the disc
    assert not checks(b, a) and not checks.full(a, b)
    assert len(checker.asked) == asked


def test_a_piece_of_a_checked_motion_is_known_and_its_new_end_checked_once():
    si, _, checker = space_information(validator=False)
    checks = motion_checks(si, lazy=True)
    a, b = np.array([0.1, 0.1]), np.array([0.9, 0.15])
    assert checks.full(a, b)
    before = len(checker.asked)
    mid = a + 0.3 * (b - a)
    checks.add_piece(a, mid, a, b)
    assert len(checker.asked) == before + 1  # only the piece's new end
    assert checks.level(a, mid) == FULL and checks(a, mid) and checks.full(a, mid)
    assert len(checker.asked) == before + 1
    # a piece of a motion only checked cheaply is cheap; its full check samples it all
    c = np.array([0.1, 0.9])
    assert checks(a, c)
    piece = a + 0.5 * (c - a)
    checks.add_piece(a, piece, a, c)
    assert checks.level(a, piece) == CHEAP and checks.full(a, piece)


class OldNamedValidator(CheapCheckValidator):
    """A user's validator written for the hooks' earlier names (``precheck``, ``check_fine``)."""

    cheap_check = None

    def precheck(self, a, b) -> bool:
        self.pre += 1
        return b[0] <= 0.8


def test_the_hooks_earlier_names_are_still_read():
    si, mv, _ = unit_square(OldNamedValidator)
    checks = motion_checks(si, lazy=True)
    assert checks.kind == "whole-motion"
    assert checks(np.array([0.1, 0.1]), np.array([0.7, 0.1])) and mv.pre == 1

    class ExactSegmentTest(ob.MotionValidator):
        def checkMotion(self, s1, s2):  # noqa: N802 - OMPL's name
            return True

        def check_fine(self, a, b) -> bool:
            return b[1] <= 0.5

    si_b, _, _ = unit_square(ExactSegmentTest)
    checks_b = motion_checks(si_b, lazy=True)
    assert checks_b.kind == "exact-segment"
    assert not checks_b.full(np.array([0.1, 0.9]), np.array([0.1, 0.8]))
