"""Bring your own arm: a URDF arm agrees with the DH arm it was exported from, and other arms
(our export with changed dimensions, a hand-written URDF) resolve and certify the task.

The unchanged export is the strong test: Pinocchio's reading of ``robot.urdf`` must give the
DH arm's forward kinematics to 1e-9, the numerical IK every closed-form solution, the generic
wrist the closed-form wrist, and the key poses, pairs and clearances the DH arm's.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
import yaml

from asdtrrt_ompl.cli.export import write_export
from asdtrrt_ompl.collision.carry import CarrySpace, WristBranch
from asdtrrt_ompl.collision.world import build_world
from asdtrrt_ompl.errors import ProblemError
from asdtrrt_ompl.model.kinematics import pipe_level_rotation
from asdtrrt_ompl.model.urdf_bodies import hull_points
from asdtrrt_ompl.problem.roadway import load_problem
from asdtrrt_ompl.problem.robot_urdf import with_robot_urdf
from asdtrrt_ompl.problem.units import MM
from asdtrrt_ompl.task.straight import straight_segment

DATA = Path(__file__).resolve().parents[1] / "data"
HAND_URDF = DATA / "hand_arm.urdf"
HAND_SRDF = DATA / "hand_arm.srdf"


def changed(problem, d1_mm: float, a1_mm: float, outer_boom_mm: float):
    """The problem's DH arm with a taller column, another shoulder offset, another boom."""
    dh = list(problem.robot.dh)
    dh[0] = dataclasses.replace(dh[0], d=d1_mm * MM)
    dh[1] = dataclasses.replace(dh[1], a=a1_mm * MM)
    g = dataclasses.replace(problem.robot.geometry, outer_boom_length=outer_boom_mm * MM)
    return dataclasses.replace(problem, robot=dataclasses.replace(problem.robot, dh=tuple(dh),
                                                                  geometry=g))


def hand_problem(tmp_path: Path, roadway_path: Path, urdf_text: str | None = None,
                 srdf: bool = True) -> Path:
    """The roadway problem (without its point cloud, for speed) with the hand-written arm."""
    data = yaml.safe_load(roadway_path.read_text())
    data["robot"] = {"urdf": "hand_arm.urdf", "max_acceleration": [20, 20, 250, 20, 20, 20],
                     "payload_capacity": 800}
    if srdf:
        data["robot"]["srdf"] = "hand_arm.srdf"
        (tmp_path / "hand_arm.srdf").write_text(HAND_SRDF.read_text())
    data["scene"].pop("point_cloud")
    (tmp_path / "hand_arm.urdf").write_text(urdf_text or HAND_URDF.read_text())
    path = tmp_path / "hand.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


@pytest.fixture(scope="module")
def export_dir(roadway_problem, tmp_path_factory):
    out = tmp_path_factory.mktemp("export") / "arm"
    write_export(roadway_problem, out, warn=lambda line: None)
    return out


@pytest.fixture(scope="module")
def urdf_world(roadway_problem, export_dir):
    return build_world(with_robot_urdf(roadway_problem, export_dir / "robot.urdf"))


# -- the unchanged export: the same arm -------------------------------------------------
def test_forward_kinematics_agree_to_1e9(roadway_robot, urdf_world):
    dh, ur = roadway_robot, urdf_world.robot
    Q = dh.random_configuration(np.random.default_rng(3), 300)
    assert np.max(np.abs(dh.fk_batch(Q) - ur.fk_batch(Q))) < 1e-9
    for q in Q[:40]:
        assert np.max(np.abs(dh.fk(q) - ur.fk(q))) < 1e-9
        assert np.max(np.abs(dh.joint_frames(q) - ur.joint_frames(q))) < 1e-9
    assert ur.joint_names == dh.joint_names and ur.joint_types == dh.joint_types
    assert np.allclose(ur.lower, dh.lower) and np.allclose(ur.upper, dh.upper)
    assert np.allclose(ur.velocity_limits(200.0), dh.velocity_limits(200.0))
    assert np.allclose(ur.acceleration_limits(200.0), dh.acceleration_limits(200.0))
    assert math.isclose(ur.lever_arm(), urdf_world.lever_arm)
    assert math.isclose(urdf_world.lever_arm, build_world_lever(dh), rel_tol=1e-12)


def build_world_lever(robot) -> float:
    from asdtrrt_ompl.collision.world import lever_arm

    return lever_arm(robot)


