"""Run one shard in worker processes, so that no planner can take the benchmark down.

:func:`run_shard` starts a worker process (:mod:`asdtrrt_ompl.bench.worker`) for the shard's
runs and rewrites the shard's OMPL log after every run it reports.  Then:

* every run, lost ones too, carries the settings its worker reported before the run
  started, so a lost run's row shows the same planner settings as a finished one's;
* a worker that **dies** (a native crash: SIGSEGV in a stock planner, say) costs the run in
  progress, which is recorded with OMPL's CRASH status; a new worker runs the rest;
* a run that **overruns** its time limit by more than the watchdog's grace (AORRTC ignores
  the limit until its first solution in ompl 2.0.1) is killed and recorded as a TIMEOUT
  with the time it took, as OMPL would have recorded it; a new worker runs the rest;
* a **stop request** (``should_stop``) is passed on: the worker finishes the run in
  progress and ends; ``stop_now`` kills the worker at once (the run in progress is lost,
  every finished one is in the log).

Each worker process fixes OMPL's global seed from (campaign seed, experiment, shard, first
run, restarts) before anything draws from it; every run records the seed of the process
that ran it (``global seed``).  The supervisor runs in the benchmark's process (one thread
per job) or inside a Dask task, where it writes the log to a temporary file and returns its
text.
"""

from __future__ import annotations

import os
import pickle
import select
import signal
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from asdtrrt_ompl.bench.logfile import LogHeader, write_log
from asdtrrt_ompl.bench.records import (
    STATUS_CRASH,
    STATUS_TIMEOUT,
    PlannerRecord,
    RunEvent,
    RunRecord,
    lost_run,
    ompl_name,
)
from asdtrrt_ompl.bench.spec import ShardTask
from asdtrrt_ompl.bench.worker import WorkerJob, unframe
from asdtrrt_ompl.planners.seeding import derive_seed


@dataclass(frozen=True)
class Watchdog:
    """A run is killed when it has taken ``factor * limit + extra`` seconds."""

    factor: float = 2.0
    extra: float = 5.0

    def deadline(self, limit: float) -> float:
        return self.factor * limit + self.extra


@dataclass
class ShardResult:
    """What a shard returns: its records, the log text, and how it ended.

    ``errors`` are ``(class name, message, bad input?)`` of exceptions that stopped a worker
    outside a run (the experiment could not be built, say); ``failures`` are one line each.
    """

    experiment: str
    shard: int
    records: list[PlannerRecord]
    log_text: str
    stopped: bool
    global_seeds: list[int]
    failures: list[str] = field(default_factory=list)
    errors: list[tuple[str, str, bool]] = field(default_factory=list)


def _describe(code: int | None) -> str:
    if code is None:
        return "still running"
    if code < 0:
        try:
            return f"killed by {signal.Signals(-code).name}"
        except ValueError:
            return f"killed by signal {-code}"
    return f"exit status {code}"


def _child_env() -> dict[str, str]:
    """The environment of a worker: this package importable as in the parent."""
    import asdtrrt_ompl

    env = dict(os.environ)
    root = str(Path(asdtrrt_ompl.__file__).resolve().parents[1])
    env["PYTHONPATH"] = root + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    return env


class _Worker:
    """One worker process and the pipe it reports through."""

    def __init__(self, job: WorkerJob):
        read_fd, write_fd = os.pipe()
        try:
            self.proc = subprocess.Popen(
                [sys.executable, "-m", "asdtrrt_ompl.bench.worker", str(write_fd)],
                stdin=subprocess.PIPE, pass_fds=(write_fd,), env=_child_env())
        finally:
            os.close(write_fd)
        self.fd = read_fd
        self.buffer = bytearray()
        self.eof = False
        try:
            self.proc.stdin.write(pickle.dumps(job, protocol=pickle.HIGHEST_PROTOCOL))
            self.proc.stdin.flush()
        except OSError:
            pass  # it died at once: the supervisor sees the end of its pipe

    def messages(self, timeout: float) -> list:
        if not self.eof:
            ready, _, _ = select.select([self.fd], [], [], timeout)
            if ready:
                data = os.read(self.fd, 1 << 16)
                if data:
                    self.buffer += data
                else:
                    self.eof = True
        return unframe(self.buffer)

    def request_stop(self) -> None:
        try:
            self.proc.stdin.write(b"s")
            self.proc.stdin.flush()
        except OSError:
            pass

    def kill(self) -> None:
        if self.proc.poll() is None:
            self.proc.kill()

    def close_code(self) -> int:
        """Wait for the process to end (it has closed its pipe) and return its code."""
        try:
            return self.proc.wait(timeout=30)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            return self.proc.wait()

    def close(self) -> None:
        try:
            self.proc.stdin.close()
        except OSError:
            pass
        self.close_code()
        if self.fd >= 0:
            os.close(self.fd)
            self.fd = -1


