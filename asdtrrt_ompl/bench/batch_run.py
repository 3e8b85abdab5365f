"""One ``ompl.tools.Benchmark`` call over a batch of runs (:func:`run_batch`), a fresh planner
per run, and the record of each run from what OMPL recorded and what its events captured.

The rules per run are those of :mod:`asdtrrt_ompl.bench.runner`, which groups a worker's
share of a shard into batches.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

import ompl.base as ob
import ompl.geometric as og
import ompl.tools as ot
import ompl.util as ou

from asdtrrt_ompl.bench.counting import CountingMotionValidator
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
from asdtrrt_ompl.bench.run_setup import objective_mode, planner_pair, run_seed
from asdtrrt_ompl.bench.spec import ShardTask
from asdtrrt_ompl.ompl_bridge.convert import path_values


@dataclass
class Setup:
    """A run's simple setup for one objective mode, and its validator's counter (None for a
    validator that cannot be counted); shared by the batches of a worker's share."""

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
    settings: dict | None = None


def _made_run(task: ShardTask, experiment, setup: Setup, index: int, run: int) -> _Run:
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


#: ``(run, planner index)`` pairs run through one ``benchmark()`` call (:func:`batches`).
Batch = list[tuple[int, int]]


def run_batch(task: ShardTask, experiment, setup: Setup, batch: Batch,
              global_seed: int, should_stop: Callable[[], bool],
              on_start: Callable[[int, int], None],
              on_record: Callable[[RunRecord, LogHeader | None], None],
              on_made: Callable[[int | None], None] = lambda seed: None,
              on_settings: Callable[[int, dict[str, str]], None] = lambda index, common: None
              ) -> list[Batch]:
    """Run ``batch`` (``(run, planner index)`` pairs sharing one objective mode and time
    limit) through one ``ompl.tools.Benchmark`` with one fresh planner per run.

    OMPL's ``benchmark()`` describes the space before its first run
    (``SimpleSetup::print``: a thousand validity checks and a few dozen long motions, a
    second or more with the swept certificate); one call for a batch pays that once.  Each
    run still gets a planner of its own (``runCount`` 1 per planner), the same seeds and the
    same events as a run of its own.  ``on_settings(planner index, settings)`` (the settings
    its record will carry, so that a run its worker does not survive is recorded with
    them), ``on_start`` and ``on_made`` are called from the run's pre-run event, so the
    supervisor's watchdog times the run itself; a run's record
    is sent (``on_record``) from its post-run event (a run to its time limit: once OMPL has
    recorded its progress rows, at the next run's start or the batch's end).
    ``should_stop`` is polled before every run.

    Returns the batches still to run, in order: none unless a stop request or an exception
    ended the batch.  After a stop, or a planner's exception (it costs its run, recorded as
    a CRASH), the runs left are one batch.  After an exception before any of the batch's
    runs started (a planner's ``setup()``, which OMPL calls for every planner first), every
    run left is a batch of its own, so that the exception costs its own run only.
    """
    return _BatchRun(task, experiment, setup, batch, global_seed, should_stop, on_start,
                     on_record, on_made, on_settings).run()


