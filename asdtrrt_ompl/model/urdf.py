"""URDF export of the arm (and of the pipe it carries), rebuilt with Pinocchio alone.

The tree of ``robot.urdf`` (root = the scene's world frame)::

    world --mount (fixed)--> base_link          frame {0} on the vehicle deck
      base_link --j1--> link1 --j2--> link2 --j3 (prismatic)--> link3 --j4--> link4
        --j5--> link5 --j6--> link6             the DH frames {1}..{6}
      link1 --column_mount--> column             collision bodies, each a link fixed to
      link2 --outer_boom_mount--> outer_boom     its DH link at the body's placement
      link3 --inner_boom_mount--> inner_boom
      link3 --wrist_mount--> wrist
      link6 --flange--> gripper                  the gripper, frame = flange {6}
      gripper --tcp_mount--> tcp                 the clamp centre (TCP)

The pipe is not part of the arm: it lies in the bin until the grasp.  ``pipe.urdf``
(:func:`export_pipe_urdf`) is the pipe alone, one link ``pipe`` whose z axis is the pipe
axis, and :func:`pipe_grasp_placement` is where that link sits in the ``gripper`` link
while it is held (the attach entry of ``scene.json``, see
:mod:`asdtrrt_ompl.model.scene_io`).  ``build_urdf(robot, with_pipe=True)`` still gives the
arm with the pipe fixed to the gripper (``gripper --pipe_mount--> pipe``) for a viewer.

Pinocchio names a URDF collision geometry ``<link name>_<index>`` (it ignores the
``<collision name>`` attribute, checked on pin 4.1), hence one link per body: the
gripper's geometry is ``gripper_0`` and so on.

Capsules: URDF has no capsule (urdfdom rejects ``<capsule>``: Pinocchio 4.1 then drops all
collision elements of that link, checked), so each boom capsule is written as its exact
decomposition, a cylinder plus a sphere at each end (``outer_boom_0`` cylinder,
``outer_boom_1``/``_2`` spheres): the union is the same point set as the capsule.

Inertials: the paper gives no masses of the arm and this project models no dynamics, so
each body link carries the *nominal* inertia of its collision shape filled uniformly at
:data:`NOMINAL_DENSITY` (what simulators and ``robot_state_publisher`` want to find, not a
measured value); the DH links without a body (link1..link6, world, base_link, tcp) carry
none.  The pipe's inertial is its own: the problem's mass spread over the tube of its outer
diameter and wall thickness.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pinocchio as pin

from asdtrrt_ompl.files import write_atomic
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


#: Density [kg/m^3] of the nominal inertials (see the module docstring): a hollow steel
#: structure, about an eighth of the body's volume steel.
NOMINAL_DENSITY = 1000.0

#: RGBA of each body in viewers (RViz, the replay use the same hues).
BODY_RGBA = {"column": (0.3, 0.3, 0.3, 1.0), "outer_boom": (0.17, 0.63, 0.17, 1.0),
             "inner_boom": (0.36, 0.78, 0.36, 1.0), "wrist": (0.12, 0.44, 0.12, 1.0),
             "gripper": (0.84, 0.15, 0.16, 1.0), "pipe": (1.0, 0.5, 0.05, 1.0)}


def _shape(link_el: ET.Element, kind: str, attrs: dict[str, str],
           xyz=(0.0, 0.0, 0.0)) -> None:
    """Add the same shape as visual (for viewers) and collision geometry."""
    name = link_el.get("name")
    for tag in ("visual", "collision"):
        el = ET.SubElement(link_el, tag)
        _origin(el, xyz=xyz)
        geom = ET.SubElement(el, "geometry")
        ET.SubElement(geom, kind, **attrs)
        if tag == "visual" and name in BODY_RGBA:
            # A named material per link: RViz colours the body, urdfdom accepts the
            # definition inline.
            mat = ET.SubElement(el, "material", name=f"{name}_color")
            ET.SubElement(mat, "color", rgba=_vec(BODY_RGBA[name]))


def _inertial(link_el: ET.Element, inertia: pin.Inertia, xyz=(0.0, 0.0, 0.0)) -> None:
    """``<inertial>`` at ``xyz`` in the link (principal axes = the link's axes)."""
    el = ET.Element("inertial")
    # URDF wants the inertial first among a link's children only by convention; put it
    # first for readers that expect it.
    link_el.insert(0, el)
    _origin(el, xyz=xyz)
    ET.SubElement(el, "mass", value=_f(inertia.mass))
    Ic = np.asarray(inertia.inertia)
    ET.SubElement(el, "inertia", ixx=_f(Ic[0, 0]), ixy=_f(Ic[0, 1]), ixz=_f(Ic[0, 2]),
                  iyy=_f(Ic[1, 1]), iyz=_f(Ic[1, 2]), izz=_f(Ic[2, 2]))


def nominal_inertia(shape: str, size, density: float = NOMINAL_DENSITY) -> pin.Inertia:
    """Inertia about the centre of a solid ``shape`` of uniform ``density``.

    ``shape``/``size`` as the scene's primitives: box (lx, ly, lz), sphere (r,), cylinder /
    capsule (r, length of the axis segment along local z).
    """
    if shape == "box":
        lx, ly, lz = size
        return pin.Inertia.FromBox(density * lx * ly * lz, lx, ly, lz)
    if shape == "sphere":
        (r,) = size
        return pin.Inertia.FromSphere(density * 4.0 / 3.0 * math.pi * r ** 3, r)
    r, length = size
    if shape == "cylinder":
        return pin.Inertia.FromCylinder(density * math.pi * r * r * length, r, length)
    if shape == "capsule":
        mass = density * (math.pi * r * r * length + 4.0 / 3.0 * math.pi * r ** 3)
        return pin.Inertia.FromCapsule(mass, r, length)
    raise ValueError(f"unknown shape {shape!r}")


def pipe_inertia(pipe) -> pin.Inertia:
    """The pipe's inertia about its centre: ``pipe.mass`` over a tube along local z."""
    ro = pipe.radius
    ri = max(ro - pipe.wall_thickness, 0.0)
    m, length = pipe.mass, pipe.length
    axial = 0.5 * m * (ro * ro + ri * ri)
    transverse = m * (3.0 * (ro * ro + ri * ri) + length * length) / 12.0
    return pin.Inertia(m, np.zeros(3), np.diag([transverse, transverse, axial]))


def _fixed(robot_el: ET.Element, name: str, parent: str, child: str,
           T: np.ndarray | None = None, *, xyz=None, rpy=None) -> None:
    j = ET.SubElement(robot_el, "joint", name=name, type="fixed")
    ET.SubElement(j, "parent", link=parent)
    ET.SubElement(j, "child", link=child)
    _origin(j, T, xyz=xyz, rpy=rpy)


def pipe_grasp_placement(robot: Robot) -> np.ndarray:
    """4x4 placement of the held pipe's link (``pipe.urdf``) in the ``gripper`` link.

    The robot's own ``pipe`` body on joint 6 (whose frame is the gripper link's): origin at
    the TCP, z (the cylinder's axis) along x6, the pipe axis.
    """
    if robot.pipe is None:
        raise ValueError("the robot was built without a pipe")
    if robot.spec.urdf is not None:         # a URDF arm: in its grasp frame's link
        return robot.pipe_grasp_placement()
    return robot.body_placement("pipe")


def _pipe_link(root: ET.Element, robot: Robot) -> None:
    pipe = _link(root, "pipe")
    _shape(pipe, "cylinder", {"radius": _f(robot.pipe.radius),
                              "length": _f(robot.pipe.length)})
    _inertial(pipe, pipe_inertia(robot.pipe))


def build_urdf(robot: Robot, *, with_pipe: bool = False) -> ET.Element:
    """The URDF of ``robot`` as an XML element tree (see the module docstring).

    ``with_pipe`` fixes the pipe to the gripper (a viewer's arm holding its pipe); the
    export leaves it out, the pipe being an object attached at the grasp.
    """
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
    col_len = 2.0 * column.halfLength
    el = body_link("column")
    _shape(el, "cylinder", {"radius": _f(column.radius), "length": _f(col_len)})
    _inertial(el, nominal_inertia("cylinder", (column.radius, col_len)))
    for name, radius, length in (("outer_boom", g.outer_boom_radius, g.outer_boom_length),
                                 ("inner_boom", g.inner_boom_radius, g.inner_boom_length)):
        el = body_link(name)
        _shape(el, "cylinder", {"radius": _f(radius), "length": _f(length)})
        for z in (-0.5 * length, 0.5 * length):
            _shape(el, "sphere", {"radius": _f(radius)}, xyz=(0.0, 0.0, z))
        _inertial(el, nominal_inertia("capsule", (radius, length)))
    el = body_link("wrist")
    _shape(el, "sphere", {"radius": _f(g.wrist_radius)})
    _inertial(el, nominal_inertia("sphere", (g.wrist_radius,)))

    grip = _link(root, "gripper")
    _fixed(root, "flange", "link6", "gripper")
    box_centre = (0.0, 0.0, 0.5 * g.gripper_size[2])
    _shape(grip, "box", {"size": _vec(g.gripper_size)}, xyz=box_centre)
    _inertial(grip, nominal_inertia("box", g.gripper_size), xyz=box_centre)
    if with_pipe:
        if robot.pipe is None:
            raise ValueError("with_pipe=True but the robot was built without a pipe")
        _pipe_link(root, robot)
        _fixed(root, "pipe_mount", "gripper", "pipe", pipe_grasp_placement(robot))
    _link(root, "tcp")
    _fixed(root, "tcp_mount", "gripper", "tcp", xyz=(0.0, 0.0, robot.tcp_offset))
    return root


def build_pipe_urdf(robot: Robot) -> ET.Element:
    """``pipe.urdf``: the pipe alone, one link ``pipe`` (z = pipe axis, origin = centre)."""
    if robot.pipe is None:
        raise ValueError("the robot was built without a pipe")
    root = ET.Element("robot", name="pipe")
    _pipe_link(root, robot)
    return root


def _write(root: ET.Element, path: str | Path, comment: str) -> Path:
    """Write an XML tree atomically with a leading comment."""
    tree = ET.ElementTree(root)
    ET.indent(tree, space="  ")
    body = ET.tostring(tree.getroot(), encoding="unicode")
    return write_atomic(path, f'<?xml version="1.0"?>\n<!-- {comment} -->\n{body}\n')


def export_urdf(robot: Robot, path: str | Path, *, with_pipe: bool = False) -> Path:
    """Write the arm's URDF (kinematics, limits, collision geometry, inertials, tcp).

    ``pin.buildModelFromUrdf(path)`` gives the same kinematics as ``robot.model`` (joints
    ``j1``..``j6`` in order, frame ``tcp``; the universe is the world) and
    ``pin.buildGeomFromUrdf(model, path, pin.COLLISION)`` the collision bodies (capsules as
    cylinder + two spheres, see the module docstring).  No pipe unless ``with_pipe``.

    Returns
    -------
    pathlib.Path
        The file written.
    """
    return _write(build_urdf(robot, with_pipe=with_pipe), path,
                  f"{robot.spec.name}: generated by asdtrrt_ompl.model.urdf; SI units (m, rad, "
                  f"kg); inertials nominal ({NOMINAL_DENSITY:g} kg/m^3, no measured masses)")


def export_pipe_urdf(robot: Robot, path: str | Path) -> Path:
    """Write ``pipe.urdf`` (:func:`build_pipe_urdf`)."""
    return _write(build_pipe_urdf(robot), path,
                  f"the carried pipe: {robot.pipe.length:g} m x OD {robot.pipe.outer_diameter:g}"
                  f" m, {robot.pipe.mass:g} kg; z = pipe axis; generated by "
                  "asdtrrt_ompl.model.urdf")


__all__ = ["BODY_RGBA", "NOMINAL_DENSITY", "build_pipe_urdf",
           "build_urdf", "export_pipe_urdf", "export_urdf", "nominal_inertia",
           "pipe_grasp_placement", "pipe_inertia"]
