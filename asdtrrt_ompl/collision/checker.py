"""Collision checking of the arm (+ the carried pipe) in the roadway, and its OMPL adapters.

One Pinocchio ``GeometryModel`` holds the robot's bodies and the scene (primitives and the
point-cloud OcTree on the universe joint) with the pairs robot × scene and the robot's
self-collision pairs, so a state check is one C++ call (``pin.computeCollisions`` through a
naive broad-phase manager with ``stop_at_first``: world AABBs of every pair are compared in
C++ and coal's narrow phase runs only on registered pairs whose boxes overlap, which cannot
change the answer; its return value is the answer, stale results are never read).

Distances (``clearance``, ``distances``, the motion certificate) start from cheap lower
bounds: every body is covered by a chain of spheres whose centres are fixed in its joint
frame, and two distance grids over the scene (to the primitives, to the OcTree leaf
centres; distance is 1-Lipschitz) bound every sphere by one lookup.  Only the spheres and
pairs that could decide the answer are refined: exact sphere-obstacle distances (closed
forms), the KD-tree over the leaf centres, and coal's exact distance for the few pairs left
(branch and bound, so ``clearance`` is the same minimum as measuring every pair).

Before the grasp the pipe lying in the bin (``"grasp_pipe"``) is an obstacle and the robot's
``"pipe"`` body is inert; with ``pipe_attached=True`` the grasp pipe leaves the scene and the
robot's pipe is checked against the scene and against the column and booms (not against the
gripper, which holds it).

Swept motions (paper §3.2 checks only the pipe ends at path points; we certify the whole
arm and pipe over the whole motion) are certified by conservative advancement: along a
straight joint-space segment q(t) = q_a + t (q_b − q_a), t in [0, 1], no point of body b moves
more than ``B_b |t − t'|`` with ``B_b = R_b · |q_b − q_a|`` (``robot.reach_bounds(body=b)``,
the lever arm of the 4 m pipe included).  So if body b has clearance c_b at q(t), it is
collision-free for |t' − t| < c_b / B_b; a self-collision pair (A, B) moves apart or together
no faster than the joints between them move B, bounded by the larger of the two bodies' R.
The checked configurations' balls are grown until they cover [0, 1].  Any sound lower bound
on c_b certifies; each configuration uses the cheap bounds and refines only the groups that
bind the radius (or would fail it), so a failure is always confirmed with the exact value.
"""

from __future__ import annotations

import hashlib
import math
from collections import OrderedDict
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import coal
import numpy as np
import pinocchio as pin
from scipy.spatial import cKDTree

from asdtrrt_ompl.model.scene import GRASP_PIPE, Scene, SceneObject

POINT_CLOUD = "point_cloud"

#: Clearance [m] at or below which a configuration on a motion fails the certificate.  Every
#: checked configuration keeps more than this; between them the distance stays > 0.
DEFAULT_TOLERANCE = 1e-3

#: Slack [m] allowed between a body and the chain of spheres that bounds it for the
#: point-cloud distance (smaller = more spheres, tighter bound, slower).
SPHERE_COVER_SLACK = 0.005

#: Longest cell edge [m] of the sphere cover of a box body (the gripper).
BOX_CELL = 0.08

#: Distance grids by scene content (they take ~0.7 s to build), a few at most.
_GRID_CACHE: dict[tuple, tuple] = {}

#: Cell [m] of the distance grids when the scene has no point cloud (otherwise the leaf size).
DEFAULT_GRID_CELL = 0.05

#: Largest number of cells of a distance grid (the cell is doubled until it fits).
MAX_GRID_CELLS = 8_000_000

#: A motion check refines a body's cheap clearance bound (sphere chains vs exact obstacle
#: shapes, the distance grid for the point cloud) with coal / the KD-tree when the radius it
#: certifies is below this fraction of what refining every group could certify.
REFINE_RATIO = 0.7

#: clearance() confirms a positive result below this [m] with a collision check (GJK
#: distance and collision tests agree only to their tolerance).
PROBE_BELOW = 1e-3


@dataclass(frozen=True)
class BodyDistance:
    """Nearest obstacle of one robot body.

    Attributes
    ----------
    body : str
        Robot body name.
    distance : float
        Signed distance [m] (negative: penetration).  For the point cloud a lower bound
        (see :meth:`CollisionChecker.distances`).
    obstacle : str
        Name of the nearest scene object, robot body (self-collision) or ``"point_cloud"``.
    point_body, point_obstacle : numpy.ndarray
        Witness points in the world [m]: on the body and on the obstacle.
    """

    body: str
    distance: float
    obstacle: str
    point_body: np.ndarray
    point_obstacle: np.ndarray


def _local_aabb(shape: coal.CollisionGeometry) -> tuple[np.ndarray, np.ndarray]:
    if isinstance(shape, coal.Box):
        h = np.array(shape.halfSide)
        return -h, h
    if isinstance(shape, coal.Sphere):
        r = shape.radius
        return -np.full(3, r), np.full(3, r)
    if isinstance(shape, coal.Cylinder | coal.Capsule):
        r, hl = shape.radius, shape.halfLength
        h = np.array([r, r, hl + (r if isinstance(shape, coal.Capsule) else 0.0)])
        return -h, h
    shape.computeLocalAABB()
    return np.array(shape.aabb_local.min_), np.array(shape.aabb_local.max_)


def _sphere_cover(shape: coal.CollisionGeometry, slack: float):
    """Spheres (local centres N×3, radii N) whose union contains ``shape``."""
    if isinstance(shape, coal.Sphere):
        return np.zeros((1, 3)), np.array([shape.radius])
    if isinstance(shape, coal.Cylinder | coal.Capsule):
        r, hl = shape.radius, shape.halfLength
        # Balls of radius rho = r + slack centred every s on the axis cover the capsule
        # around the axis when (s/2)^2 <= rho^2 - r^2; the flat cylinder ends are inside too.
        half_step = math.sqrt((r + slack) ** 2 - r * r)
        n = max(1, math.ceil(hl / half_step))
        z = np.linspace(-hl + hl / n, hl - hl / n, n) if n > 1 else np.zeros(1)
        rho = math.sqrt(r * r + (hl / n) ** 2)
        if isinstance(shape, coal.Capsule):
            # The hemispherical caps are the balls of radius r about the segment's ends.
            z = np.r_[-hl, z, hl]
            return np.c_[np.zeros(n + 2), np.zeros(n + 2), z], np.r_[r, np.full(n, rho), r]
        return np.c_[np.zeros(n), np.zeros(n), z], np.full(n, rho)
    lo, hi = _local_aabb(shape)
    # A box: a grid of cells no longer than BOX_CELL, each in the ball through its corners
    # (slack below ~0.37 BOX_CELL beyond a face).
    ext = hi - lo
    counts = np.maximum(1, np.ceil(ext / BOX_CELL)).astype(int)
    cell = ext / counts
    axes = [lo[i] + cell[i] * (np.arange(counts[i]) + 0.5) for i in range(3)]
    grid = np.stack(np.meshgrid(*axes, indexing="ij"), -1).reshape(-1, 3)
    return grid, np.full(len(grid), 0.5 * float(np.linalg.norm(cell)))


