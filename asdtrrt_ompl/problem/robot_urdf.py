"""A URDF arm in the problem: ``robot: {urdf: FILE, ...}`` or ``--robot-urdf FILE``.

The URDF is read here only as far as the problem needs it, with one-line errors naming the
file, the field and what is wrong: the chain from the root link to ``tcp_frame`` must have
six actuated joints (revolute or prismatic, each with position and velocity limits; no
mimic joints, no other actuated joint in the tree), ``grasp_frame`` must be a link that moves
with the sixth joint, and every collision mesh the URDF names must exist.  The kinematics,
limits and collision geometry themselves are Pinocchio's reading of the same file
(:mod:`asdtrrt_ompl.model.urdf_robot`).

A URDF has no acceleration limits and no payload: in the problem file they are
``robot.max_acceleration`` (deg/s^2 or mm/s^2 by joint type, like the DH arm's joints) and
``robot.payload_capacity`` [kg]; ``--robot-urdf`` keeps those of the arm it replaces (the
joint types must then match in order).  The root link of the URDF is the scene's world frame
(as in our own export, whose root is ``world``).
"""

from __future__ import annotations

import dataclasses
import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from asdtrrt_ompl.errors import ProblemError, quoted
from asdtrrt_ompl.problem.fields import Fields, show
from asdtrrt_ompl.problem.roadway_rules import MAX_MASS, MAX_RATE
from asdtrrt_ompl.problem.robot_spec import JointSpec, RobotSpec, UrdfArm
from asdtrrt_ompl.problem.units import DEG, MM
from asdtrrt_ompl.problem.urdf_tree import MAX_ROBOT_XML_BYTES, link_tree, read_robot_xml
from asdtrrt_ompl.problem.user_names import name_fault

#: Frame names of our own export (``asdtrrt export``: the link ``tcp`` is the clamp centre,
#: the pipe is held by the link ``gripper``).
DEFAULT_TCP_FRAME = "tcp"
DEFAULT_GRASP_FRAME = "gripper"

#: Largest URDF read [bytes] (a URDF of a six-joint arm is a few kB; the SRDF's limit too).
MAX_URDF_BYTES = MAX_ROBOT_XML_BYTES

ACTUATED = ("revolute", "prismatic")


@dataclass(frozen=True)
class UrdfChain:
    """What the problem needs of a URDF: its name, the six joints, the first joint's place."""

    name: str
    joints: tuple[tuple[str, str, float, float, float], ...]   # name, type, lo, hi, v_max
    first_joint_xyz: tuple[float, float, float]


def _origin(el: ET.Element | None) -> np.ndarray:
    """4x4 of a URDF ``<origin xyz rpy>`` (rpy about fixed x, y, z)."""
    T = np.eye(4)
    if el is None:
        return T
    xyz, (r, p, y) = (_triple(el, key) for key in ("xyz", "rpy"))
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), \
        math.cos(y), math.sin(y)
    T[:3, :3] = np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                          [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                          [-sp, cp * sr, cp * cr]])
    T[:3, 3] = xyz
    return T


def _triple(el: ET.Element, key: str) -> tuple[float, float, float]:
    """Three finite numbers of an ``<origin>`` attribute (absent: zeros); ValueError."""
    text = el.get(key) or "0 0 0"
    try:
        values = tuple(float(v) for v in text.split())
    except ValueError:
        values = ()
    if len(values) != 3 or not all(math.isfinite(v) for v in values):
        raise ValueError(f"{key} = {quoted(text, 40)}: expected three finite numbers")
    return values


def mesh_candidates(filename: str, urdf_dir: Path) -> list[Path]:
    """Where a mesh ``filename`` of a URDF in ``urdf_dir`` may be (``package://`` looked up
    beside and above the URDF, as the model layer's package directories)."""
    if filename.startswith("package://"):
        rest = filename[len("package://"):]
        return [urdf_dir.parent / rest, urdf_dir / rest]
    if filename.startswith("file://"):
        return [Path(filename[len("file://"):])]
    return [urdf_dir / filename]


