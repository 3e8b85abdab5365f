"""Run benchmark runs through ``ompl.tools.Benchmark``, one fresh planner per run.

This is what a worker process (:mod:`asdtrrt_ompl.bench.worker`) executes; the supervising
process (:mod:`asdtrrt_ompl.bench.supervisor`) writes the log.  Per run:

* a **fresh planner** is made from its :class:`~asdtrrt_ompl.planners.configs.PlannerConfig`
  (reusing one and calling ``clear()`` between runs crashes AORRTC in ompl 2.0.1, see
  ``docs/ompl-2.0.1-notes.md``); the runs of one run index that share an objective mode
  and a time limit go through one ``Benchmark`` (one planner each, ``runCount=1``), since
  ``benchmark()`` first describes the space at the cost of a thousand validity checks and
  a few dozen long motions (:func:`run_batch`).  A stop request is honoured before every
  run, and an exception escaping ``benchmark()`` (a Python validity checker raising inside
  a stock planner) costs only the run in progress (a CRASH);
* our planners get a seed derived from (campaign seed, experiment, planner, run), so a run
  repeats on its own whatever the sharding (:func:`replay_run`); the planner is named by
  its setup's seed group where it has one, so a group's setups draw the same seed per run;
* a thin counting wrapper around a Python motion validator counts ``checkMotion`` calls and
  valid answers while the planner solves (OMPL's own counters stay at zero for Python
  validators, so its ``valid segment fraction`` would read 0): the run records
  ``validator motion checks``, ``validator valid motions`` and the correct
  ``valid segment fraction``;
* every planner gets dense progress rows of the validator's counts
  (:mod:`asdtrrt_ompl.bench.run_progress_rows`), every planner the same; a stock optimizing
  planner running to its time limit keeps OMPL's own progress too (sampled every
  ``timeBetweenUpdates``: 1/20000 of the limit, within 1 ms .. 0.5 s), both thinned to at
  most 80 rows spread over the run; ``progress interval REAL`` is our rows' mean spacing;
* what OMPL cannot record for Python planners is added to the recorded run before it is
  sent (see ``docs/ompl-2.0.1-notes.md``): counters (a pipeline's include ``post time``),
  the seeds, the innermost planner's graph size, the experiment's path metrics and its
  per-run metrics (``Experiment.run_started`` is called in the pre-run event,
  ``Experiment.run_metrics`` when the record is made); and the settings of
  :func:`~asdtrrt_ompl.bench.records.planner_settings`.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

import ompl.base as ob
import ompl.geometric as og
import ompl.tools as ot
import ompl.util as ou

from asdtrrt_ompl.bench.counting import CountingMotionValidator, install_counter
from asdtrrt_ompl.bench.logfile import MAX_MEM_MB, LogHeader
from asdtrrt_ompl.bench.records import (
    STATUS_CRASH,
    RunRecord,
    log_value,
    planner_chain,
    planner_settings,
)
from asdtrrt_ompl.bench.run_extras import planner_counters, planner_error, run_extras, run_metrics
from asdtrrt_ompl.bench.run_progress_rows import ProgressRecorder, with_native
from asdtrrt_ompl.bench.run_setup import (
    make_planner_for,
    objective_mode,
    objective_setup,
    planner_pair,
    run_seed,
)
from asdtrrt_ompl.bench.spec import RunProtocol, ShardTask
from asdtrrt_ompl.ompl_bridge.convert import path_values
from asdtrrt_ompl.planners.configs import PlannerConfig, load_reference
from asdtrrt_ompl.planners.first_solution import (
    FirstSolution,
)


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
    mode = objective_mode(config, protocol.first_solution)
    ss = objective_setup(experiment, mode)
    seed = run_seed(protocol.seed, experiment.name, config.seed_name, run)
    planner, _ = planner_pair(config, experiment, ss, mode, protocol.max_iterations, seed)
    ss.setPlanner(planner)
    status = ss.solve(protocol.time_limit)
    return (planner.inner if isinstance(planner, FirstSolution) else planner), ss, status


# -- one batch of runs -------------------------------------------------------------------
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


@dataclass
class _Run:
    """One run of a batch: its planner made and set up, what its events captured."""

    index: int
    run: int
    mode: str
    limit: float
    seed: int
    seeded: bool
    planner: ob.Planner
    stop_how: str
    chain: list
    sampler: ProgressRecorder | None = None
    captured: tuple | None = None
    started: float = 0.0


def _made_run(task: ShardTask, experiment, setup: _Setup, index: int, run: int) -> _Run:
    """Make run ``run`` of ``task.planners[index]``: a fresh planner, configured, seeded and
    given the setup's problem definition (``planner.setup()`` is the run's: see
    :func:`run_batch`)."""
    config = task.planners[index]
    protocol = task.protocol
    mode = objective_mode(config, protocol.first_solution)
    seed = run_seed(protocol.seed, experiment.name, config.seed_name, run)
    planner, stop_how = planner_pair(config, experiment, setup.ss, mode,
                                      protocol.max_iterations, seed)
    chain = planner_chain(planner)
    return _Run(index, run, mode, task.limit_for(config.display_name), seed,
                any(hasattr(p, "seed") for p in chain), planner, stop_how, chain)


class _StopRequested(Exception):
    """Raised by a pre-run event to end a batch before its next run (OMPL passes a Python
    exception from an event back out of ``benchmark()``)."""


class _RecordFailed(Exception):
    """A run's record could not be made (a bug of ours, not the planner's): re-raised as
    its cause once OMPL's ``benchmark()`` has returned."""


