"""The MoveIt side of the export: ``robot.srdf``, ``kinematics.yaml``, ``ompl_planning.yaml``
and the ``joint_limits*.yaml`` files.

``robot.srdf`` (for ``robot.urdf`` of :mod:`asdtrrt_ompl.model.urdf`) declares

* no ``virtual_joint`` when the URDF's root link is ``world`` (that of ``robot.urdf``: the
  roadway frame, in which ``mount`` places ``base_link``), so MoveIt's model frame is the
  frame of ``scene.scene`` and ``scene.json``; for a URDF rooted elsewhere, the fixed
  ``virtual_joint`` from ``world`` to that root (never a frame onto itself: MoveIt's launch
  files publish each virtual joint as a static transform, which tf2 refuses from a frame to
  itself);
* the planning group ``arm``: the chain ``base_link`` -> ``tcp`` (joints j1..j6);
* the group ``gripper`` (links ``gripper`` and ``tcp``) and the ``end_effector`` of that
  name on the flange link ``link6`` of ``arm``;
* one ``group_state`` per distinct key pose of the task (``home``, ``a1``, ``c1``, ...), the
  joint values this project plans between; a key pose with the same joint values as an
  earlier one (``a2`` is ``a1``, ``c2`` is ``c1``: grasping changes no joint) is a comment;
* ``disable_collisions`` for every pair of body links that
  :meth:`asdtrrt_ompl.model.robot.Robot.self_collision_pairs` does not check: the nested
  booms, column/boom and wrist/gripper touch by construction, so without these entries a
  planner would find the arm in self-collision at its own key poses.  Each carries the
  reason MoveIt's setup assistant would give it
  (:mod:`asdtrrt_ompl.model.self_collision_matrix`: ``Adjacent``, ``Default``,
  ``Always``, ``Never``), or ``User`` where the matrix would check a pair this arm's
  geometry shows may be left out.

The pipe is no link of ``robot.urdf``: it attaches at the grasp with the ``touch_links``
of :func:`pipe_touch_links` (the bodies the project never checks against the pipe).

``ompl_planning.yaml`` (:func:`ompl_planning_yaml`) names the planning pipeline's request and
response adapters, time-optimal parameterisation among them, in the layout of a MoveIt 2
distribution: :data:`JAZZY` (Jazzy and Rolling) or :data:`HUMBLE`.

``joint_limits.yaml`` (the free arm) and ``joint_limits_pipe_attached.yaml`` (the limits
derated by eq (22), v and a times ``1 - m_pipe / m_max``) follow MoveIt's layout
(``joint_limits: {j1: {has_velocity_limits, max_velocity, has_acceleration_limits,
max_acceleration, ...}}``).
"""

from __future__ import annotations

import itertools
import xml.etree.ElementTree as ET
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np

from asdtrrt_ompl.files import write_atomic
from asdtrrt_ompl.model.robot import Robot
from asdtrrt_ompl.model.self_collision_matrix import collision_matrix

#: The planning group of the SRDF.
GROUP = "arm"
#: The end-effector group (and end effector) of the SRDF, and the link it sits on.
EE_GROUP = "gripper"
EE_PARENT_LINK = "link6"
#: MoveIt's planning frame: the parent of the virtual joint (the URDF's root is ``world``).
PLANNING_FRAME = "world"
#: The MoveIt 2 distributions whose ``ompl_planning.yaml`` layouts are written.
HUMBLE, JAZZY = "humble", "jazzy"
DISTRIBUTIONS = (HUMBLE, JAZZY)

# The adapters of MoveIt 2's own default OMPL pipeline, as moveit_configs_utils ships it:
# https://github.com/moveit/moveit2/blob/humble/moveit_configs_utils/default_configs/ompl_planning.yaml
# (names registered in moveit_ros/planning/planning_request_adapters_plugin_description.xml
# of that branch).  Humble chains request adapters only, each wrapping the next: the
# time parameterisation comes first so that it runs last, on the planner's path.
HUMBLE_REQUEST_ADAPTERS = (
    "default_planner_request_adapters/AddTimeOptimalParameterization",
    "default_planner_request_adapters/ResolveConstraintFrames",
    "default_planner_request_adapters/FixWorkspaceBounds",
    "default_planner_request_adapters/FixStartStateBounds",
    "default_planner_request_adapters/FixStartStateCollision",
    "default_planner_request_adapters/FixStartStatePathConstraints")
