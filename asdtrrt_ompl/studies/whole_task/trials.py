"""The whole roadway task's trials, through ``task.plan.run_task``.

* :func:`run_whole_task` — every segment planned and retimed by ``run_task``, per planner
  and trial; each planner gets the same seeds (derived from the campaign seed and the
  trial index, not the planner), so the trials differ only by the planner;
* :func:`run_trials` — any list of trials (problem, planner, trial, seed) in supervised
  worker processes, ``workers`` at once, each running its share one trial after another
  (:class:`TaskTrials`: a native crash costs the trial in progress);
* :func:`task_planners` — the planners of the whole-task table.
"""

from __future__ import annotations

import math
import threading
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from asdtrrt_ompl.bench import ASDTRRT, Isolated, run_isolated
from asdtrrt_ompl.planners.seeding import derive_seed

#: The file of every trial.
TASK_RUNS = "task_runs.csv"


def trial_deadline(time_limit: float) -> float:
    """Seconds a trial may take in its worker before it is killed: every planned segment at
    its limit with room to spare, plus retiming and the dense re-check."""
    return 10.0 * time_limit + 300.0


@dataclass(frozen=True)
class TaskTrials:
    """Whole-task trials run one after another in one worker process of their own
    (:func:`~asdtrrt_ompl.bench.run_isolated`), one result (a ``task_runs.csv`` row) per
    trial: a native crash or a hang costs the trial in progress, and the rest go on in a
    new worker (:func:`run_trials`).

    ``items`` are ``(problem path, planner config, trial, trial seed)``.  Each trial
    restarts OMPL's global RNG from its seed (:func:`~asdtrrt_ompl.task.plan.run_task`), so
    it repeats exactly whether it runs first in its process or after others; a problem is
    loaded, and its world built, once for the trials that follow each other on it.
    """

    items: tuple
    time_limit: float
    clearance: float | None = None
    quiet: bool = True
    robot_urdf: str | None = None

    @property
    def global_seed(self) -> int:
        # The process's start seed (OMPL takes 1..2**31-2); every trial restarts the RNG.
        return int(self.items[0][3]) % (2**31 - 2) + 1

    def execute(self, emit, should_stop) -> None:
        from asdtrrt_ompl.problem.roadway import load_problem
        from asdtrrt_ompl.problem.safety import with_clearance

        loaded: tuple[str, object] | None = None
        for path, config, trial, seed in self.items:
            if should_stop():
                return
            if loaded is None or loaded[0] != path:
                problem = load_problem(path, robot_urdf=self.robot_urdf)
                if self.clearance is not None:
                    problem = with_clearance(problem, self.clearance)
                loaded = (path, problem)
            emit(trial_row(loaded[1], config, trial, seed, self.time_limit))


def trial_row(problem, config, trial: int, seed: int, time_limit: float) -> dict:
    """The ``task_runs.csv`` row of one trial, run here."""
    from asdtrrt_ompl.task.plan import run_task

    # The trial reports no clearance: the re-check checks every sample, measures nothing.
    result = run_task(problem, config, seed, time_limit, retime="toppra",
                      measure_clearance=False)
    success = bool(result.success)
    return {
        "planner": config.display_name, "trial": trial, "seed": seed, "success": success,
        "duration_s": float(result.duration_s) if success else math.nan,
        "ee_path_length_mm": float(result.ee_path_length_mm) if success else math.nan,
        **_quintic(result, success),
        "planning_time": float(result.planning_time_s),
        "failure_stage": "" if success else _stage(result.failed_segment),
        "failure_status": "" if success else result.failed_status,
        "failure": "" if success else result.message,
    }


def _stage(failed: str) -> str:
    """``failed_segment`` as a stage: a segment's name gets its kind."""
    return failed if failed in ("retiming", "re-check") or failed.startswith("key pose") \
        else f"segment {failed}"


def _lost_row(config, trial: int, seed: int, ended: Isolated) -> dict:
    return {"planner": config.display_name, "trial": trial, "seed": seed, "success": False,
            "duration_s": math.nan, "ee_path_length_mm": math.nan,
            "quintic_duration_s": math.nan, "quintic_ee_path_length_mm": math.nan,
            "planning_time": math.nan, "failure_stage": "worker process",
            "failure_status": ended.ended, "failure": ended.reason}


