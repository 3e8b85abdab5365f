"""The first-solution protocol's wrapper, and its repair of AORRTC's lost direct path."""

from __future__ import annotations

import numpy as np
import ompl.base as ob
import ompl.geometric as og

from asdtrrt_ompl.ompl_bridge.convert import new_state, path_values
from asdtrrt_ompl.planners.first_solution import (
    FirstSolution,
    first_solution_planner,
    set_path_length_objective,
)


def plane(blocked: bool) -> og.SimpleSetup:
    """An empty 2-D plane, or one with a wall between start and goal."""
    space = ob.RealVectorStateSpace(2)
    space.setBounds(-10.0, 10.0)
    ss = og.SimpleSetup(space)
    ss.setStateValidityChecker(
        lambda s: not (blocked and -1.0 < s[0] < 1.0 and -5.0 < s[1] < 5.0))
    si = ss.getSpaceInformation()
    ss.setStartAndGoalStates(new_state(si, [-3.0, 0.0]), new_state(si, [3.0, 0.0]))
    set_path_length_objective(ss, float("inf"))
    return ss


def test_plain_aorrtc_loses_a_direct_path_which_the_wrapper_returns_checked():
    ss = plane(blocked=False)
    si = ss.getSpaceInformation()
    ss.setPlanner(og.AORRTC(si))
    # ompl 2.0.1's defect, as reproduced in docs/upstream-limitations.md: if this starts
    # passing, the upstream bug is fixed and the repair below no longer runs.
    assert ss.solve(2.0) == ob.PlannerStatus.INVALID_GOAL
    assert ss.getSolutionPath().length() == 0.0

    ss = plane(blocked=False)
    runner, how = first_solution_planner(og.AORRTC(ss.getSpaceInformation()), "AORRTC")
    assert how == "exact-solution termination condition"
    ss.setPlanner(runner)
    assert ss.solve(2.0) == ob.PlannerStatus.EXACT_SOLUTION
    path = path_values(ss.getSolutionPath(), 2)
    assert np.allclose(path, [[-3.0, 0.0], [3.0, 0.0]])
    assert runner.repaired == 1


def test_the_wrapper_leaves_a_real_search_alone():
    ss = plane(blocked=True)
    runner, _ = first_solution_planner(og.AORRTC(ss.getSpaceInformation()), "AORRTC")
    ss.setPlanner(runner)
    assert ss.solve(10.0) == ob.PlannerStatus.EXACT_SOLUTION
    path = path_values(ss.getSolutionPath(), 2)
    assert len(path) > 2 and runner.repaired == 0
    si = ss.getSpaceInformation()
    assert all(si.checkMotion(new_state(si, a), new_state(si, b))
               for a, b in zip(path[:-1], path[1:], strict=True))


def test_a_blocked_direct_motion_is_not_patched_in():
    """The repair runs only where the direct motion is valid: with a zero-length solution
    but a wall between the ends, the status stays INVALID_GOAL."""
    ss = plane(blocked=True)
    si = ss.getSpaceInformation()
    # (an AORRTC destroyed before its setup() segfaults in ompl 2.0.1; the repair is the
    # wrapper's, whatever it wraps)
    runner = FirstSolution(og.RRTConnect(si))
    ss.setPlanner(runner)
    ss.setup()
    pdef = ss.getProblemDefinition()
    goal = new_state(si, [3.0, 0.0])
    pdef.addSolutionPath(og.PathGeometric(si, goal, goal), False, 0.0, "AORRTC")
    assert not runner._direct_path_lost(pdef)
    assert pdef.getSolutionPath().length() == 0.0
