"""Required distances in the checker: coal's security margins, state validity, the swept
certificate, boxes, exempt contacts, the pipe's swing allowance, the invariant column.

Every answer is compared with exact distances from Pinocchio + coal alone (the session's
``independent_distances``), never with the checker's own distance code.
"""

from __future__ import annotations

import math

import coal
import numpy as np
import pinocchio as pin
import pytest

from asdtrrt_ompl.collision.checker import CollisionChecker
from asdtrrt_ompl.collision.nearest import least_clearances, pair_clearances
from asdtrrt_ompl.collision.safety import Clearances, swing_allowance
from asdtrrt_ompl.model.scene import GRASP_PIPE

#: Distances this close to their requirement are not judged (coal's tolerance).
BORDER = 1e-6
SAFE = Clearances(clearance=0.05, self_clearance=0.02, pipe_allowance=0.0175)


def test_coal_security_margins_make_close_pairs_collide():
    """What the checker relies on (pin 4.1 / coal 3.0): a pair's security margin turns
    "closer than the margin" into a collision, in both forms of computeCollisions and through
    the naive broad-phase manager, for primitives and for an OcTree."""
    model = pin.Model()
    joint = model.addJoint(0, pin.JointModelTranslation(), pin.SE3.Identity(), "slide")
    gm = pin.GeometryModel()
    gm.addGeometryObject(pin.GeometryObject("capsule", joint, pin.SE3.Identity(),
                                            coal.Capsule(0.1, 0.5)))
    gm.addGeometryObject(pin.GeometryObject("box", 0, pin.SE3(np.eye(3), np.array([1.0, 0, 0])),
                                            coal.Box(0.2, 0.2, 0.2)))
    gm.addGeometryObject(pin.GeometryObject("cloud", 0, pin.SE3.Identity(),
                                            coal.makeOctree(np.array([[0.0, 1.0, 0.0]]), 0.05)))
    gm.addCollisionPair(pin.CollisionPair(0, 1))
    gm.addCollisionPair(pin.CollisionPair(0, 2))
    gd, data = gm.createData(), model.createData()
    for k in range(2):
        gd.collisionRequests[k].security_margin = 0.05
    manager = pin.BroadPhaseManager_NaiveCollisionManager(model, gm, gd)
    # Box: the capsule's side is 0.8 - x from the box face (AABBs apart beyond x = 0.7).
    for x, close in ((0.70, False), (0.745, False), (0.755, True), (0.79, True)):
        q = np.array([x, 0.0, 0.0])
        assert pin.computeCollisions(model, data, gm, gd, q, True) == close, x
        assert pin.computeCollisions(model, data, manager, q, True) == close, x
    # OcTree leaf [1.0, 1.05] in y: the capsule's side is at y + 0.1.
    for y, close in ((0.80, False), (0.84, False), (0.86, True)):
        q = np.array([0.0, y, 0.0])
        assert pin.computeCollisions(model, data, gm, gd, q, True) == close, y
        assert pin.computeCollisions(model, data, manager, q, True) == close, y


def test_swing_allowance_is_the_chord_at_the_farthest_point():
    L, R = 4.0, 0.075
    theta = math.radians(0.5)
    a = swing_allowance(L, R, theta)
    assert a == pytest.approx(2 * math.hypot(L / 2, R) * math.sin(theta / 2))
    assert a >= 0.5 * L * math.sin(theta)           # at least the ends' sideways motion
    assert a == pytest.approx(0.01747, abs=1e-5)
    assert swing_allowance(L, R, 0.0) == 0.0
    with pytest.raises(ValueError):
        swing_allowance(L, R, -0.1)


def _required(checker, pairs):
    """The requirement of each independent pair, as the checker states it (exempt: 0)."""
    env = dict(zip(checker.env_pairs, checker.env_required.tolist(), strict=True))
    env.update({(b, "point_cloud"): r for b, r in zip(checker.cloud_bodies,
                                                      checker.cloud_required.tolist(),
                                                      strict=True)})
    selfs = {}
    for (a, b), r in zip(checker.self_pairs, checker.self_required.tolist(), strict=True):
        selfs[(a, b)] = selfs[(b, a)] = r
    out = []
    for a, b, self_pair in pairs:
        out.append(selfs.get((a, b)) if self_pair else env.get((a, b)))
    return out


def _carried_needs(independent_distances, world, checker):
    """The oracle of the carrying arm, which of its pairs the checker keeps a distance for,
    and those distances."""
    oracle = independent_distances(world.robot, world.scene, True)
    need = _required(checker, oracle.pairs)
    checked = np.array([r is not None for r in need])
    return oracle, checked, np.array([r if r is not None else 0.0 for r in need])[checked]


@pytest.fixture(scope="module")
def margin_checkers(roadway_world):
    w = roadway_world
    return {attached: CollisionChecker(w.robot, w.scene, attached, clearances=SAFE)
            for attached in (False, True)}


