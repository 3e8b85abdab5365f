"""The search tree both of the suite's planners grow: numpy storage, brute-force nearest node.

A tree keeps its nodes' coordinates in one growing ``(capacity, dim)`` array: a vectorised
linear scan is the fastest nearest-neighbour search available from Python at the tree sizes
these planners reach (hundreds to a few thousand nodes), faster than rebuilding a KD-tree
after every insertion.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class TreeSnapshot:
    """One search tree after a solve: ``states[i]`` has parent ``parents[i]`` (-1 for roots)."""

    states: np.ndarray
    parents: np.ndarray

    def __len__(self) -> int:
        return len(self.parents)

    def edges(self) -> np.ndarray:
        """Array (E, 2, D) of parent→child segments, for drawing."""
        child = np.nonzero(self.parents >= 0)[0]
        return np.stack([self.states[self.parents[child]], self.states[child]], axis=1)


class Tree:
    """A growable tree: node coordinates, parents, the root of every node.

    Parameters
    ----------
    dim : int
        Dimension of the coordinates.
    capacity : int
        Initial number of rows (doubled when full).
    """

    def __init__(self, dim: int, capacity: int = 256):
        self._coords = np.empty((capacity, dim))
        self._sq = np.empty(capacity)  # squared norms of the coordinates (nearest())
        self._parents = np.empty(capacity, dtype=np.int64)
        self._root_of = np.empty(capacity, dtype=np.int64)
        self._alive = np.ones(capacity, dtype=bool)
        self._pruned = 0
        self.n = 0
        self.roots: list[int] = []

    def __len__(self) -> int:
        return self.n

    @property
    def states(self) -> np.ndarray:
        """Coordinates of the nodes, (n, dim) (a view: valid until the next :meth:`add`)."""
        return self._coords[: self.n]

    @property
    def parents(self) -> np.ndarray:
        """Parent index of every node (-1 for roots)."""
        return self._parents[: self.n]

    def root_of(self, i: int) -> int:
        """Index of the root of node ``i``'s branch."""
        return int(self._root_of[i])

    def _grow(self) -> None:
        """Double the capacity; subclasses with per-node arrays extend this."""
        self._coords = np.concatenate([self._coords, np.empty_like(self._coords)])
        self._sq = np.concatenate([self._sq, np.empty_like(self._sq)])
        self._parents = np.concatenate([self._parents, np.empty_like(self._parents)])
        self._root_of = np.concatenate([self._root_of, np.empty_like(self._root_of)])
        self._alive = np.concatenate([self._alive, np.ones_like(self._alive)])

    def add(self, x: np.ndarray, parent: int) -> int:
        """Add a node at ``x`` below ``parent`` (-1: a new root); return its index."""
        if self.n == len(self._parents):
            self._grow()
        i = self.n
        self._coords[i] = x
        row = self._coords[i]
        self._sq[i] = row @ row
        self._parents[i] = parent
        self._root_of[i] = i if parent < 0 else self._root_of[parent]
        if parent < 0:
            self.roots.append(i)
        self.n += 1
        return i

    def nearest(self, x: np.ndarray) -> int:
        """Index of the live node nearest ``x`` (Euclidean).

        Squared distances less ``|x|^2`` as ``|p|^2 - 2 p.x`` (the nodes' squared norms are
        kept): one matrix-vector product per query, however many nodes.
        """
        if self.n == 1:
            return 0
        d2 = self._sq[: self.n] - 2.0 * (self._coords[: self.n] @ x)
        if self._pruned:
            d2[~self._alive[: self.n]] = np.inf
        return int(np.argmin(d2))

    @property
    def pruned(self) -> int:
        """Number of nodes removed by :meth:`prune`."""
        return self._pruned

    def prune(self, i: int) -> int:
        """Remove node ``i`` and every node below it (they are never nearest again).

        For a lazy planner whose tree edge into ``i`` failed the full motion check.
        Returns the number of nodes removed.
        """
        parents = self._parents[: self.n]
        alive = self._alive[: self.n]
        dead = np.zeros(self.n, dtype=bool)
        dead[i] = True
        frontier = dead.copy()
        while frontier.any():
            frontier = np.isin(parents, np.flatnonzero(frontier)) & ~dead
            dead |= frontier
        removed = int(np.count_nonzero(dead & alive))
        alive[dead] = False
        self._pruned += removed
        return removed

    def nearest_root(self, x: np.ndarray) -> np.ndarray:
        """Coordinates of the root nearest ``x``."""
        if len(self.roots) == 1:
            return self._coords[self.roots[0]]
        roots = self._coords[self.roots]
        return roots[int(np.argmin(np.linalg.norm(roots - x, axis=1)))]

    def branch(self, i: int) -> list[int]:
        """Node indices from node ``i`` up to its root."""
        out = []
        parents = self._parents
        while i >= 0:
            out.append(i)
            i = int(parents[i])
        return out

    def snapshot(self) -> TreeSnapshot:
        """A frozen copy of the tree's live nodes, for pictures and tests."""
        if not self._pruned:
            return TreeSnapshot(self.states.copy(), self.parents.copy())
        keep = np.flatnonzero(self._alive[: self.n])
        index = np.full(self.n, -1, dtype=np.int64)
        index[keep] = np.arange(len(keep))
        parents = self.parents[keep]
        return TreeSnapshot(self.states[keep].copy(),
                            np.where(parents >= 0, index[np.maximum(parents, 0)], -1))
