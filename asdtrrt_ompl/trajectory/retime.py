"""Retiming of joint-space paths under joint velocity and acceleration limits.

Two retimers turn a checked joint-space polyline (planner waypoints) into a trajectory
that starts and ends at rest:

* :func:`retime_toppra` — time-optimal path parametrisation by reachability analysis
  (TOPP-RA, Pham & Pham, IEEE T-RO 2018) of a cubic spline through the waypoints, re-checked
  against the caller's validity test and repaired where the spline leaves checked space.
* :func:`retime_quintic` — the paper's method (Liu, Hu, Xie 2026, §3.3.1, eqs 19-20): one
  rest-to-rest quintic polynomial per segment, each as short as the limits allow.

Limits are those of the paper's §4.2 (revolute 20 °/s, 20 °/s²; prismatic 250 mm/s,
250 mm/s², in SI here), derated for the carried load by eq (22) with
:func:`derated_limits`.

Both retimers return a :class:`Trajectory`: a piecewise polynomial in time, so sampling,
differentiation and joining are exact and vectorised.  Everything here works on plain numpy
arrays (waypoints ``(N, dof)`` in rad or m); the robot and scene enter only through the
``is_valid_config`` callable.

Limit tolerance
---------------
The retimers verify their output by sampling every polynomial piece at
:data:`_CHECK_SAMPLES` points or more, at most 1 ms apart (both ends included), and accept
it only if every ``|q̇_j|/v_max_j`` and ``|q̈_j|/a_max_j`` is at most 1.0.  TOPP-RA enforces
the limits at its gridpoints only, so it is run with limits reduced by
:data:`_TOPPRA_MARGIN` (1e-5); grid steps where sampling finds an overshoot are split, and
a residual below 1 % is removed by rescaling the TOPP-RA limits, so that a check at
any other instants (e.g. :func:`limit_ratios` every 1-10 ms) stays within ``1 + 1e-6``
(:data:`RATIO_TOLERANCE`; between 1 ms samples a smooth piece moves by O(h²)); in the tests
and benchmark it is ≤ 1.0.  The quintic durations are closed-form minima, so their binding
joint reaches the limit to within rounding (~1e-15).
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from asdtrrt_ompl.errors import RetimingError

logger = logging.getLogger(__name__)

#: Largest limit ratio above 1.0 that any check of a retimed trajectory may find (rounding).
RATIO_TOLERANCE = 1e-6

#: Two consecutive waypoints closer than this (max-abs, rad or m) are one waypoint.
DUPLICATE_TOLERANCE = 1e-9

#: Peak speed of the rest-to-rest quintic h(x) = 10x³ - 15x⁴ + 6x⁵: max h' = 15/8 at x = 1/2.
QUINTIC_PEAK_VELOCITY = 1.875
#: Peak acceleration of the same quintic: max |h''| = 10/√3 at x = 1/2 ∓ √3/6.
QUINTIC_PEAK_ACCELERATION = 10.0 / math.sqrt(3.0)

# Samples per polynomial piece (both ends included) for the internal limit check.
_CHECK_SAMPLES = 17
# ... and at most this far apart [s] (pieces near rest can last a second).
_CHECK_MAX_STEP = 1e-3
# TOPP-RA limits are shrunk by this relative margin so that between-sample extremes of the
# constant-acceleration parametrisation stay inside the true limits.
_TOPPRA_MARGIN = 1e-5
# TOPP-RA passes allowed for meeting the limits (grid refinements, then rescalings).
_MAX_LIMIT_ROUNDS = 12



# --------------------------------------------------------------------------------------
# Limits
# --------------------------------------------------------------------------------------


def derated_limits(
    v_max: np.ndarray, a_max: np.ndarray, load_mass: float, payload_capacity: float
) -> tuple[np.ndarray, np.ndarray]:
    """Joint limits derated for a carried load, eq (22).

    ``|q̇| ≤ v_max (1 - m/m_max)`` and ``|q̈| ≤ a_max (1 - m/m_max)``.

    Parameters
    ----------
    v_max, a_max : array_like, shape (dof,)
        Unloaded velocity [rad/s or m/s] and acceleration [rad/s² or m/s²] limits.
    load_mass : float
        Carried mass m [kg] (0 when nothing is held).
    payload_capacity : float
        Rated payload m_max [kg]; must exceed ``load_mass``.

    Returns
    -------
    v, a : ndarray, shape (dof,)
        New arrays (the inputs are not modified).
    """
    v = _positive_vector(v_max, "v_max")
    a = _positive_vector(a_max, "a_max")
    if not payload_capacity > 0.0:
        raise ValueError(f"payload_capacity must be positive, got {payload_capacity}")
    if not 0.0 <= load_mass < payload_capacity:
        raise ValueError(
            f"load_mass must be in [0, payload_capacity={payload_capacity}), got {load_mass}"
        )
    factor = 1.0 - load_mass / payload_capacity
    return v * factor, a * factor


def _positive_vector(x, name: str, dof: int | None = None) -> np.ndarray:
    arr = np.array(x, dtype=float)
    if arr.ndim != 1 or (dof is not None and arr.shape[0] != dof):
        want = f"({dof},)" if dof is not None else "(dof,)"
        raise ValueError(f"{name} must have shape {want}, got {arr.shape}")
    if not np.all(np.isfinite(arr)) or np.any(arr <= 0.0):
        raise ValueError(f"{name} must be finite and positive, got {arr}")
    return arr


# --------------------------------------------------------------------------------------
# Trajectory
# --------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class Trajectory:
    """A joint trajectory as a piecewise polynomial in time, starting at t = 0.

    On piece ``i`` (``breakpoints[i] ≤ t < breakpoints[i+1]``) with ``τ = t - breakpoints[i]``,
    ``q(t) = Σ_k coefficients[i, k] τ^k``.

    Attributes
    ----------
    breakpoints : ndarray, shape (M+1,)
        Piece boundaries [s], non-decreasing, ``breakpoints[0] == 0``.
    coefficients : ndarray, shape (M, degree+1, dof)
        Power-basis coefficients in the local time τ, lowest order first.
    knot_times : ndarray, shape (K,)
        Time at which the trajectory passes each waypoint given to the retimer, in the
        order given (duplicates included); for a concatenation, the segments' lists joined.
    segment_times : ndarray, shape (S+1,)
        Start and end times of the S joined segments (``[0, T]`` for one segment); every
        segment is at rest at both of its ends.
    method : str
        ``"toppra"``, ``"quintic"`` or ``"+"``-joined names for a concatenation.
    repairs : int
        Number of re-check/repair rounds TOPP-RA needed (summed over segments).
    """

    breakpoints: np.ndarray
    coefficients: np.ndarray
    knot_times: np.ndarray
    segment_times: np.ndarray
    method: str
    repairs: int = 0
    _deriv: tuple = field(init=False, repr=False)

    def __post_init__(self) -> None:
        bp = np.array(self.breakpoints, dtype=float)
        c = np.array(self.coefficients, dtype=float)
        if bp.ndim != 1 or bp.size < 2 or bp[0] != 0.0 or np.any(np.diff(bp) < 0.0):
            raise ValueError("breakpoints must be non-decreasing, start at 0, length >= 2")
        if c.ndim != 3 or c.shape[0] != bp.size - 1:
            raise ValueError(f"coefficients must have shape (M, deg+1, dof), got {c.shape}")
        kt = np.array(self.knot_times, dtype=float)
        st = np.array(self.segment_times, dtype=float)
        # Frozen and read-only: callers get views they cannot corrupt.
        for arr in (bp, c, kt, st):
            arr.setflags(write=False)
        object.__setattr__(self, "breakpoints", bp)
        object.__setattr__(self, "coefficients", c)
        object.__setattr__(self, "knot_times", kt)
        object.__setattr__(self, "segment_times", st)
        d1 = _derivative(c)
        object.__setattr__(self, "_deriv", (c, d1, _derivative(d1)))

    @property
    def duration(self) -> float:
        """Total duration T [s]."""
        return float(self.breakpoints[-1])

    @property
    def dof(self) -> int:
        """Number of joints."""
        return int(self.coefficients.shape[2])

    def sample(self, t) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Positions, velocities and accelerations at times ``t``.

        Parameters
        ----------
        t : float or array_like, shape (n,)
            Times in ``[0, T]`` [s] (a 1e-9 s excess is clipped; more raises ``ValueError``).

        Returns
        -------
        q, qd, qdd : ndarray, shape (n, dof), or (dof,) for a scalar ``t``
            At a breakpoint the piece to the right is used (accelerations may jump there).
        """
        scalar = np.ndim(t) == 0
        ts = np.atleast_1d(np.asarray(t, dtype=float))
        T = self.duration
        if ts.size and (ts.min() < -1e-9 or ts.max() > T + 1e-9 or not np.all(np.isfinite(ts))):
            raise ValueError(f"sample times must lie in [0, {T}], got [{ts.min()}, {ts.max()}]")
        ts = np.clip(ts, 0.0, T)
        m = self.coefficients.shape[0]
        idx = np.clip(np.searchsorted(self.breakpoints, ts, side="right") - 1, 0, m - 1)
        tau = ts - self.breakpoints[idx]
        out = tuple(_horner(c, idx, tau) for c in self._deriv)
        if scalar:
            return out[0][0], out[1][0], out[2][0]
        return out

    def sample_uniform(
        self, dt: float = 0.1
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Sample at the control cycle ``dt`` (the paper's 100 ms, §4.2), t = 0 and t = T included.

        Times are ``0, dt, 2 dt, …`` below T, then T itself; the last step may be shorter
        than ``dt`` so that the final rest state is in the table.

        Returns
        -------
        times : ndarray, shape (n,)
        q, qd, qdd : ndarray, shape (n, dof)
        """
        if not dt > 0.0:
            raise ValueError(f"dt must be positive, got {dt}")
        T = self.duration
        n = int(math.floor(T / dt + 1e-9)) + 1
        times = dt * np.arange(n)
        times = times[times < T - 1e-9]
        times = np.append(times, T)
        q, qd, qdd = self.sample(times)
        return times, q, qd, qdd

    def piece_extremes(
        self, samples: int = _CHECK_SAMPLES, max_step: float = _CHECK_MAX_STEP
    ) -> tuple[np.ndarray, np.ndarray]:
        """Largest |q̇_j| and |q̈_j| found by sampling every piece (see :meth:`piece_peaks`).

        Returns two arrays of shape (dof,).
        """
        vp, ap = self.piece_peaks(samples, max_step)
        return vp.max(axis=0), ap.max(axis=0)

    def piece_peaks(
        self, samples: int = _CHECK_SAMPLES, max_step: float = _CHECK_MAX_STEP
    ) -> tuple[np.ndarray, np.ndarray]:
        """Largest |q̇_j| and |q̈_j| on each piece, by sampling.

        Each piece is sampled at ``samples`` evenly spaced points or more, so that samples
        are at most ``max_step`` seconds apart; both ends of every piece are included, so the
        left and right limits at breakpoints are both seen.  Returns two arrays (M, dof).
        """
        _, d1, d2 = self._deriv
        dts = np.diff(self.breakpoints)
        counts = np.maximum(samples, np.ceil(dts / max_step).astype(int) + 1)
        vpk = np.zeros((dts.size, self.dof))
        apk = np.zeros((dts.size, self.dof))
        bounds = np.concatenate([[0], np.cumsum(counts)])
        # Chunks of about 65536 samples so that long trajectories need no huge temporaries.
        chunk_starts = np.searchsorted(bounds, np.arange(0, bounds[-1], 65536), side="right") - 1
        edges = np.append(np.unique(chunk_starts), dts.size)
        for lo, hi in zip(edges[:-1], edges[1:], strict=True):
            idx = np.repeat(np.arange(lo, hi), counts[lo:hi])
            # Position of each sample within its piece: 0, 1/(n-1), …, 1.
            first = np.repeat(bounds[lo:hi] - bounds[lo], counts[lo:hi])
            frac = (np.arange(idx.size) - first) / (counts[idx] - 1)
            tau = dts[idx] * frac
            starts = bounds[lo:hi] - bounds[lo]
            vpk[lo:hi] = np.maximum.reduceat(np.abs(_horner(d1, idx, tau)), starts, axis=0)
            apk[lo:hi] = np.maximum.reduceat(np.abs(_horner(d2, idx, tau)), starts, axis=0)
        return vpk, apk


def _derivative(c: np.ndarray) -> np.ndarray:
    """Coefficients of the time derivative of every piece (same layout as ``c``)."""
    if c.shape[1] == 1:
        return np.zeros_like(c)
    return c[:, 1:, :] * np.arange(1, c.shape[1], dtype=float)[:, None]


def _horner(c: np.ndarray, idx: np.ndarray, tau: np.ndarray) -> np.ndarray:
    """Evaluate pieces ``idx`` of coefficients ``c`` (M, deg+1, dof) at local times ``tau``."""
    out = c[idx, -1, :].copy()
    for k in range(c.shape[1] - 2, -1, -1):
        out *= tau[:, None]
        out += c[idx, k, :]
    return out


def concatenate(trajectories: Sequence[Trajectory]) -> Trajectory:
    """Join trajectories one after the other in time.

    Each must end where the next starts, at rest (they do when made by the retimers here,
    e.g. one per task segment with grasp and release at the joints), so the result has
    continuous position and velocity.

    Raises
    ------
    ValueError
        If the list is empty, the joint counts differ, or a junction is not continuous
        (position gap or non-zero velocity above 1e-6).
    """
    trajs = list(trajectories)
    if not trajs:
        raise ValueError("concatenate needs at least one trajectory")
    dof = trajs[0].dof
    for i, (a, b) in enumerate(zip(trajs[:-1], trajs[1:], strict=True)):
        if b.dof != dof:
            raise ValueError(f"trajectory {i + 1} has {b.dof} joints, expected {dof}")
        qa, qda, _ = a.sample(a.duration)
        qb, qdb, _ = b.sample(0.0)
        if np.max(np.abs(qa - qb)) > 1e-6:
            raise ValueError(
                f"trajectory {i} ends at {qa} but trajectory {i + 1} starts at {qb}"
            )
        if max(np.max(np.abs(qda)), np.max(np.abs(qdb))) > 1e-6:
            raise ValueError(f"junction {i}/{i + 1} is not at rest")
    degree = max(t.coefficients.shape[1] for t in trajs)
    bps, coefs, knots, segs = [np.zeros(1)], [], [], [np.zeros(1)]
    offset = 0.0
    for t in trajs:
        knots.append(t.knot_times + offset)
        segs.append(t.segment_times[1:] + offset)
        if t.duration > 0.0:
            # Zero-duration segments add knots but no pieces (a constant would be empty).
            c = np.zeros((t.coefficients.shape[0], degree, dof))
            c[:, : t.coefficients.shape[1], :] = t.coefficients
            coefs.append(c)
            bps.append(t.breakpoints[1:] + offset)
        offset += t.duration
    if not coefs:  # every segment has zero duration: a constant trajectory
        coefs.append(trajs[0].coefficients[:1, :1, :].copy())
        bps.append(np.zeros(1))
    return Trajectory(
        breakpoints=np.concatenate(bps),
        coefficients=np.concatenate(coefs, axis=0),
        knot_times=np.concatenate(knots),
        segment_times=np.concatenate(segs),
        method="+".join(t.method for t in trajs),
        repairs=sum(t.repairs for t in trajs),
    )


def limit_ratios(
    traj: Trajectory, v_max: np.ndarray, a_max: np.ndarray, dt: float = 0.01
) -> tuple[float, float]:
    """Largest ``|q̇_j|/v_max_j`` and ``|q̈_j|/a_max_j`` over samples every ``dt`` (and t = T).

    Parameters
    ----------
    traj : Trajectory
    v_max, a_max : array_like, shape (dof,) or (S, dof)
        Limits; with one row per segment of ``traj.segment_times`` (e.g. unloaded limits
        before the grasp and eq (22)-derated ones while the pipe is carried), each sample is
        compared with the limits of the segment it lies in.
    dt : float
        Sampling step [s]; choose it finer than the 100 ms control cycle.

    Returns
    -------
    max_velocity_ratio, max_acceleration_ratio : float
    """
    if not dt > 0.0:
        raise ValueError(f"dt must be positive, got {dt}")
    T = traj.duration
    times = np.append(dt * np.arange(int(math.floor(T / dt)) + 1), T)
    times = times[times <= T]
    _, qd, qdd = traj.sample(times)
    v = np.array(v_max, dtype=float)
    a = np.array(a_max, dtype=float)
    if v.ndim == 2 or a.ndim == 2:
        n_seg = traj.segment_times.size - 1
        v = np.broadcast_to(v, (n_seg, traj.dof))
        a = np.broadcast_to(a, (n_seg, traj.dof))
        seg = np.clip(np.searchsorted(traj.segment_times, times, side="right") - 1, 0, n_seg - 1)
        v, a = v[seg], a[seg]
    if np.any(v <= 0.0) or np.any(a <= 0.0):
        raise ValueError("limits must be positive")
    return float(np.max(np.abs(qd) / v)), float(np.max(np.abs(qdd) / a))


# --------------------------------------------------------------------------------------
# Waypoint preparation
# --------------------------------------------------------------------------------------


def _prepare(waypoints) -> tuple[np.ndarray, np.ndarray]:
    """Validate waypoints and drop consecutive duplicates.

    Returns the distinct waypoints and, for every given waypoint, the index of its distinct
    representative (so knot times can be reported for the caller's own list).
    """
    w = np.array(waypoints, dtype=float)
    if w.ndim != 2 or w.shape[0] < 1:
        raise ValueError(f"waypoints must have shape (N, dof) with N >= 1, got {w.shape}")
    if not np.all(np.isfinite(w)):
        raise ValueError("waypoints must be finite")
    keep = np.ones(w.shape[0], dtype=bool)
    # Compare with the last kept waypoint, not the previous one, so slow drifts of tiny
    # steps are not all dropped.
    last = 0
    for i in range(1, w.shape[0]):
        keep[i] = np.max(np.abs(w[i] - w[last])) > DUPLICATE_TOLERANCE
        if keep[i]:
            last = i
    rep = np.cumsum(keep) - 1
    return w[keep], rep


def polyline_distance(polyline: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Euclidean distance in joint space from each configuration to a polyline.

    Parameters
    ----------
    polyline : ndarray, shape (N, dof)
    q : ndarray, shape (n, dof) or (dof,)

    Returns
    -------
    ndarray, shape (n,) (or a float for a single configuration)
    """
    p = np.asarray(polyline, dtype=float)
    x = np.atleast_2d(np.asarray(q, dtype=float))
    if p.shape[0] == 1:
        d = np.linalg.norm(x - p[0], axis=1)
    else:
        a, b = p[:-1], p[1:]
        ab = b - a
        len2 = np.maximum(np.einsum("ij,ij->i", ab, ab), 1e-300)
        d = np.full(x.shape[0], np.inf)
        # Chunked over samples: (chunk, segments, dof) temporaries stay small.
        for s in range(0, x.shape[0], 2048):
            xs = x[s : s + 2048]
            ax = xs[:, None, :] - a[None, :, :]
            u = np.clip(np.einsum("nkj,kj->nk", ax, ab) / len2, 0.0, 1.0)
            diff = ax - u[:, :, None] * ab[None, :, :]
            d[s : s + 2048] = np.sqrt(np.einsum("nkj,nkj->nk", diff, diff).min(axis=1))
    return d if np.ndim(q) > 1 else float(d[0])


# --------------------------------------------------------------------------------------
# Quintic segments, eqs (19)-(20)
# --------------------------------------------------------------------------------------


def quintic_segment_duration(displacement, v_max, a_max) -> float:
    """Shortest duration of a rest-to-rest quintic within the limits.

    For ``q(t) = q0 + D h(t/T)``, ``h(x) = 10x³ - 15x⁴ + 6x⁵`` (eq 19 with v = a = 0 at both
    ends), ``max |q̇| = 1.875 |D|/T`` and ``max |q̈| = (10/√3) |D|/T²`` (eq 20), so

        T = max_j max(1.875 |D_j| / v_max_j, sqrt(5.7735 |D_j| / a_max_j)).
    """
    d = np.abs(np.asarray(displacement, dtype=float))
    t_v = QUINTIC_PEAK_VELOCITY * d / v_max
    t_a = np.sqrt(QUINTIC_PEAK_ACCELERATION * d / a_max)
    return float(np.max(np.maximum(t_v, t_a)))


def retime_quintic(waypoints, v_max, a_max) -> Trajectory:
    """The paper's retimer (§3.3.1, eqs 19-20): one rest-to-rest quintic per segment.

    Between consecutive waypoints every joint follows
    ``q(t) = q_k + (q_{k+1} - q_k)(10x³ - 15x⁴ + 6x⁵)``, ``x = t/T_k``: eq (19) with the
    boundary conditions p0 = q_k, pf = q_{k+1}, v0 = vf = a0 = af = 0, as in the paper's
    linkage mode that stops at each point.  Because all joints share one scalar profile the
    motion stays exactly on the straight joint-space segment the planner checked, so no
    re-check is needed.  Each ``T_k`` is the minimum that keeps every joint within its
    velocity and acceleration limits (:func:`quintic_segment_duration`).

    Parameters
    ----------
    waypoints : array_like, shape (N, dof)
        Joint waypoints [rad or m]; consecutive duplicates are dropped.
    v_max, a_max : array_like, shape (dof,)
        Velocity and acceleration limits (already derated by eq (22) if carrying).

    Returns
    -------
    Trajectory
        Degree-5 pieces; ``knot_times`` gives the arrival time at every given waypoint.
    """
    w, rep = _prepare(waypoints)
    dof = w.shape[1]
    v = _positive_vector(v_max, "v_max", dof)
    a = _positive_vector(a_max, "a_max", dof)
    if w.shape[0] == 1:
        return _constant(w[0], rep.size, "quintic")
    disp = np.diff(w, axis=0)
    durations = np.array([quintic_segment_duration(d, v, a) for d in disp])
    m = disp.shape[0]
    c = np.zeros((m, 6, dof))
    c[:, 0, :] = w[:-1]
    c[:, 3, :] = 10.0 * disp / durations[:, None] ** 3
    c[:, 4, :] = -15.0 * disp / durations[:, None] ** 4
    c[:, 5, :] = 6.0 * disp / durations[:, None] ** 5
    bp = np.concatenate([[0.0], np.cumsum(durations)])
    return Trajectory(
        breakpoints=bp,
        coefficients=c,
        knot_times=bp[rep],
        segment_times=np.array([0.0, bp[-1]]),
        method="quintic",
    )


def _constant(q: np.ndarray, n_knots: int, method: str) -> Trajectory:
    c = np.asarray(q, dtype=float).reshape(1, 1, -1)
    return Trajectory(
        breakpoints=np.zeros(2),
        coefficients=c,
        knot_times=np.zeros(n_knots),
        segment_times=np.zeros(2),
        method=method,
    )


# --------------------------------------------------------------------------------------
# TOPP-RA
# --------------------------------------------------------------------------------------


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
        constraints).  Without it the spline is not re-checked.
    check_dt : float
        Re-check sampling step [s] (finer than the 100 ms control cycle).
    max_repairs : int
        Bound on repair rounds.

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
    w, rep = _prepare(waypoints)
    dof = w.shape[1]
    v = _positive_vector(v_max, "v_max", dof)
    a = _positive_vector(a_max, "a_max", dof)
    if w.shape[0] == 1:
        return _constant(w[0], rep.size, "toppra")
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
        if is_valid_config is None:
            return traj
        times = np.append(check_dt * np.arange(int(math.floor(bp[-1] / check_dt)) + 1), bp[-1])
        qs, _, _ = traj.sample(times)
        bad = np.array([not is_valid_config(q) for q in qs])
        if not bad.any():
            return traj
        bad_s = _sample_s(bp, grid, sd, u, times[bad])
        logger.debug("repair %d: %d invalid samples", repair + 1, int(bad.sum()))
        if repair == max_repairs:
            t_bad = times[bad]
            nearest = int(np.argmin(np.abs(s_way[:, None] - bad_s[None, :]).min(axis=1)))
            raise RetimingError(
                f"retimed path still invalid after {max_repairs} repair rounds: "
                f"{int(bad.sum())} of {times.size} samples, first at t = {t_bad[0]:.3f} s "
                f"of {bp[-1]:.3f} s, near waypoint {nearest}; the checked polyline itself "
                f"may be invalid there"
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
