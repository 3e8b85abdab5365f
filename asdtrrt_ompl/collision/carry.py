"""The pipe-level carrying space: plan over s = (θ1, θ2, d3, φ), solve the wrist.

While the pipe is carried it must stay horizontal and parallel to the roadway wall (paper
§3.2.2, Figs 11-12).  The paper couples the joint rates, ω1 = ω4 (eq (16)) and ω2 = ω4
(eq (18)), which holds the pipe level only to first order and only at the planned points.
Here the constraint is exact on every state and every motion: the carrying segments are
planned in a reduced 4-D space

    s = (θ1, θ2, d3, φ),

φ the gripper's roll about the pipe axis (φ = π gripper down, φ = 3π/2 ≡ −π/2 gripper
facing the +y wall: the flip at the key pose f), and the map ``q = state_to_q(s)`` solves the
spherical wrist (θ4, θ5, θ6) for the TCP orientation
``robot.pipe_level_rotation(φ, carry_axis)`` (the closed form of eqs (4)-(6) as derived in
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

Speed.  The samples of a motion are mapped together (:meth:`CarrySpace.states_to_q`, the
batched closed form of :mod:`asdtrrt_ompl.model.wrist_batch`, equal row by row to
``state_to_q``), and mapped states are remembered (a bounded LRU keyed by the state's
bytes: a planner maps its tree nodes again and again), as are the samples of the last
motion (the validator's cheap check and its certificate look at the same motion).
"""

from __future__ import annotations

import math
from collections import OrderedDict
from collections.abc import Sequence
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from asdtrrt_ompl.errors import CarryMapError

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

#: Mapped states remembered by a :class:`CarrySpace` (least recently used dropped first).
MAP_MEMO_SIZE = 4096


def continuity_parameters(a: np.ndarray, b: np.ndarray,
                          step: float = CONTINUITY_STEP) -> np.ndarray:
    """The parameters t of :meth:`CarrySpace.motion_samples`' states a + t (b − a)."""
    n = max(1, math.ceil(float(np.linalg.norm(np.asarray(b, dtype=float)
                                              - np.asarray(a, dtype=float))) / step))
    return np.linspace(0.0, 1.0, n + 1)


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
    def of(cls, q: Sequence[float], robot=None) -> WristBranch:
        """The branch of configuration ``q`` (its θ5 must not be exactly singular): the sign
        of sin θ5, or ``robot.wrist_sign(q)`` when a robot is given (a URDF arm's wrist)."""
        q = np.asarray(q, dtype=float)
        if robot is not None:
            sign = robot.wrist_sign(q)
        else:
            sign = 1 if math.sin(float(q[4])) >= 0.0 else -1
        return cls(sign=sign, q4_ref=float(q[3]), q6_ref=float(q[5]))


class _LastMotion(NamedTuple):
    """The motion :meth:`CarrySpace.motion_samples` mapped last: its key (the ends' and the
    step's bytes) and its read-only samples (None: the motion failed the continuity test)."""

    key: bytes
    samples: np.ndarray | None


