"""MoveIt ``.scene`` files (the text format of MoveIt's planning-scene tools), read and checked.

The format is what ``PlanningScene::saveGeometryToStream`` writes and
``loadGeometryFromStream`` reads (metres, quaternions ``x y z w``)::

    scene name
    * object name
    x y z                  object pose           (current format only)
    qx qy qz qw
    N                      number of shapes
    box                    shape type, then its dimensions on the next line:
    lx ly lz               box full extents | cylinder radius length | sphere radius
    x y z                  shape pose in the object (current format: relative to the object's
    qx qy qz qw            pose; older format: in the scene's frame)
    r g b a                colour (0 0 0 0: none)
    M                      number of subframes   (current format only), then per subframe
    name / x y z / qx qy qz qw
    .                      end of the scene

Both layouts are read: the current one (MoveIt 1 since 1.1 and MoveIt 2: an object pose after
the ``*`` line, subframes after the shapes) and the older one (shapes only), told apart as
MoveIt does, by whether the line after the first ``*`` line holds more than one number.
:func:`asdtrrt_ompl.model.scene_io.moveit_scene_text` writes the current one.

Shapes: box, sphere and cylinder become obstacles; an object of exactly one cylinder and two
spheres of its radius at its ends is a capsule (how the export writes one, MoveIt having no
capsule).  Any other object with several shapes becomes one obstacle per shape, named
``name/0``, ``name/1``, ...  Meshes, cones and planes are refused.  Every error is one line
naming the file, the line and what was wrong.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from asdtrrt_ompl.errors import ProblemError, quoted
from asdtrrt_ompl.problem.fields import Fields, show
from asdtrrt_ompl.problem.roadway_rules import MAX_LENGTH_MM, centre_in_roadway
from asdtrrt_ompl.problem.units import MM
from asdtrrt_ompl.problem.user_names import name_fault

#: Largest ``.scene`` file read [bytes] (a scene of primitives is a few kB per object).
MAX_SCENE_BYTES = 8 * 2**20
#: How far a quaternion's norm may be from 1 before the file is refused (MoveIt does not
#: normalise it, so a wrong norm scales the shape).
QUATERNION_TOLERANCE = 1e-3

_DIMS = {"box": 3, "sphere": 1, "cylinder": 2}
_REFUSED = ("mesh", "cone", "plane", "octree")


@dataclass(frozen=True)
class SceneShape:
    """One primitive of a ``.scene`` object: ``kind``, ``dims`` [m] and world pose.

    ``rotation`` is the 3x3 rotation matrix (as a tuple of rows), ``xyz`` the position [m].
    """

    object_name: str
    kind: str
    dims: tuple[float, ...]
    xyz: tuple[float, float, float]
    rotation: tuple[tuple[float, ...], ...]
    line: int


@dataclass(frozen=True)
class SceneObstacle:
    """An obstacle read from a ``.scene`` file, in the scene's frame (SI).

    ``shape``/``size`` as :class:`asdtrrt_ompl.problem.roadway.Obstacle` (box full extents,
    sphere ``(r,)``, cylinder / capsule ``(r, length)``); ``rpy`` about fixed x, y, z.
    """

    name: str
    shape: str
    size: tuple[float, ...]
    xyz: tuple[float, float, float]
    rpy: tuple[float, float, float]
    line: int


def rotation_of_quaternion(q) -> np.ndarray:
    """3x3 rotation of a unit quaternion ``(x, y, z, w)``."""
    x, y, z, w = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def rpy_of_rotation(R: np.ndarray) -> tuple[float, float, float]:
    """Roll, pitch, yaw (R = Rz(yaw) Ry(pitch) Rx(roll)); at pitch +-90 deg yaw is 0."""
    sp = -float(R[2, 0])
    pitch = math.asin(max(-1.0, min(1.0, sp)))
    if abs(sp) > 1.0 - 1e-12:          # gimbal lock: roll and yaw turn about one axis
        return (math.atan2(sp * R[0, 1], R[1, 1]), pitch, 0.0)
    return (math.atan2(R[2, 1], R[2, 2]), pitch, math.atan2(R[1, 0], R[0, 0]))


class _Lines:
    """The file's lines with their numbers, blank lines skipped (MoveIt reads tokens)."""

    def __init__(self, text: str, file: str):
        self.file = file
        self.rows = [(i + 1, line.strip()) for i, line in enumerate(text.splitlines())]
        self.pos = 0
        self.last = 0

    def error(self, message: str, line: int | None = None) -> ProblemError:
        return ProblemError(f"{self.file}: line {line or self.last}: {message}")

    def next(self, what: str) -> str:
        while self.pos < len(self.rows) and not self.rows[self.pos][1]:
            self.pos += 1
        if self.pos >= len(self.rows):
            raise self.error(f"the file ends where {what} was expected (a scene ends with "
                             "a line '.')", self.rows[-1][0] if self.rows else 1)
        self.last, text = self.rows[self.pos]
        self.pos += 1
        return text

    def peek_after_star(self) -> str | None:
        """The first non-blank line after the first ``*`` line (for the format test)."""
        rows = [t for _, t in self.rows[self.pos:] if t]
        for i, t in enumerate(rows):
            if t.startswith("*"):
                return rows[i + 1] if i + 1 < len(rows) else None
        return None

    def numbers(self, what: str, count: int) -> tuple[float, ...]:
        text = self.next(what)
        parts = text.split()
        if len(parts) != count:
            raise self.error(f"expected {what} ({count} number{'s' * (count > 1)}), got "
                             f"{quoted(text)}")
        try:
            values = tuple(float(p) for p in parts)
        except ValueError:
            raise self.error(f"expected {what} as numbers, got {quoted(text)}") from None
        if not all(math.isfinite(v) for v in values):
            raise self.error(f"{what}: every number must be finite, got {quoted(text)}")
        return values

    def count(self, what: str) -> int:
        text = self.next(what)
        if not text.isdigit():
            raise self.error(f"expected {what} (a whole number), got {quoted(text)}")
        return int(text)

    def pose(self, what: str) -> tuple[np.ndarray, np.ndarray]:
        xyz = np.array(self.numbers(f"the {what} position (x y z)", 3))
        q = np.array(self.numbers(f"the {what} orientation (quaternion x y z w)", 4))
        norm = float(np.linalg.norm(q))
        if abs(norm - 1.0) > QUATERNION_TOLERANCE:
            raise self.error(f"the {what} quaternion has norm {norm:.6g}, not 1")
        return xyz, rotation_of_quaternion(q / norm)


