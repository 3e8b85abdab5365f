"""Cheap lower bounds on the distances from the robot's bodies to the scene.

Every body is covered by a chain of spheres whose centres are fixed in its joint frame
(:class:`SphereCover`), so one matrix product with the stacked joint placements places all of
them.  Two distance grids over the scene (:class:`~asdtrrt_ompl.collision.grids.DistanceGrids`:
to the primitives, to the OcTree leaf centres; distance is 1-Lipschitz) bound every sphere by
one lookup.  The tighter level used when a grid bound is not enough: exact sphere-obstacle
distances in closed form (:class:`ObstacleTable`) and the KD-tree over the leaf centres
(:class:`LeafCloud`).  :class:`LowerBounds` holds them for one checker, with the index of
its env pairs.  Every value here is a sound lower bound; the exact (coal) distances that
complete them are the checker's.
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
from scipy.spatial import cKDTree

from asdtrrt_ompl.collision.grids import DEFAULT_GRID_CELL, GRID_CACHE, DistanceGrids, GridCache
from asdtrrt_ompl.collision.shapes import (
    SPHERE_COVER_SLACK,
    cover_slack,
    local_aabb,
    sphere_cover,
)


@dataclass(frozen=True, eq=False)
class SphereCover:
    """The sphere chains of the active bodies (those with env or cloud pairs), stacked.

    Attributes
    ----------
    active : numpy.ndarray
        Body index (in the checker's ``body_names``) of each active row.
    joints : tuple of int
        Parent joints of the active bodies (``(0,)`` if none), in the column order of ``A``.
    A : numpy.ndarray
        ``(n_spheres, 4 len(joints))``: sphere centres in their joint frame, homogeneous,
        so ``A @ [oMi[j][:3].T for j in joints]`` is the world centres.
    rho : numpy.ndarray
        Sphere radii.
    starts, ends : numpy.ndarray
        Per active row, its spheres' slice.
    row : numpy.ndarray
        Active row of each sphere.
    slack : numpy.ndarray
        Per body (every body, 0 if inactive): the cover's reach beyond the body
        (:func:`cover_slack`, a tuning figure).
    """

    active: np.ndarray
    joints: tuple[int, ...]
    A: np.ndarray
    rho: np.ndarray
    starts: np.ndarray
    ends: np.ndarray
    row: np.ndarray
    slack: np.ndarray

    @classmethod
    def build(cls, robot_objs: Sequence[pin.GeometryObject], active: list[int]) -> SphereCover:
        """Covers (:func:`sphere_cover`) of the bodies ``active`` (indices in ``robot_objs``)."""
        joints = sorted({int(robot_objs[b].parentJoint) for b in active}) or [0]
        jpos = {j: i for i, j in enumerate(joints)}
        rows, radii, starts, slack = [], [], [], np.zeros(len(robot_objs))
        n_sph = 0
        for b in active:
            c, r = sphere_cover(robot_objs[b].geometry, SPHERE_COVER_SLACK)
            P = robot_objs[b].placement
            starts.append(n_sph)
            n_sph += len(r)
            blk = np.zeros((len(r), 4 * len(joints)))
            j = jpos[int(robot_objs[b].parentJoint)]
            blk[:, 4 * j:4 * j + 3] = c @ np.array(P.rotation).T + np.array(P.translation)
            blk[:, 4 * j + 3] = 1.0
            rows.append(blk)
            radii.append(r)
            slack[b] = cover_slack(robot_objs[b].geometry, r)
        starts = np.array(starts, dtype=int)
        ends = np.append(starts[1:], n_sph).astype(int)
        return cls(active=np.array(active, dtype=int), joints=tuple(joints),
                   A=np.concatenate(rows) if rows else np.zeros((0, 4 * len(joints))),
                   rho=np.concatenate(radii) if radii else np.zeros(0),
                   starts=starts, ends=ends,
                   row=np.repeat(np.arange(len(active)), ends - starts), slack=slack)

    def centres(self, oMi) -> np.ndarray:
        """World centres of every sphere, given the joint placements ``data.oMi``."""
        return self.A @ np.concatenate([oMi[j].homogeneous[:3].T for j in self.joints])


@dataclass(frozen=True, eq=False)
class ObstacleTable:
    """The scene's primitives for exact sphere-obstacle distances, in column order.

    Rounded boxes first (box: half sides, sphere: radius, capsule: half length on z +
    radius, other shapes: their local AABB, which contains them), then cylinders, each with
    its world -> local transform stacked in ``Rcat`` / ``offs``; ``column`` gives the
    column of each scene object (by its index in the objects given to :meth:`build`).
    """

    n_round: int
    n_obj: int
    Rcat: np.ndarray
    offs: np.ndarray
    h_round: np.ndarray
    r_round: np.ndarray
    h_cyl: np.ndarray
    r_cyl: np.ndarray
    column: tuple[int, ...]

    @classmethod
    def build(cls, objects: Sequence) -> ObstacleTable:
        """Table of ``objects`` (scene objects: ``geometry`` and ``placement``)."""
        rounded = [i for i, o in enumerate(objects) if not isinstance(o.geometry, coal.Cylinder)]
        cyl = [i for i, o in enumerate(objects) if isinstance(o.geometry, coal.Cylinder)]
        perm = rounded + cyl
        ocol = {i: k for k, i in enumerate(perm)}
        Rs, offs, hr, rr = [], [], [], []
        for i in perm:
            g, M = objects[i].geometry, objects[i].placement
            R, t = np.array(M.rotation), np.array(M.translation)
            h, r = np.zeros(3), 0.0
            if isinstance(g, coal.Box):
                h = np.array(g.halfSide)
            elif isinstance(g, coal.Sphere):
                r = g.radius
            elif isinstance(g, coal.Capsule | coal.Cylinder):
                h, r = np.array([0.0, 0.0, g.halfLength]), g.radius
            else:
                lo, hi = local_aabb(g)
                t = t + R @ (0.5 * (lo + hi))
                h = 0.5 * (hi - lo)
            Rs.append(R)
            offs.append(t @ R)
            hr.append(h)
            rr.append(r)
        hr, rr = np.array(hr).reshape(-1, 3), np.array(rr)
        nr = len(rounded)
        return cls(n_round=nr, n_obj=len(perm),
                   Rcat=np.hstack(Rs) if Rs else np.zeros((3, 0)),
                   offs=np.concatenate(offs) if offs else np.zeros(0),
                   h_round=hr[:nr], r_round=rr[:nr], h_cyl=hr[nr:, 2].copy(), r_cyl=rr[nr:],
                   column=tuple(ocol[i] for i in range(len(objects))))

    def sphere_lower_bounds(self, P: np.ndarray, rho: np.ndarray) -> np.ndarray:
        """Lower bounds |c - obstacle| - rho (m spheres × objects, in column order).

        Exact point-to-shape distances (box, sphere, capsule, cylinder; other shapes: to
        their local AABB), so a sphere's value is exact for the ball and at most the
        cover's slack below the body's distance.
        """
        m = len(P)
        X = (P @ self.Rcat - self.offs).reshape(m, self.n_obj, 3)
        D = np.empty((m, self.n_obj))
        nr = self.n_round
        if nr:
            E = np.abs(X[:, :nr]) - self.h_round
            np.maximum(E, 0.0, out=E)
            D[:, :nr] = np.sqrt(np.einsum("sok,sok->so", E, E)) - self.r_round
        if nr < self.n_obj:
            Xc = X[:, nr:]
            rad = np.hypot(Xc[..., 0], Xc[..., 1]) - self.r_cyl
            np.maximum(rad, 0.0, out=rad)
            ax = np.abs(Xc[..., 2]) - self.h_cyl
            np.maximum(ax, 0.0, out=ax)
            D[:, nr:] = np.hypot(rad, ax)
        D -= rho[:, None]
        return D


@dataclass(frozen=True, eq=False)
class LeafCloud:
    """The point cloud as its OcTree leaf centres, for KD-tree lower bounds.

    Attributes
    ----------
    voxels : numpy.ndarray
        Leaf centres (N×3; empty without a cloud).
    half_diag : float
        Half the diagonal of the largest leaf: any point of a leaf is within it of the
        leaf's centre.
    kdtree : scipy.spatial.cKDTree or None
        Over ``voxels``; ``None`` without a cloud.
    leaf_size : float
        Smallest leaf edge [m] (0 without a cloud).
    """

    voxels: np.ndarray
    half_diag: float
    kdtree: cKDTree | None
    leaf_size: float

    @classmethod
    def from_octree(cls, octree: coal.OcTree | None) -> LeafCloud:
        if octree is None:
            return cls(np.zeros((0, 3)), 0.0, None, 0.0)
        leaves = np.array(octree.toBoxes())
        voxels = leaves[:, :3].copy()
        return cls(voxels, 0.5 * math.sqrt(3.0) * float(leaves[:, 3].max()), cKDTree(voxels),
                   float(leaves[:, 3].min()))

    def query(self, world: np.ndarray, radius: np.ndarray, limit: float,
              want_witness: bool = False):
        """Lower bound on the distance from the balls (``world``, ``radius``) to the cloud.

        The body lies inside its sphere cover; a leaf lies within half its diagonal of its
        centre, so |c_k - v| - rho_k - half_diag <= distance(body, leaf) for every sphere k
        and leaf centre v.  In effect the point cloud is measured as balls of radius
        half_diag around the occupied leaves' centres (which contain the leaves), and the
        body as its sphere cover: conservative by at most the cover slack plus the half
        diagonal (~48 mm at 50 mm leaves).  Leaf centres farther than needed to go below
        ``limit`` are not looked for: then ``(limit, None)`` is returned (a lower bound).
        Otherwise ``(value, witness)``, the witness (if wanted) the points on the nearest
        sphere and towards its leaf, else ``None``.
        """
        half_diag = self.half_diag
        reach = limit + float(radius.max()) + half_diag if math.isfinite(limit) else np.inf
        centre_distance, leaf = self.kdtree.query(world, distance_upper_bound=reach)
        bounds = centre_distance - radius - half_diag
        k = int(np.argmin(bounds))
        value = float(bounds[k])
        if not value < limit:
            return limit, None
        witness = None
        if want_witness:
            centre = self.voxels[leaf[k]]
            towards = (centre - world[k]) / max(float(centre_distance[k]), 1e-12)
            witness = (world[k] + towards * radius[k], centre - towards * half_diag)
        return value, witness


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

        cloud = LeafCloud.from_octree(octree)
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
        ``oMi[j].homogeneous[:3].T`` of the cover's joints (what
        :meth:`SphereCover.centres` concatenates).  The same operations on more rows
        (the centres by stacked products of the same shapes, the grid lookups element by
        element), so each state equals :meth:`evaluate`'s.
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
        """:meth:`ObstacleTable.sphere_lower_bounds` (columns: ``pair_col`` maps pairs)."""
        return self.obstacles.sphere_lower_bounds(P, rho)

    def cloud_query(self, W: np.ndarray, sel: np.ndarray, limit: float,
                    want_witness: bool = False):
        """Point-cloud lower bound over the spheres ``sel`` of centres ``W``, or ``limit``
        (:meth:`LeafCloud.query`; no spheres: ``(limit, None)``)."""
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


__all__ = ["BoundState", "LeafCloud", "LowerBounds", "ObstacleTable", "SphereCover"]
