"""Time-optimal retiming (TOPP-RA) of a checked joint-space polyline, with re-check and repair.

:func:`retime_toppra` fits a cubic spline through the planner's waypoints and parametrises
it in time by reachability analysis (TOPP-RA, Pham & Pham, IEEE T-RO 2018) under joint
velocity and acceleration limits, rest at both ends; the spline is re-checked against the
caller's validity test and repaired where it leaves the checked space.  The robot and scene
enter only through the ``is_valid_config`` callable.

Limit tolerance
---------------
The retimer verifies its output by sampling every polynomial piece at 17 points or more
(``Trajectory.piece_peaks``), at most 1 ms apart (both ends included), and accepts it only if
every ``|q̇_j|/v_max_j`` and ``|q̈_j|/a_max_j`` is at most 1.0.  TOPP-RA enforces the limits
at its gridpoints only, so it is run with limits reduced by :data:`_TOPPRA_MARGIN` (1e-5);
grid steps where sampling finds an overshoot are split, and a residual below 1 % is removed
by rescaling the TOPP-RA limits, so that a check at any other instants (e.g.
:func:`~asdtrrt_ompl.trajectory.trajectory.limit_ratios` every 1-10 ms) stays within
``1 + 1e-6`` (:data:`~asdtrrt_ompl.trajectory.trajectory.RATIO_TOLERANCE`; between 1 ms
samples a smooth piece moves by O(h²)); in the tests and benchmark it is ≤ 1.0.
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from asdtrrt_ompl.errors import RetimingError
from asdtrrt_ompl.trajectory.trajectory import (
    Trajectory,
    constant_trajectory,
    retimer_inputs,
)

logger = logging.getLogger(__name__)

# TOPP-RA limits are shrunk by this relative margin so that between-sample extremes of the
# constant-acceleration parametrisation stay inside the true limits.
_TOPPRA_MARGIN = 1e-5
# TOPP-RA passes allowed for meeting the limits (grid refinements, then rescalings).
_MAX_LIMIT_ROUNDS = 12


@dataclass(frozen=True)
class _Knots:
    """Spline knots, all on the checked polyline, at polyline arc length ``s``."""

    s: np.ndarray  # (K,) increasing; includes every original waypoint's arc length
    q: np.ndarray  # (K, dof)


def _polyline_points(s_way: np.ndarray, w: np.ndarray, s: np.ndarray) -> np.ndarray:
    """Points of the polyline ``w`` (arc lengths ``s_way``) at arc lengths ``s``."""
    k = np.clip(np.searchsorted(s_way, s, side="right") - 1, 0, s_way.size - 2)
    u = (s - s_way[k]) / (s_way[k + 1] - s_way[k])
    return w[k] + u[:, None] * (w[k + 1] - w[k])


def _grid(knot_s: np.ndarray, target: int, min_per_interval: int = 2) -> np.ndarray:
    """TOPP-RA gridpoints: every knot, each knot interval split into near-equal steps.

    Knots are spline breakpoints, where q''(s) changes slope; putting them on the grid keeps
    every grid step inside one cubic piece, so q(s(t)) is one polynomial per step.
    """
    lengths = np.diff(knot_s)
    step = (knot_s[-1] - knot_s[0]) / max(target, 1)
    n = np.maximum(min_per_interval, np.ceil(lengths / step - 1e-9)).astype(int)
    parts = [np.linspace(knot_s[k], knot_s[k + 1], n[k] + 1)[:-1] for k in range(lengths.size)]
    parts.append(knot_s[-1:])
    return np.concatenate(parts)


def _poly_mul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise product of polynomials (lowest order first): (n, p) x (n, r) -> (n, p+r-1)."""
    out = np.zeros((a.shape[0], a.shape[1] + b.shape[1] - 1))
    for i in range(a.shape[1]):
        out[:, i : i + b.shape[1]] += a[:, i : i + 1] * b
    return out


