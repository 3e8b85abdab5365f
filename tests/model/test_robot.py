"""The arm: DH model, FK, closed-form IK (eqs (1)-(6)), limits (eq (22)), Jacobians, bounds,
pairs."""

from __future__ import annotations

import dataclasses
import math
import re

import coal
import numpy as np
import pinocchio as pin
import pytest

from asdtrrt_ompl.model.kinematics import dh_transform, pipe_level_rotation, pose_matrix
from asdtrrt_ompl.model.robot import Robot


def _wrap(a):
    return (np.asarray(a) + math.pi) % (2 * math.pi) - math.pi


def _trans(x=0.0, z=0.0):
    T = np.eye(4)
    T[0, 3], T[2, 3] = x, z
    return T


def _rot(R):
    T = np.eye(4)
    T[:3, :3] = R
    return T


def _dh_chain(spec, q):
    """Independent FK: the product of the DH transforms of the table, written out."""
    T = pose_matrix(spec.mount_xyz, spec.mount_rpy)
    frames = []
    for row, v in zip(spec.dh, q, strict=True):
        theta = row.theta + (v if row.joint_type == "revolute" else 0.0)
        d = row.d + (v if row.joint_type == "prismatic" else 0.0)
        T = (T @ _rot(pin.utils.rotate("x", row.alpha)) @ _trans(x=row.a)
             @ _rot(pin.utils.rotate("z", theta)) @ _trans(z=d))
        frames.append(T)
    return frames


# -- model and forward kinematics ---------------------------------------------------------
def test_dh_transform_is_rotx_transx_rotz_transz():
    rng = np.random.default_rng(3)
    for alpha, a, theta, d in rng.uniform(-3, 3, size=(20, 4)):
        expected = (_rot(pin.utils.rotate("x", alpha)) @ _trans(x=a)
                    @ _rot(pin.utils.rotate("z", theta)) @ _trans(z=d))
        np.testing.assert_allclose(dh_transform(alpha, a, theta, d), expected, atol=1e-14)


def test_model_joints_names_types_limits(robot, problem):
    m = robot.model
    assert m.nq == 6 and list(m.names)[1:] == [j.name for j in problem.robot.joints]
    kinds = [m.joints[i].shortname() for i in range(1, 7)]
    assert kinds == ["JointModelRZ", "JointModelRZ", "JointModelPZ",
                     "JointModelRZ", "JointModelRZ", "JointModelRZ"]
    np.testing.assert_array_equal(m.lowerPositionLimit, problem.robot.lower)
    np.testing.assert_array_equal(m.upperPositionLimit, problem.robot.upper)
    np.testing.assert_array_equal(m.velocityLimit, problem.robot.max_velocity)
    for name in ("base_link", "link1", "link6", "wrist_center", "flange", "tcp"):
        assert m.existFrame(name), name


def test_joint_frames_and_fk_follow_the_dh_table(robot, problem):
    rng = np.random.default_rng(1)
    Q = robot.random_configuration(rng, 200)
    for q in Q:
        frames = _dh_chain(problem.robot, q)
        np.testing.assert_allclose(robot.joint_frames(q), np.stack(frames), atol=1e-12)
        tcp = frames[5] @ _trans(z=problem.robot.geometry.tcp_offset)
        np.testing.assert_allclose(robot.fk(q), tcp, atol=1e-12)
    np.testing.assert_allclose(robot.fk_batch(Q), np.stack([robot.fk(q) for q in Q]),
                               atol=1e-12)


