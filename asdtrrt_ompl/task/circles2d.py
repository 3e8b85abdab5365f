"""Random 2-D worlds of circles: an OMPL problem as a user writes one, as a benchmark query.

The unit square with random discs, a start on its left and a goal on its right, a Python
``ob.StateValidityChecker`` whose ``clearance()`` is the signed distance to the nearest disc,
and OMPL's own motion validator (``DiscreteMotionValidator``, which calls the Python checker
at every sample).  Nothing here is tuned for AS-DTRRT: every planner keeps its defaults.

A world is drawn from a numpy ``Generator`` passed in (:func:`random_world`): the start and
the goal first, then discs that keep :data:`END_CLEARANCE` from both; a world whose start
and goal are not connected in a grid of the free space (cells :data:`GRID_CELL` wide, with
the same clearance) is drawn again, so every world has a solution.  The exact segment test
(:meth:`CircleWorld.segment_free`: the segment's nearest point to every centre lies beyond
the radius) is the benchmark's check that no returned segment clips a disc between the
validator's samples.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import ompl.base as ob
import ompl.geometric as og
from scipy import ndimage

from asdtrrt_ompl.ompl_bridge.convert import bounded_space, path_values
from asdtrrt_ompl.task.experiment import Experiment, checked_setup

#: Smallest distance of a disc to the start and the goal, and the clearance a free grid cell
#: needs in the solvability check.
END_CLEARANCE = 0.02
#: Cell of the free-space grid that checks a drawn world is solvable.
GRID_CELL = 0.005
#: Most draws of one world before giving up (a solvable world is found in a few).
MAX_DRAWS = 100


@dataclass(frozen=True)
class CircleWorld:
    """Discs in the unit square and a query through them.

    Attributes
    ----------
    centres : numpy.ndarray
        (N, 2) disc centres.
    radii : numpy.ndarray
        (N,) radii.
    start, goal : numpy.ndarray
        The query.
    """

    centres: np.ndarray
    radii: np.ndarray
    start: np.ndarray
    goal: np.ndarray

    def signed_distance(self, p: np.ndarray) -> float:
        """Distance from ``p`` to the nearest disc (negative inside one)."""
        d = self.centres - p
        return float(np.min(np.sqrt(np.einsum("ij,ij->i", d, d)) - self.radii))

    def signed_distances(self, P: np.ndarray) -> np.ndarray:
        """:meth:`signed_distance` of many points (M, 2) at once."""
        d = P[:, None, :] - self.centres[None, :, :]
        return np.min(np.sqrt(np.einsum("mij,mij->mi", d, d)) - self.radii, axis=1)

    def segment_free(self, a: np.ndarray, b: np.ndarray) -> bool:
        """Whether the whole segment ``a -> b`` misses every (closed) disc, exactly."""
        d = np.asarray(b, dtype=float) - a
        dd = float(d @ d)
        ca = self.centres - a
        t = np.clip(ca @ d / dd, 0.0, 1.0) if dd > 0.0 else np.zeros(len(ca))
        near = ca - t[:, None] * d
        return bool(np.all(np.einsum("ij,ij->i", near, near) > self.radii ** 2))


def random_world(rng: np.random.Generator, n_circles: int = 30,
                 radius: tuple[float, float] = (0.04, 0.09)) -> CircleWorld:
    """A solvable world drawn from ``rng`` (module docstring).

    Raises
    ------
    RuntimeError
        When :data:`MAX_DRAWS` draws give no solvable world (too many or too large discs).
    """
    for _ in range(MAX_DRAWS):
        start = np.array([rng.uniform(0.03, 0.12), rng.uniform(0.03, 0.97)])
        goal = np.array([rng.uniform(0.88, 0.97), rng.uniform(0.03, 0.97)])
        centres, radii = [], []
        while len(centres) < n_circles:
            c, r = rng.uniform(0.0, 1.0, 2), rng.uniform(*radius)
            if all(np.linalg.norm(c - p) > r + END_CLEARANCE for p in (start, goal)):
                centres.append(c)
                radii.append(r)
        world = CircleWorld(np.array(centres), np.array(radii), start, goal)
        if _solvable(world):
            return world
    raise RuntimeError(f"no solvable world of {n_circles} discs in {MAX_DRAWS} draws")


def _solvable(world: CircleWorld) -> bool:
    """Start and goal in one connected component of the free grid cells."""
    n = round(1.0 / GRID_CELL)
    axis = (np.arange(n) + 0.5) * GRID_CELL
    X, Y = np.meshgrid(axis, axis, indexing="ij")
    free = (world.signed_distances(np.column_stack([X.ravel(), Y.ravel()]))
            > END_CLEARANCE / 2).reshape(n, n)
    labels, _ = ndimage.label(free)
    cell = [tuple(np.minimum((p / GRID_CELL).astype(int), n - 1)) for p in (world.start,
                                                                             world.goal)]
    return labels[cell[0]] != 0 and labels[cell[0]] == labels[cell[1]]


class CircleValidityChecker(ob.StateValidityChecker):
    """Valid = outside every disc; ``clearance`` = the signed distance to the nearest one.

    ``calls`` counts ``isValid`` and ``clearance`` calls (a cost that does not depend on the
    machine's load: ``benchmark/checker_calls.py``)."""

    def __init__(self, si: ob.SpaceInformation, world: CircleWorld):
        super().__init__(si)
        self._world = world
        self._p = np.empty(2)
        self.calls = 0

    def isValid(self, state) -> bool:  # noqa: N802 - OMPL's name
        return self.clearance(state) > 0.0

    def clearance(self, state) -> float:
        self.calls += 1
        self._p[0], self._p[1] = state[0], state[1]
        return self._world.signed_distance(self._p)


def make_setup(world: CircleWorld) -> og.SimpleSetup:
    """The SimpleSetup of ``world``'s query: OMPL's default resolution and motion validator."""
    return checked_setup(bounded_space([0.0, 0.0], [1.0, 1.0]),
                         lambda si: CircleValidityChecker(si, world), world.start,
                         world.goal)[0]


def clipping_segments(segment_free, pts: np.ndarray) -> int:
    """How many segments of the polyline ``pts`` fail the exact test ``segment_free``."""
    return sum(not segment_free(a, b) for a, b in zip(pts[:-1], pts[1:], strict=True))


def circles_experiment(world: CircleWorld, name: str) -> Experiment:
    """``world``'s query as an :class:`Experiment`; every run records how many of its
    returned segments clip a disc (``exact clipping segments``, the exact test)."""
    def path_metrics(setup, path) -> dict[str, float]:
        pts = path_values(path, 2)
        return {"exact clipping segments REAL": float(clipping_segments(world.segment_free,
                                                                        pts))}

    return Experiment(name=name, make_setup=lambda: make_setup(world),
                      path_metrics=path_metrics,
                      description=f"unit square, {len(world.radii)} random discs, "
                                  f"{_fmt(world.start)} -> {_fmt(world.goal)}")


def _fmt(p: np.ndarray) -> str:
    return "(" + ", ".join(f"{v:.3f}" for v in p) + ")"


__all__ = ["CircleValidityChecker", "CircleWorld", "circles_experiment", "clipping_segments",
           "make_setup", "random_world"]
