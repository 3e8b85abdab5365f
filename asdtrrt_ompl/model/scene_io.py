"""Export of the collision world to files, and its reconstruction from them alone.

:func:`export_scene` writes ``scene.json`` (the primitives) and ``scene_points.npy`` (the
cloud, metres) so that a third party can rebuild the same coal world;
:func:`load_exported_scene` does that rebuild.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from asdtrrt_ompl.errors import ProblemError
from asdtrrt_ompl.model.pointcloud import load_points
from asdtrrt_ompl.model.scene import Scene, SceneObject

SCENE_JSON = "scene.json"
SCENE_POINTS = "scene_points.npy"


def export_scene(scene: Scene, out_dir: str | Path) -> Path:
    """Write ``scene.json`` and ``scene_points.npy`` (metres) into ``out_dir``.

    ``scene.json`` is ``{"units": "m", "obstacles": [{"name", "type", "size", "xyz",
    "rpy"}], "point_cloud": {"file": "scene_points.npy", "resolution": R}}`` with box size
    the full extents, sphere ``[r]``, cylinder / capsule ``[r, length along local z]`` and
    ``rpy`` in radians about fixed x, y, z.  The pipe waiting in the bin is the obstacle
    named ``"grasp_pipe"``: remove it once the robot holds the pipe.

    Returns
    -------
    pathlib.Path
        The path of ``scene.json``.
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    doc = {"units": "m", "obstacles": [o.to_json() for o in scene.objects]}
    if len(scene.points):
        np.save(out / SCENE_POINTS, np.asarray(scene.points, dtype=float))
        doc["point_cloud"] = {"file": SCENE_POINTS, "resolution": scene.resolution}
    target = out / SCENE_JSON
    target.write_text(json.dumps(doc, indent=1) + "\n")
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
        doc = json.loads(path.read_text())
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
