"""The executed trajectory keeps the safety clearance: measured densely, independently.

The plans come from ``run_task`` (the ``plan`` command's code path) at the problem's default
safety and at ``--clearance 100``.  The measurement is the test's own: Pinocchio and coal on
the robot's collision model and the scene's objects and OcTree, every robot body against
every scene object and the cloud and every self pair of the robot model, nothing of the
checker, the certificate or the re-check.  The spline is sampled every :data:`DT` (25 times
the 100 ms of trajectory.csv).  Every pair must keep its required distance at every sample,
less :data:`NUMERICAL` (coal's distances are exact to about a micrometre); the contacts the
task makes on purpose (and only on their straight lines) must stay contact-free.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from asdtrrt_ompl.problem.safety import with_clearance
from asdtrrt_ompl.task.plan import find_planner_config, run_task

#: Sampling step [s] of the measurement.
DT = 0.004
#: What a measured distance may fall short of its requirement [m] (numerical tolerance).
NUMERICAL = 1e-5
#: The contacts exempt from the clearance on each straight line (problems/roadway.yaml's
#: task.contacts and the grasp), and always (the column on the deck).
LINE_CONTACTS = {"a1-c1": {("gripper", "grasp_pipe")},
                 "c2-a2": {("pipe", "bin_floor"), ("pipe", "vehicle")},
                 "d-e": {("pipe", "bracket_arm_1"), ("pipe", "bracket_arm_2")}}
ALWAYS = {("column", "vehicle")}


def required(problem, body: str, other: str, self_pair: bool) -> float:
    """What the issue asks of a pair [m], from the problem's safety numbers."""
    s, pipe = problem.safety, problem.pipe
    swing = 2.0 * math.hypot(0.5 * pipe.length, pipe.radius) * math.sin(0.5 * s.pipe_swing)
    base = s.self_clearance if self_pair or other == "grasp_pipe" else s.clearance
    pipe_held = "pipe" in (body, other) and other != "grasp_pipe"
    return base + (swing if pipe_held else 0.0)


def spans(plan):
    """(segment, start, end) from the segments' waypoint counts and the knot times."""
    out, first = [], 0
    for attached in (False, True):
        segs = [s for s in plan.segments if s.pipe_attached == attached]
        n = sum(len(s.waypoints) for s in segs) - len(segs) + 1
        kt = plan.trajectory.knot_times[first:first + n]
        i = 0
        for s in segs:
            j = i + len(s.waypoints) - 1
            out.append((s.name, s.pipe_attached, float(kt[i]), float(kt[j])))
            i = j
        first += n
    return out


def measure_plan(problem, world, plan, independent_distances, dt=DT):
    """The least margin over every sample and pair, and the least environment distance."""
    traj = plan.trajectory
    measures = {att: independent_distances(world.robot, world.scene, att)
                for att in (False, True)}
    worst, least_env = (math.inf, None), (math.inf, None)
    t = np.append(np.arange(0.0, traj.duration, dt), traj.duration)
    q, _, _ = traj.sample(t)
    for name, attached, t0, t1 in spans(plan):
        m = measures[attached]
        contacts = LINE_CONTACTS.get(name, set()) | ALWAYS
        need = np.array([0.0 if (a, b) in contacts else required(problem, a, b, sp)
                         for a, b, sp in m.pairs])
        env = np.array([not sp and b != "grasp_pipe" and (a, b) not in contacts
                        for a, b, sp in m.pairs])
        inside = (t >= t0 - 1e-9) & (t <= t1 + 1e-9)
        for ti, qi in zip(t[inside], q[inside], strict=True):
            d = m.distances(qi)
            k = int(np.argmin(d - need))
            if d[k] - need[k] < worst[0]:
                worst = (d[k] - need[k], (name, float(ti), *m.pairs[k][:2], d[k], need[k]))
            e = int(np.argmin(np.where(env, d, np.inf)))
            if d[e] < least_env[0]:
                least_env = (d[e], (float(ti), *m.pairs[e][:2]))
    return worst, least_env


@pytest.fixture(scope="module")
def plan_100(roadway_problem):
    problem = with_clearance(roadway_problem, 100)
    result = run_task(problem, find_planner_config("ASDTRRT"), 1, 30.0, "toppra")
    assert result.success, result.message
    return problem, result


def _assert_kept(problem, world, result, independent_distances, dt=DT):
    (margin, where), (env, env_where) = measure_plan(problem, world, result.plan,
                                                     independent_distances, dt)
    assert margin >= -NUMERICAL, f"a pair falls short of its requirement: {where}"
    checks = result.plan.checks
    # What summary.json reports: measured, at least the clearance, where it was measured.
    assert checks["min_clearance_m"] >= problem.safety.clearance - NUMERICAL
    assert checks["min_self_clearance_m"] >= problem.safety.self_clearance - NUMERICAL
    assert env >= problem.safety.clearance - NUMERICAL
    # The re-check found the same least clearance (to the step between its samples).
    assert abs(checks["min_clearance_m"] - env) < 0.003, (checks["min_clearance_at"],
                                                          env_where)


@pytest.mark.slow
def test_the_default_plan_keeps_the_default_clearance(task_plans, roadway_problem,
                                                      roadway_world, independent_distances):
    """Both retimings at the problem's own safety section."""
    assert roadway_problem.safety.clearance > 0 and roadway_problem.safety.pipe_swing > 0
    for retime, result in task_plans.items():
        _assert_kept(roadway_problem, roadway_world, result, independent_distances,
                     dt=DT if retime == "toppra" else 2.5 * DT)


@pytest.mark.slow
def test_clearance_100_keeps_100_mm(plan_100, independent_distances):
    from asdtrrt_ompl.collision.world import build_world

    problem, result = plan_100
    assert problem.safety.clearance == pytest.approx(0.1)
    _assert_kept(problem, build_world(problem), result, independent_distances)
    assert result.plan.checks["min_clearance_m"] >= 0.1


def test_a_recheck_that_measures_no_clearance_checks_the_same(task_plans, roadway_world):
    # What a benchmark trial runs (it reports no clearance): every sample still checked
    # against every pair's required distance; only the exact distances are not measured.
    from asdtrrt_ompl.task.recheck import check_trajectory
    from asdtrrt_ompl.task.retiming import task_spans

    plan = task_plans["toppra"].plan
    args = (roadway_world, plan.trajectory, plan.grasp_time_s, plan.v_limits, plan.a_limits,
            task_spans(roadway_world, plan.segments, plan.trajectory))
    measured, unmeasured = check_trajectory(*args), check_trajectory(*args, False)
    assert unmeasured["collision_free"] == measured["collision_free"] is True
    for key in ("max_pipe_tilt_deg", "max_velocity_ratio", "ee_path_length_mm"):
        assert unmeasured[key] == measured[key], key
    assert math.isnan(unmeasured["min_clearance_m"]) and math.isnan(
        unmeasured["min_self_clearance_m"])
    assert unmeasured["min_clearance_at"]["body"] is None
    assert measured["min_clearance_m"] > 0
