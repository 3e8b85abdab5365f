"""Monte Carlo workspace (Fig 5): free and pipe-constrained sampling, plot and CSV."""

from __future__ import annotations

import csv

import numpy as np
import pytest

from asdtrrt_ompl.model.workspace import pipe_axis_segment, sample_workspace
from asdtrrt_ompl.outputs.workspace_plot import plot_workspace, write_workspace_csv


def test_free_sampling(robot):
    s = sample_workspace(robot, 500, np.random.default_rng(1), pipe_constraint=False)
    assert s.points.shape == (500, 3) and s.joints.shape == (500, 6) and s.attempts >= 500
    assert np.all(s.joints >= robot.lower) and np.all(s.joints <= robot.upper)
    for q, p in zip(s.joints[:20], s.points[:20], strict=True):
        np.testing.assert_allclose(p, robot.fk(q)[:3, 3], atol=1e-12)
    again = sample_workspace(robot, 500, np.random.default_rng(1), pipe_constraint=False)
    np.testing.assert_array_equal(s.points, again.points)
    # the free workspace is not the pipe-level one: x6 takes all directions
    x6 = robot.fk_batch(s.joints)[:, :3, 0]
    assert np.max(np.abs(x6[:, 2])) > 0.5


def test_pipe_constraint_gives_pipe_level_poses_only(robot):
    s = sample_workspace(robot, 400, np.random.default_rng(2), pipe_constraint=True)
    assert s.points.shape == (400, 3)
    assert np.all(s.joints >= robot.lower - 1e-12) and np.all(s.joints <= robot.upper + 1e-12)
    T = robot.fk_batch(s.joints)
    np.testing.assert_allclose(T[:, :3, 0], np.tile([1.0, 0.0, 0.0], (400, 1)), atol=1e-9)
    np.testing.assert_allclose(T[:, :3, 3], s.points, atol=1e-12)
    # the roll about the pipe axis varies: the approach direction is not fixed
    assert np.ptp(T[:, 2, 2]) > 1.0
    seg = pipe_axis_segment(robot, s.joints[0])
    np.testing.assert_allclose(seg[1] - seg[0], [robot.pipe.length, 0, 0], atol=1e-9)


def test_accept_filter_and_give_up(robot):
    rng = np.random.default_rng(3)
    s = sample_workspace(robot, 50, rng, False, accept=lambda q: q[0] > 0)
    assert np.all(s.joints[:, 0] > 0) and s.attempts > 50
    with pytest.raises(RuntimeError, match="accepted"):
        sample_workspace(robot, 10, rng, True, accept=lambda q: False, max_attempts=200)


@pytest.mark.slow
def test_plot_and_csv(robot, tmp_path):
    rng = np.random.default_rng(4)
    free = sample_workspace(robot, 300, rng, False).points
    pipe = sample_workspace(robot, 200, rng, True)
    png = plot_workspace(free, pipe.points, tmp_path / "ws.png",
                         pipe_axis=pipe_axis_segment(robot, pipe.joints[0]))
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 10_000
    path = write_workspace_csv(tmp_path / "ws.csv", free, pipe.points)
    rows = list(csv.reader(open(path)))
    assert rows[0] == ["set", "x", "y", "z"] and len(rows) == 501
    assert {r[0] for r in rows[1:]} == {"free", "pipe"}
    np.testing.assert_array_equal(np.array(rows[1][1:], float), free[0])
