"""The sped-up checker gives the same answers as the frozen reference.

The reference is :mod:`asdtrrt_ompl.collision.reference`, the code before the speed-up.

States (``is_valid``, ``clearance``), swept joint-space motions (``check_motion``, with the
same number of distance evaluations, i.e. the same computation), the carry map (batched
against one state at a time) and the carried motion validator (cheap check, ``checkMotion``)
on random states and motions of the benchmark's step and of long shortcuts.
"""

from __future__ import annotations

import ast
from pathlib import Path

import numpy as np
import pytest

from asdtrrt_ompl.collision import reference as ref
from asdtrrt_ompl.collision.carry import CarrySpace, WristBranch
from asdtrrt_ompl.collision.checker import CollisionChecker
from asdtrrt_ompl.ompl_bridge.arm import CHEAP_CHECK_STEP, bisection_order
from asdtrrt_ompl.ompl_bridge.carry import setup_carry_space

#: The protocol's step in the reduced space (benchmark initial step over the lever arm).
STEP = 0.0271


@pytest.fixture(scope="module")
def world(roadway_world):
    return roadway_world


def _pair(world, attached):
    """A checker for the package and a twin for the reference (own counters and caches,
    not the session's shared checkers)."""
    return tuple(CollisionChecker(world.robot, world.scene, pipe_attached=attached)
                 for _ in range(2))


def _state(si, x):
    s = si.allocState()
    for i, v in enumerate(x):
        s[i] = float(v)
    return s


@pytest.mark.parametrize("attached", [False, True])
def test_states_and_swept_motions_match_the_reference(world, attached):
    new, old = _pair(world, attached)
    robot = world.robot
    rng = np.random.default_rng(20 + attached)
    Q = robot.random_configuration(rng, 2000)
    valid = [new.is_valid(q) for q in Q]
    assert valid == [ref.is_valid(old, q) for q in Q]
    assert valid == [new.is_valid(q) for q in Q]            # remembered answers
    free = Q[np.array(valid)][:150]
    assert [new.clearance(q) for q in free] == [ref.clearance(old, q) for q in free]

    cert = ref.ReferenceCertificate(old)
    new.certificate.clear_cache()
    new.reset_counters()
    old.reset_counters()
    for step in (0.05, 0.2, 0.6):
        motions = []
        for q in free[:80]:
            d = rng.normal(size=6)
            motions.append((q, np.clip(q + step * d / np.linalg.norm(d), robot.lower,
                                       robot.upper)))
        got = [new.check_motion(a, b) for a, b in motions]
        assert got == [cert.check_motion(a, b) for a, b in motions], step
        assert 0 < sum(got) < len(got) or step == 0.05
    # The same work: the same distance evaluations and motion checks.
    assert new.n_distance_calls == old.n_distance_calls
    assert new.n_motion_checks == old.n_motion_checks


@pytest.fixture(scope="module")
def carried(world):
    new, old = _pair(world, True)
    branch = WristBranch.of(world.q("a2"))
    carry = CarrySpace(world.robot, world.carry_axis, branch)
    return new, old, carry, ref.ReferenceCarrySpace(world.robot, world.carry_axis, branch)


def test_the_batched_carry_map_matches_one_state_at_a_time(carried):
    _, _, carry, old = carried
    rng = np.random.default_rng(3)
    S = rng.uniform(carry.low - 0.05, carry.high + 0.05, size=(3000, 4))
    Q, ok = carry.states_to_q(S)
    one = [old.state_to_q(s) for s in S]
    assert ok.tolist() == [q is not None for q in one]
    assert 0.3 < ok.mean() < 0.9
    np.testing.assert_allclose(Q[ok], np.array([q for q in one if q is not None]),
                               rtol=0, atol=1e-12)
    assert np.isnan(Q[~ok]).all()
    # One state at a time (remembered or not) and the path map agree too.
    for s, q in zip(S[:300], one[:300], strict=True):
        got = carry.state_to_q(s)
        assert (got is None) == (q is None)
        if q is not None:
            np.testing.assert_allclose(got, q, rtol=0, atol=1e-12)
            got[3] = 99.0                                  # callers own what they get
            np.testing.assert_allclose(carry.state_to_q(s), q, rtol=0, atol=1e-12)
    path = S[ok][:50]
    np.testing.assert_allclose(carry.map_path(path), old.map_path(path), rtol=0, atol=1e-12)


