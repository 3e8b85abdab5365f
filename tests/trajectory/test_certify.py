"""Certification of time-parameterised trajectories (asdtrrt_ompl.trajectory.certify)."""

from __future__ import annotations

import numpy as np
import pytest

from asdtrrt_ompl.errors import RetimingError
from asdtrrt_ompl.trajectory import retime_quintic, retime_toppra
from asdtrrt_ompl.trajectory.certify import Span, certify_trajectory, joint_boxes
from asdtrrt_ompl.trajectory.staggered import retime_staggered

V, A = np.full(3, 1.0), np.full(3, 2.0)
WAYPOINTS = np.array([[0.0, 0.0, 0.0], [1.0, 0.5, -0.3], [1.2, 1.5, 0.0], [0.4, 2.0, 0.6]])


def _retimed():
    return [retime_toppra(WAYPOINTS, V, A), retime_quintic(WAYPOINTS, V, A),
            retime_staggered(WAYPOINTS, V, A)[0]]


@pytest.mark.parametrize("index", [0, 1, 2])
def test_boxes_hold_the_motion_and_shrink_with_the_interval(index):
    traj = _retimed()[index]
    bp = traj.breakpoints
    rng = np.random.default_rng(index)
    pieces = rng.integers(0, len(bp) - 1, size=40)
    u = np.sort(rng.uniform(size=(40, 2)), axis=1)
    t0 = bp[pieces] + u[:, 0] * np.diff(bp)[pieces]
    t1 = bp[pieces] + u[:, 1] * np.diff(bp)[pieces]
    centres, halves = joint_boxes(traj, pieces, t0, t1)
    for k in range(40):
        q, _, _ = traj.sample(np.linspace(t0[k], t1[k], 50))
        assert np.all(np.abs(q - centres[k]) <= halves[k] + 1e-12)
        exact = 0.5 * (q.max(axis=0) - q.min(axis=0))
        assert np.all(halves[k] <= exact + 0.25 * np.abs(exact).max() + 1e-6)
    # Halving an interval about halves the box (Bernstein bounds converge).
    mid = 0.5 * (t0 + t1)
    _, half_mid = joint_boxes(traj, pieces, t0, mid)
    assert np.median(half_mid.sum(axis=1) / np.maximum(halves.sum(axis=1), 1e-12)) < 0.75


def _below(limit):
    """A stand-in checker: the box must stay below ``limit`` in joint 0."""
    def covers(centre, half):
        return centre[0] + half[0] < limit
    return covers


@pytest.mark.slow
def test_a_trajectory_under_the_limit_is_proved_and_one_over_it_is_not():
    traj = retime_quintic(WAYPOINTS, V, A)
    peak = traj.sample(np.linspace(0, traj.duration, 20001))[0][:, 0].max()
    ok = certify_trajectory(traj, [Span("all", 0.0, traj.duration, _below(peak + 1e-3))])
    assert ok.proved and not ok.bad and ok.intervals >= len(traj.breakpoints) - 1
    t = np.linspace(0, traj.duration, 20001)
    over = t[traj.sample(t)[0][:, 0] >= 1.1]
    for state_check in (None, lambda q: q[0] < 1.1):
        bad = certify_trajectory(traj, [Span("all", 0.0, traj.duration, _below(1.1),
                                             is_valid=state_check)])
        assert not bad.proved and bad.bad
        # What is above the limit lies in the bad intervals, and each of them reaches it.
        inside = np.zeros(len(over), dtype=bool)
        for _, a, b in bad.bad:
            inside |= (over >= a) & (over <= b)
            assert np.any((over >= a - 1e-4) & (over <= b + 1e-4))
        assert inside.all()
        if state_check is None:        # bisected to the shortest interval at the borders
            assert bad.checks > 1000
        else:                          # a failing middle ends the splitting
            assert bad.checks < 400
    # Spans are certified with their own checkers: only the second half is limited here.
    half = 0.5 * traj.duration
    split = certify_trajectory(traj, [Span("a", 0.0, half, _below(10.0)),
                                      Span("b", half, traj.duration, _below(-10.0))])
    assert {name for name, _, _ in split.bad} == {"b"}


def test_toppra_repairs_what_is_not_proved_and_refuses_what_cannot_be():
    calls = []

    def twice(traj):
        calls.append(traj)
        return np.array([0.3 * traj.duration]) if len(calls) <= 2 else np.zeros(0)

    traj = retime_toppra(WAYPOINTS, V, A, certify=twice)
    assert traj.repairs == 2 and len(calls) == 3
    with pytest.raises(RetimingError, match="not proved"):
        retime_toppra(WAYPOINTS, V, A, max_repairs=2,
                      certify=lambda tr: np.array([0.5 * tr.duration]))


def test_a_staggered_line_onto_the_bracket_is_proved(roadway_world):
    from asdtrrt_ompl.task.straight import straight_segment

    w = roadway_world
    W = straight_segment(w, "d-e", w.q("d"), w.q("e"), True)
    checker = w.place_line
    mass = w.problem.pipe.mass
    traj, report = retime_staggered(W, w.robot.velocity_limits(mass),
                                    w.robot.acceleration_limits(mass),
                                    groups=[(0, 1, 2), (3, 4, 5)],
                                    motion_ok=checker.check_motion)
    result = certify_trajectory(traj, [Span("d-e", 0.0, traj.duration,
                                            checker.certificate.covers_box,
                                            checker.certificate.prepare)])
    assert result.proved, result.bad
    assert report.staggered + len(report.fallback) == report.segments
