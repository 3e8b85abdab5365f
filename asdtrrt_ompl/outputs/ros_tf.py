"""The plan's link transforms as ROS 2 ``tf2_msgs/msg/TFMessage``s, from the URDF alone.

What ``robot_state_publisher`` would publish from ``/joint_states``, computed here from the
URDF text the bag carries: each fixed joint once as a static transform (parent link ->
child link: the joint's origin), each moving joint per sample (its origin times its
motion: a rotation about its axis for ``revolute`` / ``continuous``, a translation along it
for ``prismatic``).  A moving joint that the plan does not drive stays at 0.  The URDF's
own conventions: ``rpy`` about fixed x, y, z; the axis defaults to x.  A URDF whose root
link is not ``world`` (a user's arm) gets the identity ``world`` -> root link, so that the
markers posed in ``world`` and the arm share one tree.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass

import numpy as np

from asdtrrt_ompl.outputs import ros_messages as rm
from asdtrrt_ompl.outputs.ros_types import plan_typestore

MOVING = ("revolute", "continuous", "prismatic")


@dataclass(frozen=True)
class UrdfJoint:
    """One joint of a URDF: its links, origin (4x4) and unit axis."""

    name: str
    kind: str
    parent: str
    child: str
    origin: np.ndarray
    axis: np.ndarray

    def transform(self, value: float = 0.0) -> np.ndarray:
        """Parent link -> child link at joint value ``value`` (rad or m)."""
        import pinocchio as pin

        motion = np.eye(4)
        if self.kind == "prismatic":
            motion[:3, 3] = value * self.axis
        elif self.kind in ("revolute", "continuous"):
            motion[:3, :3] = pin.exp3(value * self.axis)
        return self.origin @ motion


def _vector(text: str | None, default) -> np.ndarray:
    return np.array([float(v) for v in text.split()] if text else default, dtype=float)


def urdf_joints(urdf_text: str) -> list[UrdfJoint]:
    """The joints of a URDF document, in file order."""
    import pinocchio as pin

    out = []
    for el in ET.fromstring(urdf_text).iter("joint"):
        origin = el.find("origin")
        axis_el = el.find("axis")
        T = np.eye(4)
        if origin is not None:
            T[:3, :3] = pin.rpy.rpyToMatrix(*_vector(origin.get("rpy"), (0.0, 0.0, 0.0)))
            T[:3, 3] = _vector(origin.get("xyz"), (0.0, 0.0, 0.0))
        axis = _vector(axis_el.get("xyz") if axis_el is not None else None, (1.0, 0.0, 0.0))
        out.append(UrdfJoint(el.get("name"), el.get("type"), el.find("parent").get("link"),
                             el.find("child").get("link"), T, axis / np.linalg.norm(axis)))
    return out


def _transform_stamped(ns: int, joint: UrdfJoint, T: np.ndarray):
    types = plan_typestore().types
    p = rm.pose(T)
    vector = types["geometry_msgs/msg/Vector3"](x=p.position.x, y=p.position.y,
                                                 z=p.position.z)
    return types["geometry_msgs/msg/TransformStamped"](
        header=rm.header(ns, joint.parent), child_frame_id=joint.child,
        transform=types["geometry_msgs/msg/Transform"](translation=vector,
                                                      rotation=p.orientation))


def root_link(joints: list[UrdfJoint]) -> str:
    """The URDF's root link: a parent that is no joint's child."""
    children = {j.child for j in joints}
    roots = sorted({j.parent for j in joints} - children)
    if len(roots) != 1:
        raise ValueError(f"the URDF's joints form no single tree (roots: {roots})")
    return roots[0]


def static_tf(ns: int, joints: list[UrdfJoint]):
    """The fixed joints as one ``TFMessage`` (for ``/tf_static``), and the identity from
    ``world`` to the URDF's root link when that is not ``world`` itself (the planner's
    world frame is the root link's: Pinocchio's universe)."""
    fixed = [j for j in joints if j.kind == "fixed"]
    root = root_link(joints)
    if root != rm.WORLD:
        fixed.insert(0, UrdfJoint("world_to_root", "fixed", rm.WORLD, root, np.eye(4),
                                  np.array([1.0, 0.0, 0.0])))
    return plan_typestore().types["tf2_msgs/msg/TFMessage"](
        transforms=[_transform_stamped(ns, j, j.origin) for j in fixed])


def moving_tf(ns: int, joints: list[UrdfJoint], names, q) -> object:
    """The moving joints at the configuration ``q`` (values of the joints ``names``) as one
    ``TFMessage`` (for ``/tf``)."""
    value = dict(zip(names, (float(v) for v in q), strict=True))
    return plan_typestore().types["tf2_msgs/msg/TFMessage"](
        transforms=[_transform_stamped(ns, j, j.transform(value.get(j.name, 0.0)))
                    for j in joints if j.kind in MOVING])


__all__ = ["MOVING", "UrdfJoint", "moving_tf", "root_link", "static_tf", "urdf_joints"]
