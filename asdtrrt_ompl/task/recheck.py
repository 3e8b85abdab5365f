"""The independent dense re-check of the task's final trajectory, and its measured clearances.

The final trajectory is sampled every :data:`RECHECK_DT` (5 ms): every sample is checked with
its segment's checker (state validity: every pair keeps its required distance; both phases'
checkers at the grasp instant), the pipe tilt on carried samples; limit ratios every
:data:`RATIO_DT`.  Clearances are measured with exact distances
(:func:`~asdtrrt_ompl.collision.nearest.least_clearances`, the pairs of the segment's checker
that are not exempt) every :data:`CLEARANCE_DT` and, around the least of them, every
:data:`REFINE_DT` within one :data:`CLEARANCE_DT` either side: ``min_clearance_m`` (robot
and pipe to the environment: every obstacle but the grasp pipe, the vehicle, the shell and
the point cloud), where it occurs, and ``min_self_clearance_m`` (between arm bodies, and
between the arm and a pipe).  The certificate proves these distances are kept everywhere;
these are what the trajectory actually keeps, at the samples.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from asdtrrt_ompl.collision.carry import pipe_tilt_batch
from asdtrrt_ompl.collision.nearest import PairClearance, least_clearances
from asdtrrt_ompl.collision.world import World
from asdtrrt_ompl.problem.roadway import MM
from asdtrrt_ompl.task.segments import ee_path_length
from asdtrrt_ompl.trajectory import Trajectory, limit_ratios

#: Sampling steps [s] of the final checks.
RECHECK_DT = 0.005
RATIO_DT = 0.002
CLEARANCE_DT = 0.02
#: Sampling step [s] around the least measured clearance.
REFINE_DT = 0.0005


def _checkers_at(t: float, spans) -> list:
    """The checkers of the spans (name, start, end, checker) that hold time ``t``."""
    return [c for _, a, b, c in spans if a - 1e-9 <= t <= b + 1e-9]


def _least(traj: Trajectory, times: np.ndarray, spans):
    """Per time: the least environment and arm/pipe clearance over the checkers at it."""
    q, _, _ = traj.sample(times)
    out = []
    hints: dict[int, tuple[str, str]] = {}       # per checker, the last nearest env pair
    for t, qi in zip(times, q, strict=True):
        env = arm = None
        for checker in _checkers_at(float(t), spans):
            found = least_clearances(checker, qi, hints.get(id(checker)))
            if found.environment is not None and found.environment.obstacle != "point_cloud":
                hints[id(checker)] = (found.environment.body, found.environment.obstacle)
            if found.environment is not None and (env is None or found.environment.distance
                                                  < env.distance):
                env = found.environment
            if found.arm_and_pipe is not None and (arm is None or found.arm_and_pipe.distance
                                                   < arm.distance):
                arm = found.arm_and_pipe
        out.append((float(t), env, arm))
    return out


def _minimum(rows, which: int) -> tuple[float, PairClearance | None]:
    best_t, best = 0.0, None
    for row in rows:
        p = row[which]
        if p is not None and (best is None or p.distance < best.distance):
            best_t, best = row[0], p
    return best_t, best


def _refined_minimum(traj: Trajectory, spans, rows, which: int):
    """The least clearance of kind ``which`` (1 environment, 2 arm/pipe), refined around the
    least sample."""
    t, best = _minimum(rows, which)
    if best is None:
        return t, best
    T = traj.duration
    around = np.arange(max(0.0, t - CLEARANCE_DT), min(T, t + CLEARANCE_DT) + 1e-12, REFINE_DT)
    t2, best2 = _minimum(_least(traj, around, spans), which)
    return (t2, best2) if best2 is not None and best2.distance < best.distance else (t, best)


def check_trajectory(world: World, traj: Trajectory, grasp_time: float,
                     v_limits: np.ndarray, a_limits: np.ndarray,
                     spans: Sequence[tuple[str, float, float, object]],
                     measure_clearance: bool = True) -> dict:
    """Independent dense re-check of the final trajectory (module docstring).

    ``spans`` are (segment name, start, end, checker) covering ``[0, T]``.  Without
    ``measure_clearance`` the exact distances are not measured (``min_clearance_m`` and
    ``min_self_clearance_m`` are NaN, their places None): the check itself, every sample
    against every pair's required distance, is the same.  A benchmark trial, which reports
    no clearance, saves a quarter of its time so.
    """
    robot, axis = world.robot, np.asarray(world.carry_axis)
    T = traj.duration
    times = np.append(np.arange(0.0, T, RECHECK_DT), T)
    q, _, _ = traj.sample(times)
    carried = times >= grasp_time - 1e-9
    violations = []
    for t, qi in zip(times, q, strict=True):
        if not all(c.is_valid(qi) for c in _checkers_at(float(t), spans)):
            violations.append(float(t))
    tilt = pipe_tilt_batch(robot, q[carried], axis) if carried.any() else np.zeros(1)
    vr, ar = limit_ratios(traj, v_limits, a_limits, dt=RATIO_DT)
    t_env = t_arm = 0.0
    env = arm = None
    if measure_clearance:
        ct = np.append(np.arange(0.0, T, CLEARANCE_DT), T)
        rows = _least(traj, ct, spans)
        t_env, env = _refined_minimum(traj, spans, rows, 1)
        t_arm, arm = _refined_minimum(traj, spans, rows, 2)
    unmeasured = math.nan if not measure_clearance else float("inf")
    _, qd0, _ = traj.sample(np.array([0.0, grasp_time, T]))
    dense = np.append(np.arange(0.0, T, RECHECK_DT), T)
    ee_len = ee_path_length(robot, traj.sample(dense)[0])
    return {
        "collision_free": not violations,
        "collision_times_s": violations[:10],
        "max_pipe_tilt_deg": float(np.degrees(tilt.max())),
        "max_velocity_ratio": vr,
        "max_acceleration_ratio": ar,
        "min_clearance_m": float(env.distance) if env is not None else unmeasured,
        "min_clearance_at": _where(t_env, env),
        "min_self_clearance_m": float(arm.distance) if arm is not None else unmeasured,
        "min_self_clearance_at": _where(t_arm, arm),
        "rest_speed_at_start_grasp_release": [float(np.max(np.abs(v))) for v in qd0],
        "ee_path_length_mm": ee_len / MM,
        "recheck_dt_s": RECHECK_DT, "ratio_dt_s": RATIO_DT, "clearance_dt_s": CLEARANCE_DT,
        "clearance_refine_dt_s": REFINE_DT,
    }


def _where(t: float, p: PairClearance | None) -> dict:
    if p is None:
        return {"time_s": None, "body": None, "obstacle": None}
    return {"time_s": float(t), "body": p.body, "obstacle": p.obstacle}


__all__ = ["CLEARANCE_DT", "RATIO_DT", "RECHECK_DT", "REFINE_DT", "check_trajectory"]
