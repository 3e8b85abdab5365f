"""Export of the collision world to files, and its reconstruction from them alone.

:func:`export_scene` writes ``scene.json`` (the primitives), ``scene_points.npy`` (the
cloud, metres, float64: the exact points), ``scene_points.pcd`` (the same cloud for
ROS / PCL, float32), ``scene_points.bt`` (the same cloud as an OctoMap for MoveIt's
occupancy map) and ``scene.scene`` (every primitive as a MoveIt ``.scene`` file,
:func:`moveit_scene_text`) so that a third party can rebuild the same coal world;
:func:`load_exported_scene` does that rebuild.  Given the robot, ``scene.json`` also says
which object attaches to the gripper at the grasp (:func:`attach_entry`).
"""

from __future__ import annotations

import io
import json
from pathlib import Path

import numpy as np

from asdtrrt_ompl.errors import ProblemError
from asdtrrt_ompl.files import write_atomic
from asdtrrt_ompl.model.octomap_io import write_octomap
from asdtrrt_ompl.model.pointcloud import load_points
from asdtrrt_ompl.model.scene import GRASP_PIPE, Scene, SceneObject
from asdtrrt_ompl.model.scene_classes import class_rgba

SCENE_JSON = "scene.json"
SCENE_POINTS = "scene_points.npy"
SCENE_PCD = "scene_points.pcd"
SCENE_OCTOMAP = "scene_points.bt"
SCENE_MOVEIT = "scene.scene"
PIPE_URDF = "pipe.urdf"


def pcd_text(points: np.ndarray) -> str:
    """The cloud as an ASCII PCD v0.7 file (fields x y z, float32, metres, unorganised)."""
    pts = np.asarray(points, dtype=np.float32).reshape(-1, 3)
    n = len(pts)
    header = ("# .PCD v0.7 - Point Cloud Data file format\n"
              "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
              f"WIDTH {n}\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS {n}\nDATA ascii\n")
    # %.9g writes every float32 so that it reads back to the same float32.
    body = "".join(f"{x:.9g} {y:.9g} {z:.9g}\n" for x, y, z in pts.tolist())
    return header + body


def _f(x: float) -> str:
    # repr round-trips a double exactly (+ 0.0 turns -0.0 into 0.0).
    return repr(float(x) + 0.0)


def _pose_lines(xyz, rotation) -> list[str]:
    import pinocchio as pin

    q = pin.Quaternion(np.asarray(rotation, dtype=float))
    q.normalize()
    return [" ".join(_f(v) for v in xyz), " ".join(_f(v) for v in (q.x, q.y, q.z, q.w))]


def moveit_scene_text(scene: Scene, name: str = "roadway") -> str:
    """Every primitive of ``scene`` as a MoveIt ``.scene`` file (metres), current format.

    One object per primitive, named as in ``scene.json``, its pose the primitive's and its
    shapes posed in it; the colour is its class's (:mod:`asdtrrt_ompl.model.scene_classes`).
    MoveIt has no capsule: a capsule is written as its cylinder and a sphere at each end (the
    same point set; :func:`asdtrrt_ompl.problem.moveit_scene.read_moveit_scene` reads the
    three back as one capsule).  The point cloud is not in it (MoveIt keeps an OcTree apart:
    ``scene_points.pcd``).  The format is described in :mod:`asdtrrt_ompl.problem.moveit_scene`.
    """
    identity = _pose_lines((0.0, 0.0, 0.0), np.eye(3))
    lines = [name]
    for o in scene.objects:
        colour = " ".join(_f(c) for c in class_rgba(o.name))
        lines += [f"* {o.name}", *_pose_lines(o.xyz, o.placement.rotation)]
        if o.shape == "capsule":
            r, length = o.size
            lines += ["3", "cylinder", f"{_f(r)} {_f(length)}", *identity, colour]
            for z in (-0.5 * length, 0.5 * length):
                lines += ["sphere", _f(r), *_pose_lines((0.0, 0.0, z), np.eye(3)), colour]
        else:
            lines += ["1", o.shape, " ".join(_f(v) for v in o.size), *identity, colour]
        lines.append("0")                       # no subframes
    lines.append(".")
    return "\n".join(lines) + "\n"


def attach_entry(robot, *, attach_at: str = "c1", detach_at: str = "e") -> dict:
    """The ``attach`` entry of ``scene.json``: the grasp pipe becomes part of the gripper.

    ``pose_in_link`` places the object's own frame (the frame of its ``scene.json``
    obstacle entry and of ``pipe.urdf``'s link: origin at the centre, z = pipe axis) in
    ``link``; at the grasp ``link``'s world pose times ``pose_in_link`` is the obstacle's
    pose.  ``touch_links`` are the bodies the project never checks against the held pipe
    (MoveIt's ``AttachedCollisionObject.touch_links``).
    """
    import pinocchio as pin

    from asdtrrt_ompl.model.moveit import pipe_touch_links
    from asdtrrt_ompl.model.urdf import pipe_grasp_placement

    T = pipe_grasp_placement(robot)
    pipe = robot.pipe
    urdf_arm = robot.spec.urdf
    return {"object": GRASP_PIPE,
            "link": "gripper" if urdf_arm is None else urdf_arm.grasp_frame,
            "pose_in_link": {"xyz": [float(v) + 0.0 for v in T[:3, 3]],
                             "rpy": [float(v) + 0.0
                                     for v in pin.rpy.matrixToRpy(T[:3, :3])]},
            "touch_links": pipe_touch_links(robot) if urdf_arm is None
            else robot.pipe_touch_links(),
            "attach_at_key_pose": attach_at, "detach_at_key_pose": detach_at,
            "urdf": PIPE_URDF, "mass_kg": pipe.mass,
            "shape": {"type": "cylinder", "size": [pipe.radius, pipe.length]}}


