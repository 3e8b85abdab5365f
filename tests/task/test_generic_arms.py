"""The generic-arms benchmark's arms, scenes, checkers, queries and audit.

Everything runs on a hand-written arm with primitive collision geometry
(:mod:`toy_arm`), so these tests run in CI; the published arms (example-robot-data, the
optional ``arms`` extra) are checked too where the package is installed."""

from __future__ import annotations

import json

import numpy as np
import ompl.base as ob
import ompl.util as ou
import pytest
from toy_arm import toy_spec

from asdtrrt_ompl.ompl_bridge.convert import make_path, new_state
from asdtrrt_ompl.task.arm_checker import (
    AUDIT_FACTOR,
    ArmWorld,
    audit_path,
    make_arm_setup,
    motion_free,
    validator_step,
)
from asdtrrt_ompl.task.arm_models import catalogue_arm, load_arm, robot_data_share
from asdtrrt_ompl.task.arm_queries import QUERY_MARGIN, draw_queries, query_rng
from asdtrrt_ompl.task.arm_scenes import SCENES, Box, SceneLayout, scene_layout
from asdtrrt_ompl.task.generic_arms import (
    campaign_argument,
    load_arms,
    parse_experiment_name,
)

ou.setLogLevel(ou.LOG_WARN)
SHARE = robot_data_share()
needs_arms = pytest.mark.skipif(SHARE is None, reason="example-robot-data (the arms extra) is "
                                "not installed")


@pytest.fixture(scope="module")
def toy(tmp_path_factory):
    return load_arm(toy_spec(tmp_path_factory.mktemp("toy")))


def _pair_names(world: ArmWorld) -> set[frozenset]:
    objs = world.geometry.geometryObjects
    return {frozenset((objs[p.first].name, objs[p.second].name))
            for p in world.geometry.collisionPairs}


def test_the_arm_loads_with_locked_joints_and_adjacent_or_srdf_pairs(toy, tmp_path):
    assert toy.dimension == 4 and not toy.model.existJointName("finger_slide")
    names = [o.name for o in toy.geometry.geometryObjects]
    assert "finger_0" in names                     # the locked finger's body stays
    pairs = {frozenset(p) for p in toy.self_pairs()}
    assert frozenset(("upper_0", "fore_0")) not in pairs      # adjacent links
    assert frozenset(("fore_0", "finger_0")) not in pairs     # the finger hangs from hand
    assert frozenset(("base_0", "hand_0")) in pairs
    with_srdf = {frozenset(p) for p in load_arm(toy_spec(tmp_path, srdf=True)).self_pairs()}
    assert frozenset(("base_0", "hand_0")) not in with_srdf
    assert frozenset(("upper_0", "fore_0")) in with_srdf      # only what the SRDF disables
    np.testing.assert_allclose(toy.lower, [-3.1, -2.0, -2.5, -2.0])


def test_scene_pairs_are_every_moving_body_against_every_box(toy):
    world = ArmWorld(toy, scene_layout("table", toy.spec.reach))
    pairs = _pair_names(world)
    assert frozenset(("hand_0", "scene_divider")) in pairs
    assert not any("base_0" in p and any(n.startswith("scene_") for n in p) for p in pairs)
    assert world.scene_pairs == 5 * 3 and world.self_pairs == len(toy.self_pairs())


@pytest.mark.parametrize("scene", sorted(SCENES))
def test_the_checker_variants_agree_and_clearance_is_a_signed_distance(toy, scene):
    world = ArmWorld(toy, scene_layout(scene, toy.spec.reach))
    plain = make_arm_setup(world, np.zeros(4), np.zeros(4), "isvalid")
    full = make_arm_setup(world, np.zeros(4), np.zeros(4), "clearance")
    a, b = plain.getStateValidityChecker(), full.getStateValidityChecker()
    rng = np.random.default_rng(0)
    seen = set()
    for q in rng.uniform(toy.lower, toy.upper, (200, 4)):
        state = new_state(full.getSpaceInformation(), q)
        valid = a.isValid(state)
        assert b.isValid(state) == valid == (not world.collides(q))
        c = b.clearance(state)
        assert c == pytest.approx(world.pair_distances(q).min(), abs=1e-5)  # GJK tolerance
        assert (c > 0) == valid and (c < 0) == (not valid)     # primitives: a true depth
        seen.add(valid)
    assert seen == {True, False}
    assert a.clearance(new_state(plain.getSpaceInformation(), np.zeros(4))) == 0.0
    assert b.counts()["checker clearance calls REAL"] == 200
    b.reset_counts()
    assert b.counts() == {"checker validity calls REAL": 0.0,
                          "checker clearance calls REAL": 0.0}


