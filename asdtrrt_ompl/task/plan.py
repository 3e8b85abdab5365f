"""The pipe-installation task (paper §3.2.2, §3.3, §4.1-4.2, Fig 19): plan every segment,
keep the pipe level, retime, re-check.

The task and its segments are listed in :mod:`asdtrrt_ompl.task.segments`; straight TCP
segments are made in :mod:`asdtrrt_ompl.task.straight`, planned ones in
:mod:`asdtrrt_ompl.task.planned`; :mod:`asdtrrt_ompl.task.retiming` retimes the joined path
and :mod:`asdtrrt_ompl.task.recheck` checks the result independently.  This module runs them
in order (:func:`plan_task`, :func:`run_task`) and holds the paper's target values.  The
``plan`` command (:mod:`asdtrrt_ompl.cli.plan`) writes the outputs through
:mod:`asdtrrt_ompl.outputs.plan_outputs`.

Determinism: stock planners draw from OMPL's global RNG, seeded once per process from the
seed (``ompl.util.RNG.setSeed`` works only before the first draw); the suite's planners get
a per-segment seed derived from the seed.
"""

from __future__ import annotations

import math
import re
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from asdtrrt_ompl.collision.world import World, build_world
from asdtrrt_ompl.errors import RetimingError, SegmentError
from asdtrrt_ompl.planners.seeding import derive_seed, restart_global_rng
from asdtrrt_ompl.problem.roadway import MM, Problem
from asdtrrt_ompl.task.planned import plan_segment
from asdtrrt_ompl.task.recheck import check_trajectory
from asdtrrt_ompl.task.retiming import retime_task, task_spans
from asdtrrt_ompl.task.segments import SegmentResult, ee_path_length, task_segments
from asdtrrt_ompl.task.straight import straight_segment
from asdtrrt_ompl.trajectory import Trajectory

#: Paper's values the targets compare with (Table 3 / §4.2).
PAPER_DURATION_S = 142.0
PAPER_EE_PATH_MM = 6280.0

#: Pipe tilt budget [rad] of the final trajectory (≤ 0.5°).
MAX_TILT = math.radians(0.5)


@dataclass(frozen=True, eq=False)
class TaskPlan:
    """The task's joined, retimed and checked trajectory."""

    trajectory: Trajectory
    segments: tuple[SegmentResult, ...]
    grasp_time_s: float
    v_limits: np.ndarray     # (2, 6): free phase, carried phase
    a_limits: np.ndarray
    retime: str
    checks: dict
    alternative: dict


@dataclass(frozen=True)
class TaskResult:
    """What ``studies.whole_task`` and ``plan_command`` read (see :func:`run_task`).

    Attributes
    ----------
    success : bool
    duration_s : float
        Duration of the final trajectory [s] (nan on failure).
    ee_path_length_mm : float
        TCP path length of the final trajectory [mm] (nan on failure).
    planning_time_s : float
        Sum of the planners' solve times over the planned segments [s].
    message : str
        Empty on success, else names the failed segment.
    failed_segment : str
        The stage that failed: a segment's name, ``key pose …``, ``retiming`` or
        ``re-check``.
    failed_status : str
        The planner's status when a planned segment failed (``Timeout``; ``Exact solution``
        for a path that does not join the segment's ends), else empty.
    wall_time_s : float
        Everything, retiming and checks included [s].
    plan : TaskPlan or None
    """

    success: bool
    duration_s: float
    ee_path_length_mm: float
    planning_time_s: float
    message: str = ""
    failed_segment: str = ""
    wall_time_s: float = 0.0
    plan: TaskPlan | None = field(default=None, repr=False, compare=False)
    failed_status: str = ""


def check_straight_lines(world: World) -> None:
    """Make every straight segment between its key poses now, before any planning: a line
    that cannot keep its clearance is refused at once (SegmentError naming it, the pair
    that comes closest and what it needs), not after the planned segments."""
    for name, kind, a, b, attached in task_segments(world):
        if kind == "straight":
            straight_segment(world, name, world.q(a), world.q(b), attached)


