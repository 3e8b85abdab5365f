"""The roadway problem file: validated once, here, into frozen SI dataclasses.

The file is written in the paper's units (mm, degrees); everything returned here is SI
(m, rad, s, kg).  Each error is one line naming the file, the field and what was wrong.

Besides types and signs, the loader refuses values that cannot work: lengths beyond
:data:`MAX_LENGTH_MM`, a pipe at least as heavy as the arm's rated payload (eq (22) would
derate the limits to zero or below), a vehicle that does not fit in the roadway, an
obstacle, the grasp pipe or the arm's mount centred outside it (in the rock) and more than
:data:`MAX_OBSTACLES` obstacles (the time of a check grows with them).  The bounds and the
spatial rules are in :mod:`asdtrrt_ompl.problem.roadway_rules`; ``scene.point_cloud`` (a
generated scan or a scanner's file, its unit, transform and resolution) is read by
:mod:`asdtrrt_ompl.problem.point_cloud`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from asdtrrt_ompl.errors import ProblemError
from asdtrrt_ompl.problem.fields import Fields, read_yaml, require_kind, show
from asdtrrt_ompl.problem.limits import (
    MAX_ITERATIONS,
    MAX_RUNS,
    read_time_limit,
)
from asdtrrt_ompl.problem.moveit_scene import import_obstacles
from asdtrrt_ompl.problem.point_cloud import PointCloudSpec, read_point_cloud
from asdtrrt_ompl.problem.roadway_rules import (
    MAX_ANGLE_DEG,
    MAX_LENGTH_MM,
    MAX_MASS,
    MAX_OBSTACLES,
    MAX_RATE,
    centre_in_roadway,
    scanner_inside,
    usable_limits,
    vehicle_fits,
)
from asdtrrt_ompl.problem.robot_spec import ArmGeometry, DHRow, JointSpec, RobotSpec
from asdtrrt_ompl.problem.robot_urdf import urdf_robot_section, with_robot_urdf
from asdtrrt_ompl.problem.safety import ContactSpec, SafetySpec, read_contacts, read_safety
from asdtrrt_ompl.problem.units import DEG, MM
from asdtrrt_ompl.problem.user_names import name_fault

JOINT_TYPES = ("revolute", "prismatic")
OBSTACLE_TYPES = ("box", "sphere", "cylinder", "capsule")
_OBSTACLE_SIZE_LEN = {"box": 3, "sphere": 1, "cylinder": 2, "capsule": 2}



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
    #: The problem file, for messages of checks made when the scene is built.
    source: str = ""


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
    #: The obstacles the task touches on purpose (:mod:`asdtrrt_ompl.problem.safety`).
    contacts: ContactSpec = ContactSpec()


@dataclass(frozen=True)
class BenchmarkSpec:
    runs: int
    time_limit: float
    initial_step: float          # m (of end-effector travel, paper's 100 mm)
    max_iterations: int
    quick_runs: int
    quick_time_limit: float
    #: Whole-task trials per planner after the campaign (paper Table 3); None: one per run.
    task_trials: int | None = None


@dataclass(frozen=True)
class Problem:
    name: str
    file: Path
    robot: RobotSpec
    pipe: PipeSpec
    scene: SceneSpec
    task: TaskSpec
    benchmark: BenchmarkSpec
    #: The safety section (:mod:`asdtrrt_ompl.problem.safety`).
    safety: SafetySpec = SafetySpec()
    extras: dict = field(default_factory=dict)


def to_display_units(robot: RobotSpec, q) -> np.ndarray:
    """Joint values in the file's units: degrees for revolute joints, mm for prismatic."""
    scale = np.array([1 / DEG if j.joint_type == "revolute" else 1 / MM for j in robot.joints])
    return np.asarray(q, dtype=float) * scale


