"""Retiming of the task's joint path: two rest-to-rest phases, the carried one derated, and
the proof that the executed trajectory keeps every required distance.

Retiming (§3.3, §4.2, eq (22))
----------------------------
Two phases, each rest to rest (zero velocity at grasp and release): the free phase a1→c1
with the unloaded limits (20 °/s, 20 °/s², 250 mm/s, 250 mm/s²) and the carried phase
c2→…→e with the limits derated by eq (22), (1 − m/m_max) with m = 200 kg and m_max the
file's payload capacity.  TOPP-RA (``retime.retime_toppra``) re-checks the pipe tilt of its
spline every 10 ms (≤ :data:`RETIME_TILT`) and repairs it; the quintic alternative
(eqs (19)-(20), ``retime.retime_quintic``) stops at every waypoint of the same joint path.
Both are sampled at the 100 ms control cycle for the CSV
(:mod:`asdtrrt_ompl.outputs.plan_outputs`).

Certification
-------------
The retimed trajectory is then proved, between its knots, to keep every required distance
(:func:`asdtrrt_ompl.trajectory.certify.certify_trajectory`): each segment's time span with
that segment's checker (:func:`~asdtrrt_ompl.task.segments.segment_checker_name`: the
grasp, lift and place lines exempt their contacts from the clearance).  TOPP-RA repairs
what is not proved (knots added on the certified polyline there, retimed, proved again);
the quintic follows the certified polyline itself, so a failure there is a failure of the
path and an error.  An uncertified trajectory is never returned.  The other retimer's
duration and path length on the same joint path are reported as the alternative (TOPP-RA's
repaired until proved, as it would be executed; the quintic's follows the polyline).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence

import numpy as np

from asdtrrt_ompl.collision.carry import pipe_tilt_batch
from asdtrrt_ompl.collision.world import World
from asdtrrt_ompl.errors import RetimingError
from asdtrrt_ompl.problem.roadway import MM
from asdtrrt_ompl.task.recheck import RECHECK_DT
from asdtrrt_ompl.task.segments import SegmentResult, ee_path_length, segment_checker_name
from asdtrrt_ompl.trajectory import (
    Trajectory,
    concatenate,
    retime_quintic,
    retime_toppra,
)
from asdtrrt_ompl.trajectory.certify import Span, certify_trajectory, span_times

RETIMERS = ("toppra", "quintic")
#: Tilt the TOPP-RA re-check accepts on carried samples (margin below the task's 0.5° budget).
RETIME_TILT = math.radians(0.3)


def _join(parts: Sequence[np.ndarray]) -> np.ndarray:
    out = [parts[0]]
    for p in parts[1:]:
        if np.max(np.abs(p[0] - out[-1][-1])) > 1e-6:
            raise ValueError("segments do not join")
        out.append(p[1:])
    return np.concatenate(out)


def segment_spans(world: World, segments: Sequence[SegmentResult], traj: Trajectory,
                  offset: float = 0.0) -> list[Span]:
    """The time span of every segment of one phase on ``traj`` (the phase's retimed,
    joined path; ``offset`` added to the times), each with its segment's checker."""
    spans = []
    times = span_times(traj.knot_times, [len(s.waypoints) for s in segments])
    for s, (t0, t1) in zip(segments, times, strict=True):
        checker = world.checker_named(segment_checker_name(s.name, s.pipe_attached))
        spans.append(Span(s.name, t0 + offset, t1 + offset, checker.certificate.covers_box,
                          checker.certificate.prepare, checker.is_valid))
    return spans


def task_spans(world: World, segments: Sequence[SegmentResult], traj: Trajectory
               ) -> list[tuple[str, float, float, object]]:
    """(segment name, start, end, checker) of every segment on the task's joined trajectory
    (free phase, then carried phase, as :func:`retime_task` joins them)."""
    out, first = [], 0
    for attached in (False, True):
        segs = [s for s in segments if s.pipe_attached == attached]
        n = sum(len(s.waypoints) for s in segs) - len(segs) + 1
        knots = traj.knot_times[first:first + n]
        for s, (t0, t1) in zip(segs, span_times(knots, [len(s.waypoints) for s in segs]),
                               strict=True):
            out.append((s.name, t0, t1,
                        world.checker_named(segment_checker_name(s.name, s.pipe_attached))))
        first += n
    return out


