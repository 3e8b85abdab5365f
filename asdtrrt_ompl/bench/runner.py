"""Run one shard of one experiment through ``ompl.tools.Benchmark``, one run at a time.

Why one run at a time (a ``Request`` with ``runCount=1`` per planner and run):

* a stop request (Ctrl-C, SIGTERM, a Dask event) is honoured between runs, and the log is
  rewritten after every run, so every finished run survives even a killed process;
* an exception escaping ``Benchmark.benchmark()`` (a Python validity checker raising inside a
  stock planner, say) costs only that run, which is recorded as a crash;
* each run of our planners gets its own seed, derived from (campaign seed, experiment,
  planner, run), so a run is repeatable on its own, whatever the sharding
  (:func:`replay_run` repeats one in-process, to read what the database cannot hold).

What OMPL cannot record for Python planners is added to the recorded experiment data before
the log is written (the only place additions survive, see ``docs/ompl-2.0.1-notes.md``):
the planner's ``counters``, the per-run seed, and the experiment's path metrics
(``ee path length mm REAL``, ``trajectory duration REAL``) computed from the run's solution
path, which a post-run event copies into Python while the planner still holds it.
``pe.common`` says which implementation ran (C++ or Python BiTRRT) and how the
first-solution stop was made.  A Python planner's exception is a CRASH status
(:func:`~asdtrrt_ompl.planners.base.guard_solve`).
"""

from __future__ import annotations

import inspect
import math
import os
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import ompl.base as ob
import ompl.geometric as og
import ompl.tools as ot
import ompl.util as ou

from asdtrrt_ompl.bench.spec import ShardTask
from asdtrrt_ompl.ompl_bridge.convert import make_path, path_values
from asdtrrt_ompl.planners.base import guard_solve
from asdtrrt_ompl.planners.configs import PlannerConfig, load_reference
from asdtrrt_ompl.planners.first_solution import first_solution_planner, set_path_length_objective
from asdtrrt_ompl.planners.registry import implementation_of, planner_params
from asdtrrt_ompl.planners.seeding import derive_seed, seed_global_rng

#: Index of "Crash" in OMPL's ``status`` enum as the log writes it.
STATUS_CRASH = 7
_MAX_MEM_MB = 4096.0


@dataclass(frozen=True)
class RunEvent:
    """One finished run, for progress displays."""

    experiment: str
    planner: str
    run: int
    status: int
    time: float
    shard: int


@dataclass
class PlannerRecord:
    """Everything recorded for one planner of a shard (plain Python, picklable)."""

    name: str
    common: dict[str, str] = field(default_factory=dict)
    runs: list[dict[str, str]] = field(default_factory=list)
    progress_names: list[str] = field(default_factory=list)
    progress: list[list[dict[str, str]]] = field(default_factory=list)


@dataclass
class ShardResult:
    """What a shard returns: its records, the log text, and whether it was stopped early."""

    experiment: str
    shard: int
    records: list[PlannerRecord]
    log_text: str
    stopped: bool
    global_seed: int


# -- small helpers ------------------------------------------------------------------------
def property_name(key: str) -> str:
    """A counter name that survives the log format and SQL (letters, digits, spaces)."""
    cleaned = "".join(c if c.isalnum() else " " for c in key)
    return " ".join(cleaned.split()) or "value"


def _value(x) -> str:
    """A log value: the log is split on '; ', so no ';' or newlines may appear."""
    if isinstance(x, bool):
        return "1" if x else "0"
    if isinstance(x, float):
        return repr(x) if math.isfinite(x) else ("inf" if x > 0 else "nan")
    return " ".join(str(x).replace(";", ",").split())


def _runprops(d: dict[str, str]) -> ot.RunProperties:
    rp = ot.RunProperties()
    for k, v in d.items():
        rp[k] = v
    return rp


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


# -- the shard ----------------------------------------------------------------------------
@dataclass
class _Entry:
    config: PlannerConfig
    planner: ob.Planner
    inner: ob.Planner
    setup: og.SimpleSetup
    bench: ot.Benchmark
    record: PlannerRecord
    limit: float
    captured: list = field(default_factory=list)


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


def _planner_pair(config: PlannerConfig, experiment, ss: og.SimpleSetup, mode: str,
                  max_iterations: int) -> tuple[ob.Planner, ob.Planner, str]:
    """``(inner, planner to run, how it stops)``: ``inner`` is the configured planner, the
    one to run may wrap it to stop at the first solution."""
    extra = {**experiment.planner_params(config.planner), "max_iterations": max_iterations}
    inner = make_planner_for(config, ss.getSpaceInformation(), extra)
    guard_solve(inner)
    planner, stop_how = inner, "n/a"
    if mode == "first-solution":
        planner, stop_how = first_solution_planner(inner, config.planner)
    return inner, planner, stop_how


def run_seed(campaign_seed: int, experiment: str, display_name: str, run: int) -> int:
    """The seed of one run of a seeded planner: the same in every process and sharding."""
    return derive_seed(campaign_seed, experiment, display_name, run)