def test_wrist_centre_formula_and_spherical_wrist(robot, problem):
    """Frames 3-5 share the wrist centre, z6 passes through it, it depends on q1..q3 only,
    and in frame 1 it is (a1 + a2 c2 + d3 s2, 0, a2 s2 - d3 c2)."""
    dh = problem.robot.dh
    a1, a2, d6 = dh[1].a, dh[2].a, dh[5].d
    rng = np.random.default_rng(2)
    for q in robot.random_configuration(rng, 100):
        F = robot.joint_frames(q)
        wc = robot.wrist_center(q)
        for i in (2, 3, 4):
            np.testing.assert_allclose(F[i][:3, 3], wc, atol=1e-12)
        np.testing.assert_allclose(F[5][:3, 3] - d6 * F[5][:3, 2], wc, atol=1e-12)
        c2, s2, d3 = math.cos(q[1]), math.sin(q[1]), q[2]
        local = np.linalg.inv(F[0]) @ np.append(wc, 1.0)
        np.testing.assert_allclose(local[:3], [a1 + a2 * c2 + d3 * s2, 0.0, a2 * s2 - d3 * c2],
                                   atol=1e-12)
        q2 = q.copy()
        q2[3:] = rng.uniform(robot.lower[3:], robot.upper[3:])
        np.testing.assert_allclose(robot.wrist_center(q2), wc, atol=1e-12)
        # R_3^6 = Rz(t4) Ry(t5) Rz(-t6) RotX(180): the ZYZ form the wrist IK inverts
        R36 = F[2][:3, :3].T @ F[5][:3, :3]
        expected = (pin.utils.rotate("z", q[3]) @ pin.utils.rotate("y", q[4])
                    @ pin.utils.rotate("z", -q[5]) @ pin.utils.rotate("x", math.pi))
        np.testing.assert_allclose(R36, expected, atol=1e-12)


def test_big_arm_down_at_theta2_zero_and_horizontal_at_90(robot):
    for theta2, direction in ((0.0, np.array([0.0, 0.0, -1.0])),
                              (math.pi / 2, np.array([1.0, 0.0, 0.0]))):
        q = np.array([0.0, theta2, 3.0, 0.0, 0.0, 0.0])
        shoulder = robot.joint_frames(q)[1][:3, 3]
        boom = robot.wrist_center(q) - shoulder
        # along the boom (up to the small a2 offset of the telescope axis)
        assert np.dot(boom, direction) / np.linalg.norm(boom) > 0.9999


def test_tcp_is_clamp_centre_with_frame6_orientation(robot, problem):
    rng = np.random.default_rng(4)
    for q in robot.random_configuration(rng, 20):
        F6, T = robot.joint_frames(q)[5], robot.fk(q)
        np.testing.assert_allclose(T[:3, :3], F6[:3, :3], atol=1e-14)
        np.testing.assert_allclose(T[:3, 3], F6[:3, 3] + problem.robot.geometry.tcp_offset
                                   * F6[:3, 2], atol=1e-12)


# -- inverse kinematics -------------------------------------------------------------------
def test_ik_round_trips_fk_on_1000_random_poses(robot):
    rng = np.random.default_rng(2026)
    Q = robot.random_configuration(rng, 1000)
    T_all = robot.fk_batch(Q)
    n_branches = 0
    for q, T in zip(Q, T_all, strict=True):
        sols = robot.ik(T, numerical_fallback=False)
        assert sols, f"no IK solution for q = {q}"
        n_branches += len(sols)
        for s in sols:
            assert robot.in_limits(s, tol=0.0)
            assert np.max(np.abs(robot.fk(s) - T)) <= 1e-9
        # the configuration the pose came from is one of the branches (revolute mod 2 pi)
        diffs = [np.max(np.abs(np.where(robot._revolute, _wrap(s - q), s - q))) for s in sols]
        assert min(diffs) <= 1e-8
    assert n_branches >= 2000         # the wrist flip (+-theta5) is always returned