class CarrySpace:
    """The map between the reduced carrying space and the joint space, for one segment.

    Parameters
    ----------
    robot, carry_axis
        The robot and the pipe's horizontal axis while carried (as for
        :class:`~asdtrrt_ompl.model.wrist_batch.PipeLevelWrist`, which solves the wrist).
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
        self.wrist = robot.pipe_level_wrist(self.carry_axis)
        self._branch_args = (branch.sign, branch.q4_ref, branch.q6_ref)
        self.n_maps = 0
        # state bytes -> joint values (None: no solution); read-only, callers get copies.
        self._memo: OrderedDict[bytes, np.ndarray | None] = OrderedDict()
        self.memo_size = MAP_MEMO_SIZE
        self._last_motion: _LastMotion | None = None

    # -- the map ------------------------------------------------------------------------
    def state_to_q(self, s: Sequence[float]) -> np.ndarray | None:
        """Joint values of reduced state ``s``, or None if the wrist has no solution.

        The arm joints are ``s[:3]``; the wrist solves ``pipe_level_rotation(s[3])`` (eqs (4)-(6))
        on this segment's branch, nearest the branch's reference (θ4, θ6)
        (:meth:`~asdtrrt_ompl.model.wrist_batch.PipeLevelWrist.solve_one`).  A new array
        on every call.
        """
        s = np.asarray(s, dtype=float)
        self.n_maps += 1
        key = s.tobytes()
        memo = self._memo
        if key in memo:
            memo.move_to_end(key)
            q = memo[key]
        else:
            q = self.wrist.solve_one(s, *self._branch_args)
            if q is not None:
                q.flags.writeable = False
            self._remember(key, q)
        return None if q is None else q.copy()

    def _remember(self, key: bytes, q: np.ndarray | None) -> None:
        memo = self._memo
        memo[key] = q
        if len(memo) > self.memo_size:
            memo.popitem(last=False)

    def clear_memo(self) -> None:
        """Forget the remembered states and motion (for timing from a cold start)."""
        self._memo.clear()
        self._last_motion = None

    def states_to_q(self, S: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`state_to_q` of every row of ``S`` (K, 4) at once: ``(Q, ok)``.

        ``Q`` (K, 6) is a new array, NaN in the rows without a solution (``ok`` False).
        Rows not remembered are solved together
        (:meth:`~asdtrrt_ompl.model.wrist_batch.PipeLevelWrist.solve`).
        """
        S = np.ascontiguousarray(S, dtype=float).reshape(-1, DIM)
        n = len(S)
        self.n_maps += n
        Q = np.full((n, 6), np.nan)
        ok = np.zeros(n, dtype=bool)
        memo = self._memo
        keys = [row.tobytes() for row in S]
        todo = []
        for i, key in enumerate(keys):
            q = memo.get(key, memo)
            if q is memo:
                todo.append(i)
                continue
            memo.move_to_end(key)
            if q is not None:
                Q[i] = q
                ok[i] = True
        if todo:
            rows = S[todo] if len(todo) < n else S
            Qn, okn = self.wrist.solve(rows, *self._branch_args)
            for j, i in enumerate(todo):
                if okn[j]:
                    Q[i] = q = Qn[j].copy()           # not a view: the batch is let go
                    q.flags.writeable = False
                    ok[i] = True
                    self._remember(keys[i], q)
                else:
                    self._remember(keys[i], None)
        return Q, ok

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
        S = np.atleast_2d(S)
        Q, ok = self.states_to_q(S)
        if not ok.all():
            s = S[int(np.argmin(ok))]
            raise CarryMapError(f"no wrist solution at s = {np.round(s, 4).tolist()}")
        return Q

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
        key = a.tobytes() + b.tobytes() + np.float64(step).tobytes()
        last = self._last_motion
        if last is not None and last.key == key:
            self.n_maps += 0 if last.samples is None else len(last.samples)
            return None if last.samples is None else last.samples.copy()
        t = continuity_parameters(a, b, step)
        Q, ok = self.states_to_q(a + t[:, None] * (b - a))
        if not ok.all() or np.any(np.abs(np.diff(Q[:, 3:], axis=0)) > MAX_JOINT_JUMP):
            Q = None
        else:
            Q.flags.writeable = False
        self._last_motion = _LastMotion(key, Q)
        return None if Q is None else Q.copy()

    def _curve_points(self, a: np.ndarray, d: np.ndarray):
        """The mapped motion a + t d at many t at once (``check_path``'s batched curve)."""
        def points(ts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
            return self.states_to_q(a + np.asarray(ts, dtype=float)[:, None] * d)
        return points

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
            return bool(checker.check_path(curve, curve_points=self._curve_points(a, d)))
        except CarryMapError:
            return False


__all__ = ["CONTINUITY_STEP", "CarryMapError", "CarrySpace", "MAP_MEMO_SIZE", "MAX_JOINT_JUMP",
           "PHI_BOUNDS", "WristBranch", "continuity_parameters", "phi_of", "pipe_tilt_batch"]
