"""clearance() on an arm: a workspace distance guides, it certifies nothing without a bound.

A 2-link planar arm (links of 1 m, joints in radians) among discs; its checker's
``clearance()`` is the true workspace distance of the links to the discs, in metres: what an
OMPL user writes.  It is not 1-Lipschitz in joint radians, so a motion that stays inside the
joint-space ball of radius ``clearance(q0)`` can end in collision: such a motion must be
refused.  The probe's verdict is a function of the problem, not of the planner's seed, and
``auto_environment=False`` asks ``clearance()`` nothing.
"""

from __future__ import annotations

import math

import numpy as np
import ompl.base as ob
import ompl.geometric as og
import ompl.util as ou

from asdtrrt_ompl import ASDTRRT
from asdtrrt_ompl.planners.clearance import probe_clearance
from asdtrrt_ompl.planners.motion_checks import motion_checks

ou.setLogLevel(ou.LOG_ERROR)
_ALIVE: list = []
LINKS = (1.0, 1.0)
DISCS = np.array([[1.2, 0.9, 0.25], [-0.8, 1.3, 0.3], [0.4, -1.4, 0.3]])  # x, y, radius


def _segment_distance(p, q, c) -> float:
    d = q - p
    t = float(np.clip((c - p) @ d / float(d @ d), 0.0, 1.0))
    return float(np.linalg.norm(p + t * d - c))


def arm_distance(q) -> float:
    """Signed workspace distance of the two links to the nearest disc, metres."""
    elbow = LINKS[0] * np.array([math.cos(q[0]), math.sin(q[0])])
    hand = elbow + LINKS[1] * np.array([math.cos(q[0] + q[1]), math.sin(q[0] + q[1])])
    base = np.zeros(2)
    return min(min(_segment_distance(base, elbow, d[:2]), _segment_distance(elbow, hand, d[:2]))
               - d[2] for d in DISCS)


class ArmChecker(ob.StateValidityChecker):
    def __init__(self, si):
        super().__init__(si)
        self.clearance_calls = 0

    def isValid(self, state):  # noqa: N802 - OMPL's name
        return bool(arm_distance((state[0], state[1])) > 0.0)

    def clearance(self, state):
        self.clearance_calls += 1
        return float(arm_distance((state[0], state[1])))


def arm_setup():
    space = ob.RealVectorStateSpace(2)
    space.setBounds(-math.pi, math.pi)
    ss = og.SimpleSetup(space)
    checker = ArmChecker(ss.getSpaceInformation())
    _ALIVE.append(checker)
    ss.setStateValidityChecker(checker)
    start, goal = space.allocState(), space.allocState()
    start[0], start[1], goal[0], goal[1] = -2.6, 0.4, 0.1, 2.0
    ss.setStartAndGoalStates(start, goal)
    ss.getSpaceInformation().setup()
    return ss, checker


def _free_ball_counterexample():
    """q0 free and q1 in collision with |q1 - q0| < clearance(q0)."""
    rng = np.random.default_rng(0)
    for _ in range(20000):
        q0 = rng.uniform(-math.pi, math.pi, 2)
        c = arm_distance(q0)
        if c <= 0.05:
            continue
        u = rng.normal(size=2)
        q1 = q0 + 0.95 * c * u / np.linalg.norm(u)
        if arm_distance(q1) < 0.0:
            return q0, q1
    raise AssertionError("no counterexample found")


def test_a_motion_inside_the_joint_space_free_ball_that_ends_in_collision_is_refused():
    ss, _ = arm_setup()
    si = ss.getSpaceInformation()
    q0, q1 = _free_ball_counterexample()
    assert np.linalg.norm(q1 - q0) < arm_distance(q0) and arm_distance(q1) < 0.0
    # what AS-DTRRT wires by default: the clearance guides, the motion is sampled
    planner = ASDTRRT(si, seed=1)
    ss.setPlanner(planner)
    assert ss.solve(10.0) == ob.PlannerStatus.EXACT_SOLUTION
    assert planner.last_solve.environment_source.startswith("clearance")
    assert planner.counters["clearance certificate"] == 0.0
    checks = motion_checks(si, lazy=True, probe=probe_clearance(si))
    assert checks.kind == "discrete"
    assert not checks(q0, q1) and not checks.full(q0, q1)
    # a true bound (a point of the arm moves at most 2 (l1 + l2) |dq| per joint-space
    # metre) certifies soundly, and refuses the motion too
    bounded = motion_checks(si, lazy=True, probe=probe_clearance(si, 4.0),
                            clearance_lipschitz=4.0)
    assert bounded.kind == "clearance-certificate"
    assert not bounded(q0, q1)


def test_the_probe_verdict_is_the_same_for_every_planner_seed():
    verdicts = set()
    for seed in range(1, 51):
        ss, _ = arm_setup()
        planner = ASDTRRT(ss.getSpaceInformation(), seed=seed, clearance_lipschitz=1.0,
                          max_iterations=1)
        ss.setPlanner(planner)
        ss.solve(1.0)
        # Whether guidance is then rationed depends on the measured (wall-clock) cost of
        # clearance() against isValid, not on the probe's verdict, so it is left out here.
        source = planner.last_solve.environment_source.removesuffix("-rationed")
        verdicts.add((source, planner.counters["clearance certificate"]))
    # one verdict: the clearance guides, and the wrong bound (1 m per radian) is refuted
    assert verdicts == {("clearance", 0.0)}


def test_auto_environment_off_asks_clearance_nothing():
    ss, checker = arm_setup()
    planner = ASDTRRT(ss.getSpaceInformation(), seed=3, auto_environment=False)
    ss.setPlanner(planner)
    assert ss.solve(10.0) == ob.PlannerStatus.EXACT_SOLUTION
    assert checker.clearance_calls == 0
    assert planner.last_solve.environment_source == "none"
    assert planner.counters["clearance calls"] == 0.0
