"""The one conversion between OMPL real-vector states / paths and numpy arrays.

OMPL's Python states index like sequences (``state[i]``) but are not numpy arrays; every
module that hands states to numpy (planners, the carry map, the task, the benchmark) goes
through these functions.  States are never taken over from OMPL: values are copied out,
and paths are built with ``PathGeometric.append``, which copies (never keep a state that
OMPL owns, see ``docs/ompl-2.0.1-notes.md``).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import ompl.base as ob
import ompl.geometric as og


def bounded_space(low, high) -> ob.RealVectorStateSpace:
    """A ``RealVectorStateSpace`` of ``len(low)`` dimensions bounded by ``low`` .. ``high``."""
    dim = len(low)
    space = ob.RealVectorStateSpace(dim)
    bounds = ob.RealVectorBounds(dim)
    for i in range(dim):
        bounds.setLow(i, float(low[i]))
        bounds.setHigh(i, float(high[i]))
    space.setBounds(bounds)
    return space


def state_values(state, dim: int) -> np.ndarray:
    """The first ``dim`` values of a real-vector state as a new float array."""
    return np.fromiter((state[i] for i in range(dim)), dtype=float, count=dim)


def set_state(state, values) -> None:
    """Write ``values`` into a real-vector ``state`` (in place)."""
    for i, v in enumerate(values):
        state[i] = float(v)


def new_state(si: ob.SpaceInformation, values):
    """A state allocated by ``si`` holding ``values``."""
    state = si.allocState()
    set_state(state, values)
    return state


def path_values(path: og.PathGeometric, dim: int) -> np.ndarray:
    """The states of ``path`` as a (K, dim) array."""
    n = path.getStateCount()
    out = np.empty((n, dim))
    for k in range(n):
        state = path.getState(k)
        for i in range(dim):
            out[k, i] = state[i]
    return out


def make_path(si: ob.SpaceInformation, rows) -> og.PathGeometric:
    """A ``PathGeometric`` through the rows of ``rows`` (each appended as a copy)."""
    path = og.PathGeometric(si)
    state = si.allocState()
    for row in np.atleast_2d(np.asarray(rows, dtype=float)):
        set_state(state, row)
        path.append(state)
    return path


def motion_checker(si: ob.SpaceInformation) -> Callable[[np.ndarray, np.ndarray], bool]:
    """``check(a, b)``: ``si.checkMotion`` on two coordinate arrays.

    A motion validator of this package answers the same question on arrays
    (``check_values``), which saves the round trip through OMPL states; any other validator
    is asked through two scratch states.
    """
    direct = getattr(si.getMotionValidator(), "check_values", None)
    if direct is not None:
        return lambda a, b: bool(direct(a, b))
    sa, sb = si.allocState(), si.allocState()

    def check(a: np.ndarray, b: np.ndarray) -> bool:
        set_state(sa, a)
        set_state(sb, b)
        return bool(si.checkMotion(sa, sb))

    return check


class ArrayStateChecker(ob.StateValidityChecker):
    """A Python validity checker that reads each state into one reused array.

    Subclasses call :meth:`values` in ``isValid`` / ``clearance``: no array is allocated per
    call, which matters for a checker asked thousands of times per solve.
    """

    def __init__(self, si: ob.SpaceInformation, dimension: int):
        super().__init__(si)
        self._buffer = np.empty(dimension)

    def values(self, state) -> np.ndarray:
        """The state's first ``dimension`` values (the array is reused: copy to keep it)."""
        out = self._buffer
        for i in range(len(out)):
            out[i] = state[i]
        return out

