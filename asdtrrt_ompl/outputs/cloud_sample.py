"""A bounded, deterministic sample of a point cloud for drawing it (replay, pictures).

A scan of millions of points cannot be drawn whole: the replay page would embed every point
(97 MB at three million, a page a browser barely opens) and a picture would spend seconds
on points that print on top of each other.  :func:`voxel_sample` keeps at most a stated
number of points: when the cloud has more, it lays a grid of cubic voxels over it, coarse
enough that the occupied voxels fit, and draws one point per occupied voxel, the mean of
the points in it (so a surface stays where it was scanned).  The voxel edge starts at the
cloud's own mean spacing and grows until the count fits, in steps rounded to 0.1 mm, so the
same cloud always gives the same sample and the legend can state the edge exactly.

This is a drawing only: the collision model, ``scene_points.pcd`` and every check keep the
whole cloud.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

#: Most points the replay page draws (about 5 MB of the page at 24 bytes a point, base64).
REPLAY_MAX_POINTS = 200_000

#: Most points a picture (``key_poses.png``) draws.
PICTURE_MAX_POINTS = 20_000

#: Voxel edges are multiples of this [m] (0.1 mm), so a legend states them exactly.
VOXEL_STEP = 1e-4

#: Most voxel sizes tried before the coarsest one is kept (each grows the edge by at least
#: :data:`MIN_GROWTH`; a cloud with more points than voxels at the first size needs 1-3).
MAX_ROUNDS = 60
MIN_GROWTH = 1.1


@dataclass(frozen=True)
class CloudSample:
    """The points drawn of a cloud.

    Attributes
    ----------
    points : numpy.ndarray
        M×3 points drawn [m] (M ≤ the cap).
    total : int
        Points of the whole cloud.
    voxel : float
        Voxel edge [m] of the sample; 0 when every point is drawn.
    scanned : int
        Points of the scan the cloud was reduced from (its occupied OcTree leaves are
        ``total``); 0 when the cloud is the points themselves (the generated cloud).
    """

    points: np.ndarray
    total: int
    voxel: float
    scanned: int = 0

    @property
    def sampled(self) -> bool:
        return self.voxel > 0

    def legend(self) -> str:
        """``point cloud: 200,000 of 3,000,000 points, voxel-sampled at 62.5 mm`` (or
        ``point cloud: 6,000 points``)."""
        scan = (f" (the occupied voxels of {self.scanned:,} scanned points)"
                if self.scanned and self.scanned != self.total else "")
        if not self.sampled:
            return f"point cloud: {self.total:,} points{scan}"
        return (f"point cloud: {len(self.points):,} of {self.total:,} points, voxel-sampled "
                f"at {self.voxel * 1e3:.1f} mm{scan}")


def voxel_sample(points: np.ndarray, max_points: int) -> CloudSample:
    """At most ``max_points`` of ``points`` (N×3 [m]), voxel-sampled (module docstring).

    Raises
    ------
    ValueError
        If ``max_points`` is not positive.
    """
    if max_points < 1:
        raise ValueError(f"max_points must be at least 1, got {max_points}")
    pts = np.asarray(points, dtype=float).reshape(-1, 3)
    n = len(pts)
    if n <= max_points:
        return CloudSample(pts, n, 0.0)
    lo = pts.min(axis=0)
    extent = np.maximum(pts.max(axis=0) - lo, VOXEL_STEP)
    # The mean spacing if the points filled their box: no finer voxel can merge any.
    edge = _rounded(float(np.prod(extent) / n) ** (1.0 / 3.0))
    for _ in range(MAX_ROUNDS):
        keys, count = _voxel_keys(pts, lo, extent, edge)
        if count <= max_points:
            return CloudSample(_voxel_means(pts, keys), n, edge)
        # A surface's voxel count falls as the square of the edge: aim there at once.
        edge = _rounded(edge * max(MIN_GROWTH, math.sqrt(count / max_points)))
    edge = _rounded(float(extent.max()))                    # one voxel: never reached
    return CloudSample(_voxel_means(pts, _voxel_keys(pts, lo, extent, edge)[0]), n, edge)


def _rounded(edge: float) -> float:
    return max(VOXEL_STEP, math.ceil(edge / VOXEL_STEP - 1e-9) * VOXEL_STEP)


def _voxel_keys(pts, lo, extent, edge: float) -> tuple[np.ndarray, int]:
    """Per point, the rank of its voxel among the occupied ones; and how many are."""
    shape = np.floor(extent / edge).astype(np.int64) + 1
    idx = np.minimum(np.floor((pts - lo) / edge).astype(np.int64), shape - 1)
    flat = (idx[:, 0] * shape[1] + idx[:, 1]) * shape[2] + idx[:, 2]
    occupied, inverse = np.unique(flat, return_inverse=True)
    return inverse.reshape(-1), len(occupied)


def _voxel_means(pts: np.ndarray, keys: np.ndarray) -> np.ndarray:
    count = np.bincount(keys)
    return np.stack([np.bincount(keys, weights=pts[:, k]) / count for k in range(3)], axis=1)


__all__ = ["PICTURE_MAX_POINTS", "REPLAY_MAX_POINTS", "CloudSample", "voxel_sample"]
