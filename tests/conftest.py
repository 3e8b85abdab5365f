"""Test-session settings and fixtures shared by every test module.

The test folders mirror the package's subpackages (``tests/model`` tests
``asdtrrt_ompl/model``, ...).  The roadway problem, its robot, scene and world are built
once per session here (building the world's distance grids takes about a second), and so
is the whole task's plan at seed 1, both as objects and as the ``plan`` command's output
directory (planning takes seconds).

Tiers: ``python -m pytest -m "not slow"`` is the fast tier; it leaves out the tests marked
``slow`` (pyproject.toml registers the marker): each of them took a CPU-second or more (a
benchmark script, a campaign of worker processes, a plan of its own, long fuzzing).
``python -m pytest`` runs everything.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import matplotlib
import numpy as np
import pytest

# Tests draw pictures; they never need a display.
matplotlib.use("Agg")

_EXIT_STATUS: list[int] = []


def pytest_sessionfinish(session, exitstatus):
    _EXIT_STATUS.append(int(exitstatus))


def pytest_unconfigure(config):
    # nanobind prints "leaked instances" reports for OMPL objects at interpreter exit
    # (noise, see docs/ompl-2.0.1-notes.md); leave right after pytest's own summary so that the
    # summary stays the last thing a reader (or CI) sees.  The exit status is pytest's.
    if _EXIT_STATUS:
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(_EXIT_STATUS[-1])


REPO = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="session")
def repo_root() -> Path:
    return REPO


@pytest.fixture(scope="session")
def roadway_path() -> Path:
    return REPO / "problems" / "roadway.yaml"


@pytest.fixture(scope="session")
def plane2d_path() -> Path:
    return REPO / "problems" / "plane2d.yaml"


@pytest.fixture
def roadway_data(roadway_path) -> dict:
    """The content of ``problems/roadway.yaml``, parsed afresh for each test (edit it)."""
    import yaml

    return yaml.safe_load(roadway_path.read_text())


@pytest.fixture(scope="session")
def roadway_problem(roadway_path):
    from asdtrrt_ompl.problem.roadway import load_problem

    return load_problem(roadway_path)


@pytest.fixture(scope="session")
def roadway_world(roadway_problem):
    """Robot, scene, both checkers and the key configurations of the roadway problem."""
    from asdtrrt_ompl.collision.world import build_world

    return build_world(roadway_problem)


@pytest.fixture(scope="session")
def roadway_robot(roadway_world):
    return roadway_world.robot


@pytest.fixture(scope="session")
def roadway_scene(roadway_world):
    return roadway_world.scene


@pytest.fixture(scope="session")
def roadway_plan(roadway_problem):
    """The whole task planned once for the session, as ``plan --seed 1`` plans it:
    :func:`asdtrrt_ompl.plan_task` with AS-DTRRT, seed 1, TOPP-RA, the problem's time limit
    (a :class:`~asdtrrt_ompl.api.PlanResult`; its ``task`` is the ``run_task`` result).
    Tests that only read a plan share it; planning takes seconds."""
    from asdtrrt_ompl import plan_task

    return plan_task(roadway_problem, planner="ASDTRRT", seed=1)


@pytest.fixture(scope="session")
def task_plans(roadway_problem, roadway_plan):
    """``run_task`` results of the whole task with AS-DTRRT, seed 1, at the problem's own
    safety section and time limit, under both retimers: ``roadway_plan``'s and the same
    path retimed by the quintic law."""
    from asdtrrt_ompl.task.plan import find_planner_config, run_task

    quintic = run_task(roadway_problem, find_planner_config("ASDTRRT"), 1,
                       roadway_problem.benchmark.time_limit, "quintic")
    assert quintic.success, quintic.message
    return {"toppra": roadway_plan.task, "quintic": quintic}


@pytest.fixture(scope="session")
def roadway_plan_dir(tmp_path_factory, roadway_path):
    """``python -m asdtrrt_ompl plan problems/roadway.yaml --seed 1 --out DIR`` run once for
    the session as a user runs it: ``(DIR, everything it printed)``.  A subprocess: OMPL
    logs from C++ straight to the file descriptors.  Tests read it (and copy it to damage
    it); none writes into it.  Under the usual umask 022: the modes it writes are tested."""
    out = tmp_path_factory.mktemp("roadway-plan") / "plan"
    umask = os.umask(0o022)
    try:
        done = subprocess.run([sys.executable, "-m", "asdtrrt_ompl", "plan", str(roadway_path),
                               "--seed", "1", "--out", str(out)],
                              capture_output=True, text=True, timeout=900, cwd=REPO)
    finally:
        os.umask(umask)
    printed = done.stdout + done.stderr
    assert done.returncode == 0, printed
    return out, printed


class IndependentDistances:
    """Every pair's exact distance at a configuration with Pinocchio and coal alone: every
    robot body (the pipe only when ``attached``) against every scene object (the grasp pipe
    not once it is attached) and the point cloud's OcTree, and the robot model's own self
    pairs.  Nothing of the package's checker: the oracle of the clearance tests.

    Attributes
    ----------
    pairs : list of (str, str, bool)
        (body, obstacle or body, self pair) in the order :meth:`distances` returns.
    """

    def __init__(self, robot, scene, attached: bool):
        import pinocchio as pin

        self._pin = pin
        self.model, self.data = robot.model, robot.model.createData()
        gm = pin.GeometryModel()
        bodies = [o.name for o in robot.collision_model.geometryObjects
                  if o.name != "pipe" or attached]
        for o in robot.collision_model.geometryObjects:
            if o.name in bodies:
                gm.addGeometryObject(pin.GeometryObject(o))
        obstacles = []
        for o in scene.objects:
            if attached and o.name == "grasp_pipe":
                continue
            gm.addGeometryObject(pin.GeometryObject(o.name, 0, o.placement, o.geometry))
            obstacles.append(o.name)
        if scene.octree is not None:
            gm.addGeometryObject(pin.GeometryObject("point_cloud", 0, pin.SE3.Identity(),
                                                    scene.octree))
            obstacles.append("point_cloud")
        self.pairs = []
        for b in bodies:
            for o in obstacles:
                gm.addCollisionPair(pin.CollisionPair(gm.getGeometryId(b), gm.getGeometryId(o)))
                self.pairs.append((b, o, False))
        for a, b in robot.self_collision_pairs(attached):
            gm.addCollisionPair(pin.CollisionPair(gm.getGeometryId(a), gm.getGeometryId(b)))
            self.pairs.append((a, b, True))
        self.gm, self.gd = gm, gm.createData()

    def distances(self, q) -> np.ndarray:
        """Exact signed distance [m] of every pair of :attr:`pairs` at ``q``."""
        self._pin.computeDistances(self.model, self.data, self.gm, self.gd,
                                   np.asarray(q, dtype=float))
        return np.array([r.min_distance for r in self.gd.distanceResults])


@pytest.fixture(scope="session")
def independent_distances():
    """:class:`IndependentDistances` (call it with robot, scene, attached)."""
    return IndependentDistances
