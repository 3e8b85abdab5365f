"""Test-session settings and fixtures shared by every test module.

The test folders mirror the package's subpackages (``tests/model`` tests
``asdtrrt_ompl/model``, ...).  The roadway problem, its robot, scene and world are built
once per session here (building the world's distance grids takes about a second).
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

import matplotlib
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
