"""The generic-arms report follows the database's numbers (targets PASS or MISS), a tiny
real campaign on the hand-written arm goes through the benchmark machinery, and
``benchmark/generic_arms.py`` refuses bad input and a missing extra in one line."""

from __future__ import annotations

import sqlite3
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest
from toy_arm import toy_spec

from asdtrrt_ompl.bench import (
    Campaign,
    ExperimentSource,
    RunProtocol,
    build_database,
    ratio,
    read_runs,
    run_campaign,
    select_planners,
)
from asdtrrt_ompl.planners.configs import default_planner_dir, load_planner_configs
from asdtrrt_ompl.studies.generic_arms.report import (
    arm_targets,
    check_rows,
    stats,
    summary_markdown,
)
from asdtrrt_ompl.task.arm_models import robot_data_share
from asdtrrt_ompl.task.generic_arms import campaign_argument

ROOT = Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "benchmark" / "generic_arms.py"
PLANNERS = ("ASDTRRT", "RRTConnect", "RRTConnect+simplify")


def runs_frame(rows, counters=True):
    """A runs table as ``read_runs`` gives it: (experiment, planner, status, time, path,
    clipping segments, checker calls)."""
    out = []
    for e, p, status, t, length, clip, calls in rows:
        row = {"experiment": e, "planner": p, "status": status, "time": t,
               "solution_length": length,
               "ee_path_length_m": None if length is None else length / 4,
               "dense_audit_clipping_segments": clip, "checker_validity_calls": calls}
        if counters and p == "ASDTRRT":
            row["validity_checks"] = calls / 2
        out.append(row)
    return pd.DataFrame(out)


EXACT, TIMEOUT = 6, 4


def test_targets_pass_when_every_arm_scene_meets_them():
    runs = runs_frame([
        ("ur5-table-q0-isvalid", "ASDTRRT", EXACT, 0.5, 8.0, 0, 100),
        ("ur5-table-q1-isvalid", "ASDTRRT", EXACT, 0.7, 8.0, 0, 300),
        ("ur5-table-q0-isvalid", "RRTConnect+simplify", EXACT, 1.0, 10.0, 1, 500),
        ("ur5-table-q0-isvalid", "RRTConnect", EXACT, 0.4, 20.0, 0, 200),
        ("ur5-table-q0-clearance", "ASDTRRT", EXACT, 1.0, 8.0, 0, 100),
    ])
    lines = [v.line for v in arm_targets(runs)]
    assert [line.split()[0] for line in lines] == ["PASS"] * 6
    assert "ur5-table 0.600" in lines[0] and "ur5-table 0.800" in lines[1]
    assert "0 of 2 paths clipped" in lines[2] and "1 of 1 runs solved" in lines[3]
    assert "ur5-table 1.667" in lines[4] and "ur5 1.500" in lines[5]


def test_a_miss_names_its_numbers_and_a_missing_ratio_is_a_dash():
    runs = runs_frame([
        ("ur5-table-q0-isvalid", "ASDTRRT", EXACT, 0.9, 9.5, 2, 100),
        ("ur5-table-q0-isvalid", "RRTConnect+simplify", EXACT, 1.0, 10.0, 0, 500),
        ("ur5-table-q0-isvalid", "RRTConnect", EXACT, 0.1, 20.0, 0, 200),
        ("panda-cage-q0-isvalid", "ASDTRRT", EXACT, 0.5, 5.0, 0, 100),
        ("panda-cage-q0-isvalid", "RRTConnect+simplify", TIMEOUT, 5.0, None, None, 900),
        ("panda-cage-q0-isvalid", "RRTConnect", EXACT, 0.0, 5.0, 0, 10),
        ("panda-cage-q0-clearance", "ASDTRRT", TIMEOUT, 5.0, None, None, 100),
        ("panda-cage-q1-clearance", "ASDTRRT", EXACT, 2.0, 5.0, 0, 100),
    ])
    time, path, clipping, solved, slower, moonshot = (v.line for v in arm_targets(runs))
    assert time.startswith("MISS") and "panda-cage —" in time and "ur5-table 0.900" in time
    assert path.startswith("MISS") and "ur5-table 0.950" in path
    assert clipping.startswith("MISS") and "1 of 2 paths clipped" in clipping
    assert solved.startswith("MISS") and "1 of 2 runs solved" in solved
    assert slower.startswith("MISS") and "panda-cage 4.000" in slower
    assert moonshot.startswith("MISS") and "panda —" in moonshot and "ur5 9.000" in moonshot
    assert ratio(1.0, 0.0) != ratio(1.0, 0.0) and ratio(float("nan"), 1.0) != 0