def _toppra_once(knots: _Knots, v, a, grid: np.ndarray):
    """One TOPP-RA pass over the natural cubic spline through ``knots``.

    Returns (breakpoints, coefficients, grid times at knots, s at breakpoints, sd, u) or
    None if TOPP-RA reports failure.
    """
    import toppra as ta
    import toppra.algorithm as algo
    import toppra.constraint as constraint

    # Natural end conditions: no curvature forced at the rest ends.
    path = ta.SplineInterpolator(knots.s, knots.q, bc_type="natural")
    instance = algo.TOPPRA(
        [constraint.JointVelocityConstraint(v), constraint.JointAccelerationConstraint(a)],
        path,
        gridpoints=grid,
        solver_wrapper="seidel",
        parametrizer="ParametrizeConstAccel",
    )
    # Rest at both ends (grasp and release are segment ends).
    _, sd, _ = instance.compute_parameterization(0.0, 0.0)
    if sd is None or np.any(~np.isfinite(sd)):
        return None
    sd = np.maximum(np.asarray(sd, dtype=float), 0.0)
    sd[0] = sd[-1] = 0.0
    ds = np.diff(grid)
    denom = sd[:-1] + sd[1:]
    if np.any(denom <= 0.0):
        return None
    # Constant path acceleration per grid step (toppra's ParametrizeConstAccel): ṡ² is
    # linear in s, so Δt = 2Δs/(ṡ_i + ṡ_{i+1}) and s̈ = (ṡ_{i+1}² - ṡ_i²)/(2Δs).
    dts = 2.0 * ds / denom
    u = (sd[1:] ** 2 - sd[:-1] ** 2) / (2.0 * ds)
    bp = np.concatenate([[0.0], np.cumsum(dts)])

    # Compose the cubic q(s) of the step's spline piece with the quadratic s(τ): an exact
    # degree-6 polynomial in τ per step.
    cs = path.cspl  # scipy CubicSpline; c[3 - m] multiplies (s - x_k)^m
    k = np.clip(np.searchsorted(cs.x, grid[:-1], side="right") - 1, 0, cs.x.size - 2)
    sigma = np.stack([grid[:-1] - cs.x[k], sd[:-1], 0.5 * u], axis=1)
    powers = [np.ones((sigma.shape[0], 1)), sigma]
    powers.append(_poly_mul(sigma, sigma))
    powers.append(_poly_mul(powers[2], sigma))
    coef = np.zeros((sigma.shape[0], 7, knots.q.shape[1]))
    for m in range(4):
        p = powers[m]
        coef[:, : p.shape[1], :] += p[:, :, None] * cs.c[3 - m, k, :][:, None, :]
    knot_idx = np.searchsorted(grid, knots.s)
    return bp, coef, bp[knot_idx], grid, sd, u


def _sample_s(bp, grid, sd, u, t):
    """Path parameter s at times t for the constant-acceleration parametrisation."""
    i = np.clip(np.searchsorted(bp, t, side="right") - 1, 0, sd.size - 2)
    tau = t - bp[i]
    return grid[i] + sd[i] * tau + 0.5 * u[i] * tau**2


