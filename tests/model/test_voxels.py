"""Voxels on the OcTree's grid: the OcTree built from the centres holds exactly the occupied
leaves, so a point inside an occupied voxel is never outside the collision model."""

from __future__ import annotations

import coal
import numpy as np
import pytest

from asdtrrt_ompl.model.scene import Scene
from asdtrrt_ompl.model.voxels import (
    BeyondOctree,
    TooManyVoxels,
    VoxelAccumulator,
    pack_keys,
    unpack_keys,
    voxel_downsample,
    voxel_keys,
)
from asdtrrt_ompl.problem.roadway_rules import OCTREE_HALF_SPAN


def _leaf_keys(octree: coal.OcTree, resolution: float) -> set[tuple[int, int, int]]:
    boxes = np.array(octree.toBoxes())
    assert np.allclose(boxes[:, 3], resolution)          # every leaf at full depth
    return set(map(tuple, np.round(boxes[:, :3] / resolution - 0.5).astype(int).tolist()))


@pytest.mark.parametrize("resolution", [0.05, 0.02, 0.13])
def test_the_octree_of_the_centres_occupies_exactly_the_voxels(resolution):
    rng = np.random.default_rng(11)
    # Points anywhere (both signs, on leaf faces too), as a raw scan would have them.
    pts = np.concatenate([rng.uniform(-4, 9, (20000, 3)),
                          rng.integers(-40, 40, (500, 3)) * resolution])
    acc = VoxelAccumulator(resolution)
    for part in np.array_split(pts, 7):
        acc.add(part)
    centres = acc.centres()
    keys = set(map(tuple, unpack_keys(acc.codes()).tolist()))
    assert len(keys) == len(centres)
    from_centres = coal.makeOctree(np.ascontiguousarray(centres), resolution)
    from_raw = coal.makeOctree(np.ascontiguousarray(pts), resolution)
    assert _leaf_keys(from_centres, resolution) == keys
    assert _leaf_keys(from_raw, resolution) == keys        # the same leaves as the raw scan


def test_a_point_inside_an_occupied_voxel_is_inside_the_collision_model():
    """Random points in random occupied voxels collide with the scene's OcTree (a sphere of
    0.1 mm at the point, coal's own collision test), and so does every raw point."""
    resolution = 0.05
    rng = np.random.default_rng(12)
    raw = rng.normal(0.0, 1.5, (5000, 3)) + np.array([3.0, 0.0, 2.0])
    scene = Scene.build([], voxel_downsample(raw, resolution), resolution)
    assert len(scene.points) < len(raw)
    keys = unpack_keys(np.unique(pack_keys(voxel_keys(raw, resolution))))
    pick = keys[rng.integers(0, len(keys), 3000)]
    probes = np.concatenate([(pick + rng.uniform(0.0, 1.0, pick.shape)) * resolution, raw])
    tree = coal.CollisionObject(scene.octree, coal.Transform3s())
    ball = coal.Sphere(1e-4)
    request, outside = coal.CollisionRequest(), []
    for p in probes:
        result = coal.CollisionResult()
        if not coal.collide(coal.CollisionObject(ball, coal.Transform3s(np.eye(3), p)), tree,
                            request, result):
            outside.append(p)
    assert not outside, outside[:3]
    # ... and a point in no occupied voxel, half a leaf clear of every one, does not collide.
    free = np.array([30.0, 30.0, 30.0])
    result = coal.CollisionResult()
    assert not coal.collide(coal.CollisionObject(ball, coal.Transform3s(np.eye(3), free)),
                            tree, request, result)


def test_chunking_and_order_do_not_change_the_voxels():
    rng = np.random.default_rng(13)
    pts = rng.uniform(-2, 2, (30000, 3))
    whole = voxel_downsample(pts, 0.05)
    acc = VoxelAccumulator(0.05)
    for part in np.array_split(pts[rng.permutation(len(pts))], 40):
        acc.add(part)
    assert np.array_equal(acc.centres(), whole)


def test_the_voxel_cap_and_the_octree_span_are_exceptions_with_their_numbers():
    acc = VoxelAccumulator(0.05, limit=100)
    with pytest.raises(TooManyVoxels) as info:
        acc.add(np.random.default_rng(14).uniform(0, 5, (1000, 3)))
        acc.codes()
    assert info.value.limit == 100 and info.value.count > 100
    span = 0.05 * OCTREE_HALF_SPAN
    VoxelAccumulator(0.05).add(np.array([[span - 1e-6, -span, 0.0]]))      # the last leaves
    with pytest.raises(BeyondOctree):
        VoxelAccumulator(0.05).add(np.array([[0.0, 0.0, span]]))
