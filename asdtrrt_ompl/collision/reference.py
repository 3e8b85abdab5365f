"""Frozen reference: the arm checker's code paths as they were before the speed-up.

Why it exists: it is the straightforward implementation kept as an oracle and a baseline,
not a part of planning (nothing in the package imports it).  It defines what "the same
answers" means for ``tests/collision/test_checker_equivalence.py`` (the package's checks
must equal these bit for bit, with the same number of distance evaluations), and it is what
``benchmark/bench_checker.py`` times the package against ("old"), in one process.  It lives
in the package, not in the tests, so that the benchmark does not import test code.

These are verbatim copies (the loops, the operation order, the one-state wrist) of the
functions the speed-up replaced: the state check, the self distances, a body's level-1
refinement, the clearance, the swept-motion certificate (``MotionCertificate``), the carry
map (``CarrySpace.state_to_q``, ``motion_samples``, ``map_path``, ``check_motion``) and the
carried motion validator's cheap check and ``checkMotion``.  They run on a live
:class:`~asdtrrt_ompl.collision.checker.CollisionChecker` (its geometry, pairs and cheap
bounds, which the speed-up did not change).  The cheap check belongs to the OMPL bridge, a
layer above this one: its sample spacing and order (``CHEAP_CHECK_STEP``,
``bisection_order`` of :mod:`asdtrrt_ompl.ompl_bridge.arm`) are passed in.  Do not edit
them except to follow a rename; a deliberate change of the checker's answers changes this
file and says so.
"""

from __future__ import annotations

import math
from collections import OrderedDict
from collections.abc import Callable

import numpy as np
import pinocchio as pin

from asdtrrt_ompl.collision.carry import CONTINUITY_STEP, MAX_JOINT_JUMP, WristBranch
from asdtrrt_ompl.collision.clearance_radius import RADIUS_CACHE_SIZE, REFINE_RATIO
from asdtrrt_ompl.errors import CarryMapError
from asdtrrt_ompl.model.kinematics import pipe_level_rotation


# -- the checker's state check and distances -------------------------------------------------
def in_limits(ch, q) -> bool:
    lo, hi = ch._lo, ch._hi
    return all(lo[i] <= q[i] <= hi[i] for i in range(6))


def is_valid(ch, q) -> bool:
    """``CollisionChecker.is_valid`` (no memo)."""
    ch.n_state_checks += 1
    if not in_limits(ch, q):
        return False
    return not pin.computeCollisions(ch.model, ch.data, ch._manager,
                                     np.asarray(q, dtype=float), True)


def bound_state(ch, q):
    ch.n_distance_calls += 1
    pin.updateGeometryPlacements(ch.model, ch.data, ch.geometry_model, ch.geometry_data, q)
    return ch.bounds.evaluate(ch.data.oMi)


def self_distances(ch):
    gm, gd = ch.geometry_model, ch.geometry_data
    out = [0.0] * ch._n_self
    for s in range(ch._n_self):
        pin.computeDistance(gm, gd, s)
        out[s] = gd.distanceResults[s].min_distance
    return out


def refine(bd, st, a: int, limit: float):
    """``LowerBounds.refine``."""
    W, V = st.centres, st.sphere
    s0, s1 = bd.cover.starts[a], bd.cover.ends[a]
    items = bd.act_env[a]
    env = np.full(len(items), limit)
    if len(items):
        sel = np.flatnonzero(V[s0:s1, 0] < limit) + s0
        if len(sel):
            D = bd.sphere_obstacle_lb(W[sel], bd.cover.rho[sel]).min(axis=0)
            np.minimum(env, D[bd.pair_col[items]], out=env)
    cloud = math.inf
    if bd.act_cloud[a]:
        sel = np.flatnonzero(V[s0:s1, 1] < limit) + s0
        cloud, _ = bd.cloud_query(W, sel, limit)
    value = min(float(env.min()) if len(env) else math.inf, cloud)
    return max(value, float(st.body[a].min())), env, cloud


def clearance(ch, q) -> float:
    """``CollisionChecker.clearance``."""
    q = np.asarray(q, dtype=float)
    bd = ch.bounds
    st = bound_state(ch, q)
    sd = self_distances(ch)
    best = min(sd) if sd else math.inf
    W, V = st.centres, st.sphere
    u = min(best, bd.upper_bound(st))
    if not len(V) or not float(st.body.min()) < u:
        return ch._probe(q, best)
    if bd.cloud.kdtree is not None:
        sel = np.flatnonzero((V[:, 1] + bd.sphere_mask[:, 1]) < u)
        c, _ = bd.cloud_query(W, sel, u)
        best = min(best, c)
    if ch._n_env:
        sel = np.flatnonzero((V[:, 0] + bd.sphere_mask[:, 0]) < u)
        lb = np.full(ch._n_env, u)
        if len(sel):
            D = bd.sphere_obstacle_lb(W[sel], bd.cover.rho[sel])
            rows = bd.cover.row[sel]
            starts = np.flatnonzero(np.r_[True, rows[1:] != rows[:-1]])
            Dm = np.minimum.reduceat(D, starts, axis=0)
            for r, dm in zip(rows[starts].tolist(), Dm, strict=True):
                items = bd.act_env[r]
                lb[items] = np.minimum(lb[items], dm[bd.pair_col[items]])
        lbp = np.where(lb > 0.0, lb, -np.inf)
        gm, gd = ch.geometry_model, ch.geometry_data
        for k in np.argsort(lbp, kind="stable").tolist():
            if lbp[k] >= best:
                break
            pid = ch._n_self + k
            pin.computeDistance(gm, gd, pid)
            best = min(best, gd.distanceResults[pid].min_distance)
    return ch._probe(q, min(best, u))


