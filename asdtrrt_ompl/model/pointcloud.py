"""The roadway's point cloud: a simulated LiDAR scan, or a point file read whole.

:func:`generate_point_cloud` scans the roadway surfaces and the rock bulge from a sensor on
the vehicle (reproducible from a seed).  :func:`load_points` reads a point file that fits
in memory (an exported scene's points) as one array in metres, the unit of everything else
(world frame of :mod:`asdtrrt_ompl.model.scene`); a scanner's file of any size is read by
:mod:`asdtrrt_ompl.model.scan_load` into its occupied voxels.

Bad input is one :class:`~asdtrrt_ompl.errors.ProblemError` line: a point file that is
missing, pickled, of the wrong shape or not finite; a scanner that is not inside the roadway
or sees almost nothing of it (sizes not in mm, a bulge around the vehicle).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from asdtrrt_ompl.errors import ProblemError
from asdtrrt_ompl.model.scan_load import scan_chunks
from asdtrrt_ompl.problem.roadway import PointCloudSpec, SceneSpec

# SENSOR_HEIGHT: height of the scanner above the vehicle deck [m], a LiDAR on a short mast
# at the middle of the deck (it has no collision body: a real mast would be a scene obstacle
# of its own).  Defined with the file's rules, whose loader checks it is in the roadway.
from asdtrrt_ompl.problem.roadway_rules import SENSOR_HEIGHT
from asdtrrt_ompl.problem.units import MM


# -- the generated point cloud ------------------------------------------------------------
def sensor_position(spec: SceneSpec) -> np.ndarray:
    """Where the simulated scanner sits: above the middle of the vehicle deck [m]."""
    vx, vy, vz = spec.vehicle_xyz
    return np.array([vx, vy, vz + 0.5 * spec.vehicle_size[2] + SENSOR_HEIGHT])


#: The scan is refused when fewer than this share of the first candidates is visible: the
#: sensor is then boxed in (by the bulge, or by sizes given in the wrong unit), and rejection
#: sampling would take thousands of batches.
MIN_VISIBLE_SHARE = 0.02


def check_sensor(spec: SceneSpec) -> None:
    """Raise one line unless the scanner lies inside the roadway's free volume."""
    where = f"{spec.source}: scene.vehicle" if spec.source else "scene.vehicle"
    sensor = sensor_position(spec)
    L, W, H = spec.roadway_length, spec.roadway_width, spec.roadway_height
    inside = 0.0 < sensor[0] < L and abs(sensor[1]) < 0.5 * W and 0.0 < sensor[2] < H
    if not inside:
        raise ProblemError(
            f"{where}: the point-cloud scanner, {SENSOR_HEIGHT / MM:g} mm above the middle of "
            f"the deck, is at {np.round(sensor / MM, 1).tolist()} mm, outside the roadway "
            f"(0..{L / MM:g}, +-{0.5 * W / MM:g}, 0..{H / MM:g} mm): are the sizes in mm?")


