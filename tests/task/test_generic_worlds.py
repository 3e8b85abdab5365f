"""The generic benchmark's worlds: drawn from a seed, solvable, with a signed-distance
clearance and an exact segment test that agree with the validity checker."""

from __future__ import annotations

import json

import numpy as np
import ompl.base as ob
import ompl.geometric as og
import ompl.util as ou
import pytest

from asdtrrt_ompl.ompl_bridge.convert import new_state
from asdtrrt_ompl.task import boxes_nd, circles2d
from asdtrrt_ompl.task.generic_worlds import (
    FAMILY_SPECS,
    draw_worlds,
    family_rng,
    load_generic,
    loader_argument,
)

ou.setLogLevel(ou.LOG_WARN)


@pytest.mark.parametrize("family", sorted(FAMILY_SPECS))
def test_a_seed_fixes_every_world_and_families_draw_apart(family):
    spec = FAMILY_SPECS[family]
    a = spec.draw(family_rng(4, family))
    b = spec.draw(family_rng(4, family))
    c = spec.draw(family_rng(5, family))
    for x, y in ((a.start, b.start), (a.goal, b.goal)):
        np.testing.assert_array_equal(x, y)
    assert not np.array_equal(a.start, c.start)
    # the loader (what a worker process runs) rebuilds the campaign's worlds exactly
    argument = loader_argument(4, {family: 2})
    assert json.loads(argument)["worlds"] == {family: 2}
    names = [e.name for e in load_generic(argument)[1]]
    assert names == [f"{family}-w0", f"{family}-w1"]
    assert [e.name for e in draw_worlds(spec, 2, family_rng(4, family))] == names


@pytest.mark.slow
@pytest.mark.parametrize("family", sorted(FAMILY_SPECS))
def test_clearance_is_a_signed_distance_and_agrees_with_the_segment_test(family):
    world = FAMILY_SPECS[family].draw(family_rng(2, family))
    dim = len(world.start)
    rng = np.random.default_rng(0)
    points = rng.uniform(0.0, 1.0, (300, dim))
    sd = np.array([world.signed_distance(p) for p in points])
    assert (sd > 0).any() and (sd < 0).any()
    # 1-Lipschitz, as a distance is
    for p, q, dp, dq in zip(points[:-1], points[1:], sd[:-1], sd[1:], strict=True):
        assert abs(dp - dq) <= np.linalg.norm(p - q) + 1e-12
    # the exact segment test refuses a segment with a point inside, accepts one far from all
    for p, q in zip(points[:-1], points[1:], strict=True):
        samples = p + np.linspace(0.0, 1.0, 400)[:, None] * (q - p)
        if any(world.signed_distance(s) <= 0 for s in samples):
            assert not world.segment_free(p, q)
    assert world.signed_distance(world.start) > 0 and world.signed_distance(world.goal) > 0


@pytest.mark.slow
def test_every_world_has_a_solution(monkeypatch):
    """Circle worlds are checked on a grid when drawn; box worlds keep a corridor free."""
    # An impossible circle world is refused the same way after any number of draws; three
    # draws of 400 discs instead of a hundred keep the test to a second.
    monkeypatch.setattr(circles2d, "MAX_DRAWS", 3)
    world = boxes_nd.random_world(np.random.default_rng(3), 7, 40, 0.45)
    path = boxes_nd.corridor(7, world.start, world.goal)
    assert all(world.segment_free(a, b) for a, b in zip(path[:-1], path[1:], strict=True))
    wall = boxes_nd.BoxWorld(*boxes_nd.wall_boxes(7), world.start, world.goal)
    assert not wall.segment_free(world.start, world.goal * [1, 0, 0, 1, 1, 1, 1])
    with pytest.raises(RuntimeError, match="no solvable world"):
        circles2d.random_world(np.random.default_rng(0), n_circles=400, radius=(0.1, 0.2))


@pytest.mark.parametrize("family", sorted(FAMILY_SPECS))
def test_the_setup_is_a_plain_ompl_problem(family):
    spec = FAMILY_SPECS[family]
    world = spec.draw(family_rng(1, family))
    ss = spec.experiment(world, "w").make_setup()
    si = ss.getSpaceInformation()
    # OMPL's own motion validator; the checker's clearance() is the signed distance
    assert not hasattr(si.getMotionValidator(), "full_check")
    checker = si.getStateValidityChecker()
    state = new_state(si, world.start)
    assert checker.clearance(state) == pytest.approx(world.signed_distance(world.start))
    ss.setPlanner(og.RRTConnect(si))
    assert ss.solve(10.0) == ob.PlannerStatus.EXACT_SOLUTION