# Jazzy and Rolling split them into request and response adapters:
# https://github.com/moveit/moveit2/blob/main/moveit_configs_utils/default_configs/ompl_planning.yaml
# (names registered in moveit_ros/planning/default_request_adapters_plugin_description.xml and
# default_response_adapters_plugin_description.xml).
JAZZY_REQUEST_ADAPTERS = (
    "default_planning_request_adapters/ResolveConstraintFrames",
    "default_planning_request_adapters/ValidateWorkspaceBounds",
    "default_planning_request_adapters/CheckStartStateBounds",
    "default_planning_request_adapters/CheckStartStateCollision")
JAZZY_RESPONSE_ADAPTERS = (
    "default_planning_response_adapters/AddTimeOptimalParameterization",
    "default_planning_response_adapters/ValidateSolution",
    "default_planning_response_adapters/DisplayMotionPath")


def _f(x: float) -> str:
    # repr round-trips a double exactly (+ 0.0 turns -0.0 into 0.0).
    return repr(float(x) + 0.0)


def body_links(robot: Robot) -> tuple[str, ...]:
    """The links of ``robot.urdf`` with collision geometry (every body but the pipe)."""
    return tuple(n for n in robot.geometry_names if n != "pipe")


def disabled_collision_pairs(robot: Robot) -> list[tuple[str, str, str]]:
    """``(link1, link2, reason)`` for each body pair the project does not check.

    The pairs are those :meth:`Robot.self_collision_pairs` leaves out (its geometry proves
    or argues each); the reason is the setup-assistant matrix's
    (:func:`~asdtrrt_ompl.model.self_collision_matrix.collision_matrix`, contact as MoveIt
    tests it), ``User`` for a pair the matrix would check.  A pair the arm checks is never
    written, whatever the matrix says.  (For the paper's arm the two agree: the matrix
    disables exactly the pairs the arm leaves out.)
    """
    links = [None if n == "pipe" else n for n in robot.geometry_names]
    matrix = collision_matrix(robot.model, robot.collision_model, links, robot.lower,
                              robot.upper)
    checked = {frozenset(p) for p in robot.self_collision_pairs(pipe_attached=False)}
    out = []
    for a, b in itertools.combinations(body_links(robot), 2):
        if frozenset((a, b)) not in checked:
            out.append((a, b, matrix.reason(a, b) or "User"))
    return out


def pipe_touch_links(robot: Robot) -> list[str]:
    """Links the held pipe may touch: the bodies the project never checks against it."""
    checked = {frozenset(p) for p in robot.self_collision_pairs(pipe_attached=True)}
    return [n for n in body_links(robot) if frozenset((n, "pipe")) not in checked]


def append_group_states(root: ET.Element, joint_names: Sequence[str],
                        group_states: Mapping[str, np.ndarray]) -> None:
    """Append each of ``group_states`` (name -> joint values, in ``joint_names``' order) to
    the SRDF ``root`` as a ``group_state`` of the group ``arm``.  A state with the same
    values as an earlier one becomes a comment naming it (MoveIt keys states by name, and
    two names for one pose would only confuse its menus)."""
    seen: list[tuple[str, np.ndarray]] = []
    for name, q in group_states.items():
        q = np.asarray(q, dtype=float)
        if q.shape != (len(joint_names),):
            raise ValueError(f"group state {name!r}: expected {len(joint_names)} "
                             f"joint values, got shape {q.shape}")
        same = next((first for first, p in seen if np.array_equal(p, q)), None)
        if same is not None:
            root.append(ET.Comment(f" {name}: the same joint values as group state {same} "))
            continue
        seen.append((name, q))
        st = ET.SubElement(root, "group_state", name=name, group=GROUP)
        for jn, v in zip(joint_names, q, strict=True):
            ET.SubElement(st, "joint", name=jn, value=_f(v))


