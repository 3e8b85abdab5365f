"""Certificate of swept motions: conservative advancement over a checker's distance bounds.

Paper §3.2 checks only the pipe ends at path points; we certify the whole arm and pipe over
the whole motion.  Along a straight joint-space segment q(t) = q_a + t (q_b − q_a), t in
[0, 1], no point of body b moves more than ``B_b |t − t'|`` with ``B_b = R_b · |q_b − q_a|``
(``robot.reach_bounds(body=b)``, the lever arm of the 4 m pipe included).  So if body b has
clearance c_b at q(t), it is collision-free for |t' − t| < c_b / B_b; a self-collision pair
(A, B) moves apart or together no faster than the joints between them move B, bounded by
the larger of the two bodies' R.  The checked configurations' balls are grown until they
cover [0, 1].  Any sound lower bound on c_b certifies; each configuration uses the cheap
bounds (:mod:`asdtrrt_ompl.collision.bounds`) and refines only the groups that bind the
radius (or would fail it), so a failure is always confirmed with the exact value.

The configurations a check is sure to look at (a chord's ends, the sample points of a curve,
the midpoints of one round of gap splitting) get their cheap bounds together
(:meth:`CollisionChecker.bound_states
<asdtrrt_ompl.collision.checker.CollisionChecker.bound_states>`); they are then certified
one by one in the order the interval covering needs, with the same values.
"""

from __future__ import annotations

import math
from collections import OrderedDict
from collections.abc import Callable, Sequence

import numpy as np
import pinocchio as pin

#: A motion check refines a body's cheap clearance bound (sphere chains vs exact obstacle
#: shapes, the distance grid for the point cloud) with coal / the KD-tree when the radius it
#: certifies is below this fraction of what refining every group could certify.
REFINE_RATIO = 0.7

#: Configurations whose group clearances are remembered (motions from one state share it).
RADIUS_CACHE_SIZE = 256


