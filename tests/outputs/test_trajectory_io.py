"""Trajectory CSV (columns, units, round trip) and the Fig 17 / Fig 20 plots."""

from __future__ import annotations

import numpy as np
import pytest

from asdtrrt_ompl.outputs.plots import plot_ee_path_3d, plot_joint_curves
from asdtrrt_ompl.outputs.trajectory_csv import (
    csv_columns,
    read_trajectory_csv,
    write_trajectory_csv,
)
from asdtrrt_ompl.trajectory import retime_quintic

DEG = np.pi / 180.0
V_MAX = np.array([20 * DEG, 20 * DEG, 0.25, 20 * DEG, 20 * DEG, 20 * DEG])
TYPES = ["revolute", "revolute", "prismatic", "revolute", "revolute", "revolute"]
EXPECTED = (
    "t,j1,j2,j3,j4,j5,j6,j1_vel,j2_vel,j3_vel,j4_vel,j5_vel,j6_vel,"
    "j1_acc,j2_acc,j3_acc,j4_acc,j5_acc,j6_acc,ee_x,ee_y,ee_z,pipe_attached"
).split(",")


@pytest.fixture(scope="module")
def samples():
    rng = np.random.default_rng(7)
    w = np.cumsum(rng.uniform(-0.4, 0.4, size=(5, 6)), axis=0)
    w[:, 2] = np.abs(w[:, 2]) + 2.5  # joint 3 is a stroke in metres
    traj = retime_quintic(w, V_MAX, V_MAX)
    times, q, qd, qdd = traj.sample_uniform(0.1)
    ee = np.column_stack([np.cos(q[:, 0]), np.sin(q[:, 0]), q[:, 2]])  # any smooth xyz [m]
    attached = times >= traj.knot_times[2]
    return times, q, qd, qdd, ee, attached, traj


def test_csv_columns_exact():
    assert csv_columns() == EXPECTED


def test_csv_round_trip(tmp_path, samples):
    times, q, qd, qdd, ee, attached, _ = samples
    out = write_trajectory_csv(tmp_path / "out" / "trajectory.csv", times, q, qd, qdd, ee,
                               attached)
    header = out.read_text().splitlines()[0]
    assert header.split(",") == EXPECTED
    table = read_trajectory_csv(out)
    np.testing.assert_allclose(table.times, times, rtol=1e-11, atol=1e-12)
    for got, want in ((table.q, q), (table.qd, qd), (table.qdd, qdd), (table.ee_xyz, ee)):
        np.testing.assert_allclose(got, want, rtol=1e-11, atol=1e-12)
    np.testing.assert_array_equal(table.pipe_attached, attached)
    assert set(np.loadtxt(out, delimiter=",", skiprows=1)[:, -1]) == {0.0, 1.0}
    # No temporary files left next to the result.
    assert [p.name for p in out.parent.iterdir()] == ["trajectory.csv"]


def test_csv_rejects_bad_shapes_and_headers(tmp_path, samples):
    times, q, qd, qdd, ee, attached, _ = samples
    with pytest.raises(ValueError, match="qd"):
        write_trajectory_csv(tmp_path / "x.csv", times, q, qd[:-1], qdd, ee, attached)
    with pytest.raises(ValueError, match="ee_xyz"):
        write_trajectory_csv(tmp_path / "x.csv", times, q, qd, qdd, ee[:, :2], attached)
    assert not (tmp_path / "x.csv").exists()
    bad = tmp_path / "bad.csv"
    bad.write_text("t,j1,j2\n0,0,0\n")
    with pytest.raises(ValueError, match="unexpected columns"):
        read_trajectory_csv(bad)


@pytest.mark.slow
def test_plots_written(tmp_path, samples):
    times, q, qd, qdd, ee, attached, traj = samples
    # Limits change over time (derated while carrying), drawn as steps.
    v = np.where(attached[:, None], 0.75 * V_MAX, V_MAX)
    p1 = plot_joint_curves(times, q, qd, qdd, TYPES, v, v, tmp_path / "joints.png",
                           events={"grasp": traj.knot_times[2]})
    keys = {"a1": ee[0], "c1": ee[len(ee) // 2], "e": ee[-1]}
    p2 = plot_ee_path_3d(ee, keys, tmp_path / "ee.png", pipe_attached=attached)
    for p in (p1, p2):
        data = p.read_bytes()
        assert len(data) > 10_000 and data[:8] == b"\x89PNG\r\n\x1a\n"
    with pytest.raises(ValueError, match="joint_types"):
        plot_joint_curves(times, q, qd, qdd, TYPES[:5], V_MAX, V_MAX, tmp_path / "j2.png")