def build_srdf(robot: Robot, group_states: Mapping[str, np.ndarray],
               root_link: str = PLANNING_FRAME) -> ET.Element:
    """The SRDF of ``robot.urdf`` (see the module docstring).

    Parameters
    ----------
    robot : Robot
    group_states : mapping name -> q
        Named configurations of the group (the task's key poses), joint values in SI.
    root_link : str
        The root link of the URDF the SRDF is for (:func:`urdf_root_link`): the child of the
        virtual joint, or no virtual joint when it is :data:`PLANNING_FRAME`.
    """
    root = ET.Element("robot", name=robot.spec.name)
    if root_link == PLANNING_FRAME:
        root.append(ET.Comment(f" no virtual joint: the URDF's root link is {PLANNING_FRAME}, "
                               "MoveIt's planning frame "))
    else:
        ET.SubElement(root, "virtual_joint", name="virtual_joint", type="fixed",
                      parent_frame=PLANNING_FRAME, child_link=root_link)
    group = ET.SubElement(root, "group", name=GROUP)
    ET.SubElement(group, "chain", base_link="base_link", tip_link="tcp")
    ee = ET.SubElement(root, "group", name=EE_GROUP)
    for link in ("gripper", "tcp"):
        ET.SubElement(ee, "link", name=link)
    append_group_states(root, robot.joint_names, group_states)
    ET.SubElement(root, "end_effector", name=EE_GROUP, parent_link=EE_PARENT_LINK,
                  group=EE_GROUP, parent_group=GROUP)
    for a, b, reason in disabled_collision_pairs(robot):
        ET.SubElement(root, "disable_collisions", link1=a, link2=b, reason=reason)
    return root


def urdf_root_link(path: str | Path) -> str:
    """The root link of the URDF at ``path`` (the one link that is no joint's child)."""
    from asdtrrt_ompl.problem.urdf_tree import link_tree, read_robot_xml

    return link_tree(read_robot_xml(Path(path))).root


def export_srdf(robot: Robot, path: str | Path, group_states: Mapping[str, np.ndarray],
                root_link: str = PLANNING_FRAME) -> Path:
    """Write ``robot.srdf`` (:func:`build_srdf`) for a URDF rooted at ``root_link``; returns
    the path."""
    return write_srdf(path, build_srdf(robot, group_states, root_link),
                      f"{robot.spec.name}: semantic description for robot.urdf, generated by "
                      "asdtrrt_ompl.model.moveit; joint values in rad and m.")


def write_srdf(path: str | Path, root: ET.Element, comment: str) -> Path:
    """Write the SRDF element ``root`` to ``path``, indented, after the XML declaration
    and ``comment`` (one line saying what wrote it); returns the path."""
    tree = ET.ElementTree(root)
    ET.indent(tree, space="  ")
    body = ET.tostring(tree.getroot(), encoding="unicode")
    return write_atomic(path, f'<?xml version="1.0"?>\n<!-- {comment} -->\n{body}\n')


def kinematics_yaml(robot: Robot) -> str:
    """MoveIt's ``kinematics.yaml``: a numerical IK solver (KDL) for the group ``arm``.

    The closed form of this project (:mod:`asdtrrt_ompl.model.ik`) is Python and no MoveIt
    plugin; KDL handles the prismatic joint 3.
    """
    return "\n".join([
        f"# {robot.spec.name}: IK solver of the planning group (MoveIt's kinematics.yaml).",
        "# Generated by asdtrrt_ompl.model.moveit; KDL is numerical and takes the prismatic j3.",
        f"{GROUP}:",
        "  kinematics_solver: kdl_kinematics_plugin/KDLKinematicsPlugin",
        "  kinematics_solver_search_resolution: 0.005",
        "  kinematics_solver_timeout: 0.05",
        "  kinematics_solver_attempts: 3"]) + "\n"


#: OMPL planners of MoveIt's OMPL interface that the benchmark also runs (stock ones; a
#: Python planner such as AS-DTRRT cannot be a MoveIt planner plugin).
MOVEIT_PLANNERS = ("RRTConnect", "RRTstar", "BiTRRT", "PRM")


def _pipeline_lines(distribution: str) -> list[str]:
    """The plugin and adapter keys of ``ompl_planning.yaml`` in ``distribution``'s layout."""
    if distribution == HUMBLE:
        return ["planning_plugin: ompl_interface/OMPLPlanner",
                "# One string, the adapters separated by spaces; order matters.",
                "request_adapters: >-",
                *[f"  {name}" for name in HUMBLE_REQUEST_ADAPTERS]]
    if distribution == JAZZY:
        return ["planning_plugins:",
                "  - ompl_interface/OMPLPlanner",
                "# Lists, run in this order: before the planner, and on its solution.",
                "request_adapters:",
                *[f"  - {name}" for name in JAZZY_REQUEST_ADAPTERS],
                "response_adapters:",
                *[f"  - {name}" for name in JAZZY_RESPONSE_ADAPTERS]]
    raise ValueError(f"unknown MoveIt 2 distribution {distribution!r}: use one of "
                     f"{', '.join(DISTRIBUTIONS)}")


