"""Synthetic roadway scans of any size, written in chunks: the scan-scale study's input.

A scan is what a survey scanner's accumulated export holds: points on the roadway's floor,
roof and both walls (as the problem's generated cloud has them), the rock bulge on the +y
wall, and clutter the task has to see:

* a rubble heap on the floor between the vehicle and the +y wall, under the carried pipe's
  way (a half ellipsoid);
* a loose slab on the +y wall between the bracket arms, below the placed pipe;
* a rock ledge on the +y wall above the placed pipe, below the cable tray.

The clutter lies within a few hundred millimetres of the pipe at its placement, so the
plan's least clearance to the cloud is set by it and the wall, not by the primitives alone.
Points are area-uniform over those surfaces (hidden parts left out: the floor under the
vehicle, the wall inside the bulge, the faces of the clutter against the wall), moved along
their normal by Gaussian noise of ``roughness``.  Every random draw comes from one
``numpy.random.Generator(PCG64(seed))`` in chunks of :data:`CHUNK` points, so a size and a
seed always give the same scan, and no more than a chunk is ever in memory.

Files are in millimetres (the problem file's unit): ``.npy`` (float32, N×3, written through
a memory map), ``.las`` (point format 0, scale 0.1 mm, written with laspy chunk by chunk) or
``.laz`` (the same, compressed by lazrs: what survey scanners usually deliver).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from asdtrrt_ompl.problem.roadway import SceneSpec

#: Points drawn and written at a time.
CHUNK = 1_000_000

#: The scan file formats the study writes (``--format``).
FORMATS = ("npy", "las", "laz")

#: Surface noise [m] (standard deviation along the normal), as the problem's generated cloud.
ROUGHNESS = 0.015

#: LAS coordinates are integers times this scale [mm per unit].
LAS_SCALE_MM = 0.1

#: The rock bulge (centre [m], radius [m]): the problem's generated cloud's.
BULGE = ((5.35, 2.7, 2.3), 0.45)

#: Clutter boxes on the +y wall: (name, centre [m], full size [m]); each lies against the
#: wall (its +y face hidden).
WALL_BOXES = (("slab", (2.4, 2.9, 1.7), (1.0, 0.2, 0.4)),
              ("ledge", (2.4, 2.875, 2.7), (1.4, 0.25, 0.2)))

#: The rubble heap on the floor: centre [m] and semi-axes (x, y, height) [m].
HEAP = ((2.9, 2.25, 0.0), (0.7, 0.45, 0.5))


@dataclass(frozen=True)
class Surface:
    """One sampled surface: its area [m²] and a sampler ``(rng, n) -> (points, normals)``
    whose points may be dropped by ``hidden`` (points → bool mask)."""

    name: str
    area: float
    sample: Callable[[np.random.Generator, int], tuple[np.ndarray, np.ndarray]]


def _plane(origin, u_axis, v_axis, normal) -> Callable:
    origin, u_axis, v_axis = (np.asarray(a, dtype=float) for a in (origin, u_axis, v_axis))
    normal = np.asarray(normal, dtype=float)

    def sample(rng, n):
        u, v = rng.random(n), rng.random(n)
        return origin + u[:, None] * u_axis + v[:, None] * v_axis, np.broadcast_to(
            normal, (n, 3))
    return sample


def _sphere_cap(centre, radius: float, y_max: float) -> Callable:
    """Area-uniform points on the sphere below the plane y = y_max (its visible cap)."""
    centre = np.asarray(centre, dtype=float)
    s_lo = -1.0
    s_hi = float(np.clip((y_max - centre[1]) / radius, -1.0, 1.0))

    def sample(rng, n):
        s = s_lo + (s_hi - s_lo) * rng.random(n)          # u_y, uniform (Archimedes)
        phi = 2.0 * math.pi * rng.random(n)
        rho = np.sqrt(np.clip(1.0 - s * s, 0.0, 1.0))
        u = np.c_[rho * np.cos(phi), s, rho * np.sin(phi)]
        return centre + radius * u, u
    return sample


def _heap(centre, axes) -> Callable:
    """Points on the upper half of an ellipsoid (not area-exact: a rubble heap)."""
    centre, axes = np.asarray(centre, dtype=float), np.asarray(axes, dtype=float)

    def sample(rng, n):
        z = rng.random(n)                                  # upper hemisphere of the unit
        phi = 2.0 * math.pi * rng.random(n)                # sphere, area-uniform
        rho = np.sqrt(1.0 - z * z)
        u = np.c_[rho * np.cos(phi), rho * np.sin(phi), z]
        normal = u / axes
        normal /= np.linalg.norm(normal, axis=1)[:, None]
        return centre + u * axes, normal
    return sample


def _box_faces(name: str, centre, size, hidden_normal) -> list[Surface]:
    """The faces of a box but the one with outward normal ``hidden_normal``."""
    c, h = np.asarray(centre, dtype=float), 0.5 * np.asarray(size, dtype=float)
    out = []
    for axis in range(3):
        u, v = [k for k in range(3) if k != axis]
        for sign in (-1.0, 1.0):
            normal = np.zeros(3)
            normal[axis] = sign
            if tuple(normal) == tuple(hidden_normal):
                continue
            origin = c.copy()
            origin[axis] += sign * h[axis]
            origin[u] -= h[u]
            origin[v] -= h[v]
            du, dv = np.zeros(3), np.zeros(3)
            du[u], dv[v] = 2 * h[u], 2 * h[v]
            out.append(Surface(f"{name}{'-+'[sign > 0]}{'xyz'[axis]}",
                               4 * h[u] * h[v], _plane(origin, du, dv, normal)))
    return out


def scan_surfaces(spec: SceneSpec) -> tuple[list[Surface], Callable[[np.ndarray], np.ndarray]]:
    """The scan's surfaces (module docstring) and the mask of points hidden from a scanner
    (under the vehicle, inside the bulge or a clutter box)."""
    L, W, H = spec.roadway_length, spec.roadway_width, spec.roadway_height
    surfaces = [
        Surface("floor", L * W, _plane((0, -0.5 * W, 0), (L, 0, 0), (0, W, 0), (0, 0, 1))),
        Surface("roof", L * W, _plane((0, -0.5 * W, H), (L, 0, 0), (0, W, 0), (0, 0, -1))),
        Surface("wall -y", L * H, _plane((0, -0.5 * W, 0), (L, 0, 0), (0, 0, H), (0, 1, 0))),
        Surface("wall +y", L * H, _plane((0, 0.5 * W, 0), (L, 0, 0), (0, 0, H), (0, -1, 0))),
    ]
    centre, radius = BULGE
    cos_cut = float(np.clip((0.5 * W - centre[1]) / radius, -1.0, 1.0))
    surfaces.append(Surface("bulge", 2 * math.pi * radius * radius * (1 + cos_cut),
                            _sphere_cap(centre, radius, 0.5 * W)))
    (hx, hy, hz), (ax, ay, az) = HEAP
    p = 1.6075                                 # Knud Thomsen's ellipsoid area, halved
    heap_area = 2 * math.pi * (((ax * ay) ** p + (ax * az) ** p + (ay * az) ** p) / 3) ** (1 / p)
    surfaces.append(Surface("heap", heap_area, _heap((hx, hy, hz), (ax, ay, az))))
    for name, c, size in WALL_BOXES:
        surfaces += _box_faces(name, c, size, (0.0, 1.0, 0.0))
    veh_lo = np.array(spec.vehicle_xyz) - 0.5 * np.array(spec.vehicle_size)
    veh_hi = np.array(spec.vehicle_xyz) + 0.5 * np.array(spec.vehicle_size)
    boxes = [(np.array(c) - 0.5 * np.array(s), np.array(c) + 0.5 * np.array(s))
             for _, c, s in WALL_BOXES]

    def hidden(points: np.ndarray) -> np.ndarray:
        out = np.all((points > veh_lo - 1e-9) & (points < veh_hi + 1e-9), axis=1)
        out |= np.linalg.norm(points - np.array(centre), axis=1) < radius - 1e-9
        for lo, hi in boxes:
            out |= np.all((points > lo + 1e-9) & (points < hi - 1e-9), axis=1)
        return out
    return surfaces, hidden


def scan_chunks(spec: SceneSpec, count: int, seed: int, roughness: float = ROUGHNESS,
                chunk: int = CHUNK) -> Iterator[np.ndarray]:
    """The scan's ``count`` points [m], in chunks of at most ``chunk`` (module docstring)."""
    if count < 1:
        raise ValueError(f"a scan needs at least one point, got {count}")
    rng = np.random.Generator(np.random.PCG64(seed))
    surfaces, hidden = scan_surfaces(spec)
    share = np.array([s.area for s in surfaces])
    share /= share.sum()
    left = count
    while left > 0:
        want = min(chunk, left)
        got = []
        have = 0
        while have < want:
            n = want - have
            which = rng.choice(len(surfaces), size=n, p=share)
            pts, nrm = np.empty((n, 3)), np.empty((n, 3))
            for k, s in enumerate(surfaces):
                sel = np.flatnonzero(which == k)
                if len(sel):
                    pts[sel], nrm[sel] = s.sample(rng, len(sel))
            keep = ~hidden(pts)
            pts = pts[keep] + nrm[keep] * rng.normal(0.0, roughness, (int(keep.sum()), 1))
            got.append(pts)
            have += len(pts)
        yield np.concatenate(got)[:want]
        left -= want


