"""The cloud as an OctoMap .bt (asdtrrt_ompl.model.octomap_io), read back with pyoctomap:
the same occupied voxels as the planner's coal OcTree and as the cloud's own voxels."""

from __future__ import annotations

import json

import numpy as np
import pytest

from asdtrrt_ompl.model.octomap_io import octomap_bytes
from asdtrrt_ompl.model.scene_io import SCENE_OCTOMAP, export_scene


def _voxels(boxes, resolution: float) -> set[tuple[int, int, int]]:
    """Leaf-size voxel indices (floor(x / resolution)) covered by ``(centre, size)`` boxes;
    a pruned box (size > resolution) is split into its leaves."""
    out = set()
    for centre, size in boxes:
        n = int(round(size / resolution))
        lo = np.round((np.asarray(centre, dtype=float) - 0.5 * size) / resolution).astype(int)
        for i in range(n):
            for j in range(n):
                for k in range(n):
                    out.add((lo[0] + i, lo[1] + j, lo[2] + k))
    return out


def _read_bt(path):
    """``(resolution, occupied voxels, free leaves, leaves)`` of a .bt file, read with
    pyoctomap."""
    import pyoctomap

    tree = pyoctomap.OcTree(1.0)          # readBinary takes the file's resolution
    assert tree.readBinary(str(path))
    res = tree.getResolution()
    occupied, free, leaves = [], 0, 0
    for leaf in tree.begin_leafs():
        leaves += 1
        if tree.isNodeOccupied(leaf):
            occupied.append((leaf.getCoordinate(), leaf.getSize()))
        else:
            free += 1
    return res, _voxels(occupied, res), free, leaves


def test_export_writes_the_cloud_as_an_octomap_of_the_collision_octree(tmp_path,
                                                                       roadway_scene):
    scene = roadway_scene
    doc = json.loads(export_scene(scene, tmp_path).read_text())
    assert doc["point_cloud_octomap"] == {"file": SCENE_OCTOMAP,
                                          "resolution": scene.resolution, "frame": "world"}
    path = tmp_path / SCENE_OCTOMAP
    assert path.read_bytes().startswith(b"# Octomap OcTree binary file")
    res, occupied, free, _ = _read_bt(path)
    assert res == scene.resolution and free == 0
    # The planner's OcTree (coal, built from the same points at the same leaf size).
    coal_boxes = [(b[:3], b[3]) for b in (np.asarray(b) for b in scene.octree.toBoxes())]
    assert occupied == _voxels(coal_boxes, scene.resolution)
    # The cloud's voxels: OctoMap keys a point by its float32 coordinates.
    pts = np.asarray(scene.points, dtype=np.float32).astype(np.float64)
    keys = np.floor(pts * (1.0 / scene.resolution)).astype(int)
    assert occupied == {tuple(k) for k in keys.tolist()}
    assert 1000 < len(occupied) < len(scene.points)      # voxels shared by several points


def test_a_full_block_is_pruned_and_read_back_as_its_leaves(tmp_path):
    # 2 x 2 x 2 leaves filled: OctoMap writes them as one parent node.
    res = 0.1
    centres = np.array([[i, j, k] for i in range(2) for j in range(2) for k in range(2)],
                       dtype=float) * res + 0.5 * res
    path = tmp_path / "block.bt"
    path.write_bytes(octomap_bytes(centres, res))
    got_res, occupied, _, leaves = _read_bt(path)
    assert got_res == pytest.approx(res) and leaves == 1
    assert occupied == {(i, j, k) for i in range(2) for j in range(2) for k in range(2)}


def test_a_resolution_that_is_not_positive_is_refused():
    with pytest.raises(ValueError, match="resolution must be positive"):
        octomap_bytes(np.zeros((1, 3)), 0.0)
