"""What a benchmark experiment is: one planning query every planner is run on.

The task modules (:mod:`asdtrrt_ompl.task.roadway` for the roadway arm,
:mod:`asdtrrt_ompl.task.plane2d` for the paper's 2-D map, :mod:`asdtrrt_ompl.task.boxes6d`
for a 6-D box problem) turn a problem into :class:`Experiment` objects; the benchmark
(:mod:`asdtrrt_ompl.bench`) knows nothing else about a problem.  :func:`checked_setup` makes
the setup of a query whose validity checker is written in Python.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import ompl.base as ob
import ompl.geometric as og

from asdtrrt_ompl.ompl_bridge.convert import new_state

#: Python checkers handed to C++ must outlive their setups.
_KEEP_ALIVE: list = []


@dataclass(frozen=True)
class Experiment:
    """One planning query.

    Attributes
    ----------
    name : str
        Experiment name as it appears in the benchmark database (e.g. ``roadway-transport``).
    make_setup : callable
        Returns a fresh, fully configured ``og.SimpleSetup`` (state space, validity checker,
        motion validator, start and goal).  Called once per benchmark (and per shard).
    planner_params : callable
        ``planner_params(planner_name) -> dict`` of keyword parameters for ``make_planner``
        that this problem implies (e.g. the range/step derived from the protocol's initial
        step); may be empty.
    path_metrics : callable
        ``path_metrics(setup, path) -> dict[str, float]`` of extra per-run properties the
        benchmark records for every planner, keyed by OMPL log property names such as
        ``"ee path length mm REAL"`` and ``"trajectory duration REAL"``.
    description : str
        One line for logs and summaries.
    settings : dict of str to str
        What every run of the experiment shares and the benchmark records in each
        planner's settings (the roadway's safety clearances, say).
    run_started : callable
        ``run_started(setup)``, called as each run starts (OMPL's pre-run event) with the
        setup it runs on: e.g. a checker resetting its call counts.
    run_metrics : callable
        ``run_metrics(setup) -> dict[str, float]`` of per-run properties recorded for every
        run, solved or not, when its record is made (after OMPL's own checks of the
        returned path): e.g. the checker's calls since ``run_started``.
    """

    name: str
    make_setup: Callable[[], og.SimpleSetup]
    planner_params: Callable[[str], dict] = field(default=lambda name: {})
    path_metrics: Callable[[og.SimpleSetup, og.PathGeometric], dict[str, float]] = field(
        default=lambda setup, path: {})
    description: str = ""
    settings: dict = field(default_factory=dict)
    run_started: Callable[[og.SimpleSetup], None] = field(default=lambda setup: None)
    run_metrics: Callable[[og.SimpleSetup], dict[str, float]] = field(
        default=lambda setup: {})


def checked_setup(space: ob.StateSpace,
                  make_checker: Callable[[ob.SpaceInformation], ob.StateValidityChecker],
                  start: Sequence[float], goal: Sequence[float]
                  ) -> tuple[og.SimpleSetup, ob.StateValidityChecker]:
    """A set-up ``SimpleSetup`` on ``space`` for the query ``start -> goal``, with the
    validity checker ``make_checker(si)`` (kept alive as long as the process: C++ holds
    it) and OMPL's default motion validator; returns the setup and its checker."""
    ss = og.SimpleSetup(space)
    si = ss.getSpaceInformation()
    checker = make_checker(si)
    _KEEP_ALIVE.append(checker)
    ss.setStateValidityChecker(checker)
    ss.setStartAndGoalStates(new_state(si, start), new_state(si, goal))
    si.setup()
    return ss, checker
