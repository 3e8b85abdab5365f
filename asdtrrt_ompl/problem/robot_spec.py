"""The robot of a roadway problem: the paper's DH arm or an arm read from a URDF.

Frozen SI dataclasses (m, rad, s, kg) made by :mod:`asdtrrt_ompl.problem.roadway` (the DH
table of the problem file) and :mod:`asdtrrt_ompl.problem.robot_urdf` (``robot.urdf``, or
``--robot-urdf`` on the command line).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np


@dataclass(frozen=True)
class UrdfArm:
    """Where a URDF arm comes from (the robot section's ``urdf`` form, validated).

    Attributes
    ----------
    urdf : pathlib.Path
        The URDF (its root link is the scene's world frame).
    srdf : pathlib.Path or None
        An SRDF whose ``disable_collisions`` pairs are not checked.
    tcp_frame : str
        The link whose frame is the TCP (x = pipe axis, z = approach).
    grasp_frame : str
        The link the held pipe is fixed to (it moves with the last joint).
    """

    urdf: Path
    srdf: Path | None
    tcp_frame: str
    grasp_frame: str


@dataclass(frozen=True)
class DHRow:
    """One modified (Craig) DH row: alpha_{i-1} [rad], a_{i-1} [m], d_i [m], theta_i [rad].

    For a revolute joint ``theta`` is the offset added to the joint value; for a prismatic
    joint ``d`` is.
    """

    alpha: float
    a: float
    d: float
    theta: float
    joint_type: str


@dataclass(frozen=True)
class JointSpec:
    """Limits of one joint, SI (rad or m; rad/s or m/s; rad/s^2 or m/s^2), unloaded."""

    name: str
    joint_type: str
    lower: float
    upper: float
    max_velocity: float
    max_acceleration: float


@dataclass(frozen=True)
class ArmGeometry:
    """Collision bodies of the arm [m] (see ``problems/roadway.yaml`` for the layout)."""

    column_radius: float
    outer_boom_radius: float
    outer_boom_length: float
    inner_boom_radius: float
    inner_boom_length: float
    inner_boom_gap: float
    wrist_radius: float
    gripper_size: tuple[float, float, float]
    tcp_offset: float


@dataclass(frozen=True)
class RobotSpec:
    """The arm: a DH table with its collision geometry, or (``urdf`` set) a URDF arm, whose
    ``dh`` is empty and ``geometry`` None (joints and bodies come from the URDF; the mount
    is where its first joint sits in the world, for the loader's rules)."""

    name: str
    mount_xyz: tuple[float, float, float]
    mount_rpy: tuple[float, float, float]
    dh: tuple[DHRow, ...]
    joints: tuple[JointSpec, ...]
    geometry: ArmGeometry | None
    payload_capacity: float
    urdf: UrdfArm | None = None

    def joint_values(self, field: str) -> np.ndarray:
        """One field of every joint, in joint order (``"lower"``, ``"max_velocity"``, ...)."""
        return np.array([getattr(j, field) for j in self.joints])

    lower = property(lambda self: self.joint_values("lower"), doc="Lower joint limits.")
    upper = property(lambda self: self.joint_values("upper"), doc="Upper joint limits.")
    max_velocity = property(lambda self: self.joint_values("max_velocity"),
                            doc="Joint velocity limits.")
    max_acceleration = property(lambda self: self.joint_values("max_acceleration"),
                                doc="Joint acceleration limits.")


__all__ = ["ArmGeometry", "DHRow", "JointSpec", "RobotSpec", "UrdfArm"]
