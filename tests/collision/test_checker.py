"""Collision checking of the real roadway arm: states, clearance, swept motions, OMPL."""

from __future__ import annotations

import math

import coal
import numpy as np
import pinocchio as pin
import pytest
from ompl import base as ob

from asdtrrt_ompl.collision.checker import CollisionChecker
from asdtrrt_ompl.collision.grids import GridCache
from asdtrrt_ompl.collision.shapes import sphere_cover
from asdtrrt_ompl.model.kinematics import pose_matrix
from asdtrrt_ompl.model.robot import Robot
from asdtrrt_ompl.model.scene import GRASP_PIPE, Scene, SceneObject
from asdtrrt_ompl.model.scene_io import export_scene, load_exported_scene
from asdtrrt_ompl.ompl_bridge.arm import ArmValidityChecker, SweptMotionValidator, setup_space

DEG = math.pi / 180


@pytest.fixture(scope="module")
def problem(roadway_problem):
    return roadway_problem


@pytest.fixture(scope="module")
def robot(problem):
    return Robot(problem.robot, problem.pipe)


@pytest.fixture(scope="module")
def scene(problem):
    return Scene.from_spec(problem.scene, problem.pipe)


@pytest.fixture(scope="module")
def free_checker(robot, scene):
    return CollisionChecker(robot, scene, pipe_attached=False)


@pytest.fixture(scope="module")
def pipe_checker(robot, scene):
    return CollisionChecker(robot, scene, pipe_attached=True)


def ik_first(robot, xyz, rpy_deg, checker=None):
    """First IK solution of a TCP pose (the first valid one if a checker is given)."""
    sols = robot.ik(pose_matrix(xyz, [a * DEG for a in rpy_deg]))
    assert sols, f"no IK solution for {xyz} {rpy_deg}"
    if checker is not None:
        sols = [q for q in sols if checker.is_valid(q)] or sols
    return np.asarray(sols[0])


def key_q(problem, robot, name, checker):
    sols = robot.ik(robot.key_pose_transform(problem.task.key_poses[name]))
    assert sols, f"key pose {name} unreachable"
    valid = [q for q in sols if checker.is_valid(q)]
    assert valid, f"key pose {name}: every IK branch collides"
    return np.asarray(valid[0])


# -- states ---------------------------------------------------------------------------------
@pytest.mark.parametrize("name", ["a1", "c1"])
def test_grasp_key_poses_are_free(problem, robot, free_checker, pipe_checker, name):
    q = key_q(problem, robot, name, free_checker)
    assert free_checker.is_valid(q)
    assert free_checker.clearance(q) > free_checker.tolerance
    # At c1 the attached pipe lies where the grasp pipe was: 5 mm above the bin floor.
    assert pipe_checker.is_valid(q)
    assert pipe_checker.clearance(q) > pipe_checker.tolerance


def test_gripper_in_the_bin_floor_collides(problem, robot, free_checker):
    c1 = problem.task.key_poses["c1"]
    x, y, _ = c1.tcp_xyz
    # 150 mm of gripper below the TCP clamps into the 50 mm bin floor at z = 1.0 .. 1.05 m.
    q = ik_first(robot, (x, y, 0.95), (180, 0, 0))
    assert robot.in_limits(q)
    assert not free_checker.is_valid(q)
    assert free_checker.clearance(q) <= 0.0
    d = free_checker.distances(q)["gripper"]
    assert d.distance < 0.0


def test_gripper_just_above_the_grasp_pipe(problem, robot, free_checker):
    q = key_q(problem, robot, "c1", free_checker)
    d = free_checker.distances(q)
    assert d["gripper"].obstacle == GRASP_PIPE
    assert d["gripper"].distance == pytest.approx(0.010, abs=1e-6)
    assert np.linalg.norm(d["gripper"].point_body - d["gripper"].point_obstacle) == \
        pytest.approx(0.010, abs=1e-6)


