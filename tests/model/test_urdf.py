"""URDF export: Pinocchio reloads the same kinematics, limits and collision bodies."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import coal
import numpy as np
import pinocchio as pin
import pytest

from asdtrrt_ompl.model.urdf import export_urdf

ROOT = Path(__file__).resolve().parents[2]
PROBLEM = ROOT / "problems" / "roadway.yaml"


@pytest.fixture(scope="module")
def robot(roadway_robot):
    return roadway_robot


@pytest.fixture(scope="module")
def urdf(robot, tmp_path_factory):
    path = export_urdf(robot, tmp_path_factory.mktemp("urdf") / "robot.urdf")
    model = pin.buildModelFromUrdf(str(path))
    geom = pin.buildGeomFromUrdf(model, str(path), pin.COLLISION)
    return path, model, geom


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


def test_collision_geometry_matches_the_robot(robot, urdf):
    _, model, geom = urdf
    names = {o.name for o in geom.geometryObjects}
    assert names == {"column_0", "outer_boom_0", "outer_boom_1", "outer_boom_2",
                     "inner_boom_0", "inner_boom_1", "inner_boom_2", "wrist_0", "gripper_0",
                     "pipe_0"}
    assert [n for n in names if "pipe" in n] == ["pipe_0"]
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
