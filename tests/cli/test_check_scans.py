"""``check`` with a scanner's file as the roadway's cloud: a bad scan exits 2 with one line;
a good one is reported as raw points, voxels, resolution and load time."""

from __future__ import annotations

import struct

import laspy
import numpy as np
import pytest
import yaml

from asdtrrt_ompl.cli.main import main
from asdtrrt_ompl.model.pointcloud import generate_point_cloud
from asdtrrt_ompl.problem.roadway import load_problem


def _problem_with(tmp_path, roadway_path, cloud: dict):
    data = yaml.safe_load(roadway_path.read_text())
    data["scene"]["point_cloud"] = cloud
    path = tmp_path / "scan_problem.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def _las(path, points_m):
    header = laspy.LasHeader(point_format=3, version="1.2")
    header.scales = np.array([1e-4, 1e-4, 1e-4])
    header.offsets = np.floor(points_m.min(axis=0))
    las = laspy.LasData(header)
    las.x, las.y, las.z = points_m.T
    las.write(str(path))
    return path


def test_a_las_whose_header_lies_exits_2_with_one_line(tmp_path, capsys, roadway_path):
    scan = _las(tmp_path / "scan.las", np.random.default_rng(1).uniform(0, 5, (400, 3)))
    data = bytearray(scan.read_bytes())
    data[107:111] = struct.pack("<I", 10_000_000)          # the point count, LAS 1.2
    scan.write_bytes(bytes(data))
    problem = _problem_with(tmp_path, roadway_path, {"file": scan.name})
    assert main(["check", str(problem)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    assert err[0].startswith(f"error: {problem}: scene.point_cloud.file: {scan}: truncated or "
                             "a lying header: it declares 10000000 points"), err[0]


def test_a_pcd_whose_points_line_lies_exits_2_with_one_line(tmp_path, capsys, roadway_path):
    scan = tmp_path / "scan.pcd"
    scan.write_text("VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                    "WIDTH 5\nHEIGHT 1\nPOINTS 5\nDATA ascii\n1 2 3\n4 5 6\n")
    problem = _problem_with(tmp_path, roadway_path, {"file": scan.name})
    assert main(["check", str(problem)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [f"error: {problem}: scene.point_cloud.file: {scan}: PCD header says "
                   "POINTS 5, the ASCII data has 2 rows (truncated?)"], err


def test_a_scan_beyond_the_octree_names_unit_and_transform(tmp_path, capsys, roadway_path):
    scan = tmp_path / "scan.npy"
    np.save(scan, np.array([[0.0, 0.0, 0.0], [4.0e6, 1.0e3, 0.0]]))     # survey metres
    problem = _problem_with(tmp_path, roadway_path, {"file": scan.name, "unit": "m"})
    assert main(["check", str(problem)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith(f"error: {problem}: scene.point_cloud: "
                                               "scan.npy has a point at"), err
    assert "check scene.point_cloud.unit and transform" in err[0]


@pytest.mark.slow
def test_check_reports_a_laz_scan_in_metres_moved_into_the_roadway(tmp_path, capsys,
                                                                   roadway_path):
    """The shipped problem's generated cloud, written as a LAZ in metres 100 m away and
    brought back by the transform: check passes and reports the raw count and voxels."""
    problem = load_problem(roadway_path)
    points = generate_point_cloud(problem.scene, problem.scene.point_cloud)
    scan = _las(tmp_path / "scan.laz", points + np.array([100.0, 0.0, 0.0]))
    path = _problem_with(tmp_path, roadway_path, {
        "file": scan.name, "unit": "m", "resolution": 50,
        "transform": {"xyz": [-100_000, 0, 0], "rpy": [0, 0, 0]}})
    assert main(["check", str(path)]) == 0
    out = capsys.readouterr().out
    line = next(t for t in out.splitlines() if t.startswith("cloud "))
    assert f"{scan}: 6000 points -> " in line and " voxels of 50 mm in " in line, line
