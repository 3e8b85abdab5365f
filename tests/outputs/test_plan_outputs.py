"""The plan's other outputs: the ROS trajectory, the path and key-pose pictures, Fig 5."""

from __future__ import annotations

import numpy as np
import pytest

from asdtrrt_ompl.outputs.plan_outputs import joint_trajectory_msg, pipe_end_positions
from asdtrrt_ompl.outputs.plots import clip_polyline, plot_ee_path_3d
from asdtrrt_ompl.outputs.task_plots import arm_faces, plot_key_poses, scene_outline
from asdtrrt_ompl.outputs.workspace_plot import plot_workspace


def _rgb(path) -> np.ndarray:
    from PIL import Image

    return np.asarray(Image.open(path).convert("RGB")).astype(int)


def test_joint_trajectory_msg_has_the_message_shape():
    times = np.array([0.0, 0.1, 1.2345678919, 2.0])
    q = np.arange(8.0).reshape(4, 2)
    msg = joint_trajectory_msg(times, q, 2 * q, 3 * q, ["a", "b"])
    assert set(msg) == {"header", "joint_names", "points"}
    assert msg["header"] == {"stamp": {"sec": 0, "nanosec": 0}, "frame_id": "world"}
    assert [p["time_from_start"] for p in msg["points"]] == [
        {"sec": 0, "nanosec": 0}, {"sec": 0, "nanosec": 100_000_000},
        {"sec": 1, "nanosec": 234_567_892}, {"sec": 2, "nanosec": 0}]
    assert msg["points"][2]["positions"] == [4.0, 5.0]
    assert msg["points"][2]["velocities"] == [8.0, 10.0]
    assert msg["points"][2]["accelerations"] == [12.0, 15.0]
    with pytest.raises(ValueError):
        joint_trajectory_msg(times[:-1], q, q, q, ["a", "b"])


def test_clip_polyline_cuts_edges_at_the_box():
    lo, hi = np.zeros(3), np.ones(3)
    line = np.array([[-1.0, 0.5, 0.5], [2.0, 0.5, 0.5], [2.0, 3.0, 0.5]])
    (seg,) = clip_polyline(line, lo, hi)            # the second edge misses the box
    np.testing.assert_allclose(seg, [[0.0, 0.5, 0.5], [1.0, 0.5, 0.5]])
    assert clip_polyline(np.array([[0.2, 0.2, 2.0], [0.8, 0.8, 2.0]]), lo, hi) == []


def test_pipe_ends_are_half_a_pipe_either_side_of_the_tcp_along_the_pipe(roadway_world):
    robot = roadway_world.robot
    q = np.array([roadway_world.q(n) for n in ("c1", "f", "e")])
    a, b = pipe_end_positions(robot, q)
    tcp = robot.fk_batch(q)[:, :3, 3]
    np.testing.assert_allclose(0.5 * (a + b), tcp, atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(b - a, axis=1), robot.pipe.length)
    # Carried level along the roadway (x): the two ends differ in x only.
    np.testing.assert_allclose((b - a)[:, 1:], 0.0, atol=0.02)


@pytest.mark.slow
def test_ee_path_shows_the_free_path_over_the_carried_one(tmp_path, roadway_world):
    # Down to the grasp and back up the same line: the free part is drawn last (dashed).
    w = roadway_world
    qa, qc = w.q("a1"), w.q("c1")
    s = np.linspace(0.0, 1.0, 40)[:, None]
    q = np.vstack([(1 - s) * qa + s * qc, s[::-1] * qa + (1 - s[::-1]) * qc])
    att = np.r_[np.zeros(40, bool), np.ones(40, bool)]
    ee = w.robot.fk_batch(q)[:, :3, 3]
    out = plot_ee_path_3d(ee, {"a1": ee[0], "c1": ee[39]}, tmp_path / "ee.png",
                          pipe_attached=att, pipe_ends=pipe_end_positions(w.robot, q),
                          outline=scene_outline(w.scene, with_grasp_pipe=False))
    img = _rgb(out)
    blue = (abs(img[..., 0] - 31) < 25) & (abs(img[..., 1] - 119) < 25) & \
        (abs(img[..., 2] - 180) < 25)
    red = (img[..., 0] > 190) & (img[..., 1] < 70) & (img[..., 2] < 70)
    assert blue.sum() > 200 and red.sum() > 100      # both parts visible
    purple = (abs(img[..., 0] - 148) < 25) & (abs(img[..., 1] - 103) < 25) & \
        (abs(img[..., 2] - 189) < 25)
    assert purple.sum() > 100                          # a pipe-end trace
    with pytest.raises(ValueError, match="pipe_ends"):
        plot_ee_path_3d(ee, {}, tmp_path / "x.png", pipe_ends=(ee[:3], ee[:3]))


@pytest.mark.slow
def test_key_poses_draw_the_bodies_as_solids(tmp_path, roadway_world):
    w = roadway_world
    faces, colors = arm_faces(w.robot, w.q("f"), pipe_attached=True)
    assert len(faces) == len(colors) > 100
    pts = np.vstack(faces)
    # The solids reach as far as the held pipe: half its length either side of the TCP.
    tcp = w.robot.fk(w.q("f"))[:3, 3]
    assert np.max(np.abs(pts[:, 0] - tcp[0])) == pytest.approx(0.5 * w.robot.pipe.length,
                                                               abs=1e-9)
    without, _ = arm_faces(w.robot, w.q("f"), pipe_attached=False)
    assert len(without) < len(faces)
    out = plot_key_poses(w, [("a1", w.q("a1"), False), ("f", w.q("f"), True)],
                         tmp_path / "kp.png")
    img = _rgb(out)
    green = (img[..., 1] > 100) & (img[..., 1] > img[..., 0] + 40) & \
        (img[..., 1] > img[..., 2] + 40)
    body = img[green]
    body = body[(body[:, 0] < 120) & (body[:, 2] < 120)]     # not blended with the paper
    assert len(body) > 1500
    _, counts = np.unique(body // 8, axis=0, return_counts=True)
    # Lit solids: no one shade dominates (flat-coloured stick lines: 80 % one shade).
    assert counts.max() < 0.5 * len(body)


@pytest.mark.slow
def test_workspace_panel_a_shows_the_pipe_level_samples_over_the_free_ones(tmp_path):
    rng = np.random.default_rng(0)
    free = rng.normal(size=(4000, 3))
    level = 0.8 * rng.normal(size=(4000, 3))
    img = _rgb(plot_workspace(free, level, tmp_path / "ws.png"))
    h, w, _ = img.shape
    a = img[: h // 2, : w // 2]
    r, g, b = a[..., 0], a[..., 1], a[..., 2]
    red = ((r > 180) & (g < 120) & (b < 120)).sum()
    cyan = ((g > 180) & (b > 180) & (g - r > 40)).sum()
    # Drawn under the large free cloud (the old order), red was < 10 % of the dots.
    assert red / (red + cyan) > 0.4
    assert cyan > 500                                  # and the free samples still show
