"""The problem file's ``scene.point_cloud``: a generated scan, or a scanner's file.

Generated (the default problem)::

    point_cloud: {count: 6000, seed: 7, roughness: 15, resolution: 50,
                  bulge: {xyz: [5350, 2700, 2300], radius: 450}}

A scanner's file (``.las``/``.laz``, ``.e57``, ``.ply``, ``.pcd``, ``.npy``, ``.csv``)::

    point_cloud:
      file: roadway_scan.laz
      unit: m                      # the file's length unit: mm, cm, m, in, ft (default: m for
                                   # .las/.laz/.e57, mm for the others)
      transform:                   # scan frame -> roadway frame: p = R p_scan + t
        xyz: [-412300.0, -5612800.0, -350.0]  # t, in the problem's mm
        rpy: [0, 0, 90]                        # R, degrees about fixed x, y, z
        # or  matrix: 4x4 rows, its translation column in mm
      resolution: 50               # mm, the OcTree leaf and voxel size (default 50)
      crop_margin: 1000            # mm; drop points farther than this outside the roadway

Validated here into :class:`PointCloudSpec` (SI: m, a 4×4 transform whose translation is in
m).  Each error is one line naming the file and the field.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from asdtrrt_ompl.problem.fields import Fields, check_vector, show
from asdtrrt_ompl.problem.limits import MAX_CLOUD_POINTS
from asdtrrt_ompl.problem.roadway_rules import MAX_LENGTH_MM, OCTREE_HALF_SPAN
from asdtrrt_ompl.problem.units import DEG, MM

#: Point files read, by suffix (lower case).
SCAN_SUFFIXES = (".las", ".laz", ".e57", ".ply", ".pcd", ".npy", ".csv")
#: A scan's length units and their size [m].
SCAN_UNITS = {"mm": 1e-3, "cm": 1e-2, "m": 1.0, "in": 0.0254, "ft": 0.3048}
#: A scan's unit when ``unit`` is not given: the metre for the survey formats (E57's
#: standard unit; LAS holds its coordinate system's unit, the metre in nearly every
#: scanner's export), else the problem file's millimetre (as before these formats).
DEFAULT_UNITS = {".las": "m", ".laz": "m", ".e57": "m"}
#: The OcTree leaf and voxel size when the file gives none [mm].
DEFAULT_RESOLUTION_MM = 50.0
#: Largest translation of a scan's transform [mm]: survey coordinates (UTM, a national
#: grid, geocentric) reach thousands of km, so the bound is far beyond the roadway's.
MAX_SCAN_OFFSET_MM = 1e10
#: How far a transform's 3×3 block may be from a rotation (max |RᵀR − I|): rounding in a
#: matrix written with six or more digits, not a scale or a shear.
ROTATION_TOLERANCE = 1e-5


@dataclass(frozen=True)
class PointCloudSpec:
    """Either a file of points or a generated LiDAR-like scan (SI).

    Attributes
    ----------
    resolution : float
        OcTree leaf size, which is also the voxel size of a file's scan [m].
    file : pathlib.Path or None
        The scan's file (None: a generated cloud).
    count, seed, roughness, bulge_xyz, bulge_radius
        The generated cloud's parameters [m].
    unit : str
        The file's length unit, a key of :data:`SCAN_UNITS`.
    transform : tuple of tuple of float or None
        4×4 rigid transform from the scan's frame (in metres) to the roadway frame
        (translation in m); None: the identity.
    crop_margin : float or None
        Points farther than this outside the roadway box are dropped [m]; None: none are.
    """

    resolution: float
    file: Path | None = None
    count: int = 0
    seed: int = 0
    roughness: float = 0.0
    bulge_xyz: tuple[float, float, float] | None = None
    bulge_radius: float = 0.0
    unit: str = "mm"
    transform: tuple[tuple[float, ...], ...] | None = None
    crop_margin: float | None = None

    @property
    def unit_scale(self) -> float:
        """The file's unit in metres."""
        return SCAN_UNITS[self.unit]

    def transform_matrix(self) -> np.ndarray:
        """The 4×4 transform (the identity when none is given)."""
        return np.eye(4) if self.transform is None else np.array(self.transform, dtype=float)


