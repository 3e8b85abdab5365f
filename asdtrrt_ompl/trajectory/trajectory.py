"""The retimed joint trajectory: a piecewise polynomial in time, its sampling and joining.

Both retimers (:mod:`asdtrrt_ompl.trajectory.toppra_retime` and
:mod:`asdtrrt_ompl.trajectory.quintic`) return a :class:`Trajectory`, so sampling,
differentiation and joining are exact and vectorised.  Also here: the waypoint preparation
both retimers share (validation, dropping consecutive duplicates), the limit check of a
finished trajectory (:func:`limit_ratios`, within :data:`RATIO_TOLERANCE` of 1.0 for the
retimers' output) and the joint-space distance to a polyline (:func:`polyline_distance`).
Everything works on plain numpy arrays (waypoints ``(N, dof)`` in rad or m).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from asdtrrt_ompl.trajectory.limits import positive_vector

#: Largest limit ratio above 1.0 that any check of a retimed trajectory may find (rounding).
RATIO_TOLERANCE = 1e-6

#: Two consecutive waypoints closer than this (max-abs, rad or m) are one waypoint.
DUPLICATE_TOLERANCE = 1e-9

# Samples per polynomial piece (both ends included) for the internal limit check.
_CHECK_SAMPLES = 17
# ... and at most this far apart [s] (pieces near rest can last a second).
_CHECK_MAX_STEP = 1e-3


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


def prepare_waypoints(waypoints) -> tuple[np.ndarray, np.ndarray]:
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


def retimer_inputs(waypoints, v_max, a_max
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """A retimer's inputs, validated: the distinct waypoints and every given waypoint's
    representative (:func:`prepare_waypoints`), and the velocity and acceleration limits,
    finite, positive and one per joint."""
    w, rep = prepare_waypoints(waypoints)
    dof = w.shape[1]
    return w, rep, positive_vector(v_max, "v_max", dof), positive_vector(a_max, "a_max", dof)


def constant_trajectory(q: np.ndarray, n_knots: int, method: str) -> Trajectory:
    """A zero-duration trajectory resting at ``q`` (a path of one distinct waypoint)."""
    c = np.asarray(q, dtype=float).reshape(1, 1, -1)
    return Trajectory(
        breakpoints=np.zeros(2),
        coefficients=c,
        knot_times=np.zeros(n_knots),
        segment_times=np.zeros(2),
        method=method,
    )


__all__ = ["DUPLICATE_TOLERANCE", "RATIO_TOLERANCE", "Trajectory", "concatenate",
           "constant_trajectory", "limit_ratios", "polyline_distance", "prepare_waypoints",
           "retimer_inputs"]
