"""Distance grids over a scene (to its primitives, to its OcTree leaf centres) and their cache.

A grid gives, at every grid point, a lower bound on the distance to the obstacles; distance
to a set is 1-Lipschitz, so any point gets a lower bound from one array lookup
(:meth:`DistanceGrids.lookup`).  Building the grids of the roadway takes ~0.7 s, and every
checker of the same scene content (free and carried, tests, benchmark runs) can share them:
:data:`GRID_CACHE` keeps the last few, read-only.
"""

from __future__ import annotations

import hashlib
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from asdtrrt_ompl.collision.shapes import point_distances
from asdtrrt_ompl.model.scene import SceneObject

#: Cell [m] of the distance grids when the scene has no point cloud (otherwise the leaf size).
DEFAULT_GRID_CELL = 0.05

#: Largest number of cells of a distance grid (the cell is doubled until it fits).
MAX_GRID_CELLS = 8_000_000


@dataclass(frozen=True, eq=False)
class DistanceGrids:
    """Two coarse distance fields on one grid: to the primitives and to the leaf centres.

    Attributes
    ----------
    values : numpy.ndarray
        ``(n_cells, 2)`` float32, read-only: per grid point (row-major over the grid's
        shape) the bound to the primitives (column 0) and to the leaf centres (column 1).
    lo : numpy.ndarray
        World position of grid point (0, 0, 0).
    cell : float
        Grid spacing [m].
    inv : float
        ``1 / cell``.
    off : float
        Largest distance from a leaf centre to the grid point it was rounded to.
    hd : float
        Half a cell diagonal (the rasterisation slack of the primitives).
    max_index : numpy.ndarray
        Largest grid index per axis.
    strides : numpy.ndarray
        Row strides of ``values`` per axis.
    """

    values: np.ndarray
    lo: np.ndarray
    cell: float
    inv: float
    off: float
    hd: float
    max_index: np.ndarray
    strides: np.ndarray

    @classmethod
    def build(cls, cell: float, objects: Sequence, obj_lo: np.ndarray, obj_hi: np.ndarray,
              voxels: np.ndarray) -> DistanceGrids:
        """The grids of ``objects`` (world AABBs ``obj_lo``, ``obj_hi``) and the leaf centres
        ``voxels``, with spacing ``cell`` (doubled while the grid is too large).

        For a grid point x: ``G_prim(x)`` <= the distance from x to every primitive (the
        Euclidean distance transform of a conservative rasterisation: a cell is occupied if
        its centre is within half a cell diagonal ``hd`` of an obstacle, so every obstacle
        point lies in an occupied cell, within ``hd`` of its centre, and
        D(x) >= EDT(x) - hd), and ``G_cloud(x)`` <= the distance from x to every leaf
        centre (EDT on the leaves' own grid, less the leaf centres' rounding to the grid).
        Distance to a set is 1-Lipschitz, so for any point c and the grid point x nearest to
        it (clamped to the grid), D(c) >= G(x) - |c - x|: a lower bound found by one array
        lookup.  Where the clamped grid point is far (c beyond the grid), the margin gives
        D(c) >= |c - x| - hd instead.  The grid covers the cloud and every obstacle with a
        margin; if it had to
        leave part of an obstacle out (a very large scene: the cell is doubled until the
        grid is at most ``MAX_GRID_CELLS``), its outer layer counts as occupied, which keeps
        the bound sound (a path to the outside part crosses the grid's boundary).
        """
        from scipy.ndimage import distance_transform_edt

        parts_lo = [obj_lo] + ([voxels] if len(voxels) else [])
        parts_hi = [obj_hi] + ([voxels] if len(voxels) else [])
        lo_all = np.concatenate(parts_lo).min(axis=0) if len(np.concatenate(parts_lo)) \
            else np.zeros(3)
        hi_all = np.concatenate(parts_hi).max(axis=0) if len(np.concatenate(parts_hi)) \
            else np.zeros(3)
        while True:
            margin = 4 * cell
            lo = lo_all - margin
            if len(voxels):                       # leaf centres on grid points
                v0 = voxels[0]
                lo = v0 - np.ceil((v0 - lo) / cell) * cell
            shape = np.ceil((hi_all + margin - lo) / cell).astype(int) + 1
            if int(np.prod(shape.astype(float))) <= MAX_GRID_CELLS:
                break
            cell *= 2.0
        hd = 0.5 * math.sqrt(3.0) * cell
        # -- primitives
        occ = np.ones(shape, dtype=bool)
        outside = False
        for o, olo, ohi in zip(objects, obj_lo, obj_hi, strict=True):
            i0 = np.floor((olo - hd - lo) / cell).astype(int)
            i1 = np.ceil((ohi + hd - lo) / cell).astype(int) + 1
            outside |= bool(np.any(i0 < 0) or np.any(i1 > shape))
            i0, i1 = np.clip(i0, 0, shape), np.clip(i1, 0, shape)
            if np.any(i1 <= i0):
                continue
            axes = [lo[k] + cell * np.arange(i0[k], i1[k]) for k in range(3)]
            pts = np.stack(np.meshgrid(*axes, indexing="ij"), -1)
            near = point_distances(pts.reshape(-1, 3), o.geometry, o.placement) <= hd + 1e-9
            sub = occ[i0[0]:i1[0], i0[1]:i1[1], i0[2]:i1[2]]
            sub &= ~near.reshape(sub.shape)
        if outside:
            for k in range(3):
                idx = [slice(None)] * 3
                for end in (0, -1):
                    idx[k] = end
                    occ[tuple(idx)] = False
        g_prim = (distance_transform_edt(occ, sampling=cell) - hd) if not occ.all() \
            else np.full(shape, 1e3)
        # -- point cloud
        off = 0.0
        if len(voxels):
            occ = np.ones(shape, dtype=bool)
            idx = np.clip(np.round((voxels - lo) / cell).astype(int), 0, shape - 1)
            occ[tuple(idx.T)] = False
            # A leaf centre that rounds to a grid point is within `off` of it.
            off = float(np.max(np.linalg.norm(voxels - (lo + idx * cell), axis=1)))
            g_cloud = distance_transform_edt(occ, sampling=cell) - off
        else:
            g_cloud = np.full(shape, 1e3)
        # float32, rounded down by more than its rounding error (the values stay bounds).
        grid2 = (np.stack([g_prim, g_cloud], -1).reshape(-1, 2) - 1e-5).astype(np.float32)
        grid2.flags.writeable = False
        return cls(values=grid2, lo=lo, cell=cell, inv=1.0 / cell, off=off, hd=hd,
                   max_index=shape - 1,
                   strides=np.array([shape[1] * shape[2], shape[2], 1], dtype=np.intp))

    def lookup(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Lower bounds at the points (N×3): ``(bounds, offsets)``.

        ``bounds`` (N×2) bounds each point's distance to the primitives and to the leaf
        centres; ``offsets`` is each point's distance from the grid point whose values it
        used.
        """
        position = (points - self.lo) * self.inv          # in grid units
        nearest = np.rint(position).astype(np.intp)
        np.maximum(nearest, 0, out=nearest)
        np.minimum(nearest, self.max_index, out=nearest)
        position -= nearest                               # now from the grid point used
        offsets = np.sqrt(np.einsum("ij,ij->i", position, position))
        offsets *= self.cell
        bounds = self.values[nearest @ self.strides] - offsets[:, None]
        # Beyond the grid (whose points span every obstacle and leaf plus a margin of
        # four cells) the distance is at least |c - x| - hd; inside that is <= 0.
        np.maximum(bounds, (offsets - self.hd)[:, None], out=bounds)
        return bounds, offsets


class GridCache:
    """The distance grids of the last few scenes, keyed by scene content.

    The key is every object's name, shape, size and pose (objects that are not a
    :class:`~asdtrrt_ompl.model.scene.SceneObject`: name and identity), a hash of the leaf
    centres, and the requested cell.  When more than ``size`` scenes are held the oldest
    entry is dropped (first in, first out).  The grids are read-only, so checkers share them.

    Parameters
    ----------
    size : int
        Most scenes held.
    """

    def __init__(self, size: int = 4):
        self.size = int(size)
        self._grids: dict[tuple, DistanceGrids] = {}

    @staticmethod
    def key(objects: Sequence, voxels: np.ndarray, cell: float) -> tuple:
        """The cache key of a scene's content."""
        return (tuple((o.name, o.shape, o.size, o.xyz, o.rpy) if isinstance(o, SceneObject)
                      else (o.name, id(o)) for o in objects),
                hashlib.sha1(np.ascontiguousarray(voxels).tobytes()).hexdigest(), cell)

    def get(self, objects: Sequence, voxels: np.ndarray, cell: float,
            build: Callable[[], DistanceGrids]) -> DistanceGrids:
        """The grids of this scene content; ``build()`` (and kept) if not held."""
        key = self.key(objects, voxels, cell)
        grids = self._grids.get(key)
        if grids is None:
            grids = build()
            self._grids[key] = grids
            while len(self._grids) > self.size:
                self._grids.pop(next(iter(self._grids)))
        return grids

    def clear(self) -> None:
        """Forget every held grid."""
        self._grids.clear()

    def __len__(self) -> int:
        return len(self._grids)


#: The cache every :class:`~asdtrrt_ompl.collision.checker.CollisionChecker` uses.
GRID_CACHE = GridCache(size=4)


__all__ = ["DEFAULT_GRID_CELL", "GRID_CACHE", "MAX_GRID_CELLS", "DistanceGrids", "GridCache"]
