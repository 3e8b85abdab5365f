"""A world indexes its point cloud once: every checker, segment and run shares the index.

The five checkers of a world share one leaf cloud (the OcTree's leaf centres and their
KD-tree); AS-DTRRT's obstacle points (the cloud plus the primitives' surface samples) are
built once per pipe state and every environment of the world reads them, answering exactly
as an environment that builds its own.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial import cKDTree

from asdtrrt_ompl.collision.guidance import BOX_CELL, BoxCounts, GuidancePoints
from asdtrrt_ompl.collision.world import CHECKERS
from asdtrrt_ompl.planners.arm_environment import ArmEnvironment
from asdtrrt_ompl.task.planned import make_environment, make_segment_setup


def test_checkers_share_one_leaf_cloud(roadway_world):
    clouds = {id(roadway_world.checker_named(n).bounds.cloud) for n in CHECKERS}
    assert len(clouds) == 1
    assert not roadway_world.free.bounds.cloud.voxels.flags.writeable


def test_guidance_points_are_built_once_per_world_and_pipe_state(roadway_world):
    world = roadway_world
    held, free = world.guidance(True), world.guidance(False)
    assert world.guidance(True) is held and world.guidance(False) is free
    assert held is not free and held.pipe_attached and not free.pipe_attached
    assert not held.points.flags.writeable
    # The grasp pipe is an obstacle only until it is held.
    assert len(free.points) > len(held.points)
    seg = make_segment_setup(world, "a2-f", world.q("a2"), world.q("f"), True)
    for _ in range(2):
        env = make_environment(world, True, seg)
        assert env.obstacles is held and env.points is held.points
    assert make_environment(world, False, None).obstacles is free


def test_shared_points_answer_as_an_own_build(roadway_world):
    world = roadway_world
    shared = ArmEnvironment(world.robot, world.scene, False, length_scale=world.lever_arm,
                            obstacles=world.guidance(False))
    own = ArmEnvironment(world.robot, world.scene, False, length_scale=world.lever_arm)
    assert own.obstacles is not shared.obstacles
    np.testing.assert_array_equal(own.points, shared.points)
    step = world.step
    for name in ("home", "a1", "c1"):
        f1, n1 = shared.query(world.q(name), 0.25, 0.5 * step, 2 * step)
        f2, n2 = own.query(world.q(name), 0.25, 0.5 * step, 2 * step)
        np.testing.assert_array_equal(f1, f2)
        assert n1 == n2


def test_points_of_the_other_pipe_state_are_refused(roadway_world):
    world = roadway_world
    with pytest.raises(ValueError, match="indexed with the pipe free"):
        ArmEnvironment(world.robot, world.scene, True, length_scale=world.lever_arm,
                       obstacles=world.guidance(False))


def test_box_counts_say_exactly_whether_a_ball_may_hold_a_point():
    rng = np.random.Generator(np.random.PCG64(3))
    points = rng.uniform(-1.0, 1.0, (2000, 3)) * [2.0, 1.0, 0.5]
    boxes = BoxCounts(points, BOX_CELL)
    centres = rng.uniform(-2.5, 2.5, (500, 3))
    radii = rng.uniform(0.0, 0.3, 500)
    tree = cKDTree(points)
    truly = np.array([bool(tree.query_ball_point(c, r)) for c, r in zip(centres, radii,
                                                                       strict=True)])
    maybe = boxes.any_within(centres, radii)
    # "None" is exact: a ball with a point inside is never said to be empty.
    assert not np.any(truly & ~maybe)
    assert maybe.sum() < len(maybe)


def test_guidance_points_of_a_scene_without_cloud(roadway_world):
    from asdtrrt_ompl.model.scene import Scene

    scene = Scene.build(roadway_world.scene.objects, np.zeros((0, 3)), 0.0)
    points = GuidancePoints.build(scene, False)
    assert len(points.points) > 0 and points.tree.n == len(points.points)


def test_every_benchmark_run_of_a_worker_shares_the_points(roadway_problem):
    # A worker process rebuilds its experiment once and asks for each run's planner
    # parameters: every run's environment reads the same indexed points.
    from asdtrrt_ompl.task.roadway import roadway_experiments

    for experiment in roadway_experiments(roadway_problem):
        first = experiment.planner_params("ASDTRRT")["environment"]
        second = experiment.planner_params("ASDTRRT")["environment"]
        assert first is not second and first.obstacles is second.obstacles
