"""A tiny 2-D problem and test planners for the benchmark tests (not a test file).

Worker processes import this file by path (``ExperimentSource`` / ``PlannerConfig.factory``
take ``"/abs/path/bench_boxes.py:name"``), so everything here is module level.

* :func:`boxes_experiments` — a unit square with a wall that leaves a gap at the top;
  argument ``"walled"`` adds ``boxes-walled`` (the goal sealed in a box: no planner can
  reach it), ``"pymv"`` adds ``boxes-pymv`` (motions checked by a Python validator),
  ``"broken"`` adds ``boxes-broken`` (its validity checker raises after 400 calls);
* :class:`ViaPointPlanner` — start → random via point → goal, seeded, with counters;
* :class:`SegfaultPlanner` — a ViaPoint planner that crashes its process natively on the
  run whose seed is :data:`CRASH_SEED`;
* :class:`SleepyPlanner` — one that ignores its time limit on the run whose seed is
  :data:`SLEEP_SEED`;
* :class:`RaisingPlanner` — one whose solve raises a Python exception out of OMPL's
  ``benchmark()`` on the run whose seed is :data:`RAISE_SEED`
  (:class:`SetupRaisingPlanner`: its setup, on :data:`SETUP_RAISE_SEED`;
  :class:`AlwaysRaisingPlanner`: its solve, on every run);
* :func:`campaign` and :func:`runs_table` — a campaign of them, and its runs as a table.
"""

from __future__ import annotations

import ctypes
import time
from pathlib import Path

import ompl.base as ob
import ompl.geometric as og
import ompl.util as ou

from asdtrrt_ompl.bench.spec import ExperimentSource, ProtocolDefaults, RunProtocol
from asdtrrt_ompl.planners.configs import PlannerConfig
from asdtrrt_ompl.planners.seeding import derive_seed
from asdtrrt_ompl.task.experiment import Experiment

HERE = str(Path(__file__).resolve())
SEED = 11
CRASH_SEED = derive_seed(SEED, "boxes", "Segfault", 1)
SLEEP_SEED = derive_seed(SEED, "boxes", "Sleepy", 1)
RAISE_SEED = derive_seed(SEED, "boxes", "Raising", 1)
SETUP_RAISE_SEED = derive_seed(SEED, "boxes", "SetupRaising", 1)
_KEEP: list = []


def _valid(x: float, y: float) -> bool:
    return not (0.45 <= x <= 0.55 and y <= 0.75)


def _breaking(after: int):
    """The boxes rule, from a checker that raises after its first ``after`` calls (a bug
    in a Python validity checker)."""
    calls = [0]

    def valid(x: float, y: float) -> bool:
        calls[0] += 1
        if calls[0] > after:
            raise ValueError("validity checker broke")
        return _valid(x, y)

    return valid


def _sealed(x: float, y: float) -> bool:
    """The goal (0.9, 0.1) inside a closed ring of wall."""
    ring = 0.8 <= x <= 1.0 and y <= 0.2
    inside = 0.85 < x < 0.95 and y < 0.15
    return _valid(x, y) and not (ring and not inside)


class SampledMotionValidator(ob.MotionValidator):
    """Checks 21 states along a motion (a Python validator, as the project's are)."""

    def __init__(self, si, valid):
        super().__init__(si)
        self._valid = valid

    def checkMotion(self, s1, s2) -> bool:  # noqa: N802 - OMPL's name
        for k in range(21):
            t = k / 20.0
            if not self._valid(s1[0] + (s2[0] - s1[0]) * t, s1[1] + (s2[1] - s1[1]) * t):
                return False
        return True


def boxes_setup(valid=_valid, python_validator: bool = False) -> og.SimpleSetup:
    space = ob.RealVectorStateSpace(2)
    bounds = ob.RealVectorBounds(2)
    bounds.setLow(0.0)
    bounds.setHigh(1.0)
    space.setBounds(bounds)
    ss = og.SimpleSetup(space)
    ss.setStateValidityChecker(lambda s: valid(s[0], s[1]))
    start, goal = space.allocState(), space.allocState()
    start[0], start[1], goal[0], goal[1] = 0.1, 0.1, 0.9, 0.1
    ss.setStartAndGoalStates(start, goal)
    if python_validator:
        si = ss.getSpaceInformation()
        si.setup()
        mv = SampledMotionValidator(si, valid)
        si.setMotionValidator(mv)
        _KEEP.append(mv)
    return ss


def _length_mm(setup, path) -> dict[str, float]:
    return {"ee path length mm REAL": 1000.0 * path.length()}


def boxes_experiments(argument: str = ""):
    defaults = ProtocolDefaults(RunProtocol(runs=3, time_limit=1.0, max_iterations=2000,
                                            seed=0),
                                initial_step=0.05, quick_runs=2, quick_time_limit=0.5)
    experiments = [Experiment("boxes", boxes_setup, path_metrics=_length_mm)]
    if argument == "walled":
        experiments.append(Experiment("boxes-walled", lambda: boxes_setup(_sealed)))
    if argument == "pymv":
        experiments.append(Experiment("boxes-pymv",
                                      lambda: boxes_setup(python_validator=True),
                                      path_metrics=_length_mm))
    if argument == "broken":
        experiments.append(Experiment("boxes-broken", lambda: boxes_setup(_breaking(400)),
                                      path_metrics=_length_mm))
    return defaults, experiments


