"""What a benchmark campaign is made of: protocol, planners, where the experiments come from,
shards.

Everything here is a frozen, picklable dataclass, because shards travel to worker processes
(``multiprocessing`` spawn) and to Dask workers; planners travel as
:class:`~asdtrrt_ompl.planners.configs.PlannerConfig`.  Experiments themselves hold closures and
cannot travel, so a shard names *where* to rebuild them (:class:`ExperimentSource`) and every
worker rebuilds them from the problem file.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field, replace

from asdtrrt_ompl.errors import UsageError
from asdtrrt_ompl.planners.configs import PlannerConfig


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
class ExperimentSource:
    """Where a worker rebuilds the experiments: ``loader(argument) -> (protocol, [Experiment])``.

    ``loader`` is an import reference like :attr:`PlannerConfig.factory`
    (:func:`~asdtrrt_ompl.planners.configs.load_reference`).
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
    planners : tuple of PlannerConfig
    first_run, runs : int
        Global run indices of this shard (seeds are derived from them, so results do not
        depend on how runs are spread over processes, except for stock planners, which draw
        from OMPL's per-process global RNG).
    time_limit : float
        Limit per run [s].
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
    time_limits : tuple of (display name, limit)
        Per-planner limits overriding ``time_limit`` (the equal-time phase).
    """

    source: ExperimentSource
    experiment: str
    planners: tuple[PlannerConfig, ...]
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
        """The time limit of the planner named ``display_name``."""
        return dict(self.time_limits).get(display_name, self.time_limit)


def select_planners(configs: Sequence[PlannerConfig], wanted: str | Sequence[str] | None
                    ) -> list[PlannerConfig]:
    """The configs named by ``wanted`` (``--planners``: comma-separated display names), in
    its order; every config when ``wanted`` is empty.

    Raises
    ------
    UsageError
        For an unknown name (listing the configured ones) or a name given twice.
    """
    if not wanted:
        return list(configs)
    names = ([n.strip() for n in wanted.split(",")] if isinstance(wanted, str)
             else [str(n).strip() for n in wanted])
    names = [n for n in names if n]
    by_name = {c.display_name: c for c in configs}
    unknown = [n for n in names if n not in by_name]
    if unknown:
        raise UsageError(f"unknown planner(s) {', '.join(unknown)}; configured planners: "
                         + ", ".join(sorted(by_name)))
    if len(set(names)) != len(names):
        listed = wanted if isinstance(wanted, str) else ",".join(wanted)
        raise UsageError(f"--planners lists a planner twice: {listed}")
    return [by_name[n] for n in names]
