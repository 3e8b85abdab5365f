"""One contract, every planner the registry offers (as OMPL's own planner test harness does).

Each planner, stock or ours, on the same small 2-D problem with a wall between start and
goal: set up, solve (an exact, valid path from start to goal), clear, solve again, solve
again without clear, stop within a time limit on an impossible problem, accept a time
limit in seconds.  Our planners also: refuse bad parameters and unsupported spaces at
construction, plan without ``setup()`` and without a set-up SpaceInformation, repeat a run
exactly from a seed, and turn an exception into a CRASH status.
"""

from __future__ import annotations

import math

import numpy as np
import ompl.base as ob
import ompl.geometric as og
import ompl.util as ou
import pytest
from counted_stop import CountedStop

from asdtrrt_ompl.errors import PlannerParamError
from asdtrrt_ompl.planners.registry import make_planner, planner_names

ou.setLogLevel(ou.LOG_ERROR)

OURS = ("ASDTRRT", "BiTRRT")
# AORRTC (ompl 2.0.1) segfaults when one instance solves a second time (after a timeout and
# clear(), or after a solution without clear()): it gets one solve per instance here, as in
# the benchmark, which gives every run a fresh planner (docs/ompl-2.0.1-notes.md).
ONE_SOLVE_PER_INSTANCE = {"AORRTC"}
# A wall x in [0.45, 0.55] with a gap at y > 0.8.
WALL = (0.45, 0.55, 0.8)


def free(x: float, y: float) -> bool:
    return not (WALL[0] <= x <= WALL[1] and y <= WALL[2])


def setup(goal=(0.9, 0.1), *, impossible: bool = False, set_up: bool = True) -> og.SimpleSetup:
    space = ob.RealVectorStateSpace(2)
    bounds = ob.RealVectorBounds(2)
    bounds.setLow(0.0)
    bounds.setHigh(1.0)
    space.setBounds(bounds)
    ss = og.SimpleSetup(space)
    if impossible:
        ss.setStateValidityChecker(lambda s: s[0] < WALL[0])  # the goal side is unreachable
    else:
        ss.setStateValidityChecker(lambda s: free(s[0], s[1]))
    si = ss.getSpaceInformation()
    si.setStateValidityCheckingResolution(0.002)
    start, g = space.allocState(), space.allocState()
    start[0], start[1] = 0.1, 0.1
    g[0], g[1] = goal
    ss.setStartAndGoalStates(start, g)
    ss.setOptimizationObjective(ob.PathLengthOptimizationObjective(si))
    ss.getOptimizationObjective().setCostThreshold(ob.Cost(math.inf))
    if set_up:
        si.setup()
    return ss


def assert_valid_solution(ss: og.SimpleSetup, name: str) -> None:
    """Start to goal, every state valid and every motion accepted by the validator.

    (The validator's guarantee, which is all a stock planner gives: OMPL's discrete
    validator samples motions, so a path may graze the wall between its samples.)
    """
    si = ss.getSpaceInformation()
    path = ss.getSolutionPath()
    n = path.getStateCount()
    assert n >= 2, name
    pts = np.array([[path.getState(i)[k] for k in range(2)] for i in range(n)])
    assert np.allclose(pts[0], [0.1, 0.1]) and np.allclose(pts[-1], [0.9, 0.1]), name
    for i in range(n):
        assert si.isValid(path.getState(i)), f"{name}: state {i} is invalid"
    for i in range(n - 1):
        assert si.checkMotion(path.getState(i), path.getState(i + 1)), \
            f"{name}: motion {i} is invalid"


def every_planner() -> list[str]:
    return planner_names()


@pytest.mark.slow
@pytest.mark.parametrize("name", every_planner())
def test_solve_clear_resolve(name):
    ss = setup()
    planner = make_planner(name, ss.getSpaceInformation())
    ss.setPlanner(planner)
    ss.setup()
    for round_ in range(1 if name in ONE_SOLVE_PER_INSTANCE else 2):
        status = ss.solve(10.0)
        assert ss.haveExactSolutionPath(), f"{name} round {round_}: {status}"
        assert_valid_solution(ss, name)
        ss.clear()
    if name in ONE_SOLVE_PER_INSTANCE:
        return
    # A second solve without clear(): OMPL planners continue (or plan again).
    ss.solve(10.0)
    ss.solve(10.0)
    assert ss.haveExactSolutionPath(), name
    assert_valid_solution(ss, name)