def read_scene_shapes(path: str | Path) -> tuple[str, list[SceneShape]]:
    """``(scene name, shapes)`` of a ``.scene`` file, every shape posed in the scene's frame.

    Raises
    ------
    ProblemError
        One line naming the file, the line and what was wrong.
    """
    path = Path(path)
    try:
        size = path.stat().st_size
        if size > MAX_SCENE_BYTES:
            raise ProblemError(f"{path}: {size} bytes, more than a .scene file of primitives "
                               f"needs (at most {MAX_SCENE_BYTES // 2**20} MiB)")
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError:
        raise ProblemError(f"{path}: not a text file (a MoveIt .scene is text)") from None
    except OSError as exc:
        raise ProblemError(f"{path}: cannot read it: {exc.strerror or exc}") from None
    lines = _Lines(text, str(path))
    name = lines.next("the scene name")
    after = lines.peek_after_star()
    current = after is not None and len(after.split()) > 1
    shapes: list[SceneShape] = []
    while True:
        marker = lines.next("an object ('* name') or the end of the scene ('.')")
        if marker == ".":
            break
        if not marker.startswith("*"):
            raise lines.error(f"expected an object ('* name') or the end ('.'), got "
                              f"{quoted(marker)}")
        obj = marker[1:].strip()
        if not obj:
            raise lines.error("an object needs a name after '*'")
        fault = name_fault(obj)
        if fault is not None:
            raise lines.error(f"object name: {fault}")
        shown = quoted(obj)
        T_xyz, T_rot = (lines.pose(f"object {shown}") if current
                        else (np.zeros(3), np.eye(3)))
        for _ in range(lines.count(f"the number of shapes of object {shown}")):
            kind = lines.next(f"a shape type of object {shown}").lower()
            kind_line = lines.last
            if kind in _REFUSED:
                raise lines.error(f"object {shown}: {kind} shapes are not supported (box, "
                                  "sphere, cylinder; a capsule as a cylinder and two spheres)")
            if kind not in _DIMS:
                raise lines.error(f"object {shown}: unknown shape type {quoted(kind, 40)} (box, "
                                  "sphere, cylinder)")
            dims = lines.numbers(f"the {kind}'s dimensions", _DIMS[kind])
            if not all(d > 0 for d in dims):
                raise lines.error(f"object {shown}: a {kind}'s dimensions must be positive")
            s_xyz, s_rot = lines.pose(f"{kind} shape")
            lines.numbers("the colour (r g b a)", 4)
            world_rot = T_rot @ s_rot
            world_xyz = T_xyz + T_rot @ s_xyz
            shapes.append(SceneShape(obj, kind, dims, tuple(float(v) for v in world_xyz),
                                     tuple(tuple(float(v) for v in r) for r in world_rot),
                                     kind_line))
        if current:
            for _ in range(lines.count(f"the number of subframes of object {shown}")):
                lines.next("a subframe name")
                lines.pose("subframe")
    rest = [(n, t) for n, t in lines.rows[lines.pos:] if t]
    if rest:
        raise lines.error("text after the end of the scene ('.')", rest[0][0])
    return name, shapes