def test_ik_matches_the_corrected_closed_form(robot, problem):
    """eqs (1)-(6) evaluated as documented in robot.py agree with the table's FK; the
    printed eq (1) (atan2(p_x, p_y)) does not."""
    dh = problem.robot.dh
    a1, a2, d1 = dh[1].a, dh[2].a, dh[0].d
    M_inv = np.linalg.inv(robot.mount)
    rng = np.random.default_rng(5)
    printed_atan2_order_wrong = 0
    for q in robot.random_configuration(rng, 200):
        T0 = M_inv @ robot.fk(q)
        n, o, a = T0[:3, 0], T0[:3, 1], T0[:3, 2]
        px, py, pz = T0[:3, 3] - (dh[5].d + robot.tcp_offset) * a      # wrist centre
        c1, s1, c2, s2 = math.cos(q[0]), math.sin(q[0]), math.cos(q[1]), math.sin(q[1])
        assert abs(_wrap(math.atan2(py, px) - q[0])) < 1e-9                           # (1)
        printed_atan2_order_wrong += abs(_wrap(math.atan2(px, py) - q[0])) > 1e-3
        A, B, C = math.hypot(px, py) - a1, pz - d1, a2
        theta2 = math.atan2(B, A) + math.acos(C / math.hypot(A, B))                    # (2)
        assert abs(theta2 - q[1]) < 1e-7
        K = math.hypot(px, py)
        assert abs((K - a1 - a2 * c2) / s2 - q[2]) < 1e-9                              # (3)
        s5 = math.sin(q[4])
        assert abs(a[2] * c2 - a[0] * c1 * s2 - a[1] * s1 * s2 - math.cos(q[4])) < 1e-9  # (5)
        theta4 = math.atan2(-(a[0] * s1 - a[1] * c1) / s5,
                            -(a[2] * s2 + a[0] * c1 * c2 + a[1] * c2 * s1) / s5)       # (4)
        theta6 = math.atan2((o[0] * c1 * s2 - o[2] * c2 + o[1] * s1 * s2) / s5,
                            (-n[0] * c1 * s2 + n[2] * c2 - n[1] * s1 * s2) / s5)       # (6)
        assert abs(_wrap(theta4 - q[3])) < 1e-8 and abs(_wrap(theta6 - q[5])) < 1e-8
    assert printed_atan2_order_wrong > 190


def test_ik_singular_wrist(robot):
    k = [kk for kk in range(-2, 3)
         if robot.lower[4] <= kk * math.pi <= robot.upper[4]]
    assert k, "no singular theta5 within limits"
    q = np.array([0.3, 1.6, 3.0, 0.7, k[0] * math.pi, -0.4])
    T = robot.fk(q)
    sols = robot.ik(T, q_ref=q, numerical_fallback=False)
    assert sols
    for s in sols:
        assert robot.in_limits(s) and np.max(np.abs(robot.fk(s) - T)) <= 1e-9


def test_ik_unreachable_and_numerical_fallback(robot):
    far = pose_matrix((50.0, 0.0, 0.0), (0.0, 0.0, 0.0))
    assert robot.ik(far, numerical_fallback=False) == []
    assert robot.ik_numerical(far, 0.5 * (robot.lower + robot.upper)) is None
    rng = np.random.default_rng(6)
    for q in robot.random_configuration(rng, 5):
        q = np.clip(q, robot.lower + 0.2, robot.upper - 0.2)
        T = robot.fk(q)
        s = robot.ik_numerical(T, q + rng.uniform(-0.05, 0.05, 6))
        assert s is not None and robot.in_limits(s)
        assert np.max(np.abs(robot.fk(s) - T)) <= 1e-9


def test_ik_handles_dh_offsets(problem):
    """Non-zero theta offsets (also theta3 of the prismatic joint) and a d3 offset."""
    spec = problem.robot
    offsets = (0.3, -0.2, 0.1, 0.5, math.pi, -0.4)
    dh = tuple(dataclasses.replace(r, theta=t) for r, t in zip(spec.dh, offsets, strict=True))
    dh = dh[:2] + (dataclasses.replace(dh[2], d=0.1),) + dh[3:]
    r = Robot(dataclasses.replace(spec, dh=dh), problem.pipe)
    rng = np.random.default_rng(7)
    for q in r.random_configuration(rng, 200):
        T = r.fk(q)
        sols = r.ik(T, numerical_fallback=False)
        assert sols and all(np.max(np.abs(r.fk(s) - T)) <= 1e-9 for s in sols)


