"""Point files: the formats ``plyfile`` and NumPy add, and every kind of bad file as one line."""

from __future__ import annotations

import pickle
import time
from pathlib import Path

import numpy as np
import plyfile
import pytest

from asdtrrt_ompl.errors import ProblemError
from asdtrrt_ompl.model.pointcloud import MAX_FILE_POINTS, load_points

#: Seconds within which a bad input must be refused: a guard against the hangs of
#: 30-40 s seen before (not a speed test; the work takes a fraction of a second).
HANG = 10.0


def _points_mm(n=40, seed=5):
    return np.random.default_rng(seed).uniform(-3000, 3000, (n, 3))


def _ply(path: Path, pts: np.ndarray, *, text: bool, byte_order: str = "<",
         dtype: str = "f4", extra=()) -> Path:
    fields = [("x", dtype), ("y", dtype), ("z", dtype), *extra]
    table = np.zeros(len(pts), dtype=fields)
    table["x"], table["y"], table["z"] = pts.T
    plyfile.PlyData([plyfile.PlyElement.describe(table, "vertex")], text=text,
                    byte_order=byte_order).write(str(path))
    return path


@pytest.mark.parametrize("label, byte_order, dtype, text", [
    ("binary big-endian float", ">", "f4", False),
    ("binary big-endian double", ">", "f8", False),
    ("binary little-endian int32", "<", "i4", False),
    ("ascii double", "=", "f8", True),
])
def test_ply_files_of_every_encoding_load(tmp_path, label, byte_order, dtype, text):
    pts = np.round(_points_mm(), 0 if dtype.startswith("i") else 3)
    f = _ply(tmp_path / "scan.ply", pts, text=text, byte_order=byte_order, dtype=dtype,
             extra=[("intensity", "u1")])
    got = load_points(f)
    assert got.shape == pts.shape
    assert np.allclose(got, pts.astype(dtype).astype(float) * 1e-3, atol=1e-6)


def test_csv_with_header_comments_and_spaces(tmp_path):
    f = tmp_path / "scan.csv"
    f.write_text("# scanner export\n\nx, y, z\n1, 2, 3  # first\n4,5,6\n")
    assert np.allclose(load_points(f), [[1e-3, 2e-3, 3e-3], [4e-3, 5e-3, 6e-3]])


def _bad_files(tmp_path: Path) -> dict[str, tuple[Path, str]]:
    """Fourteen and more kinds of unusable point file -> (path, words in the message)."""
    d = tmp_path
    cases: dict[str, tuple[Path, str]] = {}

    def npy(name, array, words, **kw):
        path = d / f"{name}.npy"
        np.save(path, array, **kw)
        cases[name] = (path, words)

    def raw(name, suffix, content, words):
        path = d / f"{name}{suffix}"
        (path.write_bytes if isinstance(content, bytes) else path.write_text)(content)
        cases[name] = (path, words)

    npy("pickled_objects", np.array([[{"a": 1}, None, 3]], dtype=object),
        "pickled Python objects", allow_pickle=True)
    raw("plain_pickle", ".npy", pickle.dumps([[1, 2, 3]]), "not a .npy array file (a pickle)")
    npy("two_columns", np.zeros((5, 2)), "N×3")
    npy("one_dimensional", np.zeros(9), "N×3")
    npy("three_dimensional", np.zeros((2, 3, 3)), "N×3")
    npy("no_rows", np.zeros((0, 3)), "empty")
    npy("nan", np.array([[1.0, np.nan, 2.0]] * 3), "not finite")
    npy("inf", np.array([[1.0, 2.0, np.inf]]), "not finite")
    npy("strings", np.array([["a", "b", "c"]]), "real numbers")
    npy("complex", np.ones((2, 3), dtype=complex), "real numbers")
    npy("structured", np.zeros(3, dtype=[("x", "f4"), ("y", "f4"), ("z", "f4")]), "N×3")
    raw("zero_bytes", ".npy", b"", "empty (0 bytes)")
    raw("not_npy", ".npy", "not an array", "not a .npy array file")
    zipped = d / "archive.npy"
    np.savez(zipped, points=np.zeros((3, 3)))
    (d / "archive.npy.npz").rename(zipped)
    cases["npz_as_npy"] = (zipped, "an .npz archive")
    header_only = d / "truncated_npy.npy"
    np.save(header_only, np.zeros((1000, 3)))
    header_only.write_bytes(header_only.read_bytes()[:200])
    cases["truncated_npy"] = (header_only, "truncated")
    raw("text_in_csv", ".csv", "1,2,3\n4,five,6\n", "'five'")
    raw("ragged_csv", ".csv", "1,2,3\n4,5\n", "cannot read points")
    raw("header_only_csv", ".csv", "x,y,z\n", "empty")
    raw("semicolon_csv", ".csv", "1;2;3\n", "cannot read points")
    raw("latin1_csv", ".csv", b"1,2,3\n4,\xe9,6\n", "cannot read points")
    raw("zero_bytes_csv", ".csv", b"", "empty (0 bytes)")
    good = _ply(d / "good.ply", _points_mm(10), text=False)
    raw("truncated_ply", ".ply", good.read_bytes()[:-20], "truncated")
    raw("ascii_ply_short_rows", ".ply", "ply\nformat ascii 1.0\nelement vertex 2\n"
        "property float x\nproperty float y\nproperty float z\nend_header\n1 2 3\n4 5\n",
        ".ply:")
    raw("ply_without_z", ".ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
        "property float y\nend_header\n1 2\n", "lacks property z")
    raw("ply_without_vertex", ".ply", "ply\nformat ascii 1.0\nelement face 0\n"
        "property list uchar int vertex_indices\nend_header\n", "no vertex element")
    raw("not_ply", ".ply", "solid cube\nfacet normal 0 0 1\n", "not a valid PLY file")
    raw("ply_claims_4e8_vertices", ".ply",
        good.read_bytes().replace(b"element vertex 10", b"element vertex 400000000"),
        ".ply:")
    raw("unknown_suffix", ".xyz", "1 2 3\n", "unsupported point file type")
    cases["missing"] = (d / "absent.npy", "not found")
    cases["directory"] = (d, "not found")
    return cases


def test_every_kind_of_bad_point_file_is_one_line(tmp_path):
    cases = _bad_files(tmp_path)
    assert len(cases) >= 14
    for label, (path, words) in cases.items():
        start = time.monotonic()
        with pytest.raises(ProblemError) as info:
            load_points(path)
        message = str(info.value)
        assert time.monotonic() - start < HANG, label
        assert "\n" not in message and len(message) < 400, (label, message)
        assert message.startswith(str(path)), (label, message)
        assert words in message, (label, message)


def test_a_header_claiming_too_many_rows_is_refused_before_reading(tmp_path):
    big = tmp_path / "claims.npy"
    with big.open("wb") as f:             # a valid header for MAX+1 rows, no data at all
        np.lib.format.write_array_header_1_0(
            f, {"descr": "<f8", "fortran_order": False, "shape": (MAX_FILE_POINTS + 1, 3)})
    with pytest.raises(ProblemError) as info:
        load_points(big)
    message = str(info.value)
    assert str(big) in message and "\n" not in message
