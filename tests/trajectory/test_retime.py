"""Retiming: limits, rest at the ends, minimality, time optimality, re-check and repair."""

from __future__ import annotations

import numpy as np
import pytest

from asdtrrt_ompl.errors import RetimingError
from asdtrrt_ompl.trajectory import (
    Trajectory,
    concatenate,
    derated_limits,
    limit_ratios,
    retime_quintic,
    retime_toppra,
)
from asdtrrt_ompl.trajectory.quintic import quintic_segment_duration
from asdtrrt_ompl.trajectory.trajectory import polyline_distance

DEG = np.pi / 180.0
# Paper §4.2: revolute 20 °/s and 20 °/s², prismatic joint 3 250 mm/s and 250 mm/s².
V_MAX = np.array([20 * DEG, 20 * DEG, 0.25, 20 * DEG, 20 * DEG, 20 * DEG])
A_MAX = np.array([20 * DEG, 20 * DEG, 0.25, 20 * DEG, 20 * DEG, 20 * DEG])


@pytest.fixture(scope="module")
def path() -> np.ndarray:
    """A random 6-D polyline with 8 waypoints and sharp turns (rad, joint 3 in m)."""
    rng = np.random.default_rng(20260601)
    return np.cumsum(rng.uniform(-0.5, 0.5, size=(8, 6)), axis=0)


@pytest.fixture(scope="module")
def toppra_traj(path) -> Trajectory:
    return retime_toppra(path, V_MAX, A_MAX)


@pytest.fixture(scope="module")
def quintic_traj(path) -> Trajectory:
    return retime_quintic(path, V_MAX, A_MAX)


def time_scaled(traj: Trajectory, c: float) -> Trajectory:
    """The same motion run c times as long (t' = c t): q'(τ') = q(τ'/c)."""
    k = np.arange(traj.coefficients.shape[1])
    return Trajectory(
        breakpoints=traj.breakpoints * c,
        coefficients=traj.coefficients / c ** k[None, :, None],
        knot_times=traj.knot_times * c,
        segment_times=traj.segment_times * c,
        method=traj.method,
    )


def test_derated_limits_for_the_load():
    v, a = derated_limits(V_MAX, A_MAX, load_mass=200.0, payload_capacity=800.0)
    np.testing.assert_allclose(v, 0.75 * V_MAX)
    np.testing.assert_allclose(a, 0.75 * A_MAX)
    np.testing.assert_allclose(derated_limits(V_MAX, A_MAX, 0.0, 800.0)[0], V_MAX)
    with pytest.raises(ValueError):
        derated_limits(V_MAX, A_MAX, 800.0, 800.0)
    with pytest.raises(ValueError):
        derated_limits(V_MAX, A_MAX, -1.0, 800.0)


@pytest.mark.parametrize("which", ["toppra", "quintic"])
@pytest.mark.parametrize("dt", [0.005, 0.001])
def test_limits_respected_by_dense_sampling(which, dt, toppra_traj, quintic_traj):
    traj = toppra_traj if which == "toppra" else quintic_traj
    rv, ra = limit_ratios(traj, V_MAX, A_MAX, dt=dt)
    # TOPP-RA keeps a 1e-5 margin; the quintic's binding joint touches its limit exactly.
    tol = 0.0 if which == "toppra" else 1e-12
    assert rv <= 1.0 + tol and ra <= 1.0 + tol
    # ... and the limits are actually used (a retimer that crawls would also pass above).
    assert max(rv, ra) > 0.999


@pytest.mark.parametrize("which", ["toppra", "quintic"])
def test_start_and_end_at_rest_on_the_end_waypoints(which, path, toppra_traj, quintic_traj):
    traj = toppra_traj if which == "toppra" else quintic_traj
    q, qd, _ = traj.sample(np.array([0.0, traj.duration]))
    np.testing.assert_allclose(q[0], path[0], atol=1e-12)
    np.testing.assert_allclose(q[1], path[-1], atol=1e-9)
    np.testing.assert_allclose(qd, 0.0, atol=1e-12)


@pytest.mark.parametrize("which", ["toppra", "quintic"])
def test_passes_every_waypoint_at_its_knot_time(which, path, toppra_traj, quintic_traj):
    traj = toppra_traj if which == "toppra" else quintic_traj
    assert traj.knot_times.shape == (path.shape[0],)
    assert np.all(np.diff(traj.knot_times) > 0.0)
    q, _, _ = traj.sample(traj.knot_times)
    np.testing.assert_allclose(q, path, atol=1e-9)


