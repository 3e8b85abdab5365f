"""Runs in worker processes: native crashes, overruns, AORRTC's trigger, what a run records."""

from __future__ import annotations

import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from bench_boxes import CRASH_SEED, SLEEP_SEED
from bench_boxes import campaign as _campaign
from bench_boxes import runs_table as _runs

from asdtrrt_ompl.bench.campaign import run_campaign
from asdtrrt_ompl.bench.supervisor import Watchdog, global_seed
from asdtrrt_ompl.planners.configs import PlannerConfig

ROOT = Path(__file__).resolve().parents[2]
CRASH, TIMEOUT, EXACT = 7, 4, 6


def _settings(db) -> dict[str, dict[str, str]]:
    with sqlite3.connect(db) as conn:
        rows = conn.execute("SELECT name, settings FROM plannerConfigs").fetchall()
    return {name: dict(line.split(" = ", 1) for line in text.split("\n;") if " = " in line)
            for name, text in rows}


def test_a_native_crash_costs_only_the_run_in_progress(tmp_path):
    result = run_campaign(_campaign(tmp_path, ("Segfault", "RRTConnect")), show_progress=False)
    assert not result.failures
    runs = _runs(result.database)
    seg = runs[runs["planner_name"] == "geometric_Segfault"].set_index("run")
    assert list(seg.index) == [0, 1, 2]
    assert seg.loc[1, "seed"] == CRASH_SEED and seg.loc[1, "status"] == CRASH
    assert "SIGSEGV" in seg.loc[1, "crash_message"]
    assert seg.loc[0, "status"] == seg.loc[2, "status"] == EXACT
    # The runs after the crash ran in a new worker process, with its own global seed.
    assert seg.loc[0, "global_seed"] != seg.loc[2, "global_seed"]
    stock = runs[runs["planner_name"] == "geometric_RRTConnect"]
    assert sorted(stock["run"]) == [0, 1, 2] and (stock["status"] == EXACT).all()


def test_a_run_that_ignores_its_limit_is_killed_and_recorded_as_a_timeout(tmp_path):
    t0 = time.monotonic()
    result = run_campaign(_campaign(tmp_path, ("Sleepy",), time_limit=0.5,
                                    watchdog=Watchdog(factor=1.0, extra=1.0)),
                          show_progress=False)
    assert time.monotonic() - t0 < 30  # not the 60 s the planner sleeps
    runs = _runs(result.database).set_index("run")
    assert list(runs.index) == [0, 1, 2]
    assert runs.loc[1, "seed"] == SLEEP_SEED
    assert runs.loc[1, "status"] == TIMEOUT and runs.loc[1, "solved"] == 0
    assert 1.5 <= runs.loc[1, "time"] < 10  # what it took until killed, as OMPL measures
    assert "did not stop at its 0.5 s limit" in runs.loc[1, "note"]
    assert runs.loc[0, "status"] == runs.loc[2, "status"] == EXACT


def test_aorrtc_solving_to_timeout_again_and_again_does_not_crash(tmp_path):
    # ompl 2.0.1's AORRTC segfaults when one instance times out, is cleared and solves
    # again: every run gets a fresh planner.
    result = run_campaign(_campaign(tmp_path, ("AORRTC",), runs=3, arg="walled",
                                    experiments=("boxes-walled",), time_limit=0.2),
                          show_progress=False)
    assert not result.failures
    runs = _runs(result.database)
    assert sorted(runs["run"]) == [0, 1, 2] and (runs["status"] == TIMEOUT).all()