def test_the_setup_is_a_plain_ompl_problem_at_the_fixed_resolution(toy):
    world = ArmWorld(toy, scene_layout("table", toy.spec.reach))
    ss = make_arm_setup(world, np.zeros(4), np.ones(4) * 0.1, "clearance")
    si = ss.getSpaceInformation()
    assert type(si.getMotionValidator()).__module__.startswith("ompl")
    extent = np.linalg.norm(toy.upper - toy.lower)
    assert si.getStateSpace().getLongestValidSegmentLength() == pytest.approx(0.005 * extent)
    assert validator_step(toy) == pytest.approx(0.005 * extent)
    with pytest.raises(ValueError, match="unknown checker 'fast'"):
        make_arm_setup(world, np.zeros(4), np.zeros(4), "fast")
    with pytest.raises(ValueError, match="start has 3 values, the arm 4 joints"):
        make_arm_setup(world, np.zeros(3), np.zeros(4))


@pytest.mark.parametrize("scene", sorted(SCENES))
def test_queries_are_seeded_valid_and_need_planning(toy, scene):
    world = ArmWorld(toy, scene_layout(scene, toy.spec.reach))
    step = validator_step(toy)
    first = draw_queries(world, query_rng(3, "toy", scene), 2, step)
    again = draw_queries(world, query_rng(3, "toy", scene), 2, step)
    other = draw_queries(world, query_rng(4, "toy", scene), 1, step)
    assert first == again and first[0] != other[0]
    regions = {r.name: r for r in world.layout.regions}
    for query in first:
        for q, region in ((query.start, query.start_region), (query.goal, query.goal_region)):
            assert not world.closer_than(np.array(q), QUERY_MARGIN)
            assert regions[region].contains(world.ee_position(np.array(q)))
        assert not motion_free(world, query.start, query.goal, step)


def test_the_dense_audit_catches_a_segment_the_validator_lets_through(toy):
    """A blade that only the finger's tip meets, within less than the validator's spacing:
    OMPL's validator accepts the sweep, the audit at a tenth of its spacing does not."""
    blade = Box("blade", (0.69, -0.0025, 0.29), (0.71, 0.0025, 0.31))
    world = ArmWorld(toy, SceneLayout("blade", (blade,), (), (), "test"))
    a, b = np.array([-0.3, 0.0, 0.0, 0.0]), np.array([0.3, 0.0, 0.0, 0.0])
    assert world.collides(np.zeros(4)) and not world.collides(a) and not world.collides(b)
    ss = make_arm_setup(world, a, b)
    si = ss.getSpaceInformation()
    assert si.checkMotion(new_state(si, a), new_state(si, b))
    step = si.getStateSpace().getLongestValidSegmentLength()
    coarse = audit_path(world, np.array([a, b]), step)
    dense = audit_path(world, np.array([a, a, b]), step / AUDIT_FACTOR)
    assert coarse.clipping_segments == 0 and not coarse.clipped
    assert dense.segments == 2 and dense.clipping_segments == 1 and dense.clipped
    assert dense.ee_path_length == pytest.approx(0.7 * 0.6, rel=1e-3)   # an arc of r 0.7
    clean = audit_path(world, np.array([a, a + 0.01]), step / AUDIT_FACTOR)
    assert clean.clipping_segments == 0