def shard_items(task: ShardTask) -> list[tuple[int, int]]:
    """``(run, planner index)`` of every run of the shard, run by run."""
    if task.items:
        return list(task.items)
    return [(run, i) for run in range(task.first_run, task.first_run + task.run_count)
            for i in range(len(task.planners))]


def global_seed(task: ShardTask, restarts: int) -> int:
    """OMPL's global seed of the shard's worker process after ``restarts`` restarts."""
    if task.items:  # a resumed part filling left-out runs: its own seeds
        return derive_seed(task.protocol.seed, "global", task.experiment, task.shard, "fill",
                           task.first_run, restarts)
    if task.first_run == 0 and restarts == 0:
        return derive_seed(task.protocol.seed, "global", task.experiment, task.shard)
    return derive_seed(task.protocol.seed, "global", task.experiment, task.shard,
                       task.first_run, restarts)


def run_shard(task: ShardTask, should_stop: Callable[[], bool] = lambda: False,
              stop_now: Callable[[], bool] = lambda: False,
              report: Callable[[RunEvent], None] | None = None,
              watchdog: Watchdog = Watchdog(), quiet: bool = True) -> ShardResult:
    """Run every run of ``task`` in worker processes; write and return the OMPL log.

    Parameters
    ----------
    task : ShardTask
        ``task.log_path`` is rewritten after every run (a temporary file when None; the
        text is returned either way).
    should_stop, stop_now : callable
        Polled every 0.2 s: stop after the run in progress, or at once.
    report : callable, optional
        Called with a :class:`RunEvent` for every recorded run (lost ones included).
    watchdog : Watchdog
        When a run that overruns its limit is killed.
    quiet : bool
        Workers keep OMPL to warnings.
    """
    state = _Shard(task, report)
    restarts = 0
    while state.todo:
        if should_stop() or stop_now():
            state.stopped = True
            break
        seed = global_seed(task, restarts)
        state.seeds.append(seed)
        outcome = _supervise(state, WorkerJob(task, tuple(state.todo), seed, quiet),
                             should_stop, stop_now, watchdog)
        if outcome in ("stopped", "killed"):
            state.stopped = True
            break
        if outcome in ("error", "died", "idle"):
            break
        restarts += 1
    return state.result()


class _Shard:
    """The records of one shard and its log."""

    def __init__(self, task: ShardTask, report):
        self.task = task
        self.report = report
        self.records = [PlannerRecord(name=ompl_name(c), common={"planner": c.planner})
                        for c in task.planners]
        self.limits = [task.limit_for(c.display_name) for c in task.planners]
        #: Per planner, the settings its worker said its runs carry (a lost run's too).
        self.settings: dict[int, dict[str, str]] = {}
        self.todo = shard_items(task)
        self.header: LogHeader | None = None
        self.seeds: list[int] = []
        self.failures: list[str] = []
        self.errors: list[tuple[str, str, bool]] = []
        self.stopped = False
        self.started = time.time()
        self.tmp_log: str | None = None

    def where(self) -> str:
        return f"{self.task.experiment} shard {self.task.shard}"

    def add(self, record: RunRecord, header: LogHeader | None) -> None:
        self.header = self.header or header
        self.records[record.planner].add(record)
        key = (record.run, record.planner)
        if key in self.todo:
            self.todo.remove(key)
        self.write()
        if self.report is not None:
            status = int(record.props.get("status ENUM") or STATUS_CRASH)
            self.report(RunEvent(self.task.experiment,
                                 self.task.planners[record.planner].display_name, record.run,
                                 status, float(record.props.get("time REAL") or 0.0),
                                 self.task.shard))

    def lose(self, run: int, index: int, status: int, elapsed: float, message: str,
             seed: int | None) -> None:
        config = self.task.planners[index]
        extra = {"shard INTEGER": str(self.task.shard),
                 "global seed INTEGER": str(self.seeds[-1])}
        if seed is not None:
            extra["seed INTEGER"] = str(seed)
        self.add(lost_run(config, index, run, status, elapsed, self.limits[index], message,
                          extra, self.settings.get(index)), None)

    def path(self) -> str:
        if self.task.log_path:
            return self.task.log_path
        if self.tmp_log is None:
            fd, self.tmp_log = tempfile.mkstemp(prefix="asdtrrt-shard-", suffix=".log")
            os.close(fd)
        return self.tmp_log

    def write(self) -> None:
        write_log(self.path(), self.task.experiment, self.header or LogHeader.fallback(),
                  self.records, self.limits, self.seeds[0] if self.seeds else 0,
                  time.time() - self.started)

    def result(self) -> ShardResult:
        text = ""
        if any(r.runs for r in self.records):
            self.write()
            with open(self.path(), encoding="utf-8") as fh:
                text = fh.read()
        if self.tmp_log is not None:
            for p in (self.tmp_log, self.tmp_log + ".tmp"):
                if os.path.exists(p):
                    os.remove(p)
        return ShardResult(self.task.experiment, self.task.shard, self.records, text,
                           self.stopped, self.seeds, self.failures, self.errors)


