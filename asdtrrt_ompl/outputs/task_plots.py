"""The arm with the pipe in the roadway at the task's key poses (the paper's Figs 15-16).

A 3-D matplotlib drawing per key pose: the scene primitives as wireframes (boxes: their 12
edges; cylinders and capsules: end circles and four generators; the roadway shell as its
outline only), the point cloud thinned (a bounded voxel sample of a large scan), and the
arm's bodies from the collision model drawn as the solids they are (cylinders, capsules,
the wrist ball, the gripper box, shaded by a fixed light) with the pipe held, or lying in
the bin before the grasp.  Axes in mm.

:func:`scene_outline` gives the same wireframes as polylines for other pictures (the
end-effector path, :func:`asdtrrt_ompl.outputs.plots.plot_ee_path_3d`).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pinocchio as pin

from asdtrrt_ompl.model.scene import GRASP_PIPE, SHELL_NAMES
from asdtrrt_ompl.outputs.cloud_sample import PICTURE_MAX_POINTS, voxel_sample
from asdtrrt_ompl.outputs.plots import agg_pyplot, save_png

#: Every n-th point of the cloud is drawn (and at most
#: :data:`~asdtrrt_ompl.outputs.cloud_sample.PICTURE_MAX_POINTS` of those, voxel-sampled).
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


def _draw_solid(ax, geometry, R: np.ndarray, t: np.ndarray, color) -> None:
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    world = [f @ R.T + t for f in _shape_faces(geometry)]
    ax.add_collection3d(Poly3DCollection([f * 1e3 for f in world],
                                         facecolors=_shaded(color, world, t),
                                         edgecolors="none", linewidths=0.0), autolim=False)


def picture_cloud(scene) -> np.ndarray:
    """The cloud's points a picture draws [m]: every :data:`CLOUD_STRIDE`-th, and of a
    large scan a voxel sample of those of at most
    :data:`~asdtrrt_ompl.outputs.cloud_sample.PICTURE_MAX_POINTS`."""
    pts = np.asarray(scene.points)
    return voxel_sample(pts[::CLOUD_STRIDE], PICTURE_MAX_POINTS).points if len(pts) else pts


def _draw_scene(ax, scene, pipe_attached: bool, cloud: np.ndarray | None = None) -> None:
    for seg in _roadway_outline(scene):
        ax.plot(*(seg * 1e3).T, color="0.6", lw=0.6)
    for o in scene.objects:
        if o.name in SHELL_NAMES:
            continue
        if o.name == GRASP_PIPE:
            if not pipe_attached:
                _draw_solid(ax, o.geometry, np.asarray(o.placement.rotation),
                            np.asarray(o.placement.translation), BODY_COLORS["pipe"])
            continue
        else:
            color, lw = ("0.35" if o.name == "vehicle" else "C0"), 0.6
        for seg in _object_lines(o):
            ax.plot(*(seg * 1e3).T, color=color, lw=lw)
    pts = picture_cloud(scene) if cloud is None else cloud
    if len(pts):
        p = pts * 1e3
        ax.scatter(p[:, 0], p[:, 1], p[:, 2], s=0.3, c="0.55", alpha=0.35, depthshade=False)


#: Direction the solids are lit from (world frame), and the darkest shade of a face.
LIGHT = np.array([0.35, -0.55, 0.76]) / np.linalg.norm([0.35, -0.55, 0.76])
AMBIENT = 0.45

#: Body colours (matplotlib colour names), as in the replay.
BODY_COLORS = {"column": "0.3", "outer_boom": "C2", "inner_boom": "#5bc85b",
               "wrist": "#1f6f1f", "gripper": "C3", "pipe": "C1"}


def scene_outline(scene, *, with_grasp_pipe: bool = True) -> list[np.ndarray]:
    """Wireframe polylines [m] of the roadway's outline and every obstacle but the shell."""
    lines = list(_roadway_outline(scene))
    for o in scene.objects:
        if o.name in SHELL_NAMES or (o.name == GRASP_PIPE and not with_grasp_pipe):
            continue
        lines += _object_lines(o)
    return lines


def _ring(r: float, z: float, n: int) -> np.ndarray:
    a = np.linspace(0.0, 2.0 * np.pi, n, endpoint=False)
    return np.c_[r * np.cos(a), r * np.sin(a), np.full(n, z)]


def _band(lo: np.ndarray, hi: np.ndarray) -> list[np.ndarray]:
    """Quads joining two rings of the same size."""
    n = len(lo)
    return [np.array([lo[i], lo[(i + 1) % n], hi[(i + 1) % n], hi[i]]) for i in range(n)]


