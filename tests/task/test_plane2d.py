"""problems/plane2d.yaml: loads, is a real maze (straight line blocked), AS-DTRRT solves it;
bad files give one-line errors naming file and field; ``benchmark/plane2d.py`` writes Table 2's
report through the benchmark machinery."""

from __future__ import annotations

import sqlite3
import subprocess
import sys
from pathlib import Path

import numpy as np
import ompl.base as ob
import ompl.util as ou
import pytest
import yaml

from asdtrrt_ompl import ASDTRRT
from asdtrrt_ompl.errors import ProblemError
from asdtrrt_ompl.ompl_bridge.plane2d import make_setup
from asdtrrt_ompl.problem.plane2d import load_plane2d, obstacle_cloud
from asdtrrt_ompl.task.plane2d import asdtrrt_params, make_environment

ou.setLogLevel(ou.LOG_WARN)
ROOT = Path(__file__).resolve().parents[2]
PLANE2D = ROOT / "problems" / "plane2d.yaml"


def test_loads_paper_protocol():
    p = load_plane2d(PLANE2D)
    b = p.benchmark
    assert (b.runs, b.time_limit, b.initial_step, b.max_iterations) == (50, 20.0, 10.0, 5000)
    assert p.low == (0.0, 0.0) and p.high == (100.0, 100.0)
    assert len(p.rectangles) and len(p.circles) and len(p.points)
    with pytest.raises(AttributeError):
        p.name = "other"  # frozen


def test_map_blocks_straight_line_and_checker_geometry():
    p = load_plane2d(PLANE2D)
    ss = make_setup(p)
    si = ss.getSpaceInformation()
    s, g = si.allocState(), si.allocState()
    s[0], s[1], g[0], g[1] = *p.start, *p.goal
    assert si.isValid(s) and si.isValid(g)
    assert not si.checkMotion(s, g)
    checker = si.getStateValidityChecker()
    r = p.rectangles[0]
    s[0], s[1] = (r.low[0] + r.high[0]) / 2, (r.low[1] + r.high[1]) / 2
    assert not si.isValid(s) and checker.clearance(s) < 0
    c = p.circles[0]
    s[0], s[1] = c.centre[0] + c.radius + 1.0, c.centre[1]
    assert checker.clearance(s) <= 1.0 + 1e-9
    # the cloud lies on obstacle outlines: zero clearance, or negative where obstacles overlap
    cloud = obstacle_cloud(p)
    clearances = []
    for x in cloud:
        s[0], s[1] = x
        clearances.append(checker.clearance(s))
    clearances = np.array(clearances)
    assert np.all(clearances < 1e-9)
    assert np.mean(np.abs(clearances) < 1e-9) > 0.9


def test_asdtrrt_solves_plane2d():
    p = load_plane2d(PLANE2D)
    ss = make_setup(p)
    planner = ASDTRRT(ss.getSpaceInformation(), seed=2, **asdtrrt_params(p))
    ss.setPlanner(planner)
    assert ss.solve(p.benchmark.time_limit) == ob.PlannerStatus.EXACT_SOLUTION
    path = ss.getSolutionPath()
    si = ss.getSpaceInformation()
    states = [path.getState(i) for i in range(path.getStateCount())]
    assert all(si.checkMotion(a, b) for a, b in zip(states, states[1:], strict=False))
    assert np.allclose([states[0][0], states[0][1]], p.start)
    assert np.allclose([states[-1][0], states[-1][1]], p.goal)
    straight = np.hypot(*np.subtract(p.goal, p.start))
    assert straight < path.length() < 3 * straight
    assert planner.counters["environment queries"] > 0


def test_environment_counts_cloud_points():
    p = load_plane2d(PLANE2D)
    env = make_environment(p)
    r = p.rectangles[0]
    on_edge = np.array([(r.low[0] + r.high[0]) / 2, r.low[1]])
    assert env.obstacle_count(on_edge, 5.0) >= 9  # about 10 mm of outline at 1 mm spacing
    assert env.obstacle_count(np.array(p.start), 1.0) == 0


def _write(tmp_path, data, name="bad.yaml"):
    path = tmp_path / name
    path.write_text(data if isinstance(data, str) else yaml.safe_dump(data))
    return path


def _base():
    return yaml.safe_load(PLANE2D.read_text())