def _supervise(state: _Shard, job: WorkerJob, should_stop, stop_now, watchdog: Watchdog
               ) -> str:
    """Run one worker to its end; return how it ended: ``done``, ``stopped``, ``killed``,
    ``crashed``, ``overrun``, ``error``, ``died`` (outside a run) or ``idle``."""
    worker = _Worker(job)
    current: tuple[int, int, float] | None = None
    seed: int | None = None
    stop_sent = False
    recorded = 0
    try:
        while True:
            for kind, payload in worker.messages(0.2):
                if kind == "settings":
                    state.settings[payload[0]] = payload[1]
                elif kind == "start":
                    current, seed = (payload[0], payload[1], time.monotonic()), None
                elif kind == "made":
                    seed = payload
                elif kind == "record":
                    state.add(*payload)
                    current = None
                    recorded += 1
                elif kind == "done":
                    if stop_sent:
                        return "stopped"
                    return "done" if recorded or not state.todo else "idle"
                elif kind == "error":
                    state.errors.append(tuple(payload))
                    state.failures.append(f"{state.where()}: {payload[0]}: {payload[1]}")
                    return "error"
            if stop_now():
                worker.kill()
                return "killed"
            if should_stop() and not stop_sent:
                worker.request_stop()
                stop_sent = True
            if current is not None:
                run, index, t0 = current
                elapsed = time.monotonic() - t0
                limit = state.limits[index]
                if elapsed > watchdog.deadline(limit):
                    worker.kill()
                    state.lose(run, index, STATUS_TIMEOUT, elapsed,
                               f"killed by the benchmark after {elapsed:.1f} s: the planner "
                               f"did not stop at its {limit:g} s limit", seed)
                    return "overrun"
            if worker.eof:
                code = worker.close_code()
                if current is not None:
                    run, index, t0 = current
                    state.lose(run, index, STATUS_CRASH, time.monotonic() - t0,
                               f"worker process died ({_describe(code)}) during this run",
                               seed)
                    return "crashed"
                if recorded:  # between runs (a planner's destructor, say): go on
                    return "crashed"
                state.failures.append(f"{state.where()}: worker process ended "
                                      f"({_describe(code)}) before its first run")
                return "died"
    finally:
        worker.close()


@dataclass(frozen=True)
class Isolated:
    """How an isolated job ended (:func:`run_isolated`).

    ``ended`` is ``done``, ``stopped``, ``error``, ``died`` or ``overrun``; ``reason`` says
    why in a few words for anything but ``done``; ``results`` are what the job emitted.
    """

    ended: str
    results: tuple
    reason: str = ""


def run_isolated(job, deadline: float, should_stop: Callable[[], bool] = lambda: False,
                 stop_now: Callable[[], bool] = lambda: False,
                 on_result: Callable[[object], None] | None = None) -> Isolated:
    """Run ``job`` in a worker process of its own, so that a native crash or a hang there
    costs this job only.

    ``job`` is picklable and has ``global_seed`` (OMPL's global seed of the process),
    ``quiet`` and ``execute(emit, should_stop)`` (see :mod:`asdtrrt_ompl.bench.worker`).
    It is killed once ``deadline`` seconds pass without a result (a job of several pieces
    emits one result per piece), or at once when ``stop_now()``; ``should_stop()`` is passed
    on (the job decides when to stop).  ``on_result`` gets each result as it arrives.
    """
    worker = _Worker(job)
    results: list = []
    t0 = time.monotonic()
    stop_sent = False
    try:
        while True:
            for kind, payload in worker.messages(0.2):
                if kind == "result":
                    results.append(payload)
                    t0 = time.monotonic()
                    if on_result is not None:
                        on_result(payload)
                elif kind == "done":
                    return Isolated("stopped" if stop_sent else "done", tuple(results))
                elif kind == "error":
                    return Isolated("error", tuple(results), f"{payload[0]}: {payload[1]}")
            if stop_now():
                worker.kill()
                return Isolated("stopped", tuple(results), "stopped at once")
            if should_stop() and not stop_sent:
                worker.request_stop()
                stop_sent = True
            elapsed = time.monotonic() - t0
            if elapsed > deadline:
                worker.kill()
                return Isolated("overrun", tuple(results),
                                f"killed after {elapsed:.0f} s (limit {deadline:g} s)")
            if worker.eof:
                code = worker.close_code()
                return Isolated("died", tuple(results), f"worker process died "
                                f"({_describe(code)})")
    except BaseException:  # a second signal: the job goes with us
        worker.kill()
        raise
    finally:
        worker.close()


__all__ = ["Isolated", "ShardResult", "Watchdog", "run_isolated", "run_shard", "shard_items"]
