"""Joints 4-6 of a URDF arm setting a TCP orientation: closed form for any three axes.

With joints 1-3 fixed, the TCP orientation of a chain whose joints 4, 5, 6 are revolute is

    R_tcp = R_3 P_4 Rot(a_4, q4) P_5 Rot(a_5, q5) P_6 Rot(a_6, q6) R_tip

(R_3 joint 3's world orientation, P_k joint k's fixed placement rotation, a_k its local
axis, R_tip the TCP's rotation in joint 6).  Moving the constant factors to the left,

    Rot(u4, q4) Rot(u5, q5) Rot(u6, q6) = G,   G = P_4^T R_3^T R_tcp R_tip^T (P_5 P_6)^T,

with u4 = a_4, u5 = P_5 a_5, u6 = P_5 P_6 a_6: an Euler-angle split about three fixed axes,
solved by Paden-Kahan's subproblems.  Applied to u6 (which Rot(u6, .) keeps) it asks for
z = Rot(u5, q5) u6 = Rot(u4, -q4) G u6: z has u5·z = u5·u6, u4·z = u4·(G u6) and |z| = 1, so

    z = α u4 + β u5 ± γ (u4 × u5)

(subproblem 2; two solutions, the wrist's two *branches*, sign of γ), then q5 and q4 are the
rotations taking u6 to z about u5 and z to G u6 about u4 (subproblem 1), and q6 follows from
Rot(u6, q6) = (Rot(u4, q4) Rot(u5, q5))^T G.  Where z is along u4 (γ = 0: the wrist
singularity, q4 and q6 turn the same axis) q4 is taken as a reference value.  The branch
of a configuration is the sign of (u4 × u5)·Rot(u5, q5) u6, a function of q5 alone.

It needs u4 ∦ u5 and u5 ∦ u6 (otherwise the wrist cannot set every orientation: the
pipe-level carrying space is then refused).  The paper's DH arm has its own closed form
(:mod:`asdtrrt_ompl.model.ik`); this one serves any other chain.

Units are SI (rad).
"""

from __future__ import annotations

import math

import numpy as np

#: Smallest |u4 × u5| and |u5 × u6| (sine of the angle between consecutive wrist axes).
MIN_AXIS_SINE = 1e-6

#: |γ| or the distance of z from the u4 axis below which a wrist state counts as singular.
SINGULAR_TOL = 1e-9

#: A solution whose rotation misses G by more than this (any entry) is dropped.
RESIDUAL_TOL = 1e-9

#: Joint values are moved into their limits by 2π k for these k.
WRAPS = np.array([0.0, -1.0, 1.0, -2.0, 2.0]) * 2.0 * math.pi

#: Limits may be exceeded by this much [rad] (rounding).
LIMIT_TOL = 1e-9


