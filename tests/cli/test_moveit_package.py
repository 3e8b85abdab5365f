"""``export --moveit-package DIR``: the MoveIt 2 config package, checked against MoveIt's
conventions by parsing (no ROS runs here).

What is checked is what ``moveit_configs_utils`` (``MoveItConfigsBuilder`` and
``moveit_configs_utils/launches.py``) reads from a ``<robot>_moveit_config`` package: its
``package.xml`` name, ``.setup_assistant``'s URDF and SRDF, ``config/kinematics.yaml``,
``joint_limits.yaml``, ``*_planning.yaml``, ``moveit_controllers.yaml`` (picked before
``ros2_controllers.yaml``), ``ros2_controllers.yaml`` and ``moveit.rviz``; and that every
file parses, the joints agree with the URDF, and the SRDF's virtual joint is sound.
"""

from __future__ import annotations

import ast
import re
import xml.etree.ElementTree as ET
from pathlib import Path

import pinocchio as pin
import pytest
import yaml

from asdtrrt_ompl.cli.main import build_parser, main
from asdtrrt_ompl.model.moveit_package import LAUNCHES
from asdtrrt_ompl.problem.urdf_tree import link_tree

ROBOT = "pipe_installer_6dof"
PACKAGE = f"{ROBOT}_moveit_config"
#: The ROS packages whose nodes the generators of moveit_configs_utils/launches.py start.
STARTED_BY_GENERATORS = ("moveit_ros_move_group", "robot_state_publisher", "rviz2",
                         "controller_manager", "tf2_ros")
#: Files of the package (relative paths).
FILES = sorted(["package.xml", "CMakeLists.txt", ".setup_assistant",
                *[f"launch/{n}" for n in LAUNCHES],
                *[f"config/{n}" for n in (f"{ROBOT}.urdf", f"{ROBOT}.srdf", "kinematics.yaml",
                                          "joint_limits.yaml", "ompl_planning.yaml",
                                          "moveit_controllers.yaml", "ros2_controllers.yaml",
                                          "initial_positions.yaml", "moveit.rviz")]])


@pytest.fixture(scope="module")
def package(tmp_path_factory, roadway_path) -> Path:
    where = tmp_path_factory.mktemp("ws") / "src" / "pkg"
    assert main(["export", str(roadway_path), "--moveit-package", str(where)]) == 0
    return where


def _files(root: Path) -> list[str]:
    return sorted(str(p.relative_to(root)) for p in root.rglob("*") if p.is_file())


def _movable(urdf: ET.Element) -> list[str]:
    return [j.get("name") for j in urdf.findall("joint") if j.get("type") != "fixed"]


def test_the_package_holds_exactly_its_files(package):
    assert _files(package) == FILES


def test_package_xml_is_format_3_and_names_what_the_launch_files_need(package):
    root = ET.parse(package / "package.xml").getroot()
    assert root.tag == "package" and root.get("format") == "3"
    assert root.findtext("name") == PACKAGE
    assert re.fullmatch(r"[a-z][a-z0-9_]*", PACKAGE) and "__" not in PACKAGE
    assert root.findtext("buildtool_depend") == "ament_cmake"
    assert root.findtext("export/build_type") == "ament_cmake"
    assert "@" in root.find("maintainer").get("email")
    deps = {el.text for el in root.findall("exec_depend")}
    imported = set()
    for name in LAUNCHES:
        tree = ast.parse((package / "launch" / name).read_text())
        imported |= {n.module.split(".")[0] for n in ast.walk(tree)
                     if isinstance(n, ast.ImportFrom)}
        imported |= {a.name.split(".")[0] for n in ast.walk(tree) if isinstance(n, ast.Import)
                     for a in n.names}
    assert imported == {"moveit_configs_utils"}
    assert imported <= deps
    assert set(STARTED_BY_GENERATORS) <= deps
    # The plugins the config files name: KDL, OMPL, the simple controller manager, the
    # controllers, the mock hardware, RViz's MotionPlanning display.
    assert {"moveit_kinematics", "moveit_planners", "moveit_simple_controller_manager",
            "joint_trajectory_controller", "joint_state_broadcaster", "hardware_interface",
            "moveit_ros_visualization"} <= deps


