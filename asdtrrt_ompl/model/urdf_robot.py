"""A six-joint arm read from a URDF: the DH arm's interface for any chain.

:class:`UrdfRobot` offers what the collision checker, the carrying space, the planners, the
task and the outputs use of :class:`~asdtrrt_ompl.model.robot.Robot`: the Pinocchio model
and collision geometry (from the URDF, :mod:`asdtrrt_ompl.model.urdf_chain`; bodies on the
URDF's root link never move and are left out: the scene is the problem's), the held pipe as
a body ``pipe`` fixed at the TCP (its axis along the TCP's x, as on the DH arm) and moving
with the grasp frame, forward kinematics one at a time and batched, inverse kinematics by
CLIK from several seeds (:mod:`asdtrrt_ompl.model.numeric_ik`) with the other wrist branch
of each solution added by the closed-form wrist (:mod:`asdtrrt_ompl.model.orientation_wrist`),
the pipe-level wrist of the carrying space, self-collision pairs and reach bounds
(:mod:`asdtrrt_ompl.model.urdf_bodies`; without an SRDF, the pairs not to check are found as
MoveIt's setup assistant finds them, :mod:`asdtrrt_ompl.model.self_collision_matrix`) and
the limits of eq (22).

The carrying space plans (θ1, θ2, q3, φ) and solves joints 4-6 for the pipe's orientation, so
a URDF whose joints 4-6 are not a wrist that can set any orientation is refused here with a
one-line reason.

Units are SI (m, rad, s, kg).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import coal
import numpy as np
import pinocchio as pin

from asdtrrt_ompl.errors import quoted
from asdtrrt_ompl.model.kinematics import (
    joint_vector,
    pipe_level_rotation,
    pose_matrix,
    rot_y,
    to_matrix,
    to_se3,
)
from asdtrrt_ompl.model.numeric_ik import clik, dedup, solve_from_seeds
from asdtrrt_ompl.model.orientation_wrist import OrientationWrist
from asdtrrt_ompl.model.robot import LoadDeratedLimits
from asdtrrt_ompl.model.self_collision_matrix import CollisionMatrix, collision_matrix
from asdtrrt_ompl.model.urdf_bodies import link_spans, reach_of, self_pairs, srdf_disabled_links
from asdtrrt_ompl.model.urdf_chain import ChainKinematics, load_chain
from asdtrrt_ompl.problem.roadway import KeyPose, PipeSpec, RobotSpec

#: Joint values may exceed their limits by this much (rounding).
LIMIT_TOL = 1e-9

#: A wrist-branch candidate counts as an IK solution if its TCP is within this [m, rad].
POSE_TOL = 1e-8


class UrdfRobot(LoadDeratedLimits):
    """The arm of a URDF (module docstring).

    Parameters
    ----------
    spec : RobotSpec
        A spec with ``urdf`` set (:mod:`asdtrrt_ompl.problem.robot_urdf`).
    pipe : PipeSpec or None
        The carried pipe (adds the ``pipe`` body).
    self_clearance : float
        Without an SRDF: a pair closer than this [m] counts as in collision when the
        self-collision matrix is computed (the problem's ``safety.self_clearance``, the
        distance the checker will require of it).

    Attributes
    ----------
    collision_matrix : CollisionMatrix or None
        The computed pairs not to check (None when an SRDF gives them).

    Raises
    ------
    ValueError
        One line starting ``robot.urdf:`` or ``robot.srdf:``.
    """

    def __init__(self, spec: RobotSpec, pipe: PipeSpec | None = None,
                 self_clearance: float = 0.0) -> None:
        arm = spec.urdf
        if arm is None:
            raise ValueError("robot: not a URDF arm (use Robot for the DH table)")
        self.spec, self.pipe, self.arm = spec, pipe, arm
        where = f"robot.urdf: {arm.urdf}"
        self.joint_names = tuple(j.name for j in spec.joints)
        model, geometry = load_chain(arm.urdf, self.joint_names)
        self.model, self.data = model, model.createData()
        self.joint_types = tuple("revolute" if model.joints[k].shortname().startswith(
            ("JointModelR",)) else "prismatic" for k in range(1, 7))
        self.lower = np.array(model.lowerPositionLimit, dtype=float)
        self.upper = np.array(model.upperPositionLimit, dtype=float)
        self.lower.flags.writeable = False
        self.upper.flags.writeable = False
        self._revolute = np.array([t == "revolute" for t in self.joint_types])
        self.tcp_frame_id = model.getFrameId(arm.tcp_frame)
        self.grasp_frame_id = model.getFrameId(arm.grasp_frame)
        tcp = model.frames[self.tcp_frame_id]
        if tcp.parentJoint != 6 or model.frames[self.grasp_frame_id].parentJoint != 6:
            raise ValueError(f"{where}: the TCP and grasp frames must move with the last joint")
        self._tip = to_matrix(tcp.placement)
        self.kinematics = ChainKinematics(model, self._tip)
        self.wrist = OrientationWrist(self.kinematics.axes, self._tip, self.lower, self.upper,
                                      where)
        self.collision_model = self._collision_model(geometry)
        links = {f.name for f in model.frames if f.type == pin.FrameType.BODY}
        self.collision_matrix: CollisionMatrix | None = None
        if arm.srdf is not None:
            disabled = srdf_disabled_links(arm.srdf, links, arm.urdf)
        else:      # every body of the URDF, those on the root link too (MoveIt sees them)
            self.collision_matrix = collision_matrix(
                model, geometry, [model.frames[o.parentFrame].name
                                  for o in geometry.geometryObjects],
                self.lower, self.upper, contact_distance=self_clearance)
            disabled = self.collision_matrix.left_out()
        self._pairs = self_pairs(model, self.collision_model, self.lower, self.upper, disabled,
                                 "pipe" if pipe is not None else None, arm.grasp_frame)
        spans = link_spans(self.kinematics.axes, self.lower, self.upper)
        self._reach = {o.name: reach_of(o, self.kinematics.axes, spans, self.lower, self.upper)
                       for o in self.collision_model.geometryObjects}

    def _collision_model(self, geometry: pin.GeometryModel) -> pin.GeometryModel:
        gm = pin.GeometryModel()
        objects = [o for o in geometry.geometryObjects if o.parentJoint > 0]   # the root
        links = [self.model.frames[o.parentFrame].name for o in objects]       # link's never move
        for o, link in zip(objects, links, strict=True):
            copy = pin.GeometryObject(o)
            if links.count(link) == 1:             # a link of one body: named as the link
                copy.name = link
            gm.addGeometryObject(copy)
        if self.pipe is not None:
            # Cylinder along its local z; Ry(90) turns it onto the TCP's x (the pipe axis).
            M = to_se3(self._tip @ np.block([[rot_y(0.5 * math.pi), np.zeros((3, 1))],
                                             [np.zeros((1, 3)), np.ones((1, 1))]]))
            gm.addGeometryObject(pin.GeometryObject(
                "pipe", 6, self.grasp_frame_id, M,
                coal.Cylinder(self.pipe.radius, self.pipe.length)))
        return gm

    # -- bodies ---------------------------------------------------------------------------
    @property
    def geometry_names(self) -> tuple[str, ...]:
        return tuple(o.name for o in self.collision_model.geometryObjects)

    @property
    def gripper_bodies(self) -> tuple[str, ...]:
        """The bodies that close on the pipe at the grasp: those of the grasp frame's link
        (or, if it has none, every body of the last joint)."""
        grasp = self.arm.grasp_frame
        objs = [o for o in self.collision_model.geometryObjects if o.name != "pipe"]
        own = tuple(o.name for o in objs if self.model.frames[o.parentFrame].name == grasp)
        return own or tuple(o.name for o in objs if o.parentJoint == 6)

    @property
    def control_bodies(self) -> tuple[str, ...]:
        """Bodies AS-DTRRT pushes on (eq (8)): all but those turning with joint 1 alone."""
        return tuple(o.name for o in self.collision_model.geometryObjects
                     if o.parentJoint > 1)

    def _object(self, name: str) -> pin.GeometryObject:
        gm = self.collision_model
        if not gm.existGeometryName(name):
            raise KeyError(f"unknown body {quoted(name)}: use one of {self.geometry_names}")
        return gm.geometryObjects[gm.getGeometryId(name)]

    def body_joint(self, name: str) -> int:
        return int(self._object(name).parentJoint)

    def body_placement(self, name: str) -> np.ndarray:
        return to_matrix(self._object(name).placement)

    def link_of(self, name: str) -> str:
        """The URDF link carrying body ``name`` (the grasp frame for the pipe)."""
        return self.model.frames[self._object(name).parentFrame].name

    def pipe_grasp_placement(self) -> np.ndarray:
        """4x4 placement of the held pipe (z = its axis) in the grasp frame's link."""
        grasp = to_matrix(self.model.frames[self.grasp_frame_id].placement)
        return np.linalg.inv(grasp) @ self.body_placement("pipe")

    def pipe_touch_links(self) -> list[str]:
        """Links never checked against the held pipe (MoveIt's ``touch_links``)."""
        checked = {a for a, b in self.self_collision_pairs(True) if b == "pipe"}
        links = [self.link_of(n) for n in self.geometry_names if n != "pipe"]
        far = {self.link_of(n) for n in checked}
        return sorted({n for n in links if n not in far})

    def self_collision_pairs(self, pipe_attached: bool) -> list[tuple[str, str]]:
        """Pairs of bodies checked against each other (:mod:`~asdtrrt_ompl.model.urdf_bodies`)."""
        arm, carried = self._pairs
        if pipe_attached and self.pipe is None:
            raise ValueError("pipe_attached=True but the robot was built without a pipe")
        return list(arm) + (list(carried) if pipe_attached else [])

    def reach_bounds(self, pipe_attached: bool = True, body: str | None = None) -> np.ndarray:
        """R_i of |dx| <= sum_i R_i |dq_i| (:mod:`~asdtrrt_ompl.model.urdf_bodies`)."""
        if body is not None:
            return self._reach[body].copy()
        return np.max([r for n, r in self._reach.items() if n != "pipe" or pipe_attached],
                      axis=0)

    def displacement_bound(self, q_a, q_b, pipe_attached: bool = True,
                           body: str | None = None) -> float:
        dq = np.abs(joint_vector(q_b) - joint_vector(q_a))
        return float(self.reach_bounds(pipe_attached, body) @ dq)

    # -- kinematics -----------------------------------------------------------------------
    def fk(self, q: Sequence[float]) -> np.ndarray:
        q = joint_vector(q)
        pin.forwardKinematics(self.model, self.data, q)
        return to_matrix(pin.updateFramePlacement(self.model, self.data, self.tcp_frame_id))

    def fk_batch(self, Q: np.ndarray) -> np.ndarray:
        """TCP poses of many configurations (numpy, :class:`ChainKinematics`), (N, 4, 4)."""
        return self.kinematics.tcp(Q)

    def joint_frames(self, q: Sequence[float]) -> np.ndarray:
        return self.kinematics.joints(joint_vector(q)[None])[0]

    def lever_arm(self) -> float:
        """L [m]: joint 2's origin to joint 4's plus joint 4's to the TCP, at the middle of
        the limits (for the paper's arm √(a2² + d3_mid²) + d6 + tcp_offset)."""
        q = 0.5 * (self.lower + self.upper)
        T = self.kinematics.joints(q[None])[0]
        tcp = T[5] @ self._tip
        return float(np.linalg.norm(T[3, :3, 3] - T[1, :3, 3])
                     + np.linalg.norm(tcp[:3, 3] - T[3, :3, 3]))

    def key_pose_transform(self, key_pose: KeyPose) -> np.ndarray:
        if key_pose.joints is not None:
            return self.fk(key_pose.joints)
        return pose_matrix(key_pose.tcp_xyz, key_pose.tcp_rpy)

    def in_limits(self, q: Sequence[float], tol: float = LIMIT_TOL) -> bool:
        q = joint_vector(q)
        return bool(np.all(q >= self.lower - tol) and np.all(q <= self.upper + tol))

    def random_configuration(self, rng: np.random.Generator, n: int | None = None) -> np.ndarray:
        size = (6,) if n is None else (n, 6)
        return rng.uniform(self.lower, self.upper, size=size)

    # -- inverse kinematics ---------------------------------------------------------------
    def wrist_for_orientation(self, q123: Sequence[float], R_tcp: np.ndarray, *,
                              q4_ref: float = 0.0) -> list[tuple[float, float, float]]:
        """Every wrist solution (q4, q5, q6) within limits for the arm at ``q123``."""
        q = np.zeros(6)
        q[:3] = np.asarray(q123, dtype=float)[:3]
        R3 = self.kinematics.joints(q[None], upto=3)[0, 2, :3, :3]
        return self.wrist.all_solutions(R3, np.asarray(R_tcp, dtype=float), q4_ref)

    def wrist_sign(self, q: Sequence[float]) -> int:
        """The wrist branch (+1 / -1) of configuration ``q`` (see ``OrientationWrist``)."""
        return self.wrist.branch_sign(float(joint_vector(q)[4]))

    def ik(self, T_world_tcp: np.ndarray, *, q_ref: Sequence[float] | None = None,
           numerical_fallback: bool = True) -> list[np.ndarray]:
        """IK solutions of a world TCP pose within limits, nearest ``q_ref`` first.

        CLIK from the seeds of :func:`~asdtrrt_ompl.model.numeric_ik.seeds`; each solution's
        other wrist solutions are added where they reach the same pose (exactly so when the
        wrist axes meet in a point).  ``numerical_fallback`` is accepted for the DH arm's
        signature (every solution here is numerical).
        """
        T = np.asarray(T_world_tcp, dtype=float)
        ref = None if q_ref is None else joint_vector(q_ref)
        found = solve_from_seeds(self.model, self.data, self.tcp_frame_id, T, self.lower,
                                 self.upper, ref)
        more = []
        for q in found:
            for w in self.wrist_for_orientation(q[:3], T[:3, :3], q4_ref=float(q[3])):
                c = np.r_[q[:3], w]
                if np.max(np.abs(self.fk(c) - T)) < POSE_TOL:
                    more.append(c)
                else:   # the wrist moved the TCP (axes not meeting): polish from there
                    p = clik(self.model, self.data, self.tcp_frame_id, T, c, self.lower,
                             self.upper)
                    if p is not None:
                        more.append(p)
        out = dedup(found + more)
        if ref is not None:
            out.sort(key=lambda q: float(np.sum(np.abs(q - ref))))
        return out

    # -- the carrying space ---------------------------------------------------------------
    def pipe_level_wrist(self, carry_axis: Sequence[float]) -> UrdfPipeLevelWrist:
        return UrdfPipeLevelWrist(self, carry_axis)