def experiment_named(task: ShardTask):
    """Rebuild ``task``'s experiment from its source (workers cannot receive closures)."""
    _, experiments = load_reference(task.source.loader)(task.source.argument)
    by_name = {e.name: e for e in experiments}
    if task.experiment not in by_name:
        raise ValueError(f"experiment {task.experiment!r} not in {sorted(by_name)}")
    return by_name[task.experiment]


def run_shard(task: ShardTask, should_stop: Callable[[], bool] = lambda: False,
              report: Callable[[RunEvent], None] | None = None) -> ShardResult:
    """Run ``task``'s runs of every planner; write and return the OMPL log.

    Parameters
    ----------
    task : ShardTask
    should_stop : callable
        Polled before every run; True ends the shard after the run in progress.
    report : callable, optional
        Called with a :class:`RunEvent` after every run.
    """
    global_seed = seed_global_rng(derive_seed(task.seed, "global", task.experiment, task.shard))
    experiment = experiment_named(task)

    setups: dict[str, og.SimpleSetup] = {}
    entries: list[_Entry] = []
    for config in task.planners:
        mode = _objective_mode(config, task.first_solution)
        if mode not in setups:
            setups[mode] = _objective_setup(experiment, mode)
        ss = setups[mode]
        inner, planner, stop_how = _planner_pair(config, experiment, ss, mode,
                                                 task.max_iterations)
        bench = ot.Benchmark(ss, experiment.name)
        bench.addPlanner(planner)
        record = PlannerRecord(name="")
        entry = _Entry(config, planner, inner, ss, bench, record,
                       task.limit_for(config.display_name))
        record.common = {"implementation": implementation_of(inner),
                         "planner": config.planner,
                         "first solution stop": stop_how,
                         "protocol": "first solution" if task.first_solution else "equal time"}
        bench.setPostRunEvent(_capture(entry))
        entries.append(entry)

    header: dict | None = None
    stopped = False
    started = time.time()
    for run in range(task.first_run, task.first_run + task.runs):
        for entry in entries:
            if should_stop():
                stopped = True
                break
            event_status, event_time = _one_run(entry, task, experiment, run)
            if header is None:
                header = _header(entry.bench)
            if report is not None:
                report(RunEvent(experiment.name, entry.config.display_name, run, event_status,
                                event_time, task.shard))
            if task.log_path:
                _write_log(task.log_path, entries, setups, experiment.name, header, task,
                           time.time() - started, global_seed)
        if stopped:
            break
    text = ""
    if header is not None:
        path = task.log_path or os.path.join(
            os.environ.get("TMPDIR", "/tmp"), f"bench-{os.getpid()}-{task.shard}.log")
        _write_log(path, entries, setups, experiment.name, header, task,
                   time.time() - started, global_seed)
        with open(path) as fh:
            text = fh.read()
        if not task.log_path:
            os.remove(path)
    return ShardResult(experiment.name, task.shard, [e.record for e in entries], text, stopped,
                       global_seed)


def replay_run(experiment, config: PlannerConfig, campaign_seed: int, run: int,
               time_limit: float, max_iterations: int, first_solution: bool = True
               ) -> tuple[ob.Planner, og.SimpleSetup, ob.PlannerStatus]:
    """Run one run of a campaign again, in this process and outside OMPL's Benchmark.

    The planner is made, configured and seeded as :func:`run_shard` makes it, so a seeded
    planner (ours) repeats its run exactly when the run ended on its own (a solution, the
    iteration cap) rather than at the time limit; stock planners draw from OMPL's global
    RNG and do not repeat.  The caller can then read what the database cannot hold, such as
    AS-DTRRT's trees.

    Returns
    -------
    (planner, setup, status)
        ``planner`` is the configured planner (not a first-solution wrapper).
    """
    mode = _objective_mode(config, first_solution)
    ss = _objective_setup(experiment, mode)
    inner, planner, _ = _planner_pair(config, experiment, ss, mode, max_iterations)
    if hasattr(inner, "seed"):
        inner.seed = run_seed(campaign_seed, experiment.name, config.display_name, run)
    ss.setPlanner(planner)
    status = ss.solve(time_limit)
    return inner, ss, status


def _capture(entry: _Entry):
    """Post-run event: copy the solution path while the planner's pdef still holds it.

    Properties added here are dropped by OMPL (the callback gets a copy), so the values are
    kept in Python and injected after ``benchmark()``.
    """
    si = entry.setup.getSpaceInformation()
    dim = si.getStateDimension()

    def post_run(planner, run):
        pdef = planner.getProblemDefinition()
        values = None
        if pdef.hasExactSolution():
            values = path_values(pdef.getSolutionPath(), dim)
        graph = None
        if entry.inner is not entry.planner:
            data = ob.PlannerData(si)
            entry.inner.getPlannerData(data)
            if data.numVertices() > 0:
                graph = (data.numVertices(), data.numEdges())
        # Benchmark clears the planner after its runs: read the counters now.
        counters = dict(getattr(entry.inner, "counters", {}) or {})
        error = getattr(entry.inner, "last_error", None)
        entry.captured.append((values, graph, counters, error))

    return post_run


