"""The benchmark machinery end to end, on the 2-D boxes problem of ``bench_boxes.py``.

The problem and the Python planners live there; workers (spawned processes, a Dask
LocalCluster) import it by path through ``ExperimentSource`` / ``PlannerConfig.factory``.
"""

from __future__ import annotations

import dataclasses
import pickle
import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import ompl.base as ob
import ompl.geometric as og
import ompl.tools as ot
import pandas as pd
import pytest
from bench_boxes import boxes_experiments, boxes_setup, campaign, spec
from bench_boxes import runs_table as _runs

from asdtrrt_ompl.bench.campaign import StopSignal, run_campaign
from asdtrrt_ompl.bench.database import build_database, read_runs
from asdtrrt_ompl.bench.equal_time import run_equal_time
from asdtrrt_ompl.bench.plots import make_plots
from asdtrrt_ompl.bench.runner import replay_run
from asdtrrt_ompl.bench.spec import RunProtocol
from asdtrrt_ompl.bench.summary import planner_summary
from asdtrrt_ompl.bench.targets import target_lines
from asdtrrt_ompl.errors import UsageError
from asdtrrt_ompl.planners.configs import PlannerConfig
from asdtrrt_ompl.planners.seeding import derive_seed

ROOT = Path(__file__).resolve().parents[2]
OMPL_STATUS_CRASH = 7
OMPL_STATUS_EXACT = 6


def _spec(name: str) -> PlannerConfig:
    """:func:`bench_boxes.spec`; ``Raising`` here is the planner whose every solve raises."""
    if name == "Raising":
        return dataclasses.replace(spec("AlwaysRaising"), display_name="Raising")
    return spec(name)


def _campaign(out: Path, planners=("RRTConnect", "RRT", "ViaPoint"), runs=3, **kw):
    return campaign(out, tuple(_spec(p) if isinstance(p, str) else p for p in planners), runs,
                    **kw)


# -- tests --------------------------------------------------------------------------------
def test_end_to_end_database(tmp_path):
    result = run_campaign(_campaign(tmp_path), show_progress=False)
    assert not result.failures and not result.stopped
    runs = _runs(result.database)
    # One row per planner and run.
    counts = runs.groupby("planner_name").size().to_dict()
    assert counts == {"geometric_RRTConnect": 3, "geometric_RRT": 3, "geometric_ViaPoint": 3}
    assert sorted(runs["run"].unique()) == [0, 1, 2]
    assert (runs["status"] == OMPL_STATUS_EXACT).all()
    # The extra columns: path metric for every planner (stock ones included), counters and
    # per-run seeds for the Python planner.
    np.testing.assert_allclose(runs["ee_path_length_mm"], 1000.0 * runs["solution_length"],
                               rtol=1e-5)  # OMPL logs 6 significant digits
    via = runs[runs["planner_name"] == "geometric_ViaPoint"]
    assert via["iterations"].notna().all() and (via["collision_checks"] >= 2).all()
    assert via["seed"].nunique() == 3
    assert list(via["seed"]) == [derive_seed(11, "boxes", "ViaPoint", r) for r in range(3)]
    with sqlite3.connect(result.database) as conn:
        settings = dict(conn.execute("SELECT name, settings FROM plannerConfigs").fetchall())
        assert conn.execute("SELECT COUNT(*) FROM experiments").fetchone()[0] == 1
    assert "implementation = ompl.geometric (C++)" in settings["geometric_RRTConnect"]
    assert "(Python)" in settings["geometric_ViaPoint"]
    # The logs load with ompl.tools' own reader into an equivalent database, and pandas reads it.
    again = tmp_path / "again.db"
    ot.readBenchmarkLog(str(again), [str(f) for f in result.log_files], False)
    assert len(_runs(again)) == len(runs)
    df = read_runs(result.database)
    summary = planner_summary(df)
    assert set(summary["planner"]) == {"RRTConnect", "RRT", "ViaPoint"}
    assert (summary["successes"] == 3).all()