@pytest.mark.slow
def test_run_py_quick_on_a_walled_off_goal_keeps_every_run(tmp_path):
    problem = tmp_path / "walled.yaml"
    problem.write_text(
        "name: walled\nbounds: {low: [0, 0], high: [100, 100]}\nstart: [10, 10]\n"
        "goal: [90, 90]\ncollision_resolution: 0.5\ncloud_spacing: 1.0\nobstacles:\n"
        "  rectangles:\n    - {low: [80, 80], high: [100, 82]}\n"
        "    - {low: [80, 80], high: [82, 100]}\n  circles: []\n"
        "  points: {radius: 1.5, xy: []}\n"
        "benchmark: {runs: 3, time_limit: 0.3, initial_step: 10, max_iterations: 500}\n")
    out = tmp_path / "out"
    done = subprocess.run([sys.executable, str(ROOT / "benchmark" / "run.py"), str(problem),
                           "--quick", "--planners", "AORRTC,RRTConnect", "--out", str(out),
                           "--no-plots", "--quiet"], capture_output=True, text=True,
                          timeout=300)
    assert done.returncode == 0, done.stderr[-2000:]
    runs = _runs(out / "benchmark.db")
    assert runs.groupby("planner_name").size().to_dict() == {"geometric_AORRTC": 3,
                                                             "geometric_RRTConnect": 3}
    assert (runs.loc[runs["planner_name"] == "geometric_AORRTC", "status"] == TIMEOUT).all()
    assert "## Targets" in (out / "summary.md").read_text()
    assert "leaked" not in done.stderr


def test_settings_tell_every_planner_setup_apart(tmp_path):
    planners = (PlannerConfig("ASDTRRT", "ASDTRRT"),
                PlannerConfig("ASDTRRT-noAPF", "ASDTRRT", params=(("apf", False),)),
                PlannerConfig("RRTConnect+simplify", "RRTConnect", params=(("range", 0.2),),
                              postprocess="simplify", post_budget=0.05),
                PlannerConfig("AORRTC", "AORRTC"))
    result = run_campaign(_campaign(tmp_path, planners, runs=1), show_progress=False)
    assert not result.failures
    settings = _settings(result.database)
    asd, noapf = settings["geometric_ASDTRRT"], settings["geometric_ASDTRRT-noAPF"]
    assert asd["apf"] == "1" and noapf["apf"] == "0"
    assert {k: v for k, v in asd.items() if k != "apf"} == \
        {k: v for k, v in noapf.items() if k != "apf"}
    for key in ("adaptive_step", "alpha", "cut_corners", "d0", "lazy", "step_size"):
        assert key in asd, key
    assert asd["implementation"] == "asdtrrt_ompl (Python)"
    pipe = settings["geometric_RRTConnect+simplify"]
    assert pipe["postprocess"] == "simplify" and float(pipe["postprocess budget"]) == 0.05
    assert float(pipe["range"]) == 0.2 and pipe["implementation"] == "ompl.geometric (C++)"
    # AORRTC runs inside the first-solution wrapper: its parameters come from its getters.
    assert "range" in settings["geometric_AORRTC"]
    for values in settings.values():
        for dist in ("asdtrrt-ompl", "ompl", "pin", "coal", "toppra", "numpy", "python"):
            assert values[f"version {dist}"], dist
    runs = _runs(result.database).set_index("planner_name")
    pipeline = runs.loc["geometric_RRTConnect+simplify"]
    assert pipeline["post_time"] >= 0 and pipeline["graph_states"] > 0


