"""The point cloud as an OctoMap binary file (``.bt``), the occupancy map of MoveIt and
``octomap_server``, written with pyoctomap (OctoMap's own C++ library).

The tree has the leaf size of the scene's coal OcTree (``scene.point_cloud.resolution``)
and every voxel holding a point marked occupied by one hit, as ``coal.makeOctree`` builds
the planner's collision OcTree from the same points: the two hold the same occupied
voxels.  Nothing is marked free (no sensor rays are cast: the cloud says where rock is,
not where air is); a ``.bt`` keeps occupied / free only, written as OctoMap's
``writeBinary`` writes (maximum likelihood, pruned).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from asdtrrt_ompl.files import OutputWriteError, write_atomic


def octomap_bytes(points: np.ndarray, resolution: float) -> bytes:
    """The ``.bt`` file's bytes for ``points`` (N x 3, metres) at leaf size ``resolution``
    [m] (positive)."""
    import pyoctomap

    if not resolution > 0:
        raise ValueError(f"octomap resolution must be positive, got {resolution}")
    pts = np.ascontiguousarray(np.asarray(points, dtype=np.float64).reshape(-1, 3))
    tree = pyoctomap.OcTree(float(resolution))
    tree.updateNodes(pts, True, lazy_eval=True)
    tree.updateInnerOccupancy()
    data = tree.writeBinary()
    if not isinstance(data, bytes | bytearray):   # OctoMap reports a failed write as False
        raise ValueError("OctoMap could not serialise the tree")
    return bytes(data)


def write_octomap(path: str | Path, points: np.ndarray, resolution: float) -> Path:
    """Write :func:`octomap_bytes` to ``path`` atomically; the path.

    Raises
    ------
    OutputWriteError
        The file could not be written.
    """
    path = Path(path)
    try:
        data = octomap_bytes(points, resolution)
    except ValueError as exc:
        raise OutputWriteError(path, str(exc)) from None
    return write_atomic(path, data)


__all__ = ["octomap_bytes", "write_octomap"]
