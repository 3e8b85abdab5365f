"""The package files of the MoveIt 2 config package: ``package.xml``, ``CMakeLists.txt``,
``.setup_assistant``, the launch files and ``config/moveit.rviz``.

Names and layout are those MoveIt Setup Assistant writes and ``moveit_configs_utils``
reads: the package ``<robot>_moveit_config`` (:func:`package_name`), ``config/<robot>.urdf``
and ``config/<robot>.srdf`` (named in ``.setup_assistant`` too), ``config/kinematics.yaml``,
``config/joint_limits.yaml``, ``config/ompl_planning.yaml`` (the pipeline ``ompl``),
``config/moveit_controllers.yaml`` (MoveIt's controllers: ``moveit_configs_utils`` picks
``moveit_controllers.yaml`` before ``ros2_controllers.yaml``), and one launch file per
generator of ``moveit_configs_utils.launches`` (:data:`LAUNCHES`), each a
``MoveItConfigsBuilder(robot, package_name=...).to_moveit_configs()`` handed to that
generator.  ``package.xml`` (format 3) declares what the launch files import and what the
generators start (:data:`EXEC_DEPENDS`).
"""

from __future__ import annotations

import re

#: Launch file -> (generator of ``moveit_configs_utils.launches``, what it starts).
LAUNCHES = {
    "demo.launch.py": ("generate_demo_launch",
                       "move_group, RViz, robot_state_publisher and ros2_control's mock "
                       "hardware with the controllers"),
    "move_group.launch.py": ("generate_move_group_launch", "MoveIt's move_group node"),
    "moveit_rviz.launch.py": ("generate_moveit_rviz_launch",
                              "RViz with MoveIt's MotionPlanning display"),
    "rsp.launch.py": ("generate_rsp_launch", "robot_state_publisher"),
    "spawn_controllers.launch.py": ("generate_spawn_controllers_launch",
                                    "the controllers of moveit_controllers.yaml and the "
                                    "joint state broadcaster"),
    "static_virtual_joint_tfs.launch.py": ("generate_static_virtual_joint_tfs_launch",
                                           "a static transform per SRDF virtual joint"),
}

#: ``exec_depend``s of ``package.xml``: the launch files' imports (launch, launch_ros,
#: moveit_configs_utils), the nodes the generators start, the plugins the config files
#: name (KDL, OMPL, the simple controller manager, the controllers, the mock hardware,
#: RViz's MotionPlanning display) and xacro (``moveit_configs_utils`` reads the URDF with
#: it).
EXEC_DEPENDS = (
    "launch", "launch_ros", "moveit_configs_utils",
    "moveit_ros_move_group", "moveit_kinematics", "moveit_planners",
    "moveit_simple_controller_manager", "moveit_ros_visualization",
    "robot_state_publisher", "joint_state_publisher", "tf2_ros", "xacro",
    "controller_manager", "hardware_interface", "joint_state_broadcaster",
    "joint_trajectory_controller", "rviz2", "rviz_common", "rviz_default_plugins",
)


def package_name(robot_name: str) -> tuple[str, str]:
    """``(robot, package)``: the robot's name as a ROS package name allows (lower-case
    letters, digits, single underscores, a letter first) and ``<robot>_moveit_config``."""
    robot = re.sub(r"_+", "_", re.sub(r"[^a-z0-9_]", "_", robot_name.lower())).strip("_")
    if not robot or not robot[0].isalpha():
        robot = "robot_" + robot if robot else "robot"
    return robot, f"{robot}_moveit_config"


def package_xml(package: str, robot_name: str, license_name: str = "BSD-3-Clause") -> str:
    """``package.xml`` (format 3, ament_cmake)."""
    deps = "\n".join(f"  <exec_depend>{d}</exec_depend>" for d in EXEC_DEPENDS)
    return f"""<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>{package}</name>
  <version>0.1.0</version>
  <description>
    MoveIt 2 configuration package of {robot_name}, written by asdtrrt_ompl's export
    (python -m asdtrrt_ompl export PROBLEM --moveit-package DIR).
  </description>
  <!-- ament wants a maintainer with an e-mail address: put yours here. -->
  <maintainer email="maintainer@example.com">asdtrrt_ompl export</maintainer>
  <license>{license_name}</license>

  <buildtool_depend>ament_cmake</buildtool_depend>

{deps}

  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
"""


