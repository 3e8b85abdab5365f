"""Scanners' files: every format reads back to the same voxels; units, transforms and poses
are applied; every corrupt, truncated or lying file is one line (files made in tmp_path)."""

from __future__ import annotations

import dataclasses
import struct
import time

import numpy as np
import pytest

from asdtrrt_ompl.errors import ProblemError
from asdtrrt_ompl.model.scan_load import load_scan, scan_chunks
from asdtrrt_ompl.model.voxels import voxel_downsample
from asdtrrt_ompl.problem.point_cloud import PointCloudSpec, rpy_matrix

RES = 0.05
#: Every format and encoding the conftest's ``write_scan`` writes.
SCAN_FORMATS = ("npy", "csv", "ply_ascii", "ply_binary", "pcd_ascii", "pcd_binary",
                "pcd_compressed", "las", "laz", "e57")
#: Seconds within which a bad file must be refused (a guard against hangs, not a speed test).
HANG = 10.0


def _points_m(n=3000, seed=3, spread=60):
    """Points [m] each well inside its voxel (0.1 .. 0.9 of a leaf from its low faces), so
    float32 (PLY, PCD, E57) and LAS's 0.1 mm integers keep every one in its leaf."""
    rng = np.random.default_rng(seed)
    keys = rng.integers(-spread, spread, (n, 3))
    return (keys + rng.uniform(0.1, 0.9, (n, 3))) * RES


def _spec(path, **kw) -> PointCloudSpec:
    return PointCloudSpec(resolution=RES, file=path, **kw)


@pytest.mark.parametrize("fmt", SCAN_FORMATS)
def test_every_format_reads_back_to_the_same_voxels(tmp_path, scan_writer, fmt):
    write, suffix = scan_writer
    pts = _points_m()
    metres = fmt in ("las", "laz", "e57")
    path = write(tmp_path / f"scan{suffix(fmt)}", pts if metres else pts * 1e3, fmt)
    got = load_scan(_spec(path, unit="m" if metres else "mm"), chunk=700)  # several chunks
    want = voxel_downsample(pts, RES)
    assert got.stats.raw_points == len(pts)
    assert got.stats.voxels == len(want) < len(pts)
    assert np.array_equal(got.centres, want)
    assert got.stats.source == str(path) and got.stats.resolution == RES


@pytest.mark.parametrize("unit, size", [("mm", 1e-3), ("cm", 1e-2), ("m", 1.0),
                                        ("in", 0.0254), ("ft", 0.3048)])
def test_the_scan_unit_is_applied(tmp_path, scan_writer, unit, size):
    write, _ = scan_writer
    pts = _points_m(500)
    path = write(tmp_path / "scan.csv", pts / size, "csv")
    got = load_scan(_spec(path, unit=unit))
    assert np.array_equal(got.centres, voxel_downsample(pts, RES))


def test_the_transform_takes_the_scan_into_the_roadway_frame(tmp_path, scan_writer):
    write, _ = scan_writer
    rng = np.random.default_rng(8)
    roadway = _points_m(800)
    R = rpy_matrix(0.3, -0.2, 1.1)
    t = np.array([412.5, -17.25, 3.0])
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R, t
    scan = (roadway - t) @ R                       # the same points in the scan's frame
    path = write(tmp_path / "scan.npy", scan * 1e3 + rng.normal(0, 1e-9, scan.shape), "npy")
    got = load_scan(_spec(path, transform=tuple(map(tuple, T))))
    assert np.array_equal(got.centres, voxel_downsample(roadway, RES))


def test_las_scales_and_offsets_are_applied(tmp_path, scan_writer):
    """Survey coordinates (UTM-like, 500 km east) come back through the header's scale and
    offset, and a transform brings them to the roadway."""
    write, _ = scan_writer
    pts = _points_m(600)
    far = np.array([500_000.0, 4_100_000.0, 250.0])
    path = write(tmp_path / "survey.laz", pts + far, "laz")
    T = np.eye(4)
    T[:3, 3] = -far
    got = load_scan(_spec(path, unit="m", transform=tuple(map(tuple, T))))
    assert np.array_equal(got.centres, voxel_downsample(pts, RES))


