"""The whole-task stage runs each trial in a supervised worker process: a planner's native
crash costs that trial only, and every failure says why (stage, planner status, message).
"""

from __future__ import annotations

from pathlib import Path

import pytest

from asdtrrt_ompl.planners.configs import PlannerConfig
from asdtrrt_ompl.studies.whole_task.table import failure_table
from asdtrrt_ompl.studies.whole_task.trials import run_whole_task

HERE = Path(__file__).resolve().parent


@pytest.mark.slow
def test_a_native_crash_costs_one_trial_and_every_failure_says_why(roadway_path):
    configs = [PlannerConfig("Crash", "RRTConnect",
                             factory=f"{HERE / 'crashing_planner.py'}:CrashPlanner"),
               PlannerConfig("AORRTC", "AORRTC"), PlannerConfig("ASDTRRT", "ASDTRRT")]
    lines: list[str] = []
    table = run_whole_task(str(roadway_path), configs, trials=1, seed=1,
                           time_limit=5.0, report=lines.append)
    rows = {r["planner"]: r for r in table.to_dict("records")}
    assert set(rows) == {"Crash", "AORRTC", "ASDTRRT"}  # the crash did not end the stage
    crash = rows["Crash"]
    assert not crash["success"] and crash["failure_stage"] == "worker process"
    assert crash["failure_status"] == "died" and "SIGSEGV" in crash["failure"]
    assert rows["ASDTRRT"]["success"], rows["ASDTRRT"]
    aorrtc = rows["AORRTC"]
    if not aorrtc["success"]:  # ompl 2.0.1: a zero-length "exact" path
        assert aorrtc["failure_stage"] and aorrtc["failure"], aorrtc
    text = failure_table(table)
    assert "Crash" in text and "worker process" in text and "SIGSEGV" in text
    assert all(("failure (" in line) == ("failure" in line) for line in lines), lines
