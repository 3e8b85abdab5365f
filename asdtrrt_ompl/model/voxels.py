"""Voxels on the OcTree's grid: a scan of any size reduced to the leaves it occupies.

coal's OcTree is octomap's: a point ``p`` falls in the leaf of integer key
``floor(p / resolution)`` on each axis (octomap's ``coordToKey``; keys span
``-2**15 .. 2**15 - 1`` around the origin), and that leaf is the cube
``[key, key + 1) * resolution``, centred at ``(key + 0.5) * resolution``.  A voxel here is
exactly such a leaf, so an OcTree built from the voxels' centres
(``coal.makeOctree(centres, resolution)``) occupies exactly the voxels, and every point that
fell in one lies inside the collision model (``tests/model/test_voxels.py`` checks both on
random points).  The centre sits half a leaf from every face, far beyond the float32
rounding octomap applies to coordinates (a relative 6e-8), so it never lands in a
neighbouring leaf.

:class:`VoxelAccumulator` takes points chunk by chunk and keeps only the sorted, unique
keys of the occupied voxels (one int64 each): memory grows with the voxel count, not with
the points read.
"""

from __future__ import annotations

import numpy as np

from asdtrrt_ompl.problem.roadway_rules import OCTREE_HALF_SPAN

#: Most occupied voxels a scan may have.  Each costs 8 bytes while reading, 24 as a centre
#: and its share of the OcTree, the guidance points and the distance grids afterwards; 2
#: million is a 100 m roadway section's surfaces at 20 mm, ten times the default roadway's
#: at 50 mm.
MAX_OCCUPIED_VOXELS = 2_000_000
#: A chunk's unique keys are merged into the set once the pending ones outnumber the set
#: (or this many): each key is sorted O(log) times, not once per chunk.
_MERGE_AT_LEAST = 1 << 16
_BITS = 16                              # 2**16 keys per axis: OCTREE_HALF_SPAN either side


class TooManyVoxels(ValueError):
    """More than the accumulator's limit of voxels are occupied (``count`` of them)."""

    def __init__(self, count: int, limit: int):
        super().__init__(f"more than {limit} occupied voxels ({count} so far)")
        self.count, self.limit = count, limit


class BeyondOctree(ValueError):
    """A point lies outside the span of an OcTree of this resolution (``point`` [m])."""

    def __init__(self, point: np.ndarray, resolution: float):
        super().__init__(f"point {point.tolist()} m is beyond the OcTree's span")
        self.point, self.resolution = point, resolution


def voxel_keys(points: np.ndarray, resolution: float) -> np.ndarray:
    """Integer leaf keys (n×3, int64) of finite points [m]; :class:`BeyondOctree` if any
    lies outside the OcTree's span."""
    keys = np.asarray(points, dtype=float) * (1.0 / resolution)   # octomap's factor
    np.floor(keys, out=keys)
    if keys.min(initial=0.0) < -OCTREE_HALF_SPAN or keys.max(initial=0.0) >= OCTREE_HALF_SPAN:
        outside = (keys < -OCTREE_HALF_SPAN) | (keys >= OCTREE_HALF_SPAN)
        row = int(np.argmax(outside.any(axis=1)))
        raise BeyondOctree(np.asarray(points[row], dtype=float), resolution)
    return keys.astype(np.int64)


def pack_keys(keys: np.ndarray) -> np.ndarray:
    """One int64 per voxel (x, then y, then z, 16 bits each: sorted = lexicographic)."""
    k = keys + OCTREE_HALF_SPAN
    return (k[:, 0] << (2 * _BITS)) | (k[:, 1] << _BITS) | k[:, 2]


def sorted_unique(codes: np.ndarray) -> np.ndarray:
    """``numpy.unique`` of int64 codes by a sort (several times faster on integers than
    NumPy 2's hash-based unique)."""
    codes = np.sort(codes)
    if len(codes) < 2:
        return codes
    keep = np.empty(len(codes), dtype=bool)
    keep[0] = True
    np.not_equal(codes[1:], codes[:-1], out=keep[1:])
    return codes[keep]


def unpack_keys(codes: np.ndarray) -> np.ndarray:
    """The keys (n×3, int64) of packed voxels."""
    mask = (1 << _BITS) - 1
    codes = np.asarray(codes, dtype=np.int64)
    return np.stack([(codes >> (2 * _BITS)) & mask, (codes >> _BITS) & mask, codes & mask],
                    axis=1) - OCTREE_HALF_SPAN


def key_centres(keys: np.ndarray, resolution: float) -> np.ndarray:
    """The centres [m] of the leaves of ``keys``."""
    return (np.asarray(keys, dtype=float) + 0.5) * resolution


class VoxelAccumulator:
    """The set of voxels that points added chunk by chunk occupy (module docstring).

    Parameters
    ----------
    resolution : float
        Voxel (OcTree leaf) size [m].
    limit : int
        Most voxels: :class:`TooManyVoxels` is raised as soon as the set holds more.
    """

    def __init__(self, resolution: float, limit: int = MAX_OCCUPIED_VOXELS):
        if not resolution > 0:
            raise ValueError(f"voxel resolution must be positive, got {resolution}")
        self.resolution = float(resolution)
        self.limit = int(limit)
        self._codes = np.empty(0, dtype=np.int64)
        self._pending: list[np.ndarray] = []
        self._pending_count = 0

    def add(self, points: np.ndarray) -> None:
        """Mark the voxels of finite points [m] (n×3) occupied."""
        if not len(points):
            return
        codes = sorted_unique(pack_keys(voxel_keys(points, self.resolution)))
        self._pending.append(codes)
        self._pending_count += len(codes)
        if self._pending_count > max(len(self._codes), _MERGE_AT_LEAST):
            self._merge()

    def _merge(self) -> None:
        if self._pending:
            self._codes = sorted_unique(np.concatenate([self._codes, *self._pending]))
            self._pending, self._pending_count = [], 0
        if len(self._codes) > self.limit:
            raise TooManyVoxels(len(self._codes), self.limit)

    def codes(self) -> np.ndarray:
        """The occupied voxels, packed (:func:`pack_keys`), sorted and unique."""
        self._merge()
        return self._codes

    def centres(self) -> np.ndarray:
        """The occupied voxels' centres [m] (V×3, in the order of :meth:`codes`)."""
        return key_centres(unpack_keys(self.codes()), self.resolution)


def voxel_downsample(points: np.ndarray, resolution: float) -> np.ndarray:
    """The centres [m] of the voxels of size ``resolution`` that ``points`` [m] occupy
    (unbounded count; for a cloud already in memory, such as the generated one)."""
    acc = VoxelAccumulator(resolution, limit=max(len(points), 1))
    acc.add(np.asarray(points, dtype=float).reshape(-1, 3))
    return acc.centres()


__all__ = ["BeyondOctree", "MAX_OCCUPIED_VOXELS", "TooManyVoxels", "VoxelAccumulator",
           "key_centres", "pack_keys", "sorted_unique", "unpack_keys", "voxel_downsample",
           "voxel_keys"]