def test_numerical_ik_finds_every_closed_form_solution(roadway_problem, roadway_robot,
                                                        urdf_world):
    dh, ur = roadway_robot, urdf_world.robot
    for pose in roadway_problem.task.key_poses.values():
        T = dh.key_pose_transform(pose)
        closed = dh.ik(T, numerical_fallback=False)
        numeric = ur.ik(T)
        assert closed, pose.name
        for q in closed:
            assert min(np.max(np.abs(q - p)) for p in numeric) < 1e-6, pose.name
        for p in numeric:
            assert np.max(np.abs(ur.fk(p) - T)) < 1e-8 and ur.in_limits(p)


def test_key_poses_and_clearances_agree(roadway_world, urdf_world):
    assert list(roadway_world.key) == list(urdf_world.key)
    for name, a in roadway_world.key.items():
        b = urdf_world.key[name]
        assert a.q is not None and b.q is not None, name
        assert np.max(np.abs(a.q - b.q)) < 1e-6, name
        ca = roadway_world.checker(a.pipe_attached).clearance(a.q)
        cb = urdf_world.checker(b.pipe_attached).clearance(b.q)
        assert abs(ca - cb) < 1e-6, name


def test_generic_wrist_equals_the_closed_form(roadway_robot, urdf_world):
    dh, ur = roadway_robot, urdf_world.robot
    rng = np.random.default_rng(5)
    for q in dh.random_configuration(rng, 30):
        R = dh.fk(q)[:3, :3]
        a = sorted(dh.wrist_for_orientation(q[:3], R, q4_ref=float(q[3])))
        b = sorted(ur.wrist_for_orientation(q[:3], R, q4_ref=float(q[3])))
        assert len(a) == len(b) >= 1
        assert np.max(np.abs(np.array(a) - np.array(b))) < 1e-9


def test_pipe_level_map_equals_the_closed_form(roadway_world, urdf_world):
    q = roadway_world.q("c2")
    axis = roadway_world.carry_axis
    dh = CarrySpace(roadway_world.robot, axis, WristBranch.of(q, roadway_world.robot))
    ur = CarrySpace(urdf_world.robot, axis, WristBranch.of(q, urdf_world.robot))
    s0 = dh.q_to_state(q)
    S = s0 + np.random.default_rng(2).uniform(-0.3, 0.3, size=(200, 4))
    Qa, oka = dh.states_to_q(S)
    Qb, okb = ur.states_to_q(S)
    assert oka.sum() > 60 and np.array_equal(oka, okb)
    assert np.max(np.abs(Qa[oka] - Qb[okb])) < 1e-9
    R = pipe_level_rotation(float(S[0, 3]), axis)
    assert np.max(np.abs(urdf_world.robot.fk(Qb[0])[:3, :3] - R)) < 1e-9


def test_self_pairs_are_the_dh_arms_by_body(roadway_robot, urdf_world):
    ur = urdf_world.robot
    for attached in (False, True):
        dh_pairs = {frozenset(p) for p in roadway_robot.self_collision_pairs(attached)}
        ur_pairs = {frozenset(ur.link_of(n) if n != "pipe" else n for n in p)
                    for p in ur.self_collision_pairs(attached)}
        assert ur_pairs == dh_pairs


def assert_reach_bounds_hold(robot, seed: int) -> None:
    """|p(q_b) - p(q_a)| <= R . |q_b - q_a| for points of every body (the certificate's
    premise), over random straight joint segments."""
    model, gm = robot.model, robot.collision_model
    data = model.createData()
    rng = np.random.default_rng(seed)
    Qa = robot.random_configuration(rng, 60)
    Qb = np.clip(Qa + rng.normal(0.0, 0.3, size=Qa.shape), robot.lower, robot.upper)
    dirs = np.vstack([np.eye(3), -np.eye(3), np.ones((1, 3)) / math.sqrt(3.0)])
    for obj in gm.geometryObjects:
        P, r = hull_points(obj)          # in the joint frame: points of conv(P) + B(r)
        pts = (P[:, None, :] + r * dirs[None]).reshape(-1, 3)
        R = robot.reach_bounds(body=obj.name)
        for qa, qb in zip(Qa, Qb, strict=True):
            moved = []
            for q in (qa, qb):
                pin.forwardKinematics(model, data, q)
                M = data.oMi[obj.parentJoint]
                moved.append(pts @ np.asarray(M.rotation).T + np.asarray(M.translation))
            worst = float(np.max(np.linalg.norm(moved[1] - moved[0], axis=1)))
            assert worst <= float(R @ np.abs(qb - qa)) + 1e-9, obj.name


def test_reach_bounds_bound_every_sampled_motion(urdf_world):
    assert_reach_bounds_hold(urdf_world.robot, 11)