@pytest.mark.slow
def test_python_validators_get_a_true_valid_segment_fraction_and_progress(tmp_path):
    result = run_campaign(_campaign(tmp_path, ("ViaPoint", "RRTConnect", "RRTstar"), runs=2,
                                    arg="pymv", experiments=("boxes", "boxes-pymv"),
                                    time_limit=0.3), show_progress=False)
    runs = _runs(result.database)
    pymv = runs[runs["experiment_name"] == "boxes-pymv"]
    assert (pymv["validator_motion_checks"] > 0).all()
    fraction = pymv["validator_valid_motions"] / pymv["validator_motion_checks"]
    assert ((pymv["valid_segment_fraction"] - fraction).abs() < 1e-9).all()
    assert ((fraction > 0) & (fraction < 1)).all()
    # A C++ validator keeps OMPL's own (correct) counters.
    plain = runs[runs["experiment_name"] == "boxes"]
    assert plain["validator_motion_checks"].isna().all()
    assert (plain["valid_segment_fraction"] > 0).all()
    with sqlite3.connect(result.database) as conn:
        progress = pd.read_sql_query("SELECT * FROM progress", conn)
    progress = progress.merge(runs[["id", "planner_name", "experiment_name", "time",
                                    "validator_motion_checks"]],
                              left_on="runid", right_on="id", suffixes=("", "_run"))
    # Every planner gets samples of the validator's counts, taken during its solve.
    mine = progress[progress["experiment_name"] == "boxes-pymv"]
    assert set(mine["planner_name"]) == {"geometric_ViaPoint", "geometric_RRTConnect",
                                         "geometric_RRTstar"}
    for _, samples in mine.groupby("runid"):
        samples = samples.sort_values("time")
        assert len(samples) >= 5
        assert (samples["time"] > 0).all() and (samples["time"] < samples["time_run"]).all()
        checks = samples["validator_motion_checks"].to_numpy()
        assert (np.diff(checks) >= 0).all() and checks[0] >= 1
        assert checks[-1] <= samples["validator_motion_checks_run"].iloc[0]


def test_jobs_record_true_seeds_and_one_settings_row_per_planner(tmp_path):
    c = _campaign(tmp_path, ("ViaPoint", "RRTConnect"), runs=4, jobs=2)
    result = run_campaign(c, show_progress=False)
    assert not result.failures
    runs = _runs(result.database)
    with sqlite3.connect(result.database) as conn:
        names = [r[0] for r in conn.execute("SELECT name FROM plannerConfigs")]
        seeds = conn.execute("SELECT seed FROM experiments").fetchone()[0]
    assert sorted(names) == ["geometric_RRTConnect", "geometric_ViaPoint"]
    expected = {t.shard: global_seed(t, 0) for t in _shards(c)}
    assert {s: set(g) for s, g in runs.groupby("shard")["global_seed"]} == \
        {s: {v} for s, v in expected.items()}
    assert len(set(expected.values())) == 2
    assert set(seeds.split(",")) == {str(v) for v in expected.values()}
    via = runs[runs["planner_name"] == "geometric_ViaPoint"]
    assert sorted(via["run"]) == [0, 1, 2, 3] and via["seed"].nunique() == 4


def _shards(c):
    from asdtrrt_ompl.bench.campaign import plan_shards

    return plan_shards(c)


@pytest.mark.slow
def test_dask_shards_record_their_own_seeds(tmp_path):
    distributed = pytest.importorskip("distributed")
    c = _campaign(tmp_path, ("ViaPoint", "RRTConnect"), runs=2, jobs=2)
    with distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=True,
                                  dashboard_address=None) as cluster:
        from dataclasses import replace

        result = run_campaign(replace(c, scheduler=cluster.scheduler_address),
                              show_progress=False)
        # Workers must see the problem at the client's absolute path: checked up front.
        from asdtrrt_ompl.bench.campaign import check_workers, connect, needed_paths
        from asdtrrt_ompl.errors import CommandError

        assert str(ROOT / "tests" / "bench" / "bench_boxes.py") in needed_paths(c)
        with connect(cluster.scheduler_address) as client:
            check_workers(client, needed_paths(c))
            with pytest.raises(CommandError, match="cannot read /no/such/problem.yaml"):
                check_workers(client, ["/no/such/problem.yaml"])
    assert not result.failures
    runs = _runs(result.database)
    expected = {t.shard: global_seed(t, 0) for t in _shards(c)}
    assert {s: set(g) for s, g in runs.groupby("shard")["global_seed"]} == \
        {s: {v} for s, v in expected.items()}
    with sqlite3.connect(result.database) as conn:
        assert conn.execute("SELECT COUNT(*) FROM plannerConfigs").fetchone()[0] == 2
