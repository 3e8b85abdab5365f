"""The plan's ROS 2 bag (asdtrrt_ompl.outputs.ros_bag), read back with rosbags' own reader
against trajectory.csv, joint_trajectory.json and summary.json of the same plan."""

from __future__ import annotations

import json
import re

import numpy as np
import pytest
import yaml

from asdtrrt_ompl.model.scene_io import attach_entry
from asdtrrt_ompl.outputs.ros_bag import (
    ATTACHED_OBJECT,
    BAG_DIR,
    EPOCH_NS,
    JOINT_STATES,
    PLANNED_TRAJECTORY,
    ROBOT_DESCRIPTION,
    SCENE_MARKERS,
    TF,
    TF_STATIC,
    TOPICS,
)
from asdtrrt_ompl.outputs.ros_types import MOVEIT_TYPE_HASHES, plan_typestore
from asdtrrt_ompl.outputs.trajectory_csv import read_trajectory_csv


@pytest.fixture(scope="module")
def bag(roadway_plan_dir):
    """``{topic: [(bag time ns, message), ...]}`` of the session plan's bag, read with
    rosbags' AnyReader from the definitions stored in the bag itself (no typestore given:
    the moveit_msgs types must come from the file)."""
    from rosbags.highlevel import AnyReader

    out, _ = roadway_plan_dir
    topics: dict[str, list] = {}
    with AnyReader([out / BAG_DIR]) as reader:
        types = {c.topic: c.msgtype for c in reader.connections}
        for conn, ns, raw in reader.messages():
            topics.setdefault(conn.topic, []).append((ns, reader.deserialize(raw,
                                                                              conn.msgtype)))
    assert types == TOPICS
    return topics


@pytest.fixture(scope="module")
def plan_files(roadway_plan_dir):
    out, _ = roadway_plan_dir
    return (read_trajectory_csv(out / "trajectory.csv"),
            json.loads((out / "joint_trajectory.json").read_text()),
            json.loads((out / "summary.json").read_text()))


def _stamp_ns(stamp) -> int:
    return stamp.sec * 1_000_000_000 + stamp.nanosec


def test_moveit_types_hash_as_the_real_moveit_msgs():
    store = plan_typestore()
    for name, digest in MOVEIT_TYPE_HASHES.items():
        assert store.hash_rihs01(name) == digest, name


def test_the_bag_is_an_mcap_rosbag2_with_its_epoch_and_listed_files(roadway_plan_dir):
    out, _ = roadway_plan_dir
    meta = yaml.safe_load((out / BAG_DIR / "metadata.yaml").read_text())
    info = meta["rosbag2_bagfile_information"]
    assert info["storage_identifier"] == "mcap"
    assert info["relative_file_paths"] == ["rosbag.mcap"]
    assert info["starting_time"]["nanoseconds_since_epoch"] == EPOCH_NS
    assert int(info["custom_data"]["task_time_epoch_ns"]) == EPOCH_NS
    listed = {t["topic_metadata"]["name"]: t["topic_metadata"] for t in
              info["topics_with_message_count"]}
    assert {k: v["type"] for k, v in listed.items()} == TOPICS
    assert listed[ATTACHED_OBJECT]["type_description_hash"] == \
        MOVEIT_TYPE_HASHES[TOPICS[ATTACHED_OBJECT]]
    # The scene, the description and the static transforms are offered transient-local
    # (durability 1): latched.
    for topic in (SCENE_MARKERS, ROBOT_DESCRIPTION, TF_STATIC):
        assert yaml.safe_load(listed[topic]["offered_qos_profiles"])[0]["durability"] == 1
    manifest = json.loads((out / ".asdtrrt-manifest.json").read_text())
    assert {"rosbag/metadata.yaml", "rosbag/rosbag.mcap"} <= set(manifest["files"])


def test_the_mcap_file_reads_with_the_mcap_library_as_a_ros2_file(roadway_plan_dir):
    """A second reader (mcap, not the writer's): profile ros2, CDR messages, ros2msg
    schemas named by the types, the counts of metadata.yaml."""
    reader_module = pytest.importorskip("mcap.reader")
    out, _ = roadway_plan_dir
    meta = yaml.safe_load((out / BAG_DIR / "metadata.yaml").read_text())
    counts = {t["topic_metadata"]["name"]: t["message_count"] for t in
              meta["rosbag2_bagfile_information"]["topics_with_message_count"]}
    with (out / BAG_DIR / "rosbag.mcap").open("rb") as f:
        reader = reader_module.make_reader(f)
        assert reader.get_header().profile == "ros2"
        summary = reader.get_summary()
    channels = summary.channels.values()
    assert {c.topic: summary.schemas[c.schema_id].name for c in channels} == TOPICS
    assert {c.message_encoding for c in channels} == {"cdr"}
    assert {s.encoding for s in summary.schemas.values()} == {"ros2msg"}
    assert {c.topic: summary.statistics.channel_message_counts[c.id] for c in channels} == \
        counts


