"""Certificate of swept motions: conservative advancement over a checker's distance bounds.

Paper §3.2 checks only the pipe ends at path points; we certify the whole arm and pipe over
the whole motion.  Along a straight joint-space segment q(t) = q_a + t (q_b − q_a), t in
[0, 1], no point of body b moves more than ``B_b |t − t'|`` with ``B_b = R_b · |q_b − q_a|``
(``robot.reach_bounds(body=b)``, the lever arm of the 4 m pipe included).  So if body b has
clearance c_b at q(t), it is collision-free for |t' − t| < c_b / B_b; a self-collision pair
(A, B) moves apart or together no faster than the joints between them move B, bounded by
the larger of the two bodies' R.  The checked configurations' balls are grown until they
cover [0, 1].  The radius each configuration certifies, from its group clearances refined
only as far as needed, is :mod:`asdtrrt_ompl.collision.clearance_radius`'s; this module
holds what is certified with it: chords (:meth:`MotionCertificate.check_motion`), curves by
dense chords (:meth:`MotionCertificate.check_path`) and boxes of configurations around a
centre (:meth:`MotionCertificate.covers_box`: a retimed trajectory over a time interval,
:mod:`asdtrrt_ompl.trajectory.certify`).  The clearances bound margins (distance less the
required distance), so a certified motion keeps every required distance everywhere along it.

The configurations a check is sure to look at (a chord's ends, the sample points of a curve,
the midpoints of one round of gap splitting) get their cheap bounds together; they are then
certified one by one in the order the interval covering needs, with the same values.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import numpy as np

from asdtrrt_ompl.collision.clearance_radius import ClearanceRadii


class MotionCertificate(ClearanceRadii):
    """Swept-motion checks of one :class:`~asdtrrt_ompl.collision.checker.CollisionChecker`.

    Certifies with the radii of :class:`~asdtrrt_ompl.collision.clearance_radius.ClearanceRadii`
    (its groups, levels and remembered clearances).  The checker's counters count the checks
    made here (``n_motion_checks``; the end state's ``is_valid`` is not a state check of its
    own).

    Parameters
    ----------
    checker : CollisionChecker
        Supplies the robot, the pairs, the bounds, the tolerance, the placements and the
        counters.
    """

    def covers_box(self, centre: np.ndarray, halfwidth: np.ndarray) -> bool:
        """True if every configuration q with ``|q_i - centre_i| <= halfwidth_i`` keeps every
        required distance (margin > 0), the box lying within the joint limits.

        Any such q is within ``B_g = R_g . halfwidth`` of ``centre`` for every point of group
        g, so a margin above ``B_g`` at the centre proves the box.  Groups are refined until
        decided (no tolerance: the caller bisects boxes that fail).
        """
        centre = np.asarray(centre, dtype=float)
        halfwidth = np.asarray(halfwidth, dtype=float)
        lo, hi = self.checker.lower, self.checker.upper
        if np.any(centre - halfwidth < lo - 1e-12) or np.any(centre + halfwidth > hi + 1e-12):
            return False
        reach = (self.group_reach @ halfwidth).tolist()
        return self._radius(centre, reach, 1.0, tolerance=0.0, ratio=1.0) > 1.0

    def check_motion(self, q_a: Sequence[float], q_b: Sequence[float]) -> bool:
        """Certify the straight joint-space motion q_a → q_b (the whole motion).

        Conservative advancement by interval covering: each checked configuration q(t)
        with group clearances c_g certifies |t' - t| < min_g c_g / B_g; the uncovered gap
        between two checked configurations is split at its middle, breadth first (so a
        collision in the middle is found early), until no gap is left.  Fails as soon as a
        checked configuration is out of limits, collides, or has a clearance <= tolerance —
        the latter bounds the work by sum(B) / tolerance configurations.
        """
        self.checker.n_motion_checks += 1
        try:
            return self._motion(np.asarray(q_a, dtype=float), np.asarray(q_b, dtype=float))
        finally:
            self._ahead.clear()

    def _motion(self, qa: np.ndarray, qb: np.ndarray) -> bool:
        """:meth:`check_motion` without counting it."""
        checker = self.checker
        dq = qb - qa
        reach = (self.group_reach @ np.abs(dq)).tolist()
        if not checker.is_valid(qb):
            return False
        checker.n_state_checks -= 1
        self._look_ahead((qa, qb))
        radius = self._radius
        r_a = radius(qa, reach, 1.0)
        if r_a < 0:
            return False
        if not any(travel > 0 for travel in reach):
            return True
        r_b = radius(qb, reach, 1.0)
        if r_b < 0:
            return False
        # Intervals (t, its radius, t', its radius) whose gap is not covered yet.
        queue = [(0.0, r_a, 1.0, r_b)]
        while queue:
            # The midpoints of this round depend only on the gaps: evaluate them together,
            # certify them in order.
            gaps = []
            for t_lo, r_lo, t_hi, r_hi in queue:
                gap_lo, gap_hi = t_lo + r_lo, t_hi - r_hi
                if gap_lo >= gap_hi:
                    continue
                mid = 0.5 * (gap_lo + gap_hi)
                gaps.append((t_lo, r_lo, t_hi, r_hi, mid, 0.5 * (gap_hi - gap_lo), qa + mid * dq))
            if len(gaps) > 1:
                self._look_ahead([gap[-1] for gap in gaps])
            nxt = []
            for t_lo, r_lo, t_hi, r_hi, mid, need, q_mid in gaps:
                r_mid = radius(q_mid, reach, need)
                if r_mid < 0:
                    return False
                nxt.append((t_lo, r_lo, mid, r_mid))
                nxt.append((mid, r_mid, t_hi, r_hi))
            queue = nxt
        return True

    def check_path(self, interpolate: Callable[[float], np.ndarray], *,
                   max_step: float | None = None,
                   curve_points: Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]]
                   | None = None) -> bool:
        """Certify a motion that is not straight in joint space, q(t) = interpolate(t).

        The curve is sampled until consecutive samples are within ``max_step`` [m] of each
        other in the reach-bound metric (largest displacement any point of the robot can
        have between them; default 50 mm, and at least 4 × the tolerance), and each chord
        between consecutive samples is certified with :meth:`check_motion`.

        ``curve_points(ts)`` (optional) is the same curve at many parameters at once:
        ``(Q, ok)``, Q (len(ts), 6) and ``ok`` False where ``interpolate`` raises.  The
        samples are then found a round of refinement at a time (the same samples) and
        their cheap bounds evaluated together before the chords are certified in the same
        order; at the first sample the curve does not reach, ``interpolate`` is called to
        raise its error after the chords before it, as the one-by-one loop does.

        Assumption (not checkable from samples): the mapping is smooth between the dense
        samples, so the true curve stays within the certified tubes around the chords
        (its deviation from a chord shrinks quadratically with ``max_step``).
        """
        ch = self.checker
        ch.n_motion_checks += 1
        step = max_step if max_step is not None else max(0.05, 4 * ch.tolerance)
        if curve_points is not None:
            try:
                return self._path_batched(interpolate, curve_points, step)
            finally:
                self._ahead.clear()
        q0 = np.asarray(interpolate(0.0), dtype=float)
        q1 = np.asarray(interpolate(1.0), dtype=float)
        ts = self._path_parameters(q0, q1, step)
        prev_t, prev_q = 0.0, q0
        i = 1
        while i < len(ts):
            t = ts[i]
            q = np.asarray(interpolate(t), dtype=float)
            if self.reach_bound(q - prev_q) > step and t - prev_t > 1e-9:
                ts = np.insert(ts, i, 0.5 * (prev_t + t))   # mapping curves: refine
                continue
            if not self.check_motion(prev_q, q):
                return False
            ch.n_motion_checks -= 1
            prev_t, prev_q = t, q
            i += 1
        return True

    def path_parameters(self, q0: np.ndarray, q1: np.ndarray,
                        max_step: float | None = None) -> np.ndarray:
        """The parameters t at which :meth:`check_path` first samples a curve from ``q0``
        to ``q1`` (before refining the chords that are too long)."""
        step = max_step if max_step is not None else max(0.05, 4 * self.checker.tolerance)
        return self._path_parameters(np.asarray(q0, dtype=float), np.asarray(q1, dtype=float),
                                     step)

    def _path_parameters(self, q0: np.ndarray, q1: np.ndarray, step: float) -> np.ndarray:
        n = max(1, math.ceil(self.reach_bound(q1 - q0) / step))
        return np.linspace(0.0, 1.0, n + 1)

    def _path_batched(self, interpolate: Callable[[float], np.ndarray],
                      curve_points: Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]],
                      step: float) -> bool:
        """:meth:`check_path` with the samples found a refinement round at a time.

        The one-by-one loop bisects, depth first, each chord whose ends are too far apart;
        a chord's fate depends on its ends alone, so rounds over every chord give the same
        samples.  Only the chords before the first sample the curve does not reach are
        refined and certified (the loop stops there).
        """
        ends, ok = curve_points(np.array([0.0, 1.0]))
        for t, good in ((0.0, ok[0]), (1.0, ok[1])):
            if not good:
                return self._unreachable(interpolate, t)
        ts = self._path_parameters(ends[0], ends[1], step)
        Q, ok = curve_points(ts)
        while True:
            f = int(np.argmin(ok)) if not ok.all() else len(ts)   # first unreachable
            dt = np.diff(ts[:f])
            split = np.flatnonzero((self.reach_bounds_of(np.diff(Q[:f], axis=0)) > step)
                                   & (dt > 1e-9))
            if not len(split):
                break
            mids = 0.5 * (ts[split] + ts[split + 1])
            Qm, okm = curve_points(mids)
            ts = np.insert(ts, split + 1, mids)
            Q = np.insert(Q, split + 1, Qm, axis=0)
            ok = np.insert(ok, split + 1, okm)
        self._look_ahead(Q[:f])
        for k in range(f - 1):
            if not self._motion(Q[k], Q[k + 1]):
                return False
        if f < len(ts):
            return self._unreachable(interpolate, float(ts[f]))
        return True

    @staticmethod
    def _unreachable(interpolate: Callable[[float], np.ndarray], t: float) -> bool:
        """The curve has no point at ``t``: ``interpolate`` raises its error (else the
        motion is not certified)."""
        interpolate(t)
        return False


__all__ = ["MotionCertificate"]
