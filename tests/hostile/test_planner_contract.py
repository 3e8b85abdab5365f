"""The planner contract on problems a hostile user would pose, in the style of OMPL's own
planner tests: every Python planner of the registry must answer as OMPL's RRTConnect does
(the same status, at once), plan the problem it was given, and refuse a space it cannot
sample at construction.

A case is a function that builds the problem; the comparison with RRTConnect, not a status
written down per case, is what makes any new form of "a bad problem answered late or
wrongly" fail here.
"""

from __future__ import annotations

import functools
import math
import time

import numpy as np
import ompl.base as ob
import ompl.geometric as og
import ompl.util as ou
import pytest

from asdtrrt_ompl.errors import PlannerParamError
from asdtrrt_ompl.planners.base import PythonPlanner
from asdtrrt_ompl.planners.registry import (
    _resolve,
    make_planner,
    planner_names,
    stock_planner_classes,
)

ou.setLogLevel(ou.LOG_NONE)

#: Limit of a solve that must end at once; "at once" is well under it.
LIMIT = 5.0
AT_ONCE = 1.5
EXACT = str(ob.PlannerStatus(ob.PlannerStatus.EXACT_SOLUTION))
CRASH = str(ob.PlannerStatus(ob.PlannerStatus.CRASH))


def _python_planners() -> list[str]:
    """Every registry planner built on the shared base (ours and any plugin's)."""
    stock = stock_planner_classes()
    names = []
    for name in planner_names():
        if name in stock:
            continue
        try:
            _, factory = _resolve(name)
        except Exception:  # noqa: BLE001 - a plugin that cannot load is not tested here
            continue
        if isinstance(factory, type) and issubclass(factory, PythonPlanner):
            names.append(name)
    return names


def _space_info(low=(0.0, 0.0), high=(1.0, 1.0)) -> ob.SpaceInformation:
    space = ob.RealVectorStateSpace(len(low))
    bounds = ob.RealVectorBounds(len(low))
    for k, (lo, hi) in enumerate(zip(low, high, strict=True)):
        bounds.setLow(k, lo)
        bounds.setHigh(k, hi)
    space.setBounds(bounds)
    si = ob.SpaceInformation(space)
    # A wall x in [0.45, 0.55] with a gap at y > 0.8.
    si.setStateValidityChecker(lambda s: not (0.45 <= s[0] <= 0.55 and s[1] <= 0.8))
    si.setStateValidityCheckingResolution(0.002)
    si.setup()
    return si


def _state(si, values):
    s = si.allocState()
    for k, v in enumerate(values):
        s[k] = v
    return s


def _problem(si, starts, goal) -> ob.ProblemDefinition:
    pdef = ob.ProblemDefinition(si)
    for values in starts:
        pdef.addStartState(_state(si, values))
    pdef.setGoal(goal)
    return pdef


def _goal_state(si, values):
    goal = ob.GoalState(si)
    goal.setState(_state(si, values))
    return goal


def _goal_states(si, *many):
    goal = ob.GoalStates(si)
    for values in many:
        goal.addState(_state(si, values))
    return goal


class _Region(ob.GoalRegion):
    """A goal region OMPL cannot sample (no sampleGoal)."""

    def __init__(self, si):
        super().__init__(si)
        self.setThreshold(0.05)

    def distanceGoal(self, state):  # noqa: N802 - OMPL's name
        return math.hypot(state[0] - 0.9, state[1] - 0.1)


BAD_PROBLEMS = {
    "goal in an obstacle": lambda si: _problem(si, [(0.1, 0.1)], _goal_state(si, (0.5, 0.1))),
    "goal out of bounds": lambda si: _problem(si, [(0.1, 0.1)], _goal_state(si, (1.5, 0.5))),
    "every goal state bad": lambda si: _problem(
        si, [(0.1, 0.1)], _goal_states(si, (0.5, 0.2), (2.0, 0.1), (0.9, -1.0))),
    "start in an obstacle": lambda si: _problem(si, [(0.5, 0.1)], _goal_state(si, (0.9, 0.1))),
    "start out of bounds": lambda si: _problem(si, [(-0.5, 0.1)], _goal_state(si, (0.9, 0.1))),
    "goal region not sampleable": lambda si: _problem(si, [(0.1, 0.1)], _Region(si)),
}


