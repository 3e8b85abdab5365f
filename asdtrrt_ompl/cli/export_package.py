"""``export --moveit-package DIR``: a MoveIt 2 config package that ``colcon build`` takes and
``ros2 launch <robot>_moveit_config demo.launch.py`` starts.

Written into ``DIR`` (created if missing; a file already there is never replaced, and
``config/`` or ``launch/`` must be directories of their own, not symlinks):

======================================  ===============================================
``package.xml``, ``CMakeLists.txt``     the ament_cmake package ``<robot>_moveit_config``
``.setup_assistant``                    where the URDF and SRDF are, for MoveIt's tools
``launch/demo.launch.py``               move_group, RViz, robot_state_publisher and the
                                        mock hardware with its controllers
``launch/move_group.launch.py``         move_group alone (for a real robot)
``launch/moveit_rviz.launch.py``        RViz with MoveIt's MotionPlanning display
``launch/rsp.launch.py``,               robot_state_publisher, the controller spawners,
``launch/spawn_controllers.launch.py``, the static transforms of the SRDF's virtual
``launch/static_virtual_joint_tfs...``  joints (none for a URDF rooted at ``world``)
``config/<robot>.urdf``                 the export's ``robot.urdf`` with a
                                        ``<ros2_control>`` mock system
``config/<robot>.srdf``                 the export's ``robot.srdf``
``config/kinematics.yaml``,             as in the export
``config/joint_limits.yaml``
``config/ompl_planning.yaml``           the export's, in the layout of ``--ros-distro``
``config/moveit_controllers.yaml``,     the arm controller (MoveIt's side and
``config/ros2_controllers.yaml``        ros2_control's), the joint state broadcaster
``config/initial_positions.yaml``       the mock hardware's start: the first key pose
``config/moveit.rviz``                  RViz's displays
======================================  ===============================================

The files are made by the export's writers into a staging directory
(:func:`asdtrrt_ompl.cli.export.stage_export`) and moved into ``DIR`` only when all are
written.
"""

from __future__ import annotations

import shutil
import sys
from pathlib import Path

from asdtrrt_ompl.cli.export import publish_dir, refuse_existing, stage_export, staging_dir
from asdtrrt_ompl.errors import UsageError
from asdtrrt_ompl.files import OutputWriteError, reason

FLAG = "--moveit-package"
#: The package's subdirectories.
SUBDIRS = ("config", "launch")


def robot_name_of(problem) -> str:
    """The name of the exported URDF's robot (its ``<robot name>``)."""
    arm = problem.robot.urdf
    if arm is None:
        return problem.robot.name
    from asdtrrt_ompl.problem.urdf_tree import read_robot_xml

    return read_robot_xml(arm.urdf).get("name") or arm.urdf.stem


def package_files(problem) -> tuple[str, ...]:
    """The files of the module docstring, relative to ``DIR``."""
    from asdtrrt_ompl.model.moveit_package import LAUNCHES, package_name

    robot, _ = package_name(robot_name_of(problem))
    config = (f"{robot}.urdf", f"{robot}.srdf", "kinematics.yaml", "joint_limits.yaml",
              "ompl_planning.yaml", "moveit_controllers.yaml", "ros2_controllers.yaml",
              "initial_positions.yaml", "moveit.rviz")
    return ("package.xml", "CMakeLists.txt", ".setup_assistant",
            *[f"launch/{n}" for n in LAUNCHES], *[f"config/{n}" for n in config])


def refuse_package_dir(package: Path, files) -> None:
    """Stop before any work (:class:`UsageError`) if ``DIR`` cannot take ``files``
    (:func:`asdtrrt_ompl.cli.export.refuse_existing`), or holds a ``config`` or ``launch``
    that is not a directory of its own (a symlink would be written through)."""
    refuse_existing(package, files, "export", flag=FLAG)
    for sub in SUBDIRS:
        place = package / sub
        if place.is_symlink() or (place.exists() and not place.is_dir()):
            raise UsageError(f"{FLAG} {package}: {place} is "
                             + ("a symlink" if place.is_symlink() else "not a directory")
                             + "; give a new directory")


