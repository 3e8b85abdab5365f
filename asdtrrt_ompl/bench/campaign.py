"""A benchmark campaign: shards spread over processes or a Dask cluster, stoppable, merged.

Every experiment's runs are split into contiguous chunks (one shard each).  Shards run

* in this process (``jobs=1``, no scheduler) — Ctrl-C / SIGTERM set a flag polled between
  runs;
* in ``jobs`` spawned processes — workers ignore SIGINT (the terminal sends it to the whole
  process group) and poll a shared ``multiprocessing.Event`` the parent sets on a signal;
* on a Dask ``distributed`` cluster (``scheduler="tcp://…"``) — workers poll a
  ``distributed.Event`` and report progress through a ``distributed.Queue``.

A second signal stops at once.  Either way every shard's log is rewritten after each run, so
the database built at the end (:func:`~asdtrrt_ompl.bench.database.build_database`) holds
every finished run.
"""

from __future__ import annotations

import multiprocessing as mp
import queue as queue_mod
import re
import signal
import sys
import threading
import time
import uuid
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from dataclasses import dataclass, field
from pathlib import Path

from asdtrrt_ompl.bench.database import build_database
from asdtrrt_ompl.bench.progress import Progress
from asdtrrt_ompl.bench.runner import RunEvent, ShardResult, run_shard
from asdtrrt_ompl.bench.spec import ExperimentSource, ShardTask
from asdtrrt_ompl.planners.configs import PlannerConfig


@dataclass(frozen=True)
class Campaign:
    """What to run and where to write it.

    Attributes
    ----------
    source : ExperimentSource
    experiments : tuple of str
        Experiment names (as the source names them).
    planners : tuple of PlannerConfig
    runs, time_limit, max_iterations, seed : protocol and seed
    out_dir : str
        ``logs/`` and ``benchmark.db`` go here.
    jobs : int
        Processes (or, with a scheduler, shards per experiment).
    scheduler : str, optional
        Dask scheduler address.
    first_solution, simplify : bool
        See :class:`~asdtrrt_ompl.bench.spec.ShardTask`.
    time_limits : tuple of (experiment, display name, limit)
        Per-planner limits overriding ``time_limit`` (``--equal-time``).
    first_run : int
        Global index of the first run (a second phase continues the numbering).
    """

    source: ExperimentSource
    experiments: tuple[str, ...]
    planners: tuple[PlannerConfig, ...]
    runs: int
    time_limit: float
    max_iterations: int
    seed: int
    out_dir: str
    jobs: int = 1
    scheduler: str | None = None
    first_solution: bool = True
    simplify: bool = False
    time_limits: tuple[tuple[str, str, float], ...] = ()
    log_prefix: str = ""


@dataclass
class CampaignResult:
    database: Path | None
    log_files: list[Path]
    results: list[ShardResult]
    stopped: bool
    failures: list[str] = field(default_factory=list)