def test_collisions_that_exist_only_with_the_pipe(robot, free_checker, pipe_checker):
    # Pipe along the roadway just under the ventilation duct (gripper below the pipe):
    # the pipe alone touches the duct.
    q = ik_first(robot, (2.9, 0.8, 3.85), (0, 0, 0))
    assert free_checker.is_valid(q)
    assert not pipe_checker.is_valid(q)
    d = pipe_checker.distances(q)
    assert d["pipe"].obstacle == "ventilation_duct" and d["pipe"].distance < 0
    assert all(v.distance > 0 for k, v in d.items() if k != "pipe")
    # Pipe across the roadway: into the +y wall and through the booms (pipe vs arm).
    q = ik_first(robot, (2.9, 1.5, 2.5), (180, 0, 90))
    assert free_checker.is_valid(q)
    assert not pipe_checker.is_valid(q)
    d = pipe_checker.distances(q)
    assert d["inner_boom"].obstacle == "pipe" and d["inner_boom"].distance < 0


def test_attached_pipe_replaces_the_grasp_pipe(free_checker, pipe_checker):
    assert GRASP_PIPE in [o.name for o in free_checker.scene_objects]
    assert GRASP_PIPE not in [o.name for o in pipe_checker.scene_objects]
    assert "pipe" not in free_checker.body_names and "pipe" in pipe_checker.body_names
    assert ("gripper", "pipe") not in pipe_checker.self_pairs
    assert ("pipe", "gripper") not in pipe_checker.self_pairs
    assert any("pipe" in p for p in pipe_checker.self_pairs)


def test_joint_limits_make_a_state_invalid(robot, free_checker):
    q = ik_first(robot, (2.9, 1.5, 2.0), (180, 0, 0), free_checker)
    assert free_checker.is_valid(q)
    q_out = q.copy()
    q_out[2] = robot.upper[2] + 0.01
    assert not free_checker.is_valid(q_out)


def _brute_force_collides(robot, scene, checker, q) -> bool:
    """Pairwise coal collisions over every pair the checker should test."""
    model, data = robot.model, robot.model.createData()
    gm = robot.collision_model
    gd = gm.createData()
    names = [o.name for o in gm.geometryObjects if o.name in checker.body_names]
    statics = [(o.name, o.geometry, coal.Transform3s(o.placement.rotation,
                                                     o.placement.translation))
               for o in checker.scene_objects]
    statics.append(("point_cloud", scene.octree, coal.Transform3s()))
    pin.updateGeometryPlacements(model, data, gm, gd, q)
    tf = {o.name: coal.Transform3s(gd.oMg[i].rotation, gd.oMg[i].translation)
          for i, o in enumerate(gm.geometryObjects)}
    geo = {o.name: o.geometry for o in gm.geometryObjects}
    for n in names:
        if n == "column":
            continue              # turns about its own axis: checked once (see the checker)
        for _, g, t in statics:
            r = coal.CollisionResult()
            coal.collide(geo[n], tf[n], g, t, coal.CollisionRequest(), r)
            if r.isCollision():
                return True
    for a, b in checker.self_pairs:
        r = coal.CollisionResult()
        coal.collide(geo[a], tf[a], geo[b], tf[b], coal.CollisionRequest(), r)
        if r.isCollision():
            return True
    return False


@pytest.fixture(scope="module")
def near_contact(robot, pipe_checker):
    """Configurations a fraction of a millimetre from contact, on both sides of it.

    Bisection (14 halvings, ~0.3 mm of motion) on segments from a valid to an invalid
    random configuration.
    """
    rng = np.random.default_rng(17)
    Q = robot.random_configuration(rng, 400)
    valid = [q for q in Q if pipe_checker.is_valid(q)]
    invalid = [q for q in Q if not pipe_checker.is_valid(q)]
    out = []
    for qa, qb in zip(valid[:30], invalid[:30], strict=False):
        lo, hi = 0.0, 1.0
        for _ in range(14):
            m = 0.5 * (lo + hi)
            if pipe_checker.is_valid(qa + m * (qb - qa)):
                lo = m
            else:
                hi = m
        out.append((qa + lo * (qb - qa), qa + hi * (qb - qa)))
    return out


