"""The setup-assistant matrix of a small hand-written arm: each reason where its geometry
puts it, a pair that can collide left enabled, the same seed giving the same matrix, and the
exported SRDF of a URDF arm without one holding the pairs with their reasons."""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET

import coal
import numpy as np
import pinocchio as pin
import pytest

from asdtrrt_ompl.model.self_collision_matrix import (
    ADJACENT,
    ALWAYS,
    DEFAULT,
    NEVER,
    REASONS,
    collision_matrix,
    default_configuration,
)

#: Five joints.  ``turret`` (j1, about z) stands under the shoulder j2 (about y, at its top);
#: ``boom`` (j2) runs 1 m along x; ``knuckle`` (j3, about x, at the shoulder) is a sphere
#: sitting in the turret's top face (overlapping in every configuration); ``elbow`` (j4,
#: about y, at the boom's end) is a sphere on the boom's end; ``stick`` (j5, about z) runs
#: 1.05 m from 0.1 m beyond the elbow, back over the boom and the turret's top when j5 = pi.
ARM = """<?xml version="1.0"?>
<robot name="tiny">
  <link name="world"/>
  <link name="turret">
    <collision><geometry><cylinder radius="0.1" length="0.4"/></geometry></collision>
  </link>
  <joint name="j1" type="revolute"><parent link="world"/><child link="turret"/>
    <axis xyz="0 0 1"/><limit lower="-3.14159" upper="3.14159" velocity="1" effort="1"/></joint>
  <link name="boom">
    <collision><origin xyz="0.5 0 0"/><geometry><box size="1.0 0.1 0.1"/></geometry></collision>
  </link>
  <joint name="j2" type="revolute"><parent link="turret"/><child link="boom"/>
    <origin xyz="0 0 0.2"/><axis xyz="0 1 0"/>
    <limit lower="-0.5" upper="0.5" velocity="1" effort="1"/></joint>
  <link name="knuckle">
    <collision><geometry><sphere radius="0.1"/></geometry></collision>
  </link>
  <joint name="j3" type="revolute"><parent link="boom"/><child link="knuckle"/>
    <axis xyz="1 0 0"/><limit lower="-3.14159" upper="3.14159" velocity="1" effort="1"/></joint>
  <link name="elbow">ELBOW</link>
  <joint name="j4" type="revolute"><parent link="knuckle"/><child link="elbow"/>
    <origin xyz="1.0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-0.3" upper="0.3" velocity="1" effort="1"/></joint>
  <link name="stick">
    <collision><origin xyz="0.625 0 0"/>
      <geometry><box size="1.05 0.05 0.05"/></geometry></collision>
  </link>
  <joint name="j5" type="revolute"><parent link="elbow"/><child link="stick"/>
    <axis xyz="0 0 1"/><limit lower="-3.14159" upper="3.14159" velocity="1" effort="1"/></joint>
</robot>
"""
ELBOW = '<collision><geometry><sphere radius="0.08"/></geometry></collision>'


def load(elbow: str = ELBOW):
    xml = ARM.replace("ELBOW", elbow)
    model = pin.buildModelFromXML(xml)
    geometry = pin.buildGeomFromUrdfString(model, xml, pin.COLLISION)
    links = [model.frames[o.parentFrame].name for o in geometry.geometryObjects]
    return model, geometry, links


def matrix_of(elbow: str = ELBOW, **kwargs):
    model, geometry, links = load(elbow)
    return collision_matrix(model, geometry, links, model.lowerPositionLimit,
                            model.upperPositionLimit, never_samples=2000, **kwargs)


def in_collision(model, geometry, links, q, a: str, b: str) -> bool:
    data, gdata = model.createData(), geometry.createData()
    pin.updateGeometryPlacements(model, data, geometry, gdata, q)
    objs = geometry.geometryObjects
    for i, j in ((i, j) for i in range(len(objs)) for j in range(len(objs))
                 if links[i] == a and links[j] == b):
        res = coal.CollisionResult()
        if coal.collide(objs[i].geometry, gdata.oMg[i], objs[j].geometry, gdata.oMg[j],
                        coal.CollisionRequest(), res):
            return True
    return False


@pytest.fixture(scope="module")
def matrix():
    return matrix_of()