class UrdfPipeLevelWrist:
    """The pipe-level wrist of a URDF arm: ``PipeLevelWrist``'s interface.

    A reduced state s = (q1, q2, q3, φ) gives the arm joints and the TCP orientation
    ``pipe_level_rotation(φ, carry_axis)``; joints 4-6 follow on one wrist branch, q4 and q6
    nearest the references (:meth:`OrientationWrist.solve`).
    """

    def __init__(self, robot: UrdfRobot, carry_axis: Sequence[float]):
        self.robot = robot
        self.carry_axis = tuple(float(a) for a in carry_axis)
        axis = np.asarray(self.carry_axis)
        pipe_level_rotation(0.0, axis)                      # validates the axis
        self._rz = pipe_level_rotation(0.0, axis)           # Rz(yaw), as Rx(0) = I
        self._lo = robot.lower[:3] - LIMIT_TOL
        self._hi = robot.upper[:3] + LIMIT_TOL

    def solve(self, S: np.ndarray, sign: int, q4_ref: float,
              q6_ref: float) -> tuple[np.ndarray, np.ndarray]:
        """Joint values (K, 6) of reduced states (K, 4) and which rows have a solution."""
        S = np.asarray(S, dtype=float).reshape(-1, 4)
        n = len(S)
        Q = np.zeros((n, 6))
        Q[:, :3] = S[:, :3]
        R3 = self.robot.kinematics.joints(Q, upto=3)[:, 2, :3, :3]
        c, s = np.cos(S[:, 3]), np.sin(S[:, 3])
        Rx = np.zeros((n, 3, 3))
        Rx[:, 0, 0] = 1.0
        Rx[:, 1, 1], Rx[:, 1, 2], Rx[:, 2, 1], Rx[:, 2, 2] = c, -s, s, c
        W, ok = self.robot.wrist.solve(R3, self._rz @ Rx, sign, q4_ref, q6_ref)
        ok &= ((S[:, :3] >= self._lo) & (S[:, :3] <= self._hi)).all(axis=1)
        Q[:, 3:] = W
        Q[~ok] = np.nan
        return Q, ok

    def solve_one(self, s: Sequence[float], sign: int, q4_ref: float,
                  q6_ref: float) -> np.ndarray | None:
        """:meth:`solve` of one state, or None."""
        Q, ok = self.solve(np.asarray(s, dtype=float)[None], sign, q4_ref, q6_ref)
        return Q[0] if ok[0] else None


__all__ = ["UrdfPipeLevelWrist", "UrdfRobot"]
