"""The ROS / MoveIt export: URDF (arm, pipe), SRDF, joint limits, attach entry, PCD.

Pinocchio reloads the same kinematics, limits and collision bodies; with the SRDF's
disabled pairs no pair of the arm collides at any key pose (Pinocchio + coal alone);
yourdfpy, a second URDF parser, agrees on the kinematics.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET

import coal
import numpy as np
import pinocchio as pin
import pytest

from asdtrrt_ompl.model.moveit import (
    build_srdf,
    disabled_collision_pairs,
    export_joint_limits,
    export_srdf,
    pipe_touch_links,
    urdf_root_link,
)
from asdtrrt_ompl.model.scene import GRASP_PIPE
from asdtrrt_ompl.model.scene_io import attach_entry, export_scene
from asdtrrt_ompl.model.urdf import (
    NOMINAL_DENSITY,
    export_pipe_urdf,
    export_urdf,
    pipe_grasp_placement,
)


def _load(path):
    model = pin.buildModelFromUrdf(str(path))
    geom = pin.buildGeomFromUrdf(model, str(path), pin.COLLISION)
    return path, model, geom


@pytest.fixture(scope="module")
def urdf(robot, tmp_path_factory):
    """robot.urdf as exported: the arm without the pipe."""
    return _load(export_urdf(robot, tmp_path_factory.mktemp("urdf") / "robot.urdf"))


@pytest.fixture(scope="module")
def urdf_with_pipe(robot, tmp_path_factory):
    return _load(export_urdf(robot, tmp_path_factory.mktemp("urdf") / "robot_pipe.urdf",
                             with_pipe=True))


@pytest.fixture(scope="module")
def key_states(roadway_world):
    return {k.name: k.q for k in roadway_world.key.values() if k.q is not None}


@pytest.fixture(scope="module")
def srdf(robot, key_states, tmp_path_factory):
    return export_srdf(robot, tmp_path_factory.mktemp("srdf") / "robot.srdf", key_states)


def test_root_is_world_and_mount_is_fixed(urdf):
    path, _, _ = urdf
    root = ET.parse(path).getroot()
    children = {j.find("child").get("link") for j in root.iter("joint")}
    roots = [lk.get("name") for lk in root.iter("link") if lk.get("name") not in children]
    assert roots == ["world"]
    mount = next(j for j in root.iter("joint") if j.get("name") == "mount")
    assert mount.get("type") == "fixed" and mount.find("parent").get("link") == "world"
    movable = [(j.get("name"), j.get("type")) for j in root.iter("joint")
               if j.get("type") != "fixed"]
    assert movable == [("j1", "revolute"), ("j2", "revolute"), ("j3", "prismatic"),
                       ("j4", "revolute"), ("j5", "revolute"), ("j6", "revolute")]


def test_reloaded_model_has_same_joints_and_limits(robot, urdf):
    _, model, _ = urdf
    assert list(model.names) == list(robot.model.names)
    for i in range(1, 7):
        assert model.joints[i].shortname() == robot.model.joints[i].shortname()
    np.testing.assert_array_equal(model.lowerPositionLimit, robot.lower)
    np.testing.assert_array_equal(model.upperPositionLimit, robot.upper)
    np.testing.assert_array_equal(model.velocityLimit, robot.model.velocityLimit)


def test_fk_agrees_with_reloaded_urdf(robot, urdf):
    _, model, _ = urdf
    data = model.createData()
    tcp = model.getFrameId("tcp")
    rng = np.random.default_rng(20)
    worst = 0.0
    for q in robot.random_configuration(rng, 500):
        pin.forwardKinematics(model, data, q)
        T = pin.updateFramePlacement(model, data, tcp).homogeneous
        worst = max(worst, np.max(np.abs(T - robot.fk(q))))
        for i, F in enumerate(robot.joint_frames(q), start=1):
            assert np.max(np.abs(data.oMi[i].homogeneous - F)) <= 1e-9
    assert worst <= 1e-9


def _world_geoms(model, geom, q):
    data, gdata = model.createData(), pin.GeometryData(geom)
    pin.updateGeometryPlacements(model, data, geom, gdata, q)
    return {o.name: (o.geometry, gdata.oMg[i]) for i, o in enumerate(geom.geometryObjects)}


def test_robot_urdf_has_no_pipe_and_the_variant_holds_it_where_the_robot_does(urdf,
                                                                             urdf_with_pipe):
    _, _, geom = urdf
    assert {o.name for o in geom.geometryObjects} == {
        "column_0", "outer_boom_0", "outer_boom_1", "outer_boom_2", "inner_boom_0",
        "inner_boom_1", "inner_boom_2", "wrist_0", "gripper_0"}
    _, _, geom_p = urdf_with_pipe
    assert {o.name for o in geom_p.geometryObjects} - {o.name for o in geom.geometryObjects} \
        == {"pipe_0"}


def test_collision_geometry_matches_the_robot(robot, urdf_with_pipe):
    _, model, geom = urdf_with_pipe
    rng = np.random.default_rng(21)
    for q in robot.random_configuration(rng, 20):
        mine = _world_geoms(robot.model, robot.collision_model, q)
        theirs = _world_geoms(model, geom, q)
        for name in ("column", "wrist", "gripper", "pipe"):
            s0, M0 = mine[name]
            s1, M1 = theirs[f"{name}_0"]
            assert type(s0) is type(s1)
            assert np.max(np.abs(M0.homogeneous - M1.homogeneous)) <= 1e-9
        s, M = theirs["pipe_0"]
        T = robot.fk(q)
        np.testing.assert_allclose(M.rotation[:, 2], T[:3, 0], atol=1e-12)   # axis = local z
        np.testing.assert_allclose((s.radius, 2 * s.halfLength),
                                   (robot.pipe.radius, robot.pipe.length))
        # capsule = cylinder + a sphere at each end of its segment
        for name in ("outer_boom", "inner_boom"):
            cap, Mc = mine[name]
            cyl, My = theirs[f"{name}_0"]
            assert isinstance(cyl, coal.Cylinder) and isinstance(cap, coal.Capsule)
            assert (cyl.radius, cyl.halfLength) == pytest.approx((cap.radius, cap.halfLength))
            assert np.max(np.abs(Mc.homogeneous - My.homogeneous)) <= 1e-9
            ends = sorted(tuple(np.round(theirs[f"{name}_{k}"][1].translation, 9))
                          for k in (1, 2))
            expected = sorted(tuple(np.round(Mc.translation + sgn * cap.halfLength
                                             * Mc.rotation[:, 2], 9)) for sgn in (-1, 1))
            np.testing.assert_allclose(ends, expected, atol=1e-8)
            assert all(theirs[f"{name}_{k}"][0].radius == pytest.approx(cap.radius)
                       for k in (1, 2))


# -- inertials ------------------------------------------------------------------------------
def test_bodies_carry_nominal_inertials_and_the_pipe_its_own(robot, urdf, tmp_path):
    path, model, _ = urdf
    root = ET.parse(path).getroot()
    masses = {lk.get("name"): float(lk.find("inertial/mass").get("value"))
              for lk in root.iter("link") if lk.find("inertial") is not None}
    assert set(masses) == {"column", "outer_boom", "inner_boom", "wrist", "gripper"}
    g = robot.spec.geometry
    sx, sy, sz = g.gripper_size
    assert masses["gripper"] == pytest.approx(NOMINAL_DENSITY * sx * sy * sz)
    r, length = g.outer_boom_radius, g.outer_boom_length
    capsule = np.pi * r * r * length + 4 / 3 * np.pi * r ** 3
    assert masses["outer_boom"] == pytest.approx(NOMINAL_DENSITY * capsule)
    # Pinocchio lumps each fixed body into its joint: the same total mass.
    assert sum(model.inertias[i].mass for i in range(model.njoints)) == \
        pytest.approx(sum(masses.values()))
    pipe_model = pin.buildModelFromUrdf(str(export_pipe_urdf(robot, tmp_path / "pipe.urdf")))
    (inertia,) = [model_i for model_i in pipe_model.inertias if model_i.mass > 0]
    p = robot.pipe
    assert inertia.mass == pytest.approx(p.mass)
    ro, ri = p.radius, p.radius - p.wall_thickness
    np.testing.assert_allclose(np.diag(inertia.inertia),
                               [p.mass * (3 * (ro**2 + ri**2) + p.length**2) / 12] * 2
                               + [p.mass * (ro**2 + ri**2) / 2])


def test_yourdfpy_reads_the_urdfs_with_the_same_kinematics(robot, urdf, tmp_path):
    yourdfpy = pytest.importorskip("yourdfpy")
    path, _, _ = urdf
    parsed = yourdfpy.URDF.load(str(path), build_scene_graph=True, load_meshes=False)
    assert parsed.actuated_joint_names == list(robot.joint_names)
    rng = np.random.default_rng(22)
    for q in robot.random_configuration(rng, 20):
        parsed.update_cfg(q)
        np.testing.assert_allclose(parsed.get_transform("tcp", "world"), robot.fk(q),
                                   atol=1e-9)
    pipe = yourdfpy.URDF.load(str(export_pipe_urdf(robot, tmp_path / "pipe.urdf")),
                              load_meshes=False)
    assert list(pipe.link_map) == ["pipe"]
    assert pipe.link_map["pipe"].inertial.mass == pytest.approx(robot.pipe.mass)


# -- SRDF -------------------------------------------------------------------------------------
def _contacts(model, geom, q) -> list[tuple[str, str]]:
    data, gdata = model.createData(), pin.GeometryData(geom)
    pin.computeCollisions(model, data, geom, gdata, np.asarray(q, dtype=float), False)
    return [(geom.geometryObjects[p.first].name, geom.geometryObjects[p.second].name)
            for p, r in zip(geom.collisionPairs, gdata.collisionResults, strict=True)
            if r.isCollision()]


def test_with_the_srdf_no_pair_of_the_arm_collides_at_any_key_pose(robot, urdf, srdf,
                                                                  key_states):
    path, model, geom = urdf
    geom = geom.copy()
    geom.addAllCollisionPairs()
    # Without the SRDF the arm is in self-collision at its own key poses, by construction.
    assert len(_contacts(model, geom, key_states["a1"])) >= 10
    pin.removeCollisionPairs(model, geom, str(srdf))
    left = {tuple(sorted(n.rsplit("_", 1)[0] for n in (geom.geometryObjects[p.first].name,
                                                       geom.geometryObjects[p.second].name)))
            for p in geom.collisionPairs}
    # What is left is exactly what the project checks.
    assert left == {tuple(sorted(p)) for p in robot.self_collision_pairs(pipe_attached=False)}
    for name, q in key_states.items():
        assert _contacts(model, geom, q) == [], name


def test_srdf_group_states_are_the_key_poses(urdf, srdf, key_states):
    _, model, _ = urdf
    pin.loadReferenceConfigurations(model, str(srdf), False)
    refs = {item.key(): np.array(item.data()) for item in model.referenceConfigurations}
    assert set(refs) <= set(key_states) and {"home", "a1", "c1", "d", "e"} <= set(refs)
    for name, q in key_states.items():
        # repr: exact round trip; a key pose repeating another's joints (a2 = a1, c2 = c1:
        # the grasp moves no joint) has no group state of its own.
        assert any(np.array_equal(r, q) for r in refs.values()), name
    values = [tuple(r) for r in refs.values()]
    assert len(set(values)) == len(values)                  # no duplicate group states
    assert {"a2", "c2"} <= set(key_states) - set(refs)
    root = ET.parse(srdf).getroot()
    (group,) = [g for g in root.findall("group") if g.get("name") == "arm"]
    assert group.find("chain").attrib == {"base_link": "base_link", "tip_link": "tcp"}


def test_disabled_pairs_have_reasons_and_the_pipe_touch_links(robot):
    pairs = disabled_collision_pairs(robot)
    reasons = {(a, b): r for a, b, r in pairs}
    assert reasons[("column", "outer_boom")] == "Adjacent"
    # Joints 4 and 5 carry no body: the wrist and the gripper are adjacent through them.
    assert reasons[("wrist", "gripper")] == "Adjacent"
    assert reasons[("column", "inner_boom")] == "Adjacent"   # slides in the outer boom
    assert ("outer_boom", "gripper") not in reasons       # the DH arm checks it
    # The setup-assistant matrix disables exactly the pairs the DH arm leaves out.
    assert set(reasons.values()) <= {"Adjacent", "Default", "Never", "Always"}
    touch = pipe_touch_links(robot)
    checked = {b for a, b in robot.self_collision_pairs(pipe_attached=True) if b == "pipe"} | {
        a for a, b in robot.self_collision_pairs(pipe_attached=True) if b == "pipe"}
    assert "gripper" in touch and not set(touch) & checked


# -- joint limits, attach entry, point cloud --------------------------------------------------
def test_joint_limits_yaml_free_and_derated(robot, tmp_path):
    yaml = pytest.importorskip("yaml")
    free = yaml.safe_load(export_joint_limits(robot, tmp_path / "free.yaml").read_text())
    held = yaml.safe_load(export_joint_limits(robot, tmp_path / "held.yaml",
                                              load_mass=robot.pipe.mass).read_text())
    factor = 1 - robot.pipe.mass / robot.spec.payload_capacity
    assert factor == pytest.approx(0.75)
    for i, name in enumerate(robot.joint_names):
        f, h = free["joint_limits"][name], held["joint_limits"][name]
        assert f["has_velocity_limits"] and f["has_acceleration_limits"]
        assert f["max_velocity"] == robot.spec.max_velocity[i]
        assert f["max_acceleration"] == robot.spec.max_acceleration[i]
        assert h["max_velocity"] == pytest.approx(factor * f["max_velocity"], rel=1e-15)
        assert h["max_acceleration"] == pytest.approx(factor * f["max_acceleration"],
                                                      rel=1e-15)
        assert (f["min_position"], f["max_position"]) == (robot.lower[i], robot.upper[i])


def test_attach_entry_puts_the_grasp_pipe_on_the_gripper_at_c1(robot, roadway_world,
                                                              roadway_scene, tmp_path):
    import json

    doc = json.loads(export_scene(roadway_scene, tmp_path,
                                  attach=attach_entry(robot)).read_text())
    att = doc["attach"]
    assert att["object"] == GRASP_PIPE and att["link"] == "gripper"
    assert att["attach_at_key_pose"] == "c1" and att["urdf"] == "pipe.urdf"
    (entry,) = [o for o in doc["obstacles"] if o.get("attaches_at_grasp")]
    assert entry["name"] == GRASP_PIPE
    T_link = np.eye(4)
    T_link[:3, :3] = pin.rpy.rpyToMatrix(np.array(att["pose_in_link"]["rpy"]))
    T_link[:3, 3] = att["pose_in_link"]["xyz"]
    np.testing.assert_allclose(T_link, pipe_grasp_placement(robot), atol=1e-15)
    # At the grasp, the gripper link's world pose times pose_in_link is the pipe in the bin.
    model, data = robot.model, robot.model.createData()
    pin.forwardKinematics(model, data, roadway_world.q("c1"))
    gripper = pin.updateFramePlacement(model, data, model.getFrameId("flange")).homogeneous
    T_obstacle = np.eye(4)
    T_obstacle[:3, :3] = pin.rpy.rpyToMatrix(np.array(entry["rpy"]))
    T_obstacle[:3, 3] = entry["xyz"]
    held = gripper @ T_link
    np.testing.assert_allclose(held[:3, 3], T_obstacle[:3, 3], atol=1e-6)
    # The same axis (a cylinder: its direction's sign does not matter).
    assert abs(held[:3, 2] @ T_obstacle[:3, 2]) == pytest.approx(1.0, abs=1e-9)


def test_point_cloud_as_pcd(roadway_scene, tmp_path):
    import json

    doc = json.loads(export_scene(roadway_scene, tmp_path).read_text())
    pcd = tmp_path / doc["point_cloud_pcd"]["file"]
    lines = pcd.read_text().splitlines()
    header = dict(line.split(" ", 1) for line in lines[1:11])
    assert header["VERSION"] == "0.7" and header["FIELDS"] == "x y z"
    assert header["TYPE"] == "F F F" and header["SIZE"] == "4 4 4"
    n = len(roadway_scene.points)
    assert header["POINTS"] == str(n) and header["WIDTH"] == str(n) and header["DATA"] == "ascii"
    pts = np.loadtxt(lines[11:], dtype=np.float32)
    np.testing.assert_array_equal(pts, roadway_scene.points.astype(np.float32))


def test_srdf_is_moveit_complete(urdf, srdf):
    """What MoveIt's SRDF reader wants: no virtual joint for a URDF rooted at world, an end
    effector naming an existing group, its parent link and group; every named link in the
    URDF."""
    path, model, _ = urdf
    links = {el.get("name") for el in ET.parse(path).getroot().findall("link")}
    root = ET.parse(srdf).getroot()
    # robot.urdf is rooted at MoveIt's planning frame: no virtual joint (world -> world
    # would be a transform from a frame to itself, which tf2 refuses).
    assert urdf_root_link(path) == "world"
    assert root.findall("virtual_joint") == []
    groups = {g.get("name"): g for g in root.findall("group")}
    assert set(groups) == {"arm", "gripper"}
    assert {el.get("name") for el in groups["gripper"].findall("link")} == {"gripper", "tcp"}
    (ee,) = root.findall("end_effector")
    assert ee.attrib == {"name": "gripper", "parent_link": "link6", "group": "gripper",
                         "parent_group": "arm"}
    named = {el.get(k) for el in root.iter() for k in ("link1", "link2", "parent_link",
                                                       "child_link", "base_link", "tip_link")
             if el.get(k)}
    named |= {el.get("name") for g in groups.values() for el in g.findall("link")}
    assert named <= links
    joints = {el.get("name") for el in ET.parse(path).getroot().findall("joint")}
    for state in root.findall("group_state"):
        assert {j.get("name") for j in state.findall("joint")} == {f"j{i}" for i in range(1, 7)}
        assert {j.get("name") for j in state.findall("joint")} <= joints


def test_a_urdf_rooted_elsewhere_gets_a_virtual_joint_from_world_to_its_root(urdf,
                                                                             tmp_path,
                                                                             robot):
    """Without the link ``world`` (and its joint ``mount``) the root is ``base_link``: the
    SRDF's virtual joint goes from world to it, never from a frame to itself."""
    path, _, _ = urdf
    tree = ET.parse(path)
    top = tree.getroot()
    top.remove(next(el for el in top.findall("link") if el.get("name") == "world"))
    top.remove(next(el for el in top.findall("joint") if el.get("name") == "mount"))
    rooted = tmp_path / "rooted.urdf"
    tree.write(rooted)
    assert urdf_root_link(rooted) == "base_link"
    (vj,) = build_srdf(robot, {}, urdf_root_link(rooted)).findall("virtual_joint")
    assert vj.attrib == {"name": "virtual_joint", "type": "fixed", "parent_frame": "world",
                         "child_link": "base_link"}


def test_kinematics_and_ompl_planning_yaml_name_the_group(robot):
    yaml = pytest.importorskip("yaml")
    from asdtrrt_ompl.model.moveit import kinematics_yaml, ompl_planning_yaml

    kin = yaml.safe_load(kinematics_yaml(robot))
    assert kin["arm"]["kinematics_solver"] == "kdl_kinematics_plugin/KDLKinematicsPlugin"
    ompl = yaml.safe_load(ompl_planning_yaml(robot))
    assert ompl["planning_plugins"] == ["ompl_interface/OMPLPlanner"]
    configs = ompl["arm"]["planner_configs"]
    assert ompl["arm"]["default_planner_config"] in configs
    assert set(configs) == set(ompl["planner_configs"])
    assert all(ompl["planner_configs"][c]["type"].startswith("geometric::") for c in configs)
    assert ompl["arm"]["projection_evaluator"] == "joints(j1,j2)"
