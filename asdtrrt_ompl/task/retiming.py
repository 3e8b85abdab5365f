"""Retiming of the task's joint path: two rest-to-rest phases, the carried one derated.

Retiming (§3.3, §4.2, eq (22))
----------------------------
Two phases, each rest to rest (zero velocity at grasp and release): the free phase a1→c1
with the unloaded limits (20 °/s, 20 °/s², 250 mm/s, 250 mm/s²) and the carried phase
c2→…→e with the limits derated by eq (22), (1 − m/m_max) with m = 200 kg and m_max the
file's payload capacity.  TOPP-RA (``retime.retime_toppra``) re-checks its spline every
10 ms with the phase's checker plus, carried, the pipe tilt ≤ :data:`RETIME_TILT` and
repairs it; the quintic alternative (eqs (19)-(20), ``retime.retime_quintic``) stops at every
waypoint of the same joint path.  Both are sampled at the 100 ms control cycle for the CSV
(:mod:`asdtrrt_ompl.outputs.plan_outputs`).
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence

import numpy as np

from asdtrrt_ompl.collision.carry import pipe_tilt_batch
from asdtrrt_ompl.collision.world import World
from asdtrrt_ompl.errors import RetimingError
from asdtrrt_ompl.problem.roadway import MM
from asdtrrt_ompl.task.recheck import RECHECK_DT
from asdtrrt_ompl.task.segments import SegmentResult, tcp_length
from asdtrrt_ompl.trajectory import (
    Trajectory,
    concatenate,
    retime_quintic,
    retime_toppra,
)

RETIMERS = ("toppra", "quintic")
#: Tilt the TOPP-RA re-check accepts on carried samples (margin below the task's 0.5° budget).
RETIME_TILT = math.radians(0.3)


def _retime(W: np.ndarray, v, a, method: str, valid) -> Trajectory:
    if method == "toppra":
        return retime_toppra(W, v, a, is_valid_config=valid, check_dt=0.01)
    return retime_quintic(W, v, a)


def _join(parts: Sequence[np.ndarray]) -> np.ndarray:
    out = [parts[0]]
    for p in parts[1:]:
        if np.max(np.abs(p[0] - out[-1][-1])) > 1e-6:
            raise ValueError("segments do not join")
        out.append(p[1:])
    return np.concatenate(out)


def retime_task(world: World, segments: Sequence[SegmentResult], retime: str
                ) -> tuple[Trajectory, float, np.ndarray, np.ndarray, dict]:
    """Free and carried phases retimed and joined (module docstring).

    Returns (trajectory, grasp time, (2, 6) velocity limits, (2, 6) acceleration limits,
    info); row 0 of the limits is the free phase, row 1 the carried one.  ``info`` holds the
    other retimer's duration and TCP path length on the same joint path under
    ``"alternative"``.
    """
    if retime not in RETIMERS:
        raise ValueError(f"retime must be one of {RETIMERS}, got {retime!r}")
    robot, axis = world.robot, np.asarray(world.carry_axis)
    mass = world.problem.pipe.mass
    v_free, a_free = robot.velocity_limits(0.0), robot.acceleration_limits(0.0)
    v_car, a_car = robot.velocity_limits(mass), robot.acceleration_limits(mass)
    W_free = _join([s.waypoints for s in segments if not s.pipe_attached])
    W_car = _join([s.waypoints for s in segments if s.pipe_attached])

    def valid_carried(q) -> bool:
        return world.carried.is_valid(q) and \
            pipe_tilt_batch(robot, q[None], axis)[0] <= RETIME_TILT

    t0 = time.perf_counter()
    free = _retime(W_free, v_free, a_free, retime, world.free.is_valid)
    carried = _retime(W_car, v_car, a_car, retime, valid_carried)
    traj = concatenate([free, carried])
    info = {"retime_time_s": time.perf_counter() - t0, "repairs": int(traj.repairs),
            "waypoints_free": int(len(W_free)), "waypoints_carried": int(len(W_car))}
    other = "quintic" if retime == "toppra" else "toppra"
    try:
        alt = concatenate([_retime(W_free, v_free, a_free, other, world.free.is_valid),
                           _retime(W_car, v_car, a_car, other, valid_carried)])
        dense = np.append(np.arange(0.0, alt.duration, RECHECK_DT), alt.duration)
        info["alternative"] = {"retime": other, "duration_s": alt.duration,
                               "ee_path_length_mm": tcp_length(robot, alt.sample(dense)[0]) / MM}
    except RetimingError as exc:
        info["alternative"] = {"retime": other, "error": str(exc)}
    return traj, float(free.duration), np.stack([v_free, v_car]), np.stack([a_free, a_car]), info


__all__ = ["RETIMERS", "RETIME_TILT", "retime_task"]