def _one_run(entry: _Entry, task: ShardTask, experiment, run: int) -> tuple[int, float]:
    planner = entry.inner
    seed = None
    if hasattr(planner, "seed"):
        seed = run_seed(task.seed, experiment.name, entry.config.display_name, run)
        planner.seed = seed
    if hasattr(planner, "counters"):
        planner.counters = {}
    if hasattr(planner, "last_error"):
        planner.last_error = None
    entry.captured.clear()
    request = ot.Request(entry.limit, _MAX_MEM_MB, 1,
                         min(0.5, max(0.05, entry.limit / 400.0)), False, False, task.simplify)
    t0 = time.perf_counter()
    props: dict[str, str]
    progress: list[dict[str, str]] = []
    try:
        entry.bench.benchmark(request)
        data = entry.bench.getRecordedExperimentData()
        pe = data.planners[0]
        entry.record.name = pe.name
        props = pe.runs[0].to_dict()
        common = pe.common.to_dict()
        entry.record.common = {**common, **entry.record.common}
        if list(pe.progressPropertyNames):
            entry.record.progress_names = list(pe.progressPropertyNames)
            progress = [s if isinstance(s, dict) else s.to_dict()
                        for s in pe.runsProgressData[0]] if len(pe.runsProgressData) else []
    except Exception as exc:  # noqa: BLE001 - one run's failure must not end the campaign
        elapsed = time.perf_counter() - t0
        ou.OMPL_ERROR(f"{entry.config.display_name}: run {run} raised {type(exc).__name__}: {exc}")
        if not entry.record.name:
            entry.record.name = "geometric_" + entry.planner.getName()
        props = {"status ENUM": str(STATUS_CRASH), "solved BOOLEAN": "0",
                 "time REAL": _value(min(elapsed, entry.limit)),
                 "crash message VARCHAR": _value(f"{type(exc).__name__}: {exc}")[:400]}
    values, graph, counters, error = (entry.captured[-1] if entry.captured else
                                      (None, None, {}, getattr(planner, "last_error", None)))
    props.update(_extras(entry, experiment, run, seed, values, graph, counters, error,
                         task.shard))
    entry.record.runs.append(props)
    if entry.record.progress_names or progress:
        # Keep progress rows aligned with runs (the log reader pairs them by index).
        while len(entry.record.progress) < len(entry.record.runs) - 1:
            entry.record.progress.append([])
        entry.record.progress.append(progress)
    status = int(props.get("status ENUM", STATUS_CRASH) or STATUS_CRASH)
    return status, float(props.get("time REAL") or 0.0)


def _extras(entry: _Entry, experiment, run: int, seed: int | None, values, graph,
            counters: dict, error: str | None, shard: int) -> dict[str, str]:
    out = {"run INTEGER": str(run), "shard INTEGER": str(shard)}
    if seed is not None:
        out["seed INTEGER"] = str(seed)
    for key, value in sorted(counters.items()):
        out[f"{property_name(key)} REAL"] = _value(float(value))
    if error:
        out["crash message VARCHAR"] = _value(error)[:400]
    if graph is not None:
        out["graph states INTEGER"], out["graph motions INTEGER"] = map(str, graph)
    if values is not None and len(values):
        si = entry.setup.getSpaceInformation()
        try:
            metrics = experiment.path_metrics(entry.setup, make_path(si, values))
        except Exception as exc:  # noqa: BLE001 - a metric bug must not lose the run
            ou.OMPL_WARN(f"{experiment.name}: path metrics failed: {type(exc).__name__}: {exc}")
            metrics = {}
        for key, value in metrics.items():
            out[key] = _value(float(value))
    return out


def _header(bench: ot.Benchmark) -> dict:
    data = bench.getRecordedExperimentData()
    return {k: getattr(data, k) for k in ("host", "cpuInfo", "setupInfo", "startTime")}


def _write_log(path: str, entries: list[_Entry], setups: dict, name: str, header: dict,
               task: ShardTask, duration: float, global_seed: int) -> None:
    """Write the shard's OMPL log through OMPL's own writer (atomically)."""
    writer = ot.Benchmark(next(iter(setups.values())), name)
    data = writer.getRecordedExperimentData()
    for key, value in header.items():
        setattr(data, key, value)
    data.name = name
    data.seed = global_seed
    data.maxTime = max(e.limit for e in entries)
    data.maxMem = _MAX_MEM_MB
    data.totalDuration = duration
    data.runCount = max((len(e.record.runs) for e in entries), default=0)
    planners = []
    for e in entries:
        if not e.record.runs:
            continue
        pe = ot.PlannerExperiment()
        pe.name = e.record.name
        pe.common = _runprops({**e.record.common, "time limit": _value(e.limit)})
        pe.runs = [_runprops(r) for r in e.record.runs]
        if e.record.progress_names:
            progress = e.record.progress + [[]] * (len(e.record.runs) - len(e.record.progress))
            pe.progressPropertyNames = e.record.progress_names
            pe.runsProgressData = progress
        planners.append(pe)
    data.planners = planners
    tmp = f"{path}.tmp{os.getpid()}"
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    writer.saveResultsToFile(tmp)
    os.replace(tmp, path)