def test_cmakelists_installs_config_launch_and_setup_assistant(package):
    text = (package / "CMakeLists.txt").read_text()
    assert f"project({PACKAGE})" in text and "find_package(ament_cmake REQUIRED)" in text
    assert "ament_package()" in text
    for what in ("install(DIRECTORY launch DESTINATION share/${PROJECT_NAME})",
                 "install(DIRECTORY config DESTINATION share/${PROJECT_NAME})",
                 "install(FILES .setup_assistant DESTINATION share/${PROJECT_NAME})"):
        assert what in text


def test_launch_files_use_moveit_configs_builder_on_this_package(package):
    for name, (generator, _) in LAUNCHES.items():
        text = (package / "launch" / name).read_text()
        ast.parse(text)
        assert f'MoveItConfigsBuilder("{ROBOT}", package_name="{PACKAGE}").to_moveit_configs()' \
            in text
        assert f"from moveit_configs_utils.launches import {generator}\n" in text
        assert f"return {generator}(moveit_config)" in text


def test_every_yaml_parses_and_setup_assistant_names_the_urdf_and_srdf(package):
    for path in sorted(package.rglob("*.yaml")) + [package / ".setup_assistant",
                                                    package / "config" / "moveit.rviz"]:
        assert isinstance(yaml.safe_load(path.read_text()), dict), path
    sa = yaml.safe_load((package / ".setup_assistant").read_text())
    config = sa["moveit_setup_assistant_config"]
    # MoveIt 2's Setup Assistant's keys, and the older MoveItConfigsBuilder's.
    for urdf, srdf in (("urdf", "srdf"), ("URDF", "SRDF")):
        assert config[urdf] == {"package": PACKAGE, "relative_path": f"config/{ROBOT}.urdf"}
        assert config[srdf] == {"relative_path": f"config/{ROBOT}.srdf"}
    for rel in (config["urdf"]["relative_path"], config["srdf"]["relative_path"]):
        assert (package / rel).is_file()
    # moveit_configs_utils finds pipelines as config/<name>_planning.yaml, controllers as
    # config/<name>_controllers.yaml ("moveit" before the others).
    planning = [p.name for p in (package / "config").iterdir()
                if re.match(r"^(.*)_planning.yaml$", p.name)]
    assert planning == ["ompl_planning.yaml"]
    controllers = sorted(p.name for p in (package / "config").iterdir()
                         if re.match(r"^(.*)_controllers.yaml$", p.name))
    assert controllers == ["moveit_controllers.yaml", "ros2_controllers.yaml"]


def test_controller_and_initial_joints_are_exactly_the_urdfs_movable_joints(package):
    urdf = ET.parse(package / "config" / f"{ROBOT}.urdf").getroot()
    movable = _movable(urdf)
    assert movable == [f"j{i}" for i in range(1, 7)]
    config = package / "config"
    moveit = yaml.safe_load((config / "moveit_controllers.yaml").read_text())
    ros2 = yaml.safe_load((config / "ros2_controllers.yaml").read_text())
    initial = yaml.safe_load((config / "initial_positions.yaml").read_text())
    names = moveit["moveit_simple_controller_manager"]["controller_names"]
    assert names == ["arm_controller"]
    assert moveit["moveit_simple_controller_manager"]["arm_controller"]["joints"] == movable
    assert ros2["arm_controller"]["ros__parameters"]["joints"] == movable
    assert set(names) | {"joint_state_broadcaster"} == \
        set(ros2["controller_manager"]["ros__parameters"]) - {"update_rate"}
    assert list(initial["initial_positions"]) == movable
    limits = yaml.safe_load((config / "joint_limits.yaml").read_text())["joint_limits"]
    assert list(limits) == movable
    for joint, value in initial["initial_positions"].items():
        assert limits[joint]["min_position"] <= value <= limits[joint]["max_position"]
    (system,) = urdf.findall("ros2_control")
    assert system.find("hardware/plugin").text == "mock_components/GenericSystem"
    assert [j.get("name") for j in system.findall("joint")] == movable
    for joint in system.findall("joint"):
        assert float(joint.find("state_interface/param").text) == \
            initial["initial_positions"][joint.get("name")]