def read_urdf_chain(urdf: Path, tcp_frame: str, grasp_frame: str) -> UrdfChain:
    """Check a URDF for the task (module docstring) and read its joints.

    Raises
    ------
    ProblemError
        ``<urdf>: <what is wrong>`` (the caller adds the field); a frame error starts with
        ``tcp_frame:`` or ``grasp_frame:``.
    """
    def bad(message: str) -> ProblemError:
        return ProblemError(f"{urdf}: {message}")

    root = read_robot_xml(urdf)
    if root.tag != "robot":
        raise bad(f"the root element is {quoted(root.tag, 30)}, expected <robot>")
    try:
        tree = link_tree(root)
    except ProblemError as exc:
        raise bad(str(exc)) from None
    links, joints = tree.links, tree.joints
    for key, frame in (("tcp_frame", tcp_frame), ("grasp_frame", grasp_frame)):
        if frame not in links:
            shown = ", ".join(quoted(n, 30) for n in links[:12]) + (
                ", ..." if len(links) > 12 else "")
            raise ProblemError(f"{key}: {quoted(frame)} is not a link of {urdf} "
                               f"(links: {shown})")
    chain = tree.path_to(tcp_frame)
    actuated = [el for el in chain if el.get("type") != "fixed"]
    for el in actuated:
        kind = el.get("type")
        if kind == "continuous":
            raise bad(f"joint {quoted(el.get('name'))} is continuous (no limits): the planner "
                      "needs bounded joints (make it revolute with <limit lower upper>)")
        if kind not in ACTUATED:
            shown = kind if kind and kind.isidentifier() and len(kind) <= 30 else quoted(kind)
            raise bad(f"joint {quoted(el.get('name'))} is {shown}: only revolute and prismatic "
                      "joints can be planned")
    if len(actuated) != 6:
        raise bad(f"the chain {quoted(tree.root)} -> {quoted(tcp_frame)} has {len(actuated)} "
                  "actuated joints, "
                  "expected 6")
    on_chain = {el.get("name") for el in actuated}
    others = [n for n, el in joints.items() if el.get("type") != "fixed" and n not in on_chain]
    if others:
        raise bad(f"joint {quoted(others[0])} is actuated but not on the chain "
                  f"{quoted(tree.root)} -> {quoted(tcp_frame)} (a six-joint arm only)")
    if any(el.find("mimic") is not None for el in actuated):
        raise bad("mimic joints are not supported")
    out = []
    for name in [el.get("name") for el in actuated] + [root.get("name") or urdf.stem]:
        fault = name_fault(name)        # names that go into outputs (CSV headers, logs)
        if fault is not None:
            raise bad(f"name {quoted(name)}: {fault}")
    for el in actuated:
        name, limit = el.get("name"), el.find("limit")
        try:
            lo, hi = float(limit.get("lower")), float(limit.get("upper"))
            v = float(limit.get("velocity"))
        except (AttributeError, TypeError, ValueError):
            raise bad(f"joint {quoted(name)} has no <limit lower upper velocity>: every joint "
                      "needs position and velocity limits") from None
        if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
            raise bad(f"joint {quoted(name)}: lower limit {lo:g} is not below upper limit "
                      f"{hi:g}")
        if not (math.isfinite(v) and v > 0.0):
            raise bad(f"joint {quoted(name)}: velocity limit {v:g} must be positive")
        out.append((name, el.get("type"), lo, hi, v))
    # The grasp frame must move with the sixth joint: the sixth joint is on its chain.
    if actuated[-1] not in tree.path_to(grasp_frame):
        raise ProblemError(f"grasp_frame: link {quoted(grasp_frame)} of {urdf} does not move "
                           f"with the last joint {quoted(actuated[-1].get('name'))}")
    for el in root.iter("mesh"):
        filename = el.get("filename") or ""
        if not any(p.is_file() for p in mesh_candidates(filename, urdf.parent)):
            raise bad(f"mesh {quoted(filename)} not found (looked beside the URDF and, for "
                      "package://, one directory up)")
    T = np.eye(4)
    for el in chain:
        try:
            T = T @ _origin(el.find("origin"))
        except ValueError as exc:
            raise bad(f"joint {quoted(el.get('name'))}: <origin> {exc}") from None
        if el is actuated[0]:
            break
    return UrdfChain(name=root.get("name") or urdf.stem, joints=tuple(out),
                     first_joint_xyz=tuple(float(x) for x in T[:3, 3]))


def _spec(chain: UrdfChain, arm: UrdfArm, accelerations, capacity: float) -> RobotSpec:
    joints = tuple(JointSpec(name=n, joint_type=t, lower=lo, upper=hi, max_velocity=v,
                             max_acceleration=float(a))
                   for (n, t, lo, hi, v), a in zip(chain.joints, accelerations, strict=True))
    return RobotSpec(name=chain.name, mount_xyz=chain.first_joint_xyz, mount_rpy=(0.0, 0.0, 0.0),
                     dh=(), joints=joints, geometry=None, payload_capacity=capacity, urdf=arm)


