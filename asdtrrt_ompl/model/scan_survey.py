"""The survey scanners' formats: LAS / LAZ (``laspy``, LAZ through ``lazrs``) and E57
(``pye57``), read in chunks.

LAS stores integer coordinates with a scale and an offset per axis in its header; the
points read here are ``x, y, z`` (scaled and offset, the file's unit), never the raw
integers ``X, Y, Z``.  An uncompressed LAS whose header declares more points than the file
holds is refused before any is read; a LAZ stream that ends early is refused when it does.

An E57 file holds one or more scans, each with its own pose (a rotation quaternion and a
translation, from the scan's frame to the file's); every scan's cartesian points (or its
spherical ones, converted) are read in chunks from libE57's compressed-vector reader, its
invalid points (``cartesianInvalidState`` / ``sphericalInvalidState`` non-zero) skipped, and
its pose applied.  E57 coordinates are metres by the standard.
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import numpy as np

from asdtrrt_ompl.errors import ProblemError
from asdtrrt_ompl.model.scan_arrays import first_line

_CARTESIAN = ("cartesianX", "cartesianY", "cartesianZ")
_SPHERICAL = ("sphericalRange", "sphericalAzimuth", "sphericalElevation")


# -- LAS / LAZ ------------------------------------------------------------------------------
def read_las(path: Path, chunk: int) -> Iterator[np.ndarray]:
    """Chunks of a LAS or LAZ file's points (float64 n×3, scaled and offset)."""
    import laspy

    backends = tuple(b for b in (laspy.LazBackend.LazrsParallel, laspy.LazBackend.Lazrs)
                     if b.is_available())
    try:
        reader = laspy.open(str(path), laz_backend=backends or None)
    except (laspy.errors.LaspyException, ValueError, OSError) as exc:
        raise ProblemError(f"{path}: not a valid LAS/LAZ file: {first_line(exc)}") from None
    with reader:
        header = reader.header
        count = int(header.point_count)
        if header.are_points_compressed and not backends:
            raise ProblemError(f"{path}: reading LAZ needs the lazrs package (pip install "
                               "lazrs)")
        if not header.are_points_compressed:
            need = int(header.offset_to_point_data) + count * header.point_format.size
            size = path.stat().st_size
            if size < need:
                raise ProblemError(f"{path}: truncated or a lying header: it declares {count} "
                                   f"points of {header.point_format.size} bytes from byte "
                                   f"{header.offset_to_point_data} ({need} bytes), the file "
                                   f"holds {size}")
        done = 0
        try:
            for points in reader.chunk_iterator(chunk):
                part = np.stack([np.asarray(points.x, dtype=float),
                                 np.asarray(points.y, dtype=float),
                                 np.asarray(points.z, dtype=float)], axis=1)
                done += len(part)
                yield part
        except ProblemError:
            raise
        except Exception as exc:        # lazrs, laspy, numpy: a body that ends early
            raise ProblemError(f"{path}: truncated or corrupt point data after {done} of "
                               f"{count} points: {first_line(exc)}") from None
        if done != count:
            raise ProblemError(f"{path}: truncated: the header declares {count} points, the "
                               f"file held {done}")


# -- E57 --------------------------------------------------------------------------------------
def read_e57(path: Path, chunk: int) -> Iterator[np.ndarray]:
    """Chunks of every scan of an E57 file (float64 n×3, poses applied, metres)."""
    import pye57

    try:
        e57 = pye57.E57(str(path))
    except Exception as exc:            # libE57's E57Exception: bad length, not E57, ...
        raise ProblemError(f"{path}: not a valid E57 file: {first_line(exc)}") from None
    try:
        if e57.scan_count == 0:
            raise ProblemError(f"{path}: the E57 file holds no scan")
        for index in range(e57.scan_count):
            yield from _e57_scan(path, e57, index, chunk)
    finally:
        e57.close()


def _e57_scan(path: Path, e57, index: int, chunk: int) -> Iterator[np.ndarray]:
    from pye57 import libe57

    try:
        header = e57.get_header(index)
        fields = set(header.point_fields)
    except Exception as exc:
        raise ProblemError(f"{path}: scan {index}: unreadable header: {first_line(exc)}"
                           ) from None
    if all(f in fields for f in _CARTESIAN):
        names, invalid = list(_CARTESIAN), "cartesianInvalidState"
    elif all(f in fields for f in _SPHERICAL):
        names, invalid = list(_SPHERICAL), "sphericalInvalidState"
    else:
        raise ProblemError(f"{path}: scan {index} has neither cartesian nor spherical "
                           f"coordinates (fields {', '.join(sorted(fields))})")
    if invalid in fields:
        names.append(invalid)
    rotation, translation = _pose(path, header, index)
    count, done = int(header.point_count), 0
    try:
        arrays, buffers = e57.make_buffers(names, max(1, min(chunk, count)))
        reader = header.points.reader(buffers)
    except Exception as exc:
        raise ProblemError(f"{path}: scan {index}: cannot read points: {first_line(exc)}"
                           ) from None
    try:
        while True:
            try:
                n = reader.read()
            except libe57.E57Exception as exc:
                raise ProblemError(f"{path}: scan {index}: truncated or corrupt after "
                                   f"{done} of {count} points: {first_line(exc)}") from None
            if n == 0:
                break
            done += n
            a, b, c = (np.array(arrays[f][:n], dtype=float) for f in names[:3])
            if names[0] == _SPHERICAL[0]:           # range, azimuth, elevation -> x, y, z
                a, b, c = (a * np.cos(c) * np.cos(b), a * np.cos(c) * np.sin(b),
                           a * np.sin(c))
            part = np.stack([a, b, c], axis=1)
            if invalid in arrays:
                part = part[np.asarray(arrays[invalid][:n]) == 0]
            yield part @ rotation.T + translation
    finally:
        reader.close()
    if done != count:
        raise ProblemError(f"{path}: scan {index}: truncated: it declares {count} points, "
                           f"the file held {done}")


def _pose(path: Path, header, index: int) -> tuple[np.ndarray, np.ndarray]:
    """A scan's pose (rotation matrix, translation), the identity when it has none."""
    if not header.has_pose():
        return np.eye(3), np.zeros(3)
    try:
        w, x, y, z = (float(v) for v in header.rotation)
        translation = np.array([float(v) for v in header.translation])
    except Exception as exc:
        raise ProblemError(f"{path}: scan {index}: unreadable pose: {first_line(exc)}"
                           ) from None
    norm = np.sqrt(w * w + x * x + y * y + z * z)
    if not np.isfinite(norm) or norm == 0 or not np.isfinite(translation).all():
        raise ProblemError(f"{path}: scan {index}: its pose is not a rotation and a "
                           "translation (zero or non-finite quaternion or translation)")
    w, x, y, z = w / norm, x / norm, y / norm, z / norm
    rotation = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                         [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                         [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
    return rotation, translation


__all__ = ["read_e57", "read_las"]
