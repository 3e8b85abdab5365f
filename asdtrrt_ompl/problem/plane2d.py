"""The paper's 2-D comparison map (§3.1.3, Table 2): schema, loader and geometry.

``load_plane2d(path)`` validates ``problems/plane2d.yaml`` (one-line errors naming the file
and the field; unknown keys rejected) into a frozen :class:`Plane2DProblem`;
:class:`Plane2DGeometry` answers "is this point free" and "how far to the nearest
obstacle".  The OMPL setup is :func:`asdtrrt_ompl.ompl_bridge.plane2d.make_setup`, the
experiment and AS-DTRRT's environment :mod:`asdtrrt_ompl.task.plane2d`.

Units: the state space is in **mm** (not SI), as the paper's map is: its ``alpha = 0.8``
(eq (12)) is per mm and its 10 mm initial step is a tenth of the map, and path lengths are
compared with Table 2 in mm.  Times are in s.

Besides types and signs, the loader refuses maps that cannot work: coordinates beyond
:data:`MAX_COORDINATE`, a ``collision_resolution`` coarser than the thinnest obstacle (a
motion could step over it) or finer than :data:`MAX_SAMPLES_ACROSS` samples across the
map, an ``initial_step`` below the map's extent over :data:`MAX_STEPS_ACROSS`, a
``cloud_spacing`` that would make more than :data:`MAX_CLOUD_POINTS` outline points, more
than :data:`MAX_OBSTACLES` obstacles, and a start or goal outside the bounds or inside an
obstacle.  A map without obstacles is valid: its point cloud is empty.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from asdtrrt_ompl.problem.fields import Fields, check_vector, read_yaml, require_kind, show
from asdtrrt_ompl.problem.limits import (
    MAX_CLOUD_POINTS,
    MAX_ITERATIONS,
    MAX_RUNS,
    read_time_limit,
)

#: Largest coordinate magnitude [mm] of the map (1000 km; squares stay far from overflow).
MAX_COORDINATE = 1e9
#: Most collision samples on a straight motion across the whole map (diagonal / resolution).
MAX_SAMPLES_ACROSS = 100_000
#: Most initial steps across the whole map (diagonal / initial_step).
MAX_STEPS_ACROSS = 1_000_000
#: Most obstacles (rectangles, circles and points together): every motion check tests
#: each of them.
MAX_OBSTACLES = 10_000


@dataclass(frozen=True)
class Circle:
    """A solid disc [mm]."""

    centre: tuple[float, float]
    radius: float


@dataclass(frozen=True)
class Rectangle:
    """A solid axis-aligned rectangle [mm]."""

    low: tuple[float, float]
    high: tuple[float, float]


@dataclass(frozen=True)
class BenchmarkSettings:
    """The paper's protocol: searches, limit per search [s], S0 [mm], iteration cap."""

    runs: int
    time_limit: float
    initial_step: float
    max_iterations: int


@dataclass(frozen=True)
class Plane2DProblem:
    """A validated 2-D point problem; lengths in mm."""

    name: str
    file: str
    low: tuple[float, float]
    high: tuple[float, float]
    start: tuple[float, float]
    goal: tuple[float, float]
    collision_resolution: float
    cloud_spacing: float
    rectangles: tuple[Rectangle, ...]
    circles: tuple[Circle, ...]
    points: tuple[tuple[float, float], ...]
    point_radius: float
    benchmark: BenchmarkSettings

    @property
    def discs(self) -> tuple[Circle, ...]:
        """Circles and point obstacles together (a point is a disc of ``point_radius``)."""
        return self.circles + tuple(Circle(p, self.point_radius) for p in self.points)

    @property
    def max_extent(self) -> float:
        return float(np.linalg.norm(np.subtract(self.high, self.low)))