def test_experiments_record_the_audit_and_the_checker_calls(toy, tmp_path):
    import ompl.geometric as og

    argument = campaign_argument([toy.spec], ["table"], ["isvalid", "clearance"], seed=2,
                                 queries=1)
    assert campaign_argument([toy.spec], ["table"], ["isvalid", "clearance"], seed=2,
                             queries=1) == argument
    experiments = load_arms(argument)[1]
    assert [e.name for e in experiments] == ["toy-table-q0-isvalid", "toy-table-q0-clearance"]
    assert parse_experiment_name("toy-table-q0-clearance") == ("toy", "table", 0, "clearance")
    assert parse_experiment_name("plane2d") is None
    query = json.loads(argument)["queries"]["toy-table"][0]
    for e in experiments:
        ss = e.make_setup()
        e.run_started(ss)
        ss.setPlanner(og.RRTConnect(ss.getSpaceInformation()))
        assert ss.solve(10.0) == ob.PlannerStatus.EXACT_SOLUTION
        counts = e.run_metrics(ss)
        assert counts["checker validity calls REAL"] > 0
        assert ("checker clearance calls REAL" in counts) == e.name.endswith("clearance")
        metrics = e.path_metrics(ss, ss.getSolutionPath())
        assert metrics["dense audit states REAL"] > ss.getSolutionPath().getStateCount()
        clipping = metrics["dense audit clipping segments REAL"]  # of the returned segments
        assert clipping == int(clipping)
        assert 0 <= clipping < ss.getSolutionPath().getStateCount()
        assert metrics["ee path length m REAL"] > 0
        e.run_started(ss)
        assert e.run_metrics(ss)["checker validity calls REAL"] == 0
        assert e.settings["scene"] == "table" and e.settings["validity resolution"] == "0.005"
    straight = make_path(ss.getSpaceInformation(), [query["start"], query["goal"]])
    assert experiments[1].path_metrics(ss, straight)["dense audit clipping segments REAL"] == 1


def test_bad_input_is_refused_in_one_line(toy, tmp_path):
    from dataclasses import replace

    with pytest.raises(ValueError, match="unknown scene 'kitchen'"):
        scene_layout("kitchen", 0.8)
    with pytest.raises(ValueError, match="unknown arm 'kuka'"):
        catalogue_arm("kuka", tmp_path)
    spec = toy_spec(tmp_path)
    with pytest.raises(ValueError, match="URDF file not found"):
        load_arm(replace(spec, urdf=str(tmp_path / "missing.urdf")))
    with pytest.raises(ValueError, match="no frame 'flange'"):
        load_arm(replace(spec, ee_frame="flange"))
    with pytest.raises(ValueError, match="no joint 'thumb' to lock"):
        load_arm(replace(spec, locked=(("thumb", 0.0),)))


@pytest.mark.slow
@needs_arms
@pytest.mark.parametrize("name,dim", [("ur5", 6), ("panda", 7)])
def test_the_published_arms_load_and_their_checkers_agree(name, dim):
    arm = load_arm(catalogue_arm(name, SHARE))
    assert arm.dimension == dim and arm.self_pairs()
    srdf_pair = {"ur5": ("base_link_0", "shoulder_link_0"),
                 "panda": ("panda_link0_0", "panda_link1_0")}[name]
    assert frozenset(srdf_pair) not in {frozenset(p) for p in arm.self_pairs()}
    world = ArmWorld(arm, scene_layout("bookshelf", arm.spec.reach))
    middle = 0.5 * (arm.lower + arm.upper)
    ss = make_arm_setup(world, middle, middle, "clearance")
    checker = ss.getStateValidityChecker()
    rng = np.random.default_rng(1)
    seen = set()
    for q in rng.uniform(arm.lower, arm.upper, (30, dim)):
        state = new_state(ss.getSpaceInformation(), q)
        valid = checker.isValid(state)
        c = checker.clearance(state)
        # coal gives two meshes in contact a distance of 0 (no penetration depth)
        assert (c > 0) == valid and (c <= 0) == (not valid)
        seen.add(valid)
    assert seen == {True, False}
    queries = draw_queries(world, query_rng(1, name, "bookshelf"), 1, validator_step(arm))
    assert not motion_free(world, queries[0].start, queries[0].goal, validator_step(arm))
