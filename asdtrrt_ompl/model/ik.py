"""Inverse kinematics of the arm: the closed form of eqs (1)-(6) and a numerical fallback.

The closed form needs the structure of Table 1 (R-R-P-R-R-R with a spherical wrist), checked
by :func:`check_structure`; :class:`ArmIK` solves for one arm, and ``Robot.ik``,
``Robot.ik_numerical`` and ``Robot.wrist_for_orientation`` delegate to it.  The frames are
those of :mod:`asdtrrt_ompl.model.robot`: modified DH, frame {0} at the mount, the wrist
centre at the common origin of frames 3-5, the TCP ``d6 + tcp_offset`` beyond it along z6.

Closed-form inverse kinematics (paper §2.5, eqs (1)-(6)), derived from Table 1
-----------------------------------------------------------------------
With ``(x, y, z)`` the wrist centre in frame 0, ``p_wc = p_tcp - (d6 + tcp_offset) a``:

* eq (1): theta1 = atan2(y, x), or theta1 + pi with a negative horizontal reach.
* eqs (2)-(3): with u = reach - a1 and w = z - d1 the wrist-centre equations are
  u = a2 c2 + d3 s2 and w = a2 s2 - d3 c2, i.e. the vector (a2, -d3) rotated by theta2 is
  (u, w).  Hence d3 = +-sqrt(u^2 + w^2 - a2^2) and theta2 = atan2(w, u) + atan2(d3, a2).
  Eliminating d3 gives u c2 + w s2 = a2, which is eq (2) with A = u, B = w, C = a2; the
  two signs of eq (2) are the two signs of d3 here.  d3 is computed as u s2 - w c2, which
  equals eq (3), d3 = (K - a1 - a2 c2)/s2 with K the horizontal reach, wherever s2 != 0 but
  does not divide by s2 (eq (3) is singular with the big arm vertical).
* eqs (4)-(6): R_3^6 = Rz(theta4) RotX(-90) Rz(theta5) RotX(-90) Rz(theta6)
  = Rz(theta4) Ry(theta5) Rz(-theta6) RotX(180), so (theta4, theta5, -theta6) are the ZYZ
  Euler angles of R_3^6 RotX(180)^T; two branches, +-theta5, and a one-parameter family
  (only theta4 - theta6 is fixed) at the wrist singularity sin theta5 = 0.  Note that with
  Table 1 as written theta5 = 0 folds the gripper back along the boom (z6 = -z3) and
  theta5 = 180 deg is the straight wrist (z6 = z3).

Where the printed equations differ from Table 1 (all checked against FK in
``tests/test_robot.py``):

1. eq (1) prints theta1 = atan2(p_x, p_y); with the table as written joint 1 at zero points
   the arm along x0, so theta1 = atan2(p_y, p_x), and ``p`` must be the wrist centre, not
   the flange or TCP (they are offset along the approach direction).  The second branch
   theta1 + pi (arm reaching back over the slewing axis) is not in the paper.
2. eq (2) does not name A, B, C; from the table they are A = u, B = w, C = a2 (above), and
   its "-" sign yields d3 < 0 (outside any telescopic stroke).  eq (3) divides by s2.
3. eqs (4)-(6) agree with the table up to quadrant: the paper writes arctan, the table needs
   theta4 = atan2(-(a_x s1 - a_y c1)/s5, -(a_z s2 + a_x c1 c2 + a_y c2 s1)/s5) and
   theta6 = atan2((o_x c1 s2 - o_z c2 + o_y s1 s2)/s5, (-n_x c1 s2 + n_z c2 - n_y s1 s2)/s5),
   with n, o, a the columns of R_0^6.  eq (5), cos theta5 = a_z c2 - a_x c1 s2 - a_y s1 s2,
   matches exactly; it is evaluated here as an atan2 (accurate near theta5 = 0, where arccos
   loses half the digits).
4. The paper's equations take all DH offsets theta_i as zero; the implementation below
   handles non-zero offsets of the table.

Units are SI throughout (m, rad).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from asdtrrt_ompl.model.kinematics import TWO_PI, joint_vector, rot_x, rot_y, rot_z, to_se3
from asdtrrt_ompl.problem.roadway import RobotSpec

#: Tolerance [rad or m] by which a closed-form solution may exceed a joint limit before it is
#: rejected (it is then clipped onto the limit); rounding of a solution exactly on a limit.
LIMIT_TOL = 1e-9

#: |sin theta5| below which the wrist is treated as singular (theta4 and theta6 coupled).
WRIST_SINGULAR_TOL = 1e-10


@dataclass(frozen=True)
class ArmConstants:
    """The numbers of Table 1 the closed-form IK uses (SI), after checking the structure."""

    d1: float
    a1: float
    a2: float
    d3_offset: float
    d6: float
    alpha1: float
    alpha2: float
    theta_offset: tuple[float, float, float, float, float, float]


# What the closed form relies on, per row of Table 1: (joint type, alpha_{i-1} [deg],
# a_{i-1} must be zero, d_i must be zero).  a1, a2, d1, the d3 offset, d6 and all theta
# offsets are free.
_STRUCTURE = (
    ("revolute", 0.0, True, False),
    ("revolute", 90.0, False, True),
    ("prismatic", 90.0, False, False),
    ("revolute", 0.0, True, True),
    ("revolute", -90.0, True, True),
    ("revolute", -90.0, True, False),
)


def check_structure(spec: RobotSpec) -> ArmConstants:
    """Check that the DH table has the paper's structure (spherical wrist, R-R-P-R-R-R)."""
    if len(spec.dh) != 6:
        raise ValueError(f"robot.dh: expected 6 rows, got {len(spec.dh)}")
    for i, (row, (kind, alpha_deg, a_zero, d_zero)) in enumerate(
            zip(spec.dh, _STRUCTURE, strict=True)):
        where = f"robot.dh[{i}]"
        if row.joint_type != kind:
            raise ValueError(f"{where}: the closed-form IK of eqs (1)-(6) needs joint {i + 1} "
                             f"{kind}, got {row.joint_type}")
        if abs(row.alpha - math.radians(alpha_deg)) > 1e-12:
            raise ValueError(f"{where}: the closed-form IK needs alpha = {alpha_deg} deg "
                             f"(Table 1), got {math.degrees(row.alpha):.6g} deg")
        if a_zero and row.a != 0.0:
            raise ValueError(f"{where}: the closed-form IK needs a = 0 (Table 1), got {row.a} m")
        if d_zero and row.d != 0.0:
            raise ValueError(f"{where}: the closed-form IK needs d = 0 (Table 1), got {row.d} m")
    for i, j in enumerate(spec.joints):
        if j.joint_type != spec.dh[i].joint_type:
            raise ValueError(f"robot.joints[{i}]: type {j.joint_type} differs from the DH row's "
                             f"{spec.dh[i].joint_type}")
    dh = spec.dh
    return ArmConstants(d1=dh[0].d, a1=dh[1].a, a2=dh[2].a, d3_offset=dh[2].d, d6=dh[5].d,
                         alpha1=dh[1].alpha, alpha2=dh[2].alpha,
                         theta_offset=tuple(r.theta for r in dh))


