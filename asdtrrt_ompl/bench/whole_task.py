"""The whole roadway task per planner (paper Table 3), through ``task.plan.run_task``.

Every segment is planned and retimed by ``run_task``; each planner gets the same seeds
(derived from the campaign seed and the trial index, not the planner), so the trials differ
only by the planner.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import pandas as pd

from asdtrrt_ompl.planners.seeding import derive_seed


def run_whole_task(problem_path: str, configs, trials: int, seed: int, time_limit: float,
                   should_stop: Callable[[], bool] = lambda: False,
                   report: Callable[[str], None] | None = None,
                   first_trial: int = 0) -> pd.DataFrame:
    """One row per planner and trial: planner, trial, seed, success, operation_time [s] and
    ee_path_mm with TOPP-RA, quintic_operation_time [s] and quintic_ee_path_mm (the paper's
    retiming, eqs 19-20, of the same joint path), planning_time [s].

    ``configs`` are :class:`~asdtrrt_ompl.planners.configs.PlannerConfig`; ``should_stop`` is
    polled before every trial, ``report`` gets one line per finished trial.  Trials are
    numbered from ``first_trial`` (a resumed campaign continues the numbering and seeds).
    """
    from asdtrrt_ompl.problem.roadway import load_problem
    from asdtrrt_ompl.task.plan import run_task

    problem = load_problem(problem_path)
    rows = []
    for trial in range(first_trial, first_trial + trials):
        trial_seed = derive_seed(seed, "whole task", trial)
        for config in configs:
            if should_stop():
                return pd.DataFrame(rows)
            result = run_task(problem, config, trial_seed, time_limit, retime="toppra")
            success = bool(result.success)
            rows.append({
                "planner": config.display_name, "trial": trial, "seed": trial_seed,
                "success": success,
                "operation_time": float(result.operation_time) if success else math.nan,
                "ee_path_mm": float(result.ee_path_length_mm) if success else math.nan,
                **_quintic(result, success),
                "planning_time": float(result.planning_time),
            })
            if report is not None:
                report(f"whole task: {config.display_name} trial {trial}: "
                       f"{'success' if success else 'failure'}")
    return pd.DataFrame(rows)


def _quintic(result, success: bool) -> dict[str, float]:
    """The quintic retiming of the trial's path (``run_task`` computes it beside TOPP-RA)."""
    alt = result.plan.alternative if (success and result.plan is not None) else {}
    return {"quintic_operation_time": float(alt.get("duration_s", math.nan)),
            "quintic_ee_path_mm": float(alt.get("ee_path_length_mm", math.nan))}
