"""Run benchmark runs through ``ompl.tools.Benchmark``, one run and one fresh planner at a time.

This is what a worker process (:mod:`asdtrrt_ompl.bench.worker`) executes; the supervising
process (:mod:`asdtrrt_ompl.bench.supervisor`) writes the log.  Per run:

* a **fresh planner** is made from its :class:`~asdtrrt_ompl.planners.configs.PlannerConfig`
  (reusing one and calling ``clear()`` between runs crashes AORRTC in ompl 2.0.1, see
  ``docs/ompl-2.0.1-notes.md``), run by a ``Benchmark`` with ``runCount=1``, so a stop
  request is honoured between runs and an exception escaping ``benchmark()`` (a Python
  validity checker raising inside a stock planner) costs only that run (a CRASH);
* our planners get a seed derived from (campaign seed, experiment, planner, run), so a run
  repeats on its own whatever the sharding (:func:`replay_run`); the planner is named by
  its setup's seed group where it has one, so a group's setups draw the same seed per run;
* a thin counting wrapper around a Python motion validator counts ``checkMotion`` calls and
  valid answers while the planner solves (OMPL's own counters stay at zero for Python
  validators, so its ``valid segment fraction`` would read 0): the run records
  ``validator motion checks``, ``validator valid motions`` and the correct
  ``valid segment fraction``;
* every planner gets dense progress rows of the validator's counts
  (:mod:`asdtrrt_ompl.bench.progress_rows`), every planner the same; a stock optimizing
  planner running to its time limit keeps OMPL's own progress too (sampled every
  ``timeBetweenUpdates``: 1/20000 of the limit, within 1 ms .. 0.5 s), both thinned to at
  most 80 rows spread over the run; ``progress interval REAL`` is our rows' mean spacing;
* what OMPL cannot record for Python planners is added to the recorded run before it is
  sent (see ``docs/ompl-2.0.1-notes.md``): counters (a pipeline's include ``post time``),
  the seeds, the innermost planner's graph size, the experiment's path metrics; and the
  settings of :func:`~asdtrrt_ompl.bench.records.planner_settings`.
"""

from __future__ import annotations

import inspect
import math
import time
from collections.abc import Callable
from dataclasses import dataclass

import ompl.base as ob
import ompl.geometric as og
import ompl.tools as ot
import ompl.util as ou

from asdtrrt_ompl.bench.logfile import MAX_MEM_MB, LogHeader
from asdtrrt_ompl.bench.progress_rows import ProgressRecorder, with_native
from asdtrrt_ompl.bench.records import (
    STATUS_CRASH,
    RunRecord,
    log_value,
    planner_chain,
    planner_settings,
    property_name,
)
from asdtrrt_ompl.bench.spec import RunProtocol, ShardTask
from asdtrrt_ompl.ompl_bridge.convert import make_path, path_values
from asdtrrt_ompl.planners.base import guard_solve
from asdtrrt_ompl.planners.configs import PlannerConfig, load_reference
from asdtrrt_ompl.planners.first_solution import (
    FirstSolution,
    first_solution_planner,
    set_path_length_objective,
)
from asdtrrt_ompl.planners.registry import planner_params
from asdtrrt_ompl.planners.seeding import derive_seed


# -- making planners ----------------------------------------------------------------------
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


def _objective_mode(config: PlannerConfig, first_solution: bool) -> str:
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


def _objective_setup(experiment, mode: str) -> og.SimpleSetup:
    ss = experiment.make_setup()
    _configure_objective(ss, mode)
    return ss


def run_seed(campaign_seed: int, experiment: str, seed_name: str, run: int) -> int:
    """The seed of one run of a seeded planner: the same in every process and sharding.

    ``seed_name`` is the setup's :attr:`~asdtrrt_ompl.planners.configs.PlannerConfig.seed_name`
    (its display name unless it belongs to a seed group).
    """
    return derive_seed(campaign_seed, experiment, seed_name, run)