# -- loading ------------------------------------------------------------------------------
def load_problem(path: str | Path, data: dict | None = None, *,
                 robot_urdf: str | Path | None = None) -> Problem:
    """Read and validate a roadway problem file (or ``data``, the content of a file that
    would be at ``path``: a generated scene validated before it is written); ``robot_urdf``
    replaces its arm by a URDF arm (``--robot-urdf``,
    :func:`asdtrrt_ompl.problem.robot_urdf.with_robot_urdf`).

    Raises
    ------
    ProblemError
        One line naming the file, the field and what was wrong.
    """
    top, base_dir = (read_yaml(path) if data is None
                     else (Fields(data, str(path)), Path(path).parent))
    require_kind(top, "roadway", "plan, workspace and export take only roadway problems, "
                                  "check and benchmark/run.py both kinds")
    name = top.name("name")
    robot = _robot(top.sub("robot"), base_dir)
    pipe = _pipe(top.sub("pipe"))
    usable_limits(top, robot.joints, robot.payload_capacity, pipe.mass)
    scene = _scene(top.sub("scene"), base_dir)
    centre_in_roadway(top, "robot.mount.xyz", robot.mount_xyz,
                       (scene.roadway_length, scene.roadway_width, scene.roadway_height,
                        scene.wall_thickness), "scene.roadway")
    task = _task(top.sub("task"), len(robot.joints), robot, scene)
    safety = read_safety(top, scene)
    bench = _benchmark(top.sub("benchmark"))
    top.reject_unknown()
    problem = Problem(name=name, file=Path(path).resolve(), robot=robot, pipe=pipe,
                      scene=scene, task=task, benchmark=bench, safety=safety)
    return problem if robot_urdf is None else with_robot_urdf(problem, robot_urdf)


def _xyz(f: Fields, key: str, default=...) -> tuple[float, float, float]:
    v = f.vector(key, 3, default, bound=MAX_LENGTH_MM)
    return tuple(x * MM for x in v)


def _rpy(f: Fields, key: str) -> tuple[float, float, float]:
    return tuple(x * DEG for x in f.vector(key, 3, [0, 0, 0], bound=MAX_ANGLE_DEG))


def _length(f: Fields, key: str, *, positive: bool = True) -> float:
    """A length of the file [mm] -> m, at most :data:`MAX_LENGTH_MM`."""
    value = f.number(key, positive=positive, minimum=None if positive else 0,
                     maximum=MAX_LENGTH_MM)
    return value * MM


def _sizes(f: Fields, key: str, length: int) -> tuple[float, ...]:
    """Positive sizes [mm] -> m, each at most :data:`MAX_LENGTH_MM`."""
    return tuple(x * MM for x in f.vector(key, length, positive=True, bound=MAX_LENGTH_MM))


