"""MoveIt 2's layouts, checked by parsing (no ROS runs here): the OMPL pipeline's adapters
per distribution, the controllers' names and joints, the ros2_control mock system, the
package name, the launch files.

The adapter names are those of MoveIt 2's sources for each distribution:
https://github.com/moveit/moveit2/blob/humble/moveit_configs_utils/default_configs/ompl_planning.yaml
and https://github.com/moveit/moveit2/blob/main/moveit_configs_utils/default_configs/ompl_planning.yaml
(each registered in the plugin description files of moveit_ros/planning on that branch).
"""

from __future__ import annotations

import ast
import xml.etree.ElementTree as ET

import pytest
import yaml

from asdtrrt_ompl.model import moveit_control as mc
from asdtrrt_ompl.model import moveit_package as mp
from asdtrrt_ompl.model.moveit import HUMBLE, JAZZY, ompl_planning_yaml

#: MoveIt 2 Humble's default OMPL request adapters, in order (one string).
HUMBLE_DEFAULT = ("default_planner_request_adapters/AddTimeOptimalParameterization "
                  "default_planner_request_adapters/ResolveConstraintFrames "
                  "default_planner_request_adapters/FixWorkspaceBounds "
                  "default_planner_request_adapters/FixStartStateBounds "
                  "default_planner_request_adapters/FixStartStateCollision "
                  "default_planner_request_adapters/FixStartStatePathConstraints")
#: MoveIt 2 Jazzy / Rolling's default request and response adapters, in order.
JAZZY_REQUEST = ["default_planning_request_adapters/ResolveConstraintFrames",
                 "default_planning_request_adapters/ValidateWorkspaceBounds",
                 "default_planning_request_adapters/CheckStartStateBounds",
                 "default_planning_request_adapters/CheckStartStateCollision"]
JAZZY_RESPONSE = ["default_planning_response_adapters/AddTimeOptimalParameterization",
                  "default_planning_response_adapters/ValidateSolution",
                  "default_planning_response_adapters/DisplayMotionPath"]


def test_jazzy_layout_lists_plugins_request_and_response_adapters(robot):
    doc = yaml.safe_load(ompl_planning_yaml(robot, distribution=JAZZY))
    assert doc["planning_plugins"] == ["ompl_interface/OMPLPlanner"]
    assert "planning_plugin" not in doc
    assert doc["request_adapters"] == JAZZY_REQUEST
    assert doc["response_adapters"] == JAZZY_RESPONSE
    assert doc["arm"]["default_planner_config"] in doc["planner_configs"]


def test_humble_layout_is_one_plugin_and_one_string_of_request_adapters(robot):
    doc = yaml.safe_load(ompl_planning_yaml(robot, distribution=HUMBLE))
    assert doc["planning_plugin"] == "ompl_interface/OMPLPlanner"
    assert "planning_plugins" not in doc and "response_adapters" not in doc
    assert isinstance(doc["request_adapters"], str)
    assert doc["request_adapters"] == HUMBLE_DEFAULT
    # The planner part is the same in both layouts.
    jazzy = yaml.safe_load(ompl_planning_yaml(robot, distribution=JAZZY))
    assert doc["planner_configs"] == jazzy["planner_configs"] and doc["arm"] == jazzy["arm"]


def test_an_unknown_distribution_is_refused_by_name(robot):
    with pytest.raises(ValueError, match="unknown MoveIt 2 distribution 'iron'"):
        ompl_planning_yaml(robot, distribution="iron")


def test_controllers_are_named_alike_in_moveit_and_ros2_control(robot):
    joints = list(robot.joint_names)
    moveit = yaml.safe_load(mc.moveit_controllers_yaml("r", joints))
    ros2 = yaml.safe_load(mc.ros2_controllers_yaml("r", joints))
    simple = moveit["moveit_simple_controller_manager"]
    assert moveit["moveit_controller_manager"] == \
        "moveit_simple_controller_manager/MoveItSimpleControllerManager"
    assert simple["controller_names"] == ["arm_controller"]
    arm = simple["arm_controller"]
    assert (arm["type"], arm["action_ns"], arm["default"]) == \
        ("FollowJointTrajectory", "follow_joint_trajectory", True)
    manager = ros2["controller_manager"]["ros__parameters"]
    assert manager["arm_controller"]["type"] == \
        "joint_trajectory_controller/JointTrajectoryController"
    assert manager["joint_state_broadcaster"]["type"] == \
        "joint_state_broadcaster/JointStateBroadcaster"
    params = ros2["arm_controller"]["ros__parameters"]
    assert params["joints"] == arm["joints"] == joints
    assert params["command_interfaces"] == ["position"]
    assert params["state_interfaces"] == ["position", "velocity"]