# -- the swept-motion certificate -------------------------------------------------------------
class ReferenceCertificate:
    """``MotionCertificate`` of ``checker`` (its own cache; the checker's counters)."""

    def __init__(self, checker):
        new = checker.certificate
        self.checker = checker
        self.bounds = checker.bounds
        self.n_bodies = new.n_bodies
        self.n_self = new.n_self
        self.group_reach = new.group_reach
        self.reach_max = new.reach_max
        self.level_slack = new.level_slack
        self._cache: OrderedDict = OrderedDict()
        self.cache_size = RADIUS_CACHE_SIZE

    def clear_cache(self) -> None:
        self._cache.clear()

    def _refine_flags(self, v, level, B, need, caps):
        tol, slack = self.checker.tolerance, self.level_slack
        r, rpot, rmax = [], math.inf, need
        for g, (vg, bg, lg) in enumerate(zip(v, B, level, strict=True)):
            if bg > 0.0:
                r.append(vg / bg)
                rpot = min(rpot, (vg + slack[lg][g]) / bg)
                if lg == 2:
                    rmax = min(rmax, vg / bg)
            else:
                r.append(math.inf)
        target = REFINE_RATIO * min(need, rpot)
        limits = [min(c, b * rmax + 2.0 * tol + 1e-9) for c, b in zip(caps, B, strict=True)]
        return [g for g, lg in enumerate(level)
                if lg < 2 and (v[g] <= tol or (r[g] < target and v[g] < limits[g]))], limits

    def _exact(self, a, env, cloud, limit):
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

    def radius(self, q, B, need):
        ch, bounds = self.checker, self.bounds
        key = q.tobytes()
        caps = (B * need + (2.0 * ch.tolerance + 1e-9)).tolist()
        Bl = B.tolist()
        hit = self._cache.get(key)
        v = None
        if hit is not None:
            hv, hlevel, hlim = hit
            if all(lg == 0 or hv[g] < hlim[g] or hlim[g] >= caps[g]
                   for g, lg in enumerate(hlevel)) and \
                    not self._refine_flags(hv, hlevel, Bl, need, caps)[0]:
                v = hv
                self._cache.move_to_end(key)
        if v is None:
            if not in_limits(ch, q):
                return -1.0
            st = bound_state(ch, q)
            nb = self.n_bodies
            v = [math.inf] * nb
            level = [2] * nb
            for a, b in enumerate(bounds.cover.active.tolist()):
                v[b] = float(st.body[a].min())
                level[b] = 0
            sd = self_distances(ch)
            v += sd
            level += [2] * len(sd)
            keep: dict[int, tuple] = {}
            used = list(caps)
            while True:
                todo, limits = self._refine_flags(v, level, Bl, need, caps)
                if not todo:
                    break
                for g in todo:
                    a = bounds.act_pos[g]
                    lim = limits[g] if level[g] == 0 else min(limits[g], used[g])
                    if level[g] == 0:
                        v[g], env, cloud = refine(bounds, st, a, lim)
                        keep[g] = (env, cloud)
                        level[g] = 1
                    else:
                        env, cloud = keep[g]
                        v[g] = max(v[g], self._exact(a, env, cloud, lim))
                        level[g] = 2
                    used[g] = lim
            self._cache[key] = (v, level, used)
            if len(self._cache) > self.cache_size:
                self._cache.popitem(last=False)
        tol = ch.tolerance
        r = math.inf
        for vg, bg in zip(v, Bl, strict=True):
            if vg <= tol:
                return -1.0
            if bg > 0.0:
                r = min(r, vg / bg)
        return r

    def check_motion(self, q_a, q_b) -> bool:
        ch = self.checker
        ch.n_motion_checks += 1
        qa = np.asarray(q_a, dtype=float)
        qb = np.asarray(q_b, dtype=float)
        dq = qb - qa
        B = self.group_reach @ np.abs(dq)
        if not is_valid(ch, qb):
            return False
        ch.n_state_checks -= 1
        ra = self.radius(qa, B, 1.0)
        if ra < 0:
            return False
        if not np.any(B > 0):
            return True
        rb = self.radius(qb, B, 1.0)
        if rb < 0:
            return False
        queue = [(0.0, ra, 1.0, rb)]
        while queue:
            nxt = []
            for a, ra_, b, rb_ in queue:
                lo, hi = a + ra_, b - rb_
                if lo >= hi:
                    continue
                m = 0.5 * (lo + hi)
                rm = self.radius(qa + m * dq, B, 0.5 * (hi - lo))
                if rm < 0:
                    return False
                nxt.append((a, ra_, m, rm))
                nxt.append((m, rm, b, rb_))
            queue = nxt
        return True

    def reach_bound(self, dq) -> float:
        return float(self.reach_max @ np.abs(np.asarray(dq, dtype=float)))

    def check_path(self, interpolate, *, max_step=None) -> bool:
        ch = self.checker
        ch.n_motion_checks += 1
        q0 = np.asarray(interpolate(0.0), dtype=float)
        q1 = np.asarray(interpolate(1.0), dtype=float)
        total = self.reach_bound(q1 - q0)
        step = max_step if max_step is not None else max(0.05, 4 * ch.tolerance)
        n = max(1, math.ceil(total / step))
        ts = np.linspace(0.0, 1.0, n + 1)
        prev_t, prev_q = 0.0, q0
        i = 1
        while i < len(ts):
            t = ts[i]
            q = np.asarray(interpolate(t), dtype=float)
            if self.reach_bound(q - prev_q) > step and t - prev_t > 1e-9:
                ts = np.insert(ts, i, 0.5 * (prev_t + t))
                continue
            if not self.check_motion(prev_q, q):
                return False
            ch.n_motion_checks -= 1
            prev_t, prev_q = t, q
            i += 1
        return True


