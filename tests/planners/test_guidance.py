"""AS-DTRRT's guidance without configuration and its clearance certificate.

With no ``environment`` given, AS-DTRRT probes the validity checker's ``clearance()`` and
guides by it where it is meaningful; an explicit environment wins; OMPL's default clearance
(0) and a Python checker without one give no guidance.  A clearance with a stated Lipschitz
bound also judges motions, exactly: no accepted segment clips an obstacle; without one the
returned paths are sampled four times as densely and still pass the exact audit here.
"""

from __future__ import annotations

import math

import numpy as np
import ompl.base as ob
import ompl.geometric as og
import ompl.util as ou
import pytest

from asdtrrt_ompl import ASDTRRT
from asdtrrt_ompl.planners.clearance import (
    ClearanceCertificate,
    ClearanceField,
    probe_clearance,
)
from asdtrrt_ompl.planners.environment import NoEnvironment, PointCloudEnvironment

ou.setLogLevel(ou.LOG_WARN)
_ALIVE: list = []  # Python checkers handed to C++ must outlive their setups
CENTRES = np.array([[0.5, 0.5], [0.25, 0.75], [0.75, 0.25]])
RADII = np.array([0.22, 0.1, 0.1])


def signed_distance(x) -> float:
    return float(np.min(np.linalg.norm(CENTRES - np.asarray(x), axis=1) - RADII))


class DiscChecker(ob.StateValidityChecker):
    """Valid outside the discs; ``clearance`` is ``scale`` times the signed distance, or the
    given function of the point."""

    def __init__(self, si, clearance=None):
        super().__init__(si)
        self._clearance = clearance or signed_distance

    def isValid(self, state):  # noqa: N802 - OMPL's name
        return signed_distance([state[0], state[1]]) > 0.0

    def clearance(self, state):
        return float(self._clearance([state[0], state[1]]))


class NoClearanceChecker(ob.StateValidityChecker):
    """A Python checker that does not override ``clearance()`` (OMPL's default: 0)."""

    def isValid(self, state):  # noqa: N802 - OMPL's name
        return signed_distance([state[0], state[1]]) > 0.0


def setup(checker_kind="sdf", clearance=None) -> og.SimpleSetup:
    space = ob.RealVectorStateSpace(2)
    space.setBounds(0.0, 1.0)
    ss = og.SimpleSetup(space)
    si = ss.getSpaceInformation()
    if checker_kind == "sdf":
        checker = DiscChecker(si, clearance)
    elif checker_kind == "python-no-clearance":
        checker = NoClearanceChecker(si)
    else:  # a plain function: OMPL wraps it in a C++ checker whose clearance() is 0
        checker = None
        ss.setStateValidityChecker(lambda s: signed_distance([s[0], s[1]]) > 0.0)
    if checker is not None:
        _ALIVE.append(checker)
        ss.setStateValidityChecker(checker)
    start, goal = space.allocState(), space.allocState()
    start[0], start[1], goal[0], goal[1] = 0.1, 0.1, 0.9, 0.9
    ss.setStartAndGoalStates(start, goal)
    return ss


def solve(ss: og.SimpleSetup, **params) -> ASDTRRT:
    planner = ASDTRRT(ss.getSpaceInformation(), seed=7, **params)
    ss.setPlanner(planner)
    assert ss.solve(5.0) == ob.PlannerStatus.EXACT_SOLUTION
    return planner


def test_a_meaningful_clearance_guides_by_default():
    planner = solve(setup("sdf"))
    # Guided: in full, or rationed where the measured (wall-clock) cost of clearance() says
    # it costs 8 isValid calls or more; that cost is the machine's, not the verdict's.
    assert planner.last_solve.environment_source in ("clearance", "clearance-rationed")
    c = planner.counters
    assert c["clearance guidance"] == 1.0 and c["environment queries"] > 0
    # without a stated Lipschitz bound it certifies nothing
    assert c["clearance certificate"] == 0.0 and c["clearance calls"] > 0
    assert 0.0 < c["clearance guidance share"] <= 1.0 and c["clearance cost ratio"] > 0.0
    # a signed distance in the state's own units is 1-Lipschitz: stated, it judges motions
    planner = solve(setup("sdf"), clearance_lipschitz=1.0)
    assert planner.counters["clearance certificate"] == 1.0


@pytest.mark.parametrize("kind", ["python-no-clearance", "ompl-function"])
def test_no_clearance_means_no_guidance(kind):
    planner = solve(setup(kind))
    assert planner.last_solve.environment_source == "none"
    assert planner.counters["clearance guidance"] == 0.0
    assert planner.counters["clearance certificate"] == 0.0


