"""The pipe-installation arm: a Pinocchio model built from the paper's modified-DH table.

Kinematics (paper §2.4, Table 1)
--------------------------------
Each row of the table gives the modified (Craig) DH transform

    T_{i-1,i} = RotX(alpha_{i-1}) . TransX(a_{i-1}) . RotZ(theta_i) . TransZ(d_i),

so the Pinocchio joint ``i`` is placed at ``RotX(alpha_{i-1}) TransX(a_{i-1}) RotZ(theta0_i)
TransZ(d0_i)`` in joint ``i-1`` (the offsets ``theta0``/``d0`` of the table row) and moves about
(revolute) or along (prismatic, joint 3) its local z.  The mount on the vehicle is the
placement of joint 1 in the world, so the model's universe is the scene's world frame.
Frames 3, 4 and 5 share one origin, the *wrist centre*, and z6 passes through it: joints 4-6
form a spherical wrist and the wrist centre depends on (theta1, theta2, d3) only.  In frame 1
it lies at

    (a1 + a2 c2 + d3 s2,  0,  a2 s2 - d3 c2),

so theta2 = 0 points the telescopic big arm straight down and theta2 = 90 deg horizontal.
The flange (frame 6's origin) is ``d6`` beyond the wrist centre along z6 and the TCP (the clamp
centre = the pipe centre when grasped) ``tcp_offset`` beyond the flange along z6.  The TCP
frame has the orientation of frame 6: x = pipe axis, z = approach.

The closed-form inverse kinematics (eqs (1)-(6), and where the paper's printed equations differ
from Table 1) is in :mod:`asdtrrt_ompl.model.ik`; the kinematic helpers shared with it
(rotations, the DH transform, poses) are in :mod:`asdtrrt_ompl.model.kinematics`.

Units are SI throughout (m, rad, s, kg).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import pinocchio as pin

from asdtrrt_ompl.model.bodies import COLUMN_BASE_CLEARANCE, GEOMETRY_NAMES, ArmBodies
from asdtrrt_ompl.model.ik import LIMIT_TOL, ArmIK, check_structure, within_limits
from asdtrrt_ompl.model.kinematics import (
    dh_chain_batch,
    dh_transform,
    joint_vector,
    pose_matrix,
    skew,
    to_matrix,
    to_se3,
)
from asdtrrt_ompl.model.wrist_batch import PipeLevelWrist
from asdtrrt_ompl.problem.roadway import KeyPose, PipeSpec, RobotSpec

#: Effort limit written into the model and URDF.  The paper gives no actuator torques; the
#: arm's dynamics are not modelled, so this is only a number URDF requires.
EFFORT_NOT_MODELLED = 1e6


class LoadDeratedLimits:
    """Joint limits derated by the carried load, eq (22), for an arm whose ``spec`` has
    ``max_velocity``, ``max_acceleration`` and ``payload_capacity`` (the DH arm and the
    URDF arm share them)."""

    def _derating(self, load_mass: float) -> float:
        m_max = self.spec.payload_capacity
        if not 0.0 <= load_mass < m_max:
            raise ValueError(f"load mass {load_mass} kg must be in [0, {m_max}) kg "
                             "(payload capacity m_max of eq (22))")
        return 1.0 - load_mass / m_max

    def velocity_limits(self, load_mass: float = 0.0) -> np.ndarray:
        """Joint speed limits under a load: v_max (1 - m/m_max), eq (22) [rad/s, m/s]."""
        return self.spec.max_velocity * self._derating(load_mass)

    def acceleration_limits(self, load_mass: float = 0.0) -> np.ndarray:
        """Joint acceleration limits under a load: a_max (1 - m/m_max), eq (22)."""
        return self.spec.max_acceleration * self._derating(load_mass)


class Robot(LoadDeratedLimits):
    """The six-axis pipe-installation arm (paper §2.4-2.5) as Pinocchio and coal models.

    Parameters
    ----------
    spec : RobotSpec
        The robot of the problem file (DH table, limits, collision geometry, mount).
    pipe : PipeSpec or None
        The carried pipe.  With a pipe the collision model has a ``pipe`` body fixed to
        joint 6, centred at the TCP along x6, present whether or not the pipe is attached
        (the collision checker decides when it is active).

    Attributes
    ----------
    model : pinocchio.Model
        Joints ``spec.joints[i].name`` with limits; frames ``base_link`` (frame {0}),
        the joint frames, ``link1``..``link6``, ``wrist_center``, ``flange`` (frame {6}) and
        ``tcp``.  The universe is the scene's world frame.
    collision_model : pinocchio.GeometryModel
        coal shapes named as :data:`GEOMETRY_NAMES` (no collision pairs: see
        :meth:`self_collision_pairs`).
    data : pinocchio.Data
        Scratch data of ``model`` used by this object's methods (not thread-safe; create
        your own with ``model.createData()`` for concurrent use).
    """

    def __init__(self, spec: RobotSpec, pipe: PipeSpec | None = None) -> None:
        self.spec = spec
        self.pipe = pipe
        self._k = check_structure(spec)
        g = spec.geometry
        if self._k.d1 <= COLUMN_BASE_CLEARANCE:
            raise ValueError(f"robot.dh[0].d: d1 = {self._k.d1} m leaves no room for the "
                             "column above the deck")
        self.joint_names = tuple(j.name for j in spec.joints)
        self.joint_types = tuple(j.joint_type for j in spec.joints)
        self._revolute = np.array([t == "revolute" for t in self.joint_types])
        self.lower = spec.lower.copy()
        self.upper = spec.upper.copy()
        self.lower.flags.writeable = False
        self.upper.flags.writeable = False
        self.mount = pose_matrix(spec.mount_xyz, spec.mount_rpy)
        self.tcp_offset = g.tcp_offset
        self.model = self._build_model()
        self.data = self.model.createData()
        self.tcp_frame_id = self.model.getFrameId("tcp")
        self.bodies = ArmBodies(spec, self._k, self.lower, self.upper, pipe, self.tcp_offset)
        self._bodies = self.bodies.table()
        self.collision_model = self._build_collision_model()
        # Shares this robot's limits, model and scratch data (the IK's FK passes use it).
        self._ik = ArmIK(k=self._k, lower=self.lower, upper=self.upper, revolute=self._revolute,
                         mount_inv=np.linalg.inv(self.mount), tcp_offset=self.tcp_offset,
                         model=self.model, data=self.data, tcp_frame_id=self.tcp_frame_id)

    # -- model construction ---------------------------------------------------------------
    def _build_model(self) -> pin.Model:
        spec = self.spec
        model = pin.Model()
        model.name = spec.name
        base = model.addFrame(pin.Frame("base_link", 0, 0, to_se3(self.mount),
                                        pin.FrameType.OP_FRAME))
        parent, prev_frame = 0, base
        for i, (row, js) in enumerate(zip(spec.dh, spec.joints, strict=True)):
            M = dh_transform(row.alpha, row.a, row.theta, row.d)
            if i == 0:
                M = self.mount @ M
            jm = pin.JointModelRZ() if row.joint_type == "revolute" else pin.JointModelPZ()
            jid = model.addJoint(parent, jm, to_se3(M), js.name,
                                 np.array([EFFORT_NOT_MODELLED]), np.array([js.max_velocity]),
                                 np.array([js.lower]), np.array([js.upper]))
            jf = model.addJointFrame(jid, prev_frame)
            prev_frame = model.addBodyFrame(f"link{i + 1}", jid, pin.SE3.Identity(), jf)
            parent = jid
        j3, j6 = 3, 6
        model.addFrame(pin.Frame("wrist_center", j3, model.getFrameId("link3"),
                                 pin.SE3.Identity(), pin.FrameType.OP_FRAME))
        flange = model.addFrame(pin.Frame("flange", j6, model.getFrameId("link6"),
                                          pin.SE3.Identity(), pin.FrameType.OP_FRAME))
        model.addFrame(pin.Frame("tcp", j6, flange,
                                 pin.SE3(np.eye(3), np.array([0.0, 0.0, self.tcp_offset])),
                                 pin.FrameType.OP_FRAME))
        return model

    def _build_collision_model(self) -> pin.GeometryModel:
        gm = pin.GeometryModel()
        for b in self._bodies.values():
            frame = self.model.getFrameId(f"link{b.joint}")
            gm.addGeometryObject(pin.GeometryObject(b.name, b.joint, frame, b.placement,
                                                    self.bodies.shape(b.name)))
        return gm

    @property
    def geometry_names(self) -> tuple[str, ...]:
        """Names of the collision bodies of this robot (``pipe`` only with a pipe)."""
        return tuple(self._bodies)

    def body_joint(self, name: str) -> int:
        """Pinocchio joint index (1..6) carrying collision body ``name``."""
        return self._bodies[name].joint

    def body_placement(self, name: str) -> np.ndarray:
        """4x4 placement of collision body ``name`` in its parent joint's frame."""
        return to_matrix(self._bodies[name].placement)

    def self_collision_pairs(self, pipe_attached: bool) -> list[tuple[str, str]]:
        """Pairs of collision bodies worth checking against each other (see
        :meth:`asdtrrt_ompl.model.bodies.ArmBodies.self_collision_pairs`)."""
        return self.bodies.self_collision_pairs(pipe_attached)

    # -- kinematics -----------------------------------------------------------------------
    def fk(self, q: Sequence[float]) -> np.ndarray:
        """TCP pose in the world (4x4) at joint values ``q`` (rad, m)."""
        q = joint_vector(q)
        pin.forwardKinematics(self.model, self.data, q)
        return to_matrix(pin.updateFramePlacement(self.model, self.data, self.tcp_frame_id))

    def joint_frames(self, q: Sequence[float]) -> np.ndarray:
        """World placements of joints 1..6 (= DH frames {1}..{6}), shape (6, 4, 4)."""
        q = joint_vector(q)
        pin.forwardKinematics(self.model, self.data, q)
        return np.stack([to_matrix(self.data.oMi[j]) for j in range(1, 7)])

    def wrist_center(self, q: Sequence[float]) -> np.ndarray:
        """World position of the wrist centre (origin of frames 3-5); depends on q1..q3."""
        q = joint_vector(q)
        pin.forwardKinematics(self.model, self.data, q)
        return np.array(self.data.oMi[3].translation)

    def fk_batch(self, Q: np.ndarray) -> np.ndarray:
        """TCP poses for many configurations at once (numpy DH products), shape (N, 4, 4).

        Same result as :meth:`fk` (tested); used where thousands of poses are needed.
        """
        return dh_chain_batch(self.spec.dh, self.mount, self.tcp_offset, Q)

    def key_pose_transform(self, key_pose: KeyPose) -> np.ndarray:
        """World TCP pose (4x4) of a task key pose (TCP pose, or joints through FK)."""
        if key_pose.joints is not None:
            return self.fk(key_pose.joints)
        return pose_matrix(key_pose.tcp_xyz, key_pose.tcp_rpy)

    def in_limits(self, q: Sequence[float], tol: float = LIMIT_TOL) -> bool:
        """True if every joint value is within its limits (with tolerance ``tol``)."""
        return within_limits(joint_vector(q), self.lower, self.upper, tol)

    def random_configuration(self, rng: np.random.Generator, n: int | None = None) -> np.ndarray:
        """Uniform joint values within the limits: shape (6,), or (n, 6) if ``n`` is given."""
        size = (6,) if n is None else (n, 6)
        return rng.uniform(self.lower, self.upper, size=size)

    # -- inverse kinematics (asdtrrt_ompl.model.ik) ---------------------------------------
    def wrist_for_orientation(self, q123: Sequence[float], R_tcp: np.ndarray, *,
                              q4_ref: float = 0.0) -> list[tuple[float, float, float]]:
        """Wrist joints (q4, q5, q6) within limits giving the TCP world orientation ``R_tcp``.

        The spherical wrist's part of the closed form with the arm at ``q123`` (q1, q2, q3);
        ``q4_ref`` is theta4 at the wrist singularity.  See
        :meth:`asdtrrt_ompl.model.ik.ArmIK.wrist_for_orientation`.
        """
        return self._ik.wrist_for_orientation(q123, R_tcp, q4_ref=q4_ref)

    def ik(self, T_world_tcp: np.ndarray, *, q_ref: Sequence[float] | None = None,
           numerical_fallback: bool = True) -> list[np.ndarray]:
        """Every closed-form IK solution (eqs (1)-(6)) of a world TCP pose within limits.

        Sorted by distance to ``q_ref`` when given; if the closed form yields nothing and
        ``numerical_fallback`` is set, the converged :meth:`ik_numerical` solution.  See
        :meth:`asdtrrt_ompl.model.ik.ArmIK.ik`.
        """
        return self._ik.ik(T_world_tcp, q_ref=q_ref, numerical_fallback=numerical_fallback)

    def ik_numerical(self, T_world_tcp: np.ndarray, q0: Sequence[float], *,
                     tol: float = 1e-10, max_iter: int = 200,
                     damping: float = 1e-10) -> np.ndarray | None:
        """Damped-least-squares IK from ``q0`` (fallback of :meth:`ik`), or None.

        See :meth:`asdtrrt_ompl.model.ik.ArmIK.ik_numerical`.
        """
        return self._ik.ik_numerical(T_world_tcp, q0, tol=tol, max_iter=max_iter,
                                     damping=damping)

    def wrist_sign(self, q: Sequence[float]) -> int:
        """The wrist branch of ``q``: the sign of sin θ5 (+1 at θ5 = 0 or π)."""
        return 1 if math.sin(float(joint_vector(q)[4])) >= 0.0 else -1

    def pipe_level_wrist(self, carry_axis: Sequence[float]) -> PipeLevelWrist:
        """The batched pipe-level wrist of the carrying space (closed form, eqs (4)-(6))."""
        return PipeLevelWrist(self, carry_axis)


    # -- Jacobians and control points -----------------------------------------------------
    def _resolve_body(self, body_name: str) -> tuple[int, pin.SE3]:
        if body_name in self._bodies:
            b = self._bodies[body_name]
            return b.joint, b.placement
        if body_name in self.joint_names:
            return self.joint_names.index(body_name) + 1, pin.SE3.Identity()
        if body_name.startswith("link") and body_name[4:] in {"1", "2", "3", "4", "5", "6"}:
            return int(body_name[4:]), pin.SE3.Identity()
        raise KeyError(f"unknown body {body_name!r}: use one of {self.geometry_names}, a "
                       "joint name or link1..link6")

    def point_jacobian(self, q: Sequence[float], body_name: str,
                       local_point: Sequence[float]) -> np.ndarray:
        """World linear Jacobian (3x6) of a point rigidly attached to a body.

        Parameters
        ----------
        q : sequence of 6 floats
        body_name : str
            A collision body (``local_point`` in that body's own frame, the frame its coal
            shape is defined in: e.g. the pipe's axis is its local z), or a joint name /
            ``link<i>`` (``local_point`` in DH frame {i}).
        local_point : sequence of 3 floats

        Returns
        -------
        numpy.ndarray
            J with dp/dt = J dq/dt, p the point in world coordinates.
        """
        q = joint_vector(q)
        jid, M = self._resolve_body(body_name)
        pin.computeJointJacobians(self.model, self.data, q)
        return self._point_jac(jid, M, np.asarray(local_point, dtype=float))

    def _point_jac(self, jid: int, M: pin.SE3, local_point: np.ndarray) -> np.ndarray:
        """Needs computeJointJacobians done at the current q."""
        oMi = self.data.oMi[jid]
        p = oMi.act(M.act(local_point))
        J = pin.getJointJacobian(self.model, self.data, jid, pin.LOCAL_WORLD_ALIGNED)
        # v_p = v_o + w x (p - o) = J_v - [p - o]x J_w
        return J[:3] - skew(p - oMi.translation) @ J[3:]

    def control_point_list(self, pipe_attached: bool) -> list[tuple[str, np.ndarray]]:
        """(body, local point) pairs spread over the links, gripper and (if attached) pipe.

        Local points are in each body's own frame (see :meth:`point_jacobian`).  The column is
        left out: it only turns about its own axis, so a force on it cannot move it.
        """
        g = self.spec.geometry
        pts: list[tuple[str, np.ndarray]] = []
        for f in (0.25, 0.5, 0.75, 1.0):
            pts.append(("outer_boom", np.array([0.0, 0.0, (f - 0.5) * g.outer_boom_length])))
        for f in (0.0, 0.5, 1.0):
            pts.append(("inner_boom", np.array([0.0, 0.0, (f - 0.5) * g.inner_boom_length])))
        pts.append(("wrist", np.zeros(3)))
        pts.append(("gripper", np.zeros(3)))
        pts.append(("gripper", np.array([0.0, 0.0, 0.5 * g.gripper_size[2]])))
        if pipe_attached:
            if self.pipe is None:
                raise ValueError("pipe_attached=True but the robot was built without a pipe")
            for z in np.linspace(-0.5, 0.5, 5) * self.pipe.length:
                pts.append(("pipe", np.array([0.0, 0.0, z])))
        return pts

    def control_points(self, q: Sequence[float],
                       pipe_attached: bool) -> tuple[np.ndarray, list[tuple[str, np.ndarray]]]:
        """World positions (N x 3) of :meth:`control_point_list` at ``q``, and that list."""
        q = joint_vector(q)
        pts = self.control_point_list(pipe_attached)
        pin.forwardKinematics(self.model, self.data, q)
        world = np.array([self.data.oMi[self._bodies[b].joint].act(
            self._bodies[b].placement.act(p)) for b, p in pts])
        return world, pts

    def control_point_jacobians(self, q: Sequence[float],
                                pipe_attached: bool) -> tuple[np.ndarray, np.ndarray]:
        """World positions (N x 3) and linear Jacobians (N x 3 x 6) of the control points.

        One Jacobian pass for all points (faster than N calls of :meth:`point_jacobian`).
        """
        q = joint_vector(q)
        pts = self.control_point_list(pipe_attached)
        pin.computeJointJacobians(self.model, self.data, q)
        world, jacs = [], []
        for b, p in pts:
            body = self._bodies[b]
            world.append(self.data.oMi[body.joint].act(body.placement.act(p)))
            jacs.append(self._point_jac(body.joint, body.placement, p))
        return np.array(world), np.array(jacs)

    # -- swept-motion displacement bound --------------------------------------------------
    def reach_bounds(self, pipe_attached: bool = True, body: str | None = None) -> np.ndarray:
        """Coefficients R_i of the swept-motion bound |dx| <= sum_i R_i |dq_i|, shape (6,).

        For a revolute joint i, R_i bounds the distance from joint i's axis of every point of
        the bodies distal to it, over every configuration within limits; for the prismatic
        joint 3, R_3 = 1 (its motion translates the distal bodies rigidly).

        Derivation: along a straight joint-space segment q(s) = q_a + s (q_b - q_a), a point
        p of the arm moves with dp/ds = sum_i J_i dq_i, where J_i = z_i x (p - o_i) for a
        revolute joint (|J_i| = distance of p from axis i <= R_i) and J_i = z_i for the
        prismatic one (|J_i| = 1), and J_i = 0 for a joint not proximal to p's body.  So
        |p(1) - p(0)| <= int_0^1 |dp/ds| ds <= sum_i R_i |dq_i| for every material point.
        The R_i used (all from triangle inequalities, d3 at its largest stroke):

        * joint 1: a1 + (largest distance of the body from the shoulder); column: its radius;
        * joint 2: largest distance from the shoulder, i.e. sqrt(a2^2 + d3max^2) + the
          body's extent from the wrist centre for the wrist, gripper and pipe, and
          sqrt(a2^2 + L^2) + r for the booms;
        * joints 4, 5 (through the wrist centre): the body's extent from the wrist centre,
          sqrt((L/2)^2 + (d6 + tcp_offset + r)^2) for the pipe;
        * joint 6 (z6 through the wrist centre and TCP): the body's extent from z6,
          sqrt((L/2)^2 + r^2) for the pipe.

        Parameters
        ----------
        pipe_attached : bool
            Include the pipe (it dominates every R_i of joints 1, 2, 4, 5, 6).
        body : str, optional
            Bound for one collision body only (tighter, for per-body clearances).
        """
        if body is not None:
            return self.bodies.reach(body)
        names = [n for n in self._bodies if n != "pipe" or pipe_attached]
        if pipe_attached and self.pipe is None:
            raise ValueError("pipe_attached=True but the robot was built without a pipe")
        return np.max([self.bodies.reach(n) for n in names], axis=0)

    def displacement_bound(self, q_a: Sequence[float], q_b: Sequence[float],
                           pipe_attached: bool = True, body: str | None = None) -> float:
        """Upper bound [m] on how far any point moves on the straight segment q_a -> q_b.

        ``sum_i R_i |q_b,i - q_a,i|`` with :meth:`reach_bounds` (joint differences taken as
        given, not wrapped: the segment is the straight one in joint space).
        """
        dq = np.abs(joint_vector(q_b) - joint_vector(q_a))
        return float(self.reach_bounds(pipe_attached, body) @ dq)


__all__ = ["COLUMN_BASE_CLEARANCE", "EFFORT_NOT_MODELLED", "GEOMETRY_NAMES", "Robot"]