# -- loading ------------------------------------------------------------------------------
def load_plane2d(path: str | Path) -> Plane2DProblem:
    """Read and validate a plane2d problem file.

    Raises
    ------
    ProblemError
        One line: ``file: field.path: what is wrong``.
    """
    top, _ = read_yaml(path)
    require_kind(top, "plane2d", "benchmark/plane2d.py takes only 2-D maps")
    name = top.name("name")
    bounds = top.sub("bounds")
    low = bounds.vector("low", 2, bound=MAX_COORDINATE)
    high = bounds.vector("high", 2, bound=MAX_COORDINATE)
    bounds.reject_unknown()
    if not all(h > lo for lo, h in zip(low, high, strict=True)):
        raise bounds.error("high", f"must exceed low {list(low)} in every coordinate")
    extent = math.hypot(high[0] - low[0], high[1] - low[1])
    start = _inside(top, "start", low, high)
    goal = _inside(top, "goal", low, high)
    resolution = top.number("collision_resolution", positive=True, maximum=extent)
    if extent / resolution > MAX_SAMPLES_ACROSS:
        raise top.error("collision_resolution",
                        f"{resolution:g} mm is too fine for a map {extent:g} mm across "
                        f"(at most {MAX_SAMPLES_ACROSS} samples across: use at least "
                        f"{extent / MAX_SAMPLES_ACROSS:.3g} mm)")
    spacing = top.number("cloud_spacing", positive=True, maximum=MAX_COORDINATE)

    obstacles = top.sub("obstacles", {})
    rectangles = []
    for item in obstacles.items("rectangles", []):
        r_low = item.vector("low", 2, bound=MAX_COORDINATE)
        r_high = item.vector("high", 2, bound=MAX_COORDINATE)
        item.reject_unknown()
        if not all(h > lo for lo, h in zip(r_low, r_high, strict=True)):
            raise item.error("high", f"must exceed low {list(r_low)} in every coordinate")
        rectangles.append(Rectangle(r_low, r_high))
    circles = []
    for item in obstacles.items("circles", []):
        circles.append(Circle(item.vector("centre", 2, bound=MAX_COORDINATE),
                              item.number("radius", positive=True, maximum=MAX_COORDINATE)))
        item.reject_unknown()
    points: tuple[tuple[float, float], ...] = ()
    point_radius = 0.0
    if obstacles.has("points"):
        pts = obstacles.sub("points")
        point_radius = pts.number("radius", positive=True, maximum=MAX_COORDINATE)
        xy = pts.raw("xy")
        if not isinstance(xy, list):
            raise pts.error("xy", f"expected a list of [x, y], got {show(xy)}")
        points = tuple(
            check_vector(p, pts.file, f"{pts.where('xy')}[{i}]", 2, bound=MAX_COORDINATE)
            for i, p in enumerate(xy)
        )
        pts.reject_unknown()
    obstacles.reject_unknown()
    count = len(rectangles) + len(circles) + len(points)
    if count > MAX_OBSTACLES:
        raise obstacles.error(None, f"{count} obstacles (at most {MAX_OBSTACLES})")
    _thin_obstacles(top, resolution, rectangles, circles, points, point_radius)

    bench = top.sub("benchmark")
    settings = BenchmarkSettings(
        runs=bench.number("runs", integer=True, minimum=1, maximum=MAX_RUNS),
        time_limit=read_time_limit(bench, "time_limit"),
        initial_step=bench.number("initial_step", positive=True, maximum=MAX_COORDINATE),
        max_iterations=bench.number("max_iterations", integer=True, minimum=0,
                                    maximum=MAX_ITERATIONS),
    )
    if extent / settings.initial_step > MAX_STEPS_ACROSS:
        raise bench.error("initial_step", f"{settings.initial_step:g} mm is too small for a "
                                          f"map {extent:g} mm across (at most "
                                          f"{MAX_STEPS_ACROSS} steps across: use at least "
                                          f"{extent / MAX_STEPS_ACROSS:.3g} mm)")
    bench.reject_unknown()
    top.reject_unknown()

    problem = Plane2DProblem(
        name=name,
        file=str(path),
        low=low,
        high=high,
        start=start,
        goal=goal,
        collision_resolution=resolution,
        cloud_spacing=spacing,
        rectangles=tuple(rectangles),
        circles=tuple(circles),
        points=points,
        point_radius=point_radius,
        benchmark=settings,
    )
    count = cloud_size(problem)
    if count > MAX_CLOUD_POINTS:
        raise top.error("cloud_spacing", f"{spacing:g} mm would sample the obstacle outlines "
                                         f"with {count} points (at most {MAX_CLOUD_POINTS}: "
                                         "use a coarser spacing)")
    checker = Plane2DGeometry(problem)
    for key, xy in (("start", start), ("goal", goal)):
        if not checker.is_free(np.asarray(xy)):
            raise top.error(key, f"{list(xy)} lies inside an obstacle")
    return problem


