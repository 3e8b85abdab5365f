"""The whole-task table (paper Table 3 layout) and the whole task as the main job's follow-up."""

from __future__ import annotations

import math
import sys

import pandas as pd

from asdtrrt_ompl.bench import FinishedJob, Job, JobRequest, RunProtocol
from asdtrrt_ompl.planners.configs import PlannerConfig
from asdtrrt_ompl.planners.seeding import derive_seed
from asdtrrt_ompl.studies.whole_task.followup import TRIALS_KEY, WholeTask
from asdtrrt_ompl.studies.whole_task.table import AORRTC_NOTE, task_table
from asdtrrt_ompl.studies.whole_task.trials import TaskTrials, run_whole_task, task_planners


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


class _Outputs:
    """The two things the follow-up does with the job's output directory."""

    def __init__(self, root):
        self.root, self.meta = root, {}

    def write_text(self, rel, text):
        (self.root / rel).write_text(text)

    def set_meta(self, **entries):
        self.meta.update(entries)


def test_a_resumed_campaigns_follow_up_continues_the_trials_and_their_seeds(tmp_path,
                                                                            monkeypatch,
                                                                            roadway_path):
    """Two trials done (the manifest says so, task_runs.csv holds them): the follow-up of a
    4-run campaign runs trials 2 and 3 with the seeds a fresh campaign gives them, and keeps
    the first two."""
    planned = []

    def trials(items, *args, **kwargs):
        planned.extend(items)
        return pd.DataFrame([{"planner": c.display_name, "trial": k, "seed": s, "success": True,
                              "duration_s": 10.0, "ee_path_length_mm": 900.0, "problem": path}
                             for path, c, k, s in items])

    monkeypatch.setattr(sys.modules[run_whole_task.__module__], "run_trials", trials)
    seeds = [derive_seed(3, "whole task", k) for k in range(4)]
    # the trials done before, in the columns an earlier version wrote
    pd.DataFrame({"planner": ["ASDTRRT"] * 2, "trial": [0, 1], "seed": seeds[:2],
                  "success": [True, True], "operation_time": [11.0, 12.0],
                  "ee_path_mm": [800.0, 1000.0]}).to_csv(tmp_path / "task_runs.csv", index=False)
    outputs = _Outputs(tmp_path)
    done = FinishedJob(request=JobRequest(problem=roadway_path),
                       job=Job((PlannerConfig("ASDTRRT", "ASDTRRT"),),
                               RunProtocol(runs=4, time_limit=1.0, max_iterations=0, seed=3)),
                       outputs=outputs, meta={TRIALS_KEY: 2}, should_stop=lambda: False,
                       say=lambda line: None)
    text = WholeTask().run(done)
    assert [(k, s) for _, _, k, s in planned] == [(2, seeds[2]), (3, seeds[3])]
    assert all(path == str(roadway_path.resolve()) for path, _, _, _ in planned)
    written = pd.read_csv(tmp_path / "task_runs.csv")
    assert list(written["trial"]) == [0, 1, 2, 3] and list(written["seed"]) == seeds
    assert "operation_time" not in written and list(written["duration_s"]) == [11, 12, 10, 10]
    assert outputs.meta == {TRIALS_KEY: 4}
    assert "| ASDTRRT | 10.75 ± 0.96 | 900.0 ± 81.6 | 4/4 |" in text   # the old trials too


def test_a_table_with_aorrtc_says_what_is_done_about_its_upstream_defect():
    trials = _trials("duration_s", "ee_path_length_mm")
    assert AORRTC_NOTE not in task_table(trials)
    trials.loc[3, "planner"] = "AORRTC"
    assert task_table(trials).endswith(AORRTC_NOTE)
