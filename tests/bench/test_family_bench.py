"""The family benchmark, tiny: one scene, two planners, one short run each, through the
same job as ``benchmark/run.py problems/roadway-family.yaml`` (workers read the scenes the
job wrote; one experiment per scene and query; the family report leads summary.md; the
whole task runs in the scene after the campaign)."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import pandas as pd
import pytest
import yaml

from asdtrrt_ompl.bench import read_runs
from asdtrrt_ompl.cli.bench import main as bench_main

ROOT = Path(__file__).resolve().parents[2]
FAMILY = ROOT / "problems" / "roadway-family.yaml"


@pytest.mark.slow
def test_family_benchmark_smoke(tmp_path, roadway_path):
    data = yaml.safe_load(FAMILY.read_text())
    data["family"]["base"] = str(roadway_path)
    data["family"]["count"] = 1
    data["benchmark"]["quick"]["scenes"] = 1
    data["benchmark"]["task_trials"] = 1     # the whole task in the scene after the campaign
    family = tmp_path / "fam.yaml"
    family.write_text(yaml.safe_dump(data, sort_keys=False))
    out = tmp_path / "out"
    # A limit far above the runs' own time (well under a second each): the assertions below
    # must not depend on how busy the machine is.
    status = bench_main([str(family), "--quick", "--planners", "ASDTRRT,RRTConnect",
                         "--time", "60", "--out", str(out), "--quiet"])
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
    # The whole task, once per planner in the scene, written and summarised.
    task = pd.read_csv(out / "family_task_runs.csv")
    assert list(task["scene"]) == ["roadway-family-01"] * 2
    assert sorted(task["planner"]) == ["ASDTRRT", "RRTConnect"]
    assert task["success"].astype(bool).all(), task.to_dict("records")
    assert (task["duration_s"] > 0).all() and (task["ee_path_length_mm"] > 0).all()
    section = text[text.index("## The whole task over the scenes"):]
    assert "| ASDTRRT | 1/1 |" in section and "| RRTConnect | 1/1 |" in section
    assert "| RRTConnect | operation time | 1 |" in section


@pytest.mark.slow
def test_no_task_leaves_the_family_whole_task_out(tmp_path, roadway_path):
    data = yaml.safe_load(FAMILY.read_text())
    data["family"]["base"] = str(roadway_path)
    data["family"]["count"] = 1
    data["benchmark"]["quick"] = {"scenes": 1, "task_trials": 0}
    family = tmp_path / "fam.yaml"
    family.write_text(yaml.safe_dump(data, sort_keys=False))
    out = tmp_path / "out"
    assert bench_main([str(family), "--quick", "--planners", "ASDTRRT", "--time", "5",
                       "--out", str(out), "--quiet", "--no-plots"]) in (0, 1)
    assert not (out / "family_task_runs.csv").exists()
    text = (out / "summary.md").read_text()
    assert "## The whole task over the scenes" not in text
    assert "`benchmark.task_trials` is 0): `python benchmark/family_task.py" in text
    # benchmark/family_task.py adds it afterwards, from the campaign's manifest and scenes.
    script = _script("family_task")
    task = tmp_path / "task"
    assert script.main([str(out), "--out", str(task), "--quiet"]) == 0
    table = pd.read_csv(task / "family_task_runs.csv")
    assert list(table["planner"]) == ["ASDTRRT"] and table["success"].astype(bool).all()
    assert "| ASDTRRT | 1/1 |" in (task / "family_task.md").read_text()
    assert (task / "command.txt").read_text().startswith("python benchmark/family_task.py ")
    # Not a family campaign: one line, exit 2, nothing written.
    assert script.main([str(tmp_path), "--out", str(tmp_path / "none"), "--quiet"]) == 2
    assert not (tmp_path / "none").exists()


def _script(name: str):
    spec = importlib.util.spec_from_file_location(name, ROOT / "benchmark" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module
