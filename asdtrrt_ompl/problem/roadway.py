"""The roadway problem file: validated once, here, into frozen SI dataclasses.

The file is written in the paper's units (mm, degrees); everything returned here is SI
(m, rad, s, kg).  Each error is one line naming the file, the field and what was wrong.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from asdtrrt_ompl.errors import ProblemError
from asdtrrt_ompl.problem.fields import Fields, read_yaml

MM = 1e-3
DEG = math.pi / 180.0

JOINT_TYPES = ("revolute", "prismatic")
OBSTACLE_TYPES = ("box", "sphere", "cylinder", "capsule")
_OBSTACLE_SIZE_LEN = {"box": 3, "sphere": 1, "cylinder": 2, "capsule": 2}


@dataclass(frozen=True)
class DHRow:
    """One modified (Craig) DH row: alpha_{i-1} [rad], a_{i-1} [m], d_i [m], theta_i [rad].

    For a revolute joint ``theta`` is the offset added to the joint value; for a prismatic
    joint ``d`` is.
    """

    alpha: float
    a: float
    d: float
    theta: float
    joint_type: str


@dataclass(frozen=True)
class JointSpec:
    """Limits of one joint, SI (rad or m; rad/s or m/s; rad/s^2 or m/s^2), unloaded."""

    name: str
    joint_type: str
    lower: float
    upper: float
    max_velocity: float
    max_acceleration: float


@dataclass(frozen=True)
class ArmGeometry:
    """Collision bodies of the arm [m] (see ``problems/roadway.yaml`` for the layout)."""

    column_radius: float
    outer_boom_radius: float
    outer_boom_length: float
    inner_boom_radius: float
    inner_boom_length: float
    inner_boom_gap: float
    wrist_radius: float
    gripper_size: tuple[float, float, float]
    tcp_offset: float


@dataclass(frozen=True)
class RobotSpec:
    name: str
    mount_xyz: tuple[float, float, float]
    mount_rpy: tuple[float, float, float]
    dh: tuple[DHRow, ...]
    joints: tuple[JointSpec, ...]
    geometry: ArmGeometry
    payload_capacity: float

    @property
    def lower(self) -> np.ndarray:
        return np.array([j.lower for j in self.joints])

    @property
    def upper(self) -> np.ndarray:
        return np.array([j.upper for j in self.joints])

    @property
    def max_velocity(self) -> np.ndarray:
        return np.array([j.max_velocity for j in self.joints])

    @property
    def max_acceleration(self) -> np.ndarray:
        return np.array([j.max_acceleration for j in self.joints])


@dataclass(frozen=True)
class PipeSpec:
    length: float
    outer_diameter: float
    wall_thickness: float
    mass: float

    @property
    def radius(self) -> float:
        return 0.5 * self.outer_diameter


@dataclass(frozen=True)
class Obstacle:
    """A primitive: box size = full extents; sphere (r,); cylinder/capsule (r, length)."""

    name: str
    shape: str
    size: tuple[float, ...]
    xyz: tuple[float, float, float]
    rpy: tuple[float, float, float]


@dataclass(frozen=True)
class PointCloudSpec:
    """Either a file of points (mm) or a generated LiDAR-like scan."""

    resolution: float
    file: Path | None = None
    count: int = 0
    seed: int = 0
    roughness: float = 0.0
    bulge_xyz: tuple[float, float, float] | None = None
    bulge_radius: float = 0.0


@dataclass(frozen=True)
class SceneSpec:
    roadway_length: float
    roadway_width: float
    roadway_height: float
    wall_thickness: float
    vehicle_xyz: tuple[float, float, float]
    vehicle_size: tuple[float, float, float]
    obstacles: tuple[Obstacle, ...]
    grasp_pipe_xyz: tuple[float, float, float]
    grasp_pipe_rpy: tuple[float, float, float]
    point_cloud: PointCloudSpec | None


@dataclass(frozen=True)
class KeyPose:
    """A task key pose: a TCP pose (xyz [m], rpy [rad]) or joint values (rad / m)."""

    name: str
    tcp_xyz: tuple[float, float, float] | None = None
    tcp_rpy: tuple[float, float, float] | None = None
    joints: tuple[float, ...] | None = None


@dataclass(frozen=True)
class TaskSpec:
    key_poses: dict[str, KeyPose]
    carry_axis: tuple[float, float, float]


@dataclass(frozen=True)
class BenchmarkSpec:
    runs: int
    time_limit: float
    initial_step: float          # m (of end-effector travel, paper's 100 mm)
    max_iterations: int
    quick_runs: int
    quick_time_limit: float


@dataclass(frozen=True)
class Problem:
    name: str
    file: Path
    robot: RobotSpec
    pipe: PipeSpec
    scene: SceneSpec
    task: TaskSpec
    benchmark: BenchmarkSpec
    extras: dict = field(default_factory=dict)


def to_display_units(robot: RobotSpec, q) -> np.ndarray:
    """Joint values in the file's units: degrees for revolute joints, mm for prismatic."""
    scale = np.array([1 / DEG if j.joint_type == "revolute" else 1 / MM for j in robot.joints])
    return np.asarray(q, dtype=float) * scale


