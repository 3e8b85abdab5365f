"""What a benchmark campaign is made of: its run protocol, planners, where the experiments
come from, shards.

Everything here is a frozen, picklable dataclass, because shards travel to worker processes
(``multiprocessing`` spawn) and to Dask workers; planners travel as
:class:`~asdtrrt_ompl.planners.configs.PlannerConfig`.  Experiments themselves hold closures and
cannot travel, so a shard names *where* to rebuild them (:class:`ExperimentSource`) and every
worker rebuilds them from the problem file.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import MISSING, dataclass, field, fields, replace

from asdtrrt_ompl.errors import UsageError, did_you_mean
from asdtrrt_ompl.planners.configs import PlannerConfig


@dataclass(frozen=True)
class RunProtocol:
    """How every run of a campaign runs: the one record of the protocol.

    The command line resolves it (:mod:`asdtrrt_ompl.bench.job_protocol`), and it travels whole from
    there through the campaign and its shards to the worker processes, so an option added
    here reaches every layer.  A resumed campaign's manifest records it
    (:func:`protocol_record`, :func:`protocol_from_record`).

    Attributes
    ----------
    runs : int
        Runs per planner and experiment (in a resumed campaign: the runs of this part).
    time_limit : float
        Limit per run [s].
    max_iterations : int
        Iteration cap handed to planners that take ``max_iterations`` (0: none).
    seed : int
        The campaign seed; every run's seed is derived from it.
    first_solution : bool
        Stop optimizing planners at their first solution (the paper's protocol); the
        equal-time phase runs them for their whole limit.
    simplify : bool
        Let OMPL's Benchmark simplify solutions (its ``simplified ...`` columns).
    clearance : float or None
        The safety clearance [mm] every planner and pipeline of the campaign keeps, in place
        of the problem's ``safety.clearance`` (``--clearance``); None: the problem's.
    """

    # metadata: how messages name a field and its unit (default: its name in words).
    runs: int
    time_limit: float = field(metadata={"unit": " s"})
    max_iterations: int = field(metadata={"words": "iteration cap"})
    seed: int
    first_solution: bool = field(default=True, metadata={"words": "first-solution stop"})
    simplify: bool = field(default=False, metadata={"words": "OMPL simplification"})
    clearance: float | None = field(default=None, metadata={"words": "safety clearance",
                                                            "unit": " mm"})


#: A manifest records every field of the protocol but ``runs`` (it keeps runs per part).
_PER_PART = ("runs",)


def protocol_record(protocol: RunProtocol) -> dict:
    """The protocol as a campaign's manifest records it: every field but ``runs``, under its
    name in words (``time_limit`` -> ``"time limit"``)."""
    return {_words(f.name): getattr(protocol, f.name) for f in fields(protocol)
            if f.name not in _PER_PART}


def protocol_from_record(record: dict, runs: int) -> RunProtocol:
    """The protocol a manifest recorded (:func:`protocol_record`), with ``runs`` runs.

    A field the record lacks takes its default: a field added to :class:`RunProtocol`
    gets one, so that campaigns recorded before it existed can still be resumed.

    Raises
    ------
    KeyError
        A field without a default is missing.
    """
    values = {}
    for f in fields(RunProtocol):
        if f.name in _PER_PART:
            continue
        key = _words(f.name)
        if key in record:
            values[f.name] = record[key]
        elif f.default is MISSING:
            raise KeyError(key)
    return RunProtocol(runs=runs, **values)


def protocol_keys() -> tuple[str, ...]:
    """The manifest keys a complete record must have (fields without a default)."""
    return tuple(_words(f.name) for f in fields(RunProtocol)
                 if f.name not in _PER_PART and f.default is MISSING)


def _words(name: str) -> str:
    return name.replace("_", " ")


def describe_field(name: str, value) -> tuple[str, str]:
    """``(what, value)`` of a :class:`RunProtocol` field for a message: ``("the time
    limit", "5 s")``, ``("the OMPL simplification", "on")``."""
    meta = next(f.metadata for f in fields(RunProtocol) if f.name == name)
    if value is None:
        text = "the problem's"
    elif isinstance(value, bool):
        text = "on" if value else "off"
    else:
        text = (f"{value:g}" if isinstance(value, float) else str(value)) + meta.get("unit", "")
    return f"the {meta.get('words', _words(name))}", text


@dataclass(frozen=True)
class ProtocolDefaults:
    """The protocol a problem file's ``benchmark`` section gives, and its quick preset.

    Attributes
    ----------
    protocol : RunProtocol
        Runs, time limit and iteration cap of the problem (seed 0, first solution, no OMPL
        simplification).
    initial_step : float
        The paper's initial step S0, in the problem's state units (m or mm).
    quick_runs, quick_time_limit : int, float
        The ``--quick`` preset (small enough for CI).
    experiments_checked : bool
        Every experiment was already set up once while loading (a roadway family's
        validation does it), so the job need not check them again.
    planners : tuple of str
        The display names run when the command line names none (empty: every planner file).
    """

    protocol: RunProtocol
    initial_step: float
    quick_runs: int
    quick_time_limit: float
    experiments_checked: bool = False
    planners: tuple[str, ...] = ()

    def quick(self) -> RunProtocol:
        """The protocol with the quick preset's runs and time limit."""
        return replace(self.protocol, runs=self.quick_runs, time_limit=self.quick_time_limit)


@dataclass(frozen=True)
class ExperimentSource:
    """Where a worker rebuilds the experiments: ``loader(argument) -> (defaults, [Experiment])``
    (``loader(argument, clearance=mm)`` when the protocol overrides the clearance).

    ``loader`` is an import reference like :attr:`PlannerConfig.factory`
    (:func:`~asdtrrt_ompl.planners.configs.load_reference`).
    """

    loader: str = "asdtrrt_ompl.bench.problem_file:load_experiments"
    argument: str = ""


@dataclass(frozen=True)
class ShardTask:
    """One process's share of one experiment: runs ``first_run`` … ``first_run + run_count - 1``.

    The supervisor sends it whole to the shard's worker processes; nothing in it is rebuilt
    there but the experiment (from :attr:`source`).

    Attributes
    ----------
    source : ExperimentSource
    experiment : str
        Experiment name.
    planners : tuple of PlannerConfig
    protocol : RunProtocol
        The campaign's protocol (``protocol.runs`` is the campaign's, not this shard's).
    first_run, run_count : int
        Global run indices of this shard (seeds are derived from them, so results do not
        depend on how runs are spread over processes, except for stock planners, which draw
        from OMPL's per-process global RNG).
    shard : int
        Shard index (part of the global-RNG seed of the process).
    log_path : str, optional
        The shard's OMPL log, rewritten after every run so a killed process keeps its runs.
    time_limits : tuple of (display name, limit)
        Per-planner limits overriding ``protocol.time_limit`` (the equal-time phase).
    items : tuple of (run, planner index)
        The shard's runs when they are not every planner's runs ``first_run`` … (a resumed
        campaign filling the runs a stop left out); empty for those.
    """

    source: ExperimentSource
    experiment: str
    planners: tuple[PlannerConfig, ...]
    protocol: RunProtocol
    first_run: int
    run_count: int
    shard: int = 0
    log_path: str | None = None
    time_limits: tuple[tuple[str, float], ...] = field(default=())
    items: tuple[tuple[int, int], ...] = field(default=())

    def limit_for(self, display_name: str) -> float:
        """The time limit of the planner named ``display_name``."""
        return dict(self.time_limits).get(display_name, self.protocol.time_limit)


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
        named = ", ".join(f"{n}{did_you_mean(n, by_name)}" for n in unknown)
        raise UsageError(f"--planners: unknown planner(s) {named}; configured planners: "
                         + ", ".join(sorted(by_name)))
    if len(set(names)) != len(names):
        listed = wanted if isinstance(wanted, str) else ",".join(wanted)
        raise UsageError(f"--planners lists a planner twice: {listed}")
    return [by_name[n] for n in names]
