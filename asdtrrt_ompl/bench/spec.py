"""What a benchmark campaign is made of: protocol, planners, shards, seeds.

Everything here is a frozen, picklable dataclass, because shards travel to worker processes
(``multiprocessing`` spawn) and to Dask workers.  Experiments themselves hold closures and
cannot travel, so a shard names *where* to rebuild them (:class:`ExperimentSource`) and every
worker rebuilds them from the problem file.
"""

from __future__ import annotations

import hashlib
import importlib
import importlib.util
import sys
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from asdtrrt_ompl.planners.first_solution import OPTIMIZING_PLANNERS


@dataclass(frozen=True)
class Protocol:
    """A benchmark protocol, as the problem file's ``benchmark`` section gives it.

    Attributes
    ----------
    runs : int
        Runs per planner and experiment.
    time_limit : float
        Limit per run [s].
    initial_step : float
        The paper's initial step S0, in the problem's state units (m or mm).
    max_iterations : int
        Iteration cap handed to planners that take ``max_iterations`` (0: none).
    quick_runs, quick_time_limit : int, float
        The ``--quick`` preset (small enough for CI).
    """

    runs: int
    time_limit: float
    initial_step: float
    max_iterations: int
    quick_runs: int
    quick_time_limit: float

    def quick(self) -> Protocol:
        """The protocol with the quick preset's runs and time limit."""
        return replace(self, runs=self.quick_runs, time_limit=self.quick_time_limit)


@dataclass(frozen=True)
class PlannerSpec:
    """One planner of a campaign.

    Attributes
    ----------
    display_name : str
        Its name in the database (ablations get their own).
    planner : str
        The name ``make_planner`` resolves (``ASDTRRT``, ``RRTConnect``, …).
    params : tuple of (str, value)
        Parameters by OMPL name.
    factory : str, optional
        ``"module:callable"`` or ``"/path/file.py:callable"`` called as
        ``factory(si, **params)`` instead of ``make_planner`` (planners outside the registry,
        e.g. defined in a test).
    """

    display_name: str
    planner: str
    params: tuple[tuple[str, Any], ...] = ()
    factory: str | None = None

    @property
    def optimizing(self) -> bool:
        return self.factory is None and self.planner in OPTIMIZING_PLANNERS

    @classmethod
    def from_config(cls, config) -> PlannerSpec:
        """From a ``registry.PlannerConfig``."""
        return cls(config.display_name, config.planner, tuple(config.params))


@dataclass(frozen=True)
class ExperimentSource:
    """Where a worker rebuilds the experiments: ``loader(argument) -> (protocol, [Experiment])``.

    ``loader`` is an import reference like :attr:`PlannerSpec.factory`.
    """

    loader: str = "asdtrrt_ompl.bench.experiments:load_experiments"
    argument: str = ""


@dataclass(frozen=True)
class ShardTask:
    """One process's share of one experiment: runs ``first_run`` … ``first_run + runs - 1``.

    Attributes
    ----------
    source : ExperimentSource
    experiment : str
        Experiment name.
    planners : tuple of PlannerSpec
    first_run, runs : int
        Global run indices of this shard (seeds are derived from them, so results do not
        depend on how runs are spread over processes, except for stock planners, which draw
        from OMPL's per-process global RNG).
    time_limit : float or dict
        Limit per run [s]; a mapping display name → limit (``--equal-time``) overrides it.
    max_iterations : int
    seed : int
        The campaign seed.
    shard : int
        Shard index (part of the global-RNG seed of the process).
    log_path : str, optional
        The shard's OMPL log, rewritten after every run so a killed process keeps its runs.
    first_solution : bool
        Stop optimizing planners at their first solution (the paper's protocol).
    simplify : bool
        Let OMPL's Benchmark simplify solutions (``simplified …`` columns).
    """

    source: ExperimentSource
    experiment: str
    planners: tuple[PlannerSpec, ...]
    first_run: int
    runs: int
    time_limit: float
    max_iterations: int
    seed: int
    shard: int = 0
    log_path: str | None = None
    first_solution: bool = True
    simplify: bool = False
    time_limits: tuple[tuple[str, float], ...] = field(default=())

    def limit_for(self, display_name: str) -> float:
        return dict(self.time_limits).get(display_name, self.time_limit)


def load_reference(ref: str) -> Callable:
    """Import ``"package.module:name"`` or ``"/path/to/file.py:name"``."""
    module_name, sep, attr = ref.rpartition(":")
    if not sep or not module_name or not attr:
        raise ValueError(f"bad import reference {ref!r} (expected 'module:name')")
    if module_name.endswith(".py"):
        path = Path(module_name).resolve()
        key = "_bench_ref_" + hashlib.sha1(str(path).encode()).hexdigest()[:12]
        module = sys.modules.get(key)
        if module is None:
            spec = importlib.util.spec_from_file_location(key, path)
            if spec is None or spec.loader is None:
                raise ValueError(f"cannot import {path}")
            module = importlib.util.module_from_spec(spec)
            sys.modules[key] = module
            spec.loader.exec_module(module)
    else:
        module = importlib.import_module(module_name)
    return getattr(module, attr)