def test_each_reason_where_the_geometry_puts_it(matrix):
    reason = matrix.reason
    # One moving joint apart: adjacent, wherever the bodies are.
    for a, b in (("turret", "boom"), ("boom", "knuckle"), ("knuckle", "elbow"),
                 ("elbow", "stick")):
        assert reason(a, b) == ADJACENT, (a, b)
    # Always overlapping (the knuckle in the turret's top, the elbow on the boom's end),
    # two joints apart with a body between: in collision at the default configuration.
    assert reason("turret", "knuckle") == DEFAULT
    assert reason("boom", "elbow") == DEFAULT
    # The elbow stays a metre from the turret.
    assert reason("turret", "elbow") == NEVER
    assert {p.reason for p in matrix.pairs} <= set(REASONS)
    assert matrix.left_out() == {frozenset(p) for p in [
        ("turret", "boom"), ("boom", "knuckle"), ("knuckle", "elbow"), ("elbow", "stick"),
        ("turret", "knuckle"), ("boom", "elbow")]}
    assert all(p.checked == (p.reason == NEVER) for p in matrix.pairs)   # kept checked


def test_a_pair_that_can_collide_is_not_disabled(matrix):
    model, geometry, links = load()
    folded = np.array([0.0, 0.0, 0.0, 0.0, math.pi - 1e-3])    # the stick back over the boom
    for other in ("turret", "boom", "knuckle"):
        assert in_collision(model, geometry, links, folded, other, "stick"), other
        assert matrix.reason(other, "stick") is None, other
    assert not in_collision(model, geometry, links, np.zeros(5), "turret", "stick")


def test_links_without_geometry_between_are_adjacent():
    m = matrix_of(elbow="")                 # the elbow carries nothing now
    assert m.reason("knuckle", "stick") == ADJACENT
    assert m.reason("turret", "stick") is None and m.reason("boom", "stick") is None


def test_always_is_a_share_of_the_samples_and_default_comes_first():
    model, geometry, links = load()
    lo, hi = model.lowerPositionLimit, model.upperPositionLimit
    rng = np.random.default_rng(3)
    Q = rng.uniform(lo, hi, size=(200, 5))
    folded = np.mean([in_collision(model, geometry, links, q, "boom", "stick") for q in Q])
    assert 0.05 < folded < 0.5                        # the stick folds back now and then
    share = 0.5 * folded
    m = collision_matrix(model, geometry, links, lo, hi, seed=3, always_share=share,
                         never_samples=0)
    assert m.reason("boom", "stick") == ALWAYS       # at least `share` of the 200
    assert m.reason("turret", "knuckle") == DEFAULT  # also always, but Default first
    assert m.reason("turret", "elbow") == NEVER


def test_the_default_configuration_is_moveits():
    q = default_configuration(np.array([-1.0, 0.2, -3.0]), np.array([1.0, 2.0, -0.5]))
    assert q.tolist() == [0.0, 1.1, -1.75]        # 0, else the middle of the limits


def test_a_prismatic_joints_body_is_adjacent_to_what_its_parent_meets():
    slide = ARM.replace("ELBOW", ELBOW).replace(
        '<joint name="j3" type="revolute"><parent link="boom"/><child link="knuckle"/>\n'
        '    <axis xyz="1 0 0"/><limit lower="-3.14159" upper="3.14159"',
        '<joint name="j3" type="prismatic"><parent link="boom"/><child link="knuckle"/>\n'
        '    <axis xyz="1 0 0"/><limit lower="0.0" upper="0.5"')
    assert 'type="prismatic"' in slide
    model = pin.buildModelFromXML(slide)
    geometry = pin.buildGeomFromUrdfString(model, slide, pin.COLLISION)
    links = [model.frames[o.parentFrame].name for o in geometry.geometryObjects]
    m = collision_matrix(model, geometry, links, model.lowerPositionLimit,
                         model.upperPositionLimit, never_samples=500)
    # The knuckle slides along the boom, hinged on the turret: adjacent to both.
    assert m.reason("turret", "knuckle") == ADJACENT
    assert m.reason("boom", "knuckle") == ADJACENT
    assert m.reason("turret", "elbow") == NEVER     # the elbow is on a revolute joint


def test_a_contact_distance_counts_near_pairs_as_in_collision():
    # The elbow sphere is 0.88 m or more from the turret's axis: "in collision" only for a
    # contact distance beyond that gap.
    assert matrix_of(contact_distance=0.01).reason("turret", "elbow") == NEVER
    assert matrix_of(contact_distance=1.0).reason("turret", "elbow") in (DEFAULT, ALWAYS)


def test_the_same_seed_gives_the_same_matrix():
    assert matrix_of(seed=5) == matrix_of(seed=5)
    assert matrix_of(seed=5).seed == 5


