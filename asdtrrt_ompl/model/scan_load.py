"""A scanner's file in, the occupied voxels out: any size, memory bounded by the voxels.

:func:`scan_chunks` reads a point file of any supported format a chunk at a time
(:mod:`~asdtrrt_ompl.model.scan_arrays` for ``.npy`` and CSV,
:mod:`~asdtrrt_ompl.model.scan_ply`, :mod:`~asdtrrt_ompl.model.scan_pcd`,
:mod:`~asdtrrt_ompl.model.scan_survey` for LAS / LAZ and E57).  :func:`load_scan` turns
each chunk into metres (the file's unit), moves it into the roadway frame (the problem's
rigid transform), drops the points outside the crop box if one is given, and marks the
OcTree leaves the rest fall in (:class:`~asdtrrt_ompl.model.voxels.VoxelAccumulator`).  The
environment's points are then the occupied voxels' centres, so the OcTree built from them
occupies exactly the leaves the raw scan would have (a point of the scan is never outside
the collision model), and the cost of everything after the load grows with the voxels, not
with the points.

Bad input is one :class:`~asdtrrt_ompl.errors.ProblemError` line naming the file.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from asdtrrt_ompl.errors import ProblemError
from asdtrrt_ompl.model.scan_arrays import first_line, read_csv, read_npy
from asdtrrt_ompl.model.scan_pcd import read_pcd
from asdtrrt_ompl.model.scan_ply import read_ply
from asdtrrt_ompl.model.scan_survey import read_e57, read_las
from asdtrrt_ompl.model.voxels import (
    MAX_OCCUPIED_VOXELS,
    BeyondOctree,
    TooManyVoxels,
    VoxelAccumulator,
    voxel_downsample,
)
from asdtrrt_ompl.problem.point_cloud import SCAN_SUFFIXES, PointCloudSpec
from asdtrrt_ompl.problem.roadway_rules import OCTREE_HALF_SPAN
from asdtrrt_ompl.problem.units import MM

#: Points read at a time: 6 MiB of float64 coordinates per chunk, a few times that with
#: the keys and the temporaries of one step.
CHUNK_POINTS = 1 << 18

READERS: dict[str, Callable[[Path, int], Iterator[np.ndarray]]] = {
    ".npy": read_npy, ".csv": read_csv, ".ply": read_ply, ".pcd": read_pcd,
    ".las": read_las, ".laz": read_las, ".e57": read_e57,
}
assert tuple(sorted(READERS)) == tuple(sorted(SCAN_SUFFIXES))


@dataclass(frozen=True)
class CloudStats:
    """What loading a point cloud did: the numbers ``check`` and ``summary.json`` report.

    Attributes
    ----------
    source : str
        The scan's file, or ``"generated"``.
    raw_points : int
        Points read from the file (or generated).
    voxels : int
        OcTree leaves the points occupy.
    resolution : float
        Voxel (OcTree leaf) size [m].
    load_time_s : float
        Seconds to read (or generate) and voxelise the points.
    cropped_points : int
        Points dropped outside the crop box (``scene.point_cloud.crop_margin``).
    lo, hi : tuple of float
        Corners of the box the voxels span [m, roadway frame]: shown by ``check``, where a
        wrong unit or transform is plain to see.
    """

    source: str
    raw_points: int
    voxels: int
    resolution: float
    load_time_s: float
    cropped_points: int = 0
    lo: tuple[float, float, float] = (0.0, 0.0, 0.0)
    hi: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def extent_text(self) -> str:
        """The span as ``x0..x1 x y0..y1 x z0..z1 mm``."""
        return " x ".join(f"{a * 1e3:.0f}..{b * 1e3:.0f}"
                          for a, b in zip(self.lo, self.hi, strict=True)) + " mm"

    def to_json(self) -> dict:
        """The ``point_cloud`` object of ``summary.json``."""
        return {"source": self.source, "raw_points": self.raw_points, "voxels": self.voxels,
                "resolution_m": self.resolution, "load_time_s": self.load_time_s,
                "cropped_points": self.cropped_points}


@dataclass(frozen=True)
class ScanCloud:
    """A loaded scan: the occupied voxels' centres [m] (V×3, read-only) and its stats."""

    centres: np.ndarray
    stats: CloudStats


def scan_chunks(path: str | Path, chunk: int = CHUNK_POINTS) -> Iterator[np.ndarray]:
    """The points of a file, float64 n×3 chunks of at most ``chunk``, in the file's unit
    (each a fresh array, the caller's to change).

    Raises
    ------
    ProblemError
        One line naming the file: missing, empty, of an unknown type, malformed, truncated,
        a header that lies about its size, a point that is not finite.
    """
    path = Path(path)
    if not path.is_file():
        raise ProblemError(f"{path}: point-cloud file not found")
    suffix = path.suffix.lower()
    if suffix not in READERS:
        raise ProblemError(f"{path}: unsupported point file type {suffix!r} (use "
                           f"{', '.join(SCAN_SUFFIXES)})")
    if path.stat().st_size == 0:
        raise ProblemError(f"{path}: the point file is empty (0 bytes)")
    total = 0
    try:
        for part in READERS[suffix](path, chunk):
            bad = ~np.isfinite(part).all(axis=1)
            if bad.any():
                raise ProblemError(f"{path}: point {total + int(np.argmax(bad))} is not "
                                   "finite (NaN or inf)")
            total += len(part)
            yield part
    except ProblemError:
        raise
    except Exception as exc:                     # any parse failure becomes one line
        raise ProblemError(f"{path}: cannot read points: {first_line(exc)}") from None
    if total == 0:
        raise ProblemError(f"{path}: the point cloud is empty")


