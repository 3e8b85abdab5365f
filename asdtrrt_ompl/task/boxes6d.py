"""A 6-D box problem for comparing planners away from the arm (BiTRRT vs RRTConnect).

The unit 6-cube with a wall across x0 = 0.5 that leaves one window (x1 > 0.7 and x2 > 0.6),
and random axis-aligned boxes of side 0.25 from a fixed scene seed that keep clear of the
start [0.1, 0.2, 0.5, 0.5, 0.5, 0.5] and the goal [0.9, 0.2, 0.5, 0.5, 0.5, 0.5].  Motions
are checked by OMPL's discrete validator at its default resolution; every planner keeps
OMPL's default parameters (no problem-implied step).

:func:`load_boxes6d` is an experiment loader for the benchmark
(:class:`~asdtrrt_ompl.bench.ExperimentSource`): ``load_boxes6d("1")`` builds the
scene of seed 1.
"""

from __future__ import annotations

import numpy as np
import ompl.base as ob
import ompl.geometric as og

from asdtrrt_ompl.task.experiment import Experiment, checked_setup

DIM = 6
START = np.array([0.1, 0.2, 0.5, 0.5, 0.5, 0.5])
GOAL = np.array([0.9, 0.2, 0.5, 0.5, 0.5, 0.5])
#: Name of the experiment in the benchmark database.
NAME = "boxes6d"


def make_scene(seed: int, n_boxes: int = 40, side: float = 0.25
               ) -> list[tuple[np.ndarray, np.ndarray]]:
    """Axis-aligned boxes (low, high): the wall (two boxes) and ``n_boxes`` random ones."""
    wall_low = np.array([0.45, 0.0, 0.0, 0.0, 0.0, 0.0])
    boxes = [(wall_low, np.array([0.55, 0.7, 1.0, 1.0, 1.0, 1.0])),
             (wall_low, np.array([0.55, 1.0, 0.6, 1.0, 1.0, 1.0]))]
    rng = np.random.default_rng(seed)  # the scene only; planners use their own RNGs
    while len(boxes) < n_boxes + 2:
        low = rng.uniform(0.0, 1.0 - side, DIM)
        high = low + side
        if all(np.any((p < low - 0.05) | (p > high + 0.05)) for p in (START, GOAL)):
            boxes.append((low, high))
    return boxes


class BoxesValidityChecker(ob.StateValidityChecker):
    """Valid = inside no box (open boxes: a state on a face is valid)."""

    def __init__(self, si: ob.SpaceInformation, boxes):
        super().__init__(si)
        self._lows = np.array([b[0] for b in boxes])
        self._highs = np.array([b[1] for b in boxes])

    def isValid(self, state) -> bool:  # noqa: N802 - OMPL's name
        q = np.fromiter((state[i] for i in range(DIM)), dtype=float, count=DIM)
        return not np.any(np.all((q > self._lows) & (q < self._highs), axis=1))


def make_setup(boxes) -> og.SimpleSetup:
    """The SimpleSetup of the query over ``boxes``."""
    space = ob.RealVectorStateSpace(DIM)
    bounds = ob.RealVectorBounds(DIM)
    bounds.setLow(0.0)
    bounds.setHigh(1.0)
    space.setBounds(bounds)
    return checked_setup(space, lambda si: BoxesValidityChecker(si, boxes), START, GOAL)[0]


def load_boxes6d(argument: str = "1"):
    """``(None, [Experiment])`` for the scene of seed ``int(argument)`` (an experiment
    loader: the benchmark uses only the experiments)."""
    boxes = make_scene(int(argument or 1))
    return None, [Experiment(name=NAME, make_setup=lambda: make_setup(boxes),
                             description=f"unit 6-cube, wall with a window, "
                                         f"{len(boxes) - 2} random boxes")]