def retime_toppra(
    waypoints,
    v_max,
    a_max,
    *,
    gridpoints: int | None = None,
    is_valid_config: Callable[[np.ndarray], bool] | None = None,
    check_dt: float = 0.01,
    max_repairs: int = 12,
    certify: Callable[[Trajectory], np.ndarray] | None = None,
    report: Callable[[str], None] | None = None,
    start_time: float = 0.0,
) -> Trajectory:
    """Time-optimal rest-to-rest trajectory through the waypoints (TOPP-RA).

    Path: a natural cubic spline through the (deduplicated) waypoints, parametrised by
    chord length in the metric ``Σ_j (Δq_j / v_max_j)²`` (so s is roughly the time at full
    speed and no joint's units dominate).  Time law: TOPP-RA (reachability analysis with the
    seidel solver) under ``|q̇_j| ≤ v_max_j`` and ``|q̈_j| ≤ a_max_j`` — eq (22) limits when
    the caller derates them — with ṡ = 0 at both ends, and constant path acceleration per
    grid step (``ParametrizeConstAccel``; the spline parametriser overshoots).

    Validity re-check and repair: a spline through planner waypoints leaves the straight
    segments the planner checked (it bulges around corners).  When ``is_valid_config`` is
    given, the trajectory is sampled every ``check_dt`` seconds and the callable is asked
    about every sample.  For each invalid sample the spline knot interval it lies in and its
    two neighbours are bisected by inserting a knot *on the polyline* (the knot intervals
    always lie on a single straight segment, because every waypoint stays a knot), which
    halves the local knot spacing and pulls the spline onto the checked segments there; the
    path is then retimed and re-checked.  After ``max_repairs`` rounds a
    :class:`RetimingError` names the time and nearest waypoint that stay invalid (if the
    polyline itself is invalid there no amount of repair helps).

    Certification: when ``certify`` is given, a trajectory that passes the sampled check is
    handed to it (``certify(traj)`` returns the times it could not prove, empty when the
    whole trajectory is proved, e.g. by :func:`asdtrrt_ompl.trajectory.certify.
    certify_trajectory`), and the knot intervals around those times are bisected and the
    path retimed, as for invalid samples, within the same ``max_repairs`` rounds.  A
    trajectory is returned only when it passes both.

    Limits are verified by sampling every polynomial piece (at least 17 points per grid
    step, at most 1 ms apart); grid steps with an overshoot above 1 % are split, a smaller
    one is removed by rescaling the TOPP-RA limits, and the pass repeated, so the result
    satisfies
    ``|q̇|/v_max ≤ 1`` and ``|q̈|/a_max ≤ 1`` at the checked instants (module docstring).

    Parameters
    ----------
    waypoints : array_like, shape (N, dof)
        Checked joint-space polyline [rad or m].
    v_max, a_max : array_like, shape (dof,)
        Velocity [rad/s, m/s] and acceleration [rad/s², m/s²] limits.
    gridpoints : int, optional
        Target number of TOPP-RA grid steps over the whole path (every knot interval gets at
        least 2).  Default: ``max(200, 12 × number of waypoints)``.
    is_valid_config : callable, optional
        ``is_valid_config(q) -> bool`` for one configuration (collision and task
        constraints).  Without it the spline is not re-checked by sampling.
    check_dt : float
        Re-check sampling step [s] (finer than the 100 ms control cycle).
    max_repairs : int
        Bound on repair rounds.
    certify : callable, optional
        ``certify(traj) -> times`` not proved (see above).
    report : callable, optional
        Gets one line per repair round.
    start_time : float
        Time [s] at which this trajectory starts on the caller's clock (a phase of a task
        starts at the end of the one before): added to every time a report line or an
        error message names, so that they read in the caller's time.  The trajectory
        itself starts at 0.

    Returns
    -------
    Trajectory
        Degree-6 pieces; ``knot_times`` gives the time at every given waypoint;
        ``repairs`` the number of repair rounds used.

    Raises
    ------
    RetimingError
        If TOPP-RA fails or the trajectory is still invalid after ``max_repairs`` rounds.
    """
    w, rep, v, a = retimer_inputs(waypoints, v_max, a_max)
    if w.shape[0] == 1:
        return constant_trajectory(w[0], rep.size, "toppra")
    if not check_dt > 0.0:
        raise ValueError(f"check_dt must be positive, got {check_dt}")

    seg = np.linalg.norm(np.diff(w, axis=0) / v, axis=1)
    s_way = np.concatenate([[0.0], np.cumsum(seg)])
    knots = _Knots(s=s_way, q=w)
    base_target = gridpoints if gridpoints is not None else max(200, 12 * w.shape[0])
    if base_target < 1:
        raise ValueError(f"gridpoints must be positive, got {gridpoints}")

    for repair in range(max_repairs + 1):
        result = _within_limits(knots, v, a, base_target)
        bp, coef, knot_t, grid, sd, u = result
        traj = Trajectory(
            breakpoints=bp,
            coefficients=coef,
            knot_times=knot_t[np.searchsorted(knots.s, s_way)][rep],
            segment_times=np.array([0.0, bp[-1]]),
            method="toppra",
            repairs=repair,
        )
        if is_valid_config is None and certify is None:
            return traj
        t_bad, what = np.zeros(0), ""
        if is_valid_config is not None:
            times = np.append(check_dt * np.arange(int(math.floor(bp[-1] / check_dt)) + 1),
                              bp[-1])
            qs, _, _ = traj.sample(times)
            bad = np.array([not is_valid_config(q) for q in qs])
            t_bad, what = times[bad], f"{int(bad.sum())} of {times.size} samples invalid"
        if not len(t_bad) and certify is not None:
            t_bad = np.asarray(certify(traj), dtype=float)
            what = f"{len(t_bad)} time interval(s) not proved"
        if not len(t_bad):
            return traj
        bad_s = _sample_s(bp, grid, sd, u, t_bad)
        logger.debug("repair %d: %s", repair + 1, what)
        nearest = int(np.argmin(np.abs(s_way[:, None] - bad_s[None, :]).min(axis=1)))
        if report is not None:
            report(f"TOPP-RA repair {repair + 1}: {what}, first at t = "
                   f"{start_time + t_bad[0]:.3f} s "
                   f"(near waypoint {nearest}); knots added there")
        if repair == max_repairs:
            raise RetimingError(
                f"retimed path still invalid after {max_repairs} repair rounds: "
                f"{what}, first at t = {start_time + t_bad[0]:.3f} s of "
                f"{start_time:.3f}-{start_time + bp[-1]:.3f} s, near waypoint "
                f"{nearest}; the checked polyline itself may be invalid there"
            )
        knots = _bisect_around(knots, s_way, w, bad_s)
    raise AssertionError("unreachable")  # pragma: no cover


