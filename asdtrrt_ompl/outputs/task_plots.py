"""The arm with the pipe in the roadway at the task's key poses (the paper's Figs 15-16).

A 3-D matplotlib drawing per key pose: the scene primitives as wireframes (boxes: their 12
edges; cylinders and capsules: end circles and four generators; the roadway shell as its
outline only), the point cloud thinned, the arm's bodies from the collision model (booms
and column as thick lines scaled to their radius, the wrist as a ball, the gripper as a
box) and the pipe when it is held (or lying in the bin before the grasp).  Axes in mm.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pinocchio as pin

from asdtrrt_ompl.model.scene import GRASP_PIPE, SHELL_NAMES
from asdtrrt_ompl.outputs.plots import agg_pyplot, save_png

#: Every n-th point of the cloud is drawn.
CLOUD_STRIDE = 6


def _box_edges(half: np.ndarray, R: np.ndarray, t: np.ndarray) -> list[np.ndarray]:
    corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    world = (corners * half) @ R.T + t
    edges = []
    for i in range(8):
        for j in range(i + 1, 8):
            if np.sum(corners[i] != corners[j]) == 1:
                edges.append(world[[i, j]])
    return edges


def _cylinder_lines(r: float, length: float, R: np.ndarray, t: np.ndarray) -> list[np.ndarray]:
    ang = np.linspace(0, 2 * np.pi, 25)
    lines = []
    for z in (-0.5 * length, 0.5 * length):
        circ = np.c_[r * np.cos(ang), r * np.sin(ang), np.full_like(ang, z)]
        lines.append(circ @ R.T + t)
    for a in np.linspace(0, 2 * np.pi, 4, endpoint=False):
        seg = np.array([[r * np.cos(a), r * np.sin(a), -0.5 * length],
                        [r * np.cos(a), r * np.sin(a), 0.5 * length]])
        lines.append(seg @ R.T + t)
    return lines


def _object_lines(obj) -> list[np.ndarray]:
    R = np.asarray(obj.placement.rotation)
    t = np.asarray(obj.placement.translation)
    if obj.shape == "box":
        return _box_edges(0.5 * np.array(obj.size), R, t)
    if obj.shape == "sphere":
        return _cylinder_lines(obj.size[0], 0.0, R, t)[:1]
    return _cylinder_lines(obj.size[0], obj.size[1], R, t)


def _roadway_outline(scene) -> list[np.ndarray]:
    lo, hi = scene.bounds
    half = 0.5 * (hi - lo)
    return _box_edges(half, np.eye(3), lo + half)


def _draw_scene(ax, scene, pipe_attached: bool) -> None:
    for seg in _roadway_outline(scene):
        ax.plot(*(seg * 1e3).T, color="0.6", lw=0.6)
    for o in scene.objects:
        if o.name in SHELL_NAMES:
            continue
        if o.name == GRASP_PIPE:
            if pipe_attached:
                continue
            color, lw = "C1", 1.2
        else:
            color, lw = ("0.35" if o.name == "vehicle" else "C0"), 0.6
        for seg in _object_lines(o):
            ax.plot(*(seg * 1e3).T, color=color, lw=lw)
    pts = np.asarray(scene.points)
    if len(pts):
        p = pts[::CLOUD_STRIDE] * 1e3
        ax.scatter(p[:, 0], p[:, 1], p[:, 2], s=0.3, c="0.55", alpha=0.35, depthshade=False)


def _draw_arm(ax, robot, q: np.ndarray, pipe_attached: bool) -> None:
    model, cm = robot.model, robot.collision_model
    data, gdata = model.createData(), cm.createData()
    pin.forwardKinematics(model, data, np.asarray(q, dtype=float))
    pin.updateGeometryPlacements(model, data, cm, gdata)
    import coal

    for i, obj in enumerate(cm.geometryObjects):
        M = gdata.oMg[i]
        R, t = np.asarray(M.rotation), np.asarray(M.translation)
        g = obj.geometry
        if obj.name == "pipe":
            if not pipe_attached:
                continue
            color = "C1"
        elif obj.name == "gripper":
            color = "C3"
        else:
            color = "C2" if obj.name != "column" else "0.3"
        if isinstance(g, coal.Box):
            for seg in _box_edges(np.array(g.halfSide), R, t):
                ax.plot(*(seg * 1e3).T, color=color, lw=1.5)
        elif isinstance(g, coal.Sphere):
            ax.scatter(*(t * 1e3), s=60, color=color, depthshade=False)
        elif isinstance(g, coal.Cylinder | coal.Capsule):
            hl = g.halfLength
            ends = np.array([t - hl * R[:, 2], t + hl * R[:, 2]]) * 1e3
            ax.plot(*ends.T, color=color, lw=max(2.0, 40 * g.radius), solid_capstyle="round")


def plot_key_poses(world, poses: Sequence[tuple[str, np.ndarray, bool]], out_png, *,
                   path: np.ndarray | None = None, title: str | None = None) -> Path:
    """One 3-D panel per key pose: scene, point cloud, arm, gripper and pipe (Figs 15-16).

    Parameters
    ----------
    world : asdtrrt_ompl.collision.world.World (needs ``robot`` and ``scene``)
    poses : sequence of (name, q, pipe_attached)
    out_png : str or Path
    path : (n, 3) array, optional
        TCP path [m] drawn faintly in every panel.
    """
    plt = agg_pyplot()
    n = len(poses)
    cols = min(3, n)
    rows = (n + cols - 1) // cols
    fig = plt.figure(figsize=(5.2 * cols, 4.6 * rows), constrained_layout=True)
    lo, hi = world.scene.bounds
    for k, (name, q, attached) in enumerate(poses):
        ax = fig.add_subplot(rows, cols, k + 1, projection="3d")
        _draw_scene(ax, world.scene, attached)
        _draw_arm(ax, world.robot, q, attached)
        if path is not None:
            ax.plot(*(np.asarray(path) * 1e3).T, color="C4", lw=0.8, alpha=0.7)
        ax.set_xlim(lo[0] * 1e3, hi[0] * 1e3)
        ax.set_ylim(lo[1] * 1e3, hi[1] * 1e3)
        ax.set_zlim(lo[2] * 1e3, hi[2] * 1e3)
        ax.set_box_aspect(hi - lo)
        ax.view_init(elev=18, azim=-60)
        ax.set_title(f"{name} ({'pipe attached' if attached else 'free arm'})", fontsize=10)
        ax.set_xlabel("x [mm]", fontsize=7)
        ax.set_ylabel("y [mm]", fontsize=7)
        ax.set_zlabel("z [mm]", fontsize=7)
        ax.tick_params(labelsize=6)
    if title:
        fig.suptitle(title)
    try:
        return save_png(fig, out_png, dpi=110)
    finally:
        plt.close(fig)


__all__ = ["plot_key_poses"]
