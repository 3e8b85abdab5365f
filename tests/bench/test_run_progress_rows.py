"""Progress rows dense enough for Planner Arena's Progress tab, for every planner, however
short its runs; checked with Planner Arena's own loading code and fit where it is installed."""

from __future__ import annotations

import itertools
import sqlite3
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from asdtrrt_ompl.bench import Campaign, RunProtocol, run_campaign
from asdtrrt_ompl.bench.run_progress_rows import TARGET_ROWS, ProgressRecorder, thin, with_native
from asdtrrt_ompl.bench.spec import ExperimentSource
from asdtrrt_ompl.planners.configs import PlannerConfig

HERE = Path(__file__).resolve().parent
BOXES = str(HERE / "bench_boxes.py")
#: The fewest progress rows a run must have (Planner Arena's loess needs several per run).
MIN_ROWS = 5


class _Counter:
    calls = valid = 0
    armed = False


def test_the_recorder_samples_a_short_run_densely():
    # A clock that advances 1 µs per reading: the same rows however busy the machine is.
    ticks = itertools.count()
    counter = _Counter()
    rec = ProgressRecorder(counter, clock=lambda: 1e-6 * next(ticks))
    counter_on = rec.tick
    rec.start()
    t0 = rec.clock()
    while rec.clock() - t0 < 0.01:          # 10 ms of validator calls
        counter.calls += 1
        counter_on()
    rec.stop()
    names, rows, spacing = rec.rows(0.01)
    assert names == ["time REAL", "validator motion checks INTEGER",
                     "validator valid motions INTEGER"]
    assert 20 <= len(rows) <= 2 * TARGET_ROWS       # a row per quarter millisecond or so
    times = [float(r["time REAL"]) for r in rows]
    assert times == sorted(times) and 0 < times[0] and times[-1] < 0.01
    assert 0 < spacing < 0.001
    # Samples after the run's recorded end (OMPL checking the solution) are not the planner's.
    assert len(rec.rows(0.005)[1]) < len(rows)


def test_thinning_keeps_first_last_and_spreads_evenly():
    items = list(range(1000))
    kept = thin(items, 80)
    assert len(kept) == 80 and kept[0] == 0 and kept[-1] == 999
    gaps = {b - a for a, b in zip(kept, kept[1:], strict=False)}
    assert gaps <= {12, 13}
    native = [{"time REAL": str(0.01 * k), "best cost REAL": str(10.0 - 0.01 * k),
               "iterations INTEGER": str(k)} for k in range(200)]
    ours = [{"time REAL": str(0.005 + 0.05 * k), "validator motion checks INTEGER": str(k)}
            for k in range(20)]
    names, rows = with_native(["best cost REAL", "iterations INTEGER", "time REAL"], native,
                              ["time REAL", "validator motion checks INTEGER"], ours)
    assert names == ["best cost REAL", "iterations INTEGER", "time REAL",
                     "validator motion checks INTEGER"]
    assert len(rows) == 20 + 2 * TARGET_ROWS and all(set(r) == set(names) for r in rows)
    times = [float(r["time REAL"]) for r in rows]
    assert times == sorted(times)
    assert sum(r["best cost REAL"] == "nan" for r in rows) == 20     # our rows: no cost


def _campaign(out: Path, planners, protocol: RunProtocol) -> Path:
    campaign = Campaign(source=ExperimentSource(f"{BOXES}:boxes_experiments", "pymv"),
                        experiments=("boxes-pymv",), planners=planners, protocol=protocol,
                        out_dir=str(out))
    result = run_campaign(campaign, show_progress=False)
    assert not result.failures
    return Path(result.database)


@pytest.fixture(scope="module")
def full_time_db(tmp_path_factory) -> Path:
    """RRT* optimising to its time limit: OMPL's own progress rows (best cost, iterations)
    beside ours."""
    return _campaign(tmp_path_factory.mktemp("full"), (PlannerConfig("RRTstar", "RRTstar"),),
                     RunProtocol(runs=4, time_limit=0.3, max_iterations=0, seed=3,
                                 first_solution=False))


@pytest.fixture(scope="module")
def arena_db(tmp_path_factory) -> Path:
    """A campaign of sub-second runs: stock RRTConnect (raw), AS-DTRRT (Python), RRT* (to its
    first solution) and a Python test planner, on a problem with a Python motion validator."""
    planners = (PlannerConfig("RRTConnect", "RRTConnect"), PlannerConfig("ASDTRRT", "ASDTRRT"),
                PlannerConfig("RRTstar", "RRTstar"),
                PlannerConfig("ViaPoint", "ViaPoint", factory=f"{BOXES}:ViaPointPlanner"))
    return _campaign(tmp_path_factory.mktemp("arena"), planners,
                     RunProtocol(runs=10, time_limit=2.0, max_iterations=5000, seed=3))