def _point_distances(P: np.ndarray, shape: coal.CollisionGeometry, M: pin.SE3) -> np.ndarray:
    """Distance from each point (N×3, world) to a shape placed at M (0 inside).

    Exact for boxes, spheres, capsules and cylinders; other shapes: to their local AABB
    (which contains them, so the value is still a lower bound).
    """
    X = (P - np.asarray(M.translation)) @ np.asarray(M.rotation)
    if isinstance(shape, coal.Cylinder):
        rad = np.maximum(np.hypot(X[:, 0], X[:, 1]) - shape.radius, 0.0)
        ax = np.maximum(np.abs(X[:, 2]) - shape.halfLength, 0.0)
        return np.hypot(rad, ax)
    h, r = np.zeros(3), 0.0
    if isinstance(shape, coal.Box):
        h = np.array(shape.halfSide)
    elif isinstance(shape, coal.Sphere):
        r = shape.radius
    elif isinstance(shape, coal.Capsule):
        h, r = np.array([0.0, 0.0, shape.halfLength]), shape.radius
    else:
        lo, hi = _local_aabb(shape)
        X = X - 0.5 * (lo + hi)
        h = 0.5 * (hi - lo)
    E = np.maximum(np.abs(X) - h, 0.0)
    return np.maximum(np.sqrt(np.einsum("ij,ij->i", E, E)) - r, 0.0)


def _cover_slack(shape: coal.CollisionGeometry, radii: np.ndarray) -> float:
    """How far [m] (about) a sphere cover reaches beyond its shape (a tuning figure only)."""
    if isinstance(shape, coal.Sphere):
        return 0.0
    if isinstance(shape, coal.Cylinder | coal.Capsule):
        return float(radii.max()) - shape.radius
    lo, hi = _local_aabb(shape)
    cell = (hi - lo) / np.maximum(1, np.ceil((hi - lo) / BOX_CELL))
    return float(radii.max()) - 0.5 * float(cell.min())