@pytest.mark.slow
def test_repeatable_from_seed(tmp_path):
    a = _runs(run_campaign(_campaign(tmp_path / "a", planners=("ViaPoint",)),
                           show_progress=False).database)
    b = _runs(run_campaign(_campaign(tmp_path / "b", planners=("ViaPoint",)),
                           show_progress=False).database)
    c = _runs(run_campaign(_campaign(tmp_path / "c", planners=("ViaPoint",), seed=12),
                           show_progress=False).database)
    assert list(a["solution_length"]) == list(b["solution_length"])
    assert list(a["seed"]) != list(c["seed"])


def test_a_seed_group_gives_its_setups_the_same_seeds(tmp_path):
    twin = dataclasses.replace(_spec("ViaPoint"), display_name="ViaTwin", seed_group="ViaPoint")
    assert twin.seed_name == "ViaPoint" and _spec("ViaPoint").seed_name == "ViaPoint"
    result = run_campaign(_campaign(tmp_path, planners=("ViaPoint", twin)), show_progress=False)
    runs = _runs(result.database)
    by = {name: group.sort_values("run") for name, group in runs.groupby("planner_name")}
    via, same = by["geometric_ViaPoint"], by["geometric_ViaTwin"]
    assert list(same["seed"]) == list(via["seed"]) == [derive_seed(11, "boxes", "ViaPoint", r)
                                                       for r in range(3)]
    assert list(same["solution_length"]) == list(via["solution_length"])  # same random stream
    with sqlite3.connect(result.database) as conn:
        settings = dict(conn.execute("SELECT name, settings FROM plannerConfigs").fetchall())
    assert "seed group = ViaPoint" in settings["geometric_ViaTwin"]
    assert "seed group" not in settings["geometric_ViaPoint"]


def test_raising_planner_is_a_crash_and_the_benchmark_goes_on(tmp_path):
    result = run_campaign(_campaign(tmp_path, planners=("Raising", "RRTConnect"), runs=2,
                                    arg="broken", experiments=("boxes", "boxes-broken")),
                          show_progress=False)
    runs = _runs(result.database)
    boxes = runs[runs["experiment_name"] == "boxes"]
    raising = boxes[boxes["planner_name"] == "geometric_Raising"]
    assert list(raising["status"]) == [OMPL_STATUS_CRASH] * 2
    assert raising["crash_message"].str.contains("always raises").all()
    assert (boxes.loc[boxes["planner_name"] == "geometric_RRTConnect", "status"]
            == OMPL_STATUS_EXACT).all()
    # A Python exception escaping a stock planner (its checker raises) costs only that run.
    broken = runs[(runs["experiment_name"] == "boxes-broken")
                  & (runs["planner_name"] == "geometric_RRTConnect")]
    assert len(broken) == 2 and (broken["status"] == OMPL_STATUS_CRASH).any()
    assert broken["crash_message"].dropna().str.contains("validity checker broke").all()


def test_planner_config_carries_a_factory():
    config = _spec("ViaPoint")
    assert pickle.loads(pickle.dumps(config)) == config  # shards travel to workers
    with pytest.raises(dataclasses.FrozenInstanceError):
        config.display_name = "other"
    planner = dataclasses.replace(config, display_name="Via2").make(
        boxes_setup().getSpaceInformation(), seed=5)
    assert type(planner).__name__ == "ViaPointPlanner"
    assert planner.getName() == "Via2" and planner.seed == 5
    assert not config.optimizing
    assert PlannerConfig("RRTstar", "RRTstar").optimizing
    assert not PlannerConfig("RRTConnect", "RRTConnect").optimizing