def test_joint_states_are_the_rows_of_trajectory_csv(bag, plan_files):
    table, trajectory, _ = plan_files
    states = bag[JOINT_STATES]
    assert len(states) == len(table.times)
    points = trajectory["points"]
    for (ns, msg), t, q, qd, point in zip(states, table.times, table.q, table.qd, points,
                                          strict=True):
        from_start = point["time_from_start"]
        # Header stamp = bag time = the epoch plus the row's task time (to the nanosecond).
        assert _stamp_ns(msg.header.stamp) == ns == EPOCH_NS + from_start["sec"] * 10**9 + \
            from_start["nanosec"]
        assert (ns - EPOCH_NS) * 1e-9 == pytest.approx(t, abs=1e-9)
        assert msg.name == trajectory["joint_names"]
        # The plan's values; trajectory.csv prints them to 12 significant digits.
        assert msg.position.tolist() == point["positions"]
        assert msg.velocity.tolist() == point["velocities"]
        np.testing.assert_allclose(msg.position, q, rtol=1e-11, atol=1e-12)
        np.testing.assert_allclose(msg.velocity, qd, rtol=1e-11, atol=1e-12)
        assert len(msg.effort) == 0
    assert np.allclose(np.diff([ns for ns, _ in states])[:-1], 100_000_000, atol=1)


def test_the_joint_names_are_the_urdf_joints(bag, plan_files):
    ((ns, description),) = bag[ROBOT_DESCRIPTION]
    moving = re.findall(r'<joint name="([^"]+)" type="(?:revolute|prismatic|continuous)"',
                        description.data)
    assert ns == EPOCH_NS and moving == plan_files[1]["joint_names"]


def test_the_planned_trajectory_is_joint_trajectory_json(bag, plan_files):
    ((ns, msg),) = bag[PLANNED_TRAJECTORY]
    trajectory = plan_files[1]
    assert ns == EPOCH_NS
    as_dict = {"header": {"stamp": {"sec": msg.header.stamp.sec,
                                    "nanosec": msg.header.stamp.nanosec},
                          "frame_id": msg.header.frame_id},
               "joint_names": list(msg.joint_names),
               "points": [{"positions": p.positions.tolist(),
                           "velocities": p.velocities.tolist(),
                           "accelerations": p.accelerations.tolist(),
                           "effort": p.effort.tolist(),
                           "time_from_start": {"sec": p.time_from_start.sec,
                                               "nanosec": p.time_from_start.nanosec}}
                          for p in msg.points]}
    assert as_dict == trajectory


def test_the_pipe_attaches_at_the_grasp_and_detaches_at_the_release(bag, plan_files,
                                                                     roadway_robot):
    table, _, summary = plan_files
    (t_attach, attach), (t_detach, detach) = bag[ATTACHED_OBJECT]
    assert t_attach == EPOCH_NS + round(summary["grasp_time_s"] * 1e9)
    assert t_detach == EPOCH_NS + round(summary["duration_s"] * 1e9)
    # trajectory.csv's flag turns on at the first row at or after the attach.
    first_held = table.times[np.argmax(table.pipe_attached)]
    assert first_held >= summary["grasp_time_s"] - 1e-9
    assert first_held - 0.1 < summary["grasp_time_s"]
    entry = attach_entry(roadway_robot)
    ops = type(attach.object)
    assert (attach.object.operation, detach.object.operation) == (ops.ADD, ops.REMOVE)
    assert attach.link_name == detach.link_name == entry["link"] == "gripper"
    assert attach.object.id == detach.object.id == "grasp_pipe"
    assert attach.object.header.frame_id == "gripper"
    assert list(attach.touch_links) == entry["touch_links"]
    assert attach.weight == entry["mass_kg"]
    (cylinder,) = attach.object.primitives
    assert cylinder.type == type(cylinder).CYLINDER
    assert cylinder.dimensions.tolist() == [roadway_robot.pipe.length, roadway_robot.pipe.radius]
    (in_link,) = attach.object.primitive_poses
    assert [in_link.position.x, in_link.position.y, in_link.position.z] == \
        pytest.approx(entry["pose_in_link"]["xyz"], abs=1e-12)
    assert detach.object.primitives == []


def _by_time(bag) -> list[tuple[int, dict]]:
    return [(ns, {(m.ns, m.id): m for m in msg.markers}) for ns, msg in bag[SCENE_MARKERS]]


def test_the_scene_markers_hold_every_obstacle_and_the_cloud_at_the_start(bag,
                                                                          roadway_scene):
    (ns, first), *_ = _by_time(bag)
    assert ns == EPOCH_NS
    assert {n for n, _ in first} == {*roadway_scene.names(), "point_cloud"}
    for obj in roadway_scene.objects:
        parts = [first[(obj.name, i)] for i in range(3) if (obj.name, i) in first]
        assert len(parts) == (3 if obj.shape == "capsule" else 1), obj.name
        main = parts[0]
        assert main.header.frame_id == "world" and main.action == 0
        assert [main.pose.position.x, main.pose.position.y, main.pose.position.z] == \
            pytest.approx(list(obj.xyz), abs=1e-12)
        if obj.shape == "box":
            assert main.type == main.CUBE
            assert [main.scale.x, main.scale.y, main.scale.z] == pytest.approx(list(obj.size))
    cloud = first[("point_cloud", 0)]
    assert cloud.type == cloud.POINTS and len(cloud.points) == len(roadway_scene.points)
    assert cloud.scale.x == roadway_scene.resolution