def _thin_obstacles(top: Fields, resolution: float, rectangles, circles, points,
                    point_radius: float) -> None:
    """Refuse a collision resolution coarser than the thinnest obstacle.

    Motions are checked at samples at most ``collision_resolution`` apart, so a motion
    straight through an obstacle thinner than that can have no sample inside it.
    """
    sizes = [(min(r.high[0] - r.low[0], r.high[1] - r.low[1]), f"obstacles.rectangles[{i}]")
             for i, r in enumerate(rectangles)]
    sizes += [(2 * c.radius, f"obstacles.circles[{i}]") for i, c in enumerate(circles)]
    if points:
        sizes.append((2 * point_radius, "obstacles.points (each a disc of points.radius)"))
    if not sizes:
        return
    thickness, which = min(sizes, key=lambda s: s[0])
    if resolution > thickness:
        raise top.error("collision_resolution",
                        f"{resolution:g} mm is coarser than the thinnest obstacle, {which} "
                        f"({thickness:g} mm across): a motion could pass through it between "
                        f"two samples (use at most {thickness:g} mm)")


def _inside(fields: Fields, key: str, low, high) -> tuple[float, float]:
    xy = fields.vector(key, 2, bound=MAX_COORDINATE)
    if not all(lo <= v <= h for v, lo, h in zip(xy, low, high, strict=True)):
        raise fields.error(key, f"{list(xy)} is outside the bounds {list(low)}..{list(high)}")
    return xy