#: Problems where RRTConnect itself is wrong: a NaN state passes OMPL's bound and validity
#: checks (every comparison with NaN is false), so RRTConnect "solves" them exactly.
NAN_PROBLEMS = {
    "goal at NaN": (lambda si: _problem(si, [(0.1, 0.1)], _goal_state(si, (math.nan, 0.5))),
                    ob.PlannerStatus.INVALID_GOAL),
    "start at NaN": (lambda si: _problem(si, [(math.nan, 0.1)], _goal_state(si, (0.9, 0.1))),
                     ob.PlannerStatus.INVALID_START),
    "every goal state NaN or bad": (lambda si: _problem(
        si, [(0.1, 0.1)], _goal_states(si, (math.nan, 0.2), (0.5, 0.5))),
        ob.PlannerStatus.INVALID_GOAL),
}


def _solve(name: str, pdef_of, limit: float = LIMIT):
    si = _space_info()
    pdef = pdef_of(si)
    planner = make_planner(name, si) if name != "RRTConnect" else og.RRTConnect(si)
    planner.setProblemDefinition(pdef)
    planner.setup()
    t0 = time.perf_counter()
    status = planner.solve(ob.timedPlannerTerminationCondition(limit))
    return str(status), time.perf_counter() - t0, pdef


PLANNERS = _python_planners()


def test_the_registry_offers_our_planners():
    assert {"ASDTRRT", "BiTRRT"} <= set(PLANNERS)


@functools.cache
def _rrtconnect(case: str) -> str:
    # RRTConnect itself may take its whole limit to say so: a short one is enough here.
    return _solve("RRTConnect", BAD_PROBLEMS[case], limit=1.0)[0]


@pytest.mark.slow
@pytest.mark.parametrize("case", sorted(BAD_PROBLEMS))
@pytest.mark.parametrize("name", PLANNERS)
def test_bad_problems_answered_as_rrtconnect_at_once(name, case):
    expected = _rrtconnect(case)
    status, elapsed, pdef = _solve(name, BAD_PROBLEMS[case])
    assert status == expected, f"{name} on {case}: {status}, RRTConnect {expected}"
    assert elapsed < AT_ONCE, f"{name} on {case}: {elapsed:.2f} s for {status}"
    assert not pdef.hasSolution()


@pytest.mark.slow
@pytest.mark.parametrize("case", sorted(NAN_PROBLEMS))
@pytest.mark.parametrize("name", PLANNERS)
def test_nan_states_refused_at_once(name, case):
    pdef_of, expected = NAN_PROBLEMS[case]
    status, elapsed, pdef = _solve(name, pdef_of)
    assert status == str(ob.PlannerStatus(expected)), f"{name} on {case}: {status}"
    assert elapsed < AT_ONCE and not pdef.hasSolution()


@pytest.mark.parametrize("name", PLANNERS)
def test_one_good_goal_among_bad_ones_is_planned_to(name):
    status, _, pdef = _solve(name, lambda si: _problem(
        si, [(0.1, 0.1)], _goal_states(si, (0.5, 0.2), (3.0, 3.0), (0.9, 0.1))), limit=10.0)
    assert status == EXACT, f"{name}: {status}"
    end = _ends(pdef)[1]
    assert np.allclose(end, (0.9, 0.1))


def _ends(pdef) -> tuple[np.ndarray, np.ndarray]:
    path = pdef.getSolutionPath()
    first, last = path.getState(0), path.getState(path.getStateCount() - 1)
    return np.array([first[0], first[1]]), np.array([last[0], last[1]])


