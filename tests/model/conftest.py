"""The model tests' short names for the session's roadway problem, arm and scene."""

from __future__ import annotations

import pytest


@pytest.fixture(scope="session")
def problem(roadway_problem):
    return roadway_problem


@pytest.fixture(scope="session")
def robot(roadway_robot):
    return roadway_robot


@pytest.fixture(scope="session")
def scene(roadway_scene):
    return roadway_scene


# -- scan files written at test time --------------------------------------------------------
def _pcd(path, points, data: str):
    import numpy as np

    pts = np.asarray(points, dtype="<f4")
    n = len(pts)
    # An extra field before x (intensity) and a padding field, as scanners and PCL write.
    header = (f"# .PCD v0.7\nVERSION 0.7\nFIELDS intensity x y z _\nSIZE 4 4 4 4 1\n"
              f"TYPE F F F F U\nCOUNT 1 1 1 1 2\nWIDTH {n}\nHEIGHT 1\n"
              f"VIEWPOINT 0 0 0 1 0 0 0\nPOINTS {n}\nDATA {data}\n").encode()
    record = np.dtype([("i", "<f4"), ("x", "<f4"), ("y", "<f4"), ("z", "<f4"), ("p", "u1", (2,))])
    table = np.zeros(n, dtype=record)
    table["i"] = 7.0
    table["x"], table["y"], table["z"] = pts.T
    if data == "ascii":
        body = "".join(f"7 {x!r} {y!r} {z!r} 0 0\n"
                       for x, y, z in pts.astype(float).tolist()).encode()
    elif data == "binary":
        body = table.tobytes()
    else:
        import struct

        import lzf

        raw = b"".join(np.ascontiguousarray(table[name]).tobytes() for name in record.names)
        packed = lzf.compress(raw)
        body = struct.pack("<II", len(packed), len(raw)) + packed
    path.write_bytes(header + body)


def write_scan(path, points, fmt: str, *, pose=None):
    """Write ``points`` (n×3, in the unit the caller means) as ``fmt``: npy, csv, ply_ascii,
    ply_binary, pcd_ascii, pcd_binary, pcd_compressed (binary_compressed), las, laz, e57.

    ``pose`` (E57 only): (quaternion w, x, y, z; translation) stored as the scan's pose.
    """
    from pathlib import Path

    import numpy as np

    path = Path(path)
    points = np.asarray(points, dtype=float)
    if fmt == "npy":
        np.save(path, points)
    elif fmt == "csv":
        np.savetxt(path, points, delimiter=",", header="x,y,z", comments="", fmt="%.17g")
    elif fmt.startswith("ply"):
        import plyfile

        table = np.zeros(len(points), dtype=[("x", "f4"), ("y", "f4"), ("z", "f4"),
                                             ("red", "u1")])
        table["x"], table["y"], table["z"] = points.T
        plyfile.PlyData([plyfile.PlyElement.describe(table, "vertex")],
                        text=fmt == "ply_ascii").write(str(path))
    elif fmt.startswith("pcd"):
        _pcd(path, points, {"pcd_ascii": "ascii", "pcd_binary": "binary",
                            "pcd_compressed": "binary_compressed"}[fmt])
    elif fmt in ("las", "laz"):
        import laspy

        header = laspy.LasHeader(point_format=3, version="1.2")
        header.scales = np.array([1e-4, 1e-4, 1e-4])
        header.offsets = np.floor(points.min(axis=0)) if len(points) else np.zeros(3)
        las = laspy.LasData(header)
        las.x, las.y, las.z = points.T
        las.write(str(path))
    elif fmt == "e57":
        import pye57

        e57 = pye57.E57(str(path), mode="w")
        data = {"cartesianX": points[:, 0].copy(), "cartesianY": points[:, 1].copy(),
                "cartesianZ": points[:, 2].copy()}
        if pose is None:
            e57.write_scan_raw(data)
        else:
            e57.write_scan_raw(data, rotation=np.asarray(pose[0], dtype=float),
                               translation=np.asarray(pose[1], dtype=float))
        e57.close()
    else:
        raise ValueError(fmt)
    return path


def scan_suffix(fmt: str) -> str:
    return "." + fmt.split("_")[0]


@pytest.fixture(scope="session")
def scan_writer():
    """:func:`write_scan` and :func:`scan_suffix`, for the scan tests."""
    return write_scan, scan_suffix
