"""Rigid-body kinematics helpers: rotations, the modified-DH transform, poses, SE(3) glue.

Everything the arm model and its inverse kinematics share that does not depend on one
robot: elementary rotations, the modified (Craig) DH transform of Table 1
``RotX(alpha) TransX(a) RotZ(theta) TransZ(d)``, poses from position + roll-pitch-yaw (the
problem file's convention), the pipe-level TCP orientation of the carry phase, conversions
between 4x4 matrices and ``pinocchio.SE3``, and the batched forward kinematics of a DH chain.

Units are SI throughout (m, rad).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import pinocchio as pin

from asdtrrt_ompl.problem.roadway import DHRow

TWO_PI = 2.0 * math.pi
HALF_PI = 0.5 * math.pi


# -- small rotation helpers ---------------------------------------------------------------
def rot_x(a: float) -> np.ndarray:
    """Rotation matrix about x by ``a`` [rad]."""
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rot_y(a: float) -> np.ndarray:
    """Rotation matrix about y by ``a`` [rad]."""
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def rot_z(a: float) -> np.ndarray:
    """Rotation matrix about z by ``a`` [rad]."""
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def dh_transform(alpha: float, a: float, theta: float, d: float) -> np.ndarray:
    """Modified-DH transform RotX(alpha) TransX(a) RotZ(theta) TransZ(d) as a 4x4 matrix."""
    ca, sa = math.cos(alpha), math.sin(alpha)
    ct, st = math.cos(theta), math.sin(theta)
    return np.array([[ct, -st, 0.0, a],
                     [st * ca, ct * ca, -sa, -sa * d],
                     [st * sa, ct * sa, ca, ca * d],
                     [0.0, 0.0, 0.0, 1.0]])


def pose_matrix(xyz: Sequence[float], rpy: Sequence[float]) -> np.ndarray:
    """4x4 pose from a position [m] and roll-pitch-yaw [rad], fixed axes x-y-z.

    The rotation is ``Rz(yaw) Ry(pitch) Rx(roll)`` (``pin.rpy.rpyToMatrix``), the convention of
    every ``rpy`` in the problem file.
    """
    T = np.eye(4)
    T[:3, :3] = pin.rpy.rpyToMatrix(*(float(v) for v in rpy))
    T[:3, 3] = np.asarray(xyz, dtype=float)
    return T


def pipe_level_rotation(phi: float, carry_axis: Sequence[float] = (1.0, 0.0, 0.0)) -> np.ndarray:
    """TCP orientation that holds the pipe level and along ``carry_axis``, rolled by ``phi``.

    The TCP frame's x (the pipe axis) is the horizontal ``carry_axis``; its z (the approach)
    is the world z rotated about that axis by ``phi``: ``phi = pi`` is gripper down,
    ``phi = -pi/2`` is gripper facing +y when carrying along +x.  This equals the problem
    file's ``rpy = [phi, 0, yaw]`` with yaw = atan2(axis_y, axis_x), i.e.
    ``Rz(yaw) Rx(phi)``.

    Parameters
    ----------
    phi : float
        Roll about the pipe axis [rad].
    carry_axis : sequence of 3 floats
        Horizontal direction of the pipe axis (normalised here).

    Returns
    -------
    numpy.ndarray
        3x3 rotation matrix, world from TCP.
    """
    axis = np.asarray(carry_axis, dtype=float)
    if abs(axis[2]) > 1e-12 or np.linalg.norm(axis[:2]) == 0.0:
        raise ValueError(f"carry_axis must be a non-zero horizontal vector, got {axis}")
    yaw = math.atan2(axis[1], axis[0])
    return rot_z(yaw) @ rot_x(phi)


def to_se3(T: np.ndarray) -> pin.SE3:
    """``pinocchio.SE3`` of a 4x4 homogeneous matrix."""
    return pin.SE3(np.asarray(T[:3, :3]), np.asarray(T[:3, 3]))


def to_matrix(M: pin.SE3) -> np.ndarray:
    """4x4 homogeneous matrix (a copy) of a ``pinocchio.SE3``."""
    return np.asarray(M.homogeneous).copy()


def skew(v: np.ndarray) -> np.ndarray:
    """Cross-product matrix: ``skew(v) @ w == v x w``."""
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def joint_vector(q: Sequence[float]) -> np.ndarray:
    """``q`` as a float array of the arm's 6 joint values (ValueError for another shape)."""
    q = np.asarray(q, dtype=float)
    if q.shape != (6,):
        raise ValueError(f"expected 6 joint values, got shape {q.shape}")
    return q


def dh_chain_batch(dh: Sequence[DHRow], mount: np.ndarray, tcp_offset: float,
                   Q: np.ndarray) -> np.ndarray:
    """TCP poses of a modified-DH chain for many configurations at once, shape (N, 4, 4).

    ``mount`` is the world placement of frame {0}; the TCP is ``tcp_offset`` beyond the last
    frame along its z.  Plain numpy products, used where thousands of poses are needed.
    """
    Q = np.atleast_2d(np.asarray(Q, dtype=float))
    n = Q.shape[0]
    T = np.broadcast_to(mount, (n, 4, 4)).copy()
    for i, row in enumerate(dh):
        theta = np.full(n, row.theta)
        d = np.full(n, row.d)
        if row.joint_type == "revolute":
            theta = theta + Q[:, i]
        else:
            d = d + Q[:, i]
        ca, sa = math.cos(row.alpha), math.sin(row.alpha)
        ct, st = np.cos(theta), np.sin(theta)
        A = np.zeros((n, 4, 4))
        A[:, 0, 0], A[:, 0, 1], A[:, 0, 3] = ct, -st, row.a
        A[:, 1, 0], A[:, 1, 1], A[:, 1, 2], A[:, 1, 3] = st * ca, ct * ca, -sa, -sa * d
        A[:, 2, 0], A[:, 2, 1], A[:, 2, 2], A[:, 2, 3] = st * sa, ct * sa, ca, ca * d
        A[:, 3, 3] = 1.0
        T = T @ A
    T[:, :3, 3] += T[:, :3, 2] * tcp_offset
    return T


__all__ = ["HALF_PI", "TWO_PI", "dh_chain_batch", "dh_transform", "joint_vector",
           "pipe_level_rotation", "pose_matrix", "rot_x", "rot_y", "rot_z", "skew", "to_matrix",
           "to_se3"]