def _robot(f: Fields, base_dir: Path) -> RobotSpec:
    if f.has("urdf"):
        return urdf_robot_section(f, base_dir)
    name = f.name("name")
    mount = f.sub("mount")
    mount_xyz, mount_rpy = _xyz(mount, "xyz"), _rpy(mount, "rpy")
    mount.reject_unknown()
    rows = f.items("dh")
    if len(rows) != 6:
        raise f.error("dh", f"expected 6 rows (links 1-6), got {len(rows)}")
    dh = []
    for r in rows:
        kind = r.string("type", choices=JOINT_TYPES)
        angle = {"minimum": -MAX_ANGLE_DEG, "maximum": MAX_ANGLE_DEG}
        length = {"minimum": -MAX_LENGTH_MM, "maximum": MAX_LENGTH_MM}
        dh.append(DHRow(alpha=r.number("alpha", **angle) * DEG, a=r.number("a", **length) * MM,
                        d=r.number("d", **length) * MM, theta=r.number("theta", **angle) * DEG,
                        joint_type=kind))
        r.reject_unknown()
    jrows = f.items("joints")
    if len(jrows) != len(dh):
        raise f.error("joints", f"expected {len(dh)} joints (one per DH row), got {len(jrows)}")
    joints = []
    for row, j in zip(dh, jrows, strict=True):
        scale = DEG if row.joint_type == "revolute" else MM
        span = MAX_ANGLE_DEG if row.joint_type == "revolute" else MAX_LENGTH_MM
        lower = j.number("lower", minimum=-span, maximum=span) * scale
        upper = j.number("upper", minimum=-span, maximum=span) * scale
        if lower >= upper:
            raise j.error("lower", f"lower limit {show(j.raw('lower'))} is not below upper "
                                   f"limit {show(j.raw('upper'))} (limits reversed?)")
        joints.append(JointSpec(name=j.name("name"), joint_type=row.joint_type,
                                lower=lower, upper=upper,
                                max_velocity=j.number("max_velocity", positive=True,
                                                      maximum=MAX_RATE) * scale,
                                max_acceleration=j.number("max_acceleration", positive=True,
                                                          maximum=MAX_RATE) * scale))
        j.reject_unknown()
    names = [j.name for j in joints]
    if len(set(names)) != len(names):
        raise f.error("joints", f"joint names must be unique, got {show(names)}")
    g = f.sub("geometry")
    geometry = ArmGeometry(
        column_radius=_length(g, "column_radius"),
        outer_boom_radius=_length(g, "outer_boom_radius"),
        outer_boom_length=_length(g, "outer_boom_length"),
        inner_boom_radius=_length(g, "inner_boom_radius"),
        inner_boom_length=_length(g, "inner_boom_length"),
        inner_boom_gap=_length(g, "inner_boom_gap", positive=False),
        wrist_radius=_length(g, "wrist_radius"),
        gripper_size=_sizes(g, "gripper_size", 3),
        tcp_offset=_length(g, "tcp_offset"),
    )
    g.reject_unknown()
    capacity = f.number("payload_capacity", positive=True, maximum=MAX_MASS)
    f.reject_unknown()
    return RobotSpec(name=name, mount_xyz=mount_xyz, mount_rpy=mount_rpy, dh=tuple(dh),
                     joints=tuple(joints), geometry=geometry, payload_capacity=capacity)


def _pipe(f: Fields) -> PipeSpec:
    pipe = PipeSpec(length=_length(f, "length"),
                    outer_diameter=_length(f, "outer_diameter"),
                    wall_thickness=_length(f, "wall_thickness"),
                    mass=f.number("mass", minimum=0, maximum=MAX_MASS))
    if 2 * pipe.wall_thickness >= pipe.outer_diameter:
        raise f.error("wall_thickness", "twice the wall thickness must be below the outer "
                                        "diameter")
    f.reject_unknown()
    return pipe


def _obstacle(f: Fields) -> Obstacle:
    shape = f.string("type", choices=OBSTACLE_TYPES)
    size = _sizes(f, "size", _OBSTACLE_SIZE_LEN[shape])
    obstacle = Obstacle(name=f.name("name"), shape=shape, size=size,
                        xyz=_xyz(f, "xyz"), rpy=_rpy(f, "rpy"))
    f.reject_unknown()
    return obstacle