def test_each_e57_scan_pose_is_applied(tmp_path, scan_writer):
    write, _ = scan_writer
    pts = _points_m(600, spread=30)
    half = 0.5 * 0.7
    q = np.array([np.cos(half), 0.0, 0.0, np.sin(half)])       # 0.7 rad about z
    t = np.array([2.0, -1.0, 0.5])
    R = rpy_matrix(0.0, 0.0, 0.7)
    local = (pts - t) @ R                                     # scan frame: pose maps it back
    path = write(tmp_path / "posed.e57", local, "e57", pose=(q, t))
    got = load_scan(_spec(path, unit="m"))
    assert np.array_equal(got.centres, voxel_downsample(pts, RES))


def _spherical_e57(path, r, az, el, invalid):
    """An E57 scan in spherical coordinates with an invalid-state field (pye57 writes only
    cartesian scans, so the nodes are made with its libE57 bindings)."""
    import uuid

    import pye57
    from pye57 import libe57

    e57 = pye57.E57(str(path), mode="w")
    f = e57.image_file
    scan = libe57.StructureNode(f)
    scan.set("guid", libe57.StringNode(f, f"{{{uuid.uuid4()}}}"))
    proto = libe57.StructureNode(f)
    for name, lo, hi in (("sphericalRange", 0.0, 100.0), ("sphericalAzimuth", -np.pi, np.pi),
                         ("sphericalElevation", -np.pi / 2, np.pi / 2)):
        proto.set(name, libe57.FloatNode(f, 0.0, libe57.E57_DOUBLE, lo, hi))
    proto.set("sphericalInvalidState", libe57.IntegerNode(f, 0, 0, 2))
    points = libe57.CompressedVectorNode(f, proto, libe57.VectorNode(f, True))
    scan.set("points", points)
    e57.data3d.append(scan)
    names = ["sphericalRange", "sphericalAzimuth", "sphericalElevation", "sphericalInvalidState"]
    arrays, buffers = e57.make_buffers(names, len(r))
    for name, values in zip(names, (r, az, el, invalid), strict=True):
        arrays[name][:] = values
    writer = points.writer(buffers)
    writer.write(len(r))
    writer.close()
    e57.close()
    return path


def test_spherical_e57_scans_are_converted_and_invalid_points_skipped(tmp_path):
    rng = np.random.default_rng(9)
    n = 700
    r, az, el = rng.uniform(1, 6, n), rng.uniform(-np.pi, np.pi, n), rng.uniform(-1.2, 1.2, n)
    invalid = (np.arange(n) % 9 == 0).astype(int)
    path = _spherical_e57(tmp_path / "spherical.e57", r, az, el, invalid)
    got = np.concatenate(list(scan_chunks(path, chunk=128)))
    xyz = np.c_[r * np.cos(el) * np.cos(az), r * np.cos(el) * np.sin(az), r * np.sin(el)]
    assert np.allclose(got, xyz[invalid == 0], atol=1e-12)


def test_crop_margin_drops_and_counts_points(tmp_path, scan_writer):
    write, _ = scan_writer
    pts = _points_m(1000)
    path = write(tmp_path / "scan.npy", pts * 1e3, "npy")
    box = (np.array([-1.0, -1.0, -1.0]), np.array([1.0, 1.0, 1.0]))
    got = load_scan(_spec(path), crop_box=box)
    inside = np.all((pts >= box[0]) & (pts <= box[1]), axis=1)
    assert got.stats.cropped_points == int((~inside).sum()) > 0
    assert got.stats.raw_points == len(pts)
    assert np.array_equal(got.centres, voxel_downsample(pts[inside], RES))