class MotionCertificate:
    """Swept-motion checks of one :class:`~asdtrrt_ompl.collision.checker.CollisionChecker`.

    Groups: each body against the scene (its clearance from the checker's
    :class:`~asdtrrt_ompl.collision.bounds.LowerBounds`, refined to coal's exact value as
    needed), then each self-collision pair (always exact).  The checker's counters count
    the checks made here (``n_motion_checks``; the end state's ``is_valid`` is not a state
    check of its own).

    Parameters
    ----------
    checker : CollisionChecker
        Supplies the robot, the pairs, the bounds, the tolerance, the placements and the
        counters.
    """

    def __init__(self, checker):
        self.checker = checker
        self.bounds = checker.bounds
        robot, names = checker.robot, checker.body_names
        self.n_bodies = len(names)
        self.n_self = len(checker.self_pairs)
        # Per group a reach vector R_g with |dx| <= R_g . |dq|.
        reach = {n: np.asarray(robot.reach_bounds(checker.pipe_attached, body=n), dtype=float)
                 for n in names}
        self.group_reach = np.array(
            [reach[n] for n in names]
            + [np.maximum(reach[a], reach[b]) for a, b in checker.self_pairs]).reshape(-1, 6)
        # ... and over all groups, for :meth:`reach_bound`.
        self.reach_max = self.group_reach.max(axis=0)
        # What refining a group from each level can gain at most (a tuning figure): the
        # grid's slack and the cover's, then the cover's, then nothing.
        grids, slack = self.bounds.grids, self.bounds.cover.slack
        grid_slack = 0.5 * math.sqrt(3.0) * grids.cell + max(grids.off, grids.hd)
        ng = self.n_bodies + self.n_self
        self.level_slack = [[0.0] * ng, [0.0] * ng, [0.0] * ng]
        for b in self.bounds.cover.active.tolist():
            self.level_slack[0][b] = slack[b] + grid_slack
            self.level_slack[1][b] = slack[b]
        # Group clearances by configuration: (values, levels, limits refined to), and the
        # cheap bounds and level-0 values they started from.
        self._cache: OrderedDict[bytes, tuple] = OrderedDict()
        self.cache_size = RADIUS_CACHE_SIZE
        # Cheap bounds evaluated ahead for the configurations of the running check.
        self._ahead: dict[bytes, object] = {}
        self.n_groups = ng
        self._active = self.bounds.cover.active.tolist()
        # Level of every group before refining: cheap bounds (0) for the active bodies,
        # exact (2) for the rest (no pairs, or the self pairs).
        self._level0 = [0 if g in self._active else 2 for g in range(ng)]
        self._reach_rows = np.ascontiguousarray(self.reach_max)

    def clear_cache(self) -> None:
        """Forget the remembered group clearances (for timing from a cold start)."""
        self._cache.clear()

    def _refine_flags(self, v, level, B, need, caps) -> list[tuple[int, float]]:
        """Groups whose bound should be refined (one level) before certifying with it, with
        the limit to refine each to.

        Those at or below the tolerance (a configuration must not fail on a loose bound)
        and those that bind the certified radius well below what refining every group
        could give (``REFINE_RATIO``), unless already at their cap.
        """
        tol, slack = self.checker.tolerance, self.level_slack
        r, rpot, rmax = [], math.inf, need
        for g in range(self.n_groups):
            bg = B[g]
            if bg > 0.0:
                vg, lg = v[g], level[g]
                rg = vg / bg
                r.append(rg)
                x = (vg + slack[lg][g]) / bg
                if x < rpot:
                    rpot = x
                if lg == 2 and rg < rmax:
                    rmax = rg
            else:
                r.append(math.inf)
        target = REFINE_RATIO * (rpot if rpot < need else need)
        # An exact group's radius caps the certified one: refining any group beyond that
        # radius (or beyond the cap) changes nothing.
        two_tol = 2.0 * tol
        out = []
        for g in self._active:                    # only body groups are ever below level 2
            if level[g] < 2:
                c = caps[g]
                lim = B[g] * rmax + two_tol + 1e-9
                if not lim < c:
                    lim = c
                vg = v[g]
                if vg <= tol or (r[g] < target and vg < lim):
                    out.append((g, lim))
        return out

    def _exact(self, a: int, env: np.ndarray, cloud: float, limit: float) -> float:
        """Exact primitives (coal, branch and bound over ``env``) and the cloud bound.

        The checker's collision pairs are its self pairs, then its env pairs, so env pair k
        is pair ``n_self + k`` of its geometry model.
        """
        best = cloud
        items = self.bounds.act_env[a]
        lbp = np.where(env > 0.0, env, -np.inf)
        gm, gd = self.checker.geometry_model, self.checker.geometry_data
        for o in np.argsort(lbp, kind="stable").tolist():
            lo = float(lbp[o])
            if lo >= best or lo >= limit:
                return min(best, lo)
            pid = self.n_self + int(items[o])
            pin.computeDistance(gm, gd, pid)
            d = gd.distanceResults[pid].min_distance
            if d < best:
                best = d
        return best

    def radius(self, q: np.ndarray, B: np.ndarray, need: float) -> float:
        """Half-width in t of the interval around q(t) certified free; -1 if q fails.

        ``need`` is the widest radius that helps the caller.  The group clearances are
        sound lower bounds, refined only as far as the radius or a failure needs: level 0
        the distance grids, level 1 exact sphere-obstacle distances of the few spheres
        that matter and the point cloud's KD-tree bound, level 2 coal's exact distances
        (self pairs are always exact); clearances beyond ``B · need`` are not refined.
        """
        return self._radius(q, B.tolist(), need)

    def _radius(self, q: np.ndarray, Bl: list[float], need: float) -> float:
        """:meth:`radius` with ``B`` as a list."""
        ch, bounds = self.checker, self.bounds
        key = q.tobytes()
        # Above the tolerance even for a group that does not move (B = 0): a capped value
        # must never read as a failure.
        extra = 2.0 * ch.tolerance + 1e-9
        caps = [b * need + extra for b in Bl]
        hit = self._cache.get(key)
        v = None
        if hit is not None:
            hv, hlevel, hlim = hit[:3]
            if all(lg == 0 or hv[g] < hlim[g] or hlim[g] >= caps[g]
                   for g, lg in enumerate(hlevel)) and \
                    not self._refine_flags(hv, hlevel, Bl, need, caps):
                v = hv
                self._cache.move_to_end(key)
        if v is None:
            # Limits only: a collision shows as a clearance <= 0 (signed distances).  The
            # segment's end states get a full state check in check_motion.
            if not ch.in_limits(q):
                return -1.0
            if hit is None:
                st = ch.bound_state(q, self._ahead.pop(key, None))
                v0 = [math.inf] * self.n_bodies
                for b, x in zip(self._active, st.body.min(axis=1).tolist(), strict=True):
                    v0[b] = x
                v0 += ch.self_distances()[0]
            else:
                # Not enough for this motion: start again from level 0, whose values (the
                # cheap bounds and the exact self distances) depend on q alone and are kept.
                st, v0 = hit[3], hit[4]
                ch.bound_state(q, st)
            v = list(v0)
            level = list(self._level0)
            keep: dict[int, tuple] = {}
            used = list(caps)                     # the limit each group was refined to
            while True:
                todo = self._refine_flags(v, level, Bl, need, caps)
                if not todo:
                    break
                for g, lim in todo:
                    a = bounds.act_pos[g]
                    if level[g] == 0:
                        v[g], env, cloud = bounds.refine(st, a, lim)
                        keep[g] = (env, cloud)
                        level[g] = 1
                    else:
                        u = used[g]
                        if u < lim:
                            lim = u
                        env, cloud = keep[g]
                        v[g] = max(v[g], self._exact(a, env, cloud, lim))
                        level[g] = 2
                    used[g] = lim
            self._cache[key] = (v, level, used, st, v0)
            if len(self._cache) > self.cache_size:
                self._cache.popitem(last=False)
        tol = ch.tolerance
        r = math.inf
        for vg, bg in zip(v, Bl, strict=True):
            if vg <= tol:
                return -1.0
            if bg > 0.0:
                x = vg / bg
                if x < r:
                    r = x
        return r

    def _look_ahead(self, Q) -> None:
        """Evaluate the cheap bounds of the configurations ``Q`` that :meth:`radius` will
        need (not those it remembers or cannot use), together."""
        ahead, cache, in_limits = self._ahead, self._cache, self.checker.in_limits
        todo, keys = [], []
        for q in Q:
            key = q.tobytes()
            if key not in cache and key not in ahead and key not in keys and in_limits(q):
                todo.append(q)
                keys.append(key)
        if len(todo) > 1:
            ahead.update(zip(keys, self.checker.bound_states(todo), strict=True))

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
        ch = self.checker
        dq = qb - qa
        B = (self.group_reach @ np.abs(dq)).tolist()
        if not ch.is_valid(qb):
            return False
        ch.n_state_checks -= 1
        self._look_ahead((qa, qb))
        radius = self._radius
        ra = radius(qa, B, 1.0)
        if ra < 0:
            return False
        if not any(b > 0 for b in B):
            return True
        rb = radius(qb, B, 1.0)
        if rb < 0:
            return False
        queue = [(0.0, ra, 1.0, rb)]
        while queue:
            # The midpoints of this round depend only on the gaps: evaluate them together,
            # certify them in order.
            gaps = []
            for a, ra_, b, rb_ in queue:
                lo, hi = a + ra_, b - rb_
                if lo >= hi:
                    continue
                m = 0.5 * (lo + hi)
                gaps.append((a, ra_, b, rb_, m, 0.5 * (hi - lo), qa + m * dq))
            if len(gaps) > 1:
                self._look_ahead([x[6] for x in gaps])
            nxt = []
            for a, ra_, b, rb_, m, need, qm in gaps:
                rm = radius(qm, B, need)
                if rm < 0:
                    return False
                nxt.append((a, ra_, m, rm))
                nxt.append((m, rm, b, rb_))
            queue = nxt
        return True

    def reach_bound(self, dq: Sequence[float]) -> float:
        """Bound [m] on how far any point of any checked body moves along the straight
        joint-space motion by ``dq`` (the largest per-body sum of R_i |dq_i|)."""
        return float(self.reach_max @ np.abs(np.asarray(dq, dtype=float)))

    def reach_bounds_of(self, dQ: np.ndarray) -> np.ndarray:
        """:meth:`reach_bound` of every row of ``dQ`` (K, 6): one product per row, as
        :meth:`reach_bound` computes it (a matrix-vector product rounds differently)."""
        A = np.abs(np.asarray(dQ, dtype=float).reshape(-1, 6))
        return np.matmul(A[:, None, :], self._reach_rows)[:, 0]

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


__all__ = ["REFINE_RATIO", "MotionCertificate"]