def test_is_valid_agrees_with_brute_force_coal(robot, scene, pipe_checker, free_checker,
                                               near_contact):
    """The broad-phase check equals pairwise coal collisions over every pair it should test,
    on random configurations and on both sides of the contact boundary.

    Within GJK's tolerance of contact (|signed distance| < 1e-5 m) coal's own call paths
    may disagree (a touching pair: depth 0, distance 0); such states are left out.
    """
    rng = np.random.default_rng(11)
    for checker in (pipe_checker, free_checker):
        for q in robot.random_configuration(rng, 250):
            assert checker.is_valid(q) == (not _brute_force_collides(robot, scene, checker, q))
    checked = 0
    for q_free, q_hit in near_contact:
        for q, free in ((q_free, True), (q_hit, False)):
            assert pipe_checker.is_valid(q) == free
            if abs(pipe_checker.clearance(q)) < 1e-5:
                continue
            checked += 1
            assert _brute_force_collides(robot, scene, pipe_checker, q) == (not free)
    assert checked >= len(near_contact)


def _brute_force_clearance(checker, q) -> float:
    """Every pair measured: coal for primitives and self pairs, every sphere for the cloud."""
    st = checker.bound_state(np.asarray(q, dtype=float))
    gm, gd = checker.geometry_model, checker.geometry_data
    best = math.inf
    for pid in range(len(gm.collisionPairs)):
        if gm.geometryObjects[gm.collisionPairs[pid].second].name == "point_cloud":
            continue
        pin.computeDistance(gm, gd, pid)
        best = min(best, gd.distanceResults[pid].min_distance)
    sel = np.flatnonzero(np.isfinite(checker.bounds.sphere_mask[:, 1]))
    best = min(best, checker.bounds.cloud_query(st.centres, sel, math.inf)[0])
    return best


def test_clearance_is_the_brute_force_minimum(robot, pipe_checker, free_checker,
                                              near_contact):
    rng = np.random.default_rng(23)
    qs = list(robot.random_configuration(rng, 120)) + [q for q, _ in near_contact[:10]]
    for checker in (pipe_checker, free_checker):
        for q in qs:
            c = checker.clearance(q)
            ref = _brute_force_clearance(checker, q)
            if ref > 0:               # GJK's tolerance (warm starts differ between calls)
                assert c == pytest.approx(ref, abs=1e-5)
            else:
                assert c <= 0.0


def test_cheap_bounds_are_below_the_exact_distances(robot, pipe_checker, near_contact):
    """Grid bounds (primitives, cloud) and sphere-obstacle bounds never exceed coal's
    distances (checked where positive: that is where the checker relies on them)."""
    ch = pipe_checker
    bd = ch.bounds
    gm, gd = ch.geometry_model, ch.geometry_data
    rng = np.random.default_rng(29)
    qs = list(robot.random_configuration(rng, 150)) + [q for q, _ in near_contact]
    for q in qs:
        st = ch.bound_state(np.asarray(q, dtype=float))
        W, L = st.centres, st.body
        for a in range(len(bd.cover.active)):
            items = bd.act_env[a]
            s0, s1 = bd.cover.starts[a], bd.cover.ends[a]
            lb = bd.sphere_obstacle_lb(W[s0:s1], bd.cover.rho[s0:s1]).min(axis=0)
            lb = lb[bd.pair_col[items]]
            exact = []
            for k in items.tolist():
                pid = len(ch.self_pairs) + k
                pin.computeDistance(gm, gd, pid)
                exact.append(gd.distanceResults[pid].min_distance)
            exact = np.array(exact)
            pos = lb > 0
            assert np.all(lb[pos] <= exact[pos] + 1e-7)
            if L[a, 0] > 0:
                assert L[a, 0] <= exact.min() + 1e-7
            if bd.act_cloud[a] and L[a, 1] > 0:
                cloud, _ = bd.cloud_query(W, np.arange(s0, s1), math.inf)
                assert L[a, 1] <= cloud + 1e-9


