"""ROS 2 messages of a plan, built as rosbags message objects (SI units, frame ``world``).

The builders here turn the plan's arrays into the messages of the bag
(:mod:`asdtrrt_ompl.outputs.ros_bag`): joint states, the ``JointTrajectory`` of
``joint_trajectory.json``, MoveIt's attach / detach message, and RViz markers for the
scene's primitives, the point cloud, the carried pipe and the least-clearance moment.
Times are nanoseconds on the bag's clock (:data:`~asdtrrt_ompl.outputs.ros_bag.EPOCH_NS`
plus task time).
"""

from __future__ import annotations

import numpy as np

from asdtrrt_ompl.model.scene_classes import CLASS_RGBA, class_rgba
from asdtrrt_ompl.outputs.ros_types import ATTACHED_COLLISION_OBJECT, plan_typestore

#: The frame everything is posed in: the roadway frame, the exported URDF's root link.
WORLD = "world"

#: Colour of the least-clearance marker: a magenta no obstacle class uses.
LEAST_CLEARANCE_RGBA = (1.0, 0.0, 0.85, 1.0)


def _t(name: str):
    return plan_typestore().types[name]


def stamp(ns: int):
    """``builtin_interfaces/msg/Time`` of ``ns`` nanoseconds (non-negative)."""
    return _t("builtin_interfaces/msg/Time")(sec=int(ns) // 1_000_000_000,
                                              nanosec=int(ns) % 1_000_000_000)


def header(ns: int, frame_id: str = WORLD):
    return _t("std_msgs/msg/Header")(stamp=stamp(ns), frame_id=frame_id)


def point(xyz):
    x, y, z = (float(v) for v in xyz)
    return _t("geometry_msgs/msg/Point")(x=x, y=y, z=z)


def pose(T: np.ndarray):
    """``geometry_msgs/msg/Pose`` of a 4x4 placement (quaternion normalised, w >= 0)."""
    import pinocchio as pin

    T = np.asarray(T, dtype=float)
    q = pin.Quaternion(T[:3, :3])
    q.normalize()
    xyzw = np.array([q.x, q.y, q.z, q.w])
    if xyzw[3] < 0:
        xyzw = -xyzw
    x, y, z, w = (float(v) + 0.0 for v in xyzw)
    return _t("geometry_msgs/msg/Pose")(
        position=point(T[:3, 3]), orientation=_t("geometry_msgs/msg/Quaternion")(x=x, y=y,
                                                                                 z=z, w=w))


def color(rgba):
    r, g, b, a = (float(v) for v in rgba)
    return _t("std_msgs/msg/ColorRGBA")(r=r, g=g, b=b, a=a)


def joint_state(ns: int, names, position, velocity):
    """``sensor_msgs/msg/JointState`` (``effort`` empty: the plan has no forces)."""
    return _t("sensor_msgs/msg/JointState")(
        header=header(ns, ""), name=list(names),
        position=np.array(position, dtype=np.float64),
        velocity=np.array(velocity, dtype=np.float64), effort=np.zeros(0, np.float64))


def joint_trajectory(msg: dict):
    """``trajectory_msgs/msg/JointTrajectory`` from the dict that ``joint_trajectory.json``
    holds (:func:`~asdtrrt_ompl.outputs.plan_outputs.joint_trajectory_msg`), value for value."""
    duration = _t("builtin_interfaces/msg/Duration")
    point_type = _t("trajectory_msgs/msg/JointTrajectoryPoint")
    s = msg["header"]["stamp"]
    points = [point_type(positions=np.array(p["positions"], dtype=np.float64),
                         velocities=np.array(p["velocities"], dtype=np.float64),
                         accelerations=np.array(p["accelerations"], dtype=np.float64),
                         effort=np.array(p["effort"], dtype=np.float64),
                         time_from_start=duration(sec=p["time_from_start"]["sec"],
                                                  nanosec=p["time_from_start"]["nanosec"]))
              for p in msg["points"]]
    return _t("trajectory_msgs/msg/JointTrajectory")(
        header=header(s["sec"] * 1_000_000_000 + s["nanosec"], msg["header"]["frame_id"]),
        joint_names=list(msg["joint_names"]), points=points)


def pose_in_link(attach: dict) -> np.ndarray:
    """4x4 placement of the attached object in its link, from the ``attach`` entry."""
    import pinocchio as pin

    T = np.eye(4)
    T[:3, :3] = pin.rpy.rpyToMatrix(*attach["pose_in_link"]["rpy"])
    T[:3, 3] = attach["pose_in_link"]["xyz"]
    return T


def attached_collision_object(ns: int, attach: dict, *, attached: bool):
    """MoveIt's ``AttachedCollisionObject`` for the ``attach`` entry of ``scene.json``
    (:func:`~asdtrrt_ompl.model.scene_io.attach_entry`).

    Attaching (``ADD``) carries the pipe's cylinder posed in the link (``header.frame_id``
    is the link), the touch links and the pipe's mass; detaching (``REMOVE``) names the
    object and the link only, as MoveIt's detach does (``move_group`` then puts the object
    back into the world where it was released).
    """
    types = plan_typestore().types
    obj_type = types["moveit_msgs/msg/CollisionObject"]
    solid = types["shape_msgs/msg/SolidPrimitive"]
    primitives, poses = [], []
    if attached:
        radius, length = attach["shape"]["size"]
        # SolidPrimitive's cylinder is [height, radius] about its z axis, as the pipe's is.
        primitives.append(solid(type=solid.CYLINDER,
                                dimensions=np.array([length, radius], dtype=np.float64),
                                polygon=types["geometry_msgs/msg/Polygon"](points=[])))
        poses.append(pose(pose_in_link(attach)))
    obj = obj_type(
        header=header(ns, attach["link"]), pose=pose(np.eye(4)), id=attach["object"],
        type=types["object_recognition_msgs/msg/ObjectType"](key="", db=""),
        primitives=primitives, primitive_poses=poses, meshes=[], mesh_poses=[], planes=[],
        plane_poses=[], subframe_names=[], subframe_poses=[],
        operation=obj_type.ADD if attached else obj_type.REMOVE)
    return types[ATTACHED_COLLISION_OBJECT](
        link_name=attach["link"], object=obj,
        touch_links=list(attach["touch_links"]) if attached else [],
        detach_posture=_t("trajectory_msgs/msg/JointTrajectory")(
            header=header(0, ""), joint_names=[], points=[]),
        weight=float(attach["mass_kg"]) if attached else 0.0)