@pytest.mark.parametrize("name", PLANNERS)
def test_several_starts_one_bad(name):
    status, _, pdef = _solve(name, lambda si: _problem(
        si, [(0.5, 0.1), (0.1, 0.9), (-1.0, 0.0)], _goal_state(si, (0.9, 0.1))), limit=10.0)
    assert status == EXACT, f"{name}: {status}"
    assert np.allclose(_ends(pdef)[0], (0.1, 0.9))


@pytest.mark.parametrize("name", PLANNERS)
def test_a_new_problem_definition_without_clear_is_planned(name):
    si = _space_info()
    planner = make_planner(name, si, seed=7)
    first = _problem(si, [(0.1, 0.1)], _goal_state(si, (0.9, 0.1)))
    planner.setProblemDefinition(first)
    assert str(planner.solve(10.0)) == EXACT
    second = _problem(si, [(0.2, 0.95)], _goal_state(si, (0.8, 0.5)))
    planner.setProblemDefinition(second)  # no clear()
    assert str(planner.solve(10.0)) == EXACT, name
    start, end = _ends(second)
    assert np.allclose(start, (0.2, 0.95)) and np.allclose(end, (0.8, 0.5)), \
        f"{name} answered the new problem with {start} -> {end}"
    path = second.getSolutionPath()
    for i in range(path.getStateCount() - 1):
        assert si.checkMotion(path.getState(i), path.getState(i + 1))


@pytest.mark.parametrize("name", PLANNERS)
def test_an_expired_condition_returns_at_once(name):
    si = _space_info()
    planner = make_planner(name, si, seed=1)
    planner.setProblemDefinition(_problem(si, [(0.1, 0.1)], _goal_state(si, (0.9, 0.1))))
    t0 = time.perf_counter()
    status = planner.solve(ob.PlannerTerminationCondition(lambda: True))
    assert time.perf_counter() - t0 < AT_ONCE
    assert str(status) != CRASH, planner.last_error


@pytest.mark.parametrize("bad", [(-math.inf, 1.0), (0.0, math.inf), (math.nan, 1.0),
                                 (-math.inf, math.inf)])
@pytest.mark.parametrize("name", PLANNERS)
def test_an_unbounded_space_is_refused_at_construction(name, bad):
    space = ob.RealVectorStateSpace(3)
    bounds = ob.RealVectorBounds(3)
    bounds.setLow(0.0)
    bounds.setHigh(1.0)
    bounds.setLow(1, bad[0])
    bounds.setHigh(1, bad[1])
    space.setBounds(bounds)
    si = ob.SpaceInformation(space)
    si.setStateValidityChecker(lambda s: True)
    with pytest.raises(PlannerParamError) as info:
        make_planner(name, si)
    text = str(info.value)
    assert "\n" not in text and "dimension 1" in text and "bound" in text, text
    assert "range" not in text  # not a parameter the user never set


@pytest.mark.parametrize("name", PLANNERS)
def test_bounds_made_infinite_after_construction_are_a_crash_with_the_reason(name):
    si = _space_info()
    planner = make_planner(name, si)
    planner.setProblemDefinition(_problem(si, [(0.1, 0.1)], _goal_state(si, (0.9, 0.1))))
    bounds = ob.RealVectorBounds(2)
    bounds.setLow(0.0)
    bounds.setHigh(1.0)
    bounds.setHigh(0, math.inf)
    si.getStateSpace().setBounds(bounds)
    status = planner.solve(1.0)
    assert str(status) == CRASH
    assert "dimension 0" in planner.last_error


@pytest.mark.parametrize("name", PLANNERS)
def test_a_space_without_dimensions_is_refused_at_construction(name):
    si = ob.SpaceInformation(ob.RealVectorStateSpace(0))
    with pytest.raises(PlannerParamError, match="at least one dimension"):
        make_planner(name, si)