def test_clearance_and_distances_are_lower_bounds_consistent_with_validity(robot,
                                                                          pipe_checker):
    rng = np.random.default_rng(5)
    seen_free = 0
    for q in robot.random_configuration(rng, 300):
        c = pipe_checker.clearance(q)
        if not pipe_checker.is_valid(q):
            assert c <= 0.0
            continue
        seen_free += 1
        d = pipe_checker.distances(q)
        assert min(v.distance for v in d.values()) == pytest.approx(c, abs=1e-6)  # GJK tol
    assert seen_free > 5


def test_sphere_covers_contain_their_shapes():
    rng = np.random.default_rng(2)
    for shape in (coal.Cylinder(0.075, 4.0), coal.Capsule(0.11, 2.25), coal.Sphere(0.15),
                  coal.Box(0.4, 0.2, 0.215)):
        centres, radii = sphere_cover(shape, 0.005)
        if isinstance(shape, coal.Box):
            p = rng.uniform(-1, 1, (4000, 3)) * np.array(shape.halfSide)
        elif isinstance(shape, coal.Sphere):
            p = rng.normal(size=(4000, 3))
            p *= shape.radius * rng.random((4000, 1)) ** (1 / 3) / np.linalg.norm(p, axis=1,
                                                                                   keepdims=True)
        else:
            r, hl = shape.radius, shape.halfLength
            ang = rng.uniform(0, 2 * np.pi, 4000)
            rad = r * np.sqrt(rng.random(4000))
            p = np.c_[rad * np.cos(ang), rad * np.sin(ang), rng.uniform(-hl, hl, 4000)]
            p[:8, 2] = [hl, -hl, hl, -hl, hl, -hl, hl, -hl]          # end-face rims
            p[:8, 0], p[:8, 1] = r, 0.0
            if isinstance(shape, coal.Capsule):
                # The hemispherical caps, their poles included.
                u = rng.normal(size=(1000, 3))
                u *= r * rng.random((1000, 1)) ** (1 / 3) / np.linalg.norm(u, axis=1,
                                                                          keepdims=True)
                u[:, 2] = np.abs(u[:, 2]) * np.where(np.arange(1000) % 2, 1.0, -1.0)
                u[:2] = [[0, 0, r], [0, 0, -r]]
                p = np.r_[p, u + np.c_[np.zeros(1000), np.zeros(1000),
                                       np.sign(u[:, 2]) * hl]]
        inside = np.linalg.norm(p[:, None, :] - centres[None], axis=2) <= radii + 1e-12
        assert inside.any(axis=1).all()


def test_point_cloud_bound_is_below_coal_octree_distance_for_every_body(robot, scene,
                                                                        pipe_checker):
    """The cloud bound of every body (the booms' capsule caps included) is below coal's
    exact OcTree distance."""
    model, data = robot.model, robot.model.createData()
    gm = robot.collision_model
    gd = gm.createData()
    rng = np.random.default_rng(31)
    qs = [q for q in robot.random_configuration(rng, 60) if pipe_checker.is_valid(q)][:8]
    for q in qs:
        d = pipe_checker.distances(q)
        st = pipe_checker.bound_state(q)
        bd = pipe_checker.bounds
        pin.updateGeometryPlacements(model, data, gm, gd, q)
        for a, b in enumerate(bd.cover.active.tolist()):
            name = pipe_checker.body_names[b]
            i = gm.getGeometryId(name)
            res = coal.DistanceResult()
            coal.distance(gm.geometryObjects[i].geometry,
                          coal.Transform3s(gd.oMg[i].rotation, gd.oMg[i].translation),
                          scene.octree, coal.Transform3s(), coal.DistanceRequest(), res)
            s0, s1 = bd.cover.starts[a], bd.cover.ends[a]
            cloud, _ = bd.cloud_query(st.centres, np.arange(s0, s1), math.inf)
            assert cloud <= res.min_distance + 1e-9
            assert st.body[a, 1] <= cloud + 1e-9
            assert d[name].distance <= res.min_distance + 1e-9


