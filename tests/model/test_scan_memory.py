"""Memory stays bounded by the voxels, not the raw points: scans larger than the old raw cap
(5 million points) and larger than their chunks are read with a small peak (tracemalloc
counts NumPy's allocations; a memory map's pages are not allocations)."""

from __future__ import annotations

import tracemalloc

import laspy
import numpy as np
import pytest

from asdtrrt_ompl.model.pointcloud import MAX_FILE_POINTS
from asdtrrt_ompl.model.scan_load import load_scan
from asdtrrt_ompl.problem.point_cloud import PointCloudSpec


def _slab(rng, n):
    """n points [m] on a roadway floor 5.8 m x 6 m, 40 mm thick (one layer of 50 mm leaves
    or two)."""
    return np.c_[rng.uniform(0, 5.8, n), rng.uniform(-3, 3, n), rng.uniform(0, 0.04, n)]


def _peak_of(fn):
    """fn's result and the peak of what it allocated, after a first call (imports, caches:
    once per process, whatever the scan's size)."""
    fn()
    tracemalloc.start()
    try:
        result = fn()
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    return result, peak


@pytest.mark.slow
def test_a_npy_beyond_the_old_raw_cap_loads_with_a_small_peak(tmp_path):
    n = 6_500_000
    assert n > MAX_FILE_POINTS
    path = tmp_path / "big.npy"
    rng = np.random.default_rng(21)
    out = np.lib.format.open_memmap(path, mode="w+", dtype=np.float64, shape=(n, 3))
    for start in range(0, n, 1_000_000):                 # written in chunks, never whole
        stop = min(n, start + 1_000_000)
        out[start:stop] = _slab(rng, stop - start) * 1e3
    out.flush()
    del out
    raw_bytes = n * 3 * 8
    scan, peak = _peak_of(lambda: load_scan(PointCloudSpec(resolution=0.05, file=path)))
    assert scan.stats.raw_points == n
    assert scan.stats.voxels <= 117 * 120 * 2
    assert peak < raw_bytes / 4, (peak, raw_bytes)


def test_a_las_much_larger_than_its_chunks_loads_with_a_small_peak(tmp_path):
    n, chunk = 1_000_000, 20_000
    path = tmp_path / "floor.las"
    header = laspy.LasHeader(point_format=3, version="1.2")
    header.scales, header.offsets = np.array([1e-4] * 3), np.zeros(3)
    rng = np.random.default_rng(22)
    with laspy.open(str(path), mode="w", header=header) as writer:   # in chunks too
        for _ in range(n // 100_000):
            points = laspy.ScaleAwarePointRecord.zeros(100_000, header=header)
            points.x, points.y, points.z = _slab(rng, 100_000).T
            writer.write_points(points)
    raw_bytes = n * 3 * 8
    scan, peak = _peak_of(lambda: load_scan(
        PointCloudSpec(resolution=0.05, file=path, unit="m"), chunk=chunk))
    assert scan.stats.raw_points == n
    assert peak < raw_bytes / 4, (peak, raw_bytes)
