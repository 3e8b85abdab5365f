"""Closed-form geometry of coal's primitive shapes for the cheap distance bounds.

Local bounding boxes, exact point-to-shape distances (box, sphere, capsule, cylinder; any
other shape through its local AABB, which contains it, so the value stays a lower bound) and
the sphere covers that stand in for a robot body: a set of balls whose union contains it.
"""

from __future__ import annotations

import math

import coal
import numpy as np
import pinocchio as pin

#: Slack [m] allowed between a body and the chain of spheres that bounds it for the
#: point-cloud distance (smaller = more spheres, tighter bound, slower).
SPHERE_COVER_SLACK = 0.005

#: Longest cell edge [m] of the sphere cover of a box body (the gripper).
BOX_CELL = 0.08


def local_aabb(shape: coal.CollisionGeometry) -> tuple[np.ndarray, np.ndarray]:
    """Corners (lo, hi) of the shape's bounding box in its own frame."""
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


def point_distances(P: np.ndarray, shape: coal.CollisionGeometry, M: pin.SE3) -> np.ndarray:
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
        lo, hi = local_aabb(shape)
        X = X - 0.5 * (lo + hi)
        h = 0.5 * (hi - lo)
    E = np.maximum(np.abs(X) - h, 0.0)
    return np.maximum(np.sqrt(np.einsum("ij,ij->i", E, E)) - r, 0.0)


def sphere_cover(shape: coal.CollisionGeometry, slack: float):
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
    lo, hi = local_aabb(shape)
    # A box: a grid of cells no longer than BOX_CELL, each in the ball through its corners
    # (slack below ~0.37 BOX_CELL beyond a face).
    ext = hi - lo
    counts = np.maximum(1, np.ceil(ext / BOX_CELL)).astype(int)
    cell = ext / counts
    axes = [lo[i] + cell[i] * (np.arange(counts[i]) + 0.5) for i in range(3)]
    grid = np.stack(np.meshgrid(*axes, indexing="ij"), -1).reshape(-1, 3)
    return grid, np.full(len(grid), 0.5 * float(np.linalg.norm(cell)))


def cover_slack(shape: coal.CollisionGeometry, radii: np.ndarray) -> float:
    """How far [m] (about) a sphere cover reaches beyond its shape (a tuning figure only)."""
    if isinstance(shape, coal.Sphere):
        return 0.0
    if isinstance(shape, coal.Cylinder | coal.Capsule):
        return float(radii.max()) - shape.radius
    lo, hi = local_aabb(shape)
    cell = (hi - lo) / np.maximum(1, np.ceil((hi - lo) / BOX_CELL))
    return float(radii.max()) - 0.5 * float(cell.min())


__all__ = ["BOX_CELL", "SPHERE_COVER_SLACK", "cover_slack", "local_aabb", "point_distances",
           "sphere_cover"]
