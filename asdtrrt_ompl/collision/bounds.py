"""Cheap lower bounds on the distances from the robot's bodies to the scene, per state.

The bodies' sphere covers (:class:`~asdtrrt_ompl.collision.sphere_covers.SphereCover`) are
placed by one matrix product with the stacked joint placements; two distance grids over the
scene (:class:`~asdtrrt_ompl.collision.grids.DistanceGrids`: to the primitives, to the
OcTree leaf centres; distance is 1-Lipschitz) bound every sphere by one lookup.  The tighter
level used when a grid bound is not enough is the scene's closed forms and KD-tree
(:mod:`asdtrrt_ompl.collision.obstacles`).  :class:`LowerBounds` holds them for one checker,
with the index of its env pairs, and evaluates them at a configuration
(:class:`BoundState`).  Every value here is a sound lower bound; the exact (coal) distances
that complete them are the checker's.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import NamedTuple

import coal
import numpy as np
import pinocchio as pin

from asdtrrt_ompl.collision.grids import DEFAULT_GRID_CELL, GRID_CACHE, DistanceGrids, GridCache
from asdtrrt_ompl.collision.obstacles import LeafCloud, ObstacleTable, leaf_cloud_of
from asdtrrt_ompl.collision.sphere_covers import SphereCover


@dataclass(frozen=True, slots=True)
class BoundState:
    """Cheap lower bounds of one configuration (:meth:`LowerBounds.evaluate`).

    Attributes
    ----------
    centres : numpy.ndarray
        World centres of the cover spheres.
    sphere : numpy.ndarray
        Per sphere, lower bounds on its body's distance to the primitives (column 0) and to
        the point cloud (column 1, already less the leaf half diagonal).
    body : numpy.ndarray
        Their minima per active row (``inf`` where a body has no such pairs).
    offset : numpy.ndarray
        Distance of each centre from the grid point whose value it used.
    """

    centres: np.ndarray
    sphere: np.ndarray
    body: np.ndarray
    offset: np.ndarray


@dataclass(frozen=True, eq=False)
class LowerBounds:
    """The cheap lower bounds of one checker's bodies and pairs.

    Attributes
    ----------
    cover, obstacles, cloud, grids
        The sphere covers, the obstacle table, the leaf centres and the distance grids.
    pair_col : numpy.ndarray
        Env pair k -> its obstacle's column in ``obstacles``.
    act_env : tuple of numpy.ndarray
        Per active row, the indices k of its env pairs.
    act_pos : dict
        Body index -> active row.
    act_cloud : tuple of bool
        Per active row, whether it has a point-cloud pair.
    grid_bounds_prims : bool
        The grid's upper bound on a body's distance to the primitives is one on its env
        pairs only if they are all the scene's objects (true for every active body).
    sphere_sub : numpy.ndarray
        Per sphere: what to subtract from the two grid values (its radius; plus the leaf
        half diagonal for the cloud).
    body_mask, sphere_mask : numpy.ndarray
        Per active row / per sphere: ``inf`` where the body has no such pairs, else 0.
    """

    cover: SphereCover
    obstacles: ObstacleTable
    cloud: LeafCloud
    grids: DistanceGrids
    pair_col: np.ndarray
    act_env: tuple[np.ndarray, ...]
    act_pos: dict[int, int]
    act_cloud: tuple[bool, ...]
    grid_bounds_prims: bool
    sphere_sub: np.ndarray
    body_mask: np.ndarray
    sphere_mask: np.ndarray

    @classmethod
    def build(cls, robot_objs: Sequence[pin.GeometryObject], env_pairs, cloud_bodies,
              scene_objects: Sequence, octree: coal.OcTree | None,
              cache: GridCache = GRID_CACHE) -> LowerBounds:
        """Bounds of the bodies ``robot_objs`` for the pairs ``env_pairs`` ((body, object)
        names) and ``cloud_bodies`` against ``scene_objects`` and the cloud ``octree``; the
        distance grids come from ``cache`` (built on a miss)."""
        names = [o.name for o in robot_objs]
        bidx = {n: i for i, n in enumerate(names)}
        env_bodies = {b for b, _ in env_pairs}
        active = [i for i, n in enumerate(names) if n in env_bodies or n in cloud_bodies]
        apos = {b: a for a, b in enumerate(active)}
        na = len(active)
        cover = SphereCover.build(robot_objs, active)
        obstacles = ObstacleTable.build(scene_objects)
        oidx = {o.name: i for i, o in enumerate(scene_objects)}
        pair_row = np.array([apos[bidx[b]] for b, _ in env_pairs], dtype=int)
        pair_col = np.array([obstacles.column[oidx[s]] for _, s in env_pairs], dtype=int)
        act_env = tuple(np.flatnonzero(pair_row == a) for a in range(na))
        grid_ub_prims = all(len(act_env[a]) in (0, len(scene_objects)) for a in range(na))
        cloud_rows = np.array([names[b] in cloud_bodies for b in active], dtype=bool)
        has_env = np.array([names[b] in env_bodies for b in active], dtype=bool)

        cloud = leaf_cloud_of(octree)   # shared by the checkers of one scene
        cell = cloud.leaf_size if cloud.kdtree is not None else DEFAULT_GRID_CELL
        boxes = [o.aabb() for o in scene_objects]
        obj_lo = np.array([b[0] for b in boxes]).reshape(-1, 3)
        obj_hi = np.array([b[1] for b in boxes]).reshape(-1, 3)
        grids = cache.get(scene_objects, cloud.voxels, cell,
                          lambda: DistanceGrids.build(cell, scene_objects, obj_lo, obj_hi,
                                                      cloud.voxels))
        body_mask = np.c_[np.where(has_env, 0.0, np.inf), np.where(cloud_rows, 0.0, np.inf)]
        return cls(cover=cover, obstacles=obstacles, cloud=cloud, grids=grids,
                   pair_col=pair_col, act_env=act_env, act_pos=apos,
                   act_cloud=tuple(cloud_rows.tolist()), grid_bounds_prims=grid_ub_prims,
                   sphere_sub=np.c_[cover.rho, cover.rho + cloud.half_diag],
                   body_mask=body_mask,
                   sphere_mask=body_mask[cover.row] if na else np.zeros((0, 2)))

    def evaluate(self, oMi) -> BoundState:
        """The cheap bounds at the joint placements ``oMi`` (``pin.Data.oMi``)."""
        centres = self.cover.centres(oMi)
        if not len(centres):
            return BoundState(centres, np.zeros((0, 2)), np.zeros((0, 2)), np.zeros(0))
        sphere_bounds, offsets = self.grids.lookup(centres)
        sphere_bounds -= self.sphere_sub
        body_bounds = np.minimum.reduceat(sphere_bounds, self.cover.starts, axis=0)
        body_bounds += self.body_mask
        return BoundState(centres, sphere_bounds, body_bounds, offsets)

    def evaluate_many(self, J: np.ndarray) -> list[BoundState]:
        """:meth:`evaluate` of many configurations at once, one :class:`BoundState` each.

        ``J`` (K, 4 len(joints), 3) stacks, per configuration, the rows
        ``oMi[j].homogeneous[:3].T`` of the cover's joints (what :meth:`SphereCover.centres
        <asdtrrt_ompl.collision.sphere_covers.SphereCover.centres>` concatenates).  The same
        operations on more rows (the centres by stacked products of the same shapes, the grid
        lookups element by element), so each state equals :meth:`evaluate`'s.
        """
        n_states = len(J)
        n_spheres = len(self.cover.rho)
        if not n_spheres:
            return [BoundState(np.zeros((0, 3)), np.zeros((0, 2)), np.zeros((0, 2)),
                               np.zeros(0)) for _ in range(n_states)]
        centres = np.matmul(self.cover.A, J)
        sphere_bounds, offsets = self.grids.lookup(centres.reshape(n_states * n_spheres, 3))
        sphere_bounds = sphere_bounds.reshape(n_states, n_spheres, 2)
        sphere_bounds -= self.sphere_sub
        body_bounds = np.minimum.reduceat(sphere_bounds, self.cover.starts, axis=1)
        body_bounds += self.body_mask
        offsets = offsets.reshape(n_states, n_spheres)
        # Each state owns its arrays (a remembered state must not hold the whole batch).
        return [BoundState(centres[k].copy(), sphere_bounds[k].copy(), body_bounds[k].copy(),
                           offsets[k].copy()) for k in range(n_states)]

    def sphere_obstacle_lb(self, P: np.ndarray, rho: np.ndarray) -> np.ndarray:
        """:meth:`ObstacleTable.sphere_lower_bounds
        <asdtrrt_ompl.collision.obstacles.ObstacleTable.sphere_lower_bounds>` (columns:
        ``pair_col`` maps pairs)."""
        return self.obstacles.sphere_lower_bounds(P, rho)

    def cloud_query(self, W: np.ndarray, sel: np.ndarray, limit: float,
                    want_witness: bool = False):
        """Point-cloud lower bound over the spheres ``sel`` of centres ``W``, or ``limit``
        (:meth:`LeafCloud.query <asdtrrt_ompl.collision.obstacles.LeafCloud.query>`; no
        spheres: ``(limit, None)``)."""
        if not len(sel):
            return limit, None
        return self.cloud.query(W[sel], self.cover.rho[sel], limit, want_witness)

    def cloud_bound(self, state: BoundState, limit: float):
        """Point-cloud lower bound of the whole robot at ``state``, or ``limit``: over the
        spheres whose grid bound to the cloud is below ``limit`` (:meth:`cloud_query`)."""
        near = np.flatnonzero((state.sphere[:, 1] + self.sphere_mask[:, 1]) < limit)
        return self.cloud_query(state.centres, near, limit)

    def env_pair_bounds(self, state: BoundState, limit: float) -> np.ndarray:
        """Lower bounds on every env pair's distance at ``state``, capped at ``limit``.

        Only the spheres whose grid bound to the primitives is below ``limit`` can bring a
        pair below it: they get exact sphere-obstacle distances, and a pair's bound is the
        smallest over its body's spheres; a pair none of whose spheres is below ``limit``
        keeps ``limit`` (its distance is at least that).
        """
        near = np.flatnonzero((state.sphere[:, 0] + self.sphere_mask[:, 0]) < limit)
        pair_bounds = np.full(len(self.pair_col), limit)
        if len(near):
            exact = self.obstacles.sphere_lower_bounds(state.centres[near], self.cover.rho[near])
            rows = self.cover.row[near]
            row_starts = np.flatnonzero(np.r_[True, rows[1:] != rows[:-1]])
            per_row = np.minimum.reduceat(exact, row_starts, axis=0)
            for row, row_bounds in zip(rows[row_starts].tolist(), per_row, strict=True):
                pairs = self.act_env[row]
                pair_bounds[pairs] = np.minimum(pair_bounds[pairs],
                                                row_bounds[self.pair_col[pairs]])
        return pair_bounds

    def upper_bound(self, state: BoundState) -> float:
        """An upper bound on the smallest body-obstacle value (primitives or cloud bound).

        A cover sphere's centre lies inside its body, and a grid value is within twice its
        rasterisation slack (``hd`` for the primitives, ``off`` for the leaf centres) of the
        true distance at the grid point, which is within ``offset`` of the centre.
        """
        sphere_bounds = state.sphere
        if not len(sphere_bounds):
            return math.inf
        slack = 2.0 * state.offset + 1e-4
        upper = math.inf
        if self.grid_bounds_prims:
            upper = float(np.min(sphere_bounds[:, 0] + self.cover.rho + slack
                                 + 2.0 * self.grids.hd + self.sphere_mask[:, 0]))
        if self.cloud.kdtree is not None:
            upper = min(upper, float(np.min(sphere_bounds[:, 1] + slack + 2.0 * self.grids.off
                                            + self.sphere_mask[:, 1])))
        return upper

    def refine(self, state: BoundState, a: int, limit: float):
        """Tight bounds of active row ``a``: (value, env pair bounds, cloud value).

        Only the body's spheres whose grid bound is below ``limit`` can bring it below
        ``limit``; those get exact sphere-obstacle distances and the KD-tree.  Values at or
        above ``limit`` are only known to be there.
        """
        centres, sphere_bounds = state.centres, state.sphere
        first, end, columns = self._rows[a]
        pair_bounds = np.full(len(columns), limit)
        if len(columns):
            near = (sphere_bounds[first:end, 0] < limit).nonzero()[0]
            if len(near):
                near += first
                exact = self.obstacles.sphere_lower_bounds(centres[near], self.cover.rho[near])
                np.minimum(pair_bounds, exact.min(axis=0)[columns], out=pair_bounds)
        cloud = math.inf
        if self.act_cloud[a]:
            near = (sphere_bounds[first:end, 1] < limit).nonzero()[0]
            near += first
            cloud, _ = self.cloud_query(centres, near, limit)
        value = min(float(pair_bounds.min()) if len(pair_bounds) else math.inf, cloud)
        return max(value, float(state.body[a].min())), pair_bounds, cloud

    @functools.cached_property
    def _rows(self) -> tuple[CoverRow, ...]:
        """Per active row: its spheres' slice and its env pairs' obstacle columns."""
        return tuple(CoverRow(int(first), int(end), self.pair_col[pairs])
                     for first, end, pairs in zip(self.cover.starts, self.cover.ends,
                                                  self.act_env, strict=True))


class CoverRow(NamedTuple):
    """One active row of a :class:`LowerBounds`, as :meth:`LowerBounds.refine` reads it.

    Attributes
    ----------
    first, end : int
        The row's spheres are ``first`` to ``end - 1``.
    pair_columns : numpy.ndarray
        The obstacle column (in ``obstacles``) of each of the row's env pairs.
    """

    first: int
    end: int
    pair_columns: np.ndarray


__all__ = ["BoundState", "LowerBounds"]