@pytest.mark.parametrize("attached", [False, True])
def test_a_state_is_valid_when_every_pair_keeps_its_distance(roadway_world, margin_checkers,
                                                            independent_distances, attached):
    w, checker = roadway_world, margin_checkers[attached]
    oracle = independent_distances(w.robot, w.scene, attached)
    need = _required(checker, oracle.pairs)
    checked = np.array([r is not None for r in need])     # the column's pairs are not
    need = np.array([r if r is not None else 0.0 for r in need])
    assert checked.sum() == len(checker.env_pairs) + len(checker.cloud_bodies) + \
        len(checker.self_pairs)
    expected = {0.05, 0.02} if not attached else {0.05, 0.0675, 0.02, 0.0375}
    assert set(np.round(need[checked], 9).tolist()) == expected
    rng = np.random.default_rng(3 + attached)
    Q = w.robot.random_configuration(rng, 600)
    # And configurations near obstacles: valid at contact-freedom, some within 50 mm.
    plain = CollisionChecker(w.robot, w.scene, attached)
    Q = [q for q in Q if plain.is_valid(q)]
    judged = kept = 0
    for q in Q:
        d = oracle.distances(q)[checked] - need[checked]
        if np.min(np.abs(d)) < BORDER:
            continue
        judged += 1
        keeps = bool(np.all(d > 0.0))
        kept += keeps
        assert checker.is_valid(q) == keeps
    assert judged > 50 and 0 < kept < judged      # both answers occur


@pytest.mark.slow
def test_a_certified_motion_keeps_every_distance_between_its_ends(roadway_world,
                                                                 margin_checkers,
                                                                 independent_distances):
    w, checker = roadway_world, margin_checkers[True]
    oracle, checked, need = _carried_needs(independent_distances, w, checker)
    plain = CollisionChecker(w.robot, w.scene, True)
    rng = np.random.default_rng(11)
    starts = [q for q in w.robot.random_configuration(rng, 3000) if checker.is_valid(q)][:60]
    certified = refused_here = 0
    for q in starts:
        d = rng.normal(size=6)
        q2 = np.clip(q + 0.15 * d / np.linalg.norm(d), w.robot.lower, w.robot.upper)
        if not checker.check_motion(q, q2):
            refused_here += plain.check_motion(q, q2)
            continue
        certified += 1
        for t in np.linspace(0.0, 1.0, 41):
            gap = oracle.distances(q + t * (q2 - q))[checked] - need
            assert gap.min() > -BORDER, (t, gap.min())
    # Some motions are fine at contact-freedom but not at the clearance.
    assert certified > 10 and refused_here > 0


def test_a_proved_box_keeps_every_distance_inside_it(roadway_world, margin_checkers,
                                                     independent_distances):
    w, checker = roadway_world, margin_checkers[True]
    oracle, checked, need = _carried_needs(independent_distances, w, checker)
    rng = np.random.default_rng(5)
    centres = [q for q in w.robot.random_configuration(rng, 2000) if checker.is_valid(q)][:40]
    proved = 0
    for c in centres:
        h = np.abs(rng.normal(size=6)) * 0.01
        if not checker.certificate.covers_box(c, h):
            continue
        proved += 1
        for _ in range(15):
            q = c + rng.uniform(-1.0, 1.0, size=6) * h
            assert (oracle.distances(q)[checked] - need).min() > -BORDER
    assert proved > 5
    # A box reaching outside the joint limits is never proved.
    c = centres[0].copy()
    c[2] = w.robot.upper[2] - 0.001
    assert not checker.certificate.covers_box(c, np.full(6, 0.002))


def test_exempt_contacts_require_contact_freedom_only(roadway_world):
    w = roadway_world
    strict = CollisionChecker(w.robot, w.scene, False, clearances=SAFE)
    grasp = CollisionChecker(w.robot, w.scene, False, clearances=SAFE,
                             exempt=[("gripper", GRASP_PIPE)])
    c1 = w.q("c1")                                 # the gripper 10 mm above the pipe
    assert not strict.is_valid(c1) and grasp.is_valid(c1)
    p = next(p for p in pair_clearances(grasp, c1)
             if (p.body, p.obstacle) == ("gripper", GRASP_PIPE))
    assert p.required == 0.0 and p.distance == pytest.approx(0.010, abs=1e-6)
    # ... and exempt only from the clearance: into the pipe is still a collision.
    T = w.robot.fk(c1)
    T[2, 3] -= 0.03
    sols = [q for q in w.robot.ik(T, q_ref=c1)]
    assert sols and not grasp.is_valid(sols[0])
    # The measured clearances leave the contact out.
    least = least_clearances(grasp, c1)
    assert least.arm_and_pipe is not None and least.arm_and_pipe.obstacle != GRASP_PIPE
    with pytest.raises(ValueError, match="not a pair this checker checks"):
        CollisionChecker(w.robot, w.scene, False, exempt=[("gripper", "nowhere")])


def test_an_invariant_pair_closer_than_its_clearance_breaks_the_scene(roadway_world):
    w = roadway_world
    with pytest.raises(ValueError, match="'column' is 750 mm from 'wall_neg_y' in every "
                                         "configuration"):
        CollisionChecker(w.robot, w.scene, False, clearances=Clearances(clearance=0.8))
    # The deck it stands on is a contact: no clearance required there (10 mm below it).
    CollisionChecker(w.robot, w.scene, False, clearances=Clearances(clearance=0.5))