def test_structure_check_names_the_row(problem):
    dh = list(problem.robot.dh)
    dh[4] = dataclasses.replace(dh[4], alpha=math.radians(90))
    with pytest.raises(ValueError, match=r"robot\.dh\[4\]"):
        Robot(dataclasses.replace(problem.robot, dh=tuple(dh)))


@pytest.mark.parametrize("name", ["home", "a1", "c1", "f", "d", "e"])
def test_key_pose_has_ik_solution_within_limits(robot, problem, name):
    kp = problem.task.key_poses[name]
    T = robot.key_pose_transform(kp)
    sols = robot.ik(T)
    if not sols:
        # the closed form without limits, to say which joint is in the way
        wide = dataclasses.replace(problem.robot, joints=tuple(
            dataclasses.replace(j, lower=-math.pi, upper=math.pi - 1e-9)
            if j.joint_type == "revolute" else dataclasses.replace(j, lower=0.0, upper=10.0)
            for j in problem.robot.joints))
        free = [[round(float(v), 1) for v in np.degrees(s[[0, 1, 3, 4, 5]])]
                + [round(float(s[2]), 4)] for s in Robot(wide).ik(T, numerical_fallback=False)]
        pytest.fail(f"key pose {name!r} unreachable within limits; without limits "
                    f"[q1 q2 q4 q5 q6 deg, d3 m] = {free}")
    for s in sols:
        assert robot.in_limits(s) and np.max(np.abs(robot.fk(s) - T)) <= 1e-9


# -- limits, orientation helpers ----------------------------------------------------------
def test_load_derating(robot, problem):
    v0, a0 = problem.robot.max_velocity, problem.robot.max_acceleration
    np.testing.assert_allclose(robot.velocity_limits(0.0), v0)
    m, m_max = problem.pipe.mass, problem.robot.payload_capacity
    np.testing.assert_allclose(robot.velocity_limits(m), v0 * (1 - m / m_max))
    np.testing.assert_allclose(robot.acceleration_limits(m), a0 * (1 - m / m_max))
    np.testing.assert_allclose(robot.velocity_limits(200.0), 0.75 * v0)   # 200 of 800 kg
    for bad in (m_max, m_max + 1.0, -1.0):
        with pytest.raises(ValueError, match=re.escape("eq (22)")):
            robot.velocity_limits(bad)


def test_pipe_level_rotation_matches_rpy_convention():
    for phi in np.linspace(-math.pi, math.pi, 13):
        np.testing.assert_allclose(pipe_level_rotation(phi), pin.rpy.rpyToMatrix(phi, 0, 0),
                                   atol=1e-15)
        np.testing.assert_allclose(pipe_level_rotation(phi, (0, 2, 0)),
                                   pin.rpy.rpyToMatrix(phi, 0, math.pi / 2), atol=1e-15)
    np.testing.assert_allclose(pipe_level_rotation(math.pi)[:, 2], [0, 0, -1], atol=1e-15)
    np.testing.assert_allclose(pipe_level_rotation(-math.pi / 2)[:, 2], [0, 1, 0], atol=1e-15)
    np.testing.assert_allclose(pipe_level_rotation(0.4)[:, 0], [1, 0, 0], atol=1e-15)
    with pytest.raises(ValueError):
        pipe_level_rotation(0.0, (0, 0, 1))


def test_wrist_for_orientation_holds_the_pipe_level(robot):
    rng = np.random.default_rng(8)
    found = 0
    for _ in range(200):
        q123 = rng.uniform(robot.lower[:3], robot.upper[:3])
        R = pipe_level_rotation(rng.uniform(-math.pi, math.pi))
        for w in robot.wrist_for_orientation(q123, R):
            q = np.concatenate([q123, w])
            assert robot.in_limits(q)
            np.testing.assert_allclose(robot.fk(q)[:3, :3], R, atol=1e-9)
            found += 1
    assert found > 100