def within_limits(q: np.ndarray, lower: np.ndarray, upper: np.ndarray,
                  tol: float = LIMIT_TOL) -> bool:
    """True if every joint value is within its limits (with tolerance ``tol``)."""
    return bool(np.all(q >= lower - tol) and np.all(q <= upper + tol))


@dataclass(frozen=True, eq=False)
class ArmIK:
    """Closed-form IK (eqs (1)-(6)) and its numerical fallback for one arm.

    Attributes
    ----------
    k : ArmConstants
        The numbers of Table 1 the closed form uses.
    lower, upper : numpy.ndarray
        Joint limits (rad, m).
    revolute : numpy.ndarray of bool
        Which joints are revolute (they are shifted by 2 pi k into their limits).
    mount_inv : (4, 4) array
        Inverse of the mount, frame {0} in the world.
    tcp_offset : float
        TCP beyond the flange along z6 [m].
    model, data : pinocchio.Model, pinocchio.Data
        The arm's model and the scratch data the numerical fallback uses (the robot's own).
    tcp_frame_id : int
        The ``tcp`` frame of ``model``.
    """

    k: ArmConstants
    lower: np.ndarray
    upper: np.ndarray
    revolute: np.ndarray
    mount_inv: np.ndarray
    tcp_offset: float
    model: pin.Model
    data: pin.Data
    tcp_frame_id: int

    def _R03(self, q1: float, q2: float) -> np.ndarray:
        """R_0^3 of Table 1 (theta3 is fixed at its DH offset: joint 3 is prismatic)."""
        k = self.k
        th = k.theta_offset
        return (rot_z(q1 + th[0]) @ rot_x(k.alpha1) @ rot_z(q2 + th[1])
                @ rot_x(k.alpha2) @ rot_z(th[2]))

    def _position_branches(self, wc0: np.ndarray) -> list[tuple[float, float, float]]:
        """(q1, q2, q3) placing the wrist centre at ``wc0`` (frame {0}): eqs (1)-(3).

        Up to four branches: front / back (theta1, theta1 + pi) times d3 > 0 / d3 < 0.
        Limits are not applied here.
        """
        k = self.k
        x, y, z = wc0
        rho = math.hypot(x, y)
        w = z - k.d1
        out = []
        for sign in (1.0, -1.0):
            theta1 = math.atan2(sign * y, sign * x)                       # eq (1)
            u = sign * rho - k.a1
            r2 = u * u + w * w - k.a2 * k.a2
            if r2 < -1e-12:
                continue
            r = math.sqrt(max(r2, 0.0))
            for d3_sign in ((1.0, -1.0) if r > 0.0 else (1.0,)):
                theta2 = math.atan2(w, u) + math.atan2(d3_sign * r, k.a2)   # eq (2)
                s2, c2 = math.sin(theta2), math.cos(theta2)
                d3 = u * s2 - w * c2                                        # eq (3), s2-free
                out.append((theta1 - k.theta_offset[0], theta2 - k.theta_offset[1],
                            d3 - k.d3_offset))
        return out

    def _wrist_branches(self, R36: np.ndarray,
                        q4_ref: float) -> list[tuple[float, float, float]]:
        """(q4, q5, q6) with R_3^6(q4, q5, q6) = R36: eqs (4)-(6) as a ZYZ decomposition.

        M = R36 RotX(180)^T = Rz(theta4) Ry(theta5) Rz(-theta6).  At the singularity
        (sin theta5 = 0) only theta4 -+ theta6 is determined; theta4 = ``q4_ref`` is chosen.
        Limits are not applied here.
        """
        th = self.k.theta_offset
        M = R36 @ rot_x(math.pi)
        s5 = math.hypot(M[0, 2], M[1, 2])
        out = []
        if s5 > WRIST_SINGULAR_TOL:
            for sg in (1.0, -1.0):
                theta5 = math.atan2(sg * s5, M[2, 2])                           # eq (5)
                theta4 = math.atan2(sg * M[1, 2], sg * M[0, 2])                 # eq (4)
                theta6 = -math.atan2(sg * M[2, 1], -sg * M[2, 0])               # eq (6)
                out.append((theta4, theta5, theta6))
        else:
            theta4 = q4_ref + th[3]
            if M[2, 2] > 0.0:
                # M = Rz(theta4 - theta6)
                phi = math.atan2(M[1, 0], M[0, 0])
                out.append((theta4, 0.0, theta4 - phi))
            else:
                # M = Rz(theta4) Ry(pi) Rz(-theta6) = Rz(theta4 + theta6) Ry(pi)
                Mp = M @ rot_y(math.pi).T
                phi = math.atan2(Mp[1, 0], Mp[0, 0])
                out.append((theta4, math.pi, phi - theta4))
        return [(a - th[3], b - th[4], c - th[5]) for a, b, c in out]

    def _fit_limits(self, q: Sequence[float], joints: Iterable[int]) -> list[np.ndarray]:
        """Every representative of ``q`` within limits (revolute joints shifted by 2 pi k)."""
        choices = []
        for v, i in zip(q, joints, strict=True):
            lo, hi = self.lower[i], self.upper[i]
            if self.revolute[i]:
                k_lo = math.ceil((lo - LIMIT_TOL - v) / TWO_PI)
                k_hi = math.floor((hi + LIMIT_TOL - v) / TWO_PI)
                vals = [min(max(v + TWO_PI * kk, lo), hi) for kk in range(k_lo, k_hi + 1)]
            else:
                vals = [min(max(v, lo), hi)] if lo - LIMIT_TOL <= v <= hi + LIMIT_TOL else []
            if not vals:
                return []
            choices.append(vals)
        return [np.array(c) for c in itertools.product(*choices)]

    @staticmethod
    def _dedup(sols: list[np.ndarray], tol: float = 1e-9) -> list[np.ndarray]:
        out: list[np.ndarray] = []
        for s in sols:
            if all(np.max(np.abs(s - o)) > tol for o in out):
                out.append(s)
        return out

    def wrist_for_orientation(self, q123: Sequence[float], R_tcp: np.ndarray, *,
                              q4_ref: float = 0.0) -> list[tuple[float, float, float]]:
        """Wrist joints giving the TCP world orientation ``R_tcp`` with the arm at ``q123``.

        The spherical wrist's part of the closed form (eqs (4)-(6)): R_0^6 = R_mount^T R_tcp,
        R_3^6 = R_0^3(q1, q2)^T R_0^6, decomposed as in the module docstring.  This is what
        holds the pipe level while the big arm moves (see
        :func:`~asdtrrt_ompl.model.kinematics.pipe_level_rotation`).

        Parameters
        ----------
        q123 : sequence of 3 floats
            q1 [rad], q2 [rad], q3 [m].
        R_tcp : (3, 3) array
            World orientation of the TCP frame.
        q4_ref : float
            theta4 chosen at the wrist singularity (sin theta5 = 0).

        Returns
        -------
        list of (q4, q5, q6)
            Every branch within the joint limits (deduplicated); empty if none.
        """
        R06 = self.mount_inv[:3, :3] @ np.asarray(R_tcp, dtype=float)
        R36 = self._R03(q123[0], q123[1]).T @ R06
        sols = []
        for w in self._wrist_branches(R36, q4_ref):
            sols += self._fit_limits(w, (3, 4, 5))
        return [tuple(float(v) for v in s) for s in self._dedup(sols)]

    def ik(self, T_world_tcp: np.ndarray, *, q_ref: Sequence[float] | None = None,
           numerical_fallback: bool = True) -> list[np.ndarray]:
        """Every closed-form IK solution (eqs (1)-(6), as derived from Table 1) within limits.

        Parameters
        ----------
        T_world_tcp : (4, 4) array
            Desired TCP pose in the world.
        q_ref : sequence of 6 floats, optional
            Solutions are sorted by distance to it; its q4 fixes theta4 at a singular wrist
            and it seeds the numerical fallback.
        numerical_fallback : bool
            If the closed form yields nothing within limits, try :meth:`ik_numerical` from
            ``q_ref`` (or mid-range) and return its solution if it converges.

        Returns
        -------
        list of numpy.ndarray
            Joint vectors, deduplicated: the branches front/back (theta1, theta1 + pi) x
            sign of d3 x wrist flip (+-theta5) that are within limits, each revolute joint
            shifted by 2 pi k into its limits (every shift that fits is returned).
        """
        T = np.asarray(T_world_tcp, dtype=float)
        T0 = self.mount_inv @ T
        R06, p = T0[:3, :3], T0[:3, 3]
        wc0 = p - (self.k.d6 + self.tcp_offset) * R06[:, 2]
        ref = None if q_ref is None else joint_vector(q_ref)
        q4_ref = 0.0 if ref is None else float(ref[3])
        sols: list[np.ndarray] = []
        for q1, q2, q3 in self._position_branches(wc0):
            arm = self._fit_limits((q1, q2, q3), (0, 1, 2))
            if not arm:
                continue
            R36 = self._R03(q1, q2).T @ R06
            wrists = []
            for w in self._wrist_branches(R36, q4_ref):
                wrists += self._fit_limits(w, (3, 4, 5))
            sols += [np.concatenate([a, w]) for a in arm for w in wrists]
        sols = self._dedup(sols)
        if ref is not None:
            sols.sort(key=lambda s: float(np.linalg.norm(s - ref)))
        if not sols and numerical_fallback:
            q0 = ref if ref is not None else 0.5 * (self.lower + self.upper)
            q = self.ik_numerical(T, q0)
            if q is not None:
                sols = [q]
        return sols

    def ik_numerical(self, T_world_tcp: np.ndarray, q0: Sequence[float], *,
                     tol: float = 1e-10, max_iter: int = 200,
                     damping: float = 1e-10) -> np.ndarray | None:
        """Damped-least-squares IK on the Pinocchio model (fallback of :meth:`ik`).

        Newton steps on the SE(3) log error of the TCP, ``dq = -J^T (J J^T + damping I)^-1 e``
        with ``J = Jlog6 . J_tcp`` (local frame).  Revolute joints whose range is a full turn
        wrap; the others are clipped to their limits after each step.

        Returns
        -------
        numpy.ndarray or None
            Joint values within limits whose TCP pose has ``|log6(error)| < tol``, or None.
        """
        target = to_se3(np.asarray(T_world_tcp, dtype=float))
        q = np.clip(joint_vector(q0).copy(), self.lower, self.upper)
        full_turn = self.revolute & (self.upper - self.lower >= TWO_PI - 1e-12)
        model, data = self.model, self.data
        for _ in range(max_iter):
            pin.forwardKinematics(model, data, q)
            oMf = pin.updateFramePlacement(model, data, self.tcp_frame_id)
            err_M = target.actInv(oMf)
            e = pin.log6(err_M).vector
            if np.linalg.norm(e) < tol:
                return q if within_limits(q, self.lower, self.upper) else None
            J = pin.Jlog6(err_M) @ pin.computeFrameJacobian(model, data, q, self.tcp_frame_id,
                                                            pin.LOCAL)
            dq = -J.T @ np.linalg.solve(J @ J.T + damping * np.eye(6), e)
            q = q + dq
            q[full_turn] = self.lower[full_turn] + np.mod(q[full_turn] - self.lower[full_turn],
                                                          TWO_PI)
            q = np.clip(q, self.lower, self.upper)
        return None


__all__ = ["LIMIT_TOL", "WRIST_SINGULAR_TOL", "ArmConstants", "ArmIK", "check_structure",
           "within_limits"]