def marker(ns: int, namespace: str, ident: int, kind: str, T: np.ndarray, scale, rgba, *,
           frame_id: str = WORLD, points=(), text: str = "", frame_locked: bool = False):
    """One ``visualization_msgs/msg/Marker`` (action ADD, which also replaces an earlier
    marker of the same namespace and id; lifetime 0: it stays)."""
    m = _t("visualization_msgs/msg/Marker")
    sx, sy, sz = (float(v) for v in scale)
    return m(header=header(ns, frame_id), ns=namespace, id=int(ident), type=getattr(m, kind),
             action=m.ADD, pose=pose(T),
             scale=_t("geometry_msgs/msg/Vector3")(x=sx, y=sy, z=sz), color=color(rgba),
             lifetime=_t("builtin_interfaces/msg/Duration")(sec=0, nanosec=0),
             frame_locked=frame_locked, points=[point(p) for p in points], colors=[],
             texture_resource="",
             texture=_t("sensor_msgs/msg/CompressedImage")(
                 header=header(0, ""), format="", data=np.zeros(0, np.uint8)),
             uv_coordinates=[], text=text, mesh_resource="",
             mesh_file=_t("visualization_msgs/msg/MeshFile")(filename="",
                                                             data=np.zeros(0, np.uint8)),
             mesh_use_embedded_materials=False)


def marker_array(markers):
    return _t("visualization_msgs/msg/MarkerArray")(markers=list(markers))


def object_markers(ns: int, obj, *, frame_id: str = WORLD, T: np.ndarray | None = None,
                   frame_locked: bool = False) -> list:
    """The markers of one scene primitive, namespace = its name, in its class's colour:
    a box, sphere or cylinder as one marker (id 0); a capsule, which RViz lacks, as its
    cylinder (id 0) and a sphere at each end (ids 1, 2).  ``T`` poses it in ``frame_id``
    (default: its world pose)."""
    T = obj.placement.homogeneous if T is None else np.asarray(T, dtype=float)
    rgba = class_rgba(obj.name)
    kw = {"frame_id": frame_id, "frame_locked": frame_locked}
    if obj.shape == "box":
        return [marker(ns, obj.name, 0, "CUBE", T, obj.size, rgba, **kw)]
    if obj.shape == "sphere":
        d = 2.0 * obj.size[0]
        return [marker(ns, obj.name, 0, "SPHERE", T, (d, d, d), rgba, **kw)]
    r, length = obj.size
    out = [marker(ns, obj.name, 0, "CYLINDER", T, (2 * r, 2 * r, length), rgba, **kw)]
    if obj.shape == "capsule":
        for ident, z in ((1, -0.5 * length), (2, 0.5 * length)):
            end = T.copy()
            end[:3, 3] = T[:3, 3] + z * T[:3, 2]
            out.append(marker(ns, obj.name, ident, "SPHERE", end, (2 * r,) * 3, rgba, **kw))
    return out


def scene_markers(ns: int, scene) -> list:
    """Every primitive of the scene (:func:`object_markers`) and the point cloud (namespace
    ``point_cloud``: one ``POINTS`` marker, squares of the OcTree's leaf size)."""
    out = [m for obj in scene.objects for m in object_markers(ns, obj)]
    if len(scene.points):
        size = scene.resolution
        out.append(marker(ns, "point_cloud", 0, "POINTS", np.eye(4), (size, size, 0.0),
                          CLASS_RGBA["rock scan"], points=scene.points))
    return out


def least_clearance_markers(ns: int, a, b, label: str) -> list:
    """Namespace ``least_clearance``: the segment between the two closest points (id 0), a
    ball at each (id 1) and a label above the segment (id 2)."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    eye = np.eye(4)
    above = np.eye(4)
    above[:3, 3] = 0.5 * (a + b) + np.array([0.0, 0.0, 0.15])
    rgba = LEAST_CLEARANCE_RGBA
    return [marker(ns, "least_clearance", 0, "LINE_LIST", eye, (0.01, 0.0, 0.0), rgba,
                   points=(a, b)),
            marker(ns, "least_clearance", 1, "SPHERE_LIST", eye, (0.04, 0.04, 0.04), rgba,
                   points=(a, b)),
            marker(ns, "least_clearance", 2, "TEXT_VIEW_FACING", above, (0.0, 0.0, 0.1),
                   rgba, text=label)]


__all__ = ["LEAST_CLEARANCE_RGBA", "WORLD", "attached_collision_object", "color", "header",
           "joint_state", "joint_trajectory", "least_clearance_markers", "marker",
           "marker_array", "object_markers", "point", "pose", "pose_in_link", "scene_markers",
           "stamp"]