def test_initial_positions_take_the_key_pose_else_zero_within_limits():
    joints = {"a": (-1.0, 1.0), "b": (0.5, 2.0), "c": (-3.0, -2.0), "d": (float("-inf"),
                                                                        float("inf"))}
    got = mc.initial_positions(joints, {"a": 0.25})
    assert got == {"a": 0.25, "b": 0.5, "c": -2.0, "d": 0.0}
    doc = yaml.safe_load(mc.initial_positions_yaml("r", got, "test"))
    assert doc == {"initial_positions": got}


def test_movable_joints_are_the_non_fixed_ones_with_their_limits():
    urdf = ET.fromstring(
        '<robot name="r"><link name="w"/><link name="a"/><link name="b"/><link name="c"/>'
        '<joint name="fix" type="fixed"><parent link="w"/><child link="a"/></joint>'
        '<joint name="rev" type="revolute"><parent link="a"/><child link="b"/>'
        '<limit lower="-1" upper="2" effort="1" velocity="1"/></joint>'
        '<joint name="cont" type="continuous"><parent link="b"/><child link="c"/></joint>'
        '</robot>')
    assert mc.movable_joints(urdf) == {"rev": (-1.0, 2.0),
                                       "cont": (float("-inf"), float("inf"))}


def test_the_mock_system_is_appended_inside_the_robot_element():
    text = '<?xml version="1.0"?>\n<robot name="r">\n  <link name="w"/>\n</robot>\n'
    out = mc.with_ros2_control(text, mc.ros2_control_xml("r_mock", {"j1": 0.5}))
    assert out.startswith(text[:text.rindex("</robot>")].rstrip())
    root = ET.fromstring(out)
    (system,) = root.findall("ros2_control")
    assert system.get("type") == "system"
    assert system.find("hardware/plugin").text == "mock_components/GenericSystem"
    (joint,) = system.findall("joint")
    assert [c.get("name") for c in joint.findall("command_interface")] == ["position"]
    assert [s.get("name") for s in joint.findall("state_interface")] == ["position", "velocity"]
    assert float(joint.find("state_interface/param").text) == 0.5
    with pytest.raises(ValueError, match="no closing </robot>"):
        mc.with_ros2_control("<robot>", mc.ros2_control_xml("r", {}))


@pytest.mark.parametrize("name, robot", [("pipe_installer_6dof", "pipe_installer_6dof"),
                                         ("Hand-Arm  2", "hand_arm_2"),
                                         ("6dof", "robot_6dof"), ("__", "robot")])
def test_package_names_are_ros_package_names(name, robot):
    got, package = mp.package_name(name)
    assert (got, package) == (robot, f"{robot}_moveit_config")


@pytest.mark.parametrize("file_name", sorted(mp.LAUNCHES))
def test_each_launch_file_is_python_calling_its_moveit_configs_utils_generator(file_name):
    tree = ast.parse(mp.launch_py(file_name, "bot", "bot_moveit_config"))
    generator = mp.LAUNCHES[file_name][0]
    imports = {(n.module, a.name) for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)
               for a in n.names}
    assert imports == {("moveit_configs_utils", "MoveItConfigsBuilder"),
                       ("moveit_configs_utils.launches", generator)}
    (func,) = [n for n in tree.body if isinstance(n, ast.FunctionDef)]
    assert func.name == "generate_launch_description"
    calls = [n for n in ast.walk(func) if isinstance(n, ast.Call)]
    builder = next(c for c in calls if getattr(c.func, "id", None) == "MoveItConfigsBuilder")
    assert [a.value for a in builder.args] == ["bot"]
    assert {k.arg: k.value.value for k in builder.keywords} == \
        {"package_name": "bot_moveit_config"}
    assert any(getattr(c.func, "attr", None) == "to_moveit_configs" for c in calls)
    ret = func.body[-1]
    assert isinstance(ret, ast.Return) and ret.value.func.id == generator


def test_rviz_config_parses_and_shows_the_group_in_the_planning_frame():
    doc = yaml.safe_load(mp.moveit_rviz("arm", "world", (1.0, 2.0, 3.0)))
    manager = doc["Visualization Manager"]
    assert manager["Global Options"]["Fixed Frame"] == "world"
    (mp_display,) = [d for d in manager["Displays"]
                     if d["Class"] == "moveit_rviz_plugin/MotionPlanning"]
    assert mp_display["Planning Request"]["Planning Group"] == "arm"
    assert manager["Views"]["Current"]["Focal Point"] == {"X": 1.0, "Y": 2.0, "Z": 3.0}