def test_an_explicit_environment_wins():
    cloud = np.concatenate([c + r * np.column_stack([np.cos(t), np.sin(t)])
                            for c, r in zip(CENTRES, RADII, strict=True)
                            for t in [np.linspace(0, 2 * math.pi, 40, endpoint=False)]])
    for env in (NoEnvironment(), PointCloudEnvironment(cloud, cell=0.1)):
        planner = solve(setup("sdf"), environment=env)
        assert planner.last_solve.environment_source == "given"
        assert planner.counters["clearance guidance"] == 0.0
    planner = solve(setup("sdf"), auto_environment=False)
    assert planner.last_solve.environment_source == "none"


def test_the_same_seed_gives_the_same_path_with_automatic_guidance():
    a, b = solve(setup("sdf")), solve(setup("sdf"))
    np.testing.assert_array_equal(a.last_solve.path, b.last_solve.path)


def test_the_probe_refutes_a_wrong_lipschitz_bound():
    def probe(clearance, lipschitz=1.0):
        ss = setup("sdf", clearance)
        si = ss.getSpaceInformation()
        si.setup()
        return probe_clearance(si, lipschitz)

    sdf = probe(None)
    assert sdf.meaningful and not sdf.lipschitz_refuted and sdf.reason == ""
    # twice the distance: a guide, but it over-states the room (not 1-Lipschitz) ...
    doubled = probe(lambda x: 2.0 * signed_distance(x))
    assert doubled.meaningful and doubled.lipschitz_refuted
    assert not probe(lambda x: 2.0 * signed_distance(x), lipschitz=2.0).lipschitz_refuted
    # positive inside the discs too: its sign disagrees with isValid
    to_centre = probe(lambda x: float(np.min(np.linalg.norm(CENTRES - np.asarray(x), axis=1))))
    assert to_centre.meaningful and to_centre.lipschitz_refuted
    # no bound stated: nothing to refute, and nothing certified either
    assert not probe(lambda x: 2.0 * signed_distance(x), lipschitz=0.0).lipschitz_refuted
    for constant in (lambda x: 0.0, lambda x: 1.0, lambda x: math.nan):
        assert not probe(constant).meaningful

    def unavailable(x):
        raise NotImplementedError("no clearance here")

    refused = probe(unavailable)  # a checker whose clearance() raises guides nothing...
    assert not refused.meaningful and "NotImplementedError" in refused.reason
    ss = setup("sdf", unavailable)  # ... and AS-DTRRT plans without guidance
    planner = ASDTRRT(ss.getSpaceInformation(), seed=3)
    ss.setPlanner(planner)
    assert ss.solve(5.0) == ob.PlannerStatus.EXACT_SOLUTION
    assert planner.last_solve.environment_source == "none"


def exact_segment_free(a, b) -> bool:
    d = b - a
    t = np.clip((CENTRES - a) @ d / float(d @ d), 0.0, 1.0)
    near = CENTRES - a - t[:, None] * d
    return bool(np.all(np.linalg.norm(near, axis=1) > RADII))


def test_the_clearance_certificate_never_accepts_a_clipping_segment():
    ss = setup("sdf")
    si = ss.getSpaceInformation()
    si.setup()
    check = ClearanceCertificate(ClearanceField(si), 0.01, density=4)
    rng = np.random.default_rng(5)
    accepted = 0
    for _ in range(400):
        a, b = rng.uniform(0.0, 1.0, 2), rng.uniform(0.0, 1.0, 2)
        if check(a, b):
            accepted += 1
            assert exact_segment_free(a, b)
    assert accepted > 20
    # a chord that dips 1e-6 into the big disc passes every sample the validator (and a
    # four times denser check) takes, but not the certificate
    y = 0.5 + 0.22 - 1e-6
    a, b = np.array([0.403, y]), np.array([0.6, y])
    assert not exact_segment_free(a, b)
    assert all(signed_distance(a + t * (b - a)) > 0 for t in np.linspace(0, 1, 81))
    assert not check(a, b)
    # and a segment with room to spare passes after a few calls
    before = check.calls
    assert check(np.array([0.05, 0.95]), np.array([0.05, 0.05]))
    assert check.calls - before < 10


def test_every_returned_path_passes_the_exact_audit():
    # without a bound the motions are sampled (4x as densely for what is returned), with
    # clearance_lipschitz = 1 they are covered by free balls: no returned segment clips
    for params in ({}, {"clearance_lipschitz": 1.0}):
        for seed in range(1, 11):
            ss = setup("sdf")
            planner = ASDTRRT(ss.getSpaceInformation(), seed=seed, **params)
            ss.setPlanner(planner)
            assert ss.solve(5.0) == ob.PlannerStatus.EXACT_SOLUTION
            path = planner.last_solve.path
            assert all(exact_segment_free(a, b) for a, b in zip(path[:-1], path[1:],
                                                                 strict=True)), (params, seed)
            assert planner.counters["check ratio"] >= 1.0