# -- the carry map and the carried motion validator ----------------------------------------------
class ReferenceCarrySpace:
    """``CarrySpace``'s map and motion checks (no memo, one state at a time)."""

    def __init__(self, robot, carry_axis, branch: WristBranch):
        self.robot = robot
        self.carry_axis = tuple(float(a) for a in carry_axis)
        self.branch = branch
        self._ref = np.array([branch.q4_ref, branch.q6_ref])

    def state_to_q(self, s):
        s = np.asarray(s, dtype=float)
        if np.any(s[:3] < self.robot.lower[:3] - 1e-12) or \
                np.any(s[:3] > self.robot.upper[:3] + 1e-12):
            return None
        R = pipe_level_rotation(float(s[3]), self.carry_axis)
        sols = self.robot.wrist_for_orientation(s[:3], R, q4_ref=self.branch.q4_ref)
        best, best_d = None, math.inf
        for w in sols:
            s5 = math.sin(w[1])
            if s5 * self.branch.sign < -1e-12:
                continue
            d = abs(w[0] - self._ref[0]) + abs(w[2] - self._ref[1])
            if d < best_d:
                best, best_d = w, d
        if best is None:
            return None
        return np.array([s[0], s[1], s[2], best[0], best[1], best[2]])

    def map_path(self, S):
        out = []
        for s in np.atleast_2d(S):
            q = self.state_to_q(s)
            if q is None:
                raise CarryMapError(f"no wrist solution at s = {np.round(s, 4).tolist()}")
            out.append(q)
        return np.array(out)

    def motion_samples(self, a, b, step=CONTINUITY_STEP):
        a = np.asarray(a, dtype=float)
        b = np.asarray(b, dtype=float)
        n = max(1, math.ceil(float(np.linalg.norm(b - a)) / step))
        qs = []
        for t in np.linspace(0.0, 1.0, n + 1):
            q = self.state_to_q(a + t * (b - a))
            if q is None:
                return None
            if qs and np.max(np.abs(q[3:] - qs[-1][3:])) > MAX_JOINT_JUMP:
                return None
            qs.append(q)
        return np.array(qs)

    def check_motion(self, certificate: ReferenceCertificate, a, b) -> bool:
        if self.motion_samples(a, b) is None:
            return False
        a = np.asarray(a, dtype=float)
        d = np.asarray(b, dtype=float) - a

        def curve(t):
            q = self.state_to_q(a + t * d)
            if q is None:
                raise CarryMapError("no wrist solution inside the motion")
            return q

        try:
            return bool(certificate.check_path(curve))
        except CarryMapError:
            return False


def carry_cheap_check(checker, carry: ReferenceCarrySpace, a, b, cheap_check_step: float,
                   bisection_order: Callable[[int], np.ndarray]) -> bool:
    """``CarryMotionValidator.cheap_check`` (``cheap_check_step`` and ``bisection_order``: those
    of :mod:`asdtrrt_ompl.ompl_bridge.arm`)."""
    Q = carry.motion_samples(a, b)
    if Q is None:
        return False
    keep, last = [0], Q[0]
    for k in range(1, len(Q) - 1):
        if checker.reach_bound(Q[k] - last) >= cheap_check_step:
            keep.append(k)
            last = Q[k]
    keep.append(len(Q) - 1)
    P = Q[keep]
    return all(is_valid(checker, P[i]) for i in bisection_order(len(P)).tolist())


def carry_check_motion(certificate: ReferenceCertificate, carry: ReferenceCarrySpace,
                       a, b) -> bool:
    """``CarryMotionValidator.checkMotion`` on state arrays (the certificate only)."""
    return carry.check_motion(certificate, a, b)


__all__ = ["ReferenceCarrySpace", "ReferenceCertificate", "bound_state", "carry_check_motion",
           "carry_cheap_check", "clearance", "in_limits", "is_valid", "refine", "self_distances"]
