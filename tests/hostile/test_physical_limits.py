"""Inputs at the edges of the physical limits: what eq (22) leaves of the joint limits.

A pipe almost as heavy as the payload capacity (799.9 of 800 kg) once went through to a
retiming that printed nothing for over 400 s; now every joint speed and acceleration,
unloaded and derated, must be at least the least usable one (``MIN_SPEED``), checked at
load in one line.  The sweep compares the loader with that rule computed here from the
file's numbers, so any other form of the mistake (another joint, the accelerations, a
different capacity) fails too.
"""

from __future__ import annotations

import io
import math
from contextlib import redirect_stderr, redirect_stdout
from pathlib import Path

import pytest
import yaml

from asdtrrt_ompl.cli.main import main
from asdtrrt_ompl.errors import ProblemError
from asdtrrt_ompl.problem.roadway import load_problem
from asdtrrt_ompl.problem.roadway_rules import MIN_SPEED


def _write(tmp_path: Path, data: dict, name: str = "p.yaml") -> Path:
    path = tmp_path / name
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def _with(data: dict, mass=None, capacity=None, joint=None, key=None, value=None) -> dict:
    """``data`` (the roadway problem's content) with the values given."""
    if mass is not None:
        data["pipe"]["mass"] = mass
    if capacity is not None:
        data["robot"]["payload_capacity"] = capacity
    if joint is not None:
        data["robot"]["joints"][joint][key] = value
    return data


def _run(argv) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        code = main(argv)
    return code, out.getvalue(), err.getvalue()


def test_a_pipe_of_799_9_kg_is_refused_at_load_in_one_line(tmp_path, roadway_data):
    path = _write(tmp_path, _with(roadway_data, mass=799.9))
    out = tmp_path / "out"
    code, _, err = _run(["plan", str(path), "--out", str(out)])
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "pipe.mass" in lines[0] and "eq (22)" in lines[0], lines
    assert "0.0025 deg/s" in lines[0]
    assert not out.exists()


def test_a_pipe_of_760_kg_is_accepted(tmp_path, roadway_data):
    load_problem(_write(tmp_path, _with(roadway_data, mass=760)))


@pytest.mark.parametrize("joint, key, value", [(0, "max_velocity", 0.1),
                                               (2, "max_velocity", 1.0),
                                               (4, "max_acceleration", 0.01)])
def test_an_unusably_slow_joint_is_refused(tmp_path, joint, key, value, roadway_data):
    with pytest.raises(ProblemError, match=rf"robot\.joints\[{joint}\]\.{key}"):
        load_problem(_write(tmp_path, _with(roadway_data, joint=joint, key=key, value=value)))


def _expected_ok(data: dict) -> bool:
    """The rule, from the file's own numbers (deg, mm, kg)."""
    mass, capacity = data["pipe"]["mass"], data["robot"]["payload_capacity"]
    if mass >= capacity:
        return False
    share = 1.0 - mass / capacity
    kinds = [row["type"] for row in data["robot"]["dh"]]
    for kind, joint in zip(kinds, data["robot"]["joints"], strict=True):
        least = MIN_SPEED[kind]
        for key in ("max_velocity", "max_acceleration"):
            if joint[key] < least or joint[key] * share < least * (1 - 1e-12):
                return False
    return True


@pytest.mark.parametrize("mass, capacity", [
    (0, 800), (200, 800), (760, 800), (779.9, 800), (780.1, 800), (790, 800), (799.9, 800),
    (799.999, 800), (0.5, 1), (0.97, 1), (0.99, 1), (1e-3, 1e-3 * 1.001), (5000, 1e5),
    (99_000, 1e5), (800, 800), (801, 800)])
def test_the_loader_follows_the_rule_everywhere(tmp_path, mass, capacity, roadway_data):
    data = _with(roadway_data, mass=mass, capacity=capacity)
    assert "dh" in data["robot"] and len(data["robot"]["dh"]) == len(data["robot"]["joints"])
    path = _write(tmp_path, data)
    try:
        load_problem(path)
        accepted = True
    except ProblemError as exc:
        accepted = False
        assert "\n" not in str(exc) and "pipe.mass" in str(exc)
    assert accepted == _expected_ok(data), (mass, capacity)


def test_the_rule_is_about_the_slowest_derated_joint(roadway_data):
    # The shipped arm's slowest revolute joint is 20 deg/s: the heaviest usable pipe of an
    # 800 kg arm leaves it MIN_SPEED["revolute"].
    slowest = min(j["max_velocity"] for j in roadway_data["robot"]["joints"])
    heaviest = 800 * (1 - MIN_SPEED["revolute"] / slowest)
    assert math.isclose(heaviest, 780.0)


def test_a_point_cloud_seed_beyond_32_bits_is_refused(tmp_path, roadway_data):
    data = roadway_data
    assert "seed" in data["scene"]["point_cloud"]
    data["scene"]["point_cloud"]["seed"] = 2**32
    with pytest.raises(ProblemError, match=r"point_cloud\.seed"):
        load_problem(_write(tmp_path, data))
