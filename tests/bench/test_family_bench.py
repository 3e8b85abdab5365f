"""The family benchmark, tiny: one scene, two planners, one short run each, through the
same job as ``benchmark/run.py problems/roadway-family.yaml`` (workers read the scenes the
job wrote; one experiment per scene and query; the family report leads summary.md)."""

from __future__ import annotations

import json
from pathlib import Path

import yaml

from asdtrrt_ompl.bench import read_runs
from asdtrrt_ompl.cli.bench import main as bench_main

ROOT = Path(__file__).resolve().parents[2]
FAMILY = ROOT / "problems" / "roadway-family.yaml"


def test_family_benchmark_smoke(tmp_path):
    data = yaml.safe_load(FAMILY.read_text())
    data["family"]["base"] = str(ROOT / "problems" / "roadway.yaml")
    data["family"]["count"] = 1
    data["benchmark"]["quick"]["scenes"] = 1
    family = tmp_path / "fam.yaml"
    family.write_text(yaml.safe_dump(data, sort_keys=False))
    out = tmp_path / "out"
    status = bench_main([str(family), "--quick", "--planners", "ASDTRRT,RRTConnect",
                         "--time", "5", "--out", str(out), "--quiet"])
    assert status in (0, 1)  # 1: a run failed (listed in the report); the job itself worked
    runs = read_runs(out / "benchmark.db")
    assert set(runs["experiment"]) == {"roadway-family-01-transport",
                                       "roadway-family-01-approach"}
    assert set(runs["planner"]) == {"ASDTRRT", "RRTConnect"} and len(runs) == 4
    index = json.loads((out / "scenes" / "family.json").read_text())
    assert [s["file"] for s in index["scenes"]] == ["roadway-family-01.yaml"]
    text = (out / "summary.md").read_text()
    assert text.index("## The roadway family") < text.index("## Every experiment")
    assert "ASDTRRT solves every scene-query any planner solves" in text
    ratios = (out / "family_ratios.csv").read_text().splitlines()
    assert ratios[0] == "scene,query,peer,gap_mm,time_ratio,path_ratio" and len(ratios) == 3
    assert (out / "plots" / "family_ratios.png").stat().st_size > 0
    assert (out / "plots" / "family_tightness.png").stat().st_size > 0
