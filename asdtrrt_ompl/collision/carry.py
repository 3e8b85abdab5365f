"""The pipe-level carrying space: plan over s = (θ1, θ2, d3, φ), solve the wrist.

While the pipe is carried it must stay horizontal and parallel to the roadway wall (paper
§3.2.2, Figs 11-12).  The paper couples the joint rates, ω1 = ω4 (eq 16) and ω2 = ω4
(eq 18), which holds the pipe level only to first order and only at the planned points.
Here the constraint is exact on every state and every motion: the carrying segments are
planned in a reduced 4-D space

    s = (θ1, θ2, d3, φ),

φ the gripper's roll about the pipe axis (φ = π gripper down, φ = 3π/2 ≡ −π/2 gripper
facing the +y wall: the flip at the key pose f), and the map ``q = state_to_q(s)`` solves the
spherical wrist (θ4, θ5, θ6) for the TCP orientation
``robot.pipe_level_rotation(φ, carry_axis)`` (the closed form of eqs 4-6 as derived in
``robot.py``).  The pipe axis (TCP x) is then exactly the horizontal carry axis wherever the
map is defined, so the tilt is zero on every state, up to rounding.

Branch continuity.  The wrist has two branches, sin θ5 > 0 and sin θ5 < 0 (with Table 1's
frames θ5 = π is the straight wrist, the singularity between them).  One branch is fixed for
a whole segment — the branch of the segment's start configuration — and among its
solutions within limits the one nearest the start's (θ4, θ6) is taken, so ``state_to_q`` is
a function of ``s`` alone (OMPL needs that) and continuous away from the θ4/θ6 wrap at
±180°.  A state whose wrist has no solution on the branch within the joint limits is
invalid (``state_to_q`` returns None).

Motions.  A motion s1 → s2 is the straight line in s mapped through ``state_to_q``.  The
:class:`CarryMotionValidator` first samples it every :data:`CONTINUITY_STEP` (Euclidean in
s) and rejects it if a sample has no wrist solution or consecutive mapped configurations
jump by more than :data:`MAX_JOINT_JUMP` in a revolute joint (a wrap of θ4/θ6, or a pass so
close to the wrist singularity that the retimed motion would crawl); then the mapped curve
is certified by the checker's swept path check (``CollisionChecker.check_path``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from asdtrrt_ompl.errors import CarryMapError
from asdtrrt_ompl.model.robot import pipe_level_rotation

#: Default bounds of φ [rad]: π (gripper down) to 3π/2 (gripper facing the +y wall) with
#: a quarter turn of margin on each side.
PHI_BOUNDS = (0.5 * math.pi, 2.0 * math.pi)

#: Spacing [state units, Euclidean in s] of the continuity samples of a motion.
CONTINUITY_STEP = 0.01

#: Largest change [rad] of a revolute joint between two continuity samples: a gain
#: |dq/ds| of 30 — within ~2° of the wrist singularity, or a θ4/θ6 wrap.
MAX_JOINT_JUMP = 0.3

#: Dimension of the reduced space.
DIM = 4



def pipe_tilt_batch(robot, Q: np.ndarray, carry_axis: Sequence[float]) -> np.ndarray:
    """Tilt [rad] of the pipe axis (TCP x) from the carry axis for many configurations.

    Sign-free (a pipe reversed end for end is as level): ``acos |x_tcp · axis|``.
    """
    T = robot.fk_batch(np.atleast_2d(np.asarray(Q, dtype=float)))
    axis = np.asarray(carry_axis, dtype=float)
    axis = axis / np.linalg.norm(axis)
    c = np.abs(T[:, :3, 0] @ axis)
    return np.arccos(np.clip(c, 0.0, 1.0))


def phi_of(robot, q: Sequence[float], carry_axis: Sequence[float]) -> float:
    """Roll φ [rad, in (−π, π]] of the gripper about the pipe axis at configuration ``q``.

    Inverse of :func:`~asdtrrt_ompl.model.robot.pipe_level_rotation`: with
    ``R_tcp = Rz(yaw) Rx(φ)``, ``φ = atan2(M[2,1], M[1,1])`` for ``M = Rz(yaw)ᵀ R_tcp``.
    Meaningful only where the pipe is level (the x column of M is then e_x).
    """
    R = robot.fk(q)[:3, :3]
    axis = np.asarray(carry_axis, dtype=float)
    yaw = math.atan2(axis[1], axis[0])
    c, s = math.cos(yaw), math.sin(yaw)
    Rz_t = np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])
    M = Rz_t @ R
    return math.atan2(M[2, 1], M[1, 1])


@dataclass(frozen=True)
class WristBranch:
    """The wrist solution family a carried segment stays on.

    Attributes
    ----------
    sign : int
        +1 for sin θ5 > 0 (θ5 in (0, π), with Table 1's frames), −1 for sin θ5 < 0.
    q4_ref, q6_ref : float
        (θ4, θ6) of the segment's start: ties are broken towards them.
    """

    sign: int
    q4_ref: float
    q6_ref: float

    @classmethod
    def of(cls, q: Sequence[float]) -> WristBranch:
        """The branch of configuration ``q`` (its θ5 must not be exactly singular)."""
        q = np.asarray(q, dtype=float)
        s5 = math.sin(float(q[4]))
        return cls(sign=1 if s5 >= 0.0 else -1, q4_ref=float(q[3]), q6_ref=float(q[5]))


class CarrySpace:
    """The map between the reduced carrying space and the joint space, for one segment.

    Parameters
    ----------
    robot : asdtrrt_ompl.model.robot.Robot
    carry_axis : sequence of 3 floats
        Horizontal world direction of the pipe axis while carried.
    branch : WristBranch
        Wrist branch of the segment (usually ``WristBranch.of(q_start)``).
    phi_bounds : (float, float)
        Range of φ [rad] (:data:`PHI_BOUNDS`).

    Attributes
    ----------
    low, high : numpy.ndarray
        Bounds of s: the joint limits of θ1, θ2, d3 and ``phi_bounds``.
    """

    def __init__(self, robot, carry_axis: Sequence[float], branch: WristBranch,
                 phi_bounds: tuple[float, float] = PHI_BOUNDS):
        if not phi_bounds[0] < phi_bounds[1]:
            raise ValueError(f"phi_bounds must be increasing, got {phi_bounds}")
        self.robot = robot
        self.carry_axis = tuple(float(a) for a in carry_axis)
        self.branch = branch
        self.low = np.array([*robot.lower[:3], phi_bounds[0]], dtype=float)
        self.high = np.array([*robot.upper[:3], phi_bounds[1]], dtype=float)
        self._ref = np.array([branch.q4_ref, branch.q6_ref])
        self.n_maps = 0

    # -- the map ------------------------------------------------------------------------
    def state_to_q(self, s: Sequence[float]) -> np.ndarray | None:
        """Joint values of reduced state ``s``, or None if the wrist has no solution.

        The arm joints are ``s[:3]``; the wrist solves ``pipe_level_rotation(s[3])`` (eqs
        4-6) on this segment's branch, nearest the branch's reference (θ4, θ6).
        """
        s = np.asarray(s, dtype=float)
        self.n_maps += 1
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

    def q_to_state(self, q: Sequence[float]) -> np.ndarray:
        """Reduced state of a pipe-level configuration: (q1, q2, q3, φ), φ wrapped into the
        φ bounds (by multiples of 2π; raises ValueError if no wrap fits)."""
        q = np.asarray(q, dtype=float)
        phi = phi_of(self.robot, q, self.carry_axis)
        lo, hi = self.low[3], self.high[3]
        k = math.ceil((lo - phi) / (2 * math.pi) - 1e-12)
        phi = phi + 2 * math.pi * k
        if phi > hi + 1e-12:
            raise ValueError(f"roll {math.degrees(phi):.1f} deg is outside the φ bounds "
                             f"[{math.degrees(lo):.1f}, {math.degrees(hi):.1f}] deg")
        return np.array([q[0], q[1], q[2], phi])

    def map_path(self, S: np.ndarray) -> np.ndarray:
        """``state_to_q`` of every row of ``S`` (K, 4) → (K, 6); raises CarryMapError."""
        out = []
        for s in np.atleast_2d(S):
            q = self.state_to_q(s)
            if q is None:
                raise CarryMapError(f"no wrist solution at s = {np.round(s, 4).tolist()}")
            out.append(q)
        return np.array(out)

    def jacobian(self, s: Sequence[float], h: float = 1e-6) -> np.ndarray | None:
        """Numerical ∂q/∂s (6 × 4) by forward differences; None where the map fails.

        A coordinate whose forward step leaves the bounds or the branch is differenced
        backwards.
        """
        s = np.asarray(s, dtype=float)
        q0 = self.state_to_q(s)
        if q0 is None:
            return None
        J = np.zeros((6, DIM))
        for i in range(DIM):
            for step in (h, -h):
                e = s.copy()
                e[i] += step
                qi = self.state_to_q(e)
                if qi is not None and np.max(np.abs(qi - q0)) < MAX_JOINT_JUMP:
                    J[:, i] = (qi - q0) / step
                    break
        return J

    # -- motions ------------------------------------------------------------------------
    def motion_samples(self, a: np.ndarray, b: np.ndarray, step: float = CONTINUITY_STEP):
        """Mapped configurations along the straight line a → b in s, every ``step``.

        Returns the (K, 6) array, or None if a sample has no wrist solution or two
        consecutive samples jump by more than :data:`MAX_JOINT_JUMP` in a revolute joint.
        """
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

    def check_motion(self, checker, a: np.ndarray, b: np.ndarray) -> bool:
        """Continuity test, then the swept certificate of the mapped curve (module doc)."""
        if self.motion_samples(a, b) is None:
            return False
        a = np.asarray(a, dtype=float)
        d = np.asarray(b, dtype=float) - a

        def curve(t: float) -> np.ndarray:
            q = self.state_to_q(a + t * d)
            if q is None:
                raise CarryMapError("no wrist solution inside the motion")
            return q

        try:
            return bool(checker.check_path(curve))
        except CarryMapError:
            return False


__all__ = ["CONTINUITY_STEP", "CarryMapError", "CarrySpace", "MAX_JOINT_JUMP", "PHI_BOUNDS",
           "WristBranch", "phi_of", "pipe_tilt_batch"]