def _bisect_around(knots: _Knots, s_way, w, bad_s: np.ndarray) -> _Knots:
    """Insert polyline points at the midpoints of the knot intervals around ``bad_s``."""
    n_int = knots.s.size - 1
    k = np.clip(np.searchsorted(knots.s, bad_s, side="right") - 1, 0, n_int - 1)
    # The neighbours too: spline overshoot rings into the adjacent intervals, and keeping
    # neighbouring spacings within a factor 2 keeps the spline from oscillating.
    marked = np.unique(np.clip(np.concatenate([k - 1, k, k + 1]), 0, n_int - 1))
    mid = 0.5 * (knots.s[marked] + knots.s[marked + 1])
    s_new = np.concatenate([knots.s, mid])
    order = np.argsort(s_new, kind="stable")
    s_new = s_new[order]
    q_new = np.concatenate([knots.q, _polyline_points(s_way, w, mid)])[order]
    return _Knots(s=s_new, q=q_new)


def _refine(grid: np.ndarray, steps: np.ndarray) -> np.ndarray:
    """Split the given grid steps (and their neighbours) in two."""
    marked = np.unique(np.clip(np.concatenate([steps - 1, steps, steps + 1]), 0, grid.size - 2))
    return np.sort(np.concatenate([grid, 0.5 * (grid[marked] + grid[marked + 1])]))


def _within_limits(knots: _Knots, v, a, target: int):
    """TOPP-RA passes until sampling finds no limit overshoot (see module docstring).

    TOPP-RA enforces the limits at its gridpoints only; in between, the joint velocity and
    acceleration of the constant-path-acceleration time law can exceed them by O(Δs²).  So
    the grid steps where sampling finds an overshoot are split (locally, leaving the rest of
    the path as fast as it was) while the overshoot is above 1 %; a smaller residual is
    removed by shrinking the TOPP-RA limits by 1/ratio (1/ratio^k on the k-th repeat),
    which lengthens the trajectory by about the overshoot (typically < 0.1 %).
    Returns the accepted pass (as :func:`_toppra_once`).
    """
    scale_v = scale_a = 1.0 - _TOPPRA_MARGIN
    grid = _grid(knots.s, target)
    worst = (np.inf, np.inf)
    rescales = 0
    for _ in range(_MAX_LIMIT_ROUNDS):
        t0 = time.perf_counter()
        result = _toppra_once(knots, v * scale_v, a * scale_a, grid)
        if result is None:
            # A failed pass on a fine path is usually numerical: a finer grid helps.
            grid = _refine(grid, np.arange(grid.size - 1))
            continue
        bp, coef = result[0], result[1]
        traj = Trajectory(bp, coef, np.zeros(0), np.array([0.0, bp[-1]]), "toppra")
        vpk, apk = traj.piece_peaks()
        r_step = np.maximum((vpk / v).max(axis=1), (apk / a).max(axis=1))  # per grid step
        rv, ra = float(np.max(vpk / v)), float(np.max(apk / a))
        logger.debug(
            "TOPP-RA pass: %d steps, T=%.3f s, ratios v=%.6f a=%.6f (%.1f ms)",
            bp.size - 1, bp[-1], rv, ra, 1e3 * (time.perf_counter() - t0),
        )
        if rv <= 1.0 and ra <= 1.0:
            return result
        worst = (rv, ra)
        if max(rv, ra) > 1.0 + 1e-2:
            grid = _refine(grid, np.flatnonzero(r_step > 1.0))
            continue
        # 1/ratio usually suffices; the exponent grows on repeats because an overshoot may
        # sit where the other limit governs the path speed and shrink only slowly.
        rescales += 1
        scale_v *= min(1.0, (1.0 - _TOPPRA_MARGIN) / rv**rescales)
        scale_a *= min(1.0, (1.0 - _TOPPRA_MARGIN) / ra**rescales)
    raise RetimingError(
        f"TOPP-RA could not meet the limits after {_MAX_LIMIT_ROUNDS} passes "
        f"(last sampled ratios v={worst[0]:.6f}, a={worst[1]:.6f})"
    )


__all__ = ["retime_toppra"]