@pytest.mark.parametrize("name", every_planner())
def test_termination_condition_honoured_on_an_impossible_problem(name):
    """Counted, not timed: the planner stops soon after its condition turns true (ours
    return at once: no goal state is valid; OMPL's wait for one until the condition)."""
    ss = setup(impossible=True)
    planner = make_planner(name, ss.getSpaceInformation())
    ss.setPlanner(planner)
    ss.setup()
    stop = CountedStop(after=300)
    ss.solve(stop.ptc)
    assert not ss.haveExactSolutionPath(), name
    assert stop.asked_after_stop <= 10, f"{name} asked {stop.asked_after_stop} more times"


@pytest.mark.parametrize("name", OURS)
def test_ours_solve_in_seconds_and_without_setup(name):
    # No setup() of the planner and no si.setup(): the planner sets itself (and the space
    # information) up, as OMPL's planners do, and still returns only valid paths.
    ss = setup(set_up=False)
    si = ss.getSpaceInformation()
    planner = make_planner(name, si, seed=5)
    planner.setProblemDefinition(ss.getProblemDefinition())
    status = planner.solve(10.0)  # seconds, not a termination condition
    assert status == ob.PlannerStatus.EXACT_SOLUTION, f"{name}: {status}"
    assert_valid_solution(ss, name)


@pytest.mark.parametrize("name", OURS)
def test_ours_repeat_a_solve_from_a_seed(name):
    paths = []
    for _ in range(2):
        ss = setup()
        planner = make_planner(name, ss.getSpaceInformation(), seed=123)
        ss.setPlanner(planner)
        ss.solve(10.0)
        path = ss.getSolutionPath()
        paths.append([[path.getState(i)[k] for k in range(2)]
                      for i in range(path.getStateCount())])
    assert paths[0] == paths[1], name


@pytest.mark.parametrize("name", OURS)
def test_ours_refuse_bad_parameters_and_spaces_at_construction(name):
    si = setup().getSpaceInformation()
    bad = {"ASDTRRT": [{"step_size": math.nan}, {"alpha": math.nan}, {"shrink": 2.0},
                       {"lazy": "maybe"}, {"no_such_parameter": 1}],
           "BiTRRT": [{"range": math.nan}, {"init_temperature": 0.0},
                      {"frontier_node_ratio": -1.0}, {"no_such_parameter": 1}]}[name]
    for params in bad:
        with pytest.raises(PlannerParamError) as info:
            make_planner(name, si, **params)
        assert "\n" not in str(info.value)
    for space in (ob.SE2StateSpace(), ob.SE3StateSpace()):
        with pytest.raises(PlannerParamError, match="RealVectorStateSpace"):
            make_planner(name, ob.SpaceInformation(space))


@pytest.mark.parametrize("name", OURS)
def test_ours_turn_an_exception_into_crash(name):
    def boom(state):
        raise RuntimeError("checker exploded")

    ss = setup()
    si = ss.getSpaceInformation()
    planner = make_planner(name, si, seed=3)
    ss.setPlanner(planner)
    ss.setup()
    # Swap in a raising checker after setup: the planner must report CRASH, not raise.
    class Raising(ob.StateValidityChecker):
        def isValid(self, state):  # noqa: N802 - OMPL's name
            return boom(state)

    checker = Raising(si)
    si.setStateValidityChecker(checker)
    si.setMotionValidator(_Raising(si))
    status = planner.solve(ob.timedPlannerTerminationCondition(1.0))
    assert status == ob.PlannerStatus.CRASH, f"{name}: {status}"
    assert "checker exploded" in planner.last_error


class _Raising(ob.MotionValidator):
    def checkMotion(self, s1, s2):  # noqa: N802 - OMPL's name
        raise RuntimeError("checker exploded")
