"""The replay and the pictures draw a bounded, voxel-sampled share of a large cloud.

At most a stated number of points, one per occupied voxel of a grid coarse enough for the
count to fit (the mean of that voxel's points), the same sample for the same cloud, and the
replay's legend says how many of how many points it draws and at what voxel edge.
"""

from __future__ import annotations

import re

import numpy as np
import pytest
from scipy.spatial import cKDTree

from asdtrrt_ompl.model.scene import Scene
from asdtrrt_ompl.outputs import replay
from asdtrrt_ompl.outputs.cloud_sample import (
    PICTURE_MAX_POINTS,
    REPLAY_MAX_POINTS,
    VOXEL_STEP,
    voxel_sample,
)
from asdtrrt_ompl.outputs.task_plots import CLOUD_STRIDE, picture_cloud


def _wall_scan(n: int, seed: int = 5) -> np.ndarray:
    """n points on two rough walls and a floor of a 6 x 6 x 4 m box [m]."""
    rng = np.random.Generator(np.random.PCG64(seed))
    u, v = rng.random(n), rng.random(n)
    which = rng.integers(0, 3, n)
    pts = np.c_[6 * u, np.where(which == 0, -3.0, 3.0), 4 * v]
    floor = which == 2
    pts[floor] = np.c_[6 * u[floor], 6 * v[floor] - 3, np.zeros(floor.sum())]
    return pts + rng.normal(0.0, 0.01, pts.shape)


def test_a_small_cloud_is_drawn_whole():
    pts = _wall_scan(500)
    sample = voxel_sample(pts, 500)
    assert not sample.sampled and sample.voxel == 0.0 and sample.total == 500
    np.testing.assert_array_equal(sample.points, pts)
    assert sample.legend() == "point cloud: 500 points"


def test_a_large_cloud_is_voxel_sampled_within_the_cap():
    pts = _wall_scan(40_000)
    sample = voxel_sample(pts, 2_000)
    assert sample.sampled and sample.total == 40_000
    assert 0 < len(sample.points) <= 2_000
    # The edge is a whole number of 0.1 mm steps (the legend states it exactly).
    assert abs(sample.voxel / VOXEL_STEP - round(sample.voxel / VOXEL_STEP)) < 1e-6
    # One point per occupied voxel, inside it: every scanned point lies within a voxel's
    # diagonal of a drawn one, and every drawn one within a diagonal of a scanned one.
    diagonal = sample.voxel * np.sqrt(3.0)
    assert cKDTree(sample.points).query(pts)[0].max() <= diagonal
    assert cKDTree(pts).query(sample.points)[0].max() <= diagonal
    again = voxel_sample(pts, 2_000)
    np.testing.assert_array_equal(again.points, sample.points)
    assert again.voxel == sample.voxel
    assert re.fullmatch(r"point cloud: [\d,]+ of 40,000 points, voxel-sampled at \d+\.\d mm",
                        sample.legend())


def test_a_bad_cap_is_refused():
    with pytest.raises(ValueError, match="at least 1"):
        voxel_sample(_wall_scan(10), 0)


def test_the_stated_caps():
    assert REPLAY_MAX_POINTS == 200_000
    assert PICTURE_MAX_POINTS <= REPLAY_MAX_POINTS


def test_pictures_draw_at_most_their_cap(roadway_world):
    w = roadway_world
    # The roadway's 6000 points: every CLOUD_STRIDE-th, as before (well under the cap).
    np.testing.assert_array_equal(picture_cloud(w.scene), w.scene.points[::CLOUD_STRIDE])
    big = Scene.build(w.scene.objects, _wall_scan(CLOUD_STRIDE * (PICTURE_MAX_POINTS + 5000)),
                      0.05)
    assert len(picture_cloud(big)) <= PICTURE_MAX_POINTS


def _cloud_positions(commands: list[bytes]) -> np.ndarray:
    import umsgpack

    for c in commands:
        command = umsgpack.unpackb(c)
        if command["type"] == "set_object" and command["path"].endswith("/point_cloud"):
            (geometry,) = command["object"]["geometries"]
            attribute = geometry["data"]["attributes"]["position"]
            return np.frombuffer(attribute["array"].data, dtype=np.float32).reshape(-1, 3)
    raise AssertionError("no point cloud drawn")


def _drawn_and_legend(w, scene) -> tuple[np.ndarray, str]:
    """The replay's cloud points and its legend's cloud line, sampled once as the page
    samples them (:func:`replay.replay_page_html`)."""
    times, q, held = np.array([0.0, 1.0]), np.array([w.q("a1"), w.q("c1")]), np.zeros(2, bool)
    cloud = replay.replay_cloud(scene)
    commands = replay.replay_commands(w.robot, scene, times, q, held, cloud=cloud)
    tcp = w.robot.fk_batch(q)[:, :3, 3]
    info = replay.replay_info(scene, times, held, tcp, None, None, cloud)
    page_legend = replay.replay_html([], "legend", info)
    assert info["cloud"] in page_legend
    return _cloud_positions(commands), info["cloud"]


def test_the_replay_draws_at_most_its_cap_and_says_so(roadway_world, monkeypatch):
    w = roadway_world
    # The roadway's own 6000 points are drawn whole, and the legend says so.
    drawn, legend = _drawn_and_legend(w, w.scene)
    assert len(drawn) == 6000 and legend == "point cloud: 6,000 points"
    monkeypatch.setattr(replay, "REPLAY_MAX_POINTS", 3_000)
    scan = _wall_scan(30_000)
    drawn, legend = _drawn_and_legend(w, Scene.build(w.scene.objects, scan, 0.05))
    expected = voxel_sample(scan, 3_000)
    assert 0 < len(drawn) <= 3_000
    np.testing.assert_allclose(drawn, expected.points, atol=1e-6)
    assert legend == (f"point cloud: {len(drawn):,} of 30,000 points, voxel-sampled at "
                      f"{expected.voxel * 1e3:.1f} mm")


def test_the_legend_names_the_scan_a_voxel_cloud_came_from():
    from asdtrrt_ompl.outputs.cloud_sample import CloudSample

    pts = np.zeros((3, 3))
    assert CloudSample(pts, 3, 0.0).legend() == "point cloud: 3 points"
    assert CloudSample(pts, 3, 0.0, scanned=3).legend() == "point cloud: 3 points"
    assert CloudSample(pts, 3, 0.0, scanned=10_000_000).legend() == (
        "point cloud: 3 points (the occupied voxels of 10,000,000 scanned points)")
    assert CloudSample(pts, 900_000, 0.0625, scanned=30_000_000).legend() == (
        "point cloud: 3 of 900,000 points, voxel-sampled at 62.5 mm "
        "(the occupied voxels of 30,000,000 scanned points)")