@pytest.mark.parametrize("which", ["toppra", "quintic"])
def test_derivatives_consistent(which, toppra_traj, quintic_traj):
    # Velocity and acceleration are the time derivatives of the sampled positions: this
    # checks the composition q(s(t)) the TOPP-RA trajectory is built from.
    traj = toppra_traj if which == "toppra" else quintic_traj
    h = 1e-5
    t = np.linspace(h, traj.duration - h, 997)
    q_p, qd_p, _ = traj.sample(t + h)
    q_m, qd_m, _ = traj.sample(t - h)
    _, qd, qdd = traj.sample(t)
    np.testing.assert_allclose((q_p - q_m) / (2 * h), qd, atol=1e-6)
    # Accelerations jump at piece boundaries: compare away from them.
    far = np.min(np.abs(t[:, None] - traj.breakpoints[None, :]), axis=1) > 2 * h
    np.testing.assert_allclose(((qd_p - qd_m) / (2 * h))[far], qdd[far], atol=1e-5)


def test_quintic_segments_rest_to_rest_on_the_polyline(path, quintic_traj):
    _, qd, qdd = quintic_traj.sample(quintic_traj.knot_times)
    np.testing.assert_allclose(qd, 0.0, atol=1e-12)
    np.testing.assert_allclose(qdd, 0.0, atol=1e-12)
    q, _, _ = quintic_traj.sample(np.linspace(0, quintic_traj.duration, 3001))
    assert polyline_distance(path, q).max() < 1e-9


def test_quintic_durations_are_the_minimum(path, quintic_traj):
    durations = np.diff(quintic_traj.knot_times)
    for k, d in enumerate(np.diff(path, axis=0)):
        t_v = 1.875 * np.abs(d) / V_MAX
        t_a = np.sqrt(5.7735 * np.abs(d) / A_MAX)
        assert durations[k] == pytest.approx(np.max(np.maximum(t_v, t_a)), rel=1e-5)
        assert durations[k] == pytest.approx(quintic_segment_duration(d, V_MAX, A_MAX), rel=1e-12)
    # Every segment is limited by some joint: 0.1 % shorter violates a limit in each.
    faster = time_scaled(quintic_traj, 0.999)
    times = faster.knot_times
    for k in range(durations.size):
        seg = Trajectory(
            breakpoints=np.array([0.0, times[k + 1] - times[k]]),
            coefficients=faster.coefficients[k : k + 1],
            knot_times=np.zeros(2),
            segment_times=np.array([0.0, times[k + 1] - times[k]]),
            method="quintic",
        )
        rv, ra = limit_ratios(seg, V_MAX, A_MAX, dt=0.002)
        assert max(rv, ra) > 1.0


def test_toppra_shorter_than_quintic(toppra_traj, quintic_traj):
    assert toppra_traj.duration < 0.9 * quintic_traj.duration


def test_toppra_is_near_time_optimal(toppra_traj):
    # Any rest-to-rest motion 2 % faster breaks a limit (so nothing was left on the table
    # by the limit margin or the grid).
    rv, ra = limit_ratios(time_scaled(toppra_traj, 0.98), V_MAX, A_MAX, dt=0.005)
    assert max(rv, ra) > 1.0


def test_duplicate_waypoints_removed(path):
    dup = np.repeat(path[:4], [1, 2, 1, 3], axis=0)
    traj = retime_toppra(dup, V_MAX, A_MAX)
    assert traj.knot_times.shape == (dup.shape[0],)
    assert traj.knot_times[1] == traj.knot_times[2]
    assert traj.knot_times[4] == traj.knot_times[5] == traj.knot_times[6] == traj.duration
    ref = retime_toppra(path[:4], V_MAX, A_MAX)
    assert traj.duration == pytest.approx(ref.duration, rel=1e-12)
    assert retime_quintic(dup, V_MAX, A_MAX).duration == pytest.approx(
        retime_quintic(path[:4], V_MAX, A_MAX).duration
    )


def test_single_configuration_gives_zero_duration():
    q0 = np.zeros(6)
    for retime in (retime_toppra, retime_quintic):
        traj = retime(np.stack([q0, q0]), V_MAX, A_MAX)
        assert traj.duration == 0.0
        times, q, qd, _ = traj.sample_uniform(0.1)
        np.testing.assert_array_equal(times, [0.0])
        np.testing.assert_array_equal(q, [q0])
        np.testing.assert_array_equal(qd, [np.zeros(6)])


