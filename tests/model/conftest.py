"""The model tests' short names for the session's roadway problem, arm and scene."""

from __future__ import annotations

import pytest


@pytest.fixture(scope="session")
def problem(roadway_problem):
    return roadway_problem


@pytest.fixture(scope="session")
def robot(roadway_robot):
    return roadway_robot


@pytest.fixture(scope="session")
def scene(roadway_scene):
    return roadway_scene