# -- Jacobians, control points, reach bounds ----------------------------------------------
def _world_point(robot, q, body, p):
    F = robot.joint_frames(q)[robot.body_joint(body) - 1]
    return (F @ robot.body_placement(body) @ np.append(p, 1.0))[:3]


def test_point_jacobian_matches_finite_differences(robot):
    rng = np.random.default_rng(9)
    q = robot.random_configuration(rng)
    h = 1e-6
    for body in robot.geometry_names:
        p = rng.uniform(-0.3, 0.3, 3)
        J = robot.point_jacobian(q, body, p)
        fd = np.column_stack([(_world_point(robot, q + h * e, body, p)
                               - _world_point(robot, q - h * e, body, p)) / (2 * h)
                              for e in np.eye(6)])
        np.testing.assert_allclose(J, fd, atol=1e-6)
    # a joint name: local point in DH frame {i}
    Jj = robot.point_jacobian(q, "j3", np.zeros(3))
    np.testing.assert_allclose(Jj, robot.point_jacobian(q, "wrist", np.zeros(3)), atol=1e-12)


def test_control_points(robot):
    rng = np.random.default_rng(10)
    q = robot.random_configuration(rng)
    for attached in (False, True):
        pts, lst = robot.control_points(q, attached)
        assert len(pts) == len(lst) and (("pipe" in {b for b, _ in lst}) == attached)
        for x, (b, p) in zip(pts, lst, strict=True):
            np.testing.assert_allclose(x, _world_point(robot, q, b, p), atol=1e-12)
        P, J = robot.control_point_jacobians(q, attached)
        np.testing.assert_allclose(P, pts, atol=1e-12)
        for Ji, (b, p) in zip(J, lst, strict=True):
            np.testing.assert_allclose(Ji, robot.point_jacobian(q, b, p), atol=1e-12)
    _, lst = robot.control_points(q, True)
    tcp = robot.fk(q)
    ends = [_world_point(robot, q, b, p) for b, p in lst if b == "pipe"]
    np.testing.assert_allclose(np.linalg.norm(ends[0] - ends[-1]), robot.pipe.length)
    np.testing.assert_allclose(0.5 * (ends[0] + ends[-1]), tcp[:3, 3], atol=1e-12)


def _surface_points(robot, name, rng, n=200):
    """Random points on the surface of a body's coal shape, in the body's frame."""
    gm = robot.collision_model
    shape = gm.geometryObjects[gm.getGeometryId(name)].geometry
    u = rng.normal(size=(n, 3))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    if isinstance(shape, coal.Sphere):
        return shape.radius * u
    if isinstance(shape, coal.Box):
        return rng.choice([-1.0, 1.0], size=(n, 3)) * shape.halfSide
    z = rng.uniform(-shape.halfLength, shape.halfLength, n)
    if isinstance(shape, coal.Capsule):
        return np.column_stack([np.zeros(n), np.zeros(n), z]) + shape.radius * u
    ang = rng.uniform(0, 2 * math.pi, n)
    z[::2] = np.sign(z[::2]) * shape.halfLength          # rims of the caps too
    return np.column_stack([shape.radius * np.cos(ang), shape.radius * np.sin(ang), z])