def test_bad_parameters_are_refused():
    model, geometry, links = load()
    with pytest.raises(ValueError, match="always_share"):
        collision_matrix(model, geometry, links, model.lowerPositionLimit,
                         model.upperPositionLimit, always_share=0.0)
    with pytest.raises(ValueError, match="link names"):
        collision_matrix(model, geometry, links[:-1], model.lowerPositionLimit,
                         model.upperPositionLimit)


# -- the exported SRDF of a URDF arm without one --------------------------------------------
def test_the_srdf_of_a_urdf_arm_without_one_holds_the_matrix(roadway_problem, tmp_path):
    from asdtrrt_ompl.collision.world import build_robot
    from asdtrrt_ompl.model.robot import Robot
    from asdtrrt_ompl.model.urdf import export_urdf
    from asdtrrt_ompl.model.urdf_arm_srdf import export_urdf_arm_srdf
    from asdtrrt_ompl.problem.robot_urdf import with_robot_urdf

    export_urdf(Robot(roadway_problem.robot), tmp_path / "robot.urdf")
    robot = build_robot(with_robot_urdf(roadway_problem, tmp_path / "robot.urdf"))
    matrix = robot.collision_matrix
    q = 0.5 * (robot.lower + robot.upper)
    srdf = export_urdf_arm_srdf(robot, tmp_path / "robot.srdf", {"mid": q, "again": q})
    root = ET.parse(srdf).getroot()
    written = [(e.get("link1"), e.get("link2"), e.get("reason"))
               for e in root.findall("disable_collisions")]
    assert written == [(p.link1, p.link2, p.reason) for p in matrix.pairs]
    assert {r for _, _, r in written} == {ADJACENT, NEVER}
    (state,) = root.findall("group_state")
    assert [float(j.get("value")) for j in state.findall("joint")] == q.tolist()
    assert robot.pipe_touch_links()           # the pipe's pairs are the SRDF-less rule's


@pytest.mark.slow
def test_export_of_a_urdf_arm_without_srdf_writes_the_matrix(roadway_problem, tmp_path):
    from asdtrrt_ompl.cli.export import write_export
    from asdtrrt_ompl.collision.world import build_world
    from asdtrrt_ompl.problem.robot_urdf import with_robot_urdf

    write_export(roadway_problem, tmp_path / "first", warn=lambda line: None)
    alone = tmp_path / "alone"
    alone.mkdir()
    (alone / "robot.urdf").write_bytes((tmp_path / "first" / "robot.urdf").read_bytes())
    problem = with_robot_urdf(roadway_problem, alone / "robot.urdf")
    assert problem.robot.urdf.srdf is None
    world = build_world(problem)
    matrix = world.robot.collision_matrix
    assert matrix is not None and matrix.contact_distance == problem.safety.self_clearance
    write_export(problem, tmp_path / "again", warn=lambda line: None)
    srdf = tmp_path / "again" / "robot.srdf"
    root = ET.parse(srdf).getroot()
    written = [(e.get("link1"), e.get("link2"), e.get("reason"))
               for e in root.findall("disable_collisions")]
    assert written == [(p.link1, p.link2, p.reason) for p in matrix.pairs]
    assert {r for _, _, r in written} <= set(REASONS) and NEVER in {r for _, _, r in written}
    (group,) = root.findall("group")
    assert group.get("name") == "arm"
    assert group.find("chain").attrib == {"base_link": "base_link", "tip_link": "tcp"}
    # Pinocchio's SRDF reader takes it: it removes exactly the written link pairs.
    robot = world.robot
    gm = pin.GeometryModel()
    for o in robot.collision_model.geometryObjects:
        if o.name != "pipe":
            gm.addGeometryObject(pin.GeometryObject(o))
    gm.addAllCollisionPairs()
    before = len(gm.collisionPairs)
    pin.removeCollisionPairs(robot.model, gm, str(srdf))
    link = [robot.model.frames[o.parentFrame].name for o in gm.geometryObjects]
    kept = {frozenset((link[p.first], link[p.second])) for p in gm.collisionPairs}
    assert len(gm.collisionPairs) < before
    assert not kept & {frozenset((a, b)) for a, b, _ in written}


def test_many_pairs_get_fewer_never_samples_but_the_same_left_out_pairs(monkeypatch):
    import asdtrrt_ompl.model.self_collision_matrix as scm

    full = matrix_of()
    monkeypatch.setattr(scm, "NEVER_PAIR_TESTS", 100)
    few = matrix_of()
    assert few.never_samples < full.never_samples
    assert few.left_out() == full.left_out()          # Never pairs are checked either way