def test_sample_uniform_includes_both_ends(toppra_traj):
    times, q, qd, qdd = toppra_traj.sample_uniform(0.1)
    assert times[0] == 0.0 and times[-1] == toppra_traj.duration
    steps = np.diff(times)
    np.testing.assert_allclose(steps[:-1], 0.1, atol=1e-9)
    assert 0.0 < steps[-1] <= 0.1 + 1e-12
    assert q.shape == qd.shape == qdd.shape == (times.size, 6)
    with pytest.raises(ValueError):
        toppra_traj.sample(toppra_traj.duration + 0.01)


def test_repair_makes_trajectory_hug_the_polyline(path):
    tol = 0.01

    def near_polyline(q):  # a stand-in checker: only the checked polyline's tube is free
        return polyline_distance(path, q) <= tol

    plain = retime_toppra(path, V_MAX, A_MAX)
    q_plain, _, _ = plain.sample(np.arange(0.0, plain.duration, 0.01))
    assert polyline_distance(path, q_plain).max() > 5 * tol  # the spline does leave it

    traj = retime_toppra(path, V_MAX, A_MAX, is_valid_config=near_polyline)
    assert traj.repairs >= 1
    q, _, _ = traj.sample(np.linspace(0.0, traj.duration, 20001))
    assert polyline_distance(path, q).max() <= tol + 1e-4  # between the 10 ms checks
    rv, ra = limit_ratios(traj, V_MAX, A_MAX, dt=0.005)
    assert rv <= 1.0 and ra <= 1.0
    q_ends, qd_ends, _ = traj.sample(np.array([0.0, traj.duration]))
    np.testing.assert_allclose(qd_ends, 0.0, atol=1e-12)
    np.testing.assert_allclose(traj.sample(traj.knot_times)[0], path, atol=1e-9)


def test_repair_gives_up_with_a_clear_error(path):
    # The polyline itself crosses the forbidden slab, so no repair can help.
    lo, hi = sorted(path[3:5, 0])
    mid = 0.5 * (lo + hi)

    def slab(q):
        return abs(q[0] - mid) > 0.01

    with pytest.raises(RetimingError, match="still invalid after 2 repair rounds"):
        retime_toppra(path, V_MAX, A_MAX, is_valid_config=slab, max_repairs=2)


def test_concatenate_segments_with_their_own_limits(path):
    v_c, a_c = derated_limits(V_MAX, A_MAX, 200.0, 800.0)
    first = retime_toppra(path[:4], V_MAX, A_MAX)
    second = retime_quintic(path[3:], v_c, a_c)
    joined = concatenate([first, second])
    assert joined.duration == pytest.approx(first.duration + second.duration)
    np.testing.assert_allclose(
        joined.segment_times, [0.0, first.duration, first.duration + second.duration]
    )
    assert joined.knot_times.shape == (path.shape[0] + 1,)
    np.testing.assert_allclose(joined.sample(joined.knot_times)[0][4:], path[3:], atol=1e-9)
    _, qd, _ = joined.sample(np.array([first.duration]))
    np.testing.assert_allclose(qd, 0.0, atol=1e-12)
    # Per-segment limits: the carried (derated) segment is checked against derated limits.
    rv, ra = limit_ratios(joined, np.stack([V_MAX, v_c]), np.stack([A_MAX, a_c]), dt=0.005)
    assert rv <= 1.0 + 1e-12 and ra <= 1.0 + 1e-12
    # Against the unloaded limits the derated segment uses only 75 % of them.
    rv2, ra2 = limit_ratios(second, V_MAX, A_MAX, dt=0.005)
    assert max(rv2, ra2) == pytest.approx(0.75, rel=1e-3)
    with pytest.raises(ValueError, match="starts at"):
        concatenate([first, retime_quintic(path[4:], V_MAX, A_MAX)])


@pytest.mark.parametrize("seed", [2, 3, 4])
def test_toppra_limits_on_long_derated_paths(seed):
    # 30 waypoints under eq (22) limits: long near-rest pieces where TOPP-RA's gridpoint-only
    # constraints overshoot between gridpoints unless the output is checked and rescaled.
    rng = np.random.default_rng(seed)
    w = np.cumsum(rng.uniform(-0.5, 0.5, size=(30, 6)), axis=0)
    v, a = derated_limits(V_MAX, A_MAX, 200.0, 800.0)
    traj = retime_toppra(w, v, a)
    rv, ra = limit_ratios(traj, v, a, dt=0.001)
    assert rv <= 1.0 and ra <= 1.0


def test_inputs_validated(path):
    with pytest.raises(ValueError, match="v_max"):
        retime_toppra(path, V_MAX[:5], A_MAX)
    with pytest.raises(ValueError, match="a_max"):
        retime_quintic(path, V_MAX, -A_MAX)
    with pytest.raises(ValueError, match="waypoints"):
        retime_toppra(path[:, :, None], V_MAX, A_MAX)