def test_reach_bounds_bound_the_distance_from_each_axis(robot):
    """R_i >= distance of every distal body point from joint i's axis, in any configuration."""
    rng = np.random.default_rng(11)
    for name in robot.geometry_names:
        R = robot.reach_bounds(body=name)
        pts_local = _surface_points(robot, name, rng)
        j = robot.body_joint(name)
        for q in robot.random_configuration(rng, 20):
            F = robot.joint_frames(q)
            P = (F[j - 1] @ robot.body_placement(name)
                 @ np.column_stack([pts_local, np.ones(len(pts_local))]).T).T[:, :3]
            for i in range(6):
                if i + 1 > j:
                    assert R[i] == 0.0
                elif robot.joint_types[i] == "prismatic":
                    assert R[i] == 1.0
                else:
                    o, z = F[i][:3, 3], F[i][:3, 2]
                    rel = P - o
                    dist = np.linalg.norm(rel - np.outer(rel @ z, z), axis=1)
                    assert dist.max() <= R[i] + 1e-12, (name, i, dist.max(), R[i])
    np.testing.assert_array_equal(robot.reach_bounds(True),
                                  np.max([robot.reach_bounds(body=n)
                                          for n in robot.geometry_names], axis=0))
    assert np.all(robot.reach_bounds(False) <= robot.reach_bounds(True))


def test_displacement_bound_holds_for_straight_joint_segments(robot):
    rng = np.random.default_rng(12)
    for name in robot.geometry_names:
        pts_local = _surface_points(robot, name, rng, 50)
        for _ in range(20):
            qa = robot.random_configuration(rng)
            step = rng.uniform(-1, 1, 6) * rng.choice([1e-3, 0.05, 0.5])
            qb = np.clip(qa + step, robot.lower, robot.upper)
            moved = max(np.linalg.norm(_world_point(robot, qb, name, p)
                                       - _world_point(robot, qa, name, p)) for p in pts_local)
            assert moved <= robot.displacement_bound(qa, qb, body=name) + 1e-12
            assert robot.displacement_bound(qa, qb, body=name) <= robot.displacement_bound(
                qa, qb, pipe_attached=True)


# -- collision geometry and self-collision pairs -----------------------------------------
def _placements(robot, q):
    gd = pin.GeometryData(robot.collision_model)
    data = robot.model.createData()
    pin.updateGeometryPlacements(robot.model, data, robot.collision_model, gd, q)
    return gd


def _distance(robot, gd, a, b):
    gm = robot.collision_model
    ia, ib = gm.getGeometryId(a), gm.getGeometryId(b)
    return coal.distance(gm.geometryObjects[ia].geometry, gd.oMg[ia],
                         gm.geometryObjects[ib].geometry, gd.oMg[ib],
                         coal.DistanceRequest(), coal.DistanceResult())


def test_collision_bodies_sit_where_documented(robot, problem):
    g = problem.robot.geometry
    rng = np.random.default_rng(13)
    assert robot.geometry_names == ("column", "outer_boom", "inner_boom", "wrist", "gripper",
                                    "pipe")
    assert [robot.body_joint(n) for n in robot.geometry_names] == [1, 2, 3, 3, 6, 6]
    gm = robot.collision_model
    for q in robot.random_configuration(rng, 10):
        gd, F, T = _placements(robot, q), robot.joint_frames(q), robot.fk(q)
        M = {n: gd.oMg[gm.getGeometryId(n)] for n in robot.geometry_names}
        col = M["column"]
        deck = problem.robot.mount_xyz[2]
        np.testing.assert_allclose(col.translation[2], deck + 0.5 * (0.01 + problem.robot.dh[0].d))
        np.testing.assert_allclose(col.rotation[:, 2], [0, 0, 1], atol=1e-12)
        # outer boom: from the telescope axis at the shoulder, along the boom, outwards
        start = F[1][:3, 3] + problem.robot.dh[2].a * F[1][:3, 0]
        axis = F[2][:3, 2]
        np.testing.assert_allclose(M["outer_boom"].rotation[:, 2], axis, atol=1e-12)
        np.testing.assert_allclose(M["outer_boom"].translation,
                                   start + 0.5 * g.outer_boom_length * axis, atol=1e-12)
        wc = robot.wrist_center(q)
        np.testing.assert_allclose(M["inner_boom"].translation + 0.5 * g.inner_boom_length * axis,
                                   wc - g.inner_boom_gap * axis, atol=1e-12)
        np.testing.assert_allclose(M["wrist"].translation, wc, atol=1e-12)
        np.testing.assert_allclose(M["gripper"].translation,
                                   F[5][:3, 3] + 0.5 * g.gripper_size[2] * F[5][:3, 2], atol=1e-12)
        np.testing.assert_allclose(M["gripper"].rotation, F[5][:3, :3], atol=1e-12)
        np.testing.assert_allclose(M["pipe"].translation, T[:3, 3], atol=1e-12)
        np.testing.assert_allclose(M["pipe"].rotation[:, 2], T[:3, 0], atol=1e-12)
    pipe = gm.geometryObjects[gm.getGeometryId("pipe")].geometry
    assert pipe.radius == pytest.approx(0.075) and 2 * pipe.halfLength == pytest.approx(4.0)


