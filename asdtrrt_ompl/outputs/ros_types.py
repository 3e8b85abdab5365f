"""The ROS 2 message types of the plan's bag: ROS 2 Jazzy's, and MoveIt's attach message.

rosbags ships the message definitions of the ROS 2 core packages (``sensor_msgs``,
``trajectory_msgs``, ``visualization_msgs``, ``std_msgs``...) but not ``moveit_msgs``.  The
grasp and the release are written as ``moveit_msgs/msg/AttachedCollisionObject``, the
message ``move_group`` reads on its ``attached_collision_object`` topic, so its three
definitions (with ``moveit_msgs/msg/CollisionObject`` and
``object_recognition_msgs/msg/ObjectType``) are registered here, field for field as in
moveit_msgs 2.x (comments left out: they are not part of a type).  Their RIHS01 type hashes
are those that rosidl generates for the real packages (:data:`MOVEIT_TYPE_HASHES`; a test
checks them), so a ROS 2 graph takes the bag's messages as its own.  Everything is SI.
"""

from __future__ import annotations

from functools import cache

#: The ROS 2 release whose message definitions the bag uses (the core types used here hash
#: the same in Humble and Jazzy).
ROS_DISTRO = "jazzy"

OBJECT_TYPE = "object_recognition_msgs/msg/ObjectType"
COLLISION_OBJECT = "moveit_msgs/msg/CollisionObject"
ATTACHED_COLLISION_OBJECT = "moveit_msgs/msg/AttachedCollisionObject"

#: The three definitions the rosbags typestore lacks, in dependency order.
MOVEIT_MSG_DEFS: dict[str, str] = {
    OBJECT_TYPE: "string key\nstring db\n",
    COLLISION_OBJECT: (
        "std_msgs/Header header\n"
        "geometry_msgs/Pose pose\n"
        "string id\n"
        "object_recognition_msgs/ObjectType type\n"
        "shape_msgs/SolidPrimitive[] primitives\n"
        "geometry_msgs/Pose[] primitive_poses\n"
        "shape_msgs/Mesh[] meshes\n"
        "geometry_msgs/Pose[] mesh_poses\n"
        "shape_msgs/Plane[] planes\n"
        "geometry_msgs/Pose[] plane_poses\n"
        "string[] subframe_names\n"
        "geometry_msgs/Pose[] subframe_poses\n"
        "byte ADD=0\nbyte REMOVE=1\nbyte APPEND=2\nbyte MOVE=3\n"
        "byte operation\n"),
    ATTACHED_COLLISION_OBJECT: (
        "string link_name\n"
        "moveit_msgs/CollisionObject object\n"
        "string[] touch_links\n"
        "trajectory_msgs/JointTrajectory detach_posture\n"
        "float64 weight\n"),
}

#: RIHS01 type hashes rosidl generates for these types of the real packages (moveit_msgs
#: 2.x, object_recognition_msgs), as written in their generated ``*__description.c``.
MOVEIT_TYPE_HASHES: dict[str, str] = {
    OBJECT_TYPE: "RIHS01_5eb3ee3976403366d7c50d7dbee8bec96b3bced1e752674a7194a35841632134",
    COLLISION_OBJECT:
        "RIHS01_74b0acd6d56be032bf4f764b2c2633f50588b5fb2bd71e97206c59052747cf7e",
    ATTACHED_COLLISION_OBJECT:
        "RIHS01_7fdfe7951a33a857f20fc42c9ed410a38d06dd0c209ac774ecea746dc487dc41",
}


@cache
def plan_typestore():
    """rosbags' ROS 2 Jazzy typestore with :data:`MOVEIT_MSG_DEFS` registered (one per
    process: building it parses every definition)."""
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore

    store = get_typestore(Stores.ROS2_JAZZY)
    types = {}
    for name, text in MOVEIT_MSG_DEFS.items():
        types.update(get_types_from_msg(text, name))
    store.register(types)
    return store


__all__ = ["ATTACHED_COLLISION_OBJECT", "COLLISION_OBJECT", "MOVEIT_MSG_DEFS",
           "MOVEIT_TYPE_HASHES", "OBJECT_TYPE", "ROS_DISTRO", "plan_typestore"]
