"""The command line: check, export (rebuilt by a third party), workspace, error handling."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import coal
import numpy as np
import pinocchio as pin
import pytest
import yaml

from asdtrrt_ompl.cli.main import main
from asdtrrt_ompl.collision.checker import CollisionChecker
from asdtrrt_ompl.model.robot import Robot
from asdtrrt_ompl.model.scene import Scene
from asdtrrt_ompl.problem.roadway import load_problem

ROOT = Path(__file__).resolve().parents[2]
EXPORT_FILES = ("robot.urdf", "robot.srdf", "kinematics.yaml", "ompl_planning.yaml",
                "ompl_planning_humble.yaml", "pipe.urdf", "joint_limits.yaml",
                "joint_limits_pipe_attached.yaml", "scene.json", "scene.scene",
                "scene_points.npy", "scene_points.pcd", "scene_points.bt")


@pytest.mark.slow
def test_check_passes_on_the_shipped_problem(capsys, roadway_path):
    assert main(["check", str(roadway_path)]) == 0
    out = capsys.readouterr().out
    for name in ("a1", "c1", "c2", "a2", "f", "d", "e"):
        assert f"task     {name}" in out
    assert "check passed" in out


@pytest.mark.slow
def test_check_as_a_module_exits_zero_and_prints_no_library_noise(roadway_path):
    done = subprocess.run([sys.executable, "-m", "asdtrrt_ompl", "check", str(roadway_path)],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert "leaked" not in done.stderr


def test_check_fails_with_one_line_naming_an_unreachable_key_pose(tmp_path, capsys,
                                                                  roadway_path):
    data = yaml.safe_load(roadway_path.read_text())
    data["task"]["key_poses"]["e"]["tcp"] = [2400, 2720, 4500]   # above reach, under roof
    bad = tmp_path / "unreachable.yaml"
    bad.write_text(yaml.safe_dump(data, sort_keys=False))
    assert main(["check", str(bad)]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("check failed: key pose e:")


def test_bad_problem_file_exits_2_with_one_line(tmp_path, capsys, roadway_path):
    data = yaml.safe_load(roadway_path.read_text())
    data["pipe"]["length"] = -1
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(data, sort_keys=False))
    assert main(["check", str(bad)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [f"error: {bad}: pipe.length: must be positive, got -1"]


def _shape(entry):
    kind, size = entry["type"], entry["size"]
    if kind == "box":
        return coal.Box(*size)
    if kind == "sphere":
        return coal.Sphere(size[0])
    if kind == "cylinder":
        return coal.Cylinder(size[0], size[1])
    return coal.Capsule(size[0], size[1])


def _third_party_world(directory: Path):
    """Rebuild the collision world from the exported files with Pinocchio and coal only."""
    model = pin.buildModelFromUrdf(str(directory / "robot.urdf"))
    gmodel = pin.buildGeomFromUrdf(model, str(directory / "robot.urdf"), pin.COLLISION)
    robot_ids = [i for i, g in enumerate(gmodel.geometryObjects) if "pipe" not in g.name]
    scene = json.loads((directory / "scene.json").read_text())
    assert scene["units"] == "m"
    scene_ids = []
    for entry in scene["obstacles"]:
        placement = pin.SE3(pin.rpy.rpyToMatrix(np.array(entry["rpy"])),
                            np.array(entry["xyz"]))
        scene_ids.append(gmodel.addGeometryObject(
            pin.GeometryObject(entry["name"], 0, placement, _shape(entry))))
    cloud = scene["point_cloud"]
    points = np.load(directory / cloud["file"])
    octree = coal.makeOctree(points, cloud["resolution"])
    scene_ids.append(gmodel.addGeometryObject(
        pin.GeometryObject("cloud", 0, pin.SE3.Identity(), octree)))
    for r in robot_ids:
        for s in scene_ids:
            gmodel.addCollisionPair(pin.CollisionPair(r, s))
    return model, gmodel


def test_export_rebuilds_the_same_collision_world_with_pinocchio_and_coal_alone(tmp_path,
                                                                                roadway_path):
    out = tmp_path / "export"
    assert main(["export", str(roadway_path), "--out", str(out)]) == 0
    assert sorted(p.name for p in out.iterdir()) == sorted(EXPORT_FILES)
    for name in EXPORT_FILES:
        assert (out / name).stat().st_size > 0
    # MoveIt's .scene: every obstacle of scene.json, one object each, closed by '.'.
    scene_text = (out / "scene.scene").read_text()
    names = [o["name"] for o in json.loads((out / "scene.json").read_text())["obstacles"]]
    assert [line[2:] for line in scene_text.splitlines() if line.startswith("* ")] == names
    assert scene_text.splitlines()[-1] == "."
    model, gmodel = _third_party_world(out)
    assert model.nq == 6
    data, gdata = model.createData(), pin.GeometryData(gmodel)
    problem = load_problem(roadway_path)
    robot = Robot(problem.robot, problem.pipe)
    checker = CollisionChecker(robot, Scene.from_spec(problem.scene, problem.pipe),
                               pipe_attached=False)
    rng = np.random.default_rng(3)
    agree_free = agree_hit = 0
    for q in robot.random_configuration(rng, 300):
        theirs = pin.computeCollisions(model, data, gmodel, gdata, q, True)
        ours = checker.in_collision(q)
        if not ours:
            assert not theirs, q          # our "free" is free in the rebuilt world too
            agree_free += 1
        if theirs:
            assert ours, q                # anything they see collide, we see collide
            agree_hit += 1
    assert agree_free > 10 and agree_hit > 10


def test_workspace_writes_picture_and_csv(tmp_path, roadway_path):
    out = tmp_path / "ws"
    assert main(["workspace", str(roadway_path), "--samples", "400", "--out", str(out)]) == 0
    assert (out / "workspace.png").stat().st_size > 10_000
    lines = (out / "workspace.csv").read_text().splitlines()
    assert lines[0] == "set,x,y,z" and len(lines) > 400


@pytest.mark.parametrize("argv", [["workspace", "{problem}", "--samples", "0", "--out", "x"]])
def test_bad_arguments_exit_2(argv, roadway_path):
    with pytest.raises(SystemExit) as info:
        main([a.format(problem=roadway_path) for a in argv])
    assert info.value.code == 2


def test_export_and_workspace_never_replace_a_file(tmp_path, capsys, roadway_path):
    out = tmp_path / "ros"
    out.mkdir()
    (out / "notes.txt").write_text("mine")
    assert main(["export", str(roadway_path), "--out", str(out)]) == 0   # beside a user's file
    assert (out / "notes.txt").read_text() == "mine"
    (out / "robot.srdf").write_text("edited by hand")
    stamp = {p.name: p.stat().st_mtime_ns for p in out.iterdir()}
    capsys.readouterr()
    assert main(["export", str(roadway_path), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "exists" in err[0] and "never overwrites" in err[0]
    assert (out / "robot.srdf").read_text() == "edited by hand"
    assert {p.name: p.stat().st_mtime_ns for p in out.iterdir()} == stamp
    ws = tmp_path / "ws"
    ws.mkdir()
    (ws / "workspace.png").write_bytes(b"not ours")
    assert main(["workspace", str(roadway_path), "--samples", "10", "--out", str(ws)]) == 2
    assert (ws / "workspace.png").read_bytes() == b"not ours"
    assert not (ws / "workspace.csv").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["ros", "ws"]   # no temp dirs left


def test_version(capsys):
    import tomllib

    import asdtrrt_ompl

    declared = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["version"]
    assert asdtrrt_ompl.__version__ == declared
    with pytest.raises(SystemExit) as info:
        main(["--version"])
    assert info.value.code == 0
    assert capsys.readouterr().out.strip() == f"asdtrrt {declared}"
    done = subprocess.run([sys.executable, "-m", "asdtrrt_ompl", "--version"],
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 0 and done.stdout.strip() == f"asdtrrt {declared}"


def test_every_option_has_help_and_the_description_is_plain_text():
    import argparse

    from asdtrrt_ompl.cli.main import build_parser

    parser = build_parser()
    assert "``" not in (parser.description or "") and "``" not in (parser.epilog or "")
    (sub,) = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    assert {"check", "workspace", "export", "plan", "view"} <= set(sub.choices)
    for name, command in sub.choices.items():
        assert command.description and "``" not in command.description, name
        for action in command._actions:
            if isinstance(action, argparse._HelpAction):
                continue
            assert action.help and action.help.strip(), f"{name} {action.dest}"
    for action in parser._actions:
        assert action.help, action.dest


def test_ompl_info_lines_only_when_verbose():
    import ompl.util as ou

    from asdtrrt_ompl.cli.main import _set_ompl_log_level

    try:
        _set_ompl_log_level(True)
        assert ou.getLogLevel() == ou.LogLevel.LOG_INFO
        _set_ompl_log_level(False)
        assert ou.getLogLevel() == ou.LogLevel.LOG_WARN
    finally:
        ou.setLogLevel(ou.LogLevel.LOG_WARN)
