"""The plan as a ROS 2 bag: ``rosbag/`` (``metadata.yaml`` and ``rosbag.mcap``), as
``ros2 bag record -s mcap`` writes one, written with rosbags alone (no ROS installation).

Topics (:data:`TOPICS`), every message in the frame ``world`` (the roadway frame, the
exported URDF's root link) and SI units:

* ``/joint_states`` (``sensor_msgs/msg/JointState``): one message per row of
  ``trajectory.csv`` (the 100 ms control cycle), the URDF's joint names, positions and
  velocities of that row (``effort`` empty);
* ``/planned_trajectory`` (``trajectory_msgs/msg/JointTrajectory``): ``joint_trajectory.json``
  as one message at t = 0 (its own header stamp 0 means "start on receipt" to a
  controller; not on a controller's topic, so that playing the bag moves no robot);
* ``/attached_collision_object`` (``moveit_msgs/msg/AttachedCollisionObject``, the topic
  ``move_group`` listens on): the pipe attached to the gripper at the grasp, detached at
  the release;
* ``/scene_markers`` (``visualization_msgs/msg/MarkerArray``, offered transient-local: a
  late RViz gets them all): the scene (every primitive, namespace = its name, and the point
  cloud) at t = 0; at the grasp the pipe's marker in the gripper link (frame-locked: it is
  carried), at the release the pipe where it was placed; at the least-clearance moment the
  two closest points and a label;
* ``/robot_description`` (``std_msgs/msg/String``, transient-local, t = 0): the arm's URDF,
  for RViz's RobotModel (description source: topic);
* ``/tf_static`` (transient-local, t = 0) and ``/tf`` (per control-cycle row)
  (``tf2_msgs/msg/TFMessage``): the link transforms of that URDF
  (:mod:`asdtrrt_ompl.outputs.ros_tf`), what ``robot_state_publisher`` would publish from
  ``/joint_states``: RViz needs nothing but the bag.

Time base: a message's header stamp and its bag time are :data:`EPOCH_NS` (2000-01-01
00:00:00 UTC) plus its task time, the ``t`` of ``trajectory.csv`` (a fixed epoch, not the
wall clock: the same plan gives the same bag; not 0, which ROS reads as "no time").  The
epoch is also in ``metadata.yaml``'s ``custom_data``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from asdtrrt_ompl.files import write_error
from asdtrrt_ompl.outputs import ros_messages as rm
from asdtrrt_ompl.outputs.ros_types import ATTACHED_COLLISION_OBJECT, plan_typestore

#: Directory of the bag inside a plan's output directory.
BAG_DIR = "rosbag"

#: Bag time [ns] of task time 0: 2000-01-01T00:00:00Z.
EPOCH_NS = 946_684_800 * 1_000_000_000

#: rosbag2 metadata version written (Iron's; Jazzy reads it).
BAG_VERSION = 8

JOINT_STATES = "/joint_states"
PLANNED_TRAJECTORY = "/planned_trajectory"
ATTACHED_OBJECT = "/attached_collision_object"
SCENE_MARKERS = "/scene_markers"
ROBOT_DESCRIPTION = "/robot_description"
TF = "/tf"
TF_STATIC = "/tf_static"

#: Topic -> message type.
TOPICS: dict[str, str] = {
    JOINT_STATES: "sensor_msgs/msg/JointState",
    PLANNED_TRAJECTORY: "trajectory_msgs/msg/JointTrajectory",
    ATTACHED_OBJECT: ATTACHED_COLLISION_OBJECT,
    SCENE_MARKERS: "visualization_msgs/msg/MarkerArray",
    ROBOT_DESCRIPTION: "std_msgs/msg/String",
    TF: "tf2_msgs/msg/TFMessage",
    TF_STATIC: "tf2_msgs/msg/TFMessage",
}

#: Topics offered transient-local (latched): a late subscriber gets all their messages.
LATCHED = (SCENE_MARKERS, ROBOT_DESCRIPTION, TF_STATIC)


def task_ns(t: float) -> int:
    """Bag time [ns] of task time ``t`` [s] (rounded to the nanosecond, as
    ``joint_trajectory.json``'s ``time_from_start``)."""
    return EPOCH_NS + int(round(float(t) * 1e9))


def _latched(depth: int):
    """QoS offered by a publisher that keeps its last ``depth`` messages for late joiners."""
    from rosbags.interfaces import (
        Qos,
        QosDurability,
        QosHistory,
        QosLiveliness,
        QosReliability,
        QosTime,
    )

    zero = QosTime(0, 0)        # 0: the middleware's default (no deadline, no lifespan)
    return Qos(QosHistory.KEEP_LAST, int(depth), QosReliability.RELIABLE,
               QosDurability.TRANSIENT_LOCAL, zero, zero, QosLiveliness.AUTOMATIC, zero, False)


def _pipe_world_pose(robot, q) -> np.ndarray:
    """4x4 world placement of the held pipe's cylinder at ``q``."""
    import pinocchio as pin

    cm = robot.collision_model
    data, gdata = robot.model.createData(), cm.createData()
    pin.forwardKinematics(robot.model, data, np.asarray(q, dtype=float))
    pin.updateGeometryPlacements(robot.model, data, cm, gdata)
    return gdata.oMg[cm.getGeometryId("pipe")].homogeneous


def plan_bag_messages(robot, scene, urdf_text: str, times, q, qd, trajectory_msg: dict, *,
                      grasp_time_s: float, release_time_s: float, q_release,
                      clearance: dict | None = None, q_clearance=None) -> list:
    """``(topic, bag time [ns], message)`` of the whole bag, in time order.

    ``times, q, qd`` are the control-cycle rows (``trajectory.csv``), ``trajectory_msg``
    the dict of ``joint_trajectory.json``; ``q_release`` is the configuration at the
    release; ``clearance`` (:func:`~asdtrrt_ompl.outputs.least_clearance.clearance_from_summary`)
    and ``q_clearance``, the configuration at its time, add the least-clearance markers.
    """
    from asdtrrt_ompl.model.scene import GRASP_PIPE
    from asdtrrt_ompl.model.scene_io import attach_entry
    from asdtrrt_ompl.outputs.least_clearance import closest_points
    from asdtrrt_ompl.outputs.ros_tf import moving_tf, static_tf, urdf_joints

    types = plan_typestore().types
    attach = attach_entry(robot)
    t0 = task_ns(0.0)
    joints = urdf_joints(urdf_text)
    out = [(ROBOT_DESCRIPTION, t0, types["std_msgs/msg/String"](data=urdf_text)),
           (TF_STATIC, t0, static_tf(t0, joints)),
           (PLANNED_TRAJECTORY, t0, rm.joint_trajectory(trajectory_msg)),
           (SCENE_MARKERS, t0, rm.marker_array(rm.scene_markers(t0, scene)))]
    for t, p, v in zip(times, q, qd, strict=True):
        ns = task_ns(t)
        out.append((JOINT_STATES, ns, rm.joint_state(ns, robot.joint_names, p, v)))
        out.append((TF, ns, moving_tf(ns, joints, robot.joint_names, p)))
    pipe = scene.object(GRASP_PIPE)
    at_grasp, at_release = task_ns(grasp_time_s), task_ns(release_time_s)
    out.append((ATTACHED_OBJECT, at_grasp,
                rm.attached_collision_object(at_grasp, attach, attached=True)))
    out.append((SCENE_MARKERS, at_grasp, rm.marker_array(rm.object_markers(
        at_grasp, pipe, frame_id=attach["link"], T=rm.pose_in_link(attach),
        frame_locked=True))))
    out.append((ATTACHED_OBJECT, at_release,
                rm.attached_collision_object(at_release, attach, attached=False)))
    out.append((SCENE_MARKERS, at_release, rm.marker_array(rm.object_markers(
        at_release, pipe, T=_pipe_world_pose(robot, q_release)))))
    if clearance is not None and q_clearance is not None:
        pts = closest_points(robot, scene, q_clearance, clearance["body"],
                             clearance["obstacle"])
        if pts is not None:
            at = task_ns(clearance["time_s"])
            label = (f"least clearance {clearance['value_m'] * 1000:.1f} mm: "
                     f"{clearance['body']} - {clearance['obstacle']} at "
                     f"{clearance['time_s']:.2f} s")
            out.append((SCENE_MARKERS, at, rm.marker_array(
                rm.least_clearance_markers(at, *pts, label))))
    # Stable: at equal times the order above (the attach before the marker that shows it).
    out.sort(key=lambda item: item[1])
    return out


def robot_urdf_text(robot) -> str:
    """The arm's URDF as ``export`` writes ``robot.urdf`` (a URDF arm: its own file)."""
    import xml.etree.ElementTree as ET

    from asdtrrt_ompl.model.urdf import build_urdf

    if robot.spec.urdf is not None:
        return Path(robot.spec.urdf.urdf).read_text(encoding="utf-8")
    tree = ET.ElementTree(build_urdf(robot))
    ET.indent(tree, space="  ")
    return '<?xml version="1.0"?>\n' + ET.tostring(tree.getroot(), encoding="unicode") + "\n"


def write_bag(path: Path, messages: list) -> Path:
    """Write ``messages`` (:func:`plan_bag_messages`) as a new MCAP rosbag2 directory
    ``path`` (it must not exist).  A latched topic offers as deep a history as it has
    messages.  A write error is one :class:`~asdtrrt_ompl.files.OutputWriteError` naming
    the bag."""
    from rosbags.rosbag2 import StoragePlugin, Writer

    path = Path(path)
    store = plan_typestore()
    counts = {topic: sum(1 for m in messages if m[0] == topic) for topic in TOPICS}
    try:
        with Writer(path, version=BAG_VERSION, storage_plugin=StoragePlugin.MCAP) as writer:
            writer.set_custom_data("task_time_epoch_ns", str(EPOCH_NS))
            writer.set_custom_data("written_by", "asdtrrt plan")
            conns = {topic: writer.add_connection(
                topic, msgtype, typestore=store,
                offered_qos_profiles=[_latched(counts[topic])] if topic in LATCHED else [])
                for topic, msgtype in TOPICS.items() if counts[topic]}
            for topic, ns, msg in messages:
                writer.write(conns[topic], ns, store.serialize_cdr(msg, TOPICS[topic]))
    except OSError as exc:
        raise write_error(path, exc) from None
    return path


__all__ = ["ATTACHED_OBJECT", "BAG_DIR", "BAG_VERSION", "EPOCH_NS", "JOINT_STATES", "LATCHED",
           "PLANNED_TRAJECTORY", "ROBOT_DESCRIPTION", "SCENE_MARKERS", "TF", "TF_STATIC", "TOPICS",
           "plan_bag_messages", "robot_urdf_text", "task_ns", "write_bag"]
