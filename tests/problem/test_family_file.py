"""The roadway family file: one-line errors naming file, field and problem."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from asdtrrt_ompl.errors import ProblemError
from asdtrrt_ompl.problem.family import RANGES, load_family
from asdtrrt_ompl.problem.family_draw import _mirror_rpy, read_base

REPO = Path(__file__).resolve().parents[2]
FAMILY = REPO / "problems" / "roadway-family.yaml"


def _write(tmp_path: Path, roadway_path: Path, edit) -> Path:
    data = yaml.safe_load(FAMILY.read_text())
    data["family"]["base"] = str(roadway_path)
    edit(data)
    path = tmp_path / "fam.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def test_shipped_family_loads_with_every_range():
    spec = load_family(FAMILY)
    assert spec.count == 24 and spec.benchmark.runs >= 3
    assert [k for k, _ in spec.ranges] == list(RANGES)
    for key, (lo, hi) in spec.ranges:
        env = RANGES[key].envelope
        assert env[0] <= lo <= hi <= env[1], key


def _set(path: list, value):
    def edit(data):
        node = data
        for key in path[:-1]:
            node = node.setdefault(key, {})
        if value is KeyError:
            del node[path[-1]]
        else:
            node[path[-1]] = value
    return edit


@pytest.mark.parametrize("edit, field, words", [
    (_set(["family", "seed"], KeyError), "family.seed", "missing required field"),
    (_set(["family", "count"], 0), "family.count", ""),
    (_set(["family", "ranges", "roadway", "width"], [6200, 5600]),
     "family.ranges.roadway.width", "above high"),
    (_set(["family", "ranges", "roadway", "width"], [1000, 5600]),
     "family.ranges.roadway.width", "envelope"),
    (_set(["family", "ranges", "roadway", "width"], [5600]),
     "family.ranges.roadway.width", "range [low, high]"),
    (_set(["family", "ranges", "fans", "count"], [0.5, 2]),
     "family.ranges.fans.count", "whole numbers"),
    (_set(["family", "ranges", "fans", "colour"], [1, 2]), "family.ranges.fans.colour",
     "unknown field"),
    (_set(["family", "ranges", "robots"], {"count": [1, 2]}), "family.ranges.robots",
     "unknown range section"),
    (_set(["family", "ranges", "bracket", "sides"], ["+x"]), "family.ranges.bracket.sides",
     "distinct sides"),
    (_set(["family", "base"], "no-such-file.yaml"), "family.base", "file not found"),
    (_set(["benchmark", "quick", "scenes"], 99), "benchmark.quick.scenes", "only 24"),
    (_set(["benchmark", "planners"], "ASDTRRT"), "benchmark.planners", "list of planner"),
    (_set(["benchmark", "speed"], 3), "benchmark.speed", "unknown field"),
])
def test_bad_family_file_one_line(tmp_path, edit, field, words, roadway_path):
    path = _write(tmp_path, roadway_path, edit)
    with pytest.raises(ProblemError) as info:
        load_family(path)
    text = str(info.value)
    assert "\n" not in text
    assert text.startswith(f"{path}: {field}:"), text
    assert words in text


def test_pipe_heavier_than_the_load_share_is_refused(tmp_path, roadway_path):
    path = _write(tmp_path, roadway_path,
                  _set(["family", "ranges", "pipe", "linear_mass"], [40, 120]))
    with pytest.raises(ProblemError, match=r"family.ranges.pipe.linear_mass: .* payload"):
        read_base(load_family(path))


def test_base_that_is_not_a_roadway_is_refused(tmp_path, plane2d_path, roadway_path):
    path = _write(tmp_path, roadway_path, _set(["family", "base"], str(plane2d_path)))
    with pytest.raises(ProblemError, match=r"family.base: plane2d.yaml: not a roadway"):
        read_base(load_family(path))


def test_mirrored_orientation():
    # M R M with M = diag(1, -1, 1): roll and yaw change sign, pitch stays.
    assert _mirror_rpy([-90, 0, 0]) == [90, 0, 0]
    assert _mirror_rpy([180, 0, 0]) == [180, 0, 0]
    assert _mirror_rpy([0, 90, 0]) == [0, 90, 0]
    assert _mirror_rpy([10, 20, 30]) == [-10, 20, -30]
