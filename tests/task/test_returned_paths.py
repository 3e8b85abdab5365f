"""Whatever AS-DTRRT returns has passed the strongest validator the problem has.

Lazy certification decides most motions with a cheap cheap check; the returned path must still
be fully certified.  Every returned path of a few roadway runs (lazy and eager) is re-checked
here with a fresh checker — the swept certificate of each motion and a dense collision
check of its mapped samples — and on the 2-D map and the generic benchmark's worlds, whose
validators sample motions, every returned path is re-checked with the exact segment test (no
motion slips between samples past an obstacle).
"""

from __future__ import annotations

import numpy as np
import ompl.base as ob
import ompl.geometric as og
import pytest

from asdtrrt_ompl.collision.carry import CarrySpace, WristBranch
from asdtrrt_ompl.collision.checker import CollisionChecker
from asdtrrt_ompl.ompl_bridge.convert import path_values
from asdtrrt_ompl.planners.asdtrrt import ASDTRRT
from asdtrrt_ompl.planners.cuts import shorten
from asdtrrt_ompl.problem.plane2d import Plane2DGeometry, load_plane2d
from asdtrrt_ompl.task.circles2d import clipping_segments
from asdtrrt_ompl.task.generic_worlds import FAMILY_SPECS, family_rng
from asdtrrt_ompl.task.plane2d import plane2d_experiment
from asdtrrt_ompl.task.roadway import roadway_experiments


@pytest.fixture(scope="module")
def experiments(roadway_problem):
    return {e.name: e for e in roadway_experiments(roadway_problem)}


def solve(experiment, seed: int, lazy: bool) -> np.ndarray:
    ss = experiment.make_setup()
    params = experiment.planner_params("ASDTRRT")
    planner = ASDTRRT(ss.getSpaceInformation(), seed=seed, lazy=lazy, **params)
    ss.setPlanner(planner)
    status = ss.solve(ob.timedPlannerTerminationCondition(60.0))
    assert status == ob.PlannerStatus.EXACT_SOLUTION, status
    return path_values(ss.getSolutionPath(), ss.getSpaceInformation().getStateDimension())


@pytest.mark.slow
@pytest.mark.parametrize("lazy,seed", [(True, 101), (True, 102), (False, 103)])
def test_returned_transport_paths_pass_a_fresh_swept_check(roadway_world, experiments, lazy,
                                                           seed):
    world = roadway_world
    path = solve(experiments["roadway-transport"], seed, lazy)
    fresh = CollisionChecker(world.robot, world.scene, pipe_attached=True)
    carry = CarrySpace(world.robot, world.carry_axis, WristBranch.of(world.q("a2")))
    assert np.allclose(path[0], carry.q_to_state(world.q("a2")))
    for a, b in zip(path[:-1], path[1:], strict=True):
        assert carry.check_motion(fresh, a, b), "a returned motion fails the swept certificate"
        samples = carry.motion_samples(a, b, step=0.0025)
        assert samples is not None
        assert all(fresh.is_valid(q) for q in samples), "a returned motion collides"


@pytest.mark.parametrize("lazy,seed", [(True, 201), (False, 202)])
def test_returned_approach_paths_pass_a_fresh_swept_check(roadway_world, experiments, lazy,
                                                          seed):
    world = roadway_world
    path = solve(experiments["roadway-approach"], seed, lazy)
    fresh = CollisionChecker(world.robot, world.scene, pipe_attached=False)
    for a, b in zip(path[:-1], path[1:], strict=True):
        assert fresh.check_motion(a, b), "a returned motion fails the swept certificate"
        n = max(2, int(np.ceil(fresh.reach_bound(b - a) / 0.005)))
        assert all(fresh.is_valid(a + t * (b - a)) for t in np.linspace(0.0, 1.0, n))


def test_plane2d_paths_do_not_slip_between_the_validators_samples(plane2d_path):
    problem = load_plane2d(plane2d_path)
    geometry = Plane2DGeometry(problem)
    experiment = plane2d_experiment(problem)
    for seed in range(1, 16):
        ss = experiment.make_setup()
        planner = ASDTRRT(ss.getSpaceInformation(), seed=seed,
                          **experiment.planner_params("ASDTRRT"))
        ss.setPlanner(planner)
        assert ss.solve(5.0) == ob.PlannerStatus.EXACT_SOLUTION
        path = path_values(ss.getSolutionPath(), 2)
        # every returned motion, tree edges included, passed the exact segment test
        for a, b in zip(path[:-1], path[1:], strict=True):
            assert geometry.segment_free(a, b), f"seed {seed}: a motion enters an obstacle"


@pytest.mark.parametrize("family", ["circles2d", "boxes4d", "boxes7d"])
def test_generic_world_paths_pass_the_exact_segment_test(family):
    """OMPL's discrete validator samples motions; a user's checker with a signed-distance
    clearance, stated 1-Lipschitz (a point robot), lets AS-DTRRT judge them exactly: no
    returned segment clips an obstacle, and the same holds for ``shorten`` on another
    planner's path when it is given the same bound."""
    spec = FAMILY_SPECS[family]
    worlds = [spec.draw(family_rng(11, family)) for _ in range(2)]
    for k, world in enumerate(worlds):
        experiment = spec.experiment(world, f"{family}-{k}")
        for seed in (1, 2, 3):
            ss = experiment.make_setup()
            si = ss.getSpaceInformation()
            planner = ASDTRRT(si, seed=seed, clearance_lipschitz=1.0)
            ss.setPlanner(planner)
            assert ss.solve(10.0) == ob.PlannerStatus.EXACT_SOLUTION
            assert planner.counters["clearance certificate"] == 1.0
            path = path_values(ss.getSolutionPath(), si.getStateDimension())
            assert clipping_segments(world.segment_free, path) == 0, f"{family} {k} {seed}"
        ss = experiment.make_setup()
        si = ss.getSpaceInformation()
        ss.setPlanner(og.RRTConnect(si))
        assert ss.solve(10.0) == ob.PlannerStatus.EXACT_SOLUTION
        dim = si.getStateDimension()
        raw = path_values(ss.getSolutionPath(), dim)
        edges = {(tuple(a), tuple(b)) for a, b in zip(raw[:-1], raw[1:], strict=True)}
        cut = path_values(shorten(si, ss.getSolutionPath(), clearance_lipschitz=1.0), dim)
        for a, b in zip(cut[:-1], cut[1:], strict=True):
            if (tuple(a), tuple(b)) not in edges:  # RRTConnect's own edges are its business
                assert world.segment_free(a, b), f"{family} {k}: a shortcut clips"
