"""URDF export of the arm, so that a third party can rebuild it with Pinocchio alone.

The tree (root = the scene's world frame)::

    world --mount (fixed)--> base_link          frame {0} on the vehicle deck
      base_link --j1--> link1 --j2--> link2 --j3 (prismatic)--> link3 --j4--> link4
        --j5--> link5 --j6--> link6             the DH frames {1}..{6}
      link1 --column_mount--> column             collision bodies, each a link fixed to
      link2 --outer_boom_mount--> outer_boom     its DH link at the body's placement
      link3 --inner_boom_mount--> inner_boom
      link3 --wrist_mount--> wrist
      link6 --flange--> gripper                  the gripper, frame = flange {6}
      gripper --pipe_mount--> pipe               the carried pipe, its axis along local z
      gripper --tcp_mount--> tcp                 the clamp centre (TCP)

Pinocchio names a URDF collision geometry ``<link name>_<index>`` (it ignores the
``<collision name>`` attribute, checked on pin 4.1), hence one link per body: the pipe's
geometry is ``pipe_0``, the gripper's ``gripper_0`` and so on.

Capsules: URDF has no capsule (urdfdom rejects ``<capsule>``: Pinocchio 4.1 then drops all
collision elements of that link, checked), so each boom capsule is written as its exact
decomposition, a cylinder plus a sphere at each end (``outer_boom_0`` cylinder,
``outer_boom_1``/``_2`` spheres): the union is the same point set as the capsule.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pinocchio as pin

from asdtrrt_ompl.model.kinematics import dh_transform
from asdtrrt_ompl.model.robot import EFFORT_NOT_MODELLED, Robot


def _f(x: float) -> str:
    # repr round-trips a double exactly: the reloaded model agrees to the last bit
    # (+ 0.0 turns -0.0 into 0.0, only for readability).
    return repr(float(x) + 0.0)


def _vec(v) -> str:
    return " ".join(_f(x) for x in v)


def _rpy_of(R: np.ndarray) -> np.ndarray:
    """Fixed-axes roll-pitch-yaw of a rotation (URDF's convention: R = Rz Ry Rx)."""
    rpy = np.asarray(pin.rpy.matrixToRpy(np.asarray(R)), dtype=float)
    if np.max(np.abs(pin.rpy.rpyToMatrix(*rpy) - R)) > 1e-12:
        raise ValueError("rotation cannot be written as URDF rpy to 1e-12")
    return rpy


def _origin(parent: ET.Element, T: np.ndarray | None = None, *, xyz=None, rpy=None) -> None:
    if T is not None:
        xyz, rpy = T[:3, 3], _rpy_of(T[:3, :3])
    ET.SubElement(parent, "origin", xyz=_vec(xyz if xyz is not None else (0, 0, 0)),
                  rpy=_vec(rpy if rpy is not None else (0, 0, 0)))


def _link(robot_el: ET.Element, name: str) -> ET.Element:
    return ET.SubElement(robot_el, "link", name=name)


def _shape(link_el: ET.Element, kind: str, attrs: dict[str, str],
           xyz=(0.0, 0.0, 0.0)) -> None:
    """Add the same shape as visual (for viewers) and collision geometry."""
    for tag in ("visual", "collision"):
        el = ET.SubElement(link_el, tag)
        _origin(el, xyz=xyz)
        geom = ET.SubElement(el, "geometry")
        ET.SubElement(geom, kind, **attrs)


def _fixed(robot_el: ET.Element, name: str, parent: str, child: str,
           T: np.ndarray | None = None, *, xyz=None, rpy=None) -> None:
    j = ET.SubElement(robot_el, "joint", name=name, type="fixed")
    ET.SubElement(j, "parent", link=parent)
    ET.SubElement(j, "child", link=child)
    _origin(j, T, xyz=xyz, rpy=rpy)


def build_urdf(robot: Robot) -> ET.Element:
    """The URDF of ``robot`` as an XML element tree (see the module docstring)."""
    spec, g = robot.spec, robot.spec.geometry
    root = ET.Element("robot", name=spec.name)
    _link(root, "world")
    _link(root, "base_link")
    _fixed(root, "mount", "world", "base_link", xyz=spec.mount_xyz, rpy=spec.mount_rpy)

    parent = "base_link"
    for i, (row, js) in enumerate(zip(spec.dh, spec.joints, strict=True)):
        child = f"link{i + 1}"
        _link(root, child)
        # The joint's origin is the DH placement with its constant offsets; the joint then
        # moves about / along its local z, exactly as in Robot.model.
        T = dh_transform(row.alpha, row.a, row.theta, row.d)
        j = ET.SubElement(root, "joint", name=js.name, type=js.joint_type)
        ET.SubElement(j, "parent", link=parent)
        ET.SubElement(j, "child", link=child)
        _origin(j, T)
        ET.SubElement(j, "axis", xyz="0 0 1")
        ET.SubElement(j, "limit", lower=_f(js.lower), upper=_f(js.upper),
                      effort=_f(EFFORT_NOT_MODELLED), velocity=_f(js.max_velocity))
        parent = child

    def body_link(name: str) -> ET.Element:
        el = _link(root, name)
        _fixed(root, f"{name}_mount", f"link{robot.body_joint(name)}", name,
               robot.body_placement(name))
        return el

    # The column's length is derived from d1 in Robot: read it back from its coal shape.
    gm = robot.collision_model
    column = gm.geometryObjects[gm.getGeometryId("column")].geometry
    _shape(body_link("column"), "cylinder",
           {"radius": _f(column.radius), "length": _f(2.0 * column.halfLength)})
    for name, radius, length in (("outer_boom", g.outer_boom_radius, g.outer_boom_length),
                                 ("inner_boom", g.inner_boom_radius, g.inner_boom_length)):
        el = body_link(name)
        _shape(el, "cylinder", {"radius": _f(radius), "length": _f(length)})
        for z in (-0.5 * length, 0.5 * length):
            _shape(el, "sphere", {"radius": _f(radius)}, xyz=(0.0, 0.0, z))
    _shape(body_link("wrist"), "sphere", {"radius": _f(g.wrist_radius)})

    grip = _link(root, "gripper")
    _fixed(root, "flange", "link6", "gripper")
    _shape(grip, "box", {"size": _vec(g.gripper_size)}, xyz=(0.0, 0.0, 0.5 * g.gripper_size[2]))
    if robot.pipe is not None:
        pipe = _link(root, "pipe")
        # The pipe link's z is the pipe axis (x6): Ry(90 deg) about the TCP.
        _fixed(root, "pipe_mount", "gripper", "pipe", xyz=(0.0, 0.0, robot.tcp_offset),
               rpy=(0.0, 0.5 * math.pi, 0.0))
        _shape(pipe, "cylinder", {"radius": _f(robot.pipe.radius),
                                  "length": _f(robot.pipe.length)})
    _link(root, "tcp")
    _fixed(root, "tcp_mount", "gripper", "tcp", xyz=(0.0, 0.0, robot.tcp_offset))
    return root


def export_urdf(robot: Robot, path: str | Path) -> Path:
    """Write the arm's URDF (kinematics, limits, collision geometry, pipe, tcp) to ``path``.

    ``pin.buildModelFromUrdf(path)`` gives the same kinematics as ``robot.model`` (joints
    ``j1``..``j6`` in order, frame ``tcp``; the universe is the world) and
    ``pin.buildGeomFromUrdf(model, path, pin.COLLISION)`` the collision bodies (capsules as
    cylinder + two spheres, see the module docstring).

    Returns
    -------
    pathlib.Path
        The file written.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tree = ET.ElementTree(build_urdf(robot))
    ET.indent(tree, space="  ")
    with open(path, "wb") as fh:
        fh.write(b'<?xml version="1.0"?>\n')
        fh.write(f"<!-- {robot.spec.name}: generated by asdtrrt_ompl.model.urdf; SI units "
                 "(m, rad). -->\n".encode())
        tree.write(fh, encoding="utf-8", xml_declaration=False)
        fh.write(b"\n")
    return path


__all__ = ["build_urdf", "export_urdf"]