def _planner_pair(config: PlannerConfig, experiment, ss: og.SimpleSetup, mode: str,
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


def experiment_named(task: ShardTask):
    """Rebuild ``task``'s experiment from its source (workers cannot receive closures), under
    the protocol's clearance where it sets one."""
    options = {} if task.protocol.clearance is None else {"clearance": task.protocol.clearance}
    _, experiments = load_reference(task.source.loader)(task.source.argument, **options)
    by_name = {e.name: e for e in experiments}
    if task.experiment not in by_name:
        raise ValueError(f"experiment {task.experiment!r} not in {sorted(by_name)}")
    return by_name[task.experiment]


def replay_run(experiment, config: PlannerConfig, protocol: RunProtocol, run: int
               ) -> tuple[ob.Planner, og.SimpleSetup, ob.PlannerStatus]:
    """Run run ``run`` of a campaign under ``protocol`` again, in this process and outside
    OMPL's Benchmark.

    The planner is made, configured and seeded as the benchmark makes it, so a seeded
    planner (ours) repeats its run exactly when the run ended on its own (a solution, the
    iteration cap) rather than at the time limit; stock planners draw from OMPL's global
    RNG and do not repeat.  The caller can then read what the database cannot hold, such as
    AS-DTRRT's trees.

    Returns
    -------
    (planner, setup, status)
        ``planner`` is the configured planner (not a first-solution wrapper).
    """
    mode = _objective_mode(config, protocol.first_solution)
    ss = _objective_setup(experiment, mode)
    seed = run_seed(protocol.seed, experiment.name, config.seed_name, run)
    planner, _ = _planner_pair(config, experiment, ss, mode, protocol.max_iterations, seed)
    ss.setPlanner(planner)
    status = ss.solve(protocol.time_limit)
    return (planner.inner if isinstance(planner, FirstSolution) else planner), ss, status


# -- counting motion checks ---------------------------------------------------------------
class CountingMotionValidator(ob.MotionValidator):
    """A Python motion validator's checks, counted while :attr:`armed`.

    Everything else (``exact``, ``precheck``, ``check_fine``, ...) is the wrapped
    validator's; ``check_values`` (the array form our planners call instead of
    ``si.checkMotion``) is counted like ``checkMotion``.
    """

    def __init__(self, si: ob.SpaceInformation, inner: ob.MotionValidator):
        super().__init__(si)
        self._inner = inner
        self.calls = 0
        self.valid = 0
        self.armed = False
        #: Called after every check and pre-check (the progress recorder's ``tick``).
        self.on_check: Callable[[], None] = lambda: None
        direct = getattr(inner, "check_values", None)
        if callable(direct):
            def check_values(a, b):
                return self._count(direct(a, b))
            self.check_values = check_values
        cheap = getattr(inner, "precheck", None)
        if callable(cheap):
            def precheck(a, b):
                ok = cheap(a, b)
                self.on_check()
                return ok
            self.precheck = precheck

    def __getattr__(self, name):
        if name.startswith("__") or name == "_inner":
            raise AttributeError(name)
        return getattr(self._inner, name)

    def _count(self, ok) -> bool:
        ok = bool(ok)
        if self.armed:
            self.calls += 1
            self.valid += ok
        self.on_check()
        return ok

    def checkMotion(self, s1, s2) -> bool:  # noqa: N802 - OMPL's name
        return self._count(self._inner.checkMotion(s1, s2))

    def reset(self) -> None:
        self.calls = self.valid = 0
        self.armed = False
        self.on_check = lambda: None


def install_counter(ss: og.SimpleSetup) -> CountingMotionValidator | None:
    """Wrap ``ss``'s motion validator in a counter if it is a Python one (a C++ validator
    keeps OMPL's own counters, which are right)."""
    si = ss.getSpaceInformation()
    mv = si.getMotionValidator()
    if mv is None or (type(mv).__module__ or "").startswith("ompl"):
        return None
    counter = CountingMotionValidator(si, mv)
    si.setMotionValidator(counter)
    si._asdtrrt_counter = (counter, mv)  # both must outlive the setup
    return counter


# -- one run ------------------------------------------------------------------------------
@dataclass
class _Setup:
    ss: og.SimpleSetup
    counter: CountingMotionValidator | None


def _request(limit: float, simplify: bool) -> ot.Request:
    return ot.Request(limit, MAX_MEM_MB, 1, _update_interval(limit), False, False, simplify)


def _update_interval(limit: float) -> float:
    """OMPL's progress interval for planners that declare progress properties: fine enough
    for a run that stops at its first solution long before the limit (the rows are thinned
    afterwards), at most 20000 rows for a run to the limit; within 1 ms .. 0.5 s."""
    return min(0.5, max(0.001, limit / 20000.0))


def one_run(task: ShardTask, experiment, setup: _Setup, index: int, run: int,
            global_seed: int, on_made: Callable[[int | None], None] = lambda seed: None
            ) -> tuple[RunRecord, LogHeader | None]:
    """Run ``task.planners[index]`` once (run index ``run``) on a fresh planner.

    ``on_made(seed)`` is called once the planner is made, with its seed (None for a planner
    without one), before it runs.
    """
    config = task.planners[index]
    protocol = task.protocol
    mode = _objective_mode(config, protocol.first_solution)
    limit = task.limit_for(config.display_name)
    seed = run_seed(protocol.seed, experiment.name, config.seed_name, run)
    planner, stop_how = _planner_pair(config, experiment, setup.ss, mode,
                                      protocol.max_iterations, seed)
    chain = planner_chain(planner)
    seeded = any(hasattr(p, "seed") for p in chain)
    on_made(seed if seeded else None)
    counter = setup.counter
    if counter is not None:
        counter.reset()
    sampler = ProgressRecorder(counter)
    if counter is not None:
        counter.on_check = sampler.tick
    captured: list = []
    bench = ot.Benchmark(setup.ss, experiment.name)
    bench.addPlanner(planner)
    bench.setPreRunEvent(lambda p: sampler.start())
    bench.setPostRunEvent(_capture(setup.ss, chain, sampler, captured))
    header = None
    progress_names: list[str] = []
    progress: list[dict[str, str]] = []
    t0 = time.perf_counter()
    try:
        bench.benchmark(_request(limit, protocol.simplify))
        data = bench.getRecordedExperimentData()
        pe = data.planners[0]
        name = pe.name
        props = pe.runs[0].to_dict()
        common = pe.common.to_dict()
        header = LogHeader.from_benchmark(bench)
        if list(pe.progressPropertyNames) and len(pe.runsProgressData):
            progress_names = sorted(pe.progressPropertyNames)
            progress = [s if isinstance(s, dict) else s.to_dict()
                        for s in pe.runsProgressData[0]]
    except Exception as exc:  # noqa: BLE001 - one run's failure must not end the campaign
        sampler.stop()
        elapsed = time.perf_counter() - t0
        ou.OMPL_ERROR(f"{config.display_name}: run {run} raised {type(exc).__name__}: {exc}")
        name, common = "geometric_" + planner.getName(), {}
        props = {"status ENUM": str(STATUS_CRASH), "solved BOOLEAN": "0",
                 "time REAL": log_value(min(elapsed, limit)),
                 "crash message VARCHAR": log_value(f"{type(exc).__name__}: {exc}")[:400]}
    values, graph, counters, error = (captured[-1] if captured else
                                      (None, None, _counters(chain), _last_error(chain)))
    settings = planner_settings(config, planner, stop_how, protocol.first_solution)
    common = {**settings, **experiment.settings, **common}
    props.update(_extras(setup.ss, experiment, run, seed if seeded else None, global_seed,
                         values, graph, counters, error, task.shard))
    if counter is not None:
        props["validator motion checks INTEGER"] = str(counter.calls)
        props["validator valid motions INTEGER"] = str(counter.valid)
        props["valid segment fraction REAL"] = (log_value(counter.valid / counter.calls)
                                                if counter.calls else "nan")
    native_names, native = progress_names, progress
    progress_names, progress, spacing = sampler.rows(float(props.get("time REAL") or 0.0))
    if native_names and mode == "full-time":
        progress_names, progress = with_native(native_names, native, progress_names, progress)
    props["progress interval REAL"] = log_value(spacing)
    record = RunRecord(planner=index, run=run, name=name, common=common, props=props,
                       progress_names=progress_names, progress=progress)
    return record, header


def _counters(chain: list[ob.Planner]) -> dict:
    for p in chain:
        counters = getattr(p, "counters", None)
        if isinstance(counters, dict):
            return dict(counters)
    return {}


def _last_error(chain: list[ob.Planner]) -> str | None:
    for p in chain:
        error = getattr(p, "last_error", None)
        if error:
            return error
    return None


def _capture(ss: og.SimpleSetup, chain: list[ob.Planner], sampler: ProgressRecorder,
             captured: list):
    """Post-run event: copy the solution path while the planner's pdef still holds it.

    Properties added here are dropped by OMPL (the callback gets a copy), so the values are
    kept in Python and added to the recorded run after ``benchmark()``.
    """
    si = ss.getSpaceInformation()
    dim = si.getStateDimension()

    def post_run(planner, run):
        sampler.stop()
        pdef = planner.getProblemDefinition()
        values = None
        if pdef.hasExactSolution():
            values = path_values(pdef.getSolutionPath(), dim)
        graph = None
        core = chain[-1]
        if core is not chain[0] and (type(core).__module__ or "").startswith("ompl."):
            # OMPL reads the graph of the planner it runs (a wrapper): read the inner one.
            data = ob.PlannerData(si)
            core.getPlannerData(data)
            if data.numVertices() > 0:
                graph = (data.numVertices(), data.numEdges())
        captured.append((values, graph, _counters(chain), _last_error(chain)))

    return post_run


def _extras(ss: og.SimpleSetup, experiment, run: int, seed: int | None, global_seed: int,
            values, graph, counters: dict, error: str | None, shard: int) -> dict[str, str]:
    out = {"run INTEGER": str(run), "shard INTEGER": str(shard),
           "global seed INTEGER": str(global_seed)}
    if seed is not None:
        out["seed INTEGER"] = str(seed)
    for key, value in sorted(counters.items()):
        try:
            out[f"{property_name(key)} REAL"] = log_value(float(value))
        except (TypeError, ValueError):
            continue
    if error:
        out["crash message VARCHAR"] = log_value(error)[:400]
    if graph is not None:
        out["graph states INTEGER"], out["graph motions INTEGER"] = map(str, graph)
    if values is not None and len(values):
        si = ss.getSpaceInformation()
        try:
            metrics = experiment.path_metrics(ss, make_path(si, values))
        except Exception as exc:  # noqa: BLE001 - a metric bug must not lose the run
            ou.OMPL_WARN(f"{experiment.name}: path metrics failed: {type(exc).__name__}: {exc}")
            metrics = {}
        for key, value in metrics.items():
            out[key] = log_value(float(value))
    return out


# -- a worker's share of a shard ----------------------------------------------------------
def run_items(task: ShardTask, items: list[tuple[int, int]], global_seed: int,
              should_stop: Callable[[], bool],
              on_start: Callable[[int, int], None],
              on_record: Callable[[RunRecord, LogHeader | None], None],
              on_made: Callable[[int | None], None] = lambda seed: None) -> None:
    """Run ``items`` (``(run, planner index)`` pairs) of ``task`` in this process.

    ``should_stop`` is polled before every run; ``on_start(run, index)`` is called before a
    run's planner is made, ``on_made(seed)`` once it is made, ``on_record(record, header)``
    after the run (``header`` with the first record only).
    """
    experiment = experiment_named(task)
    setups: dict[str, _Setup] = {}
    sent_header = False
    for run, index in items:
        if should_stop():
            return
        mode = _objective_mode(task.planners[index], task.protocol.first_solution)
        if mode not in setups:
            ss = _objective_setup(experiment, mode)
            setups[mode] = _Setup(ss, install_counter(ss))
        on_start(run, index)
        record, header = one_run(task, experiment, setups[mode], index, run, global_seed,
                                 on_made)
        on_record(record, None if sent_header else header)
        sent_header = sent_header or header is not None


__all__ = ["CountingMotionValidator", "experiment_named", "install_counter",
           "make_planner_for", "one_run", "replay_run", "run_items", "run_seed"]