def run_whole_task(problem_path: str, configs, trials: int, seed: int, time_limit: float,
                   should_stop: Callable[[], bool] = lambda: False,
                   report: Callable[[str], None] | None = None,
                   first_trial: int = 0, clearance: float | None = None,
                   robot_urdf: str | None = None, workers: int = 1) -> pd.DataFrame:
    """One row per planner and trial: planner, trial, seed, success, duration_s and
    ee_path_length_mm with TOPP-RA, quintic_duration_s and quintic_ee_path_length_mm (the paper's
    retiming, eqs (19)-(20), of the same joint path), planning_time [s], and for a failure
    its stage (``failure_stage``: the segment, ``retiming``, ``re-check`` or ``worker
    process``), the planner's status (``failure_status``) and the message (``failure``).

    ``configs`` are :class:`~asdtrrt_ompl.planners.configs.PlannerConfig`; every planner
    gets the same seeds (from ``seed`` and the trial).  Trials are numbered from
    ``first_trial`` (a resumed campaign continues the numbering and seeds).  ``clearance``
    [mm] replaces the problem's ``safety.clearance`` (the campaign's); ``robot_urdf`` its
    arm (``--robot-urdf``); the rest as :func:`run_trials`.
    """
    path = str(Path(problem_path).resolve())
    items = [(path, config, trial, derive_seed(seed, "whole task", trial))
             for trial in range(first_trial, first_trial + trials) for config in configs]
    table = run_trials(items, time_limit, should_stop, report, clearance, robot_urdf, workers)
    return table.drop(columns="problem") if len(table) else table


def run_trials(items: list, time_limit: float, should_stop: Callable[[], bool] = lambda: False,
               report: Callable[[str], None] | None = None, clearance: float | None = None,
               robot_urdf: str | None = None, workers: int = 1) -> pd.DataFrame:
    """Run whole-task trials ``items`` (``(problem path, config, trial, seed)``); one row
    each, in their order (:func:`run_whole_task` lists the columns; ``problem`` is the
    path), however the work was spread.

    They run in ``workers`` supervised worker processes at once (:class:`TaskTrials`; each
    takes a contiguous share of the list), so a native crash costs one trial;
    ``should_stop`` is polled before every trial, ``report`` gets one line per finished
    trial, with how many of the ``items`` are finished (``whole task [k/N]: ...``).
    """
    workers = max(1, min(int(workers), len(items)))
    rows: dict[int, dict] = {}
    lock = threading.Lock()

    def finished(position: int, row: dict) -> None:
        with lock:
            rows[position] = {**row, "problem": items[position][0]}
            if report is not None:
                why = "" if row["success"] else \
                    f" ({_reason(row['failure_stage'], row['failure_status'])})"
                # k/N: the stage takes minutes, its lines say how far it is.
                report(f"whole task [{len(rows)}/{len(items)}]: {row['planner']} trial "
                       f"{row['trial']}: {'success' if row['success'] else 'failure'}{why}")

    def slot(share: list[int]) -> None:
        while share and not should_stop():
            job = TaskTrials(tuple(items[k] for k in share), time_limit, clearance,
                             robot_urdf=robot_urdf)
            done: list[int] = []

            def on_result(row: dict, share=share, done=done) -> None:
                finished(share[len(done)], row)
                done.append(share[len(done)])

            ended = run_isolated(job, trial_deadline(time_limit), should_stop,
                                 on_result=on_result)
            share = share[len(done):]
            if ended.ended in ("done", "stopped") or not share:
                return
            _, config, trial, trial_seed = items[share[0]]  # the trial in progress is lost
            finished(share[0], _lost_row(config, trial, trial_seed, ended))
            share = share[1:]

    bounds = np.linspace(0, len(items), workers + 1).round().astype(int)
    shares = [list(range(bounds[k], bounds[k + 1])) for k in range(workers)]
    if workers == 1:
        slot(shares[0])
    else:
        with ThreadPoolExecutor(workers) as pool:
            for future in [pool.submit(slot, share) for share in shares]:
                future.result()
    return pd.DataFrame([rows[k] for k in sorted(rows)])


def _reason(stage: str, status: str) -> str:
    return f"{stage}: {status}" if status else str(stage)


def _quintic(result, success: bool) -> dict[str, float]:
    """The quintic retiming of the trial's path (``run_task`` computes it beside TOPP-RA)."""
    alt = result.plan.alternative if (success and result.plan is not None) else {}
    return {"quintic_duration_s": float(alt.get("duration_s", math.nan)),
            "quintic_ee_path_length_mm": float(alt.get("ee_path_length_mm", math.nan))}


def task_planners(configs) -> list:
    """The planners of the whole-task table (Table 3), from the campaign's ``configs``.

    The task corner-cuts every planner's path the same way (its own post-processing), so a
    pipeline's post-processor and AS-DTRRT's ``-raw`` / ``-eager`` variants would only repeat
    the rows of the planners they are built on: they are left out.  So are AS-DTRRT's
    ablations (AS-DTRRT with a part switched off: ``ASDTRRT-noAPF``, ``-fixedStep``,
    ``-noRetry``), whose effect the campaign's per-query tables measure, except ``DTRRT``
    (every part off), the stand-in for the paper's D-RRT baseline of Table 3.
    """
    return [c for c in configs if "+" not in c.display_name
            and (c.planner != ASDTRRT or c.display_name in (ASDTRRT, "DTRRT"))]


__all__ = ["TASK_RUNS", "TaskTrials", "run_trials", "run_whole_task", "task_planners",
           "trial_deadline", "trial_row"]