def test_every_run_of_every_planner_has_dense_progress_rows(arena_db):
    with sqlite3.connect(arena_db) as conn:
        per_run = conn.execute(
            "SELECT p.name, r.id, r.time, r.progress_interval, "
            "(SELECT COUNT(*) FROM progress g WHERE g.runid = r.id) "
            "FROM runs r JOIN plannerConfigs p ON r.plannerid = p.id").fetchall()
        columns = [c[1] for c in conn.execute("PRAGMA table_info(progress)")]
    assert {name for name, *_ in per_run} == {"geometric_RRTConnect", "geometric_ASDTRRT",
                                               "geometric_RRTstar", "geometric_ViaPoint"}
    for name, run, seconds, interval, rows in per_run:
        assert rows >= MIN_ROWS, (name, run, seconds, rows)
        assert rows <= 2 * TARGET_ROWS
        assert 0 < interval < seconds, (name, interval, seconds)   # the recorded spacing
    assert max(seconds for *_, seconds, _, _ in per_run) < 1.0    # sub-second runs
    # First-solution runs keep no OMPL rows (its best cost is infinite until the end).
    assert columns == ["runid", "time", "validator_motion_checks", "validator_valid_motions"]


ARENA_SCRIPT = textwrap.dedent('''
    import io, sys
    import polars as pl
    import plotnine as p9
    from plannerarena.database import load_database
    from plannerarena.performance import boxplot, enums_plot

    data = load_database(sys.argv[1])
    assert data["problem_names"], "no experiment"
    for experiment in data["problem_names"]:
        runs = data["runs"].filter(pl.col("experiment") == experiment)
        # Progress tab: the plot of plannerarena/progress.py (1.0.x), every attribute,
        # every planner together as the tab draws them.
        df = data["progress"].join(runs.select(["id", "planner"]), left_on="runid",
                                   right_on="id")
        for attr in data["progress"].columns[2:]:
            plot = (p9.ggplot(df, p9.aes(x="time", y=attr, color="planner", fill="planner"))
                    + p9.xlab("time (s)")
                    + p9.geom_smooth(na_rm=True, method="loess", span=0.1, se=False))
            plot.save(io.BytesIO(), format="png", verbose=False)
            counts = (p9.ggplot(df, p9.aes(x="time", color="planner"))
                      + p9.geom_freqpoly(binwidth=1))
            counts.save(io.BytesIO(), format="png", verbose=False)
            print("progress ok", experiment, attr)
        # Overall performance tab: its own box plot and enum bar chart functions.
        for attr in ("time", "solution length", "status"):
            enums = data["enums"].filter(pl.col("name") == attr)
            plot = (enums_plot(runs, enums, []) if len(enums)
                    else boxplot(runs, attr, [], "o", False))
            plot.save(io.BytesIO(), format="png", verbose=False)
            print("performance ok", experiment, attr)
''')


@pytest.mark.slow
def test_a_planner_running_to_its_limit_keeps_ompls_progress_beside_ours(full_time_db):
    with sqlite3.connect(full_time_db) as conn:
        columns = [c[1] for c in conn.execute("PRAGMA table_info(progress)")]
        costs = conn.execute("SELECT COUNT(best_cost), COUNT(validator_motion_checks), "
                             "COUNT(*) FROM progress").fetchone()
    assert {"best_cost", "iterations", "validator_motion_checks"} <= set(columns)
    assert costs[0] > 0 and costs[1] > 0 and costs[2] <= 4 * 4 * TARGET_ROWS


@pytest.mark.parametrize("which", ["arena_db", "full_time_db"])
def test_planner_arena_loads_the_database_and_fits_every_progress_attribute(which, request,
                                                                            tmp_path):
    pytest.importorskip("plannerarena", reason="Planner Arena is not installed "
                        "(pip install plannerarena)")
    db = request.getfixturevalue(which)
    script = tmp_path / "arena.py"
    script.write_text(ARENA_SCRIPT)
    # In a process of its own: a failed fit has crashed the interpreter (a native loess).
    done = subprocess.run([sys.executable, str(script), str(db)], capture_output=True,
                          text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-3000:]
    with sqlite3.connect(db) as conn:
        attributes = len(list(conn.execute("PRAGMA table_info(progress)"))) - 2
    lines = done.stdout.split("\n")
    assert sum(line.startswith("progress ok") for line in lines) == attributes >= 2
    assert sum(line.startswith("performance ok") for line in lines) == 3