def rotations(u: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Rot(u, q) for a unit axis u and angles q (N,): shape (N, 3, 3) (Rodrigues)."""
    x, y, z = u
    K = np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])
    q = np.asarray(q, dtype=float)
    s, c = np.sin(q)[:, None, None], np.cos(q)[:, None, None]
    return np.eye(3) + s * K + (1.0 - c) * (K @ K)


def _angle_about(u: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Angle about u taking a to b (rows; a and b at equal height along u)."""
    cross = np.cross(a, b) @ u
    dot = np.einsum("ij,ij->i", a, b) - (a @ u) * (b @ u)
    return np.arctan2(cross, dot)


class OrientationWrist:
    """The wrist of a URDF chain (module docstring).

    Parameters
    ----------
    axes : sequence of :class:`~asdtrrt_ompl.model.urdf_chain.JointAxis`
        Joints 1..6 of the chain.
    tip : numpy.ndarray
        4x4 placement of the TCP in joint 6.
    lower, upper : numpy.ndarray
        Joint limits (6,).
    where : str
        Prefix of the error (the file).

    Raises
    ------
    ValueError
        If a wrist joint is prismatic or two consecutive wrist axes are parallel.
    """

    def __init__(self, axes, tip: np.ndarray, lower: np.ndarray, upper: np.ndarray,
                 where: str):
        for k in (3, 4, 5):
            if not axes[k].revolute:
                raise ValueError(f"{where}: the pipe-level carrying space needs joints 4-6 "
                                 f"revolute (a wrist that sets the pipe's orientation); joint "
                                 f"{k + 1} is prismatic")
        P4, P5, P6 = (axes[k].placement[:3, :3] for k in (3, 4, 5))
        self.u4 = axes[3].axis
        self.u5 = P5 @ axes[4].axis
        self.u6 = P5 @ P6 @ axes[5].axis
        for (i, a), (j, b) in (((4, self.u4), (5, self.u5)), ((5, self.u5), (6, self.u6))):
            if np.linalg.norm(np.cross(a, b)) < MIN_AXIS_SINE:
                raise ValueError(f"{where}: the pipe-level carrying space needs a wrist that "
                                 f"sets any orientation, but the axes of joints {i} and {j} "
                                 "are parallel")
        self._P4t = P4.T
        self._right = tip[:3, :3].T @ (P5 @ P6).T
        self._n45 = np.cross(self.u4, self.u5)
        w = float(self.u4 @ self.u5)
        self._w, self._den = w, 1.0 - w * w
        self._n2 = float(self._n45 @ self._n45)
        self._u5p = float(self.u5 @ self.u6)
        v = np.cross(self.u6, [1.0, 0.0, 0.0])
        if np.linalg.norm(v) < 0.5:
            v = np.cross(self.u6, [0.0, 1.0, 0.0])
        self._v = v / np.linalg.norm(v)
        self.lower = np.asarray(lower, dtype=float)[3:]
        self.upper = np.asarray(upper, dtype=float)[3:]

    def targets(self, R3: np.ndarray, R_tcp: np.ndarray) -> np.ndarray:
        """G of the module docstring for joint-3 orientations (N, 3, 3) and TCP ones."""
        return self._P4t @ np.swapaxes(R3, -1, -2) @ R_tcp @ self._right

    def branch_sign(self, q5: float) -> int:
        """+1 or -1: the wrist branch of a configuration with joint 5 at ``q5``."""
        z = rotations(self.u5, np.array([q5]))[0] @ self.u6
        return 1 if float(z @ self._n45) >= 0.0 else -1

    def raw(self, G: np.ndarray, sign: int, q4_ref: float) -> tuple[np.ndarray, np.ndarray]:
        """Wrist angles in (-π, π] of branch ``sign`` for targets G (N, 3, 3): (W, ok)."""
        G = np.asarray(G, dtype=float).reshape(-1, 3, 3)
        n = len(G)
        qv = G @ self.u6                                           # (N, 3) = G u6
        a4q = qv @ self.u4
        alpha = (a4q - self._w * self._u5p) / self._den
        beta = (self._u5p - self._w * a4q) / self._den
        g2 = (1.0 - alpha ** 2 - beta ** 2 - 2.0 * alpha * beta * self._w) / self._n2
        ok = g2 > -1e-12
        gamma = sign * np.sqrt(np.maximum(g2, 0.0))
        z = alpha[:, None] * self.u4 + beta[:, None] * self.u5 + gamma[:, None] * self._n45
        q5 = _angle_about(self.u5, np.broadcast_to(self.u6, (n, 3)), z)
        off_axis = np.linalg.norm(z - (z @ self.u4)[:, None] * self.u4, axis=1)
        singular = off_axis < SINGULAR_TOL
        q4 = np.where(singular, q4_ref, _angle_about(self.u4, z, qv))
        A = rotations(self.u4, q4) @ rotations(self.u5, q5)
        H = np.swapaxes(A, 1, 2) @ G
        hv = H @ self._v
        q6 = np.arctan2(np.cross(np.broadcast_to(self._v, (n, 3)), hv) @ self.u6, hv @ self._v)
        W = np.stack([q4, q5, q6], axis=1)
        resid = np.abs(A @ rotations(self.u6, q6) - G).max(axis=(1, 2))
        ok &= resid <= RESIDUAL_TOL
        return W, ok

    def fit(self, W: np.ndarray, ok: np.ndarray, q4_ref: float, q6_ref: float
            ) -> tuple[np.ndarray, np.ndarray]:
        """Each angle moved into its limits by 2π k: q4 and q6 nearest their references,
        q5 the first of :data:`WRAPS` that fits; rows where one cannot fit are not ok."""
        out = np.empty_like(W)
        ok = ok.copy()
        for j, ref in ((0, q4_ref), (1, None), (2, q6_ref)):
            C = W[:, j:j + 1] + WRAPS                              # (N, 5)
            inside = (C >= self.lower[j] - LIMIT_TOL) & (C <= self.upper[j] + LIMIT_TOL)
            if ref is None:
                cost = np.where(inside, np.arange(len(WRAPS), dtype=float), np.inf)
            else:
                cost = np.where(inside, np.abs(C - ref), np.inf)
            pick = np.argmin(cost, axis=1)
            out[:, j] = np.clip(C[np.arange(len(C)), pick], self.lower[j], self.upper[j])
            ok &= inside.any(axis=1)
        return out, ok

    def solve(self, R3: np.ndarray, R_tcp: np.ndarray, sign: int, q4_ref: float,
              q6_ref: float) -> tuple[np.ndarray, np.ndarray]:
        """Wrist joints (N, 3) within limits on branch ``sign``, nearest (q4_ref, q6_ref)."""
        W, ok = self.raw(self.targets(R3, R_tcp), sign, q4_ref)
        return self.fit(W, ok, q4_ref, q6_ref)

    def all_solutions(self, R3: np.ndarray, R_tcp: np.ndarray, q4_ref: float = 0.0
                      ) -> list[tuple[float, float, float]]:
        """Every wrist solution within limits for one joint-3 orientation (both branches,
        every representative of q4 and q6 within limits)."""
        G = self.targets(np.asarray(R3)[None], np.asarray(R_tcp)[None])
        out: list[tuple[float, float, float]] = []
        for sign in (1, -1):
            W, ok = self.raw(G, sign, q4_ref)
            if not ok[0]:
                continue
            for d4 in WRAPS:
                for d6 in WRAPS:
                    w = W[0] + np.array([d4, 0.0, d6])
                    fitted, fine = self.fit(w[None], np.array([True]), w[0], w[2])
                    if fine[0] and abs(fitted[0, 0] - w[0]) < 1e-6 and \
                            abs(fitted[0, 2] - w[2]) < 1e-6:
                        t = tuple(float(x) for x in fitted[0])
                        if all(max(abs(a - b) for a, b in zip(t, s, strict=True)) > 1e-9
                               for s in out):
                            out.append(t)
        return out


__all__ = ["MIN_AXIS_SINE", "OrientationWrist", "rotations"]