def _capsule(parts: list[SceneShape]) -> SceneObstacle | None:
    """The capsule a cylinder and two spheres of its radius at its ends make, else None."""
    kinds = sorted(p.kind for p in parts)
    if kinds != ["cylinder", "sphere", "sphere"]:
        return None
    cyl = next(p for p in parts if p.kind == "cylinder")
    r, length = cyl.dims
    R = np.array(cyl.rotation)
    centre = np.array(cyl.xyz)
    ends = sorted(float(np.dot(np.array(p.xyz) - centre, R[:, 2])) for p in parts
                  if p.kind == "sphere")
    tol = 1e-9 * max(1.0, length)
    for p in parts:
        if p.kind != "sphere":
            continue
        off = np.array(p.xyz) - centre
        if abs(p.dims[0] - r) > tol or np.linalg.norm(off - np.dot(off, R[:, 2]) * R[:, 2]) > tol:
            return None
    if abs(ends[0] + 0.5 * length) > tol or abs(ends[1] - 0.5 * length) > tol:
        return None
    return SceneObstacle(cyl.object_name, "capsule", (r, length), cyl.xyz,
                         rpy_of_rotation(R), cyl.line)


def read_moveit_scene(path: str | Path) -> tuple[str, list[SceneObstacle]]:
    """``(scene name, obstacles)`` of a ``.scene`` file (see the module docstring)."""
    name, shapes = read_scene_shapes(path)
    by_object: dict[str, list[SceneShape]] = {}
    for s in shapes:
        by_object.setdefault(s.object_name, []).append(s)
    out: list[SceneObstacle] = []
    for obj, parts in by_object.items():
        capsule = _capsule(parts) if len(parts) == 3 else None
        if capsule is not None:
            out.append(capsule)
            continue
        for k, s in enumerate(parts):
            label = obj if len(parts) == 1 else f"{obj}/{k}"
            out.append(SceneObstacle(label, s.kind, s.dims, s.xyz,
                                     rpy_of_rotation(np.array(s.rotation)), s.line))
    return name, out


#: Objects of a ``.scene`` the problem file makes itself (the roadway shell, the vehicle and
#: the pipe to be installed, named as :mod:`asdtrrt_ompl.model.scene` names them): an import
#: skips them, so a scene exported by ``export`` imports back into its own problem.
SCENE_OWN_NAMES = ("floor", "roof", "wall_neg_y", "wall_pos_y", "vehicle", "grasp_pipe",
                   "point_cloud")
#: What ``scene.moveit_scene.mode`` may say: ``add`` the imported obstacles to the file's
#: ``scene.obstacles``, or ``replace`` those by them.
MODES = ("add", "replace")


def import_obstacles(f: Fields, base_dir: Path, own: tuple, box, make) -> tuple:
    """The problem's obstacles with those of ``scene.moveit_scene`` added or in their place.

    ``f`` is the ``scene`` section; its ``moveit_scene`` is a file name (mode ``add``) or
    ``{file: NAME, mode: add | replace}``.  ``own`` are the file's own obstacles, ``box``
    the roadway ``(length, width, height, wall)`` [m] and ``make(name, shape, size, xyz,
    rpy)`` builds an obstacle.  An imported obstacle must lie in the roadway and be no
    longer than the file's limit; one named as the scene's own objects
    (:data:`SCENE_OWN_NAMES`) is skipped.

    Raises
    ------
    ProblemError
        One line naming the problem file's field, or the ``.scene`` file and its line.
    """
    raw = f.raw("moveit_scene")
    if isinstance(raw, str):
        path, mode = f.file_path("moveit_scene", base_dir), "add"
    else:
        sub = f.sub("moveit_scene")
        path = sub.file_path("file", base_dir)
        mode = sub.string("mode", "add", choices=MODES)
        sub.reject_unknown()
    _, read = read_moveit_scene(path)
    where = Fields({}, str(path))
    bound = MAX_LENGTH_MM * MM
    imported = []
    taken = {o.name for o in own} if mode == "add" else set()
    for o in read:
        if o.name in SCENE_OWN_NAMES:
            continue
        key = f"line {o.line}: object {show(o.name)}"
        if o.name in taken:
            raise where.error(key, "the name is used twice (in the .scene file, or by "
                                   "scene.obstacles of the problem with mode add)")
        taken.add(o.name)
        if max(o.size) > bound or max(abs(v) for v in o.xyz) > bound:
            raise where.error(key, f"sizes and positions must be within {MAX_LENGTH_MM:g} mm "
                                   "(the .scene file is in metres)")
        centre_in_roadway(where, key, o.xyz, box)
        imported.append(make(o.name, o.shape, o.size, o.xyz, o.rpy))
    return tuple(imported) if mode == "replace" else (*own, *imported)


__all__ = ["MAX_SCENE_BYTES", "MODES", "SCENE_OWN_NAMES", "SceneObstacle", "SceneShape",
           "import_obstacles", "read_moveit_scene", "read_scene_shapes", "rotation_of_quaternion",
           "rpy_of_rotation"]