# -- loading ------------------------------------------------------------------------------
def load_problem(path: str | Path) -> Problem:
    """Read and validate a roadway problem file.

    Raises
    ------
    ProblemError
        One line naming the file, the field and what was wrong.
    """
    top, base_dir = read_yaml(path)
    name = top.string("name")
    robot = _robot(top.sub("robot"))
    pipe = _pipe(top.sub("pipe"))
    scene = _scene(top.sub("scene"), base_dir)
    task = _task(top.sub("task"), len(robot.joints), robot)
    bench = _benchmark(top.sub("benchmark"))
    top.reject_unknown()
    return Problem(name=name, file=Path(path).resolve(), robot=robot, pipe=pipe,
                   scene=scene, task=task, benchmark=bench)


def _xyz(f: Fields, key: str, default=...) -> tuple[float, float, float]:
    v = f.vector(key, 3, default)
    return tuple(x * MM for x in v)


def _rpy(f: Fields, key: str) -> tuple[float, float, float]:
    return tuple(x * DEG for x in f.vector(key, 3, [0, 0, 0]))


def _robot(f: Fields) -> RobotSpec:
    name = f.string("name")
    mount = f.sub("mount")
    mount_xyz, mount_rpy = _xyz(mount, "xyz"), _rpy(mount, "rpy")
    mount.reject_unknown()
    rows = f.items("dh")
    if len(rows) != 6:
        raise f.error("dh", f"expected 6 rows (links 1-6), got {len(rows)}")
    dh = []
    for r in rows:
        kind = r.string("type", choices=JOINT_TYPES)
        dh.append(DHRow(alpha=r.number("alpha") * DEG, a=r.number("a") * MM,
                        d=r.number("d") * MM, theta=r.number("theta") * DEG, joint_type=kind))
        r.reject_unknown()
    jrows = f.items("joints")
    if len(jrows) != len(dh):
        raise f.error("joints", f"expected {len(dh)} joints (one per DH row), got {len(jrows)}")
    joints = []
    for row, j in zip(dh, jrows, strict=True):
        scale = DEG if row.joint_type == "revolute" else MM
        lower, upper = j.number("lower") * scale, j.number("upper") * scale
        if lower >= upper:
            raise j.error("lower", f"lower limit {j.raw('lower')} is not below upper "
                                   f"limit {j.raw('upper')} (limits reversed?)")
        joints.append(JointSpec(name=j.string("name"), joint_type=row.joint_type,
                                lower=lower, upper=upper,
                                max_velocity=j.number("max_velocity", positive=True) * scale,
                                max_acceleration=j.number("max_acceleration",
                                                          positive=True) * scale))
        j.reject_unknown()
    names = [j.name for j in joints]
    if len(set(names)) != len(names):
        raise f.error("joints", f"joint names must be unique, got {names}")
    g = f.sub("geometry")
    geometry = ArmGeometry(
        column_radius=g.number("column_radius", positive=True) * MM,
        outer_boom_radius=g.number("outer_boom_radius", positive=True) * MM,
        outer_boom_length=g.number("outer_boom_length", positive=True) * MM,
        inner_boom_radius=g.number("inner_boom_radius", positive=True) * MM,
        inner_boom_length=g.number("inner_boom_length", positive=True) * MM,
        inner_boom_gap=g.number("inner_boom_gap", minimum=0) * MM,
        wrist_radius=g.number("wrist_radius", positive=True) * MM,
        gripper_size=tuple(x * MM for x in g.vector("gripper_size", 3, positive=True)),
        tcp_offset=g.number("tcp_offset", positive=True) * MM,
    )
    g.reject_unknown()
    capacity = f.number("payload_capacity", positive=True)
    f.reject_unknown()
    return RobotSpec(name=name, mount_xyz=mount_xyz, mount_rpy=mount_rpy, dh=tuple(dh),
                     joints=tuple(joints), geometry=geometry, payload_capacity=capacity)


def _pipe(f: Fields) -> PipeSpec:
    pipe = PipeSpec(length=f.number("length", positive=True) * MM,
                    outer_diameter=f.number("outer_diameter", positive=True) * MM,
                    wall_thickness=f.number("wall_thickness", positive=True) * MM,
                    mass=f.number("mass", minimum=0))
    if 2 * pipe.wall_thickness >= pipe.outer_diameter:
        raise f.error("wall_thickness", "twice the wall thickness must be below the outer "
                                        "diameter")
    f.reject_unknown()
    return pipe


def _obstacle(f: Fields) -> Obstacle:
    shape = f.string("type", choices=OBSTACLE_TYPES)
    size = f.vector("size", _OBSTACLE_SIZE_LEN[shape], positive=True)
    obstacle = Obstacle(name=f.string("name"), shape=shape, size=tuple(s * MM for s in size),
                        xyz=_xyz(f, "xyz"), rpy=_rpy(f, "rpy"))
    f.reject_unknown()
    return obstacle