def export_scene(scene: Scene, out_dir: str | Path, *, attach: dict | None = None) -> Path:
    """Write ``scene.json``, ``scene.scene``, ``scene_points.npy``, ``scene_points.pcd`` and
    ``scene_points.bt`` (the cloud as an OctoMap, :mod:`asdtrrt_ompl.model.octomap_io`)
    into ``out_dir`` (the cloud's files only when the scene has one).

    ``scene.json`` is ``{"units": "m", "frame": "world", "obstacles": [{"name", "type",
    "size", "xyz", "rpy"}], "point_cloud": {"file": "scene_points.npy", "resolution": R},
    "point_cloud_pcd": {"file": "scene_points.pcd", ...}, "point_cloud_octomap": {"file":
    "scene_points.bt", "resolution": R, "frame": "world"}}`` with box size the full extents,
    sphere ``[r]``, cylinder / capsule ``[r, length along local z]`` and ``rpy`` in radians
    about fixed x, y, z.  The pipe waiting in the bin is the obstacle named
    ``"grasp_pipe"``: it stops being an obstacle once the robot holds the pipe.  With
    ``attach`` (:func:`attach_entry`) the file has that entry under ``"attach"`` and the
    grasp pipe's obstacle entry says ``"attaches_at_grasp": true``.

    Returns
    -------
    pathlib.Path
        The path of ``scene.json``.
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    obstacles = []
    for o in scene.objects:
        entry = o.to_json()
        if attach is not None and o.name == attach["object"]:
            entry["attaches_at_grasp"] = True
        obstacles.append(entry)
    doc = {"units": "m", "frame": "world", "obstacles": obstacles}
    if len(scene.points):
        pts = np.asarray(scene.points, dtype=float)
        buf = io.BytesIO()
        np.save(buf, pts)
        write_atomic(out / SCENE_POINTS, buf.getvalue())
        write_atomic(out / SCENE_PCD, pcd_text(pts))
        doc["point_cloud"] = {"file": SCENE_POINTS, "resolution": scene.resolution}
        doc["point_cloud_pcd"] = {"file": SCENE_PCD, "fields": "x y z", "type": "float32",
                                  "frame": "world"}
        write_octomap(out / SCENE_OCTOMAP, pts, scene.resolution)
        doc["point_cloud_octomap"] = {"file": SCENE_OCTOMAP, "resolution": scene.resolution,
                                      "frame": "world"}
    if attach is not None:
        doc["attach"] = attach
    write_atomic(out / SCENE_MOVEIT, moveit_scene_text(scene))
    target = out / SCENE_JSON
    write_atomic(target, json.dumps(doc, indent=1) + "\n")
    return target


def load_exported_scene(directory: str | Path) -> Scene:
    """Rebuild the collision world from ``scene.json`` (+ its points file) alone.

    Raises
    ------
    ProblemError
        One line naming the file when it is missing or malformed.
    """
    directory = Path(directory)
    path = directory / SCENE_JSON if directory.is_dir() else directory
    if not path.is_file():
        raise ProblemError(f"{path}: scene file not found")
    try:
        doc = json.loads(path.read_text(encoding="utf-8"))
    except json.JSONDecodeError as exc:
        raise ProblemError(f"{path}: not valid JSON: {exc}") from None
    if not isinstance(doc, dict) or doc.get("units") != "m":
        raise ProblemError(f"{path}: expected an object with \"units\": \"m\"")
    objects = []
    for k, o in enumerate(doc.get("obstacles", [])):
        try:
            objects.append(SceneObject(str(o["name"]), str(o["type"]),
                                       tuple(float(v) for v in o["size"]),
                                       tuple(float(v) for v in o["xyz"]),
                                       tuple(float(v) for v in o.get("rpy", (0, 0, 0)))))
        except (KeyError, TypeError, ValueError) as exc:
            raise ProblemError(f"{path}: obstacles[{k}]: {exc}") from None
    points, resolution = np.zeros((0, 3)), 0.0
    cloud = doc.get("point_cloud")
    if cloud is not None:
        try:
            resolution = float(cloud["resolution"])
            points = load_points(path.parent / cloud["file"], scale=1.0)
        except (KeyError, TypeError, ValueError) as exc:
            if isinstance(exc, ProblemError):
                raise
            raise ProblemError(f"{path}: point_cloud: {exc}") from None
        if not resolution > 0:
            raise ProblemError(f"{path}: point_cloud.resolution must be positive")
    return Scene.build(objects, points, resolution)