def urdf_robot_section(f: Fields, base_dir: Path) -> RobotSpec:
    """The robot section's URDF form (``urdf`` given): see the module docstring."""
    urdf = f.file_path("urdf", base_dir)
    srdf = f.file_path("srdf", base_dir, None)
    if srdf is not None:
        try:
            read_robot_xml(srdf)
        except ProblemError as exc:
            raise f.error("srdf", str(exc)) from None
    tcp = f.string("tcp_frame", DEFAULT_TCP_FRAME)
    grasp = f.string("grasp_frame", DEFAULT_GRASP_FRAME)
    try:
        chain = read_urdf_chain(urdf, tcp, grasp)
    except ProblemError as exc:
        text = str(exc)
        key = next((k for k in ("tcp_frame", "grasp_frame") if text.startswith(k + ": ")), None)
        raise (f.error(key, text[len(key) + 2:]) if key else f.error("urdf", text)) from None
    acc = f.vector("max_acceleration", 6, positive=True, bound=MAX_RATE)
    scaled = [a * (DEG if j[1] == "revolute" else MM) for a, j in zip(acc, chain.joints,
                                                                        strict=True)]
    capacity = f.number("payload_capacity", positive=True, maximum=MAX_MASS)
    f.name("name", chain.name)                         # optional, informative only
    f.reject_unknown()
    return _spec(chain, UrdfArm(urdf, srdf, tcp, grasp), scaled, capacity)


def sibling_srdf(urdf: Path) -> Path | None:
    """The SRDF beside a URDF (``robot.urdf`` -> ``robot.srdf``, as the export writes)."""
    srdf = urdf.with_suffix(".srdf")
    return srdf if srdf.is_file() else None


def with_robot_urdf(problem, urdf: str | Path):
    """``problem`` with its arm replaced by the URDF arm ``urdf`` (``--robot-urdf``).

    The SRDF beside the URDF is used when there is one; the frames are the export's
    (:data:`DEFAULT_TCP_FRAME`, :data:`DEFAULT_GRASP_FRAME`, or the problem's own when its
    arm is already a URDF arm); acceleration limits and payload come from the replaced arm.
    Key poses given as joint values must lie within the new limits.

    Raises
    ------
    ProblemError
        One line naming ``--robot-urdf`` and what is wrong.
    """
    path = Path(urdf).resolve()
    if not path.is_file():
        raise ProblemError(f"--robot-urdf: file not found: {path}")
    old = problem.robot
    tcp, grasp = ((old.urdf.tcp_frame, old.urdf.grasp_frame) if old.urdf is not None
                  else (DEFAULT_TCP_FRAME, DEFAULT_GRASP_FRAME))
    try:
        chain = read_urdf_chain(path, tcp, grasp)
    except ProblemError as exc:
        raise ProblemError(f"--robot-urdf: {exc}") from None
    for i, ((name, kind, *_), j) in enumerate(zip(chain.joints, old.joints, strict=True)):
        if kind != j.joint_type:
            raise ProblemError(f"--robot-urdf: {path}: joint {i + 1} ({name}) is {kind} where "
                               f"the problem's arm has a {j.joint_type} joint ({j.name}): its "
                               "acceleration limit cannot carry over (use robot.urdf with "
                               "robot.max_acceleration in the problem file)")
    srdf = sibling_srdf(path)
    if srdf is not None:
        try:
            read_robot_xml(srdf)
        except ProblemError as exc:
            raise ProblemError(f"--robot-urdf: the SRDF beside it: {exc}") from None
    robot = _spec(chain, UrdfArm(path, srdf, tcp, grasp),
                  [j.max_acceleration for j in old.joints], old.payload_capacity)
    for pose in problem.task.key_poses.values():
        if pose.joints is None:
            continue
        for i, (v, j) in enumerate(zip(pose.joints, robot.joints, strict=True)):
            if not j.lower - 1e-12 <= v <= j.upper + 1e-12:
                raise ProblemError(f"--robot-urdf: {problem.file}: task.key_poses."
                                   f"{pose.name}.joints[{i}] = {show(v)} is outside the limits "
                                   f"[{j.lower:g}, {j.upper:g}] of joint {j.name} of {path}")
    return dataclasses.replace(problem, robot=robot)


__all__ = ["DEFAULT_GRASP_FRAME", "DEFAULT_TCP_FRAME", "UrdfChain", "mesh_candidates",
           "read_urdf_chain", "sibling_srdf", "urdf_robot_section", "with_robot_urdf"]
