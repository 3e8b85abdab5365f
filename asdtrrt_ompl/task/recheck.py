"""The independent dense re-check of the task's final trajectory.

The final trajectory is sampled every :data:`RECHECK_DT` (5 ms): collisions with the right
checker per phase (both checkers at the grasp instant), pipe tilt on carried samples; limit
ratios every :data:`RATIO_DT`; clearance every :data:`CLEARANCE_DT`.
"""

from __future__ import annotations

import numpy as np

from asdtrrt_ompl.collision.carry import pipe_tilt_batch
from asdtrrt_ompl.collision.world import World
from asdtrrt_ompl.problem.roadway import MM
from asdtrrt_ompl.task.segments import tcp_length
from asdtrrt_ompl.trajectory import Trajectory, limit_ratios

#: Sampling steps [s] of the final checks.
RECHECK_DT = 0.005
RATIO_DT = 0.002
CLEARANCE_DT = 0.01


def check_trajectory(world: World, traj: Trajectory, grasp_time: float,
                     v_limits: np.ndarray, a_limits: np.ndarray) -> dict:
    """Independent dense re-check of the final trajectory (module docstring)."""
    robot, axis = world.robot, np.asarray(world.carry_axis)
    T = traj.duration
    times = np.append(np.arange(0.0, T, RECHECK_DT), T)
    q, _, _ = traj.sample(times)
    carried = times >= grasp_time - 1e-9
    free_part = times <= grasp_time + 1e-9
    collisions = []
    for t, qi, c, f in zip(times, q, carried, free_part, strict=True):
        if (c and not world.carried.is_valid(qi)) or (f and not world.free.is_valid(qi)):
            collisions.append(float(t))
    tilt = pipe_tilt_batch(robot, q[carried], axis) if carried.any() else np.zeros(1)
    vr, ar = limit_ratios(traj, v_limits, a_limits, dt=RATIO_DT)
    ct = np.append(np.arange(0.0, T, CLEARANCE_DT), T)
    qc, _, _ = traj.sample(ct)
    clear = [world.checker(t >= grasp_time - 1e-9).clearance(qi) for t, qi in zip(ct, qc,
                                                                                strict=True)]
    _, qd0, _ = traj.sample(np.array([0.0, grasp_time, T]))
    dense = np.append(np.arange(0.0, T, RECHECK_DT), T)
    ee_len = tcp_length(robot, traj.sample(dense)[0])
    return {
        "collision_free": not collisions,
        "collision_times_s": collisions[:10],
        "max_pipe_tilt_deg": float(np.degrees(tilt.max())),
        "max_velocity_ratio": vr,
        "max_acceleration_ratio": ar,
        "min_clearance_m": float(min(clear)),
        "rest_speed_at_start_grasp_release": [float(np.max(np.abs(v))) for v in qd0],
        "ee_path_length_mm": ee_len / MM,
        "recheck_dt_s": RECHECK_DT, "ratio_dt_s": RATIO_DT, "clearance_dt_s": CLEARANCE_DT,
    }


__all__ = ["CLEARANCE_DT", "RATIO_DT", "RECHECK_DT", "check_trajectory"]
