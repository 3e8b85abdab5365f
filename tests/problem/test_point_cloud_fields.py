"""``scene.point_cloud`` of a scanner's file: unit, transform, resolution and crop margin are
validated, each fault one line naming the file and the field."""

from __future__ import annotations

import numpy as np
import pytest

from asdtrrt_ompl.errors import ProblemError
from asdtrrt_ompl.problem.point_cloud import rpy_matrix
from asdtrrt_ompl.problem.roadway import load_problem


@pytest.fixture
def with_scan(tmp_path, roadway_data):
    """load(point_cloud fields, suffix) -> the problem's PointCloudSpec (a tiny scan file)."""

    def load(fields: dict, suffix: str = ".npy"):
        scan = tmp_path / f"scan{suffix}"
        scan.write_bytes(b"points")                # only its existence is checked here
        roadway_data["scene"]["point_cloud"] = {"file": scan.name, **fields}
        return load_problem(tmp_path / "p.yaml", roadway_data).scene.point_cloud

    return load


def test_defaults_unit_by_format_resolution_50_mm_no_transform_no_crop(with_scan):
    pc = with_scan({})
    assert (pc.unit, pc.unit_scale, pc.resolution, pc.transform, pc.crop_margin) == \
        ("mm", 1e-3, 0.05, None, None)
    assert np.array_equal(pc.transform_matrix(), np.eye(4))
    for suffix in (".las", ".laz", ".e57"):              # the survey formats are in metres
        assert with_scan({}, suffix).unit == "m"
    for suffix in (".ply", ".pcd", ".csv"):
        assert with_scan({}, suffix).unit == "mm"
    assert with_scan({"unit": "ft", "resolution": 80, "crop_margin": 500}, ".las").unit == "ft"


def test_xyz_rpy_and_matrix_give_the_same_transform(with_scan):
    a = with_scan({"transform": {"xyz": [1000, -2000, 300], "rpy": [10, -20, 95]}})
    T = np.array(a.transform)
    R = rpy_matrix(*np.radians([10, -20, 95]))
    assert np.allclose(T[:3, :3], R) and np.allclose(T[:3, 3], [1.0, -2.0, 0.3])
    rows = np.eye(4)
    rows[:3, :3], rows[:3, 3] = R, [1000, -2000, 300]
    b = with_scan({"transform": {"matrix": np.round(rows, 7).tolist()}})
    assert np.allclose(np.array(b.transform), T, atol=1e-6)
    # The matrix is made an exact rotation (its rounding removed).
    Rb = np.array(b.transform)[:3, :3]
    assert np.allclose(Rb.T @ Rb, np.eye(3), atol=1e-12)


def test_survey_offsets_far_beyond_the_roadway_are_allowed(with_scan):
    pc = with_scan({"unit": "m", "transform": {"xyz": [-5.0e8, -4.1e9, 0]}}, ".laz")
    assert np.allclose(np.array(pc.transform)[:3, 3], [-5.0e5, -4.1e6, 0.0])


@pytest.mark.parametrize("fields, where, words", [
    ({"unit": "yard"}, "scene.point_cloud.unit", "must be one of mm, cm, m, in, ft"),
    ({"resolution": 0}, "scene.point_cloud.resolution", "must be positive"),
    ({"resolution": 0.001}, "scene.point_cloud.resolution", "too fine for the roadway"),
    ({"crop_margin": -5}, "scene.point_cloud.crop_margin", "at least 0"),
    ({"transform": {"xyz": [0, 0]}}, "scene.point_cloud.transform.xyz", "expected 3 numbers"),
    ({"transform": {"rpy": [0, 0, float("nan")]}}, "scene.point_cloud.transform.rpy[2]",
     "must be finite"),
    ({"transform": {"xyz": [1e11, 0, 0]}}, "scene.point_cloud.transform.xyz[0]", "at most"),
    ({"transform": {"matrix": [[1, 0, 0, 0]] * 3}}, "scene.point_cloud.transform.matrix",
     "expected 4 rows of 4 numbers"),
    ({"transform": {"matrix": [[1, 0, 0], [0, 1, 0], [0, 0, 1], [0, 0, 0]]}},
     "scene.point_cloud.transform.matrix[0]", "expected 4 numbers"),
    ({"transform": {"matrix": np.diag([2.0, 2.0, 2.0, 1.0]).tolist()}},
     "scene.point_cloud.transform.matrix", "not a rotation"),
    ({"transform": {"matrix": np.diag([1.0, -1.0, 1.0, 1.0]).tolist()}},
     "scene.point_cloud.transform.matrix", "a reflection"),
    ({"transform": {"matrix": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 1, 1]]}},
     "scene.point_cloud.transform.matrix", "last row must be [0, 0, 0, 1]"),
    ({"transform": {"matrix": np.eye(4).tolist(), "xyz": [0, 0, 0]}},
     "scene.point_cloud.transform.matrix", "either matrix or xyz and rpy"),
    ({"transform": {"matrix": [[1, 0, 0, float("inf")], [0, 1, 0, 0], [0, 0, 1, 0],
                               [0, 0, 0, 1]]}},
     "scene.point_cloud.transform.matrix[0][3]", "must be finite"),
    ({"transform": {"xyz": [0, 0, 0], "scale": 2}}, "scene.point_cloud.transform.scale",
     "unknown field"),
])
def test_bad_point_cloud_fields_are_one_line(with_scan, fields, where, words):
    with pytest.raises(ProblemError) as info:
        with_scan(fields)
    message = str(info.value)
    assert "\n" not in message
    assert message.startswith(f"{where}: ") or f"p.yaml: {where}: " in message, message
    assert words in message, message


def test_scan_fields_belong_to_a_file_and_suffixes_are_checked(tmp_path, roadway_data):
    roadway_data["scene"]["point_cloud"]["unit"] = "m"          # the generated cloud
    with pytest.raises(ProblemError, match=r"p.yaml: scene.point_cloud.unit: unknown field"):
        load_problem(tmp_path / "p.yaml", roadway_data)
    other = tmp_path / "scan.xyz"
    other.write_text("1 2 3\n")
    roadway_data["scene"]["point_cloud"] = {"file": other.name}
    with pytest.raises(ProblemError, match=r"p.yaml: scene.point_cloud.file: unsupported "
                                           r"point file type '.xyz' \(use .las, .laz, .e57"):
        load_problem(tmp_path / "p.yaml", roadway_data)
