"""The roadway family generator: same seed, same bytes; ranges respected; every written
scene passes ``check``; redraws reported."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import yaml

from asdtrrt_ompl.cli.main import main as cli_main
from asdtrrt_ompl.problem.family import load_family
from asdtrrt_ompl.problem.family_draw import MAX_LOAD_SHARE
from asdtrrt_ompl.task.family import generate_family, scene_stream

REPO = Path(__file__).resolve().parents[2]
FAMILY = REPO / "problems" / "roadway-family.yaml"
COUNT = 2


@pytest.fixture(scope="module")
def written(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("family") / "scenes"
    assert cli_main(["family", str(FAMILY), "--out", str(out), "--count", str(COUNT),
                     "--quiet"]) == 0
    return out


@pytest.mark.slow
def test_same_seed_same_bytes(written, tmp_path):
    again = tmp_path / "again"
    assert cli_main(["family", str(FAMILY), "--out", str(again), "--count", str(COUNT),
                     "--quiet"]) == 0
    names = sorted(p.name for p in written.iterdir() if not p.name.startswith("."))
    assert names == sorted(p.name for p in again.iterdir() if not p.name.startswith("."))
    assert len(names) == COUNT + 1
    for name in names:
        assert (written / name).read_bytes() == (again / name).read_bytes(), name


@pytest.mark.slow
def test_first_scenes_do_not_depend_on_the_count(written):
    spec = load_family(FAMILY)
    one = generate_family(spec, 1).scenes[0]
    assert one.text == (written / one.file_name).read_text()
    assert scene_stream(spec.seed, 1).integers(1 << 30) != scene_stream(spec.seed, 2).integers(
        1 << 30)


def test_ranges_respected(written):
    spec = load_family(FAMILY)
    index = json.loads((written / "family.json").read_text())
    assert index["count"] == COUNT
    assert index["redraws"] == sum(s["redraws"] for s in index["scenes"])
    r = dict(spec.ranges)
    for s in index["scenes"]:
        p = s["params"]
        data = yaml.safe_load((written / s["file"]).read_text())
        for key, value in (("roadway.width", p["roadway_width"]),
                           ("roadway.height", p["roadway_height"]),
                           ("roadway.length", p["roadway_length"]),
                           ("vehicle.wall_gap", p["vehicle_wall_gap"]),
                           ("bracket.height", p["bracket_height"]),
                           ("pipe.length", p["pipe_length"]),
                           ("cloud.count", p["cloud_count"]),
                           ("cloud.roughness", p["cloud_roughness"])):
            lo, hi = r[key]
            assert lo <= value <= hi, (s["name"], key, value)
        lo, hi = r["pipe.linear_mass"]
        assert lo - 1 <= p["pipe_mass"] / (p["pipe_length"] / 1000) <= hi + 1
        assert p["pipe_mass"] <= MAX_LOAD_SHARE * data["robot"]["payload_capacity"]
        assert p["bracket_side"] in spec.sides
        road = data["scene"]["roadway"]
        assert (road["width"], road["height"], road["length"]) == (
            p["roadway_width"], p["roadway_height"], p["roadway_length"])
        names = [o["name"] for o in data["scene"]["obstacles"]]
        for kind, prefix in (("roof_bolts", "roof_bolt_"), ("installed_pipes", "installed_pipe_"),
                             ("cable_trays", "cable_tray_"), ("ducts", "ventilation_duct_"),
                             ("drill_masts", "drill_mast_"), ("fans", "ventilation_fan_")):
            lo, hi = r[f"{kind}.count"]
            n = sum(name.startswith(prefix) for name in names)
            assert n == p[kind] and lo <= n <= hi, (s["name"], kind)
        assert s["gap_mm"] >= spec.min_gap
        # bracket side: the bracket arms stand on the drawn wall
        ys = [o["xyz"][1] for o in data["scene"]["obstacles"] if o["name"].startswith("bracket")]
        assert np.sign(ys[0]) == (1 if p["bracket_side"] == "+y" else -1)


@pytest.mark.slow
def test_every_written_scene_passes_check(written, capsys):
    index = json.loads((written / "family.json").read_text())
    for s in index["scenes"]:
        assert cli_main(["check", str(written / s["file"])]) == 0, s["name"]
    assert "check passed" in capsys.readouterr().out


def test_bad_family_file_is_one_line_on_the_command_line(tmp_path, capsys, roadway_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(FAMILY.read_text().replace("seed: 1", "seed: -1").replace(
        "base: roadway.yaml", f"base: {roadway_path}"))
    assert cli_main(["family", str(bad), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and f"{bad}: family.seed:" in err
    assert not (tmp_path / "out").exists()