def _restore_ompl_output() -> None:
    # benchmark() silences OMPL's output while it runs and restores it at its end; an
    # exception out of it skips the restore.
    if ou.getOutputHandler() is None:
        ou.restorePreviousOutputHandler()


def run_batch(task: ShardTask, experiment, setup: _Setup, batch: list[tuple[int, int]],
              global_seed: int, should_stop: Callable[[], bool],
              on_start: Callable[[int, int], None],
              on_record: Callable[[RunRecord, LogHeader | None], None],
              on_made: Callable[[int | None], None] = lambda seed: None) -> list:
    """Run ``batch`` (``(run, planner index)`` pairs sharing one objective mode and time
    limit) through one ``ompl.tools.Benchmark`` with one fresh planner per run.

    OMPL's ``benchmark()`` describes the space before its first run
    (``SimpleSetup::print``: a thousand validity checks and a few dozen long motions, a
    second or more with the swept certificate); one call for a batch pays that once.  Each
    run still gets a planner of its own (``runCount`` 1 per planner), the same seeds and the
    same events as a run of its own.  ``on_start`` and ``on_made`` are called from the
    run's pre-run event, so the supervisor's watchdog times the run itself; a run's record
    is sent (``on_record``) from its post-run event (a run to its time limit: once OMPL has
    recorded its progress rows, at the next run's start or the batch's end).
    ``should_stop`` is polled before every run.

    Returns the ``(run, planner index)`` pairs not run: empty unless a stop request or an
    exception ended the batch (a planner's exception costs its run, recorded as a CRASH,
    and the runs after it are returned).  An exception before any of the batch's runs
    started (a planner's ``setup()``, which OMPL calls for every planner first) returns
    the batch's runs as one-run batches (a list of lists), to be run one by one so that
    the exception costs its own run only.
    """
    runs = [_made_run(task, experiment, setup, index, run) for run, index in batch]
    bench = ot.Benchmark(setup.ss, experiment.name)
    for made in runs:
        bench.addPlanner(made.planner)
    header_sent = [False]
    active = [-1]       # the run whose pre-run event came last
    sent = [0]          # runs whose records have been sent

    def send(recorded) -> None:
        header = None if header_sent[0] else LogHeader.from_benchmark(bench)
        header_sent[0] = True
        on_record(_record(task, experiment, setup, runs[sent[0]], global_seed, recorded),
                  header)
        sent[0] += 1

    def send_finished() -> None:
        """Send the runs OMPL has recorded and whose records are not sent yet."""
        data = bench.getRecordedExperimentData()
        while sent[0] < len(runs) and sent[0] < len(data.planners) \
                and len(data.planners[sent[0]].runs):
            send(data.planners[sent[0]])

    def on_post_run(made: _Run, run) -> None:
        # A run's record goes out as soon as the run has ended, so that a stop request it
        # prompts arrives before the next run but one.  OMPL records a run's own progress
        # rows only after this event: a run to its time limit, which keeps them, is sent
        # once OMPL has recorded it (send_finished).
        if made.mode == "full-time":
            return
        entry = bench.getRecordedExperimentData().planners[sent[0]]
        try:
            send(_PostRunEntry(entry.name, run, entry.common))
        except Exception as exc:  # noqa: BLE001 - re-raised after benchmark() returns
            raise _RecordFailed() from exc

    def pre_run(planner) -> None:
        try:
            send_finished()
        except Exception as exc:  # noqa: BLE001 - re-raised after benchmark() returns
            raise _RecordFailed() from exc
        if should_stop():
            raise _StopRequested()
        k = active[0] = active[0] + 1
        made = runs[k]
        on_start(made.run, made.index)
        on_made(made.seed if made.seeded else None)
        counter = setup.counter
        if counter is not None:
            counter.reset()
        made.sampler = ProgressRecorder(counter)
        if counter is not None:
            counter.on_check = made.sampler.tick
        experiment.run_started(setup.ss)
        made.started = time.perf_counter()
        made.sampler.start()

    bench.setPreRunEvent(pre_run)
    bench.setPostRunEvent(_capture(setup.ss, runs, active, on_post_run))
    limit = runs[0].limit if runs else task.protocol.time_limit
    try:
        bench.benchmark(_request(limit, task.protocol.simplify))
        send_finished()
    except _StopRequested:
        _restore_ompl_output()
        return [(m.run, m.index) for m in runs[sent[0]:]]
    except _RecordFailed as exc:
        _restore_ompl_output()
        raise exc.__cause__ from None
    except Exception as exc:  # noqa: BLE001 - one run's failure must not end the campaign
        _restore_ompl_output()
        send_finished()
        k = active[0]
        if k < sent[0]:
            # Before the batch's next run started: while OMPL set its planners up or
            # described the space.  Alone, the run at fault is the one in progress.
            if len(runs) - sent[0] > 1:
                return [[(m.run, m.index)] for m in runs[sent[0]:]]
            k = sent[0]
            made = runs[k]
            on_start(made.run, made.index)
            made.started = time.perf_counter()
        made = runs[k]
        if made.sampler is not None:
            made.sampler.stop()
        on_record(_crash_record(task, experiment, setup, made, global_seed, exc), None)
        return [(m.run, m.index) for m in runs[k + 1:]]
    return []


