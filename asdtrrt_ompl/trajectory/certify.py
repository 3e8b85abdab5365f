"""Certify a time-parameterised trajectory between its knots: proved, not sampled.

A retimed :class:`~asdtrrt_ompl.trajectory.trajectory.Trajectory` is a polynomial in time on
each piece.  Over a time interval inside one piece the Bernstein coefficients of every
joint's polynomial bound its range (:func:`joint_boxes`), so the whole motion over the
interval lies in a box ``|q_i - c_i| <= h_i``; a checker that proves the box
(``covers_box(c, h)``: the swept certificate's margin at ``c`` exceeds ``Σ_i R_i h_i`` for
every group, :meth:`~asdtrrt_ompl.collision.certificate.MotionCertificate.covers_box`)
proves every instant of the interval.  An interval that is not proved is split in two, and
again, down to :data:`MIN_INTERVAL` (or until a configuration of it fails the state check);
what is still not proved is reported back (:class:`Certification`), for the caller to
repair or refuse.

Each time span is certified with its own checker (:class:`Span`): the task's free and
carried phases, and the straight lines that exempt their contacts, by time.  The
certificate does not care how the trajectory was made (TOPP-RA's spline, quintics,
staggered quintics): only its polynomials are read.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from asdtrrt_ompl.trajectory.trajectory import Trajectory

#: Shortest time interval [s] split further; a shorter one that is not proved is reported.
MIN_INTERVAL = 1e-5

#: Added to every box half-width [rad or m]: the root finding and the evaluation round.
ROUNDING = 1e-9



@dataclass(frozen=True)
class Span:
    """A time span and the checker that must prove it.

    Attributes
    ----------
    name : str
        For reports (a segment name).
    start, end : float
        Times [s] (``start <= end``).
    covers_box : callable
        ``covers_box(centre, halfwidth) -> bool``: True only if every configuration of the
        box keeps every required distance.
    prepare : callable, optional
        ``prepare(centres)`` is called with the centres of a round of boxes before they are
        proved one by one (the certificate evaluates their cheap bounds together).
    is_valid : callable, optional
        ``is_valid(q)``: the state check of the same requirements.  An interval whose box
        is not proved and whose middle configuration fails it is bad as it stands (no
        splitting: a trajectory that leaves its clearance for a second costs a few checks,
        not a million).
    """

    name: str
    start: float
    end: float
    covers_box: Callable[[np.ndarray, np.ndarray], bool]
    prepare: Callable[[Sequence[np.ndarray]], None] | None = None
    is_valid: Callable[[np.ndarray], bool] | None = None


@dataclass(frozen=True)
class Certification:
    """What :func:`certify_trajectory` found.

    Attributes
    ----------
    proved : bool
        True if every instant of every span is proved.
    bad : tuple of (str, float, float)
        (span name, start, end) of the intervals that were not proved (merged where they
        touch): of :data:`MIN_INTERVAL` or less, or with a middle configuration that fails
        the span's state check.
    intervals : int
        Intervals proved (the boxes of the proof).
    checks : int
        Box checks made.
    seconds : float
        Time taken.
    """

    proved: bool
    bad: tuple[tuple[str, float, float], ...]
    intervals: int
    checks: int
    seconds: float

    @property
    def bad_times(self) -> np.ndarray:
        """The ends and the middle of every bad interval [s] (where to repair)."""
        return np.array([t for _, a, b in self.bad for t in (a, 0.5 * (a + b), b)])


def joint_boxes(traj: Trajectory, pieces: np.ndarray, t0: np.ndarray, t1: np.ndarray
                ) -> tuple[np.ndarray, np.ndarray]:
    """Boxes holding the motion over the time intervals ``[t0[k], t1[k]]``, each inside
    piece ``pieces[k]``: centres and half-widths, (K, dof) each.

    On ``[a, b]`` a piece ``q(τ) = Σ_m c_m τ^m`` is ``p(u) = Σ_k p_k u^k`` with
    ``τ = a + (b - a) u``, ``u`` in [0, 1]; in the Bernstein basis of its degree its
    coefficients bound it (a Bernstein polynomial is a convex combination of its
    coefficients on [0, 1]), and the first and last are its values at the ends.  So the
    box is sound without finding any root, and tight to O((b - a)²); it is widened by
    :data:`ROUNDING`.
    """
    pieces = np.asarray(pieces, dtype=int)
    start = traj.breakpoints[pieces]
    a = np.asarray(t0, dtype=float) - start
    width = np.asarray(t1, dtype=float) - np.asarray(t0, dtype=float)
    C = traj.coefficients[pieces]                          # (K, n + 1, dof)
    n = C.shape[1] - 1
    shift, bernstein = _bases(n)
    # p_k = width^k Σ_m binom(m, k) a^(m - k) c_m
    exponents = np.maximum(np.arange(n + 1)[None, :] - np.arange(n + 1)[:, None], 0)
    A = shift[None] * a[:, None, None] ** exponents[None]  # (K, n + 1, n + 1)
    P = np.matmul(A, C) * (width[:, None] ** np.arange(n + 1))[:, :, None]
    B = np.matmul(bernstein[None], P)                      # Bernstein coefficients
    lo, hi = B.min(axis=1), B.max(axis=1)
    return 0.5 * (lo + hi), 0.5 * (hi - lo) + ROUNDING


def _bases(n: int) -> tuple[np.ndarray, np.ndarray]:
    """``binom(m, k)`` for m >= k (the Taylor shift) and the power-to-Bernstein matrix
    ``binom(i, k) / binom(n, k)`` for k <= i, of degree ``n``."""
    shift = np.zeros((n + 1, n + 1))
    to_bernstein = np.zeros((n + 1, n + 1))
    for k in range(n + 1):
        for m in range(k, n + 1):
            shift[k, m] = math.comb(m, k)
        for i in range(k, n + 1):
            to_bernstein[i, k] = math.comb(i, k) / math.comb(n, k)
    return shift, to_bernstein


def certify_trajectory(traj: Trajectory, spans: Sequence[Span], *,
                       min_interval: float = MIN_INTERVAL,
                       report: Callable[[str], None] | None = None,
                       start_time: float = 0.0) -> Certification:
    """Prove every instant of ``spans`` of ``traj`` (module docstring).

    The spans' intervals start as the trajectory's pieces inside them; each round proves
    its boxes (``prepare`` first), splits the unproved ones at their middle and goes on
    until none is left or only ones shorter than ``min_interval``.  ``report`` gets one
    line per span, its times on the caller's clock: ``start_time`` [s] (when ``traj``
    starts there, e.g. a task's carried phase at the grasp) added to the trajectory's own.
    """
    t_start = time.perf_counter()
    bp = traj.breakpoints
    n_pieces = len(bp) - 1
    bad: list[tuple[str, float, float]] = []
    intervals = checks = 0
    for span in spans:
        t_span = time.perf_counter()
        lo, hi = max(0.0, span.start), min(traj.duration, span.end)
        cuts = np.unique(np.concatenate([[lo, hi], bp[(bp > lo) & (bp < hi)]]))
        todo = [(float(a), float(b)) for a, b in zip(cuts[:-1], cuts[1:], strict=True)
                if b > a]
        if not todo:                                       # a span of one instant
            todo = [(lo, lo)]
        proved_here, span_bad = 0, []
        while todo:
            t0 = np.array([a for a, _ in todo])
            t1 = np.array([b for _, b in todo])
            pieces = np.clip(np.searchsorted(bp, 0.5 * (t0 + t1), side="right") - 1, 0,
                             n_pieces - 1)
            centres, halves = joint_boxes(traj, pieces, t0, t1)
            if span.prepare is not None and len(todo) > 1:
                span.prepare(list(centres))
            boxes = list(zip(todo, centres, halves, strict=True))
            todo = []
            for (a, b), centre, half in boxes:
                checks += 1
                if span.covers_box(centre, half):
                    proved_here += 1
                    continue
                mid = 0.5 * (a + b)
                if b - a > min_interval and (span.is_valid is None
                                             or span.is_valid(traj.sample(mid)[0])):
                    todo += [(a, mid), (mid, b)]
                else:
                    span_bad.append((span.name, a, b))
        intervals += proved_here
        bad += _merge(span_bad)
        if report is not None:
            state = "proved" if not span_bad else f"{len(_merge(span_bad))} interval(s) NOT proved"
            report(f"certify {span.name} ({start_time + lo:.2f}-{start_time + hi:.2f} s): "
                   f"{proved_here} intervals, "
                   f"{state}, {time.perf_counter() - t_span:.2f} s")
    return Certification(not bad, tuple(bad), intervals, checks,
                         time.perf_counter() - t_start)


def _merge(bad: list[tuple[str, float, float]]) -> list[tuple[str, float, float]]:
    """Touching intervals of one span as one."""
    out: list[tuple[str, float, float]] = []
    for name, a, b in sorted(bad, key=lambda x: x[1]):
        if out and out[-1][0] == name and a <= out[-1][2] + 1e-12:
            out[-1] = (name, out[-1][1], max(b, out[-1][2]))
        else:
            out.append((name, a, b))
    return out


def span_times(knot_times: np.ndarray, counts: Sequence[int]) -> list[tuple[float, float]]:
    """(start, end) of consecutive runs of waypoints: run k has ``counts[k]`` waypoints and
    shares its first with the previous run's last (a joined path)."""
    out, first = [], 0
    for n in counts:
        last = first + n - 1
        out.append((float(knot_times[first]), float(knot_times[last])))
        first = last
    return out


__all__ = ["Certification", "MIN_INTERVAL", "ROUNDING", "Span", "certify_trajectory",
           "joint_boxes", "span_times"]
