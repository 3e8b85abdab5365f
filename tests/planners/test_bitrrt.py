"""The Python BiTRRT: solves box problems, honours the OMPL contract, and finds low-cost paths."""

from __future__ import annotations

import math

import numpy as np
import ompl.base as ob
import ompl.geometric as og
import ompl.tools as ot
import ompl.util as ou
import pytest
from counted_stop import assert_stops_searching

from asdtrrt_ompl.planners.bitrrt import PARAM_DEFAULTS, BiTRRT, MechanicalWorkObjective

ou.setLogLevel(ou.LOG_WARN)

EXACT = ob.PlannerStatus.EXACT_SOLUTION


# -- problems -----------------------------------------------------------------------------
def unit_space(dim: int) -> ob.RealVectorStateSpace:
    space = ob.RealVectorStateSpace(dim)
    bounds = ob.RealVectorBounds(dim)
    bounds.setLow(0.0)
    bounds.setHigh(1.0)
    space.setBounds(bounds)
    return space


# Axis-aligned boxes (low, high) over the first two coordinates; other coordinates are free.
# A wall across x0 = 0.5 with a window at x1 > 0.75, and a block in front of the goal.
BOXES = [((0.45, 0.0), (0.55, 0.75)), ((0.7, 0.25), (0.8, 0.6))]


def in_boxes(s, boxes=BOXES) -> bool:
    return any(lo[0] < s[0] < hi[0] and lo[1] < s[1] < hi[1] for lo, hi in boxes)


def box_setup(dim: int, boxes=BOXES) -> tuple[og.SimpleSetup, list[float], list[float]]:
    """SimpleSetup over [0, 1]^dim with the boxes as obstacles; start left, goal right."""
    space = unit_space(dim)
    ss = og.SimpleSetup(space)
    ss.setStateValidityChecker(lambda s: not in_boxes(s, boxes))
    start_v = [0.1, 0.3] + [0.5] * (dim - 2)
    goal_v = [0.9, 0.3] + [0.5] * (dim - 2)
    start, goal = space.allocState(), space.allocState()
    for i in range(dim):
        start[i], goal[i] = start_v[i], goal_v[i]
    ss.setStartAndGoalStates(start, goal)
    return ss, start_v, goal_v


def path_values(path, dim: int) -> np.ndarray:
    return np.array([[path.getState(i)[k] for k in range(dim)]
                     for i in range(path.getStateCount())])


def assert_valid_solution(ss, start_v, goal_v) -> None:
    si = ss.getSpaceInformation()
    path = ss.getSolutionPath()
    pts = path_values(path, si.getStateDimension())
    np.testing.assert_allclose(pts[0], start_v)
    np.testing.assert_allclose(pts[-1], goal_v)
    for i in range(path.getStateCount() - 1):
        assert si.checkMotion(path.getState(i), path.getState(i + 1))
    assert not any(in_boxes(p) for p in pts)


# -- solving --------------------------------------------------------------------------------
@pytest.mark.parametrize("dim", [2, 3, 6])
def test_solves_box_problem_in_simple_setup(dim):
    ss, start_v, goal_v = box_setup(dim)
    planner = BiTRRT(ss.getSpaceInformation(), seed=7)
    ss.setPlanner(planner)
    assert ss.solve(10.0) == EXACT
    assert ss.haveExactSolutionPath()
    assert_valid_solution(ss, start_v, goal_v)
    c = planner.counters
    assert c["iterations"] > 0 and c["collision checks"] > 0
    assert c["start tree size"] >= 1 and c["goal tree size"] >= 1
    # Every added node passed the expansion control as frontier or non-frontier.
    added = c["start tree size"] + c["goal tree size"] - 2
    assert c["frontier nodes"] + c["nonfrontier nodes"] == added
    # No objective: mechanical work over a constant cost, so no transition ever fails.
    assert c["transition test failures"] == 0


@pytest.mark.parametrize("dim", [2, 3, 6])
def test_solves_box_problem_in_benchmark(dim):
    ss, _, _ = box_setup(dim)
    bench = ot.Benchmark(ss, f"bitrrt-{dim}d")
    bench.addPlanner(BiTRRT(ss.getSpaceInformation(), seed=3))
    req = ot.Request()
    req.maxTime = 10.0
    req.runCount = 2
    req.displayProgress = False
    bench.benchmark(req)
    exp = bench.getRecordedExperimentData()
    assert exp.planners[0].name == "geometric_BiTRRT"
    runs = exp.planners[0].runs
    assert len(runs) == 2
    for run in runs:
        assert run["solved BOOLEAN"] == "1"
        assert int(run["status ENUM"]) == EXACT.value
        assert float(run["solution length REAL"]) >= 0.8  # at least the start-goal distance