def read_point_cloud(pc: Fields, base_dir: Path, length: float, width: float,
                     height: float) -> PointCloudSpec:
    """``scene.point_cloud`` (``pc``) of a roadway ``length`` × ``width`` × ``height`` [m]."""
    resolution = pc.number("resolution", DEFAULT_RESOLUTION_MM, positive=True,
                           maximum=MAX_LENGTH_MM) * MM
    # Every point of the roadway must fit in the OcTree's span (16 levels: resolution *
    # 2**15 either side of the origin; octomap drops points beyond without a word).
    reach = max(length, 0.5 * width, height)
    if reach >= resolution * OCTREE_HALF_SPAN:
        raise pc.error("resolution", f"{resolution / MM:g} mm is too fine for the roadway: "
                                     f"an OcTree of 16 levels spans {OCTREE_HALF_SPAN} "
                                     f"leaves either side of the origin, and the roadway "
                                     f"reaches {reach / MM:g} mm (use at least "
                                     f"{reach / MM / OCTREE_HALF_SPAN:.3g} mm)")
    file = pc.file_path("file", base_dir, None)
    if file is not None:
        if file.suffix.lower() not in SCAN_SUFFIXES:
            raise pc.error("file", f"unsupported point file type {show(file.suffix)} "
                                   f"(use {', '.join(SCAN_SUFFIXES)})")
        unit = pc.string("unit", DEFAULT_UNITS.get(file.suffix.lower(), "mm"),
                         choices=SCAN_UNITS)
        transform = _transform(pc) if pc.has("transform") else None
        crop = None
        if pc.raw("crop_margin", None) is not None:
            crop = pc.number("crop_margin", minimum=0, maximum=MAX_LENGTH_MM) * MM
        cloud = PointCloudSpec(resolution=resolution, file=file, unit=unit,
                               transform=transform, crop_margin=crop)
    else:
        bulge_xyz, bulge_r = None, 0.0
        if pc.has("bulge"):
            b = pc.sub("bulge")
            bulge_xyz = tuple(x * MM for x in b.vector("xyz", 3, bound=MAX_LENGTH_MM))
            bulge_r = b.number("radius", positive=True, maximum=MAX_LENGTH_MM) * MM
            b.reject_unknown()
        cloud = PointCloudSpec(resolution=resolution,
                               count=pc.number("count", minimum=1, maximum=MAX_CLOUD_POINTS,
                                               integer=True),
                               seed=pc.number("seed", minimum=0, maximum=2**32 - 1,
                                              integer=True),
                               roughness=pc.number("roughness", 0.0, minimum=0,
                                                   maximum=MAX_LENGTH_MM) * MM,
                               bulge_xyz=bulge_xyz, bulge_radius=bulge_r)
    pc.reject_unknown()
    return cloud


def _transform(pc: Fields) -> tuple[tuple[float, ...], ...]:
    """``transform``: ``{xyz, rpy}`` (mm, degrees) or ``{matrix}`` (4×4, translation in mm)."""
    t = pc.sub("transform")
    if t.has("matrix"):
        if t.has("xyz") or t.has("rpy"):
            raise t.error("matrix", "give either matrix or xyz and rpy, not both")
        rows = t.raw("matrix")
        if not isinstance(rows, list) or len(rows) != 4:
            raise t.error("matrix", f"expected 4 rows of 4 numbers, got {show(rows)}")
        m = np.array([check_vector(r, t.file, f"{t.where('matrix')}[{i}]", 4)
                      for i, r in enumerate(rows)])
        if not np.allclose(m[3], [0, 0, 0, 1], rtol=0, atol=1e-12):
            raise t.error("matrix", f"the last row must be [0, 0, 0, 1], got "
                                    f"{show(m[3].tolist())} (a rigid transform)")
        R = m[:3, :3]
        error = float(np.max(np.abs(R.T @ R - np.eye(3))))
        if error > ROTATION_TOLERANCE:
            raise t.error("matrix", f"the upper-left 3x3 block is not a rotation (max |R^T R "
                                    f"- I| = {error:.3g}): a scale belongs in "
                                    "scene.point_cloud.unit, a shear nowhere")
        if np.linalg.det(R) < 0:
            raise t.error("matrix", "the upper-left 3x3 block is a reflection (determinant "
                                    "-1), not a rotation: is one axis flipped?")
        u, _, vt = np.linalg.svd(R)           # the nearest exact rotation (polar factor)
        R = u @ vt
        translation = m[:3, 3]
        if np.max(np.abs(translation)) > MAX_SCAN_OFFSET_MM:
            raise t.error("matrix", f"a translation beyond {MAX_SCAN_OFFSET_MM:g} mm")
    else:
        translation = np.array(t.vector("xyz", 3, [0, 0, 0], bound=MAX_SCAN_OFFSET_MM))
        roll, pitch, yaw = (a * DEG for a in t.vector("rpy", 3, [0, 0, 0], bound=3600.0))
        R = rpy_matrix(roll, pitch, yaw)
    t.reject_unknown()
    out = np.eye(4)
    out[:3, :3] = R
    out[:3, 3] = translation * MM
    return tuple(tuple(float(v) for v in row) for row in out)


def rpy_matrix(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """Rotation of roll, pitch, yaw [rad] about fixed x, y, z: ``Rz(yaw) Ry(pitch) Rx(roll)``
    (the convention of every ``rpy`` of the problem file)."""
    cr, sr, cp, sp, cy, sy = (math.cos(roll), math.sin(roll), math.cos(pitch),
                              math.sin(pitch), math.cos(yaw), math.sin(yaw))
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


__all__ = ["DEFAULT_RESOLUTION_MM", "DEFAULT_UNITS", "PointCloudSpec", "SCAN_SUFFIXES",
           "SCAN_UNITS", "read_point_cloud", "rpy_matrix"]