def test_the_summary_shows_counters_it_has_and_names_those_it_lacks():
    runs = runs_frame([("ur5-table-q0-isvalid", "ASDTRRT", EXACT, 0.5, 8.0, 0, 100),
                       ("ur5-table-q0-isvalid", "RRTConnect", EXACT, 0.4, 20.0, 0, 200),
                       ("plane2d", "RRTConnect", EXACT, 0.4, 20.0, 0, 200)])
    text = summary_markdown(runs, "python benchmark/generic_arms.py", "note")
    assert "N/A   2a" in text and "## Targets" in text
    assert "| isvalid | ASDTRRT | 1/1 | 100 | 50 |" in text
    assert "| isvalid | RRTConnect | 1/1 | 200 | — |" in text
    assert "Not in the database (no planner recorded them): checker_clearance_calls, " \
        "motion_checks" in text
    assert "plane2d" not in text           # other experiments are not the benchmark's
    bare = summary_markdown(runs_frame([("ur5-table-q0-isvalid", "ASDTRRT", EXACT, 0.5, 8.0,
                                         0, 100)], counters=False), "c", "n")
    assert "validity_checks" in bare.split("Not in the database")[1].splitlines()[0]
    assert check_rows(runs.iloc[:0].assign(arm=[], scene=[], checker=[]), []) == []


@pytest.mark.slow
def test_a_tiny_campaign_on_the_hand_written_arm_reports_from_its_database(tmp_path):
    argument = campaign_argument([toy_spec(tmp_path)], ["table"], ["isvalid", "clearance"],
                                 seed=5, queries=1)
    planners = tuple(select_planners(load_planner_configs(default_planner_dir()), PLANNERS))
    names = ("toy-table-q0-isvalid", "toy-table-q0-clearance")
    result = run_campaign(Campaign(
        source=ExperimentSource("asdtrrt_ompl.task.generic_arms:load_arms", argument),
        experiments=names, planners=planners,
        protocol=RunProtocol(runs=1, time_limit=5.0, max_iterations=0, seed=5),
        out_dir=str(tmp_path / "out"), jobs=1), show_progress=False)
    db = build_database(tmp_path / "out" / "benchmark.db", result.log_files)
    runs = read_runs(db)
    assert len(runs) == 6 and set(runs["experiment"]) == set(names)
    for column in ("dense_audit_clipping_segments", "checker_validity_calls",
                   "ee_path_length_m", "dense_audit_states"):
        assert runs[column].notna().all(), column
    clearance = runs[runs["experiment"] == names[1]]
    assert clearance["checker_clearance_calls"].notna().all()
    lines = [v.line for v in arm_targets(runs)]
    assert len(lines) == 6 and all(line.split()[0] in ("PASS", "MISS") for line in lines)
    table = stats(runs)
    assert ("toy", "table", "isvalid", "ASDTRRT") in table
    with sqlite3.connect(db) as conn:
        settings = conn.execute("SELECT settings FROM plannerConfigs").fetchone()[0]
    assert "validity resolution" in settings


def _script(*args):
    return subprocess.run([sys.executable, str(SCRIPT), *map(str, args)], cwd=ROOT,
                          capture_output=True, text=True, timeout=600)


@pytest.mark.slow
@pytest.mark.parametrize("args,message", [
    (("--arms", "ur5,kuka"), "--arms: unknown entry 'kuka'"),
    (("--checkers", "fast"), "--checkers: unknown entry 'fast'"),
    (("--planners", "PRM9"), "unknown planner(s) PRM9"),
    (("--runs", "0"), "argument --runs: must be at least 1"),
])
def test_the_script_refuses_bad_input_in_one_line(tmp_path, args, message):
    done = _script(*args, "--out", tmp_path / "x")
    assert done.returncode == 2 and message in done.stderr, done.stderr
    assert len(done.stderr.strip().splitlines()) == 1 or "usage:" in done.stderr
    assert not (tmp_path / "x").exists()


def test_without_the_extra_the_script_says_how_to_install_it(tmp_path, monkeypatch, capsys):
    from asdtrrt_ompl.planners.configs import load_reference
    from asdtrrt_ompl.task import arm_models

    monkeypatch.setattr(arm_models, "robot_data_share", lambda: None)
    main = load_reference(f"{SCRIPT}:main")
    assert main(["--out", str(tmp_path / "x")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == ["generic_arms.py: error: example-robot-data (the UR5 and Panda files) is "
                   "not installed; install the extra: pip install -e '.[arms]'"]
    assert not (tmp_path / "x").exists()


@pytest.mark.slow
@pytest.mark.skipif(robot_data_share() is None, reason="example-robot-data (the arms extra) "
                    "is not installed")
def test_the_script_runs_a_published_arm(tmp_path):
    out = tmp_path / "arms"
    done = _script("--arms", "panda", "--scenes", "table", "--queries", 1, "--runs", 1,
                   "--time", 3, "--jobs", 1, "--checkers", "isvalid", "--out", out)
    assert done.returncode == 0, done.stderr[-2000:]
    summary = (out / "summary.md").read_text()
    assert "Targets (fixed in advance" in summary and "| panda | table | isvalid |" in summary
    assert "N/A   2a" in summary
    assert (out / "command.txt").read_text().startswith("python benchmark/generic_arms.py")
