"""The scene as the cheap lower bounds measure it, exactly enough to refine the grids' bounds.

When a distance grid's bound (:mod:`asdtrrt_ompl.collision.grids`) is not enough, the
tighter level measures the cover spheres (:mod:`asdtrrt_ompl.collision.sphere_covers`)
against the scene itself: the primitives in closed form (:class:`ObstacleTable`, exact
sphere-obstacle distances) and the point cloud as its OcTree leaf centres in a KD-tree
(:class:`LeafCloud`).  Every value is a sound lower bound on a body's distance; the exact
(coal) distances that complete them are the checker's.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import coal
import numpy as np
from scipy.spatial import cKDTree

from asdtrrt_ompl.collision.shapes import local_aabb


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
        voxels.setflags(write=False)              # shared by every checker of the scene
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


#: The leaf clouds of the last few OcTrees (each entry holds its OcTree, so an id is never
#: reused while its entry exists): the five checkers of a world share one.
_LEAF_CLOUDS: dict[int, tuple[coal.OcTree, LeafCloud]] = {}
_LEAF_CLOUDS_HELD = 4


def leaf_cloud_of(octree: coal.OcTree | None) -> LeafCloud:
    """:meth:`LeafCloud.from_octree`, built once per OcTree object and then shared (the
    leaves and their KD-tree are read-only; an OcTree is never changed after the scene
    builds it)."""
    if octree is None:
        return LeafCloud.from_octree(None)
    held = _LEAF_CLOUDS.get(id(octree))
    if held is not None and held[0] is octree:
        return held[1]
    cloud = LeafCloud.from_octree(octree)
    _LEAF_CLOUDS[id(octree)] = (octree, cloud)
    while len(_LEAF_CLOUDS) > _LEAF_CLOUDS_HELD:
        _LEAF_CLOUDS.pop(next(iter(_LEAF_CLOUDS)))
    return cloud


__all__ = ["LeafCloud", "ObstacleTable", "leaf_cloud_of"]