def _slug(name: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", name).strip("_") or "experiment"


def plan_shards(c: Campaign) -> list[ShardTask]:
    """Split every experiment's runs into ``min(jobs, runs)`` contiguous shards."""
    tasks = []
    chunks = max(1, min(c.jobs, c.runs))
    logs = Path(c.out_dir) / "logs"
    for experiment in c.experiments:
        limits = tuple((p, t) for e, p, t in c.time_limits if e == experiment)
        base, extra = divmod(c.runs, chunks)
        first = 0
        for k in range(chunks):
            n = base + (1 if k < extra else 0)
            log = logs / f"{c.log_prefix}{_slug(experiment)}.s{k}.log"
            tasks.append(ShardTask(
                source=c.source, experiment=experiment, planners=c.planners, first_run=first,
                runs=n, time_limit=c.time_limit, max_iterations=c.max_iterations, seed=c.seed,
                shard=k, log_path=str(log), first_solution=c.first_solution,
                simplify=c.simplify, time_limits=limits))
            first += n
    return tasks


class StopSignal:
    """SIGINT/SIGTERM → a stop request; a second signal → KeyboardInterrupt (stop now)."""

    def __init__(self, on_stop=None):
        self.flag = threading.Event()
        self._on_stop = on_stop
        self._previous: dict[int, object] = {}

    def __enter__(self):
        if threading.current_thread() is threading.main_thread():
            for sig in (signal.SIGINT, signal.SIGTERM):
                self._previous[sig] = signal.signal(sig, self._handle)
        return self

    def __exit__(self, *exc):
        for sig, handler in self._previous.items():
            signal.signal(sig, handler)
        return False

    def _handle(self, signum, frame):
        if self.flag.is_set():
            raise KeyboardInterrupt
        self.flag.set()
        print(f"\n{signal.Signals(signum).name}: stopping after the run(s) in progress; "
              "finished runs are kept (signal again to stop now)", file=sys.stderr, flush=True)
        if self._on_stop is not None:
            self._on_stop()

    def request(self):
        """Request a stop programmatically (as a signal would)."""
        self.flag.set()
        if self._on_stop is not None:
            self._on_stop()


def run_campaign(c: Campaign, show_progress: bool = True, stop: StopSignal | None = None
                 ) -> CampaignResult:
    """Run every shard of ``c``, then build ``out_dir/benchmark.db`` from the logs."""
    tasks = plan_shards(c)
    logs_dir = Path(c.out_dir) / "logs"
    logs_dir.mkdir(parents=True, exist_ok=True)
    for task in tasks:  # a stale log of an earlier campaign must not enter this database
        Path(task.log_path).unlink(missing_ok=True)
    total = sum(t.runs for t in tasks) * len(c.planners)
    progress = Progress(total, enabled=show_progress)
    if c.scheduler:
        results, failures, stopped = _run_dask(c, tasks, progress, stop)
    elif c.jobs > 1:
        results, failures, stopped = _run_processes(c, tasks, progress, stop)
    else:
        results, failures, stopped = _run_here(tasks, progress, stop)
    progress.close()
    for result, task in results:
        if result.log_text:  # Dask workers may not share our disk: write what they returned
            Path(task.log_path).write_text(result.log_text)
    files = [Path(t.log_path) for t in tasks if Path(t.log_path).exists()]
    db = build_database(Path(c.out_dir) / "benchmark.db", files) if files else None
    return CampaignResult(db, files, [r for r, _ in results], stopped, failures)


def _run_here(tasks, progress, stop):
    results, failures = [], []
    own = stop is None
    stop = stop or StopSignal()
    try:
        if own:
            stop.__enter__()
        for task in tasks:
            if stop.flag.is_set():
                break
            try:
                results.append((run_shard(task, stop.flag.is_set, progress.update), task))
            except KeyboardInterrupt:
                failures.append(f"{task.experiment} shard {task.shard}: interrupted at once")
                break
    finally:
        if own:
            stop.__exit__(None, None, None)
    return results, failures, stop.flag.is_set()


# -- multiprocessing ----------------------------------------------------------------------
_WORKER_STOP = None
_WORKER_QUEUE = None


def quiet_ompl() -> None:
    """OMPL's Info lines (a dozen per run) would drown the progress display: warnings only."""
    import ompl.util as ou

    ou.setLogLevel(ou.LogLevel.LOG_WARN)


def _worker_init(stop_event, events):
    global _WORKER_STOP, _WORKER_QUEUE
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent decides when to stop
    quiet_ompl()
    _WORKER_STOP, _WORKER_QUEUE = stop_event, events


def _worker_run(task: ShardTask) -> ShardResult:
    return run_shard(task, _WORKER_STOP.is_set, _WORKER_QUEUE.put)


def _run_processes(c, tasks, progress, stop):
    ctx = mp.get_context("spawn")
    stop_event, events = ctx.Event(), ctx.Queue()
    own = stop is None
    stop = stop or StopSignal()
    stop._on_stop = stop_event.set
    if stop.flag.is_set():
        stop_event.set()
    results, failures = [], []
    # One fresh process per shard: OMPL's global seed (stock planners' randomness) can only be
    # set before a process's first RNG, so this makes each shard's stock runs repeatable.
    with ProcessPoolExecutor(max_workers=c.jobs, mp_context=ctx, initializer=_worker_init,
                             initargs=(stop_event, events), max_tasks_per_child=1) as pool:
        if own:
            stop.__enter__()
        try:
            futures = {pool.submit(_worker_run, t): t for t in tasks}
            pending = set(futures)
            while pending:
                done, pending = wait(pending, timeout=0.2, return_when=FIRST_COMPLETED)
                _drain(events, progress)
                for f in done:
                    _collect(f, futures[f], results, failures)
            _drain(events, progress)
        except KeyboardInterrupt:
            failures.append("interrupted at once: workers terminated")
            for proc in list(getattr(pool, "_processes", {}).values()):
                proc.terminate()
        finally:
            if own:
                stop.__exit__(None, None, None)
    return results, failures, stop.flag.is_set()


def _drain(events, progress):
    while True:
        try:
            progress.update(events.get_nowait())
        except (queue_mod.Empty, OSError, ValueError):
            return


def _collect(future, task, results, failures):
    try:
        results.append((future.result(), task))
    except Exception as exc:  # noqa: BLE001 - a dead worker loses only its unfinished runs
        failures.append(f"{task.experiment} shard {task.shard}: {type(exc).__name__}: {exc}")


# -- Dask ---------------------------------------------------------------------------------
def _dask_shard(task: ShardTask, stop_name: str, queue_name: str) -> ShardResult:
    from distributed import Event, Queue

    quiet_ompl()
    stop_event, events = Event(stop_name), Queue(queue_name)

    def report(event: RunEvent):
        events.put(event.__dict__)

    # The worker may not share the parent's disk: log to a local temp file, return the text.
    local = ShardTask(**{**task.__dict__, "log_path": None})
    return run_shard(local, stop_event.is_set, report)


def _run_dask(c, tasks, progress, stop):
    from distributed import Client, Event, Queue

    tag = uuid.uuid4().hex[:10]
    results, failures = [], []
    with Client(c.scheduler) as client:
        stop_event = Event(f"bench-stop-{tag}", client=client)
        events = Queue(f"bench-progress-{tag}", client=client)
        own = stop is None
        stop = stop or StopSignal()
        stop._on_stop = stop_event.set
        if stop.flag.is_set():
            stop_event.set()
        if own:
            stop.__enter__()
        try:
            futures = {client.submit(_dask_shard, t, f"bench-stop-{tag}",
                                     f"bench-progress-{tag}", pure=False,
                                     key=f"bench-{tag}-{t.experiment}-{t.shard}"): t
                       for t in tasks}
            remaining = set(futures)
            while remaining:
                _drain_dask(events, progress)
                for f in list(remaining):
                    if f.done():
                        remaining.discard(f)
                        _collect(f, futures[f], results, failures)
                if remaining:
                    time.sleep(0.2)
            _drain_dask(events, progress)
        except KeyboardInterrupt:
            failures.append("interrupted at once: Dask shards cancelled")
            client.cancel(list(futures))
        finally:
            if own:
                stop.__exit__(None, None, None)
    return results, failures, stop.flag.is_set()


def _drain_dask(events, progress):
    while True:
        try:
            n = events.qsize()
        except Exception:  # noqa: BLE001 - the queue is gone with the cluster
            return
        if not n:
            return
        for item in events.get(batch=n):
            progress.update(RunEvent(**item))


__all__ = ["Campaign", "CampaignResult", "ExperimentSource", "StopSignal", "plan_shards",
           "run_campaign"]