class ViaPointPlanner(ob.Planner):
    """start → random via point → goal, checked by ``si.checkMotion``."""

    def __init__(self, si, seed: int = 1, max_iterations: int = 0):
        super().__init__(si, "ViaPoint")
        self.si_ = si
        self.seed = seed
        self.max_iterations = max_iterations
        self.counters: dict[str, float] = {}

    @property
    def seed(self) -> int:
        return self._seed

    @seed.setter
    def seed(self, value: int) -> None:
        self._seed = int(value)
        self.rng = ou.RNG(self._seed)

    def clear(self):
        super().clear()
        self.counters = {}

    def setup(self):
        super().setup()

    def solve(self, ptc):
        pdef = self.getProblemDefinition()
        start = self.getPlannerInputStates().nextStart()
        goal = pdef.getGoal().getState()
        via = self.si_.allocState()
        iterations = 0
        while not ptc():
            if self.max_iterations and iterations >= self.max_iterations:
                break
            iterations += 1
            via[0], via[1] = self.rng.uniformReal(0, 1), self.rng.uniformReal(0, 1)
            if self.si_.checkMotion(start, via) and self.si_.checkMotion(via, goal):
                path = og.PathGeometric(self.si_)
                for s in (start, via, goal):
                    path.append(s)
                pdef.addSolutionPath(path)
                self.counters = {"iterations": iterations, "collision checks": 2 * iterations}
                return ob.PlannerStatus(ob.PlannerStatus.EXACT_SOLUTION)
        self.counters = {"iterations": iterations, "collision checks": 2 * iterations}
        return ob.PlannerStatus(ob.PlannerStatus.TIMEOUT)


class SegfaultPlanner(ViaPointPlanner):
    """Reads address 0 (a real SIGSEGV, as a stock planner's bug would) on one run."""

    def solve(self, ptc):
        if self.seed == CRASH_SEED:
            ctypes.string_at(0)
        return super().solve(ptc)


class SleepyPlanner(ViaPointPlanner):
    """Ignores its time limit (sleeps a minute) on one run, as AORRTC does until its first
    solution."""

    def solve(self, ptc):
        if self.seed == SLEEP_SEED:
            time.sleep(60)
        return super().solve(ptc)


class RaisingPlanner(ViaPointPlanner):
    """Raises out of its solve on one run, as a Python validity checker's bug inside a stock
    planner would."""

    def solve(self, ptc):
        if self.seed == RAISE_SEED:
            raise RuntimeError("a bug in the planner's validity checker")
        return super().solve(ptc)


class SetupRaisingPlanner(ViaPointPlanner):
    """Raises out of its setup on one run (:data:`SETUP_RAISE_SEED`), which OMPL's
    ``benchmark()`` calls for every planner before the first run."""

    def setup(self):
        if self.seed == SETUP_RAISE_SEED:
            raise RuntimeError("a bug in the planner's setup")
        super().setup()


class AlwaysRaisingPlanner(ob.Planner):
    """A Python planner whose solve always raises, uncaught."""

    def __init__(self, si):
        super().__init__(si, "AlwaysRaising")

    def solve(self, ptc):
        raise RuntimeError("this planner always raises")

    def clear(self):
        super().clear()

    def setup(self):
        super().setup()


def spec(name: str) -> PlannerConfig:
    """A test planner by name, or a registry planner."""
    if name in ("ViaPoint", "Segfault", "Sleepy", "Raising", "SetupRaising", "AlwaysRaising"):
        return PlannerConfig(name, name, factory=f"{HERE}:{name}Planner")
    return PlannerConfig(name, name)


def source(argument: str = "") -> ExperimentSource:
    return ExperimentSource(f"{HERE}:boxes_experiments", argument)


def campaign(out: Path, planners, runs: int = 3, arg: str = "", experiments=("boxes",),
             time_limit: float = 1.0, seed: int = SEED, **kw):
    """A :class:`~asdtrrt_ompl.bench.campaign.Campaign` of ``planners`` (names for
    :func:`spec`, or configs) on the boxes experiments, writing to ``out``."""
    from asdtrrt_ompl.bench.campaign import Campaign

    configs = tuple(p if isinstance(p, PlannerConfig) else spec(p) for p in planners)
    protocol = RunProtocol(runs=runs, time_limit=time_limit, max_iterations=2000, seed=seed)
    return Campaign(source=source(arg), experiments=experiments, planners=configs,
                    protocol=protocol, out_dir=str(out), **kw)


def runs_table(db):
    """Every run of the database ``db`` with its planner's and experiment's names."""
    import sqlite3

    import pandas as pd

    with sqlite3.connect(db) as conn:
        return pd.read_sql_query(
            "SELECT r.*, p.name AS planner_name, e.name AS experiment_name FROM runs r "
            "JOIN plannerConfigs p ON r.plannerid = p.id "
            "JOIN experiments e ON r.experimentid = e.id", conn)
