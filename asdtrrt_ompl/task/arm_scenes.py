"""The generic-arms benchmark's scenes: a table, a bookshelf and a cage of boxes.

In the manner of MotionBenchMaker's scenes, each is a handful of axis-aligned boxes placed
in the arm's base frame (x forward, z up, the base at the origin) and sized by the arm's
reach ``R`` [m], so every arm gets a scene it can work in; board and bar thicknesses are
absolute (metres).  Each scene also names the **target regions** the end effector is
placed in by the queries (:mod:`~asdtrrt_ompl.task.arm_queries`) and the region pairs a
query goes between:

* ``table`` — a table in front of the arm (top at the base's height) with a tall divider
  across it and a crate at the back; the query moves the end effector from one side of the
  divider to the other, just above the table;
* ``bookshelf`` — a two-by-two shelf in front of the arm (three boards, back, sides, a
  middle panel); the query moves the end effector from one cubby into another;
* ``cage`` — a cube of bars (twelve edges, a middle bar across the back and the top, a
  floor plate); the query reaches into the cage from beside it, or out of it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: Board thickness of the table and the shelf [m].
BOARD = 0.02
#: Bar thickness of the cage [m].
BAR = 0.025


@dataclass(frozen=True)
class Box:
    """An axis-aligned box, corners ``low`` .. ``high`` [m] in the base frame."""

    name: str
    low: tuple[float, float, float]
    high: tuple[float, float, float]

    @property
    def center(self) -> np.ndarray:
        return 0.5 * (np.asarray(self.low) + np.asarray(self.high))

    @property
    def size(self) -> np.ndarray:
        return np.asarray(self.high) - np.asarray(self.low)

    def contains(self, p: np.ndarray) -> bool:
        """Whether point ``p`` lies in the (closed) box."""
        return bool(np.all(p >= self.low) and np.all(p <= self.high))


def _box(name: str, low, high) -> Box:
    low, high = np.asarray(low, dtype=float), np.asarray(high, dtype=float)
    if not np.all(high > low):
        raise ValueError(f"box {name}: every side must be positive, got {low} .. {high}")
    return Box(name, tuple(map(float, low)), tuple(map(float, high)))


@dataclass(frozen=True)
class SceneLayout:
    """A scene for an arm of one reach.

    Attributes
    ----------
    name : str
    obstacles : tuple of Box
    regions : tuple of Box
        Where the end effector of a query's start or goal lies.
    pairs : tuple of (int, int)
        The (start region, goal region) indices a query may go between.
    description : str
    """

    name: str
    obstacles: tuple[Box, ...]
    regions: tuple[Box, ...]
    pairs: tuple[tuple[int, int], ...]
    description: str


def _both_ways(pairs) -> tuple[tuple[int, int], ...]:
    return tuple(p for a, b in pairs for p in ((a, b), (b, a)))


def table(reach: float) -> SceneLayout:
    R, t = reach, BOARD
    obstacles = (
        _box("table_top", (0.25 * R, -0.7 * R, -0.05), (0.95 * R, 0.7 * R, 0.0)),
        _box("divider", (0.35 * R, -t, 0.0), (0.85 * R, t, 0.45 * R)),
        _box("crate", (0.75 * R, 0.25 * R, 0.0), (0.9 * R, 0.45 * R, 0.2 * R)),
    )
    regions = (_box("left", (0.4 * R, 0.15 * R, 0.05 * R), (0.7 * R, 0.5 * R, 0.3 * R)),
               _box("right", (0.4 * R, -0.5 * R, 0.05 * R), (0.7 * R, -0.15 * R, 0.3 * R)))
    return SceneLayout("table", obstacles, regions, _both_ways([(0, 1)]),
                       "table with a divider and a crate; over the divider")


def bookshelf(reach: float) -> SceneLayout:
    R, t = reach, BOARD
    x0, x1, w = 0.5 * R, 0.8 * R, 0.5 * R
    levels = (-0.1 * R, 0.25 * R, 0.6 * R)
    obstacles = [_box(f"board{k}", (x0, -w, z - t / 2), (x1, w, z + t / 2))
                 for k, z in enumerate(levels)]
    obstacles += [
        _box("back", (x1, -w, levels[0]), (x1 + t, w, levels[-1])),
        _box("side_left", (x0, w, levels[0]), (x1, w + t, levels[-1])),
        _box("side_right", (x0, -w - t, levels[0]), (x1, -w, levels[-1])),
        _box("middle", (x0, -t / 2, levels[0]), (x1, t / 2, levels[-1])),
    ]
    regions = []
    for row, (z_low, z_high) in enumerate(zip(levels[:-1], levels[1:], strict=True)):
        for side, (y_low, y_high) in (("left", (0.1 * R, 0.4 * R)),
                                      ("right", (-0.4 * R, -0.1 * R))):
            regions.append(_box(f"cubby_{row}_{side}", (0.55 * R, y_low, z_low + 0.06 * R),
                                (0.72 * R, y_high, z_high - 0.08 * R)))
    pairs = tuple((a, b) for a in range(4) for b in range(4) if a != b)
    return SceneLayout("bookshelf", tuple(obstacles), tuple(regions), pairs,
                       "two-by-two shelf; from one cubby into another")


def cage(reach: float) -> SceneLayout:
    R, t = reach, BAR
    c = np.array([0.55 * R, 0.0, 0.3 * R])
    h = 0.22 * R
    obstacles = []
    for axis in range(3):  # the twelve edges, four along each axis
        others = [k for k in range(3) if k != axis]
        for sa in (-1, 1):
            for sb in (-1, 1):
                low, high = c - h - t / 2, c + h + t / 2
                for k, s in zip(others, (sa, sb), strict=True):
                    low[k] = c[k] + s * h - t / 2
                    high[k] = c[k] + s * h + t / 2
                obstacles.append(_box(f"edge_{'xyz'[axis]}{2 * (sa > 0) + (sb > 0)}", low,
                                      high))

    def bar(name: str, at: dict[int, float]) -> Box:
        """A bar through the cage along the axis ``at`` does not fix."""
        low, high = c - h, c + h
        for k, v in at.items():
            low[k], high[k] = v - t / 2, v + t / 2
        return _box(name, low, high)

    obstacles += [
        bar("bar_back", {0: c[0] + h, 1: c[1]}),
        bar("bar_top", {0: c[0], 2: c[2] + h}),
        _box("floor", (c[0] - h, c[1] - h, c[2] - h - t / 2), (c[0] + h, c[1] + h, c[2] - h)),
    ]
    inner = 0.1 * R
    regions = (_box("inside", c - inner, c + inner),
               _box("beside_left", (0.35 * R, 0.35 * R, 0.1 * R), (0.75 * R, 0.6 * R, 0.5 * R)),
               _box("beside_right", (0.35 * R, -0.6 * R, 0.1 * R),
                    (0.75 * R, -0.35 * R, 0.5 * R)))
    return SceneLayout("cage", tuple(obstacles), regions, _both_ways([(0, 1), (0, 2)]),
                       "cube of bars; into the cage from beside it, or out")


#: The scenes by name, in the order their query generators are seeded.
SCENES = {"table": table, "bookshelf": bookshelf, "cage": cage}


def scene_layout(name: str, reach: float) -> SceneLayout:
    """Scene ``name`` for an arm of reach ``reach`` [m].

    Raises
    ------
    ValueError
        For an unknown scene (listing the known ones) or a reach that is not positive.
    """
    if name not in SCENES:
        raise ValueError(f"unknown scene {name!r}; known scenes: {', '.join(SCENES)}")
    if not reach > 0:
        raise ValueError(f"the reach must be positive, got {reach!r} m")
    return SCENES[name](float(reach))


__all__ = ["BAR", "BOARD", "SCENES", "Box", "SceneLayout", "bookshelf", "cage", "scene_layout",
           "table"]