def _retime_phase(world: World, segments: Sequence[SegmentResult], v, a, method: str,
                  report: Callable[[str], None] | None, start_time: float = 0.0
                  ) -> tuple[Trajectory, dict]:
    """One phase retimed and certified (module docstring); info: certified intervals, box
    checks and seconds.  ``start_time`` [s]: when the phase starts in the task (its
    trajectory starts at 0), for the times that report lines and errors name."""
    W = _join([s.waypoints for s in segments])
    attached = segments[0].pipe_attached
    robot, axis = world.robot, np.asarray(world.carry_axis)
    found: dict = {}

    def certify(traj: Trajectory) -> np.ndarray:
        result = certify_trajectory(traj, segment_spans(world, segments, traj), report=report,
                                    start_time=start_time)
        found["result"] = result
        return result.bad_times

    if method == "toppra":
        def tilt_ok(q) -> bool:
            return pipe_tilt_batch(robot, q[None], axis)[0] <= RETIME_TILT

        traj = retime_toppra(W, v, a, is_valid_config=tilt_ok if attached else None,
                             check_dt=0.01, certify=certify, report=report,
                             start_time=start_time)
    else:
        traj = retime_quintic(W, v, a)
        bad = certify(traj)
        if len(bad):
            raise RetimingError(f"the quintic trajectory of {segments[0].name}..."
                                f"{segments[-1].name} is not proved to keep its clearance "
                                f"at t = {start_time + bad[0]:.3f} s (the polyline it follows was "
                                "certified: a fault of the certificate)")
    result = found["result"]
    return traj, {"certified_intervals": result.intervals, "certificate_checks": result.checks,
                  "certify_time_s": result.seconds}


def retime_task(world: World, segments: Sequence[SegmentResult], retime: str,
                report: Callable[[str], None] | None = None
                ) -> tuple[Trajectory, float, np.ndarray, np.ndarray, dict]:
    """Free and carried phases retimed, certified and joined (module docstring).

    Returns (trajectory, grasp time, (2, 6) velocity limits, (2, 6) acceleration limits,
    info); row 0 of the limits is the free phase, row 1 the carried one.  ``info`` holds the
    other retimer's duration and TCP path length on the same joint path under
    ``"alternative"``, and the certificate's work.  ``report`` gets progress lines.
    """
    if retime not in RETIMERS:
        raise ValueError(f"retime must be one of {RETIMERS}, got {retime!r}")
    robot = world.robot
    mass = world.problem.pipe.mass
    v_free, a_free = robot.velocity_limits(0.0), robot.acceleration_limits(0.0)
    v_car, a_car = robot.velocity_limits(mass), robot.acceleration_limits(mass)
    free_segs = [s for s in segments if not s.pipe_attached]
    car_segs = [s for s in segments if s.pipe_attached]

    t0 = time.perf_counter()
    free, free_info = _retime_phase(world, free_segs, v_free, a_free, retime, report)
    # The carried phase starts at the grasp: its lines in task time, as summary.json's.
    carried, car_info = _retime_phase(world, car_segs, v_car, a_car, retime, report,
                                      start_time=float(free.duration))
    traj = concatenate([free, carried])
    info = {"retime_time_s": time.perf_counter() - t0, "repairs": int(traj.repairs),
            "waypoints_free": int(sum(len(s.waypoints) for s in free_segs) - len(free_segs) + 1),
            "waypoints_carried": int(sum(len(s.waypoints) for s in car_segs) - len(car_segs)
                                     + 1),
            "certificate": {k: free_info[k] + car_info[k] for k in free_info}}
    other = "quintic" if retime == "toppra" else "toppra"
    try:
        if other == "toppra":
            # As it would be executed: repaired until proved.
            alt = concatenate([_retime_phase(world, segs, v, a, other, None)[0]
                               for segs, v, a in ((free_segs, v_free, a_free),
                                                  (car_segs, v_car, a_car))])
        else:
            # The quintic follows the certified polyline (its proof is the main run's).
            alt = concatenate([retime_quintic(_join([s.waypoints for s in segs]), v, a)
                               for segs, v, a in ((free_segs, v_free, a_free),
                                                  (car_segs, v_car, a_car))])
        dense = np.append(np.arange(0.0, alt.duration, RECHECK_DT), alt.duration)
        info["alternative"] = {"retime": other, "duration_s": alt.duration,
                               "ee_path_length_mm": ee_path_length(robot, alt.sample(dense)[0])
                               / MM}
    except RetimingError as exc:
        info["alternative"] = {"retime": other, "error": str(exc)}
    return traj, float(free.duration), np.stack([v_free, v_car]), np.stack([a_free, a_car]), info


__all__ = ["RETIMERS", "RETIME_TILT", "retime_task", "segment_spans", "task_spans"]
