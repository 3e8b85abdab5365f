"""The whole-task table (paper Table 3 layout) and the whole task as the main job's follow-up."""

from __future__ import annotations

import math

import pandas as pd

from asdtrrt_ompl.bench import Job, JobRequest, RunProtocol
from asdtrrt_ompl.planners.configs import PlannerConfig
from asdtrrt_ompl.planners.seeding import derive_seed
from asdtrrt_ompl.studies.whole_task.followup import TRIALS_KEY, WholeTask
from asdtrrt_ompl.studies.whole_task.table import task_table
from asdtrrt_ompl.studies.whole_task.trials import TaskTrials, task_planners


def _trials(time: str, path: str) -> pd.DataFrame:
    return pd.DataFrame({
        "planner": ["ASDTRRT", "ASDTRRT", "RRTstar", "RRTstar"],
        "success": [True, True, True, False],
        time: [10.0, 12.0, 20.0, math.nan],
        path: [800.0, 1000.0, 1000.0, math.nan]})


def test_task_table_counts_successes_and_compares_with_the_peers():
    table = task_table(_trials("duration_s", "ee_path_length_mm"))
    assert "2/2" in table and "1/2" in table
    assert "-45.00 %" in table and "-10.00 %" in table  # (11-20)/20 and (900-1000)/1000
    assert "RRT*: -20.22 % / -21.17 %" in table  # the paper's change beside ours


def test_task_table_reads_the_old_column_names_of_committed_results():
    assert task_table(_trials("operation_time", "ee_path_mm")) == \
        task_table(_trials("duration_s", "ee_path_length_mm"))


def test_task_planners_leave_out_rows_that_would_repeat():
    names = ["ASDTRRT", "ASDTRRT-raw", "ASDTRRT-eager", "ASDTRRT-noAPF", "ASDTRRT-fixedStep",
             "DTRRT"]
    stock = [PlannerConfig("RRTConnect", "RRTConnect"),
             PlannerConfig("RRTConnect+cut", "RRTConnect"), PlannerConfig("RRTstar", "RRTstar")]
    kept = task_planners([PlannerConfig(n, "ASDTRRT") for n in names] + stock)
    # AS-DTRRT, the paper's D-RRT stand-in and the stock planners; no pipeline, no ablation.
    assert [c.display_name for c in kept] == ["ASDTRRT", "DTRRT", "RRTConnect", "RRTstar"]


def test_the_follow_up_runs_for_roadway_campaigns_and_continues_its_seeds(tmp_path):
    request = JobRequest(problem=tmp_path / "roadway.yaml")
    follow_up = WholeTask()
    assert follow_up.wanted(request, "roadway")
    assert not follow_up.wanted(request, "plane2d")
    assert not WholeTask(enabled=False).wanted(request, "roadway")
    assert not follow_up.wanted(JobRequest(problem=request.problem, equal_time=True),
                                "roadway")
    job = Job((), RunProtocol(runs=2, time_limit=1.0, max_iterations=0, seed=3))
    # Every trial runs in a process of its own, seeded there: the job's process needs none.
    assert follow_up.process_seed(job, {TRIALS_KEY: 2}) is None
    first, later = (TaskTrials((("p.yaml", None, k, derive_seed(3, "whole task", k)),), 1.0)
                    for k in (0, 2))
    assert 1 <= first.global_seed < 2**31 - 1 and first.global_seed != later.global_seed
    assert follow_up.files == ("task_runs.csv",)