def test_replay_run_repeats_a_recorded_run(tmp_path):
    result = run_campaign(_campaign(tmp_path, planners=("ViaPoint",)), show_progress=False)
    runs = _runs(result.database)
    _, (experiment,) = boxes_experiments()
    protocol = RunProtocol(runs=3, time_limit=1.0, max_iterations=2000, seed=11)
    for run in range(3):
        planner, ss, status = replay_run(experiment, _spec("ViaPoint"), protocol, run)
        recorded = runs[runs["run"] == run].iloc[0]
        assert status == ob.PlannerStatus.EXACT_SOLUTION
        assert planner.seed == recorded["seed"]
        assert ss.getSolutionPath().length() == pytest.approx(recorded["solution_length"],
                                                              rel=1e-5)


@pytest.mark.slow
def test_equal_time_gives_optimizing_peers_the_median(tmp_path):
    base = _campaign(tmp_path, planners=("ViaPoint", "RRTstar", "RRTConnect"), runs=2)
    result = run_equal_time(base, StopSignal(), show_progress=False, reference="ViaPoint")
    assert not result.failures and len(result.log_files) == 2
    db = build_database(tmp_path / "both.db", result.log_files)
    runs = read_runs(db)
    assert runs.groupby("planner").size().to_dict() == {"ViaPoint": 2, "RRTstar": 2,
                                                        "RRTConnect": 2}
    median = float(runs.loc[runs["planner"] == "ViaPoint", "time"].median())
    with sqlite3.connect(db) as conn:
        settings = {name: dict(line.split(" = ", 1) for line in text.split("\n;")
                               if " = " in line)
                    for name, text in conn.execute("SELECT name, settings FROM plannerConfigs")}
    assert float(settings["geometric_RRTstar"]["time limit"]) == pytest.approx(median, rel=1e-5)
    assert settings["geometric_RRTstar"]["protocol"] == "equal time"
    assert float(settings["geometric_RRTConnect"]["time limit"]) == 1.0
    assert settings["geometric_ViaPoint"]["protocol"] == "first solution"
    with pytest.raises(UsageError, match="needs the planner ASDTRRT"):
        run_equal_time(base, StopSignal(), show_progress=False)


def test_stop_request_keeps_finished_runs(tmp_path):
    stop = StopSignal()
    seen = []

    def counting(event):
        seen.append(event)
        if len(seen) == 4:
            stop.request()

    result = run_campaign(_campaign(tmp_path, runs=200), show_progress=False, stop=stop,
                          on_run=counting)
    assert result.stopped and not result.failures
    runs = _runs(result.database)
    # Stopped soon after the request (the worker, a process of its own, may have finished a
    # few more millisecond runs before it heard: how many depends on the machine's load, so
    # only "far from all 600" is asserted), and every finished run was reported and kept.
    assert 4 <= len(runs) == len(seen) < 600 // 2


@pytest.mark.slow
def test_sigint_to_run_py_keeps_finished_runs(tmp_path):
    out = tmp_path / "out"
    cmd = [sys.executable, str(ROOT / "benchmark" / "run.py"), str(ROOT / "problems" /
           "plane2d.yaml"), "--planners", "RRTConnect,ASDTRRT", "--runs", "400", "--out",
           str(out), "--no-plots", "--quiet"]
    proc = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                            text=True)
    log = out / "logs" / "plane2d.s0.log"
    deadline = time.monotonic() + 30
    while not log.exists() and time.monotonic() < deadline and proc.poll() is None:
        time.sleep(0.05)
    assert log.exists(), proc.stderr.read() if proc.poll() is not None else "no log"
    time.sleep(0.3)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err[-2000:]
    runs = _runs(out / "benchmark.db")
    assert 0 < len(runs) < 800
    assert "STOPPED EARLY" in (out / "summary.md").read_text()