class _BatchRun:
    """One :func:`run_batch` call: the runs made, OMPL's benchmark and its two events, and
    how far the batch got (the run whose pre-run event came last, the records sent)."""

    def __init__(self, task: ShardTask, experiment, setup: Setup, batch: Batch,
                 global_seed: int, should_stop: Callable[[], bool],
                 on_start: Callable[[int, int], None],
                 on_record: Callable[[RunRecord, LogHeader | None], None],
                 on_made: Callable[[int | None], None],
                 on_settings: Callable[[int, dict[str, str]], None] = lambda i, c: None):
        self.task, self.experiment, self.setup = task, experiment, setup
        self.on_settings = on_settings
        self.global_seed = global_seed
        self.should_stop, self.on_start = should_stop, on_start
        self.on_record, self.on_made = on_record, on_made
        self.runs = [_made_run(task, experiment, setup, index, run) for run, index in batch]
        self.bench = ot.Benchmark(setup.ss, experiment.name)
        for made in self.runs:
            self.bench.addPlanner(made.planner)
        self.header_sent = False
        self.active = [-1]  # the run whose pre-run event came last (shared with _capture)
        self.sent = 0       # runs whose records have been sent

    def run(self) -> list[Batch]:
        bench, protocol = self.bench, self.task.protocol
        bench.setPreRunEvent(self._pre_run)
        bench.setPostRunEvent(_capture(self.setup.ss, self.runs, self.active, self._post_run))
        limit = self.runs[0].limit if self.runs else protocol.time_limit
        try:
            bench.benchmark(_request(limit, protocol.simplify))
            self._send_finished()
        except _StopRequested:
            _restore_ompl_output()
            return self._left(self.sent)
        except _RecordFailed as exc:
            _restore_ompl_output()
            raise exc.__cause__ from None
        except Exception as exc:  # noqa: BLE001 - one run's failure must not end the campaign
            _restore_ompl_output()
            return self._after_exception(exc)
        return []

    def _left(self, first: int) -> list[Batch]:
        """The runs from ``first`` on, as one batch (none if there are none)."""
        left = [(m.run, m.index) for m in self.runs[first:]]
        return [left] if left else []

    def _send(self, recorded) -> None:
        header = None if self.header_sent else LogHeader.from_benchmark(self.bench)
        self.header_sent = True
        self.on_record(_record(self.task, self.experiment, self.setup, self.runs[self.sent],
                               self.global_seed, recorded), header)
        self.sent += 1

    def _send_finished(self) -> None:
        """Send the runs OMPL has recorded and whose records are not sent yet."""
        data = self.bench.getRecordedExperimentData()
        while self.sent < len(self.runs) and self.sent < len(data.planners) \
                and len(data.planners[self.sent].runs):
            self._send(data.planners[self.sent])

    def _post_run(self, made: _Run, run) -> None:
        # A run's record goes out as soon as the run has ended, so that a stop request it
        # prompts arrives before the next run but one.  OMPL records a run's own progress
        # rows only after this event: a run to its time limit, which keeps them, is sent
        # once OMPL has recorded it (_send_finished).
        if made.mode == "full-time":
            return
        entry = self.bench.getRecordedExperimentData().planners[self.sent]
        try:
            self._send(_PostRunEntry(entry.name, run, entry.common))
        except Exception as exc:  # noqa: BLE001 - re-raised after benchmark() returns
            raise _RecordFailed() from exc

    def _pre_run(self, planner) -> None:
        try:
            self._send_finished()
        except Exception as exc:  # noqa: BLE001 - re-raised after benchmark() returns
            raise _RecordFailed() from exc
        if self.should_stop():
            raise _StopRequested()
        k = self.active[0] = self.active[0] + 1
        made = self.runs[k]
        entries = self.bench.getRecordedExperimentData().planners
        ompl_common = entries[k].common.to_dict() if k < len(entries) else {}
        made.settings = _settings(self.task, self.experiment, made, ompl_common)
        self.on_settings(made.index, made.settings)
        self.on_start(made.run, made.index)
        self.on_made(made.seed if made.seeded else None)
        counter = self.setup.counter
        if counter is not None:
            counter.reset()
        made.sampler = ProgressRecorder(counter)
        if counter is not None:
            counter.on_check = made.sampler.tick
        self.experiment.run_started(self.setup.ss)
        made.started = time.perf_counter()
        made.sampler.start()

    def _after_exception(self, exc: Exception) -> list[Batch]:
        """Record the run at fault as a CRASH; the batches still to run."""
        self._send_finished()
        k = self.active[0]
        if k < self.sent:
            # Before the batch's next run started: while OMPL set its planners up or
            # described the space.  Alone, the run at fault is the one in progress.
            if len(self.runs) - self.sent > 1:
                return [[(m.run, m.index)] for m in self.runs[self.sent:]]
            k = self.sent
            made = self.runs[k]
            self.on_start(made.run, made.index)
            made.started = time.perf_counter()
        made = self.runs[k]
        if made.settings is None:  # it failed before its pre-run event
            entries = self.bench.getRecordedExperimentData().planners
            made.settings = _settings(self.task, self.experiment, made,
                                      entries[k].common.to_dict() if k < len(entries) else {})
        if made.sampler is not None:
            made.sampler.stop()
        self.on_record(_crash_record(self.task, self.experiment, self.setup, made,
                                     self.global_seed, exc), None)
        return self._left(k + 1)


def _crash_record(task: ShardTask, experiment, setup: Setup, made: _Run, global_seed: int,
                  exc: Exception) -> RunRecord:
    ou.OMPL_ERROR(f"{task.planners[made.index].display_name}: run {made.run} raised "
                  f"{type(exc).__name__}: {exc}")
    return _record(task, experiment, setup, made, global_seed, None,
                   crash=(exc, time.perf_counter() - made.started))


def _record(task: ShardTask, experiment, setup: Setup, made: _Run, global_seed: int,
            recorded, crash: tuple[Exception, float] | None = None) -> RunRecord:
    """The record of ``made`` from OMPL's recorded planner entry (``recorded``), or of its
    crash (``crash``: the exception and the seconds it ran)."""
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
        name, common = "geometric_" + made.planner.getName(), made.settings or {}
        props = {"status ENUM": str(STATUS_CRASH), "solved BOOLEAN": "0",
                 "time REAL": log_value(min(elapsed, made.limit)),
                 "crash message VARCHAR": log_value(f"{type(exc).__name__}: {exc}")[:400]}
    values, graph, counters, error = (made.captured if made.captured is not None else
                                      (None, None, planner_counters(made.chain),
                                       planner_error(made.chain)))
    common = _settings(task, experiment, made, common)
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


def _settings(task: ShardTask, experiment, made: _Run, ompl_common: dict[str, str]
              ) -> dict[str, str]:
    """The settings a run's record carries: :func:`planner_settings`, the experiment's, and
    what OMPL recorded itself (a stock planner's declared parameters)."""
    settings = planner_settings(task.planners[made.index], made.planner, made.stop_how,
                                task.protocol.first_solution)
    return {**settings, **experiment.settings, **ompl_common}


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


__all__ = ["Batch", "Setup", "run_batch"]
