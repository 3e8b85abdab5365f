"""The one conversion between OMPL real-vector states / paths and numpy arrays.

OMPL's Python states index like sequences (``state[i]``) but are not numpy arrays; every
module that hands states to numpy (planners, the carry map, the task, the benchmark) goes
through these functions.  States are never taken over from OMPL: values are copied out,
and paths are built with ``PathGeometric.append``, which copies (never keep a state that
OMPL owns, see ``docs/ompl-2.0.1-notes.md``).
"""

from __future__ import annotations

import numpy as np
import ompl.base as ob
import ompl.geometric as og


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


def motions_valid(si: ob.SpaceInformation, rows) -> bool:
    """Whether ``si.checkMotion`` accepts every segment of the polyline ``rows``."""
    rows = np.atleast_2d(np.asarray(rows, dtype=float))
    a, b = si.allocState(), si.allocState()
    for k in range(len(rows) - 1):
        set_state(a, rows[k])
        set_state(b, rows[k + 1])
        if not si.checkMotion(a, b):
            return False
    return True