def test_point_cloud_bound_is_below_coal_octree_distance(robot, scene, pipe_checker):
    """Spot-check the KD-tree / grid bound against coal's (slow, exact) OcTree distance."""
    q = ik_first(robot, (2.4, 2.4, 2.25), (-90, 0, 0), pipe_checker)
    d = pipe_checker.distances(q)
    model, data = robot.model, robot.model.createData()
    gm = robot.collision_model
    gd = gm.createData()
    pin.updateGeometryPlacements(model, data, gm, gd, q)
    for i, o in enumerate(gm.geometryObjects):
        if o.name not in ("pipe", "gripper"):
            continue
        res = coal.DistanceResult()
        coal.distance(o.geometry, coal.Transform3s(gd.oMg[i].rotation, gd.oMg[i].translation),
                      scene.octree, coal.Transform3s(), coal.DistanceRequest(), res)
        assert d[o.name].distance <= res.min_distance + 1e-9
        # ... and not uselessly loose: within the leaf half diagonal + the cover's slack.
        if d[o.name].obstacle == "point_cloud":
            slack = 0.5 * math.sqrt(3) * scene.resolution + (0.005 if o.name == "pipe" else 0.04)
            assert res.min_distance - d[o.name].distance < slack


def test_export_gives_identical_collision_answers(robot, scene, tmp_path):
    export_scene(scene, tmp_path)
    rebuilt = load_exported_scene(tmp_path)
    a = CollisionChecker(robot, scene, pipe_attached=True)
    b = CollisionChecker(robot, rebuilt, pipe_attached=True)
    rng = np.random.default_rng(8)
    for q in robot.random_configuration(rng, 150):
        assert a.is_valid(q) == b.is_valid(q)
    for q in robot.random_configuration(rng, 20):
        assert a.clearance(q) == pytest.approx(b.clearance(q), abs=1e-12)


def test_grid_cache_keys_by_scene_content_and_drops_the_oldest():
    cache = GridCache(size=2)
    built = []

    def grids(*objs):
        return cache.get(objs, np.zeros((0, 3)), 0.05, lambda: built.append(objs) or objs)

    def box(name, x):
        return SceneObject(name, "box", (0.1, 0.1, 0.1), (x, 0.0, 0.0))

    first = grids(box("a", 0.0))
    assert grids(box("a", 0.0)) is first          # equal content, other objects: shared
    grids(box("a", 1.0))                          # moved: a new scene
    grids(box("b", 0.0))                          # renamed: a new scene
    assert len(cache) == 2 and len(built) == 3
    assert grids(box("a", 0.0)) is not first      # the oldest was dropped: built again
    assert len(built) == 4


def test_checkers_of_one_scene_share_the_distance_grids(robot, scene):
    one = CollisionChecker(robot, scene, pipe_attached=False)
    two = CollisionChecker(robot, scene, pipe_attached=False)
    assert two.bounds.grids is one.bounds.grids
    assert not two.bounds.grids.values.flags.writeable


def test_counters(robot, scene):
    ch = CollisionChecker(robot, scene, pipe_attached=False)
    q = ik_first(robot, (2.9, 1.5, 2.0), (180, 0, 0), ch)
    ch.is_valid(q)
    ch.clearance(q)
    ch.check_motion(q, q + 0.01)
    assert ch.n_state_checks >= 2 and ch.n_distance_calls >= 2 and ch.n_motion_checks == 1
    ch.reset_counters()
    assert (ch.n_state_checks, ch.n_distance_calls, ch.n_motion_checks) == (0, 0, 0)


# -- swept motions --------------------------------------------------------------------------
def _pipe_end(robot, q, sign=1.0):
    model, data = robot.model, robot.model.createData()
    gm = robot.collision_model
    gd = gm.createData()
    pin.updateGeometryPlacements(model, data, gm, gd, q)
    i = gm.getGeometryId("pipe")
    half = 0.5 * robot.pipe.length
    return gd.oMg[i].act(np.array([0.0, 0.0, sign * half]))