@pytest.mark.parametrize(
    ("edit", "field", "words"),
    [
        (lambda d: d.update(colour="red"), "colour", "unknown field"),
        (lambda d: d["benchmark"].update(rnus=3), "benchmark.rnus", "unknown field"),
        (lambda d: d.pop("start"), "start", "missing required field"),
        (lambda d: d["benchmark"].update(runs=2.5), "benchmark.runs", "integer"),
        (lambda d: d["benchmark"].update(time_limit=-1), "benchmark.time_limit", "positive"),
        (lambda d: d.update(goal=[90]), "goal", "expected 2 numbers"),
        (lambda d: d.update(goal=[150, 50]), "goal", "outside the bounds"),
        (lambda d: d.update(start=[50, 60]), "start", "inside an obstacle"),
        (
            lambda d: d["obstacles"]["circles"][1].update(radius="big"),
            "obstacles.circles[1].radius",
            "expected a number",
        ),
        (
            lambda d: d["obstacles"]["rectangles"][0].update(high=[1, 1]),
            "obstacles.rectangles[0].high",
            "must exceed low",
        ),
        (
            lambda d: d["obstacles"]["points"]["xy"].append([1, "x"]),
            "obstacles.points.xy[12][1]",
            "expected a number",
        ),
        (lambda d: d["bounds"].update(high=[0, 100]), "bounds.high", "must exceed low"),
    ],
)
def test_bad_files_give_one_line_errors(tmp_path, edit, field, words):
    data = _base()
    edit(data)
    path = _write(tmp_path, data)
    with pytest.raises(ProblemError) as info:
        load_plane2d(path)
    msg = str(info.value)
    assert "\n" not in msg
    assert msg.startswith(f"{path}: {field}: "), msg
    assert words in msg


def test_bad_yaml_and_missing_file(tmp_path):
    path = _write(tmp_path, "name: [unclosed\n")
    with pytest.raises(ProblemError, match="invalid YAML"):
        load_plane2d(path)
    with pytest.raises(ProblemError, match="file not found"):
        load_plane2d(tmp_path / "nope.yaml")


def _plane2d_py(*args):
    return subprocess.run([sys.executable, str(ROOT / "benchmark" / "plane2d.py"), *args],
                          cwd=ROOT, capture_output=True, text=True, timeout=300)


@pytest.mark.slow
def test_plane2d_py_report(tmp_path):
    out = tmp_path / "report"
    done = _plane2d_py("--runs", "2", "--time", "2", "--seed", "3", "--out", str(out),
                       "--planners", "ASDTRRT,ASDTRRT-fixedStep,RRTstar,RRTConnect")
    assert done.returncode == 0, done.stderr[-3000:]
    for name in ("table.md", "table.csv", "targets.md", "trees.png", "plane2d.db",
                 "command.txt", "logs/plane2d.s0.log", "logs/rrtstar-same-time-plane2d.s0.log"):
        assert (out / name).exists(), name
    assert not (out / "benchmark.db").exists()
    table = (out / "table.md").read_text()
    for planner in ("ASDTRRT", "ASDTRRT-fixedStep", "RRTstar", "RRTConnect", "RRTstar-sameTime"):
        assert f"| {planner} |" in table
    assert "ASDTRRT-noAPF" not in table
    targets = (out / "targets.md").read_text()
    # Met or missed where both planners ran; N/A (every target reported) where one did not.
    assert targets.count("| PASS |") + targets.count("| MISS |") == 6
    assert targets.count("| N/A |") == 5
    assert "issue" not in targets.lower()
    # trees.png repeats each AS-DTRRT variant's run 0 with its recorded seed: no mismatch.
    assert "repeated with path" not in done.stderr
    with sqlite3.connect(out / "plane2d.db") as conn:
        rows = conn.execute("SELECT p.name, COUNT(*) FROM runs r JOIN plannerConfigs p "
                            "ON r.plannerid = p.id GROUP BY p.name").fetchall()
    assert dict(rows) == {f"geometric_{n}": 2 for n in (
        "ASDTRRT", "ASDTRRT-fixedStep", "RRTstar", "RRTConnect", "RRTstar-sameTime")}


@pytest.mark.slow
def test_plane2d_py_bad_input_is_one_line(tmp_path, roadway_path):
    bad = _plane2d_py("--planners", "ASDTRRT,Nope", "--out", str(tmp_path))
    assert bad.returncode == 2 and len(bad.stderr.strip().splitlines()) == 1
    assert "unknown planner(s) Nope" in bad.stderr
    roadway = _plane2d_py("--problem", str(roadway_path),
                          "--out", str(tmp_path))
    assert roadway.returncode == 2 and "not a 2-D map" in roadway.stderr
