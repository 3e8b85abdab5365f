"""Exact distances from the arm's and the pipe's bodies to the raw points of a scan.

The planner sees the scan as an OcTree (and, after voxel downsampling, as its occupied
voxels); this module measures against the points themselves, with nothing of the checker:
the raw points near the trajectory (a box around every body's bounding sphere at every
sample, plus :data:`REACH`) go into a KD-tree, and at each configuration each body's exact
distance to them is taken with the closed-form point-to-shape distances of
:func:`asdtrrt_ompl.collision.shapes.point_distances` (boxes, spheres, cylinders, capsules)
on the candidates a sphere cover of the body finds (:class:`RawCloudDistance`).  A body
with no point within :data:`REACH` is reported at :data:`REACH`.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from scipy.spatial import cKDTree

from asdtrrt_ompl.collision.shapes import local_aabb, point_distances, sphere_cover

#: How far [m] beyond a body's bounding sphere points are looked for; farther is reported
#: as this (far more than any clearance a problem asks).
REACH = 0.5


@dataclass(frozen=True)
class BodySpheres:
    """Every collision body's bounding sphere at a set of configurations.

    Attributes
    ----------
    names : tuple of str
    centres : numpy.ndarray
        (samples, bodies, 3) [m].
    radii : numpy.ndarray
        (bodies,) [m].
    """

    names: tuple[str, ...]
    centres: np.ndarray
    radii: np.ndarray


def _bodies(robot, attached: bool):
    cm = robot.collision_model
    return [(i, o) for i, o in enumerate(cm.geometryObjects) if o.name != "pipe" or attached]


def body_spheres(robot, q: np.ndarray, attached: bool) -> BodySpheres:
    """Bounding spheres of the bodies (the pipe only if ``attached``) at each row of ``q``."""
    data, gdata = robot.model.createData(), robot.collision_model.createData()
    bodies = _bodies(robot, attached)
    local = []
    for _, o in bodies:
        lo, hi = local_aabb(o.geometry)
        local.append((0.5 * (lo + hi), 0.5 * float(np.linalg.norm(hi - lo))))
    centres = np.empty((len(q), len(bodies), 3))
    for k, qk in enumerate(np.asarray(q, dtype=float)):
        pin.forwardKinematics(robot.model, data, qk)
        pin.updateGeometryPlacements(robot.model, data, robot.collision_model, gdata)
        for j, (gid, _) in enumerate(bodies):
            centres[k, j] = gdata.oMg[gid].act(local[j][0])
    return BodySpheres(tuple(o.name for _, o in bodies), centres,
                       np.array([r for _, r in local]))


def crop_box(spheres: Iterable[BodySpheres], reach: float = REACH) -> tuple[np.ndarray,
                                                                          np.ndarray]:
    """The box [m] that holds every point a measurement may look at."""
    lo, hi = np.full(3, np.inf), np.full(3, -np.inf)
    for s in spheres:
        if not s.centres.size:
            continue
        r = s.radii[None, :, None] + reach
        lo = np.minimum(lo, (s.centres - r).reshape(-1, 3).min(axis=0))
        hi = np.maximum(hi, (s.centres + r).reshape(-1, 3).max(axis=0))
    return lo, hi


def crop(chunks: Iterable[np.ndarray], box: tuple[np.ndarray, np.ndarray]) -> np.ndarray:
    """The points [m] of ``chunks`` inside ``box`` (read a chunk at a time)."""
    lo, hi = box
    kept = [c[np.all((c >= lo) & (c <= hi), axis=1)] for c in chunks]
    return np.concatenate(kept) if kept else np.zeros((0, 3))


#: Slack [m] of the sphere covers that find the candidate points (any cover is exact: it
#: only decides which points are measured).
COVER_SLACK = 0.02


class RawCloudDistance:
    """Exact body-to-point distances against a set of raw points [m] (module docstring).

    Per body, a sphere cover (balls whose union contains it,
    :func:`asdtrrt_ompl.collision.shapes.sphere_cover`) finds the candidates: the nearest
    point to each ball's centre gives an upper bound U of the distance (its exact distance);
    a point nearer than U to the body is within ``rho_k + U`` of some ball's centre ``c_k``
    (the body's nearest point to it lies in a ball), so those balls' neighbourhoods hold
    every point that can be nearer, and their exact distances give the distance.
    """

    def __init__(self, robot, points: np.ndarray, reach: float = REACH):
        self.robot = robot
        self.points = np.asarray(points, dtype=float).reshape(-1, 3)
        self.reach = float(reach)
        self.tree = cKDTree(self.points) if len(self.points) else None
        self._data = robot.model.createData()
        self._gdata = robot.collision_model.createData()
        self._covers = {o.name: sphere_cover(o.geometry, COVER_SLACK)
                        for o in robot.collision_model.geometryObjects}

    def distances(self, q: np.ndarray, attached: bool) -> dict[str, float]:
        """Each body's distance [m] to the points at ``q`` (at most :attr:`reach`)."""
        robot = self.robot
        pin.forwardKinematics(robot.model, self._data, np.asarray(q, dtype=float))
        pin.updateGeometryPlacements(robot.model, self._data, robot.collision_model,
                                     self._gdata)
        out = {}
        for gid, o in _bodies(robot, attached):
            out[o.name] = self._distance(o.geometry, self._gdata.oMg[gid],
                                         *self._covers[o.name])
        return out

    def _distance(self, geometry, M, local: np.ndarray, radii: np.ndarray) -> float:
        if self.tree is None:
            return self.reach
        centres = local @ np.asarray(M.rotation).T + np.asarray(M.translation)
        gap, nearest = self.tree.query(centres, distance_upper_bound=float(radii.max())
                                       + self.reach)
        found = np.isfinite(gap)
        if not found.any():
            return self.reach
        upper = min(self.reach, float(point_distances(self.points[nearest[found]], geometry,
                                                      M).min()))
        near = self.tree.query_ball_point(centres, radii + upper)
        candidates = np.unique(np.concatenate([np.asarray(n, dtype=int) for n in near]))
        if not len(candidates):
            return upper
        return min(upper, float(point_distances(self.points[candidates], geometry, M).min()))


__all__ = ["COVER_SLACK", "REACH", "BodySpheres", "RawCloudDistance", "body_spheres", "crop",
           "crop_box"]