def write_scan(path: Path, spec: SceneSpec, count: int, seed: int, fmt: str,
               progress: Callable[[int], None] | None = None) -> Path:
    """Write the scan of ``count`` points to ``path`` in ``fmt`` (:data:`FORMATS`), in mm,
    a chunk at a time; ``progress(points written)`` after each chunk."""
    if fmt not in FORMATS:
        raise ValueError(f"unknown scan format {fmt!r} (one of {', '.join(FORMATS)})")
    path = Path(path)
    done = 0
    if fmt == "npy":
        out = np.lib.format.open_memmap(path, mode="w+", dtype=np.float32, shape=(count, 3))
        for pts in scan_chunks(spec, count, seed):
            out[done:done + len(pts)] = pts * 1e3
            done += len(pts)
            if progress:
                progress(done)
        out.flush()
        del out
        return path
    import laspy

    header = laspy.LasHeader(point_format=0, version="1.2")
    header.scales = np.full(3, LAS_SCALE_MM)
    header.offsets = np.zeros(3)
    with laspy.open(path, mode="w", header=header, do_compress=fmt == "laz") as writer:
        for pts in scan_chunks(spec, count, seed):
            record = laspy.ScaleAwarePointRecord.zeros(len(pts), header=header)
            record.x, record.y, record.z = (pts[:, k] * 1e3 for k in range(3))
            writer.write_points(record)
            done += len(pts)
            if progress:
                progress(done)
    return path


def read_scan_mm(path: Path, chunk: int = CHUNK) -> Iterator[np.ndarray]:
    """A scan file this module wrote, back in chunks of points [mm] (float64)."""
    path = Path(path)
    if path.suffix.lower() == ".npy":
        data = np.load(path, mmap_mode="r", allow_pickle=False)
        for i in range(0, len(data), chunk):
            yield np.asarray(data[i:i + chunk], dtype=float)
        return
    import laspy

    with laspy.open(path) as reader:
        for record in reader.chunk_iterator(chunk):
            yield np.c_[np.asarray(record.x), np.asarray(record.y), np.asarray(record.z)]


__all__ = ["CHUNK", "FORMATS", "ROUGHNESS", "read_scan_mm", "scan_chunks", "scan_surfaces",
           "write_scan"]