@pytest.fixture(scope="module")
def rod_case(problem, robot, scene):
    """A wrist turn whose pipe end sweeps across a 20 mm rod between OMPL's samples."""
    free = CollisionChecker(robot, scene, pipe_attached=True)
    # TCP 2.3 m up: the pipe (along x) clears the drill mast (top at 2.0 m) and the fan.
    q_a = ik_first(robot, (2.9, 1.5, 2.3), (180, 0, 0), free)
    q_b = q_a.copy()
    q_b[5] += 0.35                         # turn the pipe about the vertical: ends move 0.7 m
    assert free.is_valid(q_a) and free.is_valid(q_b)
    space, si = setup_space(free, robot)
    s1, s2 = si.allocState(), si.allocState()
    for i in range(6):
        s1[i], s2[i] = float(q_a[i]), float(q_b[i])
    nd = space.validSegmentCount(s1, s2)
    assert si.getStateValidityCheckingResolution() == pytest.approx(0.01)
    t_rod = 0.5 / nd                        # halfway between the first two samples
    end = _pipe_end(robot, q_a + t_rod * (q_b - q_a))
    rod = SceneObject("rod", "cylinder", (0.010, 0.4), tuple(end))   # vertical, 20 mm thick
    rodded = Scene.build(list(scene.objects) + [rod], scene.points, scene.resolution)
    checker = CollisionChecker(robot, rodded, pipe_attached=True)
    samples = [q_a + (j / nd) * (q_b - q_a) for j in range(nd + 1)]
    assert all(checker.is_valid(q) for q in samples)           # every sample misses the rod
    assert not checker.is_valid(q_a + t_rod * (q_b - q_a))     # the motion does not
    return free, checker, q_a, q_b


def _si_with(robot, checker, swept):
    space = ob.RealVectorStateSpace(6)
    bounds = ob.RealVectorBounds(6)
    for i in range(6):
        bounds.setLow(i, float(robot.lower[i]))
        bounds.setHigh(i, float(robot.upper[i]))
    space.setBounds(bounds)
    si = ob.SpaceInformation(space)
    vc = ArmValidityChecker(si, checker)
    si.setStateValidityChecker(vc)
    keep = [vc]
    if swept:
        mv = SweptMotionValidator(si, checker)
        si.setMotionValidator(mv)
        keep.append(mv)
    si.setup()
    return si, keep


def _check(si, q_a, q_b):
    s1, s2 = si.allocState(), si.allocState()
    for i in range(6):
        s1[i], s2[i] = float(q_a[i]), float(q_b[i])
    return si.checkMotion(s1, s2)


def test_thin_rod_missed_by_ompl_default_caught_by_swept(robot, rod_case):
    free, checker, q_a, q_b = rod_case
    si_default, keep1 = _si_with(robot, checker, swept=False)
    assert si_default.getStateValidityCheckingResolution() == pytest.approx(0.01)
    assert _check(si_default, q_a, q_b) is True                # OMPL's discrete check: missed
    si_swept, keep2 = _si_with(robot, checker, swept=True)
    assert _check(si_swept, q_a, q_b) is False                 # certified: caught
    # Without the rod the same motion is genuinely free and the swept validator accepts it.
    si_free, keep3 = _si_with(robot, free, swept=True)
    assert _check(si_free, q_a, q_b) is True
    # The curve form (check_path) catches it too.
    assert checker.check_path(lambda t: q_a + t * (q_b - q_a)) is False
    assert free.check_path(lambda t: q_a + t * (q_b - q_a)) is True


def test_certified_motions_are_free_when_sampled_densely(robot, pipe_checker):
    rng = np.random.default_rng(4)
    starts = [q for q in robot.random_configuration(rng, 3000) if pipe_checker.is_valid(q)]
    accepted = rejected = 0
    for q in starts[:40]:
        step = rng.normal(size=6)
        q2 = np.clip(q + 0.25 * step / np.linalg.norm(step), robot.lower, robot.upper)
        if not pipe_checker.check_motion(q, q2):
            rejected += 1
            continue
        accepted += 1
        for t in np.linspace(0, 1, 101):
            assert pipe_checker.is_valid(q + t * (q2 - q))
    assert accepted > 5