def test_self_collision_pairs(robot):
    assert robot.self_collision_pairs(False) == [("outer_boom", "gripper")]
    assert robot.self_collision_pairs(True) == [
        ("outer_boom", "gripper"), ("column", "pipe"), ("outer_boom", "pipe"),
        ("inner_boom", "pipe")]
    rng = np.random.default_rng(14)
    Q = robot.random_configuration(rng, 300)
    gds = [_placements(robot, q) for q in Q]
    for a, b in robot.self_collision_pairs(True):
        assert robot.body_joint(a) != robot.body_joint(b)
        d = np.array([_distance(robot, gd, a, b) for gd in gds])
        assert (d > 0).sum() > 100, (a, b)           # not touching by construction
        if a != "column":
            assert (d <= 0).any(), (a, b, d.min())   # and they do meet
    # column - pipe meet too: boom pitched down to 40 deg, telescope retracted, wrist bent
    # 90 deg so that the pipe runs back along the boom past the column
    hits = [_distance(robot, _placements(robot, np.array([0.0, math.radians(40),
                                                          robot.lower[2], t4, t5, t6])),
                      "column", "pipe")
            for t4 in np.linspace(-math.pi, math.pi, 9)[:-1]
            for t5 in (math.pi / 2, -math.pi / 2) if robot.lower[4] <= t5 <= robot.upper[4]
            for t6 in np.linspace(-math.pi, math.pi, 9)[:-1]]
    assert min(hits) < 0


def test_left_out_pairs_are_rigid_or_touch_by_construction(robot, problem):
    rng = np.random.default_rng(15)
    Q = robot.random_configuration(rng, 50)
    gds = [_placements(robot, q) for q in Q]
    for a, b in (("inner_boom", "wrist"), ("gripper", "pipe"), ("wrist", "gripper"),
                 ("wrist", "pipe")):
        d = [_distance(robot, gd, a, b) for gd in gds]
        assert np.ptp(d) < 1e-9, (a, b)
    for a, b in (("column", "outer_boom"), ("outer_boom", "inner_boom")):
        assert all(_distance(robot, gd, a, b) < 0 for gd in gds), (a, b)
    retracted = Q.copy()
    retracted[:, 2] = robot.lower[2]
    for a, b in (("column", "inner_boom"), ("outer_boom", "wrist")):
        assert all(_distance(robot, _placements(robot, q), a, b) < 0 for q in retracted)
    # inner boom - gripper: overlap at the grasp c1 (wrist bent ~85 deg)
    sols = robot.ik(robot.key_pose_transform(problem.task.key_poses["c1"]))
    assert sols and all(_distance(robot, _placements(robot, s), "inner_boom", "gripper") < 0
                        for s in sols)
    # column - wrist / gripper: proven apart, and indeed apart
    for gd in gds:
        assert _distance(robot, gd, "column", "wrist") > 0
        assert _distance(robot, gd, "column", "gripper") > 0


def test_key_poses_free_of_self_collision(robot, problem):
    for name, kp in problem.task.key_poses.items():
        for s in robot.ik(robot.key_pose_transform(kp)):
            gd = _placements(robot, s)
            for a, b in robot.self_collision_pairs(True):
                assert _distance(robot, gd, a, b) > 0, (name, a, b)
