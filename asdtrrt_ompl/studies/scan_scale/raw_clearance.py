"""Exact distances from the arm's and the pipe's bodies to the raw points of a scan.

The planner sees the scan as an OcTree (and, after voxel downsampling, as its occupied
voxels); this module measures against the points themselves, with nothing of the checker:
the raw points near the trajectory (a box around every body's bounding sphere at every
sample, plus :data:`REACH`) go into a KD-tree, and at each configuration each body's exact
distance to the points within its bounding sphere plus :data:`REACH` is taken with the
closed-form point-to-shape distances of :func:`asdtrrt_ompl.collision.shapes.point_distances`
(boxes, spheres, cylinders, capsules).  A body with no point that near is at least
:data:`REACH` away (the value reported is :data:`REACH`).
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from scipy.spatial import cKDTree

from asdtrrt_ompl.collision.shapes import local_aabb, point_distances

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


class RawCloudDistance:
    """Exact body-to-point distances against a set of raw points [m] (module docstring)."""

    def __init__(self, robot, points: np.ndarray, reach: float = REACH):
        self.robot = robot
        self.points = np.asarray(points, dtype=float).reshape(-1, 3)
        self.reach = float(reach)
        self.tree = cKDTree(self.points) if len(self.points) else None
        self._data = robot.model.createData()
        self._gdata = robot.collision_model.createData()

    def distances(self, q: np.ndarray, attached: bool) -> dict[str, float]:
        """Each body's distance [m] to the points at ``q`` (at most :attr:`reach`)."""
        robot = self.robot
        pin.forwardKinematics(robot.model, self._data, np.asarray(q, dtype=float))
        pin.updateGeometryPlacements(robot.model, self._data, robot.collision_model,
                                     self._gdata)
        out = {}
        for gid, o in _bodies(robot, attached):
            M = self._gdata.oMg[gid]
            lo, hi = local_aabb(o.geometry)
            centre = M.act(0.5 * (lo + hi))
            radius = 0.5 * float(np.linalg.norm(hi - lo))
            near = [] if self.tree is None else self.tree.query_ball_point(
                centre, radius + self.reach)
            d = self.reach
            if near:
                d = min(d, float(point_distances(self.points[near], o.geometry, M).min()))
            out[o.name] = d
        return out


__all__ = ["REACH", "BodySpheres", "RawCloudDistance", "body_spheres", "crop", "crop_box"]
