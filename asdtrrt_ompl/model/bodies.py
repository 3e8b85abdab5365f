"""The arm's collision bodies: where they sit, their shapes, which pairs can touch, reach bounds.

Six bodies, proximal to distal (:data:`GEOMETRY_NAMES`): the slewing column, the outer and
inner boom of the one-stage telescope, a sphere about the wrist centre, the gripper box and
(once carried) the 4 m pipe.  :class:`ArmBodies` computes, from the problem's geometry and
joint limits alone, each body's placement in its parent joint, its coal shape, the
self-collision pairs worth checking, and the per-joint reach coefficients of the swept-motion
bound used by the collision certificate.  :class:`~asdtrrt_ompl.model.robot.Robot` builds its
Pinocchio geometry model from it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import coal
import numpy as np
import pinocchio as pin

from asdtrrt_ompl.model.ik import ArmConstants
from asdtrrt_ompl.model.kinematics import HALF_PI, rot_x, rot_y
from asdtrrt_ompl.problem.roadway import PipeSpec, RobotSpec

#: Gap between the deck (frame 0's xy plane) and the bottom of the column [m], so that the
#: column never touches the deck it stands on.
COLUMN_BASE_CLEARANCE = 0.01

#: Names of the collision bodies, proximal to distal.
GEOMETRY_NAMES = ("column", "outer_boom", "inner_boom", "wrist", "gripper", "pipe")


@dataclass(frozen=True)
class Body:
    """A collision body: its parent joint (Pinocchio index) and placement in that joint."""

    name: str
    joint: int
    placement: pin.SE3


class ArmBodies:
    """The collision bodies of one arm (module docstring).

    Parameters
    ----------
    spec : RobotSpec
    k : ArmConstants
        The DH constants (``check_structure(spec)``).
    lower, upper : numpy.ndarray
        Joint limits (the telescope stroke bounds the reach).
    pipe : PipeSpec or None
    tcp_offset : float
        The TCP's distance beyond the flange along z6 [m].
    """

    def __init__(self, spec: RobotSpec, k: ArmConstants, lower: np.ndarray, upper: np.ndarray,
                 pipe: PipeSpec | None, tcp_offset: float):
        self.spec = spec
        self._k = k
        self.lower = lower
        self.upper = upper
        self.pipe = pipe
        self.tcp_offset = tcp_offset

    def table(self) -> dict[str, Body]:
        """Placement of every collision body in its parent joint (see the module docstring)."""
        g, k = self.spec.geometry, self._k
        col_len = k.d1 - COLUMN_BASE_CLEARANCE
        bodies = [
            # From the deck (z0 = clearance) up to frame {1}, which is d1 above frame {0}.
            Body("column", 1, pin.SE3(np.eye(3), np.array([0.0, 0.0, -0.5 * col_len]))),
            # The telescope axis is the line x2 = a2 along -y2 (frame 3's origin is
            # (a2, -d3, 0) in frame 2); RotX(90) turns the capsule's z onto -y2.
            Body("outer_boom", 2, pin.SE3(rot_x(HALF_PI),
                                           np.array([k.a2, -0.5 * g.outer_boom_length, 0.0]))),
            # Frame 3's origin is the wrist centre and z3 points along the boom, outwards.
            Body("inner_boom", 3, pin.SE3(np.eye(3), np.array(
                [0.0, 0.0, -(g.inner_boom_gap + 0.5 * g.inner_boom_length)]))),
            # A sphere about the wrist centre: which of joints 3-5 carries it is immaterial to
            # its shape; on joint 3 it adds nothing to the wrist joints' reach bounds.
            Body("wrist", 3, pin.SE3.Identity()),
            Body("gripper", 6, pin.SE3(np.eye(3), np.array([0.0, 0.0, 0.5 * g.gripper_size[2]]))),
        ]
        if self.pipe is not None:
            # Cylinder along its local z; Ry(90) turns it onto x6 (the pipe axis).
            bodies.append(Body("pipe", 6, pin.SE3(rot_y(HALF_PI),
                                                   np.array([0.0, 0.0, self.tcp_offset]))))
        return {b.name: b for b in bodies}

    def shape(self, name: str) -> coal.CollisionGeometry:
        g = self.spec.geometry
        if name == "column":
            return coal.Cylinder(g.column_radius, self._k.d1 - COLUMN_BASE_CLEARANCE)
        if name == "outer_boom":
            return coal.Capsule(g.outer_boom_radius, g.outer_boom_length)
        if name == "inner_boom":
            return coal.Capsule(g.inner_boom_radius, g.inner_boom_length)
        if name == "wrist":
            return coal.Sphere(g.wrist_radius)
        if name == "gripper":
            return coal.Box(*g.gripper_size)
        if name == "pipe":
            return coal.Cylinder(self.pipe.radius, self.pipe.length)
        raise KeyError(name)

    # -- self-collision pairs ----------------------------------------------------------
    def max_dist_from_wc(self, name: str) -> float:
        """Largest distance from the wrist centre of any point of a body on joints 3-6."""
        g, d6 = self.spec.geometry, self._k.d6
        if name == "wrist":
            return g.wrist_radius
        if name == "gripper":
            sx, sy, sz = g.gripper_size
            z = max(abs(d6), abs(d6 + sz))
            return math.sqrt((0.5 * sx) ** 2 + (0.5 * sy) ** 2 + z ** 2)
        if name == "pipe":
            c = abs(d6 + self.tcp_offset)
            return math.sqrt((0.5 * self.pipe.length) ** 2 + (c + self.pipe.radius) ** 2)
        raise KeyError(name)

    def d3_dh_range(self) -> tuple[float, float]:
        return (self.lower[2] + self._k.d3_offset, self.upper[2] + self._k.d3_offset)

    def column_cannot_reach(self, name: str) -> bool:
        """True if body ``name`` (on joints 3-6) can never touch the column.

        The column lies within ``r_col`` of the shoulder (frame {2}'s origin), the body within
        ``rho`` of the wrist centre, and the wrist centre is at least ``L_min`` from the
        shoulder (the retracted telescope): ``L_min - rho > r_col`` proves separation.
        """
        g, k = self.spec.geometry, self._k
        r_col = math.hypot(abs(k.a1) + g.column_radius, k.d1)
        lo, hi = self.d3_dh_range()
        d3_min_abs = 0.0 if lo <= 0.0 <= hi else min(abs(lo), abs(hi))
        l_min = math.hypot(k.a2, d3_min_abs)
        return l_min - self.max_dist_from_wc(name) > r_col

    def self_collision_pairs(self, pipe_attached: bool) -> list[tuple[str, str]]:
        """Pairs of collision bodies worth checking against each other.

        Checked: outer boom - gripper (the retracted telescope with the wrist bent back),
        and with the pipe column, outer boom and inner boom against the pipe; column -
        wrist and column - gripper only if :meth:`column_cannot_reach` cannot rule them out
        (it does for the problem file: the wrist centre is >= 2.4 m from the shoulder).

        Left out, because they never separate, or touch by construction:

        * bodies on one rigid link (inner boom + wrist on joint 3, gripper + pipe on joint 6)
          and the wrist sphere against the gripper or pipe (the sphere is centred on the
          axes of joints 4-6, so their distance is the same in every configuration);
        * column - outer boom (the shoulder pin sits on the column top), outer boom - inner
          boom (the telescope), outer boom - wrist (collinear on the telescope axis, they
          overlap at the retracted stroke);
        * column - inner boom: the retracted inner boom's root is at the shoulder hinge, so
          with the problem file's numbers they overlap for d3 below 2.54-2.68 m (by theta2)
          (the grasp c1 needs d3 = 2.46 m).  A boom dipping into the column beyond the
          hinge needs theta2 < ~25 deg, where the wrist (d3 >= 2.4 m from the shoulder) is
          below the floor (1.66 m under the shoulder): a scene collision anyway;
        * inner boom - gripper: both reach into the wrist housing (the inner boom's end cap
          to 40 mm, the gripper box's root face to d6 = 35 mm from the wrist centre), so they
          overlap whenever the wrist is bent by more than ~65 deg from straight, which every
          gripper-down pose with a near-horizontal boom needs (home, a1, c1: 85-105 deg).

        Parameters
        ----------
        pipe_attached : bool
            Add the pipe's pairs.

        Returns
        -------
        list of (str, str)
            Geometry-object names, proximal body first.
        """
        pairs = [("column", name) for name in ("wrist", "gripper")
                 if not self.column_cannot_reach(name)]
        pairs.append(("outer_boom", "gripper"))
        if pipe_attached:
            if self.pipe is None:
                raise ValueError("pipe_attached=True but the robot was built without a pipe")
            pairs += [("column", "pipe"), ("outer_boom", "pipe"), ("inner_boom", "pipe")]
        return pairs

    def reach(self, name: str) -> np.ndarray:
        """R_i of one body for joints 1..6 (see :meth:`reach_bounds`)."""
        g, k = self.spec.geometry, self._k
        lo, hi = self.d3_dh_range()
        l_sw = math.hypot(k.a2, max(abs(lo), abs(hi)))     # shoulder -> wrist centre, max
        rho_outer = math.hypot(k.a2, g.outer_boom_length) + g.outer_boom_radius
        ends = [abs(v - g.inner_boom_gap - s) for v in (lo, hi) for s in (0.0, g.inner_boom_length)]
        rho_inner = math.hypot(k.a2, max(ends)) + g.inner_boom_radius
        a1 = abs(k.a1)
        R = np.zeros(6)
        if name == "column":
            R[0] = g.column_radius
        elif name == "outer_boom":
            R[0], R[1] = a1 + rho_outer, rho_outer
        elif name == "inner_boom":
            R[0], R[1], R[2] = a1 + rho_inner, rho_inner, 1.0
        else:
            rho = self.max_dist_from_wc(name)
            R[0], R[1], R[2] = a1 + l_sw + rho, l_sw + rho, 1.0
            if name in ("gripper", "pipe"):
                R[3] = R[4] = rho
                if name == "gripper":
                    sx, sy, _ = g.gripper_size
                    R[5] = math.hypot(0.5 * sx, 0.5 * sy)
                else:
                    R[5] = math.hypot(0.5 * self.pipe.length, self.pipe.radius)
        return R


__all__ = ["COLUMN_BASE_CLEARANCE", "GEOMETRY_NAMES", "ArmBodies", "Body"]
