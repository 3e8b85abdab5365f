"""The staggered (linkage-mode) quintic retimer: phases, limits, and the check of the motion
it actually makes."""

from __future__ import annotations

import numpy as np
import pytest

from asdtrrt_ompl.trajectory import limit_ratios, retime_quintic
from asdtrrt_ompl.trajectory.quintic import quintic_segment_duration
from asdtrrt_ompl.trajectory.staggered import (
    check_groups,
    retime_staggered,
    staggered_corners,
)

V = np.array([1.0, 0.5, 2.0])
A = np.array([2.0, 1.0, 0.5])
W = np.array([[0.0, 0.0, 0.0], [1.0, -2.0, 0.0], [1.0, -2.0, 3.0]])


def _on_chords(q: np.ndarray, chords: list[tuple[np.ndarray, np.ndarray]]) -> np.ndarray:
    """Distance of every row of ``q`` to the nearest of the chords."""
    best = np.full(len(q), np.inf)
    for a, b in chords:
        d = b - a
        t = np.clip(((q - a) @ d) / (d @ d), 0.0, 1.0)
        best = np.minimum(best, np.linalg.norm(q - (a + t[:, None] * d), axis=1))
    return best


def test_one_group_moves_at_a_time_rest_to_rest_within_the_limits():
    traj, report = retime_staggered(W, V, A)
    assert (report.segments, report.staggered, report.fallback, report.phases) == (2, 2, (), 3)
    expected = [quintic_segment_duration(d, V, A) for d in ([1, 0, 0], [0, -2, 0], [0, 0, 3])]
    np.testing.assert_allclose(np.diff(traj.breakpoints), expected)
    np.testing.assert_allclose(traj.knot_times, [0.0, sum(expected[:2]), sum(expected)])
    t = np.linspace(0.0, traj.duration, 2001)
    q, qd, _ = traj.sample(t)
    phase = np.clip(np.searchsorted(traj.breakpoints, t, side="right") - 1, 0, 2)
    for k in range(3):  # in phase k only joint k moves
        others = [j for j in range(3) if j != k]
        assert np.all(np.abs(qd[phase == k][:, others]) < 1e-12)
    _, qd_b, _ = traj.sample(traj.breakpoints)
    assert np.all(np.abs(qd_b) < 1e-9)  # at rest between phases
    np.testing.assert_allclose(traj.sample(traj.duration)[0], W[-1], atol=1e-12)
    rv, ra = limit_ratios(traj, V, A, dt=1e-3)
    assert rv <= 1 + 1e-6 and ra <= 1 + 1e-6 and max(rv, ra) > 0.99
    # Moving in turns is never faster than moving every joint at once.
    assert traj.duration > retime_quintic(W, V, A).duration


def test_the_check_sees_exactly_the_motion_made():
    chords = []

    def motion_ok(qa, qb):
        chords.append((qa.copy(), qb.copy()))
        return True

    traj, report = retime_staggered(W, V, A, groups=[(2,), (0, 1)], motion_ok=motion_ok)
    # Segment 0 moves joints 0 and 1 together (one phase: no staircase, the planner's chord);
    # segment 1 moves joint 2 alone.  Neither needs a check.
    assert report.phases == 2 and report.checks == 0
    w = np.array([[0.0, 0.0, 0.0], [1.0, -2.0, 3.0]])
    traj, report = retime_staggered(w, V, A, motion_ok=motion_ok)
    assert report.checks == 3 and len(chords) == 3
    q = traj.sample(np.linspace(0.0, traj.duration, 3001))[0]
    assert np.max(_on_chords(q, chords)) < 1e-9
    # ... and the staircase leaves the planner's straight chord.
    assert np.max(_on_chords(q, [(w[0], w[1])])) > 0.5


def test_a_segment_whose_staircase_fails_moves_along_the_planners_chord():
    blocked = np.array([1.0, 0.0, 0.0])  # the first corner of segment 0

    def motion_ok(qa, qb):
        return not (np.allclose(qb, blocked) or np.allclose(qa, blocked))

    traj, report = retime_staggered(W, V, A, motion_ok=motion_ok)
    assert report.fallback == (0,) and report.staggered == 1 and report.phases == 2
    t0 = traj.knot_times[1]
    q = traj.sample(np.linspace(0.0, t0, 500))[0]
    assert np.max(_on_chords(q, [(W[0], W[1])])) < 1e-12
    assert traj.breakpoints[1] == pytest.approx(quintic_segment_duration(W[1] - W[0], V, A))


def test_groups_must_partition_the_joints():
    assert check_groups([[0, 2], [1]], 3) == ((0, 2), (1,))
    for bad in ([[0], [1]], [[0, 1], [1, 2]], [[0, 1, 2], []], [[0, 1, 3]]):
        with pytest.raises(ValueError, match="groups must split the joints 0..2"):
            check_groups(bad, 3)
    corners = staggered_corners(np.zeros(3), np.array([0.0, 1.0, 0.0]), ((0,), (1,), (2,)))
    np.testing.assert_array_equal(corners, [[0, 0, 0], [0, 1, 0]])  # still groups: no phase