def ompl_planning_yaml(robot: Robot, longest_valid_segment_fraction: float = 0.005,
                       distribution: str = JAZZY) -> str:
    """MoveIt 2's ``ompl_planning.yaml`` naming the group ``arm`` and OMPL's stock planners.

    The pipeline keys follow ``distribution``: :data:`JAZZY` (Jazzy and Rolling: a
    ``planning_plugins`` list, ``request_adapters`` and ``response_adapters`` lists) or
    :data:`HUMBLE` (``planning_plugin`` and one ``request_adapters`` string); both with
    MoveIt's default adapters, time-optimal parameterisation (TOTG) among them, without
    which MoveIt returns an OMPL path with no times.  ``range: 0.0`` lets OMPL choose the
    step, as in MoveIt's own configurations.
    """
    title = "Jazzy / Rolling" if distribution == JAZZY else distribution.capitalize()
    lines = [f"# {robot.spec.name}: MoveIt 2 OMPL planning pipeline for the group {GROUP},",
             f"# layout of MoveIt 2 {title}.  Generated by asdtrrt_ompl.model.moveit.",
             *_pipeline_lines(distribution),
             "start_state_max_bounds_error: 0.1",
             "jiggle_fraction: 0.05",
             "planner_configs:"]
    for name in MOVEIT_PLANNERS:
        lines += [f"  {name}kConfigDefault:", f"    type: geometric::{name}"]
        if name != "PRM":
            lines.append("    range: 0.0")
    lines += [f"{GROUP}:",
              "  default_planner_config: RRTConnectkConfigDefault",
              "  planner_configs:",
              *[f"    - {name}kConfigDefault" for name in MOVEIT_PLANNERS],
              f"  projection_evaluator: joints({robot.joint_names[0]},{robot.joint_names[1]})",
              f"  longest_valid_segment_fraction: {_f(longest_valid_segment_fraction)}"]
    return "\n".join(lines) + "\n"


def joint_limits_yaml(robot: Robot, load_mass: float = 0.0) -> str:
    """MoveIt's ``joint_limits.yaml`` for the arm carrying ``load_mass`` [kg] (eq (22))."""
    v = robot.velocity_limits(load_mass)
    a = robot.acceleration_limits(load_mass)
    derate = 1.0 - load_mass / robot.spec.payload_capacity
    what = ("the free arm (no load)" if load_mass == 0.0 else
            f"carrying {load_mass:g} kg: v and a derated x{derate:.6g} "
            f"(eq (22), 1 - m / m_max, m_max = {robot.spec.payload_capacity:g} kg)")
    lines = [f"# {robot.spec.name}: joint limits of {what}.",
             "# Generated by asdtrrt_ompl.model.moveit; SI units (rad, m; rad/s, m/s; "
             "rad/s^2, m/s^2).",
             "# Position limits repeat robot.urdf's.",
             "default_velocity_scaling_factor: 1.0",
             "default_acceleration_scaling_factor: 1.0",
             "joint_limits:"]
    for i, name in enumerate(robot.joint_names):
        lines += [f"  {name}:",
                  "    has_position_limits: true",
                  f"    min_position: {_f(robot.lower[i])}",
                  f"    max_position: {_f(robot.upper[i])}",
                  "    has_velocity_limits: true",
                  f"    max_velocity: {_f(v[i])}",
                  "    has_acceleration_limits: true",
                  f"    max_acceleration: {_f(a[i])}",
                  "    has_jerk_limits: false",
                  "    has_effort_limits: false"]
    return "\n".join(lines) + "\n"


def export_joint_limits(robot: Robot, path: str | Path, load_mass: float = 0.0) -> Path:
    """Write :func:`joint_limits_yaml` to ``path``; returns the path."""
    return write_atomic(path, joint_limits_yaml(robot, load_mass))


__all__ = ["DISTRIBUTIONS", "EE_GROUP", "EE_PARENT_LINK", "GROUP", "HUMBLE",
           "HUMBLE_REQUEST_ADAPTERS", "JAZZY", "JAZZY_REQUEST_ADAPTERS",
           "JAZZY_RESPONSE_ADAPTERS", "MOVEIT_PLANNERS", "PLANNING_FRAME",
           "append_group_states", "body_links", "build_srdf", "disabled_collision_pairs",
           "export_joint_limits", "export_srdf", "joint_limits_yaml", "kinematics_yaml",
           "ompl_planning_yaml", "pipe_touch_links", "urdf_root_link", "write_srdf"]
