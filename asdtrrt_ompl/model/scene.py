"""The roadway collision world: its primitives and the coal world they and the cloud form.

World frame (paper §4.1): x along the roadway (0 .. length), y across it (−width/2 ..
width/2), z up from the floor (0 .. height).  Everything here is SI (m, rad).

The scene is made of

* the roadway shell: floor, roof and both side walls as boxes of ``wall_thickness`` lying
  just outside the free volume (the ends at x = 0 and x = length stay open: the roadway goes
  on);
* the vehicle body box;
* the problem's obstacles (bin, bracket, clutter);
* the pipe waiting in the bin, named ``"grasp_pipe"`` — an obstacle only until the arm picks
  it up (the collision checker drops it when the pipe is attached);
* a point cloud (generated or loaded by :mod:`asdtrrt_ompl.model.pointcloud`) turned into a
  ``coal.OcTree``.

:mod:`asdtrrt_ompl.model.scene_io` writes the whole world to files and rebuilds it from them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import coal
import numpy as np
import pinocchio as pin

from asdtrrt_ompl.errors import ProblemError, quoted
from asdtrrt_ompl.model.pointcloud import generate_point_cloud, load_points
from asdtrrt_ompl.problem.roadway import PipeSpec, SceneSpec
from asdtrrt_ompl.problem.roadway_rules import OCTREE_HALF_SPAN
from asdtrrt_ompl.problem.units import MM

GRASP_PIPE = "grasp_pipe"
SHELL_NAMES = ("floor", "roof", "wall_neg_y", "wall_pos_y")
VEHICLE = "vehicle"
RESERVED_NAMES = (*SHELL_NAMES, VEHICLE, GRASP_PIPE, "point_cloud")
SHAPES = ("box", "sphere", "cylinder", "capsule")
_SIZE_LEN = {"box": 3, "sphere": 1, "cylinder": 2, "capsule": 2}


# -- primitives ---------------------------------------------------------------------------
def _make_shape(shape: str, size: tuple[float, ...]) -> coal.CollisionGeometry:
    if shape == "box":
        return coal.Box(*size)
    if shape == "sphere":
        return coal.Sphere(size[0])
    if shape == "cylinder":
        return coal.Cylinder(size[0], size[1])
    return coal.Capsule(size[0], size[1])


@dataclass(frozen=True)
class SceneObject:
    """One primitive obstacle of the scene.

    Attributes
    ----------
    name : str
        Unique name (``"grasp_pipe"`` is the pipe waiting in the bin).
    shape : str
        ``box`` | ``sphere`` | ``cylinder`` | ``capsule``.
    size : tuple of float
        Box: full extents (lx, ly, lz); sphere: (r,); cylinder / capsule: (r, length along
        the local z axis) [m].
    xyz, rpy : tuple of float
        Pose in the world frame [m], roll-pitch-yaw about fixed x, y, z [rad].
    geometry : coal.CollisionGeometry
        The coal shape (built from ``shape`` and ``size``).
    placement : pinocchio.SE3
        World pose of the shape.
    """

    name: str
    shape: str
    size: tuple[float, ...]
    xyz: tuple[float, float, float]
    rpy: tuple[float, float, float] = (0.0, 0.0, 0.0)
    geometry: coal.CollisionGeometry = field(init=False, repr=False, compare=False)
    placement: pin.SE3 = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        if self.shape not in SHAPES:
            raise ValueError(f"obstacle {quoted(self.name)}: unknown shape {quoted(self.shape)} "
                             f"(use one of {', '.join(SHAPES)})")
        if len(self.size) != _SIZE_LEN[self.shape] or not all(
                math.isfinite(s) and s > 0 for s in self.size):
            raise ValueError(f"obstacle {quoted(self.name)}: a {self.shape} needs "
                             f"{_SIZE_LEN[self.shape]} positive sizes, got {list(self.size)}")
        object.__setattr__(self, "size", tuple(float(s) for s in self.size))
        object.__setattr__(self, "xyz", tuple(float(v) for v in self.xyz))
        object.__setattr__(self, "rpy", tuple(float(v) for v in self.rpy))
        object.__setattr__(self, "geometry", _make_shape(self.shape, self.size))
        rot = pin.rpy.rpyToMatrix(*self.rpy)
        object.__setattr__(self, "placement", pin.SE3(rot, np.array(self.xyz)))

    def to_json(self) -> dict:
        return {"name": self.name, "type": self.shape, "size": list(self.size),
                "xyz": list(self.xyz), "rpy": list(self.rpy)}

    def aabb(self) -> tuple[np.ndarray, np.ndarray]:
        """World axis-aligned bounding box (lo, hi) [m] of the shape."""
        rot = self.placement.rotation
        centre = np.array(self.xyz)
        if self.shape == "box":
            half = np.abs(rot) @ (0.5 * np.array(self.size))
        elif self.shape == "sphere":
            half = np.full(3, self.size[0])
        else:
            r, length = self.size
            # A segment along local z swept by a ball of radius r bounds both shapes.
            half = 0.5 * length * np.abs(rot[:, 2]) + r
        return centre - half, centre + half


@dataclass(frozen=True)
class Scene:
    """The collision world (see the module docstring).

    Attributes
    ----------
    objects : tuple of SceneObject
        All primitives, the grasp pipe included.
    points : numpy.ndarray
        N×3 point cloud [m] (read-only; empty when the scene has none).
    resolution : float
        OcTree leaf size [m] (0 when there is no point cloud).
    octree : coal.OcTree or None
        The point cloud as an OcTree.
    bounds : tuple of numpy.ndarray
        (lo, hi) of the roadway's free volume [m].
    """

    objects: tuple[SceneObject, ...]
    points: np.ndarray
    resolution: float
    octree: coal.OcTree | None = field(repr=False, compare=False)
    bounds: tuple[np.ndarray, np.ndarray] = field(repr=False, compare=False)

    @property
    def obstacles(self) -> tuple[SceneObject, ...]:
        """All primitive obstacles, the grasp pipe included (it is one until attached)."""
        return self.objects

    def names(self) -> list[str]:
        return [o.name for o in self.objects]

    def object(self, name: str) -> SceneObject:
        for o in self.objects:
            if o.name == name:
                return o
        raise KeyError(f"the scene has no object named {quoted(name)}")

    @classmethod
    def from_spec(cls, spec: SceneSpec, pipe: PipeSpec) -> Scene:
        """Build the scene of a problem file.

        Parameters
        ----------
        spec : SceneSpec
            The validated scene section.
        pipe : PipeSpec
            The pipe (its radius and length give the grasp pipe lying in the bin).

        Raises
        ------
        ProblemError
            An obstacle uses a reserved name, or the point-cloud file is unusable.
        """
        source = f"{spec.source}: " if spec.source else ""
        objects = list(_shell(spec))
        objects.append(SceneObject(VEHICLE, "box", spec.vehicle_size, spec.vehicle_xyz))
        for i, o in enumerate(spec.obstacles):
            if o.name in RESERVED_NAMES:
                raise ProblemError(f"{source}scene.obstacles[{i}].name: the name "
                                   f"{quoted(o.name)} is reserved for the scene itself "
                                   f"({', '.join(RESERVED_NAMES)})")
            objects.append(SceneObject(o.name, o.shape, o.size, o.xyz, o.rpy))
        objects.append(SceneObject(GRASP_PIPE, "cylinder", (pipe.radius, pipe.length),
                                   spec.grasp_pipe_xyz, spec.grasp_pipe_rpy))
        points = np.zeros((0, 3))
        resolution = 0.0
        if spec.point_cloud is not None:
            resolution = spec.point_cloud.resolution
            if spec.point_cloud.file is not None:
                try:
                    points = load_points(spec.point_cloud.file)
                except ProblemError as exc:       # name the problem file's field too
                    raise ProblemError(f"{source}scene.point_cloud.file: {exc}") from None
            else:
                points = generate_point_cloud(spec, spec.point_cloud)
            reach = octree_reach(points)
            if reach >= resolution * OCTREE_HALF_SPAN:
                raise ProblemError(
                    f"{source}scene.point_cloud.resolution: {resolution / MM:g} mm is too fine "
                    f"for the cloud, whose points reach {reach / MM:.6g} mm from the origin "
                    f"(an OcTree spans {OCTREE_HALF_SPAN} leaves either side and drops points "
                    f"beyond: use at least {reach / MM / OCTREE_HALF_SPAN:.3g} mm)")
        lo = np.array([0.0, -0.5 * spec.roadway_width, 0.0])
        hi = np.array([spec.roadway_length, 0.5 * spec.roadway_width, spec.roadway_height])
        return cls.build(objects, points, resolution, (lo, hi))

    @classmethod
    def build(cls, objects, points: np.ndarray, resolution: float,
              bounds: tuple[np.ndarray, np.ndarray] | None = None) -> Scene:
        """Assemble a scene from primitives and points [m] (the OcTree is built here)."""
        objects = tuple(objects)
        names = [o.name for o in objects]
        dup = next((n for n in names if names.count(n) > 1), None)
        if dup is not None:
            raise ValueError(f"scene object name {quoted(dup)} is used twice")
        points = np.array(points, dtype=float).reshape(-1, 3)
        points.setflags(write=False)
        octree = None
        if len(points):
            if not resolution > 0:
                raise ValueError(f"point-cloud resolution must be positive, got {resolution}")
            if octree_reach(points) >= resolution * OCTREE_HALF_SPAN:
                raise ProblemError(f"point cloud: points reach {octree_reach(points):.6g} m "
                                   f"from the origin, beyond what an OcTree of leaf size "
                                   f"{resolution:g} m holds ({OCTREE_HALF_SPAN} leaves either "
                                   "side)")
            octree = coal.makeOctree(np.ascontiguousarray(points), float(resolution))
        if bounds is None:
            boxes = [o.aabb() for o in objects]
            lo = np.min([b[0] for b in boxes], axis=0) if boxes else np.zeros(3)
            hi = np.max([b[1] for b in boxes], axis=0) if boxes else np.zeros(3)
            bounds = (lo, hi)
        return cls(objects=objects, points=points, resolution=float(resolution),
                   octree=octree, bounds=(np.asarray(bounds[0]), np.asarray(bounds[1])))


def octree_reach(points: np.ndarray) -> float:
    """Largest coordinate magnitude of the points [m] (0 for none).

    coal's OcTree (octomap, 16 levels) holds points within ``resolution * 2**15`` of the
    origin on every axis and silently drops the others: a cloud must be checked against it.
    """
    return float(np.max(np.abs(points))) if len(points) else 0.0


def _shell(spec: SceneSpec):
    """Floor, roof and side walls: boxes lying just outside the free volume."""
    L, W, H, t = (spec.roadway_length, spec.roadway_width, spec.roadway_height,
                  spec.wall_thickness)
    # Floor and roof span the walls' thickness too, so the corners are closed.
    yield SceneObject("floor", "box", (L, W + 2 * t, t), (0.5 * L, 0.0, -0.5 * t))
    yield SceneObject("roof", "box", (L, W + 2 * t, t), (0.5 * L, 0.0, H + 0.5 * t))
    yield SceneObject("wall_neg_y", "box", (L, t, H), (0.5 * L, -0.5 * (W + t), 0.5 * H))
    yield SceneObject("wall_pos_y", "box", (L, t, H), (0.5 * L, 0.5 * (W + t), 0.5 * H))