def plan_task(world: World, config, seed: int, time_limit: float, retime: str = "toppra",
              report: Callable[[str], None] | None = None,
              measure_clearance: bool = True) -> TaskPlan:
    """Plan every segment, retime, certify, re-check.  Raises SegmentError naming a failed
    segment (the straight lines are made first: :func:`check_straight_lines`).  Without
    ``measure_clearance`` the re-check measures no clearance
    (:func:`~asdtrrt_ompl.task.recheck.check_trajectory`)."""
    check_straight_lines(world)
    segments = []
    q_prev = None
    for index, (name, kind, a, b, attached) in enumerate(task_segments(world)):
        t0 = time.perf_counter()
        q_start = world.q(a) if q_prev is None else q_prev
        q_goal = world.q(b)
        if kind == "straight":
            W = straight_segment(world, name, q_start, q_goal, attached)
            res = SegmentResult(name, kind, attached, W, 0.0, time.perf_counter() - t0,
                                {"waypoints": int(len(W))})
        else:
            res = plan_segment(world, name, q_start, q_goal, attached, config,
                               derive_seed(seed, "task segment", index), time_limit)
        res.info["ee_path_length_mm"] = ee_path_length(world.robot, res.waypoints) / MM
        segments.append(res)
        q_prev = res.waypoints[-1]
        if report is not None:
            extra = (f", planner {res.planning_time_s:.2f} s, {res.info['states_raw']} -> "
                     f"{res.info['states_simplified']} states" if kind == "planned" else "")
            report(f"segment {name} ({kind}, pipe {'attached' if attached else 'free'}): "
                   f"{len(res.waypoints)} waypoints{extra}, "
                   f"{res.info['ee_path_length_mm']:.0f} mm TCP, {res.wall_time_s:.2f} s")
    if report is not None:
        report(f"retiming ({retime}) and proving the trajectory keeps its clearance")
    try:
        traj, t_grasp, vl, al, info = retime_task(world, segments, retime, report)
    except RetimingError as exc:
        raise SegmentError("retiming", str(exc)) from None
    checks = check_trajectory(world, traj, t_grasp, vl, al, task_spans(world, segments, traj),
                              measure_clearance)
    checks.update({k: v for k, v in info.items() if k != "alternative"})
    if report is not None and measure_clearance:
        at = checks["min_clearance_at"]
        report(f"retimed ({retime}): {traj.duration:.2f} s, tilt "
               f"{checks['max_pipe_tilt_deg']:.3f} deg, ratios v {checks['max_velocity_ratio']:.4f}"
               f" a {checks['max_acceleration_ratio']:.4f}, "
               f"{'clearance kept' if checks['collision_free'] else 'CLEARANCE VIOLATED'}; "
               f"least clearance {checks['min_clearance_m'] / MM:.1f} mm ({at['body']} - "
               f"{at['obstacle']} at {at['time_s']:.2f} s), self "
               f"{checks['min_self_clearance_m'] / MM:.1f} mm")
    return TaskPlan(traj, tuple(segments), t_grasp, vl, al, retime, checks,
                    info.get("alternative", {}))


def run_task(problem: Problem, config, seed: int, time_limit: float | None = None,
             retime: str = "toppra", report: Callable[[str], None] | None = None,
             measure_clearance: bool = True) -> TaskResult:
    """The whole task with one planner configuration (the code path of ``plan_command``).

    Parameters
    ----------
    problem : Problem
    config : PlannerConfig (or anything with ``planner``, ``display_name``, ``make(si, **kw)``)
    seed : int
        Seeds the planners (per segment) and restarts OMPL's global RNG
        (:func:`~asdtrrt_ompl.planners.seeding.restart_global_rng`), so a run repeats
        exactly whatever the process ran before it.
    time_limit : float, optional
        Per planned segment [s]; default the problem's benchmark time limit.
    retime : ``"toppra"`` | ``"quintic"``
    measure_clearance : bool
        Measure the trajectory's least clearances (:func:`plan_task`).
    """
    t0 = time.perf_counter()
    # OMPL's global RNG (stock planners draw from it) takes seeds in 1..2**31-2.
    restart_global_rng(int(seed) % (2**31 - 2) + 1)
    limit = problem.benchmark.time_limit if time_limit is None else float(time_limit)
    try:
        world = build_world(problem).require_key_poses()
        plan = plan_task(world, config, seed, limit, retime, report, measure_clearance)
    except SegmentError as exc:
        status = re.search(r"\(status: ([^)]*)\)", str(exc))
        return TaskResult(False, math.nan, math.nan, 0.0, str(exc), exc.segment,
                          time.perf_counter() - t0, failed_status=status[1] if status else "")
    planning = sum(s.planning_time_s for s in plan.segments)
    ok = plan.checks["collision_free"] and plan.checks["max_pipe_tilt_deg"] <= math.degrees(
        MAX_TILT) + 1e-9
    message = "" if ok else "the final trajectory failed the dense re-check"
    return TaskResult(ok, plan.trajectory.duration, plan.checks["ee_path_length_mm"], planning,
                      message, "" if ok else "re-check", time.perf_counter() - t0, plan)


def find_planner_config(name: str, directory: Path | None = None):
    """The planner file whose display name is ``name`` (else a bare config of that planner)."""
    from asdtrrt_ompl.planners.configs import (
        PlannerConfig,
        default_planner_dir,
        load_planner_configs,
    )

    directory = directory or default_planner_dir()
    if directory.is_dir():
        for c in load_planner_configs(directory):
            if c.display_name == name:
                return c
        for c in load_planner_configs(directory):
            if c.planner == name and c.display_name == c.planner:
                return c
    return PlannerConfig(display_name=name, planner=name)


__all__ = ["MAX_TILT", "PAPER_DURATION_S", "PAPER_EE_PATH_MM", "TaskPlan", "TaskResult",
           "find_planner_config", "plan_task", "run_task"]