def _crash_record(task: ShardTask, experiment, setup: _Setup, made: _Run, global_seed: int,
                  exc: Exception) -> RunRecord:
    ou.OMPL_ERROR(f"{task.planners[made.index].display_name}: run {made.run} raised "
                  f"{type(exc).__name__}: {exc}")
    return _record(task, experiment, setup, made, global_seed, None,
                   crash=(exc, time.perf_counter() - made.started))


def _record(task: ShardTask, experiment, setup: _Setup, made: _Run, global_seed: int,
            recorded, crash: tuple[Exception, float] | None = None) -> RunRecord:
    """The record of ``made`` from OMPL's recorded planner entry (``recorded``), or of its
    crash (``crash``: the exception and the seconds it ran)."""
    config = task.planners[made.index]
    progress_names: list[str] = []
    progress: list[dict[str, str]] = []
    if crash is None:
        name = recorded.name
        props = recorded.runs[0].to_dict()
        common = recorded.common.to_dict()
        if list(recorded.progressPropertyNames) and len(recorded.runsProgressData):
            progress_names = sorted(recorded.progressPropertyNames)
            progress = [s if isinstance(s, dict) else s.to_dict()
                        for s in recorded.runsProgressData[0]]
    else:
        exc, elapsed = crash
        name, common = "geometric_" + made.planner.getName(), {}
        props = {"status ENUM": str(STATUS_CRASH), "solved BOOLEAN": "0",
                 "time REAL": log_value(min(elapsed, made.limit)),
                 "crash message VARCHAR": log_value(f"{type(exc).__name__}: {exc}")[:400]}
    values, graph, counters, error = (made.captured if made.captured is not None else
                                      (None, None, planner_counters(made.chain),
                                       planner_error(made.chain)))
    settings = planner_settings(config, made.planner, made.stop_how,
                                task.protocol.first_solution)
    common = {**settings, **experiment.settings, **common}
    props.update(run_extras(setup.ss, experiment, made.run,
                            made.seed if made.seeded else None, global_seed, values, graph,
                            counters, error, task.shard))
    props.update(run_metrics(setup.ss, experiment))
    counter = setup.counter
    if counter is not None:
        props["validator motion checks INTEGER"] = str(counter.calls)
        props["validator valid motions INTEGER"] = str(counter.valid)
        props["valid segment fraction REAL"] = (log_value(counter.valid / counter.calls)
                                                if counter.calls else "nan")
    native_names, native = progress_names, progress
    sampler = made.sampler or ProgressRecorder(None)
    progress_names, progress, spacing = sampler.rows(float(props.get("time REAL") or 0.0))
    if native_names and made.mode == "full-time":
        progress_names, progress = with_native(native_names, native, progress_names, progress)
    props["progress interval REAL"] = log_value(spacing)
    return RunRecord(planner=made.index, run=made.run, name=name, common=common, props=props,
                     progress_names=progress_names, progress=progress)