def _stage_package(problem, world, tmp: Path, distribution: str, warn) -> None:
    """Write the package's files into the (new, empty) directory ``tmp``."""
    from asdtrrt_ompl.files import write_atomic
    from asdtrrt_ompl.model import moveit_control as mc
    from asdtrrt_ompl.model import moveit_package as mp
    from asdtrrt_ompl.model.moveit import GROUP, PLANNING_FRAME, ompl_planning_yaml
    from asdtrrt_ompl.problem.urdf_tree import read_robot_xml

    robot_model = world.robot
    robot, package = mp.package_name(robot_name_of(problem))
    export = tmp / ".export"
    export.mkdir()
    stage_export(problem, world, export, warn)
    srdf = read_robot_xml(export / "robot.srdf")
    if not any(g.get("name") == GROUP for g in srdf.findall("group")):
        warn(f"export: {FLAG}: the SRDF has no planning group {GROUP!r}, which "
             "kinematics.yaml and ompl_planning.yaml configure; add it (a chain from the "
             "arm's base to the TCP) before planning with MoveIt")
    config = tmp / "config"
    urdf_text = (export / "robot.urdf").read_text(encoding="utf-8")
    urdf = read_robot_xml(export / "robot.urdf")
    joints = mc.movable_joints(urdf)
    start_pose = next((k for k in world.key.values() if k.q is not None), None)
    start = {} if start_pose is None else dict(zip(robot_model.joint_names, start_pose.q,
                                                   strict=True))
    positions = mc.initial_positions(joints, start)
    source = ("every joint 0 within its limits" if start_pose is None
              else f"key pose {start_pose.name}")
    if urdf.find("ros2_control") is None:
        urdf_text = mc.with_ros2_control(urdf_text, mc.ros2_control_xml(
            f"{robot}_mock_system", positions))
    else:
        warn(f"export: {FLAG}: the URDF has its own <ros2_control>; kept, and "
             "ros2_controllers.yaml must match it")
    write_atomic(config / f"{robot}.urdf", urdf_text)
    write_atomic(config / f"{robot}.srdf", (export / "robot.srdf").read_bytes())
    for name in ("kinematics.yaml", "joint_limits.yaml"):
        write_atomic(config / name, (export / name).read_bytes())
    write_atomic(config / "ompl_planning.yaml",
                 ompl_planning_yaml(robot_model, distribution=distribution))
    arm_joints = list(robot_model.joint_names)
    write_atomic(config / "moveit_controllers.yaml",
                 mc.moveit_controllers_yaml(robot_model.spec.name, arm_joints))
    write_atomic(config / "ros2_controllers.yaml",
                 mc.ros2_controllers_yaml(robot_model.spec.name, arm_joints))
    write_atomic(config / "initial_positions.yaml",
                 mc.initial_positions_yaml(robot_model.spec.name, positions, source))
    focal = robot_model.fk([positions.get(j, 0.0) for j in arm_joints])[:3, 3]
    write_atomic(config / "moveit.rviz", mp.moveit_rviz(GROUP, PLANNING_FRAME, focal))
    for name in mp.LAUNCHES:
        write_atomic(tmp / "launch" / name, mp.launch_py(name, robot, package))
    write_atomic(tmp / "package.xml", mp.package_xml(package, robot_model.spec.name))
    write_atomic(tmp / "CMakeLists.txt", mp.cmakelists_txt(package))
    write_atomic(tmp / ".setup_assistant", mp.setup_assistant_yaml(package, robot))
    shutil.rmtree(export)


def write_moveit_package(problem, package: Path, *, distribution: str = "jazzy",
                         warn=lambda line: print(line, file=sys.stderr),
                         world=None) -> list[Path]:
    """Write the MoveIt 2 config package of the module docstring for ``problem`` into
    ``package``; the files written.  ``distribution`` (``jazzy`` or ``humble``) is the
    layout of ``config/ompl_planning.yaml``.  ``package`` must hold none of the files
    (:func:`refuse_package_dir`, checked here too)."""
    from asdtrrt_ompl.collision.world import build_world

    package = Path(package)
    refuse_package_dir(package, package_files(problem))
    world = build_world(problem) if world is None else world
    tmp = staging_dir(package, "export")
    try:
        _stage_package(problem, world, tmp, distribution, warn)
        return publish_dir(tmp, package, flag=FLAG)
    except (OSError, OutputWriteError) as exc:  # a full disk, say: one line naming the file
        raise _published(package, tmp, exc) from None
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def _published(package: Path, tmp: Path, exc: OSError | OutputWriteError) -> OutputWriteError:
    """``exc``, raised while writing in the staging directory ``tmp``, as the one line
    naming the file of ``package`` it was for (``package`` itself for the export's files
    staged on the way)."""
    where = exc.path if isinstance(exc, OutputWriteError) else \
        Path(exc.filename) if exc.filename else None
    why = exc.reason if isinstance(exc, OutputWriteError) else reason(exc)
    if where is None or not where.is_relative_to(tmp) or where == tmp:
        return OutputWriteError(package, why)
    rel = where.relative_to(tmp)
    return OutputWriteError(package if rel.parts[0] == ".export" else package / rel, why)


__all__ = ["FLAG", "SUBDIRS", "package_files", "refuse_package_dir",
           "robot_name_of", "write_moveit_package"]
