"""The motion checks one solve or one shortening uses (planners.visibility), wired once."""

from __future__ import annotations

import numpy as np
import ompl.base as ob

from asdtrrt_ompl.planners.clearance import probe_clearance
from asdtrrt_ompl.planners.visibility import LazyMotionMemo, motion_visibility

_ALIVE: list = []  # Python validators handed to C++ must outlive their setups


class PrecheckValidator(ob.MotionValidator):
    """Whole-motion validator (``exact``) with a cheap ``precheck``: the full check refuses
    every motion that ends beyond x = 0.5, the pre-check only those beyond x = 0.8."""

    exact = True

    def __init__(self, si):
        super().__init__(si)
        self.full = self.pre = 0

    def checkMotion(self, s1, s2):  # noqa: N802 - OMPL's name
        self.full += 1
        return s2[0] <= 0.5

    def precheck(self, a, b) -> bool:
        self.pre += 1
        return b[0] <= 0.8


def space_information(validator: bool) -> tuple[ob.SpaceInformation, PrecheckValidator | None]:
    space = ob.RealVectorStateSpace(2)
    space.setBounds(0.0, 1.0)
    si = ob.SpaceInformation(space)
    si.setStateValidityChecker(lambda s: True)
    mv = None
    if validator:
        mv = PrecheckValidator(si)
        _ALIVE.append(mv)
        si.setMotionValidator(mv)
    si.setup()
    return si, mv


def test_lazy_visibility_prechecks_and_certifies_once():
    si, mv = space_information(validator=True)
    checks = motion_visibility(si, lazy=True)
    assert checks.lazy and isinstance(checks.visible, LazyMotionMemo)
    assert checks.margin == 0.0 and checks.fine is None  # a whole-motion validator
    a, b = np.array([0.1, 0.1]), np.array([0.7, 0.1])
    assert checks.visible(a, b) and checks.visible(b, a)  # pre-check, remembered both ways
    assert (mv.pre, mv.full) == (1, 0)
    assert not checks.visible.certify(a, b)  # the full check refuses it ...
    assert not checks.visible(a, b)  # ... and the search never proposes it again
    assert (mv.pre, mv.full, checks.certified.calls) == (1, 1, 1)


def test_eager_visibility_is_the_full_check():
    si, mv = space_information(validator=True)
    checks = motion_visibility(si, lazy=False)
    assert not checks.lazy and checks.visible is checks.certified
    a, b = np.array([0.1, 0.1]), np.array([0.7, 0.1])
    assert not checks.visible(a, b) and not checks.visible(b, a)  # remembered both ways
    assert (mv.pre, mv.full) == (0, 1)
    # OMPL's discrete validator, eager: shortcuts back off by one sample spacing and get the
    # denser check.
    si, _ = space_information(validator=False)
    checks = motion_visibility(si, lazy=False)
    assert not checks.lazy
    assert checks.margin == si.getStateSpace().getLongestValidSegmentLength()
    assert checks.fine is not None and checks.fine(a, b)


def test_lazy_visibility_under_a_sampling_validator_certifies_with_the_dense_check():
    # OMPL's discrete validator and a checker without clearance(): the search and the
    # cutting ask the validator's samples, the returned motions also get the dense check.
    si, _ = space_information(validator=False)
    checks = motion_visibility(si, lazy=True, clearance=lambda: probe_clearance(si, 1))
    assert checks.lazy and checks.advancement is None and checks.fine is None
    assert not checks.clearance.meaningful
    assert checks.margin == si.getStateSpace().getLongestValidSegmentLength()
    a, b = np.array([0.1, 0.1]), np.array([0.7, 0.1])
    assert checks.visible(a, b) and checks.certified.calls == 0
    assert checks.visible.certify(a, b) and checks.certified.calls == 1
