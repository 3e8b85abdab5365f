"""MoveIt ``.scene`` files: the export's round trip, both layouts MoveIt writes, capsules, and
one-line errors naming the file and the line."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

from asdtrrt_ompl.errors import ProblemError
from asdtrrt_ompl.model.scene import Scene, SceneObject
from asdtrrt_ompl.model.scene_io import moveit_scene_text
from asdtrrt_ompl.problem.moveit_scene import (
    SCENE_OWN_NAMES,
    read_moveit_scene,
    rotation_of_quaternion,
    rpy_of_rotation,
)
from asdtrrt_ompl.problem.roadway import load_problem

#: The two shapes of the example of MoveIt's planning_scene.h (a box and a cylinder).
SHAPES = """2
box
0.1 0.2 0.3
0 1.0 0
0 0 0 1
1 0 0 0.5
cylinder
0.1 0.5
0.5 0 0
0 0 0 1
0 0 1 0.5
"""

#: The example, older layout (no object pose, no subframes).
OLD_FORMAT = "My PlanningScene\n* object\n" + SHAPES + ".\n"

#: The same, current layout: the object at (1, 0, 0) turned 90 deg about z, one subframe.
NEW_FORMAT = ("My PlanningScene\n* object\n1 0 0\n0 0 0.7071067811865476 0.7071067811865476\n"
              + SHAPES + "1\ntip\n0 0 0.1\n0 0 0 1\n.\n")


def _scene_file(tmp_path: Path, text: str, name: str = "s.scene") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def test_own_names_are_the_scenes_reserved_names():
    from asdtrrt_ompl.model.scene import RESERVED_NAMES

    assert set(SCENE_OWN_NAMES) == set(RESERVED_NAMES)


@pytest.mark.parametrize("rpy", [(0.1, 0.2, 0.3), (0.0, np.pi / 2, 0.0), (0.4, -np.pi / 2, 0.0),
                                 (-2.0, 0.5, 3.0)])
def test_rpy_of_a_rotation_rebuilds_it(rpy):
    import pinocchio as pin

    R = pin.rpy.rpyToMatrix(*rpy)
    q = pin.Quaternion(R)
    R2 = rotation_of_quaternion((q.x, q.y, q.z, q.w))
    np.testing.assert_allclose(R2, R, atol=1e-12)
    np.testing.assert_allclose(pin.rpy.rpyToMatrix(*rpy_of_rotation(R2)), R, atol=1e-12)


def test_both_layouts_read_to_the_same_shapes_where_the_poses_agree(tmp_path):
    _, old = read_moveit_scene(_scene_file(tmp_path, OLD_FORMAT, "old.scene"))
    assert [(o.name, o.shape, o.size) for o in old] == [
        ("object/0", "box", (0.1, 0.2, 0.3)), ("object/1", "cylinder", (0.1, 0.5))]
    assert old[0].xyz == (0.0, 1.0, 0.0) and old[1].xyz == (0.5, 0.0, 0.0)
    assert (old[0].line, old[1].line) == (4, 9)
    _, new = read_moveit_scene(_scene_file(tmp_path, NEW_FORMAT, "new.scene"))
    # Shape poses are relative to the object's: (0, 1, 0) turned 90 deg about z is (-1, 0, 0).
    np.testing.assert_allclose(new[0].xyz, (0.0, 0.0, 0.0), atol=1e-12)
    np.testing.assert_allclose(new[1].xyz, (1.0, 0.5, 0.0), atol=1e-12)
    np.testing.assert_allclose(new[0].rpy, (0.0, 0.0, np.pi / 2), atol=1e-12)


def _capsule_scene() -> Scene:
    objects = [SceneObject("boom", "capsule", (0.1, 1.5), (1.0, 2.0, 3.0), (0.3, 0.4, 0.5)),
               SceneObject("ball", "sphere", (0.2,), (0.0, 0.5, 1.0)),
               SceneObject("post", "cylinder", (0.05, 2.0), (2.0, 0.0, 1.0), (0.0, np.pi / 2, 0))]
    return Scene.build(objects, np.zeros((0, 3)), 0.0)


def test_a_capsule_is_written_as_three_shapes_and_read_back_as_one(tmp_path):
    text = moveit_scene_text(_capsule_scene(), "caps")
    assert text.startswith("caps\n* boom\n") and text.endswith("\n.\n")
    _, read = read_moveit_scene(_scene_file(tmp_path, text))
    assert [(o.name, o.shape) for o in read] == [("boom", "capsule"), ("ball", "sphere"),
                                                  ("post", "cylinder")]
    for mine, back in zip(_capsule_scene().objects, read, strict=True):
        again = SceneObject(back.name, back.shape, back.size, back.xyz, back.rpy)
        np.testing.assert_allclose(again.placement.homogeneous, mine.placement.homogeneous,
                                   atol=1e-12)
        np.testing.assert_allclose(back.size, mine.size, rtol=0, atol=0)


def _problem_with(tmp_path: Path, roadway_path: Path, scene_file: Path, mode: str | None, *,
                  keep=True, contacts=True) -> Path:
    data = yaml.safe_load(roadway_path.read_text())
    if not keep:
        data["scene"]["obstacles"] = []
    if not contacts:  # the task's supports are obstacles a replacing scene may not hold
        data["task"].pop("contacts", None)
    data["scene"]["point_cloud"] = None
    data["scene"]["moveit_scene"] = (str(scene_file) if mode is None
                                     else {"file": str(scene_file), "mode": mode})
    path = tmp_path / "problem.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def _world_of(problem) -> dict[str, SceneObject]:
    return {o.name: o for o in Scene.from_spec(problem.scene, problem.pipe).objects}


def test_export_then_import_gives_the_same_obstacles(tmp_path, roadway_path):
    original = load_problem(roadway_path)
    mine = _world_of(original)
    exported = _scene_file(tmp_path, moveit_scene_text(Scene.from_spec(original.scene,
                                                                       original.pipe)))
    text = exported.read_text()
    assert all(f"* {name}\n" in text for name in mine) and text.endswith("\n.\n")
    back = _world_of(load_problem(_problem_with(tmp_path, roadway_path, exported, "replace",
                                                keep=False)))
    assert list(back) == list(mine)          # names and order (the problem's own first)
    for name, o in mine.items():
        b = back[name]
        assert (b.shape, b.size) == (o.shape, o.size), name
        np.testing.assert_allclose(b.placement.homogeneous, o.placement.homogeneous,
                                   atol=1e-12, err_msg=name)


def test_add_mode_adds_and_refuses_a_name_used_twice(tmp_path, roadway_path):
    extra = _scene_file(tmp_path, "extra\n* crate\n2.0 0.0 2.0\n0 0 0 1\n1\nbox\n0.5 0.5 0.5\n"
                                  "0 0 0\n0 0 0 1\n0 0 0 0\n0\n.\n")
    problem = load_problem(_problem_with(tmp_path, roadway_path, extra, None))
    names = [o.name for o in problem.scene.obstacles]
    assert names[-1] == "crate" and "drill_mast" in names
    clash = _scene_file(tmp_path, "clash\n* drill_mast\n2.0 0.0 2.0\n0 0 0 1\n1\nsphere\n0.5\n"
                                  "0 0 0\n0 0 0 1\n0 0 0 0\n0\n.\n", "clash.scene")
    with pytest.raises(ProblemError, match=r"clash\.scene: line 6: object 'drill_mast': the "
                                           r"name is used twice"):
        load_problem(_problem_with(tmp_path, roadway_path, clash, "add"))
    with pytest.raises(ProblemError, match=r"task\.contacts\.lift_support\[0\]: 'bin_floor' is "
                                           r"not an obstacle"):
        load_problem(_problem_with(tmp_path, roadway_path, clash, "replace"))
    replaced = load_problem(_problem_with(tmp_path, roadway_path, clash, "replace", contacts=False))
    assert [o.name for o in replaced.scene.obstacles] == ["drill_mast"]


@pytest.mark.parametrize(("text", "message"), [
    ("s\n* a\n1\nmesh\n3 1\n0 0 0\n1 0 0\n0 1 0\n0 1 2\n0 0 0\n0 0 0 1\n0 0 0 0\n.\n",
     r"line 4: object 'a': mesh shapes are not supported"),
    ("s\n* a\n1\nbox\n1 1\n0 0 0\n0 0 0 1\n0 0 0 0\n.\n",
     r"line 5: expected the box's dimensions \(3 numbers\), got '1 1'"),
    ("s\n* a\n1\nbox\n1 1 -1\n0 0 0\n0 0 0 1\n0 0 0 0\n.\n",
     r"line 5: object 'a': a box's dimensions must be positive"),
    ("s\n* a\n1\nsphere\n1\n0 0 0\n0 0 0 2\n0 0 0 0\n.\n",
     r"line 7: the sphere shape quaternion has norm 2, not 1"),
    ("s\n* a\n1\nsphere\n1\n0 0 x\n0 0 0 1\n0 0 0 0\n.\n",
     r"line 6: expected the sphere shape position \(x y z\) as numbers, got '0 0 x'"),
    ("s\n* a\n1\nsphere\n1\n0 0 0\n0 0 0 1\n0 0 0 0\n",
     r"line 8: the file ends where an object \('\* name'\) or the end of the scene \('\.'\) "
     r"was expected"),
    ("s\n* a\n1\nsphere\n1\n0 0 0\n0 0 0 1\n0 0 0 0\n.\nmore\n", r"line 10: text after the end"),
    ("s\n* a\nmany\n", r"line 3: expected the number of shapes of object 'a' \(a whole number\)"),
    ("s\n*\n", r"line 2: an object needs a name after"),
    ("s\n* a\n1\ntorus\n", r"line 4: object 'a': unknown shape type 'torus'"),
])
def test_bad_scene_files_get_one_line_naming_file_and_line(tmp_path, text, message):
    path = _scene_file(tmp_path, text, "bad.scene")
    with pytest.raises(ProblemError, match=r"bad\.scene: " + message) as info:
        read_moveit_scene(path)
    assert "\n" not in str(info.value)


def test_an_imported_obstacle_outside_the_roadway_is_refused(tmp_path, roadway_path):
    far = _scene_file(tmp_path, "far\n* rock\n0 40 2\n0 0 0 1\n1\nsphere\n0.5\n0 0 0\n0 0 0 1\n"
                                "0 0 0 0\n0\n.\n", "far.scene")
    with pytest.raises(ProblemError, match=r"far\.scene: line 6: object 'rock': \[0.0, 40000.0, "
                                           r"2000.0\] mm is not inside the roadway"):
        load_problem(_problem_with(tmp_path, roadway_path, far, "add"))
    with pytest.raises(ProblemError, match=r"scene\.moveit_scene\.mode: .*'nearby'"):
        load_problem(_problem_with(tmp_path, roadway_path, far, "nearby"))
    with pytest.raises(ProblemError, match=r"scene\.moveit_scene: file not found"):
        load_problem(_problem_with(tmp_path, roadway_path, tmp_path / "missing.scene", None))