def test_certified_near_contact_motions_are_free_when_sampled_densely(robot, pipe_checker,
                                                                      near_contact):
    """Motions into contact are rejected; chords grazing an obstacle a few millimetres
    away: whatever is certified is free when sampled densely."""
    rng = np.random.default_rng(37)
    accepted = 0
    for q_free, q_hit in near_contact:
        assert not pipe_checker.check_motion(q_free, q_hit)
        # Back off along the approach until the clearance is a few millimetres.
        d = q_free - q_hit
        q_near = q_free + d * (0.03 / max(robot.displacement_bound(q_free, q_hit), 1e-12))
        if not (0.002 < pipe_checker.clearance(q_near) < 0.05):
            continue
        for half in (0.002, 0.005, 0.02):
            step = rng.normal(size=6)
            q1 = np.clip(q_near + half * step / np.linalg.norm(step), robot.lower,
                         robot.upper)
            # From the near-contact configuration, or a chord through it.
            q0 = q_near if half < 0.01 else np.clip(2 * q_near - q1, robot.lower, robot.upper)
            if not pipe_checker.is_valid(q0) or not pipe_checker.is_valid(q1):
                continue
            if pipe_checker.check_motion(q0, q1):
                accepted += 1
                for t in np.linspace(0, 1, 301):
                    assert pipe_checker.is_valid(q0 + t * (q1 - q0))
    assert accepted >= 3


def test_motion_into_an_obstacle_is_rejected(problem, robot, free_checker):
    c1 = problem.task.key_poses["c1"]
    q_free = key_q(problem, robot, "a1", free_checker)
    x, y, _ = c1.tcp_xyz
    q_low = ik_first(robot, (x, y, 0.95), (180, 0, 0))
    assert not free_checker.check_motion(q_free, q_low)
    assert not free_checker.check_motion(q_low, q_free)


def test_lift_from_the_grasp_is_certified(problem, robot, pipe_checker):
    """c1 -> a1 carries the pipe out of the bin with 5 mm initial clearance."""
    q_c1 = key_q(problem, robot, "c1", pipe_checker)
    sols = robot.ik(robot.key_pose_transform(problem.task.key_poses["a1"]), q_ref=q_c1)
    q_a1 = np.asarray(sols[0])
    assert pipe_checker.check_motion(q_c1, q_a1)


def test_reduced_space_mapping_with_interpolate(robot, rod_case):
    """A 1-D planning space (slew angle only) mapped to joints, checked along its curve."""
    free, checker, q_a, q_b = rod_case
    space = ob.RealVectorStateSpace(1)
    b = ob.RealVectorBounds(1)
    b.setLow(0, 0.0)
    b.setHigh(0, 1.0)
    space.setBounds(b)
    si = ob.SpaceInformation(space)

    def to_q(s):
        return q_a + s[0] * (q_b - q_a)

    def interp(s1, s2, t):
        return to_q(s1) + t * (to_q(s2) - to_q(s1))

    for ch, expect in ((checker, False), (free, True)):
        vc = ArmValidityChecker(si, ch, state_to_q=to_q)
        mv = SweptMotionValidator(si, ch, state_to_q=to_q, interpolate=interp)
        si.setStateValidityChecker(vc)
        si.setMotionValidator(mv)
        si.setup()
        s1, s2 = si.allocState(), si.allocState()
        s1[0], s2[0] = 0.0, 1.0
        assert vc.isValid(s1) and vc.isValid(s2)
        assert si.checkMotion(s1, s2) is expect


def test_setup_space(robot, free_checker):
    space, si = setup_space(free_checker, robot)
    assert space.getDimension() == 6
    b = space.getBounds()
    assert [b.low[i] for i in range(6)] == pytest.approx(list(robot.lower))
    assert [b.high[i] for i in range(6)] == pytest.approx(list(robot.upper))
    s = si.allocState()
    q = ik_first(robot, (2.9, 1.5, 2.0), (180, 0, 0), free_checker)
    for i in range(6):
        s[i] = float(q[i])
    assert si.isValid(s)
    assert si.getStateValidityChecker().clearance(s) == pytest.approx(
        free_checker.clearance(q))
