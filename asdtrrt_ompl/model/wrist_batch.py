"""The pipe-level wrist of the carrying space, for one reduced state or many at once.

A reduced state s = (θ1, θ2, d3, φ) fixes the arm joints and the TCP orientation
``pipe_level_rotation(φ, carry_axis)``; the spherical wrist (θ4, θ5, θ6) then follows from the
closed form of eqs (4)-(6) (:meth:`asdtrrt_ompl.model.ik.ArmIK.wrist_for_orientation`), on
one wrist branch (the sign of sin θ5) and, among that branch's solutions within the joint
limits, the one nearest a reference (θ4, θ6).

:meth:`PipeLevelWrist.solve_one` is that rule as written for one state (through
``Robot.wrist_for_orientation``); :meth:`PipeLevelWrist.solve` evaluates the same closed form
for many states with numpy, in the same operation order (stacked ``matmul`` of the same 3x3
factors, ``math.atan2`` / ``math.hypot`` element by element, since numpy's SIMD versions
round differently), so each row equals the one-state answer.  Rows where the closed form
needs its special cases (the wrist singularity, several representatives of a joint within
its limits, two branches within the deduplication tolerance) are handed to
:meth:`~PipeLevelWrist.solve_one`.

Units are SI throughout (m, rad).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from asdtrrt_ompl.model.ik import LIMIT_TOL, WRIST_SINGULAR_TOL, check_structure
from asdtrrt_ompl.model.kinematics import TWO_PI, pipe_level_rotation, rot_x, rot_z

#: Tolerance [m, rad] by which the arm joints of a reduced state may exceed their limits.
ARM_LIMIT_TOL = 1e-12

#: sin θ5 of a solution may be this far on the wrong side of its branch's sign (rounding).
BRANCH_SIGN_TOL = 1e-12

#: Two wrist solutions closer than this [rad] in every joint are one (as ``ArmIK._dedup``).
DEDUP_TOL = 1e-9


#: State columns of the angles of Rx(phi), Rz(q1 + th1) and Rz(q2 + th2).
_ANGLE_COLUMNS = np.array([3, 0, 1])

#: Row-major entries of cos, -sin, sin, cos and 1 in rot_x and in rot_z.
_RX_ENTRIES = (4, 5, 7, 8, 0)
_RZ_ENTRIES = (0, 1, 3, 4, 8)

#: Entries of M (row-major, s5 written over M00) giving the atan2 arguments of theta4,
#: theta5, theta6: y = (M12, s5, M21), x = (M02, M22, M20) ...
_ATAN2_ENTRIES = np.array([5, 0, 7, 2, 8, 6])
#: ... and their signs on the branches sg = +1 and sg = -1 (y: sg; x: sg, 1, -sg).
_BRANCH_SIGNS = np.array([[[1.0, 1.0, 1.0, 1.0, 1.0, -1.0]],
                          [[-1.0, -1.0, -1.0, -1.0, 1.0, 1.0]]])


class PipeLevelWrist:
    """The pipe-level wrist of one robot and carry axis.

    Parameters
    ----------
    robot : asdtrrt_ompl.model.robot.Robot
    carry_axis : sequence of 3 floats
        Horizontal world direction of the pipe axis while carried.
    """

    def __init__(self, robot, carry_axis: Sequence[float]):
        self.robot = robot
        self.carry_axis = tuple(float(a) for a in carry_axis)
        axis = np.asarray(self.carry_axis)
        pipe_level_rotation(0.0, axis)                      # validates the axis
        self._k = k = check_structure(robot.spec)
        self._lower = np.asarray(robot.lower, dtype=float)
        self._upper = np.asarray(robot.upper, dtype=float)
        # The constant factors of the closed form, as the one-state code builds them.
        self._rz_yaw = rot_z(math.atan2(axis[1], axis[0]))
        self._r06_left = np.linalg.inv(robot.mount)[:3, :3]
        self._rx_a1, self._rx_a2 = rot_x(k.alpha1), rot_x(k.alpha2)
        self._rz_t3 = rot_z(k.theta_offset[2])
        self._rx_pi = rot_x(math.pi)
        self._arm_lo = self._lower[:3] - ARM_LIMIT_TOL
        self._arm_hi = self._upper[:3] + ARM_LIMIT_TOL
        self._arm_offset = np.array([[k.theta_offset[0]], [k.theta_offset[1]]])
        off = np.array(k.theta_offset[3:])
        self._wrist_offset = off if np.any(off != 0.0) else None
        self._wrist_lo, self._wrist_hi = self._lower[3:], self._upper[3:]
        self._wrist_limits_tol = np.stack([self._wrist_lo - LIMIT_TOL,
                                           self._wrist_hi + LIMIT_TOL])[:, None, None, :]
        self._index_cache: dict[int, tuple[np.ndarray, np.ndarray]] = {}

    def _entries(self, n: int) -> np.ndarray:
        """Flat indices in the (3, n, 3, 3) rotation stack of cos, -sin, sin, cos, 1."""
        return self._layout(n)[0]

    def _ones(self, n: int) -> np.ndarray:
        return self._layout(n)[1]

    def _layout(self, n: int) -> tuple[np.ndarray, np.ndarray]:
        hit = self._index_cache.get(n)
        if hit is None:
            base = (np.arange(3)[:, None] * n + np.arange(n)[None, :]) * 9     # (3, n)
            pos = np.array([_RX_ENTRIES, _RZ_ENTRIES, _RZ_ENTRIES])          # (3, 5)
            idx = base[None, :, :] + pos.T[:, :, None]                      # (5, 3, n)
            hit = (idx.ravel(), np.ones((3, n)))
            if len(self._index_cache) < 64:
                self._index_cache[n] = hit
        return hit

    # -- one state ------------------------------------------------------------------------
    def solve_one(self, s: Sequence[float], sign: int, q4_ref: float,
                  q6_ref: float) -> np.ndarray | None:
        """Joint values of reduced state ``s``, or None if the wrist has no solution.

        The arm joints are ``s[:3]`` (None beyond their limits); the wrist solves
        ``pipe_level_rotation(s[3])`` on the branch ``sign`` (of sin θ5), taking among the
        solutions within limits the first nearest (|Δθ4| + |Δθ6|) to (``q4_ref``,
        ``q6_ref``).
        """
        s = np.asarray(s, dtype=float)
        lo, hi = self._lower, self._upper
        if np.any(s[:3] < lo[:3] - ARM_LIMIT_TOL) or np.any(s[:3] > hi[:3] + ARM_LIMIT_TOL):
            return None
        R = pipe_level_rotation(float(s[3]), self.carry_axis)
        sols = self.robot.wrist_for_orientation(s[:3], R, q4_ref=q4_ref)
        best, best_d = None, math.inf
        for w in sols:
            s5 = math.sin(w[1])
            if s5 * sign < -BRANCH_SIGN_TOL:
                continue
            d = abs(w[0] - q4_ref) + abs(w[2] - q6_ref)
            if d < best_d:
                best, best_d = w, d
        if best is None:
            return None
        return np.array([s[0], s[1], s[2], best[0], best[1], best[2]])

    # -- many states ----------------------------------------------------------------------
    def solve(self, S: np.ndarray, sign: int, q4_ref: float,
              q6_ref: float) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`solve_one` of every row of ``S`` (K, 4): ``(Q, ok)``.

        ``Q`` (K, 6) holds the joint values of the rows with a solution (``ok``); the other
        rows are NaN.  Few numpy calls whatever K (their overhead dominates at small K).
        """
        S = np.asarray(S, dtype=float).reshape(-1, 4)
        arm = S[:, :3]
        rows = None
        bad = ((arm < self._arm_lo) | (arm > self._arm_hi)).any(axis=1)
        if bad.any():
            rows = np.flatnonzero(~bad)
            if not len(rows):
                return np.full((len(S), 6), np.nan), np.zeros(len(S), dtype=bool)
            S_all, S = S, S[rows]
        n = len(S)
        # The rotations Rx(phi), Rz(q1 + th1), Rz(q2 + th2) as rot_x / rot_z build them.
        ang = S.T[_ANGLE_COLUMNS]
        ang[1:] += self._arm_offset
        c, sn = np.cos(ang), np.sin(ang)
        rots = np.zeros(3 * n * 9)
        rots[self._entries(n)] = np.concatenate([c, -sn, sn, c, self._ones(n)], axis=None)
        rots = rots.reshape(3, n, 3, 3)
        # R06 = mount^-1 (Rz(yaw) Rx(phi)); R03 = Rz Rx(alpha1) Rz Rx(alpha2) Rz(th3);
        # M = R03^T R06 RotX(pi): the products of ArmIK.wrist_for_orientation, in its order.
        R06 = np.matmul(self._r06_left, np.matmul(self._rz_yaw, rots[0]))
        R03 = np.matmul(np.matmul(rots[1], self._rx_a1), rots[2])
        R03 = np.matmul(np.matmul(R03, self._rx_a2), self._rz_t3)
        M = np.matmul(np.matmul(R03.transpose(0, 2, 1), R06), self._rx_pi).reshape(n, 9)
        s5 = np.fromiter(map(math.hypot, M[:, 2].tolist(), M[:, 5].tolist()), float, n)
        # Both branches (sg = +1 first, as the closed form lists them) and the three wrist
        # joints at once: theta4 = atan2(sg M12, sg M02), theta5 = atan2(sg s5, M22),
        # theta6 = -atan2(sg M21, -sg M20) (eqs (4)-(6)), less the DH offsets.
        M[:, 0] = s5                                 # (M00 is not needed)
        YX = M[:, _ATAN2_ENTRIES] * _BRANCH_SIGNS    # (2, n, 6): y of the three, x of the three
        W = np.fromiter(map(math.atan2, YX[:, :, :3].ravel().tolist(),
                            YX[:, :, 3:].ravel().tolist()), float, 6 * n).reshape(2, n, 3)
        W[:, :, 2] *= -1.0
        if self._wrist_offset is not None:           # x - 0.0 == x: skipped when all zero
            W -= self._wrist_offset
        # Each joint moved into its limits by 2 pi k (ArmIK._fit_limits): no representative
        # drops the branch; two make a special row.
        k = (self._wrist_limits_tol - W) / TWO_PI    # (2, 2, n, 3): lower, upper
        k_lo, k_hi = np.ceil(k[0]), np.floor(k[1])
        special = (k_hi > k_lo).any(axis=(0, 2))
        special |= ~(s5 > WRIST_SINGULAR_TOL)
        good = (k_hi == k_lo).all(axis=2)
        V = np.minimum(np.maximum(W + TWO_PI * k_lo, self._wrist_lo), self._wrist_hi)
        # Two branches within the deduplication tolerance are one solution: a special row.
        special |= good[0] & good[1] & (np.abs(V[0] - V[1]).max(axis=1) <= DEDUP_TOL)
        # Branch filter on the solution's sin(theta5) (sign * x < -tol, negation being
        # exact), then the nearest to the reference (the first one on a tie, as the
        # one-state loop keeps the first minimum).
        s5v = np.sin(V[:, :, 1])
        keep = good & ~((s5v < -BRANCH_SIGN_TOL) if sign > 0 else (s5v > BRANCH_SIGN_TOL))
        dist = np.abs(V[:, :, 0] - q4_ref)
        dist += np.abs(V[:, :, 2] - q6_ref)
        dist[~keep] = math.inf
        take0 = keep[0] & (dist[0] <= dist[1])
        found = (take0 | keep[1]) & ~special
        Qr = np.concatenate([S[:, :3], np.where(take0[:, None], V[0], V[1])], axis=1)
        for r in np.flatnonzero(special).tolist():
            q = self.solve_one(S[r], sign, q4_ref, q6_ref)
            found[r] = q is not None
            if q is not None:
                Qr[r] = q
        if not found.all():
            Qr[~found] = np.nan
        if rows is None:
            return Qr, found
        Q = np.full((len(S_all), 6), np.nan)
        Q[rows] = Qr
        ok = np.zeros(len(S_all), dtype=bool)
        ok[rows] = found
        return Q, ok


__all__ = ["ARM_LIMIT_TOL", "BRANCH_SIGN_TOL", "DEDUP_TOL", "PipeLevelWrist"]