def test_jobs_2_merges_into_one_database(tmp_path):
    result = run_campaign(_campaign(tmp_path, runs=4, jobs=2), show_progress=False)
    assert not result.failures
    runs = _runs(result.database)
    assert len(result.log_files) == 2
    with sqlite3.connect(result.database) as conn:
        exps = conn.execute("SELECT name, runcount, seed FROM experiments").fetchall()
    assert len(exps) == 1 and exps[0][1] == 4
    assert len(set(exps[0][2].split(","))) == 2  # each process had its own global seed
    assert sorted(runs["shard"].unique()) == [0, 1]
    assert runs.groupby("planner_name").size().to_dict() == {
        "geometric_RRTConnect": 4, "geometric_RRT": 4, "geometric_ViaPoint": 4}
    via = runs[runs["planner_name"] == "geometric_ViaPoint"]
    assert sorted(via["run"]) == [0, 1, 2, 3] and via["seed"].nunique() == 4


@pytest.mark.slow
def test_dask_local_cluster(tmp_path):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:
        result = run_campaign(_campaign(tmp_path, runs=2, jobs=2,
                                        scheduler=cluster.scheduler_address),
                              show_progress=False)
    assert not result.failures
    runs = _runs(result.database)
    assert runs.groupby("planner_name").size().to_dict() == {
        "geometric_RRTConnect": 2, "geometric_RRT": 2, "geometric_ViaPoint": 2}
    assert sorted(runs["shard"].unique()) == [0, 1]


@pytest.mark.slow
def test_plot_py_on_a_plain_ompl_database(tmp_path):
    # A log from a plain ot.Benchmark (no machinery of ours), turned into a DB by OMPL.
    ss = boxes_setup()
    si = ss.getSpaceInformation()
    bench = ot.Benchmark(ss, "plain")
    bench.addPlanner(og.RRTConnect(si))
    bench.addPlanner(og.RRTstar(si))
    bench.benchmark(ot.Request(0.15, 1024.0, 2, 0.02, False, False, False))
    log, db = tmp_path / "plain.log", tmp_path / "plain.db"
    bench.saveResultsToFile(str(log))
    ot.readBenchmarkLog(str(db), [str(log)], False)
    done = subprocess.run([sys.executable, str(ROOT / "benchmark" / "plot.py"), str(db),
                           "--out", str(tmp_path / "plots")], capture_output=True, text=True,
                          timeout=120)
    assert done.returncode == 0, done.stderr[-2000:]
    names = {p.name for p in (tmp_path / "plots").glob("*.png")}
    assert {Path(line).name for line in done.stdout.split()} == names
    assert {"plain_time.png", "plain_length.png", "plain_success.png"} <= names
    assert any(n.startswith("plain_progress_best_cost") for n in names)  # RRT*'s progress
    assert "plain_ee_path.png" not in names  # no such column: skipped


def test_plot_py_on_a_hand_made_moveit_style_database(tmp_path):
    db = tmp_path / "moveit.db"
    with sqlite3.connect(db) as conn:
        conn.executescript(
            "CREATE TABLE experiments (id INTEGER PRIMARY KEY, name VARCHAR(512));"
            "CREATE TABLE plannerConfigs (id INTEGER PRIMARY KEY, name VARCHAR(512), "
            "settings TEXT);"
            "CREATE TABLE runs (id INTEGER PRIMARY KEY, experimentid INTEGER, plannerid "
            "INTEGER, total_time REAL, path_plan_length REAL, solved BOOLEAN);"
            "INSERT INTO experiments VALUES (1, 'pick');"
            "INSERT INTO plannerConfigs VALUES (1, 'RRTConnectkConfigDefault', ''),"
            " (2, 'PRMkConfigDefault', '');")
        rng = np.random.default_rng(0)
        for i in range(12):
            conn.execute("INSERT INTO runs VALUES (?, 1, ?, ?, ?, ?)",
                         (i + 1, 1 + i % 2, float(rng.uniform(0.1, 1)),
                          float(rng.uniform(1, 2)), int(i % 5 != 0)))
    files = make_plots(db, tmp_path / "plots")
    assert {f.name for f in files} == {"pick_time.png", "pick_length.png", "pick_success.png"}
    assert all(f.stat().st_size > 1000 for f in files)