def test_the_batched_carry_map_matches_through_the_wrist_singularity(world, carried):
    # At a2's arm pose the straight wrist is met near phi = 275 deg (tests/test_carry.py):
    # the branch, the theta4/theta6 flip and the limits all change along this sweep.
    _, _, carry, old = carried
    S = np.tile(carry.q_to_state(world.q("a2")), (4001, 1))
    S[:, 3] = np.radians(np.linspace(240.0, 310.0, 4001))
    Q, ok = carry.states_to_q(S)
    one = [old.state_to_q(s) for s in S]
    assert ok.tolist() == [q is not None for q in one]
    assert np.abs(np.diff(Q[ok][:, 3])).max() > 1.0           # theta4 flips on the way
    np.testing.assert_allclose(Q[ok], np.array([q for q in one if q is not None]),
                               rtol=0, atol=1e-12)


def _carried_motions(carry, new, rng, n_short, n_long):
    S = rng.uniform(carry.low, carry.high, size=(1500, 4))
    Q, ok = carry.states_to_q(S)
    free = [s for s, q, k in zip(S, Q, ok, strict=True) if k and new.is_valid(q)]
    out = []
    for i, s in enumerate(free[:n_short + n_long]):
        k = 1 if i < n_short else int(rng.integers(10, 78))
        d = rng.normal(size=4)
        out.append((s, np.clip(s + k * STEP * d / np.linalg.norm(d), carry.low, carry.high)))
    return out


@pytest.mark.slow
def test_carried_motions_match_the_reference(carried):
    new, old, carry, old_carry = carried
    _, si = setup_carry_space(new, carry)
    mv = si._asdtrrt_keepalive[1]
    cert = ref.ReferenceCertificate(old)
    rng = np.random.default_rng(8)
    motions = _carried_motions(carry, new, rng, 250, 40)
    for a, b in motions[:60]:
        want, got = old_carry.motion_samples(a, b), carry.motion_samples(a, b)
        assert (got is None) == (want is None)
        if want is not None:
            np.testing.assert_allclose(got, want, rtol=0, atol=1e-12)
    pre = [mv.cheap_check(a, b) for a, b in motions]
    assert pre == [ref.carry_cheap_check(old, old_carry, a, b, CHEAP_CHECK_STEP, bisection_order)
                   for a, b in motions]
    new.certificate.clear_cache()
    got = [si.checkMotion(_state(si, a), _state(si, b)) for a, b in motions]
    want = [ref.carry_check_motion(cert, old_carry, a, b) for a, b in motions]
    assert got == want
    # Both outcomes, and rejections by the cheap check and by the certificate alone.
    assert 0 < sum(got) < len(got)
    assert any(not p for p in pre) and any(p and not g for p, g in zip(pre, got, strict=True))
    # The certificate alone (CarrySpace.check_motion) is the reference's, with the same work.
    new.certificate.clear_cache()
    cert.clear_cache()
    new.reset_counters()
    old.reset_counters()
    assert [carry.check_motion(new, a, b) for a, b in motions[:120]] == \
        [old_carry.check_motion(cert, a, b) for a, b in motions[:120]]
    assert new.n_distance_calls == old.n_distance_calls


def _imports_reference(path: Path) -> bool:
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.module:
            names = {node.module} | {f"{node.module}.{a.name}" for a in node.names}
            if "asdtrrt_ompl.collision.reference" in names:
                return True
        elif isinstance(node, ast.Import):
            if any(a.name == "asdtrrt_ompl.collision.reference" for a in node.names):
                return True
    return False


def test_the_reference_is_not_used_by_planning():
    """The reference is an oracle and a baseline: no module of the package imports it."""
    package = Path(ref.__file__).resolve().parents[1]
    users = [str(p.relative_to(package)) for p in package.rglob("*.py") if _imports_reference(p)]
    assert not users, users
    assert _imports_reference(Path(__file__))             # the test sees an import