# -- geometry -----------------------------------------------------------------------------
class Plane2DGeometry:
    """Signed distance [mm] from a point to the nearest obstacle (negative inside)."""

    def __init__(self, problem: Plane2DProblem):
        discs = problem.discs
        self._centres = np.array([c.centre for c in discs], dtype=float).reshape(-1, 2)
        self._radii = np.array([c.radius for c in discs], dtype=float)
        self._low = np.array([r.low for r in problem.rectangles], dtype=float).reshape(-1, 2)
        self._high = np.array([r.high for r in problem.rectangles], dtype=float).reshape(-1, 2)
        self._box_centre = (self._low + self._high) / 2
        self._box_half = (self._high - self._low) / 2
        # Rows for the vectorised test: one column per obstacle.
        self._cx, self._cy = self._centres[:, 0], self._centres[:, 1]
        self._r2 = self._radii**2
        self._lx, self._ly = self._low[:, 0], self._low[:, 1]
        self._hx, self._hy = self._high[:, 0], self._high[:, 1]

    def segment_free(self, a: np.ndarray, b: np.ndarray) -> bool:
        """Whether the whole straight segment a -> b misses every obstacle (exactly).

        Discs: the segment's nearest point to the centre lies beyond the radius.  Boxes: the
        slab test (Liang-Barsky) finds no parameter interval inside the closed box.
        Boundaries count as obstacle, as in :meth:`is_free`.
        """
        a = np.asarray(a, dtype=float)
        d = np.asarray(b, dtype=float) - a
        dd = float(d @ d)
        if len(self._radii):
            ca = self._centres - a
            t = np.clip(ca @ d / dd, 0.0, 1.0) if dd > 0.0 else np.zeros(len(ca))
            near = ca - t[:, None] * d
            if np.any(np.einsum("ij,ij->i", near, near) <= self._r2):
                return False
        if len(self._low):
            lo_t = np.zeros(len(self._low))
            hi_t = np.ones(len(self._low))
            for k in range(2):
                if d[k] == 0.0:
                    outside = (a[k] < self._low[:, k]) | (a[k] > self._high[:, k])
                    hi_t = np.where(outside, -1.0, hi_t)
                    continue
                t1 = (self._low[:, k] - a[k]) / d[k]
                t2 = (self._high[:, k] - a[k]) / d[k]
                lo_t = np.maximum(lo_t, np.minimum(t1, t2))
                hi_t = np.minimum(hi_t, np.maximum(t1, t2))
            if np.any(lo_t <= hi_t):
                return False
        return True

    def signed_distance(self, p: np.ndarray) -> float:
        best = math.inf
        if len(self._radii):
            best = float(np.min(np.linalg.norm(self._centres - p, axis=1) - self._radii))
        if len(self._low):
            # Exact signed distance to a box: outside part plus (negative) inside part.
            q = np.abs(p - self._box_centre) - self._box_half
            outside = np.linalg.norm(np.maximum(q, 0.0), axis=1)
            inside = np.minimum(np.max(q, axis=1), 0.0)
            best = min(best, float(np.min(outside + inside)))
        return best

    def free_mask(self, P: np.ndarray) -> np.ndarray:
        """Whether each row of ``P`` (N, 2) is free (boundaries count as obstacle), at once."""
        P = np.asarray(P, dtype=float).reshape(-1, 2)
        x, y = P[:, 0:1], P[:, 1:2]
        hit = np.zeros(len(P), dtype=bool)
        if len(self._radii):
            dx = x - self._cx
            dy = y - self._cy
            hit |= ((dx * dx + dy * dy) <= self._r2).any(axis=1)
        if len(self._low):
            hit |= ((x >= self._lx) & (x <= self._hx) & (y >= self._ly)
                    & (y <= self._hy)).any(axis=1)
        return ~hit

    def is_free(self, p: np.ndarray) -> bool:
        if len(self._radii):
            d = self._centres - p
            if np.any(np.einsum("ij,ij->i", d, d) <= self._radii**2):
                return False
        if len(self._low):
            if np.any(np.all((p >= self._low) & (p <= self._high), axis=1)):
                return False
        return True


def cloud_size(problem: Plane2DProblem) -> int:
    """How many points :func:`obstacle_cloud` makes (computed without making them)."""
    h = problem.cloud_spacing
    n = sum(max(6, math.ceil(2 * math.pi * c.radius / h)) for c in problem.discs)
    for r in problem.rectangles:
        nx = max(1, math.ceil((r.high[0] - r.low[0]) / h))
        ny = max(1, math.ceil((r.high[1] - r.low[1]) / h))
        n += 2 * (nx + 1) + 2 * (ny - 1)
    return n


def obstacle_cloud(problem: Plane2DProblem) -> np.ndarray:
    """Obstacle outlines sampled every ``cloud_spacing`` mm: the APF's point cloud (N, 2).

    A map without obstacles has an empty cloud, shape (0, 2).
    """
    h = problem.cloud_spacing
    chunks = []
    for c in problem.discs:
        n = max(6, math.ceil(2 * math.pi * c.radius / h))
        t = np.linspace(0, 2 * math.pi, n, endpoint=False)
        chunks.append(
            np.column_stack(
                [c.centre[0] + c.radius * np.cos(t), c.centre[1] + c.radius * np.sin(t)]
            )
        )
    for r in problem.rectangles:
        (x0, y0), (x1, y1) = r.low, r.high
        nx, ny = max(1, math.ceil((x1 - x0) / h)), max(1, math.ceil((y1 - y0) / h))
        xs, ys = np.linspace(x0, x1, nx + 1), np.linspace(y0, y1, ny + 1)
        chunks += [
            np.column_stack([xs, np.full_like(xs, y0)]),
            np.column_stack([xs, np.full_like(xs, y1)]),
            np.column_stack([np.full_like(ys, x0), ys])[1:-1],
            np.column_stack([np.full_like(ys, x1), ys])[1:-1],
        ]
    if not chunks:
        return np.empty((0, 2))
    return np.concatenate(chunks)