class CollisionChecker:
    """Arm (+ attached pipe) against the scene and itself.

    Parameters
    ----------
    robot : asdtrrt_ompl.model.robot.Robot
        Needs ``model``, ``collision_model`` (bodies named ``column`` … ``gripper``,
        ``pipe``), ``self_collision_pairs(pipe_attached)``, ``reach_bounds(pipe_attached,
        body)``, ``lower`` and ``upper``.
    scene : Scene
        The collision world.
    pipe_attached : bool
        Whether the robot holds the pipe (see the module docstring).
    tolerance : float
        Clearance [m] a configuration on a certified motion must exceed.

    Attributes
    ----------
    n_state_checks, n_distance_calls, n_motion_checks : int
        Counters (see :meth:`reset_counters`).
    """

    def __init__(self, robot, scene: Scene, pipe_attached: bool, *,
                 tolerance: float = DEFAULT_TOLERANCE):
        if not tolerance >= 0:
            raise ValueError(f"tolerance must be >= 0, got {tolerance}")
        self.robot = robot
        self.scene = scene
        self.pipe_attached = bool(pipe_attached)
        self.tolerance = float(tolerance)
        self.model = robot.model
        self.data = robot.model.createData()
        self.lower = np.array(robot.lower, dtype=float)
        self.upper = np.array(robot.upper, dtype=float)
        self._lo = [float(v) for v in self.lower]
        self._hi = [float(v) for v in self.upper]

        robot_objs = [o for o in robot.collision_model.geometryObjects
                      if o.name != "pipe" or self.pipe_attached]
        if self.pipe_attached and not any(o.name == "pipe" for o in robot_objs):
            raise ValueError("pipe_attached=True but the robot has no 'pipe' body")
        self.body_names = tuple(o.name for o in robot_objs)
        self.scene_objects = tuple(o for o in scene.objects
                                   if not (self.pipe_attached and o.name == GRASP_PIPE))

        gm = pin.GeometryModel()
        for o in robot_objs:
            gm.addGeometryObject(pin.GeometryObject(o))
        self._body_gid = [gm.getGeometryId(n) for n in self.body_names]
        for o in self.scene_objects:
            gm.addGeometryObject(pin.GeometryObject(o.name, 0, o.placement, o.geometry))
        has_cloud = scene.octree is not None
        if has_cloud:
            gm.addGeometryObject(pin.GeometryObject(POINT_CLOUD, 0, pin.SE3.Identity(),
                                                    scene.octree))

        # -- pairs: self pairs first (cheap, often the first to hit), then robot x scene.
        self.self_pairs = tuple(tuple(p) for p in robot.self_collision_pairs(self.pipe_attached))
        for a, b in self.self_pairs:
            if a not in self.body_names or b not in self.body_names:
                raise ValueError(f"self-collision pair {(a, b)} names an unknown body")
        self._excluded = self._invariant_pairs(robot_objs)
        scene_names = [o.name for o in self.scene_objects]
        self.env_pairs = tuple((b, s) for b in self.body_names for s in scene_names
                               if (b, s) not in self._excluded)
        self.cloud_bodies = tuple(b for b in self.body_names
                                  if has_cloud and (b, POINT_CLOUD) not in self._excluded)
        for a, b in self.self_pairs:
            gm.addCollisionPair(pin.CollisionPair(gm.getGeometryId(a), gm.getGeometryId(b)))
        for b, s in self.env_pairs:
            gm.addCollisionPair(pin.CollisionPair(gm.getGeometryId(b), gm.getGeometryId(s)))
        for b in self.cloud_bodies:
            gm.addCollisionPair(pin.CollisionPair(gm.getGeometryId(b),
                                                  gm.getGeometryId(POINT_CLOUD)))
        self.geometry_model = gm
        self.geometry_data = gm.createData()
        self._n_self = len(self.self_pairs)
        self._n_env = len(self.env_pairs)
        # -- broad phase of the state check: pin's naive manager compares the world AABBs of
        # every object pair in C++ and calls coal's narrow phase only for the registered,
        # active pairs whose boxes overlap.  Disjoint AABBs cannot collide, so the answer is
        # exactly coal's pairwise one (tests/test_checker.py compares them pair by pair).
        self._manager = pin.BroadPhaseManager_NaiveCollisionManager(self.model, gm,
                                                                   self.geometry_data)
        self._build_bounds(robot_objs, scene_names, has_cloud)

        # -- motion certificate: per group (body vs scene, then each self pair) a reach
        # vector R_g with |dx| <= R_g . |dq|.
        reach = {n: np.asarray(robot.reach_bounds(self.pipe_attached, body=n), dtype=float)
                 for n in self.body_names}
        self._group_reach = np.array(
            [reach[n] for n in self.body_names]
            + [np.maximum(reach[a], reach[b]) for a, b in self.self_pairs]).reshape(-1, 6)
        # ... and over all groups, for :meth:`reach_bound`.
        self._reach_max = self._group_reach.max(axis=0)
        self._cache: OrderedDict[bytes, tuple[np.ndarray, np.ndarray, np.ndarray]] = \
            OrderedDict()
        self._cache_size = 256
        self.reset_counters()

    # -- construction helpers -------------------------------------------------------------
    def _build_bounds(self, robot_objs, scene_names, has_cloud: bool) -> None:
        """Precompute the cheap lower bounds: sphere chains looked up in distance grids.

        Every robot body is covered by a chain of spheres (:func:`_sphere_cover`) whose
        centres are fixed in the body's parent joint frame, so one matrix product with the
        stacked joint placements gives all of them in the world.  Two distance grids over
        the scene (see :meth:`_build_grids`) bound the distance from a grid point to the
        primitives and to the point cloud from below; distance is 1-Lipschitz, so each
        sphere gets a lower bound from one lookup, and a body the minimum over its spheres.
        """
        nb = len(self.body_names)
        bidx = {n: i for i, n in enumerate(self.body_names)}
        env_bodies = {b for b, _ in self.env_pairs}
        active = [i for i, n in enumerate(self.body_names)
                  if n in env_bodies or n in self.cloud_bodies]
        self._active = np.array(active, dtype=int)
        apos = {b: a for a, b in enumerate(active)}
        covers = [_sphere_cover(o.geometry, SPHERE_COVER_SLACK) for o in robot_objs]
        self._covers = covers
        joints = sorted({int(robot_objs[b].parentJoint) for b in active}) or [0]
        jpos = {j: i for i, j in enumerate(joints)}
        self._joints = tuple(joints)
        rows, radii, starts, slack = [], [], [], np.zeros(nb)
        n_sph = 0
        for b in active:
            c, r = covers[b]
            P = robot_objs[b].placement
            starts.append(n_sph)
            n_sph += len(r)
            blk = np.zeros((len(r), 4 * len(joints)))
            j = jpos[int(robot_objs[b].parentJoint)]
            blk[:, 4 * j:4 * j + 3] = c @ np.array(P.rotation).T + np.array(P.translation)
            blk[:, 4 * j + 3] = 1.0
            rows.append(blk)
            radii.append(r)
            slack[b] = _cover_slack(robot_objs[b].geometry, r)
        na = len(active)
        self._A = np.concatenate(rows) if rows else np.zeros((0, 4 * len(joints)))
        self._rho = np.concatenate(radii) if radii else np.zeros(0)
        self._starts = np.array(starts, dtype=int)
        self._ends = np.append(self._starts[1:], n_sph).astype(int)
        self._rmax = np.array([float(r.max()) for r in radii])

        # Obstacles for the exact sphere-obstacle distances: rounded boxes (box: half sides,
        # sphere: radius, capsule: half length on z + radius, other shapes: their local
        # AABB) first, then cylinders, each with its world -> local transform.
        objs = self.scene_objects
        rounded = [i for i, o in enumerate(objs) if not isinstance(o.geometry, coal.Cylinder)]
        cyl = [i for i, o in enumerate(objs) if isinstance(o.geometry, coal.Cylinder)]
        perm = rounded + cyl
        ocol = {i: k for k, i in enumerate(perm)}
        Rs, offs, hr, rr = [], [], [], []
        for i in perm:
            g, M = objs[i].geometry, objs[i].placement
            R, t = np.array(M.rotation), np.array(M.translation)
            h, r = np.zeros(3), 0.0
            if isinstance(g, coal.Box):
                h = np.array(g.halfSide)
            elif isinstance(g, coal.Sphere):
                r = g.radius
            elif isinstance(g, coal.Capsule | coal.Cylinder):
                h, r = np.array([0.0, 0.0, g.halfLength]), g.radius
            else:
                lo, hi = _local_aabb(g)
                t = t + R @ (0.5 * (lo + hi))
                h = 0.5 * (hi - lo)
            Rs.append(R)
            offs.append(t @ R)
            hr.append(h)
            rr.append(r)
        self._n_round = len(rounded)
        self._n_obj = len(perm)
        self._Rcat = np.hstack(Rs) if Rs else np.zeros((3, 0))
        self._offs = np.concatenate(offs) if offs else np.zeros(0)
        hr, rr = np.array(hr).reshape(-1, 3), np.array(rr)
        self._h_round, self._r_round = hr[:len(rounded)], rr[:len(rounded)]
        self._h_cyl, self._r_cyl = hr[len(rounded):, 2].copy(), rr[len(rounded):]
        # Env pair k = (body, object): the body's active row and the object's column.
        oidx = {n: i for i, n in enumerate(scene_names)}
        boxes = [o.aabb() for o in self.scene_objects]
        obj_lo = np.array([b[0] for b in boxes]).reshape(-1, 3)
        obj_hi = np.array([b[1] for b in boxes]).reshape(-1, 3)
        self._pair_row = np.array([apos[bidx[b]] for b, _ in self.env_pairs], dtype=int)
        self._pair_col = np.array([ocol[oidx[s]] for _, s in self.env_pairs], dtype=int)
        self._act_env = [np.flatnonzero(self._pair_row == a) for a in range(len(active))]
        self._act_pos = {b: a for a, b in enumerate(active)}
        # The grid's upper bound on a body's distance to the primitives is one on its env
        # pairs only if they are all the scene's objects.
        self._grid_ub_prims = all(len(self._act_env[a]) in (0, len(objs))
                                  for a in range(len(active)))
        self._self_idx = np.array([[bidx[a], bidx[b]] for a, b in self.self_pairs],
                                  dtype=int).reshape(-1, 2)
        cloud = np.array([self.body_names[b] in self.cloud_bodies for b in active], dtype=bool)
        has_env = np.array([self.body_names[b] in env_bodies for b in active], dtype=bool)
        self._act_cloud = cloud.tolist()
        self._sph_row = np.repeat(np.arange(na), self._ends - self._starts)

        if has_cloud:
            leaves = np.array(self.scene.octree.toBoxes())
            self._voxels = leaves[:, :3].copy()
            # Any point of a leaf is within half its diagonal of the leaf's centre.
            self._voxel_half_diag = 0.5 * math.sqrt(3.0) * float(leaves[:, 3].max())
            self._kdtree = cKDTree(self._voxels)
            cell = float(leaves[:, 3].min())
        else:
            self._voxels = np.zeros((0, 3))
            self._voxel_half_diag = 0.0
            self._kdtree = None
            cell = DEFAULT_GRID_CELL
        key = (tuple((o.name, o.shape, o.size, o.xyz, o.rpy) if isinstance(o, SceneObject)
                     else (o.name, id(o)) for o in self.scene_objects),
               hashlib.sha1(np.ascontiguousarray(self._voxels).tobytes()).hexdigest(), cell)
        grids = _GRID_CACHE.get(key)
        if grids is None:
            grids = self._build_grids(cell, obj_lo, obj_hi)
            _GRID_CACHE[key] = grids
            while len(_GRID_CACHE) > 4:
                _GRID_CACHE.pop(next(iter(_GRID_CACHE)))
        (self._grid2, self._grid_lo, self._grid_cell, self._grid_off, self._grid_hd,
         self._grid_max, self._grid_strides) = grids
        self._grid_inv = 1.0 / self._grid_cell
        # Per sphere: what to subtract from the grid values (primitives, point cloud), and
        # per active body: inf where it has no such pairs.
        self._rho2 = np.c_[self._rho, self._rho + self._voxel_half_diag]
        self._mask2 = np.c_[np.where(has_env, 0.0, np.inf), np.where(cloud, 0.0, np.inf)]
        self._mask_sph = self._mask2[self._sph_row] if na else np.zeros((0, 2))
        # What refining a group from each level can gain at most (a tuning figure): the
        # grid's slack and the cover's, then the cover's, then nothing.
        grid_slack = 0.5 * math.sqrt(3.0) * self._grid_cell + max(self._grid_off,
                                                                    self._grid_hd)
        ng = nb + self._n_self
        self._level_slack = [[0.0] * ng, [0.0] * ng, [0.0] * ng]
        for b in active:
            self._level_slack[0][b] = slack[b] + grid_slack
            self._level_slack[1][b] = slack[b]

    def _build_grids(self, cell: float, obj_lo: np.ndarray, obj_hi: np.ndarray) -> tuple:
        """Two coarse distance fields on one grid: to the primitives and to the leaf centres.

        Returned as ``(grid2, lo, cell, off, hd, max_index, strides)`` and shared (read-only)
        by checkers of the same scene content (``_GRID_CACHE``).

        For a grid point x: ``G_prim(x)`` <= the distance from x to every primitive (the
        Euclidean distance transform of a conservative rasterisation: a cell is occupied if
        its centre is within half a cell diagonal ``hd`` of an obstacle, so every obstacle
        point lies in an occupied cell, within ``hd`` of its centre, and
        D(x) >= EDT(x) - hd), and ``G_cloud(x)`` <= the distance from x to every leaf
        centre (EDT on the leaves' own grid, less the leaf centres' rounding to the grid).
        Distance to a set is 1-Lipschitz, so for any point c and the grid point x nearest to
        it (clamped to the grid), D(c) >= G(x) - |c - x|: a lower bound found by one array
        lookup.  Where the clamped grid point is far (c beyond the grid), the margin gives
        D(c) >= |c - x| - hd instead.  The grid covers the cloud and every obstacle with a
        margin; if it had to
        leave part of an obstacle out (a very large scene: the cell is doubled until the
        grid is at most ``MAX_GRID_CELLS``), its outer layer counts as occupied, which keeps
        the bound sound (a path to the outside part crosses the grid's boundary).
        """
        from scipy.ndimage import distance_transform_edt

        parts_lo = [obj_lo] + ([self._voxels] if len(self._voxels) else [])
        parts_hi = [obj_hi] + ([self._voxels] if len(self._voxels) else [])
        lo_all = np.concatenate(parts_lo).min(axis=0) if len(np.concatenate(parts_lo)) \
            else np.zeros(3)
        hi_all = np.concatenate(parts_hi).max(axis=0) if len(np.concatenate(parts_hi)) \
            else np.zeros(3)
        while True:
            margin = 4 * cell
            lo = lo_all - margin
            if len(self._voxels):                 # leaf centres on grid points
                v0 = self._voxels[0]
                lo = v0 - np.ceil((v0 - lo) / cell) * cell
            shape = np.ceil((hi_all + margin - lo) / cell).astype(int) + 1
            if int(np.prod(shape.astype(float))) <= MAX_GRID_CELLS:
                break
            cell *= 2.0
        hd = 0.5 * math.sqrt(3.0) * cell
        # -- primitives
        occ = np.ones(shape, dtype=bool)
        outside = False
        for o, olo, ohi in zip(self.scene_objects, obj_lo, obj_hi, strict=True):
            i0 = np.floor((olo - hd - lo) / cell).astype(int)
            i1 = np.ceil((ohi + hd - lo) / cell).astype(int) + 1
            outside |= bool(np.any(i0 < 0) or np.any(i1 > shape))
            i0, i1 = np.clip(i0, 0, shape), np.clip(i1, 0, shape)
            if np.any(i1 <= i0):
                continue
            axes = [lo[k] + cell * np.arange(i0[k], i1[k]) for k in range(3)]
            pts = np.stack(np.meshgrid(*axes, indexing="ij"), -1)
            near = _point_distances(pts.reshape(-1, 3), o.geometry, o.placement) <= hd + 1e-9
            sub = occ[i0[0]:i1[0], i0[1]:i1[1], i0[2]:i1[2]]
            sub &= ~near.reshape(sub.shape)
        if outside:
            for k in range(3):
                idx = [slice(None)] * 3
                for end in (0, -1):
                    idx[k] = end
                    occ[tuple(idx)] = False
        g_prim = (distance_transform_edt(occ, sampling=cell) - hd) if not occ.all() \
            else np.full(shape, 1e3)
        # -- point cloud
        off = 0.0
        if len(self._voxels):
            occ = np.ones(shape, dtype=bool)
            idx = np.clip(np.round((self._voxels - lo) / cell).astype(int), 0, shape - 1)
            occ[tuple(idx.T)] = False
            # A leaf centre that rounds to a grid point is within `off` of it.
            off = float(np.max(np.linalg.norm(self._voxels - (lo + idx * cell), axis=1)))
            g_cloud = distance_transform_edt(occ, sampling=cell) - off
        else:
            g_cloud = np.full(shape, 1e3)
        # float32, rounded down by more than its rounding error (the values stay bounds).
        grid2 = (np.stack([g_prim, g_cloud], -1).reshape(-1, 2) - 1e-5).astype(np.float32)
        grid2.flags.writeable = False
        return (grid2, lo, cell, off, hd, shape - 1,
                np.array([shape[1] * shape[2], shape[2], 1], dtype=np.intp))

    def _invariant_pairs(self, robot_objs) -> set[tuple[str, str]]:
        """Pairs whose distance cannot change: a body of revolution about joint 1's axis.

        The column turns about its own axis, so its distance to every static object is the
        same in every configuration: the pairs are checked once here (a collision is a
        broken scene, not a planning answer) and left out, which also keeps the constant
        10 mm gap between the column and the deck from capping every clearance.
        """
        out: set[tuple[str, str]] = set()
        model = self.model
        if model.njoints < 2:
            return out
        axis_joint = 1
        q0 = pin.neutral(model)
        data = model.createData()
        pin.forwardKinematics(model, data, q0)
        oMj = data.oMi[axis_joint]
        if model.joints[axis_joint].shortname() != "JointModelRZ":
            return out                            # only a revolute joint about local z
        for o in robot_objs:
            if o.parentJoint != axis_joint:
                continue
            g = o.geometry
            on_axis = np.allclose(o.placement.translation[:2], 0.0, atol=1e-12)
            coaxial = np.allclose(o.placement.rotation[:, 2], [0, 0, 1], atol=1e-12) or \
                np.allclose(o.placement.rotation[:, 2], [0, 0, -1], atol=1e-12)
            revolution = isinstance(g, coal.Sphere) or (
                isinstance(g, coal.Cylinder | coal.Capsule) and coaxial)
            if not (on_axis and revolution):
                continue
            M = oMj * o.placement
            tf = coal.Transform3s(M.rotation, M.translation)
            for s in self.scene_objects:
                res = coal.CollisionResult()
                coal.collide(g, tf, s.geometry, coal.Transform3s(s.placement.rotation,
                                                                 s.placement.translation),
                             coal.CollisionRequest(), res)
                if res.isCollision():
                    raise ValueError(f"robot body {o.name!r} overlaps scene object {s.name!r} "
                                     "in every configuration (check the mount and the scene)")
                out.add((o.name, s.name))
            if self.scene.octree is not None:
                res = coal.CollisionResult()
                coal.collide(g, tf, self.scene.octree, coal.Transform3s(),
                             coal.CollisionRequest(), res)
                if res.isCollision():
                    raise ValueError(f"robot body {o.name!r} overlaps the point cloud in "
                                     "every configuration")
                out.add((o.name, POINT_CLOUD))
        return out

    # -- counters --------------------------------------------------------------------------
    def reset_counters(self) -> None:
        """Zero the state-check, distance-call and motion-check counters."""
        self.n_state_checks = 0
        self.n_distance_calls = 0
        self.n_motion_checks = 0

    # -- states ----------------------------------------------------------------------------
    def in_limits(self, q: Sequence[float]) -> bool:
        lo, hi = self._lo, self._hi
        return all(lo[i] <= q[i] <= hi[i] for i in range(6))

    def is_valid(self, q: Sequence[float]) -> bool:
        """True if ``q`` is within the joint limits and collision-free."""
        self.n_state_checks += 1
        if not self.in_limits(q):
            return False
        return not pin.computeCollisions(self.model, self.data, self._manager,
                                         np.asarray(q, dtype=float), True)

    def in_collision(self, q: Sequence[float]) -> bool:
        """True if ``q`` collides (joint limits are not looked at)."""
        self.n_state_checks += 1
        return bool(pin.computeCollisions(self.model, self.data, self._manager,
                                          np.asarray(q, dtype=float), True))

    # -- distances -------------------------------------------------------------------------
    def _state(self, q: np.ndarray) -> list:
        """Placements and the cheap lower bounds of one configuration.

        Updates the geometry placements (for the exact coal refinements that may follow)
        and returns ``[W, V, L, dxn]``: the world centres of the active bodies' cover
        spheres, per sphere lower bounds on its distance to the primitives (column 0) and
        to the point cloud (column 1, already less the leaf half diagonal), their minima
        per active body (``inf`` where a body has no such pairs) and the distance of each
        centre from the grid point whose value it used.
        """
        self.n_distance_calls += 1
        model, data = self.model, self.data
        pin.updateGeometryPlacements(model, data, self.geometry_model, self.geometry_data, q)
        oMi = data.oMi
        W = self._A @ np.concatenate([oMi[j].homogeneous[:3].T for j in self._joints])
        if not len(W):
            return [W, np.zeros((0, 2)), np.zeros((0, 2)), np.zeros(0)]
        y = (W - self._grid_lo) * self._grid_inv          # grid units
        g = np.rint(y).astype(np.intp)
        np.maximum(g, 0, out=g)
        np.minimum(g, self._grid_max, out=g)
        y -= g
        dxn = np.sqrt(np.einsum("ij,ij->i", y, y))
        dxn *= self._grid_cell
        V = self._grid2[g @ self._grid_strides] - dxn[:, None]
        # Beyond the grid (whose points span every obstacle and leaf plus a margin of
        # four cells) the distance is at least |c - x| - hd; inside that is <= 0.
        np.maximum(V, (dxn - self._grid_hd)[:, None], out=V)
        V -= self._rho2
        L = np.minimum.reduceat(V, self._starts, axis=0)
        L += self._mask2
        return [W, V, L, dxn]

    def _sphere_obstacle_lb(self, P: np.ndarray, rho: np.ndarray) -> np.ndarray:
        """Lower bounds |c - obstacle| - rho (m spheres × objects in ``_pair_col`` order).

        Exact point-to-shape distances (box, sphere, capsule, cylinder; other shapes: to
        their local AABB), so a sphere's value is exact for the ball and at most the
        cover's slack below the body's distance.
        """
        m = len(P)
        X = (P @ self._Rcat - self._offs).reshape(m, self._n_obj, 3)
        D = np.empty((m, self._n_obj))
        nr = self._n_round
        if nr:
            E = np.abs(X[:, :nr]) - self._h_round
            np.maximum(E, 0.0, out=E)
            D[:, :nr] = np.sqrt(np.einsum("sok,sok->so", E, E)) - self._r_round
        if nr < self._n_obj:
            Xc = X[:, nr:]
            rad = np.hypot(Xc[..., 0], Xc[..., 1]) - self._r_cyl
            np.maximum(rad, 0.0, out=rad)
            ax = np.abs(Xc[..., 2]) - self._h_cyl
            np.maximum(ax, 0.0, out=ax)
            D[:, nr:] = np.hypot(rad, ax)
        D -= rho[:, None]
        return D

    def _self_distances(self, want_witness: bool = False):
        """Exact (coal) distance of every self pair (placements must be up to date)."""
        gm, gd = self.geometry_model, self.geometry_data
        out = [0.0] * self._n_self
        wit: list = [None] * self._n_self
        for s in range(self._n_self):
            pin.computeDistance(gm, gd, s)
            res = gd.distanceResults[s]
            out[s] = res.min_distance
            if want_witness:
                wit[s] = (self.body_names[self._self_idx[s, 1]],
                          np.array(res.getNearestPoint1()), np.array(res.getNearestPoint2()))
        return out, wit

    def _cloud_query(self, W: np.ndarray, sel: np.ndarray, limit: float,
                     want_witness: bool = False):
        """Point-cloud lower bound over the spheres ``sel`` (and a witness), or ``limit``.

        The body lies inside its sphere cover; a leaf lies within half its diagonal of its
        centre, so |c_k - v| - rho_k - half_diag <= distance(body, leaf) for every sphere k
        and leaf centre v.  In effect the point cloud is measured as balls of radius
        half_diag around the occupied leaves' centres (which contain the leaves), and the
        body as its sphere cover: conservative by at most the cover slack plus the half
        diagonal (~48 mm at 50 mm leaves).  Leaf centres farther than needed to go below
        ``limit`` are not looked for: then ``limit`` itself is returned (a lower bound).
        """
        if not len(sel):
            return limit, None
        world, radius = W[sel], self._rho[sel]
        hd = self._voxel_half_diag
        ub = limit + float(radius.max()) + hd if math.isfinite(limit) else np.inf
        d, j = self._kdtree.query(world, distance_upper_bound=ub)
        lb = d - radius - hd
        k = int(np.argmin(lb))
        val = float(lb[k])
        if not val < limit:
            return limit, None
        wit = None
        if want_witness:
            v = self._voxels[j[k]]
            u = (v - world[k]) / max(float(d[k]), 1e-12)
            wit = (POINT_CLOUD, world[k] + u * radius[k], v - u * hd)
        return val, wit

    def _level1(self, st: list, a: int, limit: float):
        """Tight bounds of active body ``a``: (value, env pair bounds, cloud value).

        Only the body's spheres whose grid bound is below ``limit`` can bring it below
        ``limit``; those get exact sphere-obstacle distances and the KD-tree.  Values at or
        above ``limit`` are only known to be there.
        """
        W, V = st[0], st[1]
        s0, s1 = self._starts[a], self._ends[a]
        items = self._act_env[a]
        env = np.full(len(items), limit)
        if len(items):
            sel = np.flatnonzero(V[s0:s1, 0] < limit) + s0
            if len(sel):
                D = self._sphere_obstacle_lb(W[sel], self._rho[sel]).min(axis=0)
                np.minimum(env, D[self._pair_col[items]], out=env)
        cloud = math.inf
        if self._act_cloud[a]:
            sel = np.flatnonzero(V[s0:s1, 1] < limit) + s0
            cloud, _ = self._cloud_query(W, sel, limit)
        value = min(float(env.min()) if len(env) else math.inf, cloud)
        return max(value, float(st[2][a].min())), env, cloud

    def _level2(self, a: int, env: np.ndarray, cloud: float, limit: float) -> float:
        """Exact primitives (coal, branch and bound over ``env``) and the cloud bound."""
        best = cloud
        items = self._act_env[a]
        lbp = np.where(env > 0.0, env, -np.inf)
        gm, gd = self.geometry_model, self.geometry_data
        for o in np.argsort(lbp, kind="stable").tolist():
            lo = float(lbp[o])
            if lo >= best or lo >= limit:
                return min(best, lo)
            pid = self._n_self + int(items[o])
            pin.computeDistance(gm, gd, pid)
            d = gd.distanceResults[pid].min_distance
            if d < best:
                best = d
        return best

    def _upper_bound(self, st: list) -> float:
        """An upper bound on the smallest body-obstacle value (primitives or cloud bound).

        A cover sphere's centre lies inside its body, and a grid value is within twice its
        rasterisation slack (``hd`` for the primitives, ``off`` for the leaf centres) of the
        true distance at the grid point, which is within ``dxn`` of the centre.
        """
        V, dxn = st[1], st[3]
        if not len(V):
            return math.inf
        slack = 2.0 * dxn + 1e-4
        u = math.inf
        if self._grid_ub_prims:
            u = float(np.min(V[:, 0] + self._rho + slack + 2.0 * self._grid_hd
                             + self._mask_sph[:, 0]))
        if self._kdtree is not None:
            u = min(u, float(np.min(V[:, 1] + slack + 2.0 * self._grid_off
                                    + self._mask_sph[:, 1])))
        return u

    def clearance(self, q: Sequence[float]) -> float:
        """Signed minimum distance [m] from the robot to the scene and between its bodies.

        Exact (coal) for primitives and self-collision; for the point cloud a lower bound
        conservative by at most about half a leaf diagonal + 5 mm (see
        :meth:`distances`).  Negative (or zero) when the configuration collides.

        The same minimum as measuring every pair, found by branch and bound: an upper
        bound U from the distance grids selects the few cover spheres whose grid bound is
        below U; their exact sphere-obstacle distances bound each pair from below, and coal
        measures only the pairs whose bound is below the best distance found.
        """
        q = np.asarray(q, dtype=float)
        st = self._state(q)
        sd, _ = self._self_distances()
        best = min(sd) if sd else math.inf
        W, V = st[0], st[1]
        u = min(best, self._upper_bound(st))
        if not len(V) or not float(st[2].min()) < u:
            return self._probe(q, best)
        if self._kdtree is not None:
            sel = np.flatnonzero((V[:, 1] + self._mask_sph[:, 1]) < u)
            c, _ = self._cloud_query(W, sel, u)
            best = min(best, c)
        if self._n_env:
            sel = np.flatnonzero((V[:, 0] + self._mask_sph[:, 0]) < u)
            lb = np.full(self._n_env, u)
            if len(sel):
                D = self._sphere_obstacle_lb(W[sel], self._rho[sel])
                rows = self._sph_row[sel]
                starts = np.flatnonzero(np.r_[True, rows[1:] != rows[:-1]])
                Dm = np.minimum.reduceat(D, starts, axis=0)
                for r, dm in zip(rows[starts].tolist(), Dm, strict=True):
                    items = self._act_env[r]
                    lb[items] = np.minimum(lb[items], dm[self._pair_col[items]])
            lbp = np.where(lb > 0.0, lb, -np.inf)
            gm, gd = self.geometry_model, self.geometry_data
            for k in np.argsort(lbp, kind="stable").tolist():
                if lbp[k] >= best:
                    break
                pid = self._n_self + k
                pin.computeDistance(gm, gd, pid)
                best = min(best, gd.distanceResults[pid].min_distance)
        return self._probe(q, min(best, u))

    def _probe(self, q: np.ndarray, c: float) -> float:
        c = float(c)
        if 0.0 < c < PROBE_BELOW and self.in_collision(q):
            self.n_state_checks -= 1              # an internal consistency probe
            return 0.0
        return c

    def distances(self, q: Sequence[float]) -> dict[str, BodyDistance]:
        """Per robot body: distance to its nearest obstacle, with witness points.

        A body's obstacles are the scene objects, the point cloud and the bodies it forms a
        self-collision pair with (the more distal body of a pair reports it, and so does
        the proximal one).  Distances to the point cloud are lower bounds: the leaf centre
        nearest to the body's bounding spheres, less the leaf's half diagonal; the witness
        points then lie on the bounding sphere and towards the leaf.
        """
        q = np.asarray(q, dtype=float)
        st = self._state(q)
        W = st[0]
        sd, swit = self._self_distances(want_witness=True)
        best: dict[str, BodyDistance] = {}
        gm, gd = self.geometry_model, self.geometry_data
        for a, i in enumerate(self._active.tolist()):
            name = self.body_names[i]
            s0, s1 = self._starts[a], self._ends[a]
            d, w = math.inf, None
            if self._act_cloud[a]:
                d, w = self._cloud_query(W, np.arange(s0, s1), math.inf, want_witness=True)
            items = self._act_env[a]
            if len(items):
                lb = self._sphere_obstacle_lb(W[s0:s1], self._rho[s0:s1]).min(axis=0)
                lb = lb[self._pair_col[items]]
                lbp = np.where(lb > 0.0, lb, -np.inf)
                for o in np.argsort(lbp, kind="stable").tolist():
                    if lbp[o] >= d:
                        break
                    k = int(items[o])
                    pid = self._n_self + k
                    pin.computeDistance(gm, gd, pid)
                    res = gd.distanceResults[pid]
                    if res.min_distance < d:
                        d = res.min_distance
                        w = (self.env_pairs[k][1], np.array(res.getNearestPoint1()),
                             np.array(res.getNearestPoint2()))
            if w is not None:
                best[name] = BodyDistance(name, float(d), w[0], w[1], w[2])
        for s, (a, b) in enumerate(self._self_idx):
            w = swit[s]
            d = float(sd[s])
            na, nbn = self.body_names[a], self.body_names[b]
            for me, other, pm, po in ((na, nbn, w[1], w[2]), (nbn, na, w[2], w[1])):
                if me not in best or d < best[me].distance:
                    best[me] = BodyDistance(me, d, other, pm, po)
        return best

    # -- motions ---------------------------------------------------------------------------
    def _refine_flags(self, v, level, B, need, caps) -> tuple[list[int], list[float]]:
        """Groups whose bound should be refined (one level) before certifying with it.

        Those at or below the tolerance (a configuration must not fail on a loose bound)
        and those that bind the certified radius well below what refining every group
        could give (``REFINE_RATIO``), unless already at their cap.
        """
        tol, slack = self.tolerance, self._level_slack
        r, rpot, rmax = [], math.inf, need
        for g, (vg, bg, lg) in enumerate(zip(v, B, level, strict=True)):
            if bg > 0.0:
                r.append(vg / bg)
                rpot = min(rpot, (vg + slack[lg][g]) / bg)
                if lg == 2:
                    rmax = min(rmax, vg / bg)
            else:
                r.append(math.inf)
        target = REFINE_RATIO * min(need, rpot)
        # An exact group's radius caps the certified one: refining any group beyond that
        # radius (or beyond the cap) changes nothing.
        limits = [min(c, b * rmax + 2.0 * tol + 1e-9) for c, b in zip(caps, B, strict=True)]
        return [g for g, lg in enumerate(level)
                if lg < 2 and (v[g] <= tol or (r[g] < target and v[g] < limits[g]))], limits

    def _radius(self, q: np.ndarray, B: np.ndarray, need: float) -> float:
        """Half-width in t of the interval around q(t) certified free; -1 if q fails.

        ``need`` is the widest radius that helps the caller.  The group clearances are
        sound lower bounds, refined only as far as the radius or a failure needs: level 0
        the distance grids, level 1 exact sphere-obstacle distances of the few spheres
        that matter and the point cloud's KD-tree bound, level 2 coal's exact distances
        (self pairs are always exact); clearances beyond ``B · need`` are not refined.
        """
        key = q.tobytes()
        # Above the tolerance even for a group that does not move (B = 0): a capped value
        # must never read as a failure.
        caps = (B * need + (2.0 * self.tolerance + 1e-9)).tolist()
        Bl = B.tolist()
        hit = self._cache.get(key)
        v = None
        if hit is not None:
            hv, hlevel, hlim = hit
            if all(lg == 0 or hv[g] < hlim[g] or hlim[g] >= caps[g]
                   for g, lg in enumerate(hlevel)) and \
                    not self._refine_flags(hv, hlevel, Bl, need, caps)[0]:
                v = hv
                self._cache.move_to_end(key)
        if v is None:
            # Limits only: a collision shows as a clearance <= 0 (signed distances).  The
            # segment's end states get a full state check in check_motion.
            if not self.in_limits(q):
                return -1.0
            st = self._state(q)
            nb = len(self.body_names)
            v = [math.inf] * nb
            level = [2] * nb
            for a, b in enumerate(self._active.tolist()):
                v[b] = float(st[2][a].min())
                level[b] = 0
            sd, _ = self._self_distances()
            v += sd
            level += [2] * len(sd)
            keep: dict[int, tuple] = {}
            used = list(caps)                     # the limit each group was refined to
            while True:
                todo, limits = self._refine_flags(v, level, Bl, need, caps)
                if not todo:
                    break
                for g in todo:
                    a = self._act_pos[g]
                    lim = limits[g] if level[g] == 0 else min(limits[g], used[g])
                    if level[g] == 0:
                        v[g], env, cloud = self._level1(st, a, lim)
                        keep[g] = (env, cloud)
                        level[g] = 1
                    else:
                        env, cloud = keep[g]
                        v[g] = max(v[g], self._level2(a, env, cloud, lim))
                        level[g] = 2
                    used[g] = lim
            self._cache[key] = (v, level, used)
            if len(self._cache) > self._cache_size:
                self._cache.popitem(last=False)
        tol = self.tolerance
        r = math.inf
        for vg, bg in zip(v, Bl, strict=True):
            if vg <= tol:
                return -1.0
            if bg > 0.0:
                r = min(r, vg / bg)
        return r

    def check_motion(self, q_a: Sequence[float], q_b: Sequence[float]) -> bool:
        """Certify the straight joint-space motion q_a → q_b (the whole motion).

        Conservative advancement by interval covering: each checked configuration q(t)
        with group clearances c_g certifies |t' - t| < min_g c_g / B_g; the uncovered gap
        between two checked configurations is split at its middle, breadth first (so a
        collision in the middle is found early), until no gap is left.  Fails as soon as a
        checked configuration is out of limits, collides, or has a clearance <= tolerance —
        the latter bounds the work by sum(B) / tolerance configurations.
        """
        self.n_motion_checks += 1
        qa = np.asarray(q_a, dtype=float)
        qb = np.asarray(q_b, dtype=float)
        dq = qb - qa
        B = self._group_reach @ np.abs(dq)
        if not self.is_valid(qb):
            return False
        self.n_state_checks -= 1
        ra = self._radius(qa, B, 1.0)
        if ra < 0:
            return False
        if not np.any(B > 0):
            return True
        rb = self._radius(qb, B, 1.0)
        if rb < 0:
            return False
        queue = [(0.0, ra, 1.0, rb)]
        while queue:
            nxt = []
            for a, ra_, b, rb_ in queue:
                lo, hi = a + ra_, b - rb_
                if lo >= hi:
                    continue
                m = 0.5 * (lo + hi)
                rm = self._radius(qa + m * dq, B, 0.5 * (hi - lo))
                if rm < 0:
                    return False
                nxt.append((a, ra_, m, rm))
                nxt.append((m, rm, b, rb_))
            queue = nxt
        return True

    def reach_bound(self, dq: Sequence[float]) -> float:
        """Bound [m] on how far any point of any checked body moves along the straight
        joint-space motion by ``dq`` (the largest per-body sum of R_i |dq_i|)."""
        return float(self._reach_max @ np.abs(np.asarray(dq, dtype=float)))

    def check_path(self, interpolate: Callable[[float], np.ndarray], *,
                   max_step: float | None = None) -> bool:
        """Certify a motion that is not straight in joint space, q(t) = interpolate(t).

        The curve is sampled until consecutive samples are within ``max_step`` [m] of each
        other in the reach-bound metric (largest displacement any point of the robot can
        have between them; default 50 mm, and at least 4 × the tolerance), and each chord
        between consecutive samples is certified with :meth:`check_motion`.

        Assumption (not checkable from samples): the mapping is smooth between the dense
        samples, so the true curve stays within the certified tubes around the chords
        (its deviation from a chord shrinks quadratically with ``max_step``).
        """
        self.n_motion_checks += 1
        q0 = np.asarray(interpolate(0.0), dtype=float)
        q1 = np.asarray(interpolate(1.0), dtype=float)
        total = self.reach_bound(q1 - q0)
        step = max_step if max_step is not None else max(0.05, 4 * self.tolerance)
        n = max(1, math.ceil(total / step))
        ts = np.linspace(0.0, 1.0, n + 1)
        prev_t, prev_q = 0.0, q0
        i = 1
        while i < len(ts):
            t = ts[i]
            q = np.asarray(interpolate(t), dtype=float)
            if self.reach_bound(q - prev_q) > step and t - prev_t > 1e-9:
                ts = np.insert(ts, i, 0.5 * (prev_t + t))   # mapping curves: refine
                continue
            if not self.check_motion(prev_q, q):
                return False
            self.n_motion_checks -= 1
            prev_t, prev_q = t, q
            i += 1
        return True


__all__ = ["BodyDistance", "CollisionChecker", "POINT_CLOUD"]
