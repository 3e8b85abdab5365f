"""The roadway benchmark's experiments: the transport and the approach queries.

* ``roadway-transport``: a2 → d with the pipe attached, in the reduced carrying space
  (the flip to face the wall happens on the way; f is not visited);
* ``roadway-approach``: home → a1, free arm, 6-D joint space.

Every planner's solution gets the same path metrics: its TCP path length (mapped to joints,
dense FK) and its TOPP-RA duration (derated limits for the transport; without the collision
re-check/repair of the task, which only lengthens corners slightly).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from asdtrrt_ompl.collision.checker import CollisionChecker
from asdtrrt_ompl.collision.safety import clearances_of
from asdtrrt_ompl.collision.world import World, build_world
from asdtrrt_ompl.ompl_bridge.convert import path_values
from asdtrrt_ompl.problem.roadway import MM, Problem
from asdtrrt_ompl.task.experiment import Experiment
from asdtrrt_ompl.task.planned import (
    SegmentSetup,
    densify_carried,
    make_segment_setup,
    planner_params_for,
)
from asdtrrt_ompl.task.segments import ee_path_length
from asdtrrt_ompl.trajectory import retime_toppra

__all__ = ["roadway_experiments", "safety_settings"]


def safety_settings(problem: Problem) -> dict[str, str]:
    """The safety every run of the problem's experiments keeps, as the benchmark records it
    in each planner's settings."""
    safety = problem.safety
    return {"safety clearance mm": f"{safety.clearance / MM:g}",
            "self clearance mm": f"{safety.self_clearance / MM:g}",
            "pipe swing deg": f"{math.degrees(safety.pipe_swing):g}",
            "pipe swing allowance mm": f"{clearances_of(problem).pipe_allowance / MM:.3f}"}


def _experiment(world_of: Callable[[], World], name: str, a: str, b: str, attached: bool,
                description: str, settings: dict[str, str]):
    # The SegmentSetup behind every SimpleSetup handed out, keyed by the setup's id: the
    # benchmark passes that same object back to path_metrics.  The SegmentSetup holds its
    # setup, so an id is never reused while its entry exists.
    made: dict[int, SegmentSetup] = {}

    def make_setup():
        world = world_of()
        seg = make_segment_setup(world, name, world.q(a), world.q(b), attached)
        made[id(seg.setup)] = seg
        return seg.setup

    env_seg: list = []

    def planner_params(planner: str) -> dict:
        world = world_of()
        seg = None
        if attached:
            if not env_seg:
                env_seg.append(make_segment_setup(world, name, world.q(a), world.q(b), True))
            seg = env_seg[0]
        return planner_params_for(world, planner, seg, attached)

    def path_metrics(setup, path) -> dict:
        world = world_of()
        seg = made.get(id(setup))
        if seg is None:
            raise ValueError(f"roadway-{name}: path_metrics needs a setup made by make_setup")
        S = path_values(path, len(seg.start))
        if attached:
            W = densify_carried(world, name, seg.carry, S, certify=False)
        else:
            W = S
        robot = world.robot
        dense = _dense_polyline(W, world.checker(attached))
        mass = world.problem.pipe.mass if attached else 0.0
        traj = retime_toppra(W, robot.velocity_limits(mass), robot.acceleration_limits(mass))
        return {"ee path length mm REAL": ee_path_length(robot, dense) / MM,
                "trajectory duration REAL": traj.duration}

    return Experiment(name=f"roadway-{name}", make_setup=make_setup,
                      planner_params=planner_params, path_metrics=path_metrics,
                      description=description, settings=settings)


def _dense_polyline(W: np.ndarray, checker: CollisionChecker, step: float = 0.005) -> np.ndarray:
    """The joint polyline resampled so that no point moves more than ``step`` per chord."""
    out = [W[0]]
    for a, b in zip(W[:-1], W[1:], strict=True):
        n = max(1, math.ceil(checker.reach_bound(b - a) / step))
        out.extend(a + (b - a) * t for t in np.linspace(0, 1, n + 1)[1:])
    return np.array(out)


def roadway_experiments(problem: Problem) -> list:
    """The benchmark's roadway experiments.

    * ``roadway-transport``: a2 → d with the pipe attached, in the reduced carrying space
      (the flip to face the wall happens on the way; f is not visited);
    * ``roadway-approach``: home → a1, free arm, 6-D joint space.

    ``path_metrics`` gives every planner's solution its TCP path length (mapped to joints,
    dense FK) and its TOPP-RA duration (derated limits for the transport; without the
    collision re-check/repair of the task, which only lengthens corners slightly).  Every
    checker keeps the problem's safety section (:func:`safety_settings`, recorded with
    every run).
    """
    def world_of() -> World:
        # A key pose without a configuration fails here, as a KeyPoseError naming it.
        return build_world(problem).require_key_poses()

    settings = safety_settings(problem)
    return [
        _experiment(world_of, "transport", "a2", "d", True,
                    "pipe attached, a2 -> d in the reduced space (theta1, theta2, d3, phi)",
                    settings),
        _experiment(world_of, "approach", "home", "a1", False,
                    "free arm, home -> a1 in the 6-D joint space", settings),
    ]
