"""A benchmark run's planner and setup, made as every run makes them.

* :func:`make_planner_for` — a planner from its configuration, given only the parameters it
  takes;
* :func:`objective_mode`, :func:`objective_setup` — a setup per objective mode (an
  optimizing planner stopped at its first solution, run to its limit, or a planner that
  reads no objective);
* :func:`run_seed`, :func:`planner_pair` — the run's seed and its planner, wrapped to stop
  at its first solution where the protocol needs it.
"""

from __future__ import annotations

import inspect
import math
from collections.abc import Callable

import ompl.base as ob
import ompl.geometric as og

from asdtrrt_ompl.bench.records import planner_chain
from asdtrrt_ompl.planners.base import guard_solve
from asdtrrt_ompl.planners.configs import PlannerConfig, load_reference
from asdtrrt_ompl.planners.first_solution import (
    first_solution_planner,
    set_path_length_objective,
)
from asdtrrt_ompl.planners.registry import planner_params
from asdtrrt_ompl.planners.seeding import derive_seed


def _accepts(factory: Callable, name: str) -> bool:
    try:
        params = inspect.signature(factory).parameters
    except (TypeError, ValueError):
        return False
    return name in params or any(p.kind is p.VAR_KEYWORD for p in params.values())


def make_planner_for(config: PlannerConfig, si: ob.SpaceInformation, extra: dict
                     ) -> ob.Planner:
    """Make the planner of ``config``; ``extra`` (problem-implied and protocol params such
    as ``max_iterations``, ``seed``) is passed only where the planner takes it."""
    if config.factory is not None:
        factory = load_reference(config.factory)
        accepted = {k: v for k, v in extra.items() if _accepts(factory, k)}
    else:
        known = planner_params(config.planner)
        accepted = {k: v for k, v in extra.items() if known is None or k in known}
    return config.make(si, **accepted)


def objective_mode(config: PlannerConfig, first_solution: bool) -> str:
    """``"problem"`` (no objective of its own), ``"first-solution"`` or ``"full-time"``."""
    if not config.optimizing:
        return "problem"
    return "first-solution" if first_solution else "full-time"


def _configure_objective(ss: og.SimpleSetup, mode: str) -> None:
    """Give an optimizing planner's setup the objective its protocol needs.

    Each objective mode has its own SimpleSetup, since a ProblemDefinition's objective cannot
    be unset and our BiTRRT reads it (a path-length objective would change its behaviour).
    """
    if mode == "first-solution":
        set_path_length_objective(ss, math.inf)
    elif mode == "full-time":
        pdef = ss.getProblemDefinition()
        obj = (pdef.getOptimizationObjective() if pdef.hasOptimizationObjective()
               else ob.PathLengthOptimizationObjective(ss.getSpaceInformation()))
        pdef.setOptimizationObjective(obj)
        ss.setOptimizationObjective(obj)


def objective_setup(experiment, mode: str) -> og.SimpleSetup:
    ss = experiment.make_setup()
    _configure_objective(ss, mode)
    return ss


def run_seed(campaign_seed: int, experiment: str, seed_name: str, run: int) -> int:
    """The seed of one run of a seeded planner: the same in every process and sharding.

    ``seed_name`` is the setup's :attr:`~asdtrrt_ompl.planners.configs.PlannerConfig.seed_name`
    (its display name unless it belongs to a seed group).
    """
    return derive_seed(campaign_seed, experiment, seed_name, run)


def planner_pair(config: PlannerConfig, experiment, ss: og.SimpleSetup, mode: str,
                  max_iterations: int, seed: int) -> tuple[ob.Planner, str]:
    """``(planner to run, how it stops)``: the configured planner, wrapped to stop at its
    first solution where the protocol needs it; seeded where it has a seed."""
    extra = {**experiment.planner_params(config.planner), "max_iterations": max_iterations,
             "seed": seed}
    planner = make_planner_for(config, ss.getSpaceInformation(), extra)
    guard_solve(planner)
    stop_how = "n/a"
    if mode == "first-solution":
        planner, stop_how = first_solution_planner(planner, config.planner)
    for p in planner_chain(planner):
        if hasattr(p, "seed"):
            p.seed = seed
    return planner, stop_how


__all__ = ["make_planner_for", "objective_mode", "objective_setup", "planner_pair", "run_seed"]