def _scene(f: Fields, base_dir: Path) -> SceneSpec:
    road = f.sub("roadway")
    length = road.number("length", positive=True) * MM
    width = road.number("width", positive=True) * MM
    height = road.number("height", positive=True) * MM
    wall = road.number("wall_thickness", positive=True) * MM
    road.reject_unknown()
    veh = f.sub("vehicle")
    vehicle_xyz = _xyz(veh, "xyz")
    vehicle_size = tuple(x * MM for x in veh.vector("size", 3, positive=True))
    veh.reject_unknown()
    obstacles = tuple(_obstacle(o) for o in f.items("obstacles", []))
    names = [o.name for o in obstacles]
    dup = next((n for n in names if names.count(n) > 1), None)
    if dup is not None:
        raise f.error("obstacles", f"obstacle name {dup!r} is used twice")
    gp = f.sub("grasp_pipe")
    grasp_xyz, grasp_rpy = _xyz(gp, "xyz"), _rpy(gp, "rpy")
    gp.reject_unknown()
    cloud = None
    if f.has("point_cloud") and f.raw("point_cloud") is not None:
        pc = f.sub("point_cloud")
        resolution = pc.number("resolution", positive=True) * MM
        file = pc.file_path("file", base_dir, None)
        if file is not None:
            if file.suffix.lower() not in (".npy", ".csv", ".ply"):
                raise pc.error("file", f"unsupported point file type {file.suffix!r} "
                                       "(use .npy, .csv or .ply)")
            cloud = PointCloudSpec(resolution=resolution, file=file)
        else:
            bulge_xyz, bulge_r = None, 0.0
            if pc.has("bulge"):
                b = pc.sub("bulge")
                bulge_xyz, bulge_r = _xyz(b, "xyz"), b.number("radius", positive=True) * MM
                b.reject_unknown()
            cloud = PointCloudSpec(resolution=resolution,
                                   count=pc.number("count", minimum=1, integer=True),
                                   seed=pc.number("seed", minimum=0, integer=True),
                                   roughness=pc.number("roughness", 0.0, minimum=0) * MM,
                                   bulge_xyz=bulge_xyz, bulge_radius=bulge_r)
        pc.reject_unknown()
    f.reject_unknown()
    return SceneSpec(roadway_length=length, roadway_width=width, roadway_height=height,
                     wall_thickness=wall, vehicle_xyz=vehicle_xyz, vehicle_size=vehicle_size,
                     obstacles=obstacles, grasp_pipe_xyz=grasp_xyz, grasp_pipe_rpy=grasp_rpy,
                     point_cloud=cloud)


REQUIRED_KEY_POSES = ("home", "a1", "c1", "d", "e")


def _task(f: Fields, n_joints: int, robot: RobotSpec) -> TaskSpec:
    kp = f.sub("key_poses")
    poses: dict[str, KeyPose] = {}
    for name in list(kp.data):
        p = kp.sub(str(name))
        if p.has("joints"):
            values = p.vector("joints", n_joints)
            joints = tuple(v * (DEG if j.joint_type == "revolute" else MM)
                           for v, j in zip(values, robot.joints, strict=True))
            for i, (v, j) in enumerate(zip(joints, robot.joints, strict=True)):
                if not j.lower <= v <= j.upper:
                    scale = DEG if j.joint_type == "revolute" else MM
                    raise p.error(f"joints[{i}]", f"value {values[i]:g} is outside the limits "
                                                  f"[{j.lower / scale:g}, {j.upper / scale:g}] "
                                                  f"of joint {j.name}")
            poses[str(name)] = KeyPose(name=str(name), joints=joints)
        else:
            poses[str(name)] = KeyPose(name=str(name), tcp_xyz=_xyz(p, "tcp"),
                                       tcp_rpy=_rpy(p, "rpy"))
        p.reject_unknown()
    missing = [n for n in REQUIRED_KEY_POSES if n not in poses]
    if missing:
        raise kp.error(missing[0], "missing required key pose "
                                   f"(required: {', '.join(REQUIRED_KEY_POSES)}; f is optional)")
    axis = np.array(f.vector("carry_axis", 3, [1, 0, 0]))
    if abs(axis[2]) > 1e-9 or np.linalg.norm(axis) == 0:
        raise f.error("carry_axis", "must be a non-zero horizontal direction")
    axis = axis / np.linalg.norm(axis)
    f.reject_unknown()
    return TaskSpec(key_poses=poses, carry_axis=tuple(float(a) for a in axis))


def _benchmark(f: Fields) -> BenchmarkSpec:
    quick = f.sub("quick", {"runs": 2, "time_limit": 20})
    spec = BenchmarkSpec(runs=f.number("runs", minimum=1, integer=True),
                         time_limit=f.number("time_limit", positive=True),
                         initial_step=f.number("initial_step", positive=True) * MM,
                         max_iterations=f.number("max_iterations", minimum=0, integer=True),
                         quick_runs=quick.number("runs", minimum=1, integer=True),
                         quick_time_limit=quick.number("time_limit", positive=True))
    quick.reject_unknown()
    f.reject_unknown()
    return spec


__all__ = ["Problem", "ProblemError", "load_problem"]