def generate_point_cloud(spec: SceneSpec, pc: PointCloudSpec) -> np.ndarray:
    """A LiDAR-like scan of the roadway, reproducible from ``pc.seed``.

    Method: points area-uniform on the roadway surfaces (floor, roof, both walls) that a
    scanner on the vehicle can see — a candidate is kept only if the segment from the sensor
    (``sensor_position``) to it misses the vehicle body and the rock bulge — plus the visible
    cap of the bulge sphere (its part in front of the +y wall).  The bulge is sampled on a
    jittered Fibonacci lattice at one point per ``resolution``² of area, so its OcTree is a
    closed shell of leaves (no pipe-sized holes a random sample could leave); the walls get
    the remaining points.  Every point is then moved along its surface normal by Gaussian
    noise of standard deviation ``roughness``.  All randomness comes from one
    ``numpy.random.Generator(PCG64(seed))``, so the same seed gives the same cloud.

    Parameters
    ----------
    spec : SceneSpec
        The roadway dimensions and the vehicle (the occluder and the sensor's mount).
    pc : PointCloudSpec
        count, seed, roughness, bulge_xyz, bulge_radius, resolution (SI).

    Returns
    -------
    numpy.ndarray
        ``pc.count`` × 3 points [m].
    """
    check_sensor(spec)
    rng = np.random.Generator(np.random.PCG64(pc.seed))
    L, W, H = spec.roadway_length, spec.roadway_width, spec.roadway_height
    sensor = sensor_position(spec)
    veh_lo = np.array(spec.vehicle_xyz) - 0.5 * np.array(spec.vehicle_size)
    veh_hi = np.array(spec.vehicle_xyz) + 0.5 * np.array(spec.vehicle_size)
    bulge = None
    if pc.bulge_xyz is not None and pc.bulge_radius > 0:
        bulge = (np.array(pc.bulge_xyz), pc.bulge_radius)

    parts = []
    n_bulge = 0
    if bulge is not None:
        centre, radius = bulge
        # Visible cap: the sphere's part in front of the +y wall (y < W/2).
        cos_cut = float(np.clip((0.5 * W - centre[1]) / radius, -1.0, 1.0))
        cap_area = 2 * math.pi * radius * radius * (1.0 + cos_cut)
        n_bulge = min(int(math.ceil(cap_area / pc.resolution ** 2)), pc.count // 2)
        if n_bulge > 0:
            pts, normals = _bulge_cap(rng, centre, radius, cos_cut, n_bulge)
            parts.append(pts + normals * rng.normal(0.0, pc.roughness, (n_bulge, 1)))

    # Surfaces: (area, point sampler, outward normal into the free volume).
    surfaces = [
        (L * W, lambda u, v: np.c_[L * u, W * (v - 0.5), np.zeros_like(u)], (0, 0, 1)),
        (L * W, lambda u, v: np.c_[L * u, W * (v - 0.5), np.full_like(u, H)], (0, 0, -1)),
        (L * H, lambda u, v: np.c_[L * u, np.full_like(u, -0.5 * W), H * v], (0, 1, 0)),
        (L * H, lambda u, v: np.c_[L * u, np.full_like(u, 0.5 * W), H * v], (0, -1, 0)),
    ]
    areas = np.array([s[0] for s in surfaces])
    need = pc.count - n_bulge
    kept: list[np.ndarray] = []
    have = 0
    for _ in range(1000):               # rejection sampling; each batch keeps a fair share
        if have >= need:
            break
        batch = max(2 * (need - have), 256)
        which = rng.choice(len(surfaces), size=batch, p=areas / areas.sum())
        u, v = rng.random(batch), rng.random(batch)
        pts = np.empty((batch, 3))
        nrm = np.empty((batch, 3))
        for k, (_, sampler, normal) in enumerate(surfaces):
            sel = which == k
            pts[sel] = sampler(u[sel], v[sel])
            nrm[sel] = normal
        visible = ~_segment_hits_box(sensor, pts, veh_lo, veh_hi)
        if bulge is not None:
            visible &= ~_segment_hits_sphere(sensor, pts, *bulge)
        if not kept and visible.mean() < MIN_VISIBLE_SHARE:
            raise _blind(spec, visible.mean())
        pts, nrm = pts[visible], nrm[visible]
        pts = pts + nrm * rng.normal(0.0, pc.roughness, (len(pts), 1))
        kept.append(pts)
        have += len(pts)
    else:
        raise _blind(spec, have / max(need, 1))
    walls = np.concatenate(kept)[:need]
    parts.insert(0, walls)
    return np.concatenate(parts)


def _blind(spec: SceneSpec, share: float) -> ProblemError:
    where = f"{spec.source}: scene.point_cloud" if spec.source else "scene.point_cloud"
    return ProblemError(f"{where}: the scanner on the vehicle sees only {100 * share:.2g}% of "
                        "the roadway surfaces (the vehicle or the bulge hides them): no scan "
                        "can be made")


def _bulge_cap(rng, centre, radius, cos_cut, n):
    """n points on the sphere cap {u_y < cos_cut} on a jittered Fibonacci lattice."""
    # Area-uniform on a sphere cap = uniform in the axial coordinate (Archimedes); here the
    # axis is -y and the axial coordinate s = -u_y runs over [-cos_cut, 1].
    i = np.arange(n) + rng.random(n)
    s = 1.0 - (1.0 + cos_cut) * i / n
    phi = i * math.pi * (3.0 - math.sqrt(5.0))
    rho = np.sqrt(np.clip(1.0 - s * s, 0.0, 1.0))
    u = np.c_[rho * np.cos(phi), -s, rho * np.sin(phi)]
    return centre + radius * u, u


def _segment_hits_box(p0: np.ndarray, p1: np.ndarray, lo: np.ndarray, hi: np.ndarray):
    """For segments p0 → p1[k], whether each crosses the open box (lo, hi) (slab test)."""
    d = p1 - p0
    with np.errstate(divide="ignore", invalid="ignore"):
        t0 = (lo - p0) / d
        t1 = (hi - p0) / d
    tmin = np.where(np.isnan(t0), -np.inf, np.minimum(t0, t1))
    tmax = np.where(np.isnan(t0), np.inf, np.maximum(t0, t1))
    # Axes where the segment is parallel: inside the slab or never.
    par = d == 0
    inside = (p0 > lo) & (p0 < hi)
    tmin = np.where(par, np.where(inside, -np.inf, np.inf), tmin)
    tmax = np.where(par, np.where(inside, np.inf, -np.inf), tmax)
    enter = np.maximum(tmin.max(axis=1), 0.0)
    leave = np.minimum(tmax.min(axis=1), 1.0)
    # A surface point touching the box (e.g. floor under the deck) is hidden, hence "< 1".
    return enter < leave - 1e-12


def _segment_hits_sphere(p0, p1, centre, radius):
    """Whether each segment p0 → p1[k] passes through the ball (strictly inside)."""
    d = p1 - p0
    f = p0 - centre
    a = np.einsum("ij,ij->i", d, d)
    t = np.clip(-(d @ f) / a, 0.0, 1.0)
    closest = p0 + t[:, None] * d
    return np.linalg.norm(closest - centre, axis=1) < radius


# -- point files ---------------------------------------------------------------------------
#: Most points :func:`load_points` returns as one array (a scan of any size is read through
#: :func:`asdtrrt_ompl.model.scan_load.load_scan` instead, into its voxels).
MAX_FILE_POINTS = 5_000_000


def load_points(path: str | Path, scale: float = MM) -> np.ndarray:
    """Every point of a point file as one array [m]: the file's unit is ``scale`` [m]
    (millimetres by default; an exported scene's ``scene_points.npy`` is in metres).

    Any format :func:`asdtrrt_ompl.model.scan_load.scan_chunks` reads.  For clouds that fit
    in memory: at most :data:`MAX_FILE_POINTS` points.

    Raises
    ------
    ProblemError
        One line naming the file: missing, unreadable, too many points, wrong shape, empty
        or not finite.
    """
    parts, total = [], 0
    for part in scan_chunks(path):
        total += len(part)
        if total > MAX_FILE_POINTS:
            raise ProblemError(f"{path}: more than {MAX_FILE_POINTS} points (read it as a "
                               "scan, scene.point_cloud.file, to keep only its voxels)")
        parts.append(part)
    return np.concatenate(parts) * scale
