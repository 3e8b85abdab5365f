"""The robot section's URDF form and ``--robot-urdf``: one-line errors naming file, field and
what is wrong, before any model is built (and a mesh that cannot be loaded at the build)."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from asdtrrt_ompl.collision.world import build_robot
from asdtrrt_ompl.errors import ProblemError
from asdtrrt_ompl.problem.roadway import load_problem
from asdtrrt_ompl.problem.robot_urdf import with_robot_urdf

DATA = Path(__file__).resolve().parents[1] / "data"
HAND = (DATA / "hand_arm.urdf").read_text()
ROBOT = {"urdf": "arm.urdf", "max_acceleration": [20, 20, 250, 20, 20, 20],
         "payload_capacity": 800}


def problem_file(tmp_path: Path, roadway_path: Path, urdf: str | None = HAND,
                 **robot) -> Path:
    data = yaml.safe_load(roadway_path.read_text())
    data["robot"] = {**ROBOT, **robot}
    data["robot"] = {k: v for k, v in data["robot"].items() if v is not None}
    data["scene"].pop("point_cloud")
    if urdf is not None:
        (tmp_path / "arm.urdf").write_text(urdf)
    path = tmp_path / "p.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def error_of(path: Path) -> str:
    with pytest.raises(ProblemError) as info:
        load_problem(path)
    text = str(info.value)
    assert "\n" not in text and len(text) < 400
    assert text.startswith(f"{path}: robot."), text
    return text


def test_the_hand_written_arm_loads(tmp_path, roadway_path):
    problem = load_problem(problem_file(tmp_path, roadway_path))
    r = problem.robot
    assert r.urdf.tcp_frame == "tcp" and r.urdf.grasp_frame == "gripper" and r.urdf.srdf is None
    assert [j.name for j in r.joints] == ["slew", "luff", "telescope", "roll", "pitch", "yaw"]
    assert r.joints[2].joint_type == "prismatic" and r.joints[2].upper == 4.4
    assert r.mount_xyz == pytest.approx((2.9, -2.0, 1.7)) and r.dh == () and r.geometry is None


@pytest.mark.parametrize(("urdf", "robot", "expected"), [
    (None, {}, "robot.urdf: file not found"),
    (HAND, {"tcp_frame": "nose"}, "robot.tcp_frame: 'nose' is not a link of"),
    (HAND, {"grasp_frame": "turret"}, "robot.grasp_frame: link 'turret' of"),
    (HAND, {"max_acceleration": None}, "robot.max_acceleration"),
    (HAND, {"max_acceleration": [20, 20, 250]}, "robot.max_acceleration"),
    (HAND, {"payload_capacity": None}, "robot.payload_capacity"),
    (HAND, {"srdf": "missing.srdf"}, "robot.srdf: file not found"),
    (HAND, {"dh": []}, "robot.dh: unknown field"),
    (HAND.replace('<joint name="yaw" type="revolute">', '<joint name="yaw" type="fixed">'), {},
     "has 5 actuated joints, expected 6"),
    (HAND.replace('<joint name="roll" type="revolute">', '<joint name="roll" type="continuous">'),
     {}, "joint 'roll' is continuous (no limits)"),
    (HAND.replace('<limit lower="-3.14159" upper="3.14159" velocity="0.35" effort="100"/>', "",
                  1), {}, "joint 'roll' has no <limit lower upper velocity>"),
    (HAND.replace('lower="2.2" upper="4.4"', 'lower="4.4" upper="2.2"'), {},
     "joint 'telescope': lower limit 4.4 is not below upper limit 2.2"),
    (HAND.replace('velocity="0.25"', 'velocity="0"'), {}, "velocity limit 0 must be positive"),
    (HAND.replace('<joint name="roll" type="revolute">', '<joint name="roll" type="floating">'),
     {}, "joint 'roll' is floating"),
    (HAND.replace("<box size=\"0.4 0.2 0.2\"/>", '<mesh filename="gripper.stl"/>'), {},
     "mesh 'gripper.stl' not found"),
    (HAND[:200], {}, "not XML"),
])
def test_bad_robot_sections_get_one_line_errors(tmp_path, roadway_path, urdf, robot, expected):
    assert expected in error_of(problem_file(tmp_path, roadway_path, urdf, **robot))


def test_an_unloadable_mesh_is_one_line_at_the_build(tmp_path, roadway_path):
    (tmp_path / "gripper.stl").write_text("not a mesh\n")
    path = problem_file(tmp_path, roadway_path,
                        HAND.replace("<box size=\"0.4 0.2 0.2\"/>",
                                     '<mesh filename="gripper.stl"/>'))
    problem = load_problem(path)
    with pytest.raises(ProblemError) as info:
        build_robot(problem)
    text = str(info.value)
    assert "\n" not in text and "robot.urdf:" in text
    assert "collision geometry cannot be loaded" in text and "gripper.stl" in text


def test_an_srdf_naming_an_unknown_link_is_refused(tmp_path, roadway_path):
    (tmp_path / "arm.srdf").write_text(
        '<robot name="x"><disable_collisions link1="turret" link2="nose"/></robot>')
    problem = load_problem(problem_file(tmp_path, roadway_path, srdf="arm.srdf"))
    with pytest.raises(ProblemError) as info:
        build_robot(problem)
    assert "robot.srdf:" in str(info.value) and "'nose', not a link of" in str(info.value)


def test_robot_urdf_replaces_the_arm_and_keeps_accelerations(roadway_problem, tmp_path):
    (tmp_path / "arm.urdf").write_text(HAND)
    problem = with_robot_urdf(roadway_problem, tmp_path / "arm.urdf")
    assert problem.robot.urdf.urdf == tmp_path / "arm.urdf" and problem.robot.urdf.srdf is None
    assert [j.max_acceleration for j in problem.robot.joints] == \
        [j.max_acceleration for j in roadway_problem.robot.joints]
    assert problem.robot.payload_capacity == roadway_problem.robot.payload_capacity
    assert problem.scene == roadway_problem.scene and problem.task == roadway_problem.task
    (tmp_path / "arm.srdf").write_text('<robot name="x"/>')
    assert with_robot_urdf(roadway_problem, tmp_path / "arm.urdf").robot.urdf.srdf == \
        tmp_path / "arm.srdf"


@pytest.mark.parametrize(("urdf", "expected"), [
    (None, "--robot-urdf: file not found"),
    (HAND.replace('<joint name="luff" type="revolute">', '<joint name="luff" type="prismatic">'
                  ).replace('lower="-0.9" upper="0.9"', 'lower="0.1" upper="0.9"'),
     "joint 2 (luff) is prismatic where the problem's arm has a revolute joint (j2)"),
    (HAND.replace('<link name="tcp"/>', '<link name="tool"/>').replace(
        '<child link="tcp"/>', '<child link="tool"/>'), "tcp_frame: 'tcp' is not a link of"),
])
def test_robot_urdf_errors_are_one_line(roadway_problem, tmp_path, urdf, expected):
    if urdf is not None:
        (tmp_path / "arm.urdf").write_text(urdf)
    with pytest.raises(ProblemError) as info:
        with_robot_urdf(roadway_problem, tmp_path / "arm.urdf")
    text = str(info.value)
    assert "\n" not in text and text.startswith("--robot-urdf: ") and expected in text, text