def test_goal_states_region_with_several_goals():
    ss, start_v, _ = box_setup(2)
    si = ss.getSpaceInformation()
    goals = ob.GoalStates(si)
    for x, y in [(0.9, 0.9), (0.95, 0.1)]:
        g = si.allocState()
        g[0], g[1] = x, y
        goals.addState(g)
    ss.setGoal(goals)
    ss.setPlanner(BiTRRT(si, seed=2))
    assert ss.solve(10.0) == EXACT
    end = path_values(ss.getSolutionPath(), 2)[-1]
    assert min(np.hypot(*(end - np.array(g))) for g in [(0.9, 0.9), (0.95, 0.1)]) < 1e-9


def test_honours_ptc_on_unsolvable_problem():
    # The goal is sealed inside a box: no solution exists.
    seal = [((0.8, 0.2), (1.0, 0.22)), ((0.8, 0.38), (1.0, 0.4)), ((0.8, 0.2), (0.82, 0.4))]
    ss, _, _ = box_setup(2, boxes=seal)
    assert_stops_searching(ss, BiTRRT(ss.getSpaceInformation(), seed=1))


def test_same_seed_same_path_other_seed_other_path():
    def run(seed):
        ss, _, _ = box_setup(3)
        ss.setPlanner(BiTRRT(ss.getSpaceInformation(), seed=seed))
        assert ss.solve(10.0) == EXACT
        return path_values(ss.getSolutionPath(), 3)

    first, again, other = run(11), run(11), run(12)
    assert np.array_equal(first, again)
    assert first.shape != other.shape or not np.allclose(first, other)


def test_exception_in_validity_checker_becomes_crash():
    ss, _, _ = box_setup(2)
    si = ss.getSpaceInformation()

    class Broken(ob.StateValidityChecker):
        def isValid(self, s):  # noqa: N802 - OMPL's name
            raise RuntimeError("checker exploded")

    ss.setStateValidityChecker(Broken(si))
    planner = BiTRRT(si, seed=1)
    ss.setPlanner(planner)
    assert ss.solve(1.0) == ob.PlannerStatus.CRASH
    assert "checker exploded" in planner.last_error
    assert planner.counters["crashed"] == 1.0


def test_uses_the_space_information_motion_validator():
    ss, _, _ = box_setup(2)
    si = ss.getSpaceInformation()

    class Counting(ob.MotionValidator):
        calls = 0

        def checkMotion(self, s1, s2):  # noqa: N802 - OMPL's name
            Counting.calls += 1
            n = 20  # dense enough for these boxes at BiTRRT's step
            return all(not in_boxes([s1[0] + (s2[0] - s1[0]) * k / n,
                                     s1[1] + (s2[1] - s1[1]) * k / n]) for k in range(n + 1))

    validator = Counting(si)
    si.setMotionValidator(validator)
    planner = BiTRRT(si, seed=4)
    ss.setPlanner(planner)
    assert ss.solve(10.0) == EXACT
    assert Counting.calls > 0
    assert Counting.calls <= planner.counters["collision checks"]


def test_rejects_a_non_real_vector_space():
    with pytest.raises(TypeError, match="RealVectorStateSpace"):
        BiTRRT(ob.SpaceInformation(ob.SO2StateSpace()))


# -- parameters -----------------------------------------------------------------------------
def test_parameter_defaults_equal_ompl():
    # OMPL's BiTRRT documentation / constructor: these names and values.
    ompl_defaults = {"range": 0.0, "temp_change_factor": 0.1, "init_temperature": 100.0,
                     "frontier_threshold": 0.0, "frontier_node_ratio": 0.1,
                     "cost_threshold": math.inf}
    assert PARAM_DEFAULTS == ompl_defaults
    space = unit_space(4)
    si = ob.SpaceInformation(space)
    si.setStateValidityChecker(lambda s: True)
    si.setup()
    planner = BiTRRT(si)
    assert planner.getName() == "BiTRRT"
    assert planner.parameter_values() == ompl_defaults
    planner.setup()
    extent = si.getMaximumExtent()  # 2.0 for the unit 4-cube
    assert planner.range == pytest.approx(0.035 * extent)
    assert planner.frontier_threshold == pytest.approx(0.01 * extent)
    assert planner.connection_range == pytest.approx(
        10 * space.getLongestValidSegmentLength())
    assert planner.temperature == 100.0