def test_pcd_nan_points_are_no_returns_and_skipped(tmp_path, scan_writer):
    write, _ = scan_writer
    pts = _points_m(200) * 1e3
    holes = pts.copy()
    holes[::7] = np.nan
    for fmt in ("pcd_ascii", "pcd_binary", "pcd_compressed"):
        path = write(tmp_path / f"{fmt}.pcd", holes, fmt)
        got = np.concatenate(list(scan_chunks(path)))
        assert np.allclose(got, pts[np.isfinite(holes).all(axis=1)], atol=1e-3), fmt


def test_our_pcd_reader_agrees_with_pypcd4(tmp_path):
    """pypcd4 (where installed) as an independent writer of all three encodings."""
    pypcd4 = pytest.importorskip("pypcd4")
    pts = _points_m(300).astype(np.float32)
    for encoding in ("ascii", "binary", "binary_compressed"):
        path = tmp_path / f"{encoding}.pcd"
        pypcd4.PointCloud.from_xyz_points(pts).save(path, encoding=pypcd4.Encoding(encoding))
        got = np.concatenate(list(scan_chunks(path)))
        assert np.allclose(got, pts, atol=1e-6), encoding


# -- corrupt, truncated and lying files -------------------------------------------------------
def _patched(path, old: bytes, new: bytes):
    data = path.read_bytes()
    assert old in data
    path.write_bytes(data.replace(old, new, 1))
    return path


