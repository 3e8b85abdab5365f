"""The pipe-level reduced carrying space (asdtrrt_ompl.collision.carry) and the arm environment."""

from __future__ import annotations

import math

import numpy as np
import pytest

from asdtrrt_ompl.collision.carry import (
    CarrySpace,
    WristBranch,
    phi_of,
    pipe_tilt_batch,
)
from asdtrrt_ompl.ompl_bridge.carry import setup_carry_space


@pytest.fixture(scope="module")
def world(roadway_world):
    return roadway_world


@pytest.fixture(scope="module")
def carry(world):
    return CarrySpace(world.robot, world.carry_axis, WristBranch.of(world.q("a2")))


def test_state_to_q_holds_the_pipe_level(world, carry):
    rng = np.random.default_rng(3)
    S = rng.uniform(carry.low, carry.high, size=(400, 4))
    Q = [q for q in (carry.state_to_q(s) for s in S) if q is not None]
    assert len(Q) > 100
    Q = np.array(Q)
    assert all(world.robot.in_limits(q) for q in Q)
    tilt = pipe_tilt_batch(world.robot, Q, world.carry_axis)
    assert tilt.max() < 1e-7
    # The roll about the pipe axis is the state's phi, and the branch is the start's.
    for s, q in zip(S, (carry.state_to_q(s) for s in S), strict=True):
        if q is None:
            continue
        d = (phi_of(world.robot, q, world.carry_axis) - s[3]) % (2 * math.pi)
        assert min(d, 2 * math.pi - d) < 1e-7
        assert math.sin(q[4]) >= -1e-9
        np.testing.assert_allclose(q[:3], s[:3])


def test_key_poses_round_trip(world, carry):
    for name in ("a2", "f", "d", "e"):
        s = carry.q_to_state(world.q(name))
        np.testing.assert_allclose(carry.state_to_q(s), world.q(name), atol=1e-9)
    assert carry.q_to_state(world.q("a2"))[3] == pytest.approx(math.pi)
    assert carry.q_to_state(world.q("d"))[3] == pytest.approx(1.5 * math.pi)


def test_unreachable_wrist_is_an_invalid_state(world, carry):
    _, si = setup_carry_space(world.carried, carry)
    s = carry.q_to_state(world.q("a2"))
    s[3] = math.radians(100)        # gripper rolled past horizontal: theta5 below its limit
    assert carry.state_to_q(s) is None
    st = si.allocState()
    for i in range(4):
        st[i] = float(s[i])
    assert not si.isValid(st)
    ok = carry.q_to_state(world.q("a2"))
    for i in range(4):
        st[i] = float(ok[i])
    assert si.isValid(st)


def test_motion_through_the_wrist_singularity_is_rejected(world, carry):
    # At a2's arm pose the straight wrist (theta5 = 180 deg) is met near phi = 275 deg,
    # where theta4 and theta6 flip by 180 deg: the mapped motion jumps.
    s = carry.q_to_state(world.q("a2"))
    a, b = s.copy(), s.copy()
    a[3], b[3] = math.radians(250), math.radians(300)
    assert carry.state_to_q(a) is not None and carry.state_to_q(b) is not None
    assert carry.motion_samples(a, b) is None
    assert not carry.check_motion(world.carried, a, b)


def test_carried_motion_is_certified(world, carry):
    a = carry.q_to_state(world.q("a2"))
    b = carry.q_to_state(world.q("f"))
    assert carry.check_motion(world.carried, a, a + 0.05 * (b - a))


def test_arm_environment_pushes_away_from_obstacles(world, carry):
    from asdtrrt_ompl.planners.arm_environment import ArmEnvironment

    env = ArmEnvironment(world.robot, world.scene, True, length_scale=world.lever_arm,
                         state_to_q=carry.state_to_q, state_jacobian=carry.jacobian)
    step = world.step
    # c2: the pipe 5 mm above the bin's sleepers.
    s = carry.q_to_state(world.q("c2"))
    f, n_obs = env.query(s, 0.25, 0.5 * step, 2 * step)
    assert n_obs > 0 and np.linalg.norm(f) > 0 and np.all(np.isfinite(f))
    before = world.carried.clearance(carry.state_to_q(s))
    after = world.carried.clearance(carry.state_to_q(s + 0.002 * f / np.linalg.norm(f)))
    assert after > before
    # Far from everything (arm raised in the middle of the roadway): no force.
    free = env.repulsion(carry.q_to_state(world.q("f")), 0.25, 0.5 * step)
    assert np.linalg.norm(free) == 0.0
    # The free arm in joint space.
    env6 = ArmEnvironment(world.robot, world.scene, False, length_scale=world.lever_arm)
    f6, n6 = env6.query(world.q("c1"), 0.25, 0.5 * step, 2 * step)
    assert f6.shape == (6,) and n6 > 0