@dataclass(frozen=True)
class _PostRunEntry:
    """What a post-run event knows of its run, in the shape of OMPL's recorded planner
    entry: the name, the run's properties (the event's copy) and the planner's settings;
    no OMPL progress rows (OMPL records them after the event)."""

    name: str
    run: object
    common: object
    progressPropertyNames: tuple = ()  # noqa: N815 - OMPL's name
    runsProgressData: tuple = ()  # noqa: N815 - OMPL's name

    @property
    def runs(self) -> list:
        return [self.run]


def _capture(ss: og.SimpleSetup, runs: list[_Run], active: list[int],
             then: Callable[[_Run, object], None]):
    """Post-run event: copy the solution path while the planner's pdef still holds it, then
    ``then(run, properties)``.

    Properties added here are dropped by OMPL (the callback gets a copy), so the values are
    kept in Python (``_Run.captured`` of the active run) and added to the recorded run after.
    """
    si = ss.getSpaceInformation()
    dim = si.getStateDimension()

    def post_run(planner, run):
        made = runs[active[0]]
        made.sampler.stop()
        pdef = planner.getProblemDefinition()
        values = None
        if pdef.hasExactSolution():
            values = path_values(pdef.getSolutionPath(), dim)
        graph = None
        chain = made.chain
        core = chain[-1]
        if core is not chain[0] and (type(core).__module__ or "").startswith("ompl."):
            # OMPL reads the graph of the planner it runs (a wrapper): read the inner one.
            data = ob.PlannerData(si)
            core.getPlannerData(data)
            if data.numVertices() > 0:
                graph = (data.numVertices(), data.numEdges())
        made.captured = (values, graph, planner_counters(chain), planner_error(chain))
        then(made, run)

    return post_run


# -- a worker's share of a shard ----------------------------------------------------------
def batches(task: ShardTask, items: list[tuple[int, int]]) -> list[list[tuple[int, int]]]:
    """``items`` in batches of one ``benchmark()`` call each (:func:`run_batch`): the items
    of one run index that share an objective mode and a time limit, in their order, the
    batches in the order of their first item.  A stop therefore leaves every planner within
    one run of the others, as run-by-run order does."""
    out: list[list[tuple[int, int]]] = []
    open_: dict[tuple, list[tuple[int, int]]] = {}
    last_run = None
    for run, index in items:
        if run != last_run:
            open_, last_run = {}, run
        config = task.planners[index]
        key = (objective_mode(config, task.protocol.first_solution),
               task.limit_for(config.display_name))
        if key not in open_:
            open_[key] = []
            out.append(open_[key])
        open_[key].append((run, index))
    return out


def run_items(task: ShardTask, items: list[tuple[int, int]], global_seed: int,
              should_stop: Callable[[], bool],
              on_start: Callable[[int, int], None],
              on_record: Callable[[RunRecord, LogHeader | None], None],
              on_made: Callable[[int | None], None] = lambda seed: None) -> None:
    """Run ``items`` (``(run, planner index)`` pairs) of ``task`` in this process, in
    batches (:func:`batches`, :func:`run_batch`).

    ``should_stop`` is polled before every run; ``on_start(run, index)`` and
    ``on_made(seed)`` are called as a run starts, ``on_record(record, header)`` once it is
    recorded (``header`` with the first record only).
    """
    experiment = experiment_named(task)
    setups: dict[str, _Setup] = {}
    sent_header = [False]

    def record(rec: RunRecord, header: LogHeader | None) -> None:
        on_record(rec, None if sent_header[0] else header)
        sent_header[0] = sent_header[0] or header is not None

    for batch in batches(task, items):
        mode = objective_mode(task.planners[batch[0][1]], task.protocol.first_solution)
        if mode not in setups:
            ss = objective_setup(experiment, mode)
            setups[mode] = _Setup(ss, install_counter(ss))
        queue = [batch]
        while queue:
            if should_stop():
                return
            left = run_batch(task, experiment, setups[mode], queue.pop(0), global_seed,
                             should_stop, on_start, record, on_made)
            if left and isinstance(left[0], list):   # run them one by one
                queue = left + queue
            elif left:
                queue.insert(0, left)


__all__ = ["CountingMotionValidator", "batches", "experiment_named", "install_counter",
           "make_planner_for", "replay_run", "run_batch", "run_items", "run_seed"]