# -- a changed export: a taller column, a longer shoulder offset --------------------------
def test_changed_export_resolves_and_certifies_like_its_dh_arm(roadway_problem, tmp_path):
    problem = changed(roadway_problem, 760.0, 220.0, 2000.0)
    write_export(problem, tmp_path / "arm", warn=lambda line: None)
    dh_world = build_world(problem)
    world = build_world(with_robot_urdf(roadway_problem, tmp_path / "arm" / "robot.urdf"))
    assert world.robot.spec.urdf.srdf == tmp_path / "arm" / "robot.srdf"
    first = world.robot.joint_frames(np.zeros(6))[0]
    assert abs(first[2, 3] - (1.0 + 0.760)) < 1e-12
    for name, k in dh_world.key.items():
        assert k.q is not None and world.key[name].q is not None, name
        assert np.max(np.abs(k.q - world.key[name].q)) < 1e-6, name
    pts = straight_segment(world, "a1-c1", world.q("a1"), world.q("c1"), False)
    assert len(pts) >= 2 and np.allclose(pts[-1], world.q("c1"))


# -- a hand-written URDF: other link lengths, other joint axes ----------------------------
@pytest.mark.slow
def test_hand_written_arm_resolves_the_task_and_certifies_motions(roadway_path, tmp_path):
    problem = load_problem(hand_problem(tmp_path, roadway_path))
    world = build_world(problem)
    robot = world.robot
    assert robot.joint_names == ("slew", "luff", "telescope", "roll", "pitch", "yaw")
    assert [type(o.geometry).__name__ for o in robot.collision_model.geometryObjects] == [
        "Cylinder", "Cylinder", "Cylinder", "Sphere", "Box", "Cylinder"]
    world.require_key_poses()
    for k in world.key.values():
        T = robot.key_pose_transform(problem.task.key_poses[
            {"c2": "c1", "a2": "a1"}.get(k.name, k.name)])
        assert np.max(np.abs(robot.fk(k.q) - T)) < 1e-8, k.name
    pts = straight_segment(world, "a1-c1", world.q("a1"), world.q("c1"), False)
    assert np.allclose(pts[-1], world.q("c1"))
    assert_reach_bounds_hold(robot, 12)
    q = world.q("d")
    carry = CarrySpace(robot, world.carry_axis, WristBranch.of(q, robot))
    s = carry.q_to_state(q)
    assert np.max(np.abs(carry.state_to_q(s) - q)) < 1e-9
    assert carry.check_motion(world.carried, s, s + np.array([0.0, 0.0, 0.1, 0.0]))
    # ... and a motion into the wall is refused.
    into_wall = carry.q_to_state(world.q("e")) + np.array([0.0, 0.0, 0.3, 0.0])
    assert not carry.check_motion(world.carried, carry.q_to_state(world.q("e")), into_wall)


PITCH = '<axis xyz="{}"/>\n    <limit lower="-2.1"'


@pytest.mark.parametrize(("edit", "reason"), [
    ((PITCH.format("0 1 0"), PITCH.format("1 0 0")), "the axes of joints 4 and 5 are parallel"),
    (('<joint name="yaw" type="revolute">', '<joint name="yaw" type="prismatic">'),
     "joint 6 is prismatic"),
])
def test_an_arm_that_cannot_carry_level_gets_a_one_line_reason(roadway_path, tmp_path, edit,
                                                               reason):
    text = HAND_URDF.read_text()
    assert edit[0] in text
    problem = load_problem(hand_problem(tmp_path, roadway_path, text.replace(*edit)))
    with pytest.raises(ProblemError) as info:
        build_world(problem)
    line = str(info.value)
    assert "\n" not in line and reason in line and "pipe-level carrying space" in line
    assert line.startswith(f"{problem.file}: robot.urdf: ")


def test_checkers_require_the_same_distances_as_the_dh_arms(roadway_world, urdf_world):
    """At the problem's safety section: every pair of every checker requires what the DH
    arm's same pair requires, and the task's contacts are exempt in the same checkers."""
    ur = urdf_world.robot

    def body(name: str) -> str:
        return name if name == "pipe" or not ur.collision_model.existGeometryName(name) \
            else ur.link_of(name)

    assert urdf_world.clearances == roadway_world.clearances
    assert not roadway_world.clearances.is_zero
    for name in ("free", "carried", "grasp_line", "lift_line", "place_line"):
        a, b = roadway_world.checker_named(name), urdf_world.checker_named(name)
        for pairs, req in (("self_pairs", "self_required"), ("env_pairs", "env_required")):
            want = {frozenset(p): r for p, r in zip(getattr(a, pairs), getattr(a, req),
                                                    strict=True)}
            got = {frozenset(map(body, p)): r for p, r in zip(getattr(b, pairs),
                                                              getattr(b, req), strict=True)}
            assert got == want, (name, pairs)
        assert {tuple(map(body, p)) for p in b.exempt} == set(a.exempt), name