def cmakelists_txt(package: str) -> str:
    """``CMakeLists.txt``: installs ``launch/``, ``config/`` and ``.setup_assistant``."""
    return f"""cmake_minimum_required(VERSION 3.22)
project({package})

find_package(ament_cmake REQUIRED)

ament_package()

install(DIRECTORY launch DESTINATION share/${{PROJECT_NAME}})
install(DIRECTORY config DESTINATION share/${{PROJECT_NAME}})
install(FILES .setup_assistant DESTINATION share/${{PROJECT_NAME}})
"""


def setup_assistant_yaml(package: str, robot: str) -> str:
    """``.setup_assistant``: where the URDF and SRDF are.

    Both spellings of the keys are written: MoveIt 2's Setup Assistant writes ``urdf``,
    ``srdf`` and ``package_settings``, the older ``MoveItConfigsBuilder`` read ``URDF`` and
    ``SRDF`` (and MoveIt 1's ``CONFIG``), so every version finds its own.  The timestamp is
    0 so that the same export gives the same bytes.
    """
    lines = ["moveit_setup_assistant_config:"]
    for urdf, srdf, settings in (("urdf", "srdf", "package_settings"),
                                 ("URDF", "SRDF", "CONFIG")):
        lines += [f"  {urdf}:",
                  f"    package: {package}",
                  f"    relative_path: config/{robot}.urdf",
                  f"  {srdf}:",
                  f"    relative_path: config/{robot}.srdf",
                  f"  {settings}:",
                  "    author_name: asdtrrt_ompl export",
                  "    author_email: maintainer@example.com",
                  "    generated_timestamp: 0"]
    return "\n".join(lines) + "\n"


def launch_py(file_name: str, robot: str, package: str) -> str:
    """The launch file ``file_name`` of :data:`LAUNCHES`, as MoveIt Setup Assistant writes
    it."""
    generator, starts = LAUNCHES[file_name]
    return f'''"""{package}: {starts} (written by asdtrrt_ompl's export)."""

from moveit_configs_utils import MoveItConfigsBuilder
from moveit_configs_utils.launches import {generator}


def generate_launch_description():
    moveit_config = MoveItConfigsBuilder("{robot}", package_name="{package}").to_moveit_configs()
    return {generator}(moveit_config)
'''


def _xyz(p) -> str:
    return "\n".join(f"        {k}: {float(v):.3f}" for k, v in zip("XYZ", p, strict=True))


def moveit_rviz(group: str, fixed_frame: str, focal_point) -> str:
    """``config/moveit.rviz``: RViz 2 with a grid and MoveIt's MotionPlanning display of
    ``group`` (which brings its own panel), looking at ``focal_point`` [m] in
    ``fixed_frame``; the keys are those of ``moveit_resources``' panda configuration."""
    return f"""Panels:
  - Class: rviz_common/Displays
    Name: Displays
  - Class: rviz_common/Views
    Name: Views
Visualization Manager:
  Class: ""
  Displays:
    - Class: rviz_default_plugins/Grid
      Name: Grid
      Enabled: true
      Reference Frame: <Fixed Frame>
      Value: true
    - Class: moveit_rviz_plugin/MotionPlanning
      Name: MotionPlanning
      Enabled: true
      Move Group Namespace: ""
      Robot Description: robot_description
      Planning Scene Topic: /monitored_planning_scene
      Planning Request:
        Planning Group: {group}
        Interactive Marker Size: 0
      Planned Path:
        Trajectory Topic: /display_planned_path
        Loop Animation: true
        State Display Time: 0.05 s
      Scene Geometry:
        Scene Alpha: 0.9
        Show Scene Geometry: true
      Value: true
  Enabled: true
  Global Options:
    Background Color: 48; 48; 48
    Fixed Frame: {fixed_frame}
    Frame Rate: 30
  Name: root
  Tools:
    - Class: rviz_default_plugins/Interact
    - Class: rviz_default_plugins/MoveCamera
    - Class: rviz_default_plugins/Select
  Value: true
  Views:
    Current:
      Class: rviz_default_plugins/Orbit
      Distance: 12.0
      Focal Point:
{_xyz(focal_point)}
      Name: Current View
      Target Frame: <Fixed Frame>
      Value: Orbit (rviz)
    Saved: ~
Window Geometry:
  Height: 900
  Width: 1400
"""


__all__ = ["EXEC_DEPENDS", "LAUNCHES", "cmakelists_txt", "launch_py", "moveit_rviz",
           "package_name", "package_xml", "setup_assistant_yaml"]
