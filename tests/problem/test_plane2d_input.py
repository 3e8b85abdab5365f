"""The 2-D map loader on hostile input: impossible maps are refused at load in one line;
a map without obstacles is a valid problem."""

from __future__ import annotations

import copy
import time
from pathlib import Path

import numpy as np
import pytest
import yaml

from asdtrrt_ompl.errors import ProblemError
from asdtrrt_ompl.problem.plane2d import cloud_size, load_plane2d, obstacle_cloud

#: Seconds within which a bad input must be refused: a guard against the hangs of
#: 30-40 s seen before (not a speed test; the work takes a fraction of a second).
HANG = 10.0

ROOT = Path(__file__).resolve().parents[2]
PLANE2D = ROOT / "problems" / "plane2d.yaml"
BASE = yaml.safe_load(PLANE2D.read_text())


def _write(tmp_path: Path, edit) -> Path:
    data = copy.deepcopy(BASE)
    edit(data)
    path = tmp_path / "map.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def _refused(path: Path) -> str:
    start = time.monotonic()
    with pytest.raises(ProblemError) as info:
        load_plane2d(path)
    assert time.monotonic() - start < HANG
    message = str(info.value)
    assert "\n" not in message and len(message) < 400 and message.startswith(f"{path}: ")
    return message


IMPOSSIBLE = [
    ("bounds of 1e300", lambda d: d["bounds"].update(high=[1e300, 1e300]),
     "bounds.high[0]: must be at most 1e+09"),
    ("cloud spacing 1e-7", lambda d: d.update(cloud_spacing=1e-7),
     "cloud_spacing: 1e-07 mm would sample the obstacle outlines with"),
    ("resolution coarser than the thinnest obstacle", lambda d: d.update(collision_resolution=5),
     "collision_resolution: 5 mm is coarser than the thinnest obstacle, obstacles.points"),
    ("resolution coarser than a thin bar",
     lambda d: (d["obstacles"].pop("points"),
                d["obstacles"]["rectangles"].append({"low": [60, 10], "high": [61, 20]}),
                d.update(collision_resolution=2)),
     "2 mm is coarser than the thinnest obstacle, obstacles.rectangles[5] (1 mm across)"),
    ("resolution 1e-9", lambda d: d.update(collision_resolution=1e-9),
     "collision_resolution: 1e-09 mm is too fine for a map"),
    ("initial step 1e-12", lambda d: d["benchmark"].update(initial_step=1e-12),
     "benchmark.initial_step: 1e-12 mm is too small"),
    ("400-digit runs", lambda d: d["benchmark"].update(runs=10**400), "benchmark.runs:"),
    ("10010 point obstacles",
     lambda d: d["obstacles"]["points"].update(xy=[[1 + (i % 100) * 0.01, 60 + (i // 100) * 0.01]
                                                   for i in range(10_010)]),
     "obstacles: 10019 obstacles (at most 10000)"),
    ("start in an obstacle", lambda d: d.update(start=[20, 30]), "start: [20.0, 30.0] lies inside"),
]


@pytest.mark.slow
@pytest.mark.parametrize("label, edit, expected", IMPOSSIBLE, ids=[c[0] for c in IMPOSSIBLE])
def test_impossible_maps_are_refused_at_load(tmp_path, label, edit, expected):
    assert expected in _refused(_write(tmp_path, edit))


def test_the_shipped_map_passes_the_new_rules():
    p = load_plane2d(PLANE2D)
    assert p.collision_resolution <= 2 * p.point_radius
    assert cloud_size(p) == len(obstacle_cloud(p))


def test_a_roadway_problem_given_to_the_map_loader_names_the_kind(roadway_path):
    message = _refused(roadway_path)
    assert "this is a roadway problem" in message and "2-D map" in message


@pytest.mark.parametrize("edit", [
    lambda d: d.pop("obstacles"),
    lambda d: d.update(obstacles={}),
    lambda d: d.update(obstacles={"rectangles": [], "circles": []}),
], ids=["no obstacles key", "empty mapping", "empty lists"])
def test_a_map_without_obstacles_is_valid_and_can_be_planned_on(tmp_path, edit):
    import ompl.geometric as og

    from asdtrrt_ompl.ompl_bridge.plane2d import make_setup

    p = load_plane2d(_write(tmp_path, edit))
    assert p.rectangles == () and p.discs == ()
    cloud = obstacle_cloud(p)
    assert cloud.shape == (0, 2) and cloud_size(p) == 0
    ss = make_setup(p)
    ss.setPlanner(og.RRTConnect(ss.getSpaceInformation()))
    assert ss.solve(2.0)
    path = ss.getSolutionPath()
    states = np.array([[path.getState(i)[0], path.getState(i)[1]]
                       for i in range(path.getStateCount())])
    assert np.allclose(states[0], p.start) and np.allclose(states[-1], p.goal)