def test_explicit_parameters_are_kept_and_checked():
    si = ob.SpaceInformation(unit_space(2))
    si.setStateValidityChecker(lambda s: True)
    si.setup()
    planner = BiTRRT(si, range=0.2, frontier_threshold=0.05, init_temperature=5.0)
    planner.setup()
    assert (planner.range, planner.frontier_threshold, planner.temperature) == (0.2, 0.05, 5.0)
    with pytest.raises(ValueError, match="init_temperature"):
        BiTRRT(si, init_temperature=0.0)
    with pytest.raises(TypeError):
        BiTRRT(si, temperature=3.0)


# -- the point of T-RRT: low-cost paths on a cost map ------------------------------------------
def hill(x: float, y: float) -> float:
    """A cost map: 1 everywhere plus a tall bump sitting on the straight start-goal line."""
    return 1.0 + 10.0 * math.exp(-((x - 0.5) ** 2 + (y - 0.45) ** 2) / (2 * 0.15 ** 2))


class HillIntegral(ob.OptimizationObjective):
    """Integral of the hill cost along a motion (trapezoid rule on 8 pieces).

    Derived from ``OptimizationObjective`` with ``motionCost`` defined in Python, because
    C++ ignores Python overrides on a ``StateCostIntegralObjective`` subclass (ompl 2.0.1),
    so ``PathGeometric.cost`` would silently return the path length.
    """

    def __init__(self, si):
        super().__init__(si)
        self._si_ref = si

    def stateCost(self, s):  # noqa: N802 - OMPL's name
        return ob.Cost(hill(s[0], s[1]))

    def motionCost(self, s1, s2):  # noqa: N802 - OMPL's name
        n = 8
        t = np.linspace(0.0, 1.0, n + 1)
        cs = [hill(s1[0] + (s2[0] - s1[0]) * k, s1[1] + (s2[1] - s1[1]) * k) for k in t]
        return ob.Cost(self._si_ref.distance(s1, s2) / n * (sum(cs) - 0.5 * (cs[0] + cs[-1])))


def hill_setup(objective_cls):
    # Two posts at the edges so the problem has obstacles, but the hill is the dominant
    # feature: a cost-blind planner goes straight over it.
    posts = [((0.45, 0.9), (0.55, 1.0)), ((0.45, 0.0), (0.55, 0.05))]
    ss, _, _ = box_setup(2, boxes=posts)
    start, goal = ss.getSpaceInformation().allocState(), ss.getSpaceInformation().allocState()
    start[0], start[1], goal[0], goal[1] = 0.1, 0.45, 0.9, 0.45
    ss.setStartAndGoalStates(start, goal)
    objective = objective_cls(ss.getSpaceInformation())
    ss.setOptimizationObjective(objective)
    return ss, objective


def median_cost(make_planner, objective_cls, seeds) -> float:
    costs = []
    for seed in seeds:
        ss, objective = hill_setup(objective_cls)
        ss.setPlanner(make_planner(ss.getSpaceInformation(), seed))
        assert ss.solve(10.0) == EXACT
        costs.append(ss.getSolutionPath().cost(objective).value())
    return float(np.median(costs))


@pytest.mark.parametrize("objective_cls", [
    HillIntegral,
    lambda si: MechanicalWorkObjective(si, state_cost=lambda s: hill(s[0], s[1])),
], ids=["integral", "mechanical-work"])
def test_lower_cost_paths_than_rrtconnect_on_a_cost_map(objective_cls):
    seeds = range(1, 8)
    bitrrt = median_cost(lambda si, seed: BiTRRT(si, seed=seed), objective_cls, seeds)
    # RRTConnect draws from OMPL's global RNG: seven different runs.
    connect = median_cost(lambda si, seed: og.RRTConnect(si), objective_cls, seeds)
    assert bitrrt < 0.7 * connect, (bitrrt, connect)


def test_a_flat_objective_makes_it_cost_blind():
    """The control for the test above: the cost map, not luck, makes BiTRRT's paths cheap.

    With a constant state cost (what BiTRRT uses without an objective) every motion is flat,
    every transition passes, and the same seeds give paths as costly as a cost-blind planner's.
    """
    guided, blind = [], []
    for seed in range(1, 8):
        for flat, out in ((False, guided), (True, blind)):
            ss, hill_cost = hill_setup(HillIntegral)
            if flat:
                ss.setOptimizationObjective(MechanicalWorkObjective(ss.getSpaceInformation()))
            planner = BiTRRT(ss.getSpaceInformation(), seed=seed)
            ss.setPlanner(planner)
            assert ss.solve(10.0) == EXACT
            out.append(ss.getSolutionPath().cost(hill_cost).value())
            if flat:
                assert planner.counters["transition test failures"] == 0
    assert np.median(guided) < 0.7 * np.median(blind), (guided, blind)
