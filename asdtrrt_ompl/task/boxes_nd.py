"""Random N-D box worlds: a generic OMPL problem in 4 to 7 dimensions, as a benchmark query.

The unit N-cube with a wall across x0 = 0.5 that leaves one window (x1 > 0.65 and, from 3-D
on, x2 > 0.6), random axis-aligned boxes, a start left of the wall and a goal right of it.
As in :mod:`~asdtrrt_ompl.task.circles2d` the problem is what a user writes: a Python
``ob.StateValidityChecker`` whose ``clearance()`` is the signed distance to the nearest box,
OMPL's ``DiscreteMotionValidator`` and every planner's defaults.

A world is drawn from a numpy ``Generator`` passed in (:func:`random_world`).  Boxes keep
:data:`CORRIDOR_CLEARANCE` from a corridor polyline (start, in front of the window, behind
it, goal), so every world has a solution; otherwise they fall anywhere, the corridor's
neighbourhood included.  :meth:`BoxWorld.segment_free` is the exact segment test (the slab
test against every closed box) of the benchmark's clipping count.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import ompl.base as ob
import ompl.geometric as og

from asdtrrt_ompl.ompl_bridge.convert import ArrayStateChecker, bounded_space, path_values
from asdtrrt_ompl.task.circles2d import clipping_segments
from asdtrrt_ompl.task.experiment import Experiment, checked_setup

#: Smallest distance of a random box to the corridor polyline (which holds start and goal).
CORRIDOR_CLEARANCE = 0.05
#: The wall's slab in x0 and the window's lower edges in x1 and x2.
WALL = (0.45, 0.55)
WINDOW = (0.65, 0.6)


@dataclass(frozen=True)
class BoxWorld:
    """Closed axis-aligned boxes in the unit N-cube and a query through them.

    Attributes
    ----------
    low, high : numpy.ndarray
        (M, N) box corners (the wall's boxes first).
    start, goal : numpy.ndarray
        The query.
    """

    low: np.ndarray
    high: np.ndarray
    start: np.ndarray
    goal: np.ndarray

    @property
    def dimension(self) -> int:
        return self.low.shape[1]

    def signed_distance(self, p: np.ndarray) -> float:
        """Euclidean distance from ``p`` to the nearest box (negative inside one)."""
        return float(np.min(_box_distances(self.low, self.high, p)))

    def segment_free(self, a: np.ndarray, b: np.ndarray) -> bool:
        """Whether the whole segment ``a -> b`` misses every closed box, exactly."""
        return not np.any(_segment_hits(self.low, self.high, a, b))


def _box_distances(low: np.ndarray, high: np.ndarray, p: np.ndarray) -> np.ndarray:
    """Signed distance of ``p`` to every box: outside part plus (negative) inside part."""
    q = np.maximum(low - p, p - high)
    outside = np.sqrt(np.einsum("ij,ij->i", np.maximum(q, 0.0), np.maximum(q, 0.0)))
    return outside + np.minimum(np.max(q, axis=1), 0.0)


def _segment_hits(low: np.ndarray, high: np.ndarray, a: np.ndarray, b: np.ndarray
                  ) -> np.ndarray:
    """Per box: whether the segment ``a -> b`` meets it (slab test, closed boxes)."""
    a = np.asarray(a, dtype=float)
    d = np.asarray(b, dtype=float) - a
    lo_t = np.zeros(len(low))
    hi_t = np.ones(len(low))
    for k in range(len(a)):
        if d[k] == 0.0:
            outside = (a[k] < low[:, k]) | (a[k] > high[:, k])
            hi_t = np.where(outside, -1.0, hi_t)
            continue
        t1 = (low[:, k] - a[k]) / d[k]
        t2 = (high[:, k] - a[k]) / d[k]
        lo_t = np.maximum(lo_t, np.minimum(t1, t2))
        hi_t = np.minimum(hi_t, np.maximum(t1, t2))
    return lo_t <= hi_t


def wall_boxes(dim: int) -> tuple[np.ndarray, np.ndarray]:
    """The wall across x0 with its window (module docstring), as (low, high) rows."""
    low = np.zeros((2 if dim >= 3 else 1, dim))
    high = np.ones_like(low)
    low[:, 0], high[:, 0] = WALL
    high[0, 1] = WINDOW[0]
    if dim >= 3:
        high[1, 2] = WINDOW[1]
    return low, high


def corridor(dim: int, start: np.ndarray, goal: np.ndarray) -> np.ndarray:
    """The polyline every world keeps free: start, in front of the window, behind it, goal."""
    centre = [0.5 * (WINDOW[0] + 1.0), 0.5 * (WINDOW[1] + 1.0)]
    front = start.copy()
    front[0] = WALL[0] - CORRIDOR_CLEARANCE
    behind = goal.copy()
    behind[0] = WALL[1] + CORRIDOR_CLEARANCE
    for k in range(1, min(dim, 3)):
        front[k] = behind[k] = centre[k - 1]
    return np.array([start, front, behind, goal])


def random_world(rng: np.random.Generator, dim: int, n_boxes: int, side: float) -> BoxWorld:
    """A world of ``n_boxes`` random boxes of side ``side`` drawn from ``rng``."""
    if dim < 2:
        raise ValueError(f"a box world needs at least 2 dimensions, got {dim}")
    start = rng.uniform(0.1, 0.9, dim)
    goal = rng.uniform(0.1, 0.9, dim)
    start[0], goal[0] = rng.uniform(0.05, 0.2), rng.uniform(0.8, 0.95)
    keep_free = corridor(dim, start, goal)
    wall_low, wall_high = wall_boxes(dim)
    lows, highs = [], []
    m = CORRIDOR_CLEARANCE
    while len(lows) < n_boxes:
        lo = rng.uniform(0.0, 1.0 - side, dim)
        hi = lo + side
        if not any(_segment_hits(lo[None] - m, hi[None] + m, a, b)[0]
                   for a, b in zip(keep_free[:-1], keep_free[1:], strict=True)):
            lows.append(lo)
            highs.append(hi)
    return BoxWorld(np.vstack([wall_low, np.array(lows)]),
                    np.vstack([wall_high, np.array(highs)]), start, goal)


class BoxValidityChecker(ArrayStateChecker):
    """Valid = outside every closed box; ``clearance`` = the signed distance to the nearest.

    ``calls`` counts ``isValid`` and ``clearance`` calls, as the circle worlds' checker does."""

    def __init__(self, si: ob.SpaceInformation, world: BoxWorld):
        super().__init__(si, world.dimension)
        self._world = world
        self.calls = 0

    def isValid(self, state) -> bool:  # noqa: N802 - OMPL's name
        return self.clearance(state) > 0.0

    def clearance(self, state) -> float:
        self.calls += 1
        return self._world.signed_distance(self.values(state))


def make_setup(world: BoxWorld) -> og.SimpleSetup:
    """The SimpleSetup of ``world``'s query: OMPL's default resolution and motion validator."""
    dim = world.dimension
    return checked_setup(bounded_space(np.zeros(dim), np.ones(dim)),
                         lambda si: BoxValidityChecker(si, world), world.start,
                         world.goal)[0]


def boxes_experiment(world: BoxWorld, name: str) -> Experiment:
    """``world``'s query as an :class:`Experiment`, recording ``exact clipping segments``."""
    def path_metrics(setup, path) -> dict[str, float]:
        pts = path_values(path, world.dimension)
        return {"exact clipping segments REAL": float(clipping_segments(world.segment_free,
                                                                        pts))}

    return Experiment(name=name, make_setup=lambda: make_setup(world),
                      path_metrics=path_metrics,
                      description=f"unit {world.dimension}-cube, wall with a window, "
                                  f"{len(world.low) - len(wall_boxes(world.dimension)[0])} "
                                  "random boxes")


__all__ = ["BoxValidityChecker", "BoxWorld", "boxes_experiment", "corridor", "make_setup",
           "random_world", "wall_boxes"]
