"""The safety section and the task's contacts: read in SI, defaults, every bad value refused
in one line naming the file and the field, and --clearance validated the same way."""

from __future__ import annotations

import math
import time
from pathlib import Path

import pytest
from edited_problem import write_edited

from asdtrrt_ompl.errors import ProblemError
from asdtrrt_ompl.problem.roadway import load_problem
from asdtrrt_ompl.problem.safety import (
    DEFAULT_CLEARANCE_MM,
    DEFAULT_PIPE_SWING_DEG,
    DEFAULT_SELF_CLEARANCE_MM,
    with_clearance,
)


def _write(tmp_path: Path, roadway_path: Path, edit) -> Path:
    return write_edited(roadway_path, edit, tmp_path / "p.yaml")


def _refused(path: Path) -> str:
    with pytest.raises(ProblemError) as info:
        load_problem(path)
    message = str(info.value)
    assert "\n" not in message and message.startswith(str(path)), message
    return message


def test_the_shipped_section_in_si(roadway_path):
    p = load_problem(roadway_path)
    assert p.safety.clearance == pytest.approx(0.05)
    assert p.safety.self_clearance == pytest.approx(0.010)
    assert p.safety.pipe_swing == pytest.approx(math.radians(0.5))
    assert p.task.contacts.lift_support == ("bin_floor", "vehicle")
    assert p.task.contacts.place_support == ("bracket_arm_1", "bracket_arm_2")


def test_a_file_without_the_section_gets_the_positive_defaults(tmp_path, roadway_path):
    p = load_problem(_write(tmp_path, roadway_path, lambda d: d.pop("safety")))
    assert min(DEFAULT_CLEARANCE_MM, DEFAULT_SELF_CLEARANCE_MM, DEFAULT_PIPE_SWING_DEG) > 0
    assert p.safety.clearance == pytest.approx(DEFAULT_CLEARANCE_MM / 1000)
    assert p.safety.self_clearance == pytest.approx(DEFAULT_SELF_CLEARANCE_MM / 1000)
    assert p.safety.pipe_swing == pytest.approx(math.radians(DEFAULT_PIPE_SWING_DEG))
    partial = load_problem(_write(tmp_path, roadway_path,
                                  lambda d: d.update(safety={"clearance": 30})))
    assert partial.safety.clearance == pytest.approx(0.03)
    assert partial.safety.self_clearance == pytest.approx(DEFAULT_SELF_CLEARANCE_MM / 1000)


def test_zero_is_the_papers_setting(tmp_path, roadway_path):
    p = load_problem(_write(tmp_path, roadway_path, lambda d: d.update(
        safety={"clearance": 0, "self_clearance": 0, "pipe_swing_deg": 0})))
    assert (p.safety.clearance, p.safety.self_clearance, p.safety.pipe_swing) == (0, 0, 0)


@pytest.mark.parametrize("section, field, expected", [
    ({"clearance": -5}, "safety.clearance", "must be at least 0"),
    ({"clearance": "wide"}, "safety.clearance", "expected a number"),
    ({"clearance": float("nan")}, "safety.clearance", "must be finite"),
    ({"self_clearance": -1}, "safety.self_clearance", "must be at least 0"),
    ({"pipe_swing_deg": 60}, "safety.pipe_swing_deg", "must be at most 45"),
    ({"pipe_swing_deg": -1}, "safety.pipe_swing_deg", "must be at least 0"),
    ({"clearence": 50}, "safety.clearence", "unknown field"),
    ({"clearance": 2400}, "safety.clearance", "cannot be kept anywhere in the roadway"),
])
def test_bad_values_are_refused_naming_the_field(tmp_path, section, field, expected, roadway_path):
    message = _refused(_write(tmp_path, roadway_path, lambda d: d.update(safety=section)))
    assert f"{field}: " in message and expected in message, message


@pytest.mark.parametrize("contacts, field, expected", [
    ({"lift_support": ["bin_flor"]}, "task.contacts.lift_support[0]",
     "is not an obstacle of scene.obstacles nor the vehicle"),
    ({"place_support": "bracket_arm_1"}, "task.contacts.place_support", "expected a list"),
    ({"place_support": ["bracket_arm_1", "bracket_arm_1"]}, "task.contacts.place_support[1]",
     "listed twice"),
    ({"grasp_support": []}, "task.contacts.grasp_support", "unknown field"),
])
def test_bad_contacts_are_refused_naming_the_field(tmp_path, contacts, field, expected,
                                                   roadway_path):
    message = _refused(_write(tmp_path, roadway_path,
                              lambda d: d["task"].update(contacts=contacts)))
    assert f"{field}: " in message and expected in message, message


def test_clearance_override_is_validated_as_the_file_is(roadway_path):
    p = load_problem(roadway_path)
    q = with_clearance(p, 100)
    assert q.safety.clearance == pytest.approx(0.1) and q is not p
    assert q.safety.self_clearance == p.safety.self_clearance
    assert with_clearance(p, 0).safety.clearance == 0.0
    start = time.monotonic()
    for value, expected in ((3000, "cannot be kept anywhere in the roadway"),
                            (-1, "must be at least 0"), (float("inf"), "must be finite")):
        with pytest.raises(ProblemError) as info:
            with_clearance(p, value)
        message = str(info.value)
        assert "\n" not in message and "safety.clearance (--clearance): " in message, message
        assert expected in message and "roadway.yaml" in message, message
    assert time.monotonic() - start < 5.0
