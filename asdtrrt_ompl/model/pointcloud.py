"""The roadway's point cloud: a simulated LiDAR scan, or points read from a file.

:func:`generate_point_cloud` scans the roadway surfaces and the rock bulge from a sensor on
the vehicle (reproducible from a seed); :func:`load_points` reads an N×3 ``.npy``, ``.csv``
or ``.ply`` file.  Point files are millimetres (the problem file's unit) and are returned in
metres, the unit of everything else (world frame of :mod:`asdtrrt_ompl.model.scene`).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from asdtrrt_ompl.errors import ProblemError
from asdtrrt_ompl.problem.roadway import MM, PointCloudSpec, SceneSpec

# Height of the scanner above the vehicle deck [m]: a LiDAR on a short mast at the middle of
# the deck (it has no collision body: a real mast would be a scene obstacle of its own).
SENSOR_HEIGHT = 0.8


# -- the generated point cloud ------------------------------------------------------------
def sensor_position(spec: SceneSpec) -> np.ndarray:
    """Where the simulated scanner sits: above the middle of the vehicle deck [m]."""
    vx, vy, vz = spec.vehicle_xyz
    return np.array([vx, vy, vz + 0.5 * spec.vehicle_size[2] + SENSOR_HEIGHT])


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
        pts, nrm = pts[visible], nrm[visible]
        pts = pts + nrm * rng.normal(0.0, pc.roughness, (len(pts), 1))
        kept.append(pts)
        have += len(pts)
    else:
        raise ValueError("the point-cloud sensor sees almost none of the roadway surfaces")
    walls = np.concatenate(kept)[:need]
    parts.insert(0, walls)
    return np.concatenate(parts)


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
def load_points(path: str | Path, scale: float = MM) -> np.ndarray:
    """Read an N×3 point file (.npy, .csv or .ply) in millimetres and return metres.

    ``.csv``: three comma-separated columns x, y, z, optionally one header line; ``.ply``:
    ASCII or binary_little_endian with float/double ``x y z`` properties on the vertex
    element (other properties are ignored).

    Raises
    ------
    ProblemError
        One line naming the file: missing, unreadable, wrong shape, empty or not finite.
    """
    path = Path(path)
    if not path.is_file():
        raise ProblemError(f"{path}: point-cloud file not found")
    suffix = path.suffix.lower()
    try:
        if suffix == ".npy":
            pts = np.load(path, allow_pickle=False)
        elif suffix == ".csv":
            pts = _read_csv(path)
        elif suffix == ".ply":
            pts = _read_ply(path)
        else:
            raise ProblemError(f"{path}: unsupported point file type {suffix!r} "
                               "(use .npy, .csv or .ply)")
    except ProblemError:
        raise
    except Exception as exc:                     # any parse failure becomes one line
        msg = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise ProblemError(f"{path}: cannot read points: {msg}") from None
    pts = np.asarray(pts)
    if pts.ndim != 2 or pts.shape[1] != 3:
        raise ProblemError(f"{path}: expected an N×3 array of points (x, y, z), got shape "
                           f"{pts.shape}")
    if len(pts) == 0:
        raise ProblemError(f"{path}: the point cloud is empty")
    if not np.issubdtype(pts.dtype, np.number):
        raise ProblemError(f"{path}: points must be numbers, got dtype {pts.dtype}")
    pts = pts.astype(float)
    bad = ~np.isfinite(pts).all(axis=1)
    if bad.any():
        raise ProblemError(f"{path}: point {int(np.argmax(bad))} is not finite "
                           f"({bad.sum()} non-finite points: NaN or inf)")
    return pts * scale


def _read_csv(path: Path) -> np.ndarray:
    lines = [ln for ln in path.read_text().splitlines()
             if ln.strip() and not ln.lstrip().startswith("#")]
    rows = [ln.split(",") for ln in lines]

    def numeric(row):
        try:
            [float(v) for v in row]
            return True
        except ValueError:
            return False

    if rows and not numeric(rows[0]):
        rows = rows[1:]                          # a header such as "x,y,z"
    if not rows:
        return np.zeros((0, 3))
    widths = {len(r) for r in rows}
    if len(widths) != 1:
        raise ProblemError(f"{path}: rows have different numbers of columns "
                           f"{sorted(widths)}")
    try:
        return np.array([[float(v) for v in r] for r in rows])
    except ValueError as exc:
        raise ProblemError(f"{path}: not a number: {exc}") from None


_PLY_TYPES = {"char": "i1", "int8": "i1", "uchar": "u1", "uint8": "u1", "short": "i2",
              "int16": "i2", "ushort": "u2", "uint16": "u2", "int": "i4", "int32": "i4",
              "uint": "u4", "uint32": "u4", "float": "f4", "float32": "f4", "double": "f8",
              "float64": "f8"}


def _read_ply(path: Path) -> np.ndarray:
    data = path.read_bytes()
    end = data.find(b"end_header")
    if not data.startswith(b"ply") or end < 0:
        raise ProblemError(f"{path}: not a PLY file (no 'ply' magic or no end_header)")
    header = data[:end].decode("ascii", errors="replace").splitlines()
    body_start = data.index(b"\n", end) + 1
    fmt = None
    elements: list[tuple[str, int, list[tuple[str, str | None, str]]]] = []
    for line in header[1:]:
        words = line.split()
        if not words or words[0] in ("comment", "obj_info"):
            continue
        if words[0] == "format":
            fmt = words[1]
        elif words[0] == "element":
            elements.append((words[1], int(words[2]), []))
        elif words[0] == "property":
            if not elements:
                raise ProblemError(f"{path}: PLY property before any element")
            if words[1] == "list":      # (name, count type, item type)
                elements[-1][2].append((words[4], words[2], words[3]))
            else:
                elements[-1][2].append((words[2], None, words[1]))
    if fmt not in ("ascii", "binary_little_endian"):
        raise ProblemError(f"{path}: unsupported PLY format {fmt!r} "
                           "(use ascii or binary_little_endian)")
    names = [e[0] for e in elements]
    if "vertex" not in names:
        raise ProblemError(f"{path}: PLY has no vertex element")
    vi = names.index("vertex")
    _, n, props = elements[vi]
    pnames = [p[0] for p in props]
    missing = [c for c in "xyz" if c not in pnames]
    if missing:
        raise ProblemError(f"{path}: PLY vertex element lacks propert"
                           f"{'y' if len(missing) == 1 else 'ies'} {' '.join(missing)}")
    if any(p[1] is not None for p in props):
        raise ProblemError(f"{path}: PLY vertex element has a list property")
    for p in props:
        if p[2] not in _PLY_TYPES:
            raise ProblemError(f"{path}: unknown PLY property type {p[2]!r}")
    cols = [pnames.index(c) for c in "xyz"]
    if fmt == "ascii":
        lines = data[body_start:].decode("ascii").splitlines()
        skip = 0
        for e in elements[:vi]:          # ASCII elements are one line per item
            skip += e[1]
        rows = lines[skip:skip + n]
        if len(rows) < n:
            raise ProblemError(f"{path}: PLY declares {n} vertices but has {len(rows)}")
        table = np.array([[float(v) for v in r.split()[:len(props)]] for r in rows])
        if table.shape != (n, len(props)):
            raise ProblemError(f"{path}: PLY vertex rows do not have {len(props)} values")
        return table[:, cols] if n else np.zeros((0, 3))
    offset = body_start
    for e in elements[:vi]:
        if any(p[1] is not None for p in e[2]):
            raise ProblemError(f"{path}: PLY element {e[0]!r} before the vertices has list "
                               "properties (not supported in binary files)")
        offset += e[1] * sum(np.dtype(_PLY_TYPES[p[2]]).itemsize for p in e[2])
    dtype = np.dtype([(p[0], "<" + _PLY_TYPES[p[2]]) for p in props])
    if len(data) < offset + n * dtype.itemsize:
        raise ProblemError(f"{path}: PLY file is truncated ({n} vertices declared)")
    table = np.frombuffer(data, dtype=dtype, count=n, offset=offset)
    return np.stack([table[c].astype(float) for c in "xyz"], axis=1)