def test_summary_tables_and_targets():
    rows = []
    for planner, time_s, path in (("ASDTRRT", 1.0, 700.0), ("RRTConnect", 2.0, 1000.0),
                                  ("RRTstar", 1.1, 1000.0), ("BiTRRT", 3.0, 900.0)):
        for k in range(3):
            rows.append({"experiment": "roadway-transport", "planner": planner, "status": 6,
                         "time": time_s + 0.01 * k, "solution_length": 1.0,
                         "ee_path_length_mm": path + k})
    df = pd.DataFrame(rows)
    lines = target_lines(df)
    assert any(line.strip().startswith("MISS") and "0.8 x RRTstar" in line for line in lines)
    assert any(line.strip().startswith("PASS") and "0.6 x RRTConnect " in line
               for line in lines)
    assert any(line.strip().startswith("PASS") and "every run: 3/3" in line for line in lines)


def _run_py(*args, timeout=240):
    return subprocess.run([sys.executable, str(ROOT / "benchmark" / "run.py"), *args],
                          cwd=ROOT, capture_output=True, text=True, timeout=timeout)


@pytest.mark.slow
def test_run_py_bad_input_is_one_line():
    bad = _run_py(str(ROOT / "problems" / "plane2d.yaml"), "--planners", "ASDTRRT,Nope")
    assert bad.returncode == 2
    assert "unknown planner(s) Nope; configured planners:" in bad.stderr
    assert len(bad.stderr.strip().splitlines()) == 1
    missing = _run_py("no/such/problem.yaml")
    assert missing.returncode == 2 and "file not found" in missing.stderr
    numbers = _run_py(str(ROOT / "problems" / "plane2d.yaml"), "--runs", "0")
    assert numbers.returncode == 2 and "must be at least 1" in numbers.stderr


@pytest.mark.slow
def test_run_py_quick_plane2d(tmp_path):
    out = tmp_path / "plane2d"
    done = _run_py(str(ROOT / "problems" / "plane2d.yaml"), "--quick", "--out", str(out))
    assert done.returncode == 0, done.stderr[-3000:]
    runs = _runs(out / "benchmark.db")
    planners = {f.stem for f in (ROOT / "planners").glob("*.yaml")}
    assert len(runs) == 3 * len(planners)
    assert runs.groupby("planner_name").size().eq(3).all()
    assert runs["ee_path_length_mm"].notna().any()
    asd = runs[runs["planner_name"] == "geometric_ASDTRRT"]
    assert asd["iterations"].notna().all() and asd["start_tree_size"].notna().all()
    for name in ("summary.csv", "summary.md", "command.txt", "plots/plane2d_time.png"):
        assert (out / name).exists(), name
    assert "--quick" in (out / "command.txt").read_text()
    assert "## Targets" in (out / "summary.md").read_text()


@pytest.mark.slow
def test_run_py_quick_roadway(tmp_path, roadway_path):
    out = tmp_path / "roadway"
    done = _run_py(str(roadway_path), "--quick", "--out", str(out),
                   timeout=1800)
    assert done.returncode == 0, done.stderr[-3000:]
    runs = _runs(out / "benchmark.db")
    assert runs["experiment_name"].str.contains("transport").any()
    assert runs.groupby(["experiment_name", "planner_name"]).size().eq(2).all()
    for column in ("ee_path_length_mm", "trajectory_duration", "iterations"):
        assert column in runs and runs[column].notna().any(), column
    text = (out / "summary.md").read_text()
    assert "Whole task" in text and ("PASS" in text or "MISS" in text)
    # Every planner ran at the problem's safety section, and the database says so.
    with sqlite3.connect(out / "benchmark.db") as conn:
        settings = [text for (text,) in conn.execute("SELECT settings FROM plannerConfigs")]
    assert settings and all("safety clearance mm = 50" in s and "self clearance mm = 10" in s
                            and "pipe swing deg = 0.5" in s for s in settings)