def test_the_package_urdf_still_loads_and_the_srdf_fits_it(package):
    path = package / "config" / f"{ROBOT}.urdf"
    model = pin.buildModelFromUrdf(str(path))
    assert model.nq == 6
    urdf = ET.parse(path).getroot()
    root_link = link_tree(urdf).root
    srdf = ET.parse(package / "config" / f"{ROBOT}.srdf").getroot()
    assert srdf.get("name") == urdf.get("name")
    # Rooted at world (MoveIt's planning frame): no virtual joint, so no world -> world.
    assert root_link == "world"
    for vj in srdf.findall("virtual_joint"):
        assert vj.get("child_link") == root_link != vj.get("parent_frame")
    assert srdf.findall("virtual_joint") == []
    (group,) = [g for g in srdf.findall("group") if g.get("name") == "arm"]
    kin = yaml.safe_load((package / "config" / "kinematics.yaml").read_text())
    ompl = yaml.safe_load((package / "config" / "ompl_planning.yaml").read_text())
    assert group.get("name") in kin and group.get("name") in ompl
    rviz = yaml.safe_load((package / "config" / "moveit.rviz").read_text())
    assert rviz["Visualization Manager"]["Global Options"]["Fixed Frame"] == root_link


def test_the_jazzy_layout_by_default_and_humble_on_request(package, tmp_path, roadway_path):
    jazzy = yaml.safe_load((package / "config" / "ompl_planning.yaml").read_text())
    assert "response_adapters" in jazzy and "planning_plugins" in jazzy
    humble_pkg = tmp_path / "humble"
    assert main(["export", str(roadway_path), "--moveit-package", str(humble_pkg),
                 "--ros-distro", "humble"]) == 0
    humble = yaml.safe_load((humble_pkg / "config" / "ompl_planning.yaml").read_text())
    assert humble["planning_plugin"] == "ompl_interface/OMPLPlanner"
    assert "AddTimeOptimalParameterization" in humble["request_adapters"]
    assert _files(humble_pkg) == FILES


def test_out_and_package_together_share_the_exported_files(tmp_path, roadway_path, capsys):
    out, pkg = tmp_path / "out", tmp_path / "pkg"
    assert main(["export", str(roadway_path), "--out", str(out),
                 "--moveit-package", str(pkg)]) == 0
    said = capsys.readouterr().out
    assert f"wrote {out}: " in said and f"wrote the MoveIt 2 config package {pkg}: " in said
    assert (pkg / "config" / f"{ROBOT}.srdf").read_bytes() == (out / "robot.srdf").read_bytes()
    for name in ("kinematics.yaml", "joint_limits.yaml", "ompl_planning.yaml"):
        assert (pkg / "config" / name).read_bytes() == (out / name).read_bytes()
    assert (pkg / "config" / f"{ROBOT}.urdf").read_text().startswith(
        (out / "robot.urdf").read_text()[:-len("</robot>\n")].rstrip())


