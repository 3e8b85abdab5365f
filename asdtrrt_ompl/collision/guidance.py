"""The obstacle points AS-DTRRT's guidance measures against, indexed once per world.

The planner's arm environment (:mod:`asdtrrt_ompl.planners.arm_environment`) asks, for the
control points of the arm, the nearest obstacle point (the repulsion of eq (8)) and the
points within a radius (``N_obs`` of eq (11)).  Its obstacle points are the scene's point
cloud plus samples of the primitives' surfaces every :data:`SURFACE_SPACING` (the grasp pipe
left out once it is attached); :class:`GuidancePoints` holds them with their KD-tree and
the per-cell counts that let a query skip control points with no point near them.

Building the KD-tree costs time in proportion to the number of points (seconds for a scan
of millions), while the points depend only on the scene and on whether the pipe is held.
So :class:`~asdtrrt_ompl.collision.world.World` builds each of its two sets once
(:meth:`World.guidance <asdtrrt_ompl.collision.world.World.guidance>`) and every planned
segment, every benchmark run of a worker process and every environment of that world reads
the same read-only index.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from asdtrrt_ompl.model.scene import GRASP_PIPE

#: Spacing [m] of the surface samples of the scene primitives.
SURFACE_SPACING = 0.1

#: Cell [m] of the obstacle-point counts that let a query skip control points with no
#: obstacle point near them (most of them, most of the time) before the KD-tree is asked.
BOX_CELL = 0.1


def grid_1d(lo: float, hi: float, spacing: float) -> np.ndarray:
    """``lo`` .. ``hi`` in equal steps of at most ``spacing`` (both ends included)."""
    n = max(1, math.ceil((hi - lo) / spacing))
    return np.linspace(lo, hi, n + 1)


class BoxCounts:
    """Obstacle points per cell of a regular grid, with 3-D prefix sums.

    :meth:`any_within` tells, for many balls at once, whether the grid cells that cover
    each ball hold any point: a cheap, exact "certainly none" for most control points, so
    that only the others are queried in the KD-tree (the answers do not change).
    """

    def __init__(self, points: np.ndarray, cell: float):
        self.cell = float(cell)
        self.origin = points.min(axis=0) - self.cell
        shape = np.floor((points.max(axis=0) - self.origin) / self.cell).astype(int) + 2
        idx = np.floor((points - self.origin) / self.cell).astype(int)
        # Counts by flat cell index (bincount: one pass, no per-point Python work).
        flat = np.ravel_multi_index(tuple(idx.T), tuple(shape))
        counts = np.bincount(flat, minlength=int(np.prod(shape))).reshape(shape)
        sat = np.zeros(tuple(s + 1 for s in shape), dtype=np.int64)
        sat[1:, 1:, 1:] = counts.cumsum(0).cumsum(1).cumsum(2)
        self._sat = sat
        self._last = np.array(shape) - 1

    def any_within(self, centres: np.ndarray, radii: np.ndarray) -> np.ndarray:
        """Whether the cells covering each ball (centre, radius) hold any obstacle point."""
        r = np.asarray(radii, dtype=float).reshape(-1, 1)
        lo = np.floor((centres - r - self.origin) / self.cell).astype(int)
        hi = np.floor((centres + r - self.origin) / self.cell).astype(int)
        outside = np.any((hi < 0) | (lo > self._last), axis=1)
        lo = np.clip(lo, 0, self._last)
        hi = np.clip(hi, 0, self._last) + 1
        s = self._sat
        x0, y0, z0 = lo.T
        x1, y1, z1 = hi.T
        total = (s[x1, y1, z1] - s[x0, y1, z1] - s[x1, y0, z1] - s[x1, y1, z0]
                 + s[x0, y0, z1] + s[x0, y1, z0] + s[x1, y0, z0] - s[x0, y0, z0])
        return (total > 0) & ~outside


def surface_points(obj, spacing: float = SURFACE_SPACING) -> np.ndarray:
    """Points [m] on the surface of one scene primitive, about ``spacing`` apart (world)."""
    if obj.shape == "box":
        h = 0.5 * np.array(obj.size)
        pts = []
        for axis in range(3):
            u, v = [i for i in range(3) if i != axis]
            gu, gv = grid_1d(-h[u], h[u], spacing), grid_1d(-h[v], h[v], spacing)
            U, V = np.meshgrid(gu, gv, indexing="ij")
            for sgn in (-1.0, 1.0):
                p = np.zeros((U.size, 3))
                p[:, u], p[:, v], p[:, axis] = U.ravel(), V.ravel(), sgn * h[axis]
                pts.append(p)
        local = np.concatenate(pts)
    elif obj.shape == "sphere":
        r = obj.size[0]
        n = max(8, int(4 * math.pi * r * r / spacing**2))
        k = np.arange(n) + 0.5
        theta = np.arccos(1 - 2 * k / n)
        ang = math.pi * (1 + 5**0.5) * k
        local = r * np.c_[np.cos(ang) * np.sin(theta), np.sin(ang) * np.sin(theta),
                          np.cos(theta)]
    else:  # cylinder / capsule along local z
        r, length = obj.size
        zs = grid_1d(-0.5 * length, 0.5 * length, spacing)
        na = max(6, math.ceil(2 * math.pi * r / spacing))
        ang = np.linspace(0, 2 * math.pi, na, endpoint=False)
        Z, A = np.meshgrid(zs, ang, indexing="ij")
        local = np.c_[r * np.cos(A.ravel()), r * np.sin(A.ravel()), Z.ravel()]
    M = obj.placement
    return local @ np.asarray(M.rotation).T + np.asarray(M.translation)


def obstacle_points(scene, pipe_attached: bool, spacing: float = SURFACE_SPACING) -> np.ndarray:
    """Point cloud + primitive surface samples [m]; no grasp pipe once it is attached."""
    parts = [np.asarray(scene.points, dtype=float).reshape(-1, 3)]
    for o in scene.objects:
        if pipe_attached and o.name == GRASP_PIPE:
            continue
        parts.append(surface_points(o, spacing))
    return np.concatenate(parts)


@dataclass(frozen=True, eq=False)
class GuidancePoints:
    """One scene's obstacle points for the guidance, indexed (read-only, shareable).

    Attributes
    ----------
    points : numpy.ndarray
        N×3 obstacle points [m] (:func:`obstacle_points`), not writable.
    tree : scipy.spatial.cKDTree
        Over ``points``.
    boxes : BoxCounts
        Per-cell counts of ``points`` (cell :data:`BOX_CELL`).
    pipe_attached : bool
        Whether the grasp pipe was left out (the pipe is held).
    """

    points: np.ndarray
    tree: cKDTree
    boxes: BoxCounts
    pipe_attached: bool

    @classmethod
    def build(cls, scene, pipe_attached: bool,
              spacing: float = SURFACE_SPACING) -> GuidancePoints:
        """Index the obstacle points of ``scene`` (:func:`obstacle_points`)."""
        points = obstacle_points(scene, pipe_attached, spacing)
        points.setflags(write=False)
        return cls(points, cKDTree(points), BoxCounts(points, BOX_CELL), bool(pipe_attached))


__all__ = ["BOX_CELL", "SURFACE_SPACING", "BoxCounts", "GuidancePoints", "grid_1d",
           "obstacle_points", "surface_points"]