def test_the_carried_pipe_and_the_least_clearance_are_markers_at_their_times(bag, plan_files):
    table, _, summary = plan_files
    arrays = _by_time(bag)
    at = {ns: markers for ns, markers in arrays[1:]}
    grasp = at[EPOCH_NS + round(summary["grasp_time_s"] * 1e9)][("grasp_pipe", 0)]
    assert grasp.header.frame_id == "gripper" and grasp.frame_locked
    placed = at[EPOCH_NS + round(summary["duration_s"] * 1e9)][("grasp_pipe", 0)]
    assert placed.header.frame_id == "world" and not placed.frame_locked
    # Released with its centre at the TCP of the last row (trajectory.csv's ee columns).
    p = placed.pose.position
    np.testing.assert_allclose([p.x, p.y, p.z], table.ee_xyz[-1], atol=1e-9)
    least = summary["min_clearance_at"]
    markers = at[EPOCH_NS + round(least["time_s"] * 1e9)]
    segment = markers[("least_clearance", 0)]
    a, b = (np.array([q.x, q.y, q.z]) for q in segment.points)
    assert np.linalg.norm(a - b) == pytest.approx(summary["min_clearance_m"], abs=1e-5)
    label = markers[("least_clearance", 2)].text
    assert least["body"] in label and least["obstacle"] in label
    assert f"{summary['min_clearance_m'] * 1000:.1f} mm" in label


def _matrix(transform) -> np.ndarray:
    import pinocchio as pin

    r, t = transform.rotation, transform.translation
    T = np.eye(4)
    T[:3, :3] = pin.Quaternion(r.w, r.x, r.y, r.z).toRotationMatrix()
    T[:3, 3] = [t.x, t.y, t.z]
    return T


def test_tf_puts_the_tcp_where_trajectory_csv_has_it(bag, plan_files):
    table = plan_files[0]
    ((ns, static),) = bag[TF_STATIC]
    assert ns == EPOCH_NS
    fixed = {t.child_frame_id: (t.header.frame_id, _matrix(t.transform))
             for t in static.transforms}
    assert fixed["base_link"][0] == "world" and "tcp" in fixed
    moving = bag[TF]
    assert [ns for ns, _ in moving] == [ns for ns, _ in bag[JOINT_STATES]]
    for (ns, msg), ee in zip(moving, table.ee_xyz, strict=True):
        assert {t.header.stamp.sec * 10**9 + t.header.stamp.nanosec for t in msg.transforms} \
            == {ns}
        links = {**fixed, **{t.child_frame_id: (t.header.frame_id, _matrix(t.transform))
                             for t in msg.transforms}}
        assert len(msg.transforms) == 6
        frame, T = "tcp", np.eye(4)
        while frame != "world":               # compose the chain up to the root
            frame, parent_T = links[frame]
            T = parent_T @ T
        np.testing.assert_allclose(T[:3, 3], ee, atol=1e-9)


def test_the_same_plan_writes_the_same_bag_byte_for_byte(tmp_path, roadway_plan,
                                                         roadway_world, roadway_plan_dir):
    """No wall clock in the bag: the session's plan, written again (twice) from the API's
    plan of the same seed, gives the plan command's bytes."""
    from asdtrrt_ompl.outputs.plan_outputs import (
        CONTROL_DT,
        joint_trajectory_msg,
        write_plan_bag,
    )

    out, _ = roadway_plan_dir
    summary = json.loads((out / "summary.json").read_text())
    times, q, qd, qdd = roadway_plan.task.plan.trajectory.sample_uniform(CONTROL_DT)
    msg = joint_trajectory_msg(times, q, qd, qdd, roadway_world.robot.joint_names)
    for again in ("a", "b"):
        bag = write_plan_bag(tmp_path / again, roadway_plan.task, roadway_world, summary,
                             times, q, qd, msg)
        for name in ("metadata.yaml", "rosbag.mcap"):
            assert (bag / name).read_bytes() == (out / BAG_DIR / name).read_bytes(), name


def test_a_full_disk_while_writing_the_bag_is_one_line_naming_it(tmp_path, monkeypatch):
    import errno

    from rosbags.rosbag2 import Writer

    from asdtrrt_ompl.files import OutputWriteError
    from asdtrrt_ompl.outputs import ros_messages as rm
    from asdtrrt_ompl.outputs.ros_bag import task_ns, write_bag

    def full(self, connection, timestamp, data):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(Writer, "write", full)
    messages = [(JOINT_STATES, task_ns(t), rm.joint_state(task_ns(t), ["j1"], [t], [0.0]))
                for t in (0.0, 0.1)]
    with pytest.raises(OutputWriteError) as info:
        write_bag(tmp_path / BAG_DIR, messages)
    assert str(info.value) == f"cannot write {tmp_path / BAG_DIR}: No space left on device"
    assert not (tmp_path / BAG_DIR / "metadata.yaml").exists()   # no bag that looks whole