def _scene(f: Fields, base_dir: Path) -> SceneSpec:
    road = f.sub("roadway")
    length, width = _length(road, "length"), _length(road, "width")
    height, wall = _length(road, "height"), _length(road, "wall_thickness")
    road.reject_unknown()
    veh = f.sub("vehicle")
    vehicle_xyz = _xyz(veh, "xyz")
    vehicle_size = _sizes(veh, "size", 3)
    veh.reject_unknown()
    vehicle_fits(f, vehicle_xyz, vehicle_size, length, width, height)
    scan = f.data.get("point_cloud")
    if isinstance(scan, dict) and scan.get("file") is None:
        scanner_inside(f, vehicle_xyz, vehicle_size, length, width, height)
    box = (length, width, height, wall)
    items = f.items("obstacles", [])
    if len(items) > MAX_OBSTACLES:
        raise f.error("obstacles", f"{len(items)} obstacles (at most {MAX_OBSTACLES}; give dense "
                                   "clutter as scene.point_cloud)")
    obstacles = tuple(_obstacle(o) for o in items)
    if f.has("moveit_scene"):
        obstacles = import_obstacles(f, base_dir, obstacles, box, Obstacle)
        if len(obstacles) > MAX_OBSTACLES:
            raise f.error("moveit_scene", f"{len(obstacles)} obstacles with the imported ones "
                                          f"(at most {MAX_OBSTACLES})")
    seen: set[str] = set()
    for i, o in enumerate(obstacles):
        if o.name in seen:
            raise f.error(f"obstacles[{i}].name", f"obstacle name {show(o.name)} is used twice")
        seen.add(o.name)
        centre_in_roadway(f, f"obstacles[{i}].xyz", o.xyz, box)
    gp = f.sub("grasp_pipe")
    grasp_xyz, grasp_rpy = _xyz(gp, "xyz"), _rpy(gp, "rpy")
    gp.reject_unknown()
    centre_in_roadway(f, "grasp_pipe.xyz", grasp_xyz, box)
    cloud = None
    if f.has("point_cloud") and f.raw("point_cloud") is not None:
        cloud = read_point_cloud(f.sub("point_cloud"), base_dir, length, width, height)
    f.reject_unknown()
    return SceneSpec(roadway_length=length, roadway_width=width, roadway_height=height,
                     wall_thickness=wall, vehicle_xyz=vehicle_xyz, vehicle_size=vehicle_size,
                     obstacles=obstacles, grasp_pipe_xyz=grasp_xyz, grasp_pipe_rpy=grasp_rpy,
                     point_cloud=cloud, source=f.file)


REQUIRED_KEY_POSES = ("home", "a1", "c1", "d", "e")


def _task(f: Fields, n_joints: int, robot: RobotSpec, scene: SceneSpec) -> TaskSpec:
    kp = f.sub("key_poses")
    poses: dict[str, KeyPose] = {}
    for name in list(kp.data):
        fault = name_fault(str(name))
        if fault is not None:
            raise kp.error(name, fault)
        p = kp.sub(str(name))
        if p.has("joints"):
            values = p.vector("joints", n_joints, bound=MAX_LENGTH_MM)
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
    axis = np.array(f.vector("carry_axis", 3, [1, 0, 0], bound=MAX_LENGTH_MM))
    if abs(axis[2]) > 1e-9 or np.linalg.norm(axis) == 0:
        raise f.error("carry_axis", "must be a non-zero horizontal direction")
    axis = axis / np.linalg.norm(axis)
    contacts = read_contacts(f, [o.name for o in scene.obstacles])
    f.reject_unknown()
    return TaskSpec(key_poses=poses, carry_axis=tuple(float(a) for a in axis),
                    contacts=contacts)


def _task_trials(f: Fields) -> int | None:
    if f.raw("task_trials", None) is None:
        return None
    return int(f.number("task_trials", minimum=0, maximum=MAX_RUNS, integer=True))


def _benchmark(f: Fields) -> BenchmarkSpec:
    quick = f.sub("quick", {"runs": 2, "time_limit": 20})
    spec = BenchmarkSpec(runs=f.number("runs", minimum=1, maximum=MAX_RUNS, integer=True),
                         time_limit=read_time_limit(f, "time_limit"),
                         initial_step=_length(f, "initial_step"),
                         max_iterations=f.number("max_iterations", minimum=0,
                                                 maximum=MAX_ITERATIONS, integer=True),
                         quick_runs=quick.number("runs", minimum=1, maximum=MAX_RUNS,
                                                 integer=True),
                         quick_time_limit=read_time_limit(quick, "time_limit"),
                         task_trials=_task_trials(f))
    quick.reject_unknown()
    f.reject_unknown()
    return spec


__all__ = ["PointCloudSpec", "Problem", "ProblemError", "load_problem"]