def test_an_existing_file_is_never_replaced(tmp_path, roadway_path, capsys):
    pkg = tmp_path / "pkg"
    (pkg / "config").mkdir(parents=True)
    mine = pkg / "config" / "kinematics.yaml"
    mine.write_text("mine\n")
    assert main(["export", str(roadway_path), "--moveit-package", str(pkg)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [f"error: {mine} exists: export never overwrites a file (choose a new "
                   "--moveit-package directory)"]
    assert mine.read_text() == "mine\n" and _files(pkg) == ["config/kinematics.yaml"]


def test_a_new_package_goes_into_an_existing_directory_beside_other_files(tmp_path,
                                                                          roadway_path):
    pkg = tmp_path / "pkg"
    (pkg / "launch").mkdir(parents=True)
    (pkg / "README.md").write_text("mine\n")
    assert main(["export", str(roadway_path), "--moveit-package", str(pkg)]) == 0
    assert _files(pkg) == sorted(FILES + ["README.md"])
    assert not [p for p in pkg.iterdir() if p.name.startswith(".asdtrrt")]


def test_a_symlinked_config_directory_is_refused_before_any_work(tmp_path, roadway_path,
                                                                 capsys):
    pkg, elsewhere = tmp_path / "pkg", tmp_path / "elsewhere"
    pkg.mkdir()
    elsewhere.mkdir()
    (pkg / "config").symlink_to(elsewhere)
    assert main(["export", str(roadway_path), "--moveit-package", str(pkg)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [f"error: --moveit-package {pkg}: {pkg / 'config'} is a symlink; give a "
                   "new directory"]
    assert list(elsewhere.iterdir()) == [] and sorted(p.name for p in pkg.iterdir()) == \
        ["config"]


def test_export_without_an_output_is_one_line_and_exit_2(roadway_path, capsys):
    assert main(["export", str(roadway_path)]) == 2
    assert capsys.readouterr().err.strip().splitlines() == \
        ["error: export: give --out DIR, --moveit-package DIR or both"]


def test_export_help_lists_every_file_it_writes_and_the_options():
    from asdtrrt_ompl.cli.export import FILES as EXPORTED

    sub = next(a for a in build_parser()._actions if a.dest == "command")
    text = " ".join(sub.choices["export"].format_help().split())
    for name in EXPORTED:
        assert name in text, name
    for rel in FILES:
        assert rel.replace(ROBOT, "<robot>") in text, rel
    for flag in ("--out", "--moveit-package", "--ros-distro", "--robot-urdf"):
        assert flag in text


@pytest.mark.parametrize("name, named", [("ros2_controllers.yaml", "config/ros2_controllers.yaml"),
                                         ("demo.launch.py", "launch/demo.launch.py"),
                                         ("scene.json", "")])
def test_a_full_disk_is_one_line_naming_the_file_and_leaves_nothing(tmp_path, monkeypatch,
                                                                    capsys, roadway_path,
                                                                    name, named):
    import errno
    import os

    import asdtrrt_ompl.files as files

    real = files._write_all

    def write_all(fd, raw, target):
        if Path(target).name == name:
            os.close(fd)
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        real(fd, raw, target)
    monkeypatch.setattr(files, "_write_all", write_all)
    pkg = tmp_path / "pkg"
    assert main(["export", str(roadway_path), "--moveit-package", str(pkg)]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [f"error: cannot write {pkg / named if named else pkg}: "
                   "No space left on device"]
    assert list(tmp_path.iterdir()) == []


def test_a_urdf_arm_gets_its_own_joints_and_a_warning_for_an_srdf_without_groups(
        tmp_path, roadway_path, repo_root, capsys):
    hand = repo_root / "tests" / "data" / "hand_arm.urdf"
    pkg = tmp_path / "pkg"
    assert main(["export", str(roadway_path), "--robot-urdf", str(hand),
                 "--moveit-package", str(pkg)]) == 0
    err = capsys.readouterr().err
    assert "the SRDF has no planning group 'arm'" in err
    urdf = ET.parse(pkg / "config" / "hand_arm.urdf").getroot()
    movable = _movable(urdf)
    assert movable == ["slew", "luff", "telescope", "roll", "pitch", "yaw"]
    config = pkg / "config"
    assert yaml.safe_load((config / "ros2_controllers.yaml").read_text())[
        "arm_controller"]["ros__parameters"]["joints"] == movable
    assert list(yaml.safe_load((config / "initial_positions.yaml").read_text())[
        "initial_positions"]) == movable
    assert (config / "hand_arm.srdf").read_bytes() == \
        (repo_root / "tests" / "data" / "hand_arm.srdf").read_bytes()
    assert ET.parse(pkg / "package.xml").getroot().findtext("name") == "hand_arm_moveit_config"


def test_a_urdf_arm_without_an_srdf_gets_a_package_with_its_computed_srdf(
        tmp_path, roadway_path, repo_root):
    import shutil

    hand = tmp_path / "bare.urdf"
    shutil.copy(repo_root / "tests" / "data" / "hand_arm.urdf", hand)
    pkg = tmp_path / "pkg"
    assert main(["export", str(roadway_path), "--robot-urdf", str(hand),
                 "--moveit-package", str(pkg)]) == 0
    srdf = ET.parse(pkg / "config" / "hand_arm.srdf").getroot()
    assert [g.get("name") for g in srdf.findall("group")] == ["arm"]
    reasons = {d.get("reason") for d in srdf.findall("disable_collisions")}
    assert reasons and reasons <= {"Adjacent", "Default", "Always", "Never"}


@pytest.mark.parametrize("signum", [2, 15])
def test_a_signal_while_the_package_is_written_is_one_line_and_leaves_nothing(
        tmp_path, monkeypatch, capsys, roadway_path, signum):
    import os

    from asdtrrt_ompl.model import moveit_package

    real = moveit_package.launch_py

    def launch_py(*args):
        os.kill(os.getpid(), signum)      # the handler raises here, inside the staging
        return real(*args)
    monkeypatch.setattr(moveit_package, "launch_py", launch_py)
    pkg = tmp_path / "pkg"
    assert main(["export", str(roadway_path), "--moveit-package", str(pkg)]) == 128 + signum
    name = {2: "SIGINT", 15: "SIGTERM"}[signum]
    assert capsys.readouterr().err.strip().splitlines()[-1] == f"asdtrrt export: stopped by {name}"
    assert list(tmp_path.iterdir()) == []