def _shape_faces(geometry, n: int = 16) -> list[np.ndarray]:
    """Planar faces (local frame) approximating a coal primitive."""
    import coal

    if isinstance(geometry, coal.Box):
        h = np.asarray(geometry.halfSide)
        faces = []
        for axis in range(3):
            for sign in (-1.0, 1.0):
                u, v = [k for k in range(3) if k != axis]
                quad = []
                for du, dv in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
                    p = np.zeros(3)
                    p[axis], p[u], p[v] = sign * h[axis], du * h[u], dv * h[v]
                    quad.append(p)
                faces.append(np.array(quad))
        return faces
    if isinstance(geometry, coal.Sphere):
        return _cap_faces(geometry.radius, 0.0, -1.0, n) + _cap_faces(geometry.radius, 0.0,
                                                                     1.0, n)
    if isinstance(geometry, coal.Cylinder | coal.Capsule):
        r, hl = geometry.radius, geometry.halfLength
        faces = _band(_ring(r, -hl, n), _ring(r, hl, n))
        if isinstance(geometry, coal.Capsule):
            return faces + _cap_faces(r, -hl, -1.0, n) + _cap_faces(r, hl, 1.0, n)
        return faces + [_ring(r, -hl, n), _ring(r, hl, n)]
    return []


def _cap_faces(r: float, z0: float, sign: float, n: int, rings: int = 4) -> list[np.ndarray]:
    """A hemisphere of radius ``r`` on the plane z = z0, bulging towards ``sign`` z."""
    faces = []
    phis = np.linspace(0.0, 0.5 * np.pi, rings + 1)
    for k in range(rings):
        lo = _ring(r * np.cos(phis[k]), z0 + sign * r * np.sin(phis[k]), n)
        hi = _ring(r * np.cos(phis[k + 1]), z0 + sign * r * np.sin(phis[k + 1]), n)
        faces += _band(lo, hi)
    return faces


def _shaded(color, faces_world: list[np.ndarray], centre: np.ndarray) -> list:
    """One RGBA per face: the body colour times a Lambert term (normals point outwards)."""
    from matplotlib.colors import to_rgba

    base = np.array(to_rgba(color))
    out = []
    for f in faces_world:
        normal = np.cross(f[1] - f[0], f[2] - f[0])
        if np.linalg.norm(normal) < 1e-15 and len(f) > 3:
            normal = np.cross(f[2] - f[0], f[3] - f[0])
        norm = np.linalg.norm(normal)
        normal = normal / norm if norm > 0 else normal
        if np.dot(normal, f.mean(axis=0) - centre) < 0:
            normal = -normal
        k = AMBIENT + (1.0 - AMBIENT) * max(0.0, float(normal @ LIGHT))
        out.append((*(base[:3] * k), 1.0))
    return out


def arm_faces(robot, q: np.ndarray, pipe_attached: bool) -> tuple[list[np.ndarray], list]:
    """Faces [m, world] and their shaded colours of the arm's bodies at ``q``.

    The pipe is included when ``pipe_attached``.
    """
    model, cm = robot.model, robot.collision_model
    data, gdata = model.createData(), cm.createData()
    pin.forwardKinematics(model, data, np.asarray(q, dtype=float))
    pin.updateGeometryPlacements(model, data, cm, gdata)
    faces, colors = [], []
    for i, obj in enumerate(cm.geometryObjects):
        if obj.name == "pipe" and not pipe_attached:
            continue
        M = gdata.oMg[i]
        R, t = np.asarray(M.rotation), np.asarray(M.translation)
        world = [f @ R.T + t for f in _shape_faces(obj.geometry)]
        faces += world
        colors += _shaded(BODY_COLORS.get(obj.name, "0.5"), world, t)
    return faces, colors


def _draw_arm(ax, robot, q: np.ndarray, pipe_attached: bool) -> None:
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    faces, colors = arm_faces(robot, q, pipe_attached)
    # One collection: matplotlib sorts its faces by depth (the painter's algorithm), so
    # the bodies hide one another correctly.
    poly = Poly3DCollection([f * 1e3 for f in faces], facecolors=colors, edgecolors="none",
                            linewidths=0.0)
    ax.add_collection3d(poly, autolim=False)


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
    cloud = picture_cloud(world.scene)          # sampled once for every panel
    for k, (name, q, attached) in enumerate(poses):
        ax = fig.add_subplot(rows, cols, k + 1, projection="3d")
        _draw_scene(ax, world.scene, attached, cloud)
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
    return save_png(fig, out_png, dpi=110)


__all__ = ["BODY_COLORS", "arm_faces", "picture_cloud", "plot_key_poses", "scene_outline"]