def load_scan(cloud: PointCloudSpec, *, crop_box: tuple[np.ndarray, np.ndarray] | None = None,
              where: str = "", chunk: int = CHUNK_POINTS,
              max_voxels: int = MAX_OCCUPIED_VOXELS) -> ScanCloud:
    """Read ``cloud.file`` in chunks into the occupied voxels of ``cloud.resolution``.

    Parameters
    ----------
    cloud : PointCloudSpec
        The file, its unit, its transform to the roadway frame and the resolution.
    crop_box : (lo, hi) of numpy.ndarray, optional
        Points outside it [m, roadway frame] are dropped and counted (the caller grows the
        roadway by ``cloud.crop_margin``); None keeps every point.
    where : str
        The problem file, for messages (``"roadway.yaml: "``).
    chunk, max_voxels : int
        Points read at a time; most occupied voxels (beyond it: one line naming the
        resolution to raise).

    Returns
    -------
    ScanCloud
        The voxels' centres [m] and the load's :class:`CloudStats`.
    """
    start = time.perf_counter()
    field = f"{where}scene.point_cloud"
    scale = cloud.unit_scale
    T = cloud.transform_matrix()
    R, t = T[:3, :3], T[:3, 3]
    moved = cloud.transform is not None
    voxels = VoxelAccumulator(cloud.resolution, limit=max_voxels)
    raw = cropped = 0
    try:
        for part in scan_chunks(cloud.file, chunk):
            raw += len(part)
            points = part
            if scale != 1.0:
                points *= scale                     # a fresh array of the reader's
            if moved:
                points = points @ R.T + t
            if crop_box is not None:
                inside = np.all((points >= crop_box[0]) & (points <= crop_box[1]), axis=1)
                cropped += int(len(points) - inside.sum())
                points = points[inside]
            voxels.add(points)
        centres = voxels.centres()
    except TooManyVoxels as exc:
        mm = cloud.resolution / MM
        raise ProblemError(
            f"{field}.resolution: {cloud.file.name} occupies more than {exc.limit} voxels of "
            f"{mm:g} mm (after {raw} points): raise scene.point_cloud.resolution (each "
            f"doubling keeps about a quarter of a surface's voxels; try {2 * mm:g}) or set "
            "scene.point_cloud.crop_margin") from None
    except BeyondOctree as exc:
        mm = cloud.resolution / MM
        raise ProblemError(
            f"{field}: {cloud.file.name} has a point at "
            f"{np.round(exc.point / MM, 1).tolist()} mm in the roadway frame, beyond the "
            f"OcTree's span at {mm:g} mm (+-{OCTREE_HALF_SPAN * mm:g} mm): check "
            "scene.point_cloud.unit and transform, or set crop_margin") from None
    if len(centres) == 0:
        raise ProblemError(f"{field}.crop_margin: every one of the {raw} points of "
                           f"{cloud.file.name} lies outside the roadway grown by the margin: "
                           "check scene.point_cloud.unit and transform")
    centres.setflags(write=False)
    lo, hi = _span(centres, cloud.resolution)
    stats = CloudStats(source=str(cloud.file), raw_points=raw, voxels=len(centres),
                       resolution=cloud.resolution,
                       load_time_s=time.perf_counter() - start, cropped_points=cropped,
                       lo=lo, hi=hi)
    return ScanCloud(centres=centres, stats=stats)


def generated_stats(points: np.ndarray, resolution: float, seconds: float) -> CloudStats:
    """The :class:`CloudStats` of a generated cloud (its points stay as they are)."""
    centres = voxel_downsample(points, resolution)
    lo, hi = _span(centres, resolution)
    return CloudStats(source="generated", raw_points=len(points), voxels=len(centres),
                      resolution=resolution, load_time_s=seconds, lo=lo, hi=hi)


def _span(centres: np.ndarray, resolution: float):
    """The box the voxels of these centres fill (lo, hi) [m]."""
    if not len(centres):
        return (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)
    half = 0.5 * resolution
    return (tuple(float(v) for v in centres.min(axis=0) - half),
            tuple(float(v) for v in centres.max(axis=0) + half))


__all__ = ["CHUNK_POINTS", "CloudStats", "READERS", "ScanCloud", "generated_stats",
           "load_scan", "scan_chunks"]