def _bad_scans(tmp_path, write) -> dict[str, tuple[object, str]]:
    """Every kind of unusable scan -> (path, words the one line must hold)."""
    d = tmp_path
    pts = _points_m(300)
    mm = pts * 1e3
    cases = {}

    las = write(d / "lying.las", pts, "las")            # LAS 1.2: point count at byte 107
    data = bytearray(las.read_bytes())
    data[107:111] = struct.pack("<I", 5000)
    las.write_bytes(bytes(data))
    cases["las_count_lies"] = (las, "declares 5000 points")
    short = write(d / "short.las", pts, "las")
    short.write_bytes(short.read_bytes()[:-100])
    cases["las_truncated"] = (short, "truncated")
    laz = write(d / "short.laz", pts, "laz")
    laz.write_bytes(laz.read_bytes()[: len(laz.read_bytes()) // 2])
    cases["laz_truncated"] = (laz, "truncated or corrupt")
    lazlie = write(d / "lying.laz", pts, "laz")
    data = bytearray(lazlie.read_bytes())
    data[107:111] = struct.pack("<I", 5000)
    lazlie.write_bytes(bytes(data))
    cases["laz_count_lies"] = (lazlie, "5000")
    (d / "garbage.las").write_bytes(b"LASF" + b"\0" * 60)
    cases["las_garbage"] = (d / "garbage.las", "not a valid LAS/LAZ file")
    (d / "text.laz").write_text("x,y,z\n1,2,3\n")
    cases["laz_not_las"] = (d / "text.laz", "not a valid LAS/LAZ file")

    e57 = write(d / "short.e57", pts, "e57")
    e57.write_bytes(e57.read_bytes()[: len(e57.read_bytes()) // 2])
    cases["e57_truncated"] = (e57, "not a valid E57 file")
    (d / "garbage.e57").write_bytes(b"ASTM-E57" + b"\x07" * 3000)
    cases["e57_garbage"] = (d / "garbage.e57", "not a valid E57 file")

    for fmt in ("ply_binary", "ply_ascii"):
        ply = _patched(write(d / f"{fmt}.ply", mm, fmt), b"element vertex 300",
                       b"element vertex 9000000")
        cases[f"{fmt}_count_lies"] = (ply, "truncated")
    (d / "mesh.ply").write_text("ply\nformat binary_little_endian 1.0\nelement vertex 5\n"
                                "property float x\nproperty float y\nend_header\n")
    cases["ply_without_z"] = (d / "mesh.ply", "lacks property z")

    cases["pcd_binary_points_lie"] = (_patched(write(d / "b.pcd", mm, "pcd_binary"),
                                               b"POINTS 300", b"POINTS 900"), "POINTS 900")
    both = _patched(write(d / "b2.pcd", mm, "pcd_binary"), b"POINTS 300", b"POINTS 900")
    cases["pcd_binary_size_lies"] = (_patched(both, b"WIDTH 300", b"WIDTH 900"),
                                     "the binary data holds 300 records")
    lie = write(d / "wh.pcd", mm, "pcd_binary")
    cases["pcd_width_lies"] = (_patched(lie, b"WIDTH 300", b"WIDTH 301"), "WIDTH x HEIGHT")
    asc = _patched(write(d / "a.pcd", mm, "pcd_ascii"), b"POINTS 300", b"POINTS 299")
    cases["pcd_ascii_points_lie"] = (_patched(asc, b"WIDTH 300", b"WIDTH 299"), "more rows")
    asc = _patched(write(d / "a2.pcd", mm, "pcd_ascii"), b"POINTS 300", b"POINTS 301")
    cases["pcd_ascii_too_few"] = (_patched(asc, b"WIDTH 300", b"WIDTH 301"), "has 300 rows")
    comp = _patched(write(d / "c.pcd", mm, "pcd_compressed"), b"POINTS 300", b"POINTS 400")
    cases["pcd_compressed_points_lie"] = (_patched(comp, b"WIDTH 300", b"WIDTH 400"),
                                          "the compressed data says")
    comp = write(d / "c2.pcd", mm, "pcd_compressed")
    comp.write_bytes(comp.read_bytes()[:-50])
    cases["pcd_compressed_truncated"] = (comp, "truncated")
    (d / "nofields.pcd").write_text("VERSION 0.7\nFIELDS a b\nSIZE 4 4\nTYPE F F\nWIDTH 1\n"
                                    "POINTS 1\nDATA ascii\n1 2\n")
    cases["pcd_without_xyz"] = (d / "nofields.pcd", "no field x y z")
    (d / "nodata.pcd").write_bytes(b"\x89PNG" + b"\0" * 100)
    cases["pcd_not_pcd"] = (d / "nodata.pcd", "not a PCD file")

    npy = write(d / "short.npy", mm, "npy")
    npy.write_bytes(npy.read_bytes()[:-8])
    cases["npy_truncated"] = (npy, "truncated")
    (d / "bad.csv").write_text("x,y,z\n1,2,3\n4,5\n")
    cases["csv_ragged"] = (d / "bad.csv", "from 3 to 2 in data row 2")
    (d / "word.csv").write_text("# a comment\n1,2,3\n\n4,5,6\n7,eight,9\n")
    cases["csv_word"] = (d / "word.csv", "'eight' to float64 in data row 3")
    return cases


def test_every_corrupt_truncated_or_lying_scan_is_one_line(tmp_path, scan_writer):
    write, _ = scan_writer
    cases = _bad_scans(tmp_path, write)
    formats = {path.suffix for path, _ in cases.values()}
    assert formats == {".las", ".laz", ".e57", ".ply", ".pcd", ".npy", ".csv"}
    for label, (path, words) in cases.items():
        start = time.monotonic()
        with pytest.raises(ProblemError) as info:
            load_scan(_spec(path, unit="m" if path.suffix in (".las", ".laz", ".e57")
                            else "mm"))
        message = str(info.value)
        assert time.monotonic() - start < HANG, label
        assert "\n" not in message and len(message) < 400, (label, message)
        assert message.startswith(str(path)), (label, message)
        assert words in message, (label, message)


def test_too_many_voxels_is_one_line_naming_the_resolution(tmp_path, scan_writer):
    write, _ = scan_writer
    path = write(tmp_path / "dense.npy", _points_m(2000) * 1e3, "npy")
    with pytest.raises(ProblemError) as info:
        load_scan(_spec(path), where="p.yaml: ", max_voxels=500, chunk=256)
    message = str(info.value)
    assert message.startswith("p.yaml: scene.point_cloud.resolution: dense.npy occupies more "
                              "than 500 voxels of 50 mm"), message
    assert "raise scene.point_cloud.resolution" in message and "\n" not in message
    # The same file at a coarser resolution fits.
    coarse = load_scan(dataclasses.replace(_spec(path), resolution=4.0), max_voxels=500)
    assert coarse.stats.voxels <= 500
