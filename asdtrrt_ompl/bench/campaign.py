"""A benchmark campaign: shards over worker processes or a Dask cluster, stoppable, merged.

Every experiment's runs are split into contiguous chunks (one shard each).  Every shard runs
under a supervisor (:func:`~asdtrrt_ompl.bench.supervisor.run_shard`) that executes its runs
in worker processes, so a planner's native crash or a run that ignores its time limit costs
that run only.  Shards run

* here, ``jobs`` at a time (one supervising thread each; ``jobs=1`` too: the worker process
  is what isolates a crash);
* on a Dask ``distributed`` cluster (``scheduler="tcp://…"``): each Dask task supervises its
  shard's worker processes on the Dask worker's machine, polls a ``distributed.Event`` to
  stop, reports progress through a ``distributed.Queue`` and returns its log's text.  The
  Dask workers must see the problem file (and any planner factory file) at the client's
  absolute path, and have this package installed; :func:`connect` checks the former.

SIGINT or SIGTERM stops after the runs in progress; a second signal stops at once.  Every
shard's log is rewritten after each run, so the database built at the end
(:func:`~asdtrrt_ompl.bench.database.build_database`, safe from a second signal) holds every
finished run.
"""

from __future__ import annotations

import contextlib
import os
import re
import signal
import sys
import threading
import time
import uuid
from collections.abc import Callable
from concurrent.futures import FIRST_COMPLETED, ThreadPoolExecutor, wait
from dataclasses import dataclass, field, replace
from pathlib import Path

from asdtrrt_ompl.bench.dask_scheduler import connect, wait_for_workers, worker_count
from asdtrrt_ompl.bench.database import build_database
from asdtrrt_ompl.bench.records import RunEvent
from asdtrrt_ompl.bench.spec import ExperimentSource, RunProtocol, ShardTask
from asdtrrt_ompl.bench.status_line import StatusLine
from asdtrrt_ompl.bench.supervisor import ShardResult, Watchdog, run_shard, shard_items
from asdtrrt_ompl.bench.worker import quiet_ompl
from asdtrrt_ompl.errors import CommandError
from asdtrrt_ompl.files import fit_name
from asdtrrt_ompl.planners.configs import PlannerConfig


@dataclass(frozen=True)
class Campaign:
    """What to run and where to write it.

    :func:`plan_shards` splits it into :class:`~asdtrrt_ompl.bench.spec.ShardTask` objects,
    each carrying the one :attr:`protocol` whole.

    Attributes
    ----------
    source : ExperimentSource
    experiments : tuple of str
        Experiment names (as the source names them).
    planners : tuple of PlannerConfig
    protocol : RunProtocol
        How every run runs (passed whole to every shard).
    out_dir : str
        ``logs/`` and ``benchmark.db`` go here.
    jobs : int
        Shards run at once (with a scheduler: shards per experiment).
    scheduler : str, optional
        Dask scheduler address.
    time_limits : tuple of (experiment, display name, limit)
        Per-planner limits overriding ``protocol.time_limit`` (``--equal-time``).
    log_prefix : str
        Prefix of the log file names (a phase or a resumed part).
    first_run : int
        Global index of the first run (a resumed campaign continues the numbering).
    missing : tuple of (experiment, ((run, planner index), ...))
        Runs of earlier parts that a stop left out, run before the new ones (``--resume``).
    watchdog : Watchdog
        When a run that ignores its time limit is killed.
    quiet : bool
        Keep OMPL's console output to warnings.
    """

    source: ExperimentSource
    experiments: tuple[str, ...]
    planners: tuple[PlannerConfig, ...]
    protocol: RunProtocol
    out_dir: str
    jobs: int = 1
    scheduler: str | None = None
    time_limits: tuple[tuple[str, str, float], ...] = ()
    log_prefix: str = ""
    first_run: int = 0
    missing: tuple[tuple[str, tuple[tuple[int, int], ...]], ...] = ()
    watchdog: Watchdog = Watchdog()
    quiet: bool = True


@dataclass
class CampaignResult:
    database: Path | None
    log_files: list[Path]
    results: list[ShardResult]
    stopped: bool
    failures: list[str] = field(default_factory=list)
    errors: list[tuple[str, str, bool]] = field(default_factory=list)


def _slug(name: str) -> str:
    """``name`` as a short part of a log file's name (a long one is cut, with a hash)."""
    return fit_name(re.sub(r"[^A-Za-z0-9_.-]+", "_", name).strip("_") or "experiment")


def plan_shards(c: Campaign) -> list[ShardTask]:
    """Split every experiment's runs into ``min(jobs, runs)`` contiguous shards."""
    tasks = []
    chunks = max(1, min(c.jobs, c.protocol.runs))
    logs = Path(os.path.abspath(c.out_dir)) / "logs"
    missing = dict(c.missing)
    for experiment in c.experiments:
        limits = tuple((p, t) for e, p, t in c.time_limits if e == experiment)
        if missing.get(experiment):
            tasks += _fill_shards(c, experiment, missing[experiment], limits, logs)
            continue
        if c.protocol.runs == 0:
            continue
        base, extra = divmod(c.protocol.runs, chunks)
        first = c.first_run
        for k in range(chunks):
            n = base + (1 if k < extra else 0)
            log = logs / f"{c.log_prefix}{_slug(experiment)}.s{k}.log"
            tasks.append(ShardTask(
                source=c.source, experiment=experiment, planners=c.planners,
                protocol=c.protocol, first_run=first, run_count=n, shard=k,
                log_path=str(log), time_limits=limits))
            first += n
    return tasks


def _fill_shards(c: Campaign, experiment: str, missing, limits, logs: Path) -> list[ShardTask]:
    """Shards of the runs a stop left out, then the new runs, split evenly over ``jobs``."""
    items = [*missing, *((run, i) for run in range(c.first_run, c.first_run + c.protocol.runs)
                         for i in range(len(c.planners)))]
    chunks = max(1, min(c.jobs, len(items)))
    base, extra = divmod(len(items), chunks)
    tasks, start = [], 0
    for k in range(chunks):
        chunk = tuple(items[start:start + base + (1 if k < extra else 0)])
        start += len(chunk)
        runs = sorted({run for run, _ in chunk})
        tasks.append(ShardTask(
            source=c.source, experiment=experiment, planners=c.planners, protocol=c.protocol,
            first_run=runs[0], run_count=len(runs), shard=k,
            log_path=str(logs / f"{c.log_prefix}{_slug(experiment)}.s{k}.log"),
            time_limits=limits, items=chunk))
    return tasks


class StopSignal:
    """SIGINT/SIGTERM → a stop request (:attr:`flag`); a second signal → stop at once
    (:attr:`now`, and KeyboardInterrupt in the main thread, held back inside
    :meth:`deferred`)."""

    def __init__(self):
        self.flag = threading.Event()
        self.now = threading.Event()
        self.signum: int | None = None
        self._previous: dict[int, object] = {}
        self._deferred = 0
        self._pending = False

    def __enter__(self):
        if threading.current_thread() is threading.main_thread():
            for sig in (signal.SIGINT, signal.SIGTERM):
                self._previous[sig] = signal.signal(sig, self._handle)
        return self

    def __exit__(self, *exc):
        for sig, handler in self._previous.items():
            signal.signal(sig, handler)
        self._previous.clear()
        return False

    def _handle(self, signum, frame):
        if self.flag.is_set():
            self.now.set()
            if self._deferred:
                self._pending = True
                return
            raise KeyboardInterrupt
        self.flag.set()
        self.signum = signum
        print(f"\n{signal.Signals(signum).name}: stopping after the run(s) in progress; "
              "finished runs are kept (signal again to stop now)", file=sys.stderr, flush=True)

    def request(self) -> None:
        """Request a stop programmatically (as a signal would)."""
        self.flag.set()

    @contextlib.contextmanager
    def deferred(self):
        """Hold a second signal's KeyboardInterrupt back until the block ends (writing the
        database must not be cut in the middle)."""
        self._deferred += 1
        try:
            yield
        finally:
            self._deferred -= 1
        if not self._deferred and self._pending:
            self._pending = False
            raise KeyboardInterrupt

    def exit_status(self) -> int:
        """128 + the first signal's number (130 for SIGINT, 143 for SIGTERM)."""
        return 128 + (self.signum or signal.SIGINT)


def run_campaign(c: Campaign, show_progress: bool = True, stop: StopSignal | None = None,
                 outputs=None, on_run: Callable[[RunEvent], None] | None = None
                 ) -> CampaignResult:
    """Run every shard of ``c``, then build ``out_dir/benchmark.db`` from the logs.

    Parameters
    ----------
    outputs : asdtrrt_ompl.outputs.safe_dir.OutputDir, optional
        Where every file written is claimed first (the command-line tools pass theirs).
        Without it, the logs of an earlier campaign at the same paths are overwritten.
    on_run : callable, optional
        Called with every :class:`RunEvent` (besides the progress display).
    """
    tasks = plan_shards(c)
    if not tasks:
        return CampaignResult(None, [], [], bool(stop and stop.flag.is_set()))
    claim = outputs.claim if outputs is not None else (lambda p: Path(p))
    for task in tasks:
        claim(task.log_path)
        claim(task.log_path + ".tmp")
    Path(tasks[0].log_path).parent.mkdir(parents=True, exist_ok=True)
    # The time budget: every run using its whole limit, one shard per worker at once (with
    # a scheduler how many run at once is not known here: one, the safe bound).
    items = [(t, i) for t in tasks for _, i in shard_items(t)]
    budget = sum(t.limit_for(t.planners[i].display_name) for t, i in items)
    parallel = 1 if c.scheduler else max(1, min(c.jobs, len(tasks)))
    progress = StatusLine(len(items), enabled=show_progress, budget_s=budget,
                          parallel=parallel)

    def report(event: RunEvent) -> None:
        progress.update(event)
        if on_run is not None:
            on_run(event)

    own = stop is None
    stop = stop or StopSignal()
    if own:
        stop.__enter__()
    try:
        if c.scheduler:
            results, failures = _run_dask(c, tasks, report, stop)
        else:
            results, failures = _run_local(c, tasks, report, stop)
    finally:
        if own:
            stop.__exit__(None, None, None)
        progress.close()
    for result, task in results:
        if c.scheduler and result.log_text:
            # Dask workers may not share our disk: write what they returned.
            Path(task.log_path).write_text(result.log_text, encoding="utf-8")
    failures += [f for r, _ in results for f in r.failures]
    errors = [e for r, _ in results for e in r.errors]
    files = [Path(t.log_path) for t in tasks if Path(t.log_path).exists()]
    db = None
    if files:
        with stop.deferred():
            db = build_database(Path(os.path.abspath(c.out_dir)) / "benchmark.db", files,
                                claim=claim)
    return CampaignResult(db, files, [r for r, _ in results], stop.flag.is_set(), failures,
                          errors)


def _run_local(c: Campaign, tasks: list[ShardTask], report, stop: StopSignal):
    results, failures = [], []
    with ThreadPoolExecutor(max_workers=max(1, min(c.jobs, len(tasks)))) as pool:
        futures = {pool.submit(run_shard, t, stop.flag.is_set, stop.now.is_set, report,
                               c.watchdog, c.quiet): t for t in tasks}
        pending = set(futures)
        while pending:
            try:
                done, pending = wait(pending, timeout=0.2, return_when=FIRST_COMPLETED)
            except KeyboardInterrupt:  # a second signal: the supervisors kill their workers
                stop.now.set()
                continue
            for f in done:
                _collect(f, futures[f], results, failures)
    if stop.now.is_set():
        failures.append("stopped at once: the runs in progress were lost")
    return results, failures


def _collect(future, task, results, failures):
    try:
        results.append((future.result(), task))
    except Exception as exc:  # noqa: BLE001 - a broken shard must not lose the others
        failures.append(f"{task.experiment} shard {task.shard}: {type(exc).__name__}: {exc}")


# -- Dask ---------------------------------------------------------------------------------
def _missing(paths: list[str]) -> list[str]:
    return [p for p in paths if not os.path.exists(p)]


def needed_paths(c: Campaign) -> list[str]:
    """Files the Dask workers must see at these absolute paths."""
    paths = []
    if c.source.argument and os.path.isabs(c.source.argument):
        paths.append(c.source.argument)
    for ref in [c.source.loader] + [p.factory for p in c.planners if p.factory]:
        module = ref.rpartition(":")[0]
        if module.endswith(".py"):
            paths.append(os.path.abspath(module))
    return sorted(set(paths))


def check_workers(client, paths: list[str]) -> None:
    """Raise :class:`CommandError` if a Dask worker cannot see one of ``paths``."""
    if not paths:
        return
    missing = {w: m for w, m in client.run(_missing, paths).items() if m}
    if missing:
        worker, files = next(iter(missing.items()))
        raise CommandError(f"Dask worker {worker} cannot read {files[0]}: the workers need "
                           "the problem (and planner factory files) at the same absolute path "
                           "as this machine (a shared file system or the same checkout there)")


def _dask_shard(task: ShardTask, tag: str, watchdog: Watchdog, quiet: bool) -> ShardResult:
    from distributed import Event, Queue

    if quiet:
        quiet_ompl()
    stop_event, kill_event = Event(f"bench-stop-{tag}"), Event(f"bench-kill-{tag}")
    events = Queue(f"bench-progress-{tag}")

    def report(event: RunEvent) -> None:
        events.put(event.__dict__)

    # The worker may not share the client's disk: log to a local temp file, return the text.
    return run_shard(replace(task, log_path=None), stop_event.is_set, kill_event.is_set,
                     report, watchdog, quiet)


def _run_dask(c: Campaign, tasks: list[ShardTask], report, stop: StopSignal):
    from distributed import Event, Queue

    tag = uuid.uuid4().hex[:10]
    results, failures = [], []
    with connect(c.scheduler, should_stop=stop.flag.is_set) as client:
        wait_for_workers(client, c.scheduler, should_stop=stop.flag.is_set)
        check_workers(client, needed_paths(c))
        stop_event = Event(f"bench-stop-{tag}", client=client)
        kill_event = Event(f"bench-kill-{tag}", client=client)
        events = Queue(f"bench-progress-{tag}", client=client)
        futures = {client.submit(_dask_shard, t, tag, c.watchdog, c.quiet, pure=False,
                                 key=f"bench-{tag}-{_slug(t.experiment)}-{t.shard}"): t
                   for t in tasks}
        remaining = set(futures)
        give_up = None
        while remaining:
            try:
                _drain_dask(events, report)
                for f in list(remaining):
                    if f.done():
                        remaining.discard(f)
                        _collect(f, futures[f], results, failures)
                if stop.flag.is_set() and not stop_event.is_set():
                    stop_event.set()
                    if give_up is None and not worker_count(client):
                        give_up = time.monotonic()  # nobody left to run or stop a shard
                if stop.now.is_set() and give_up is None:
                    kill_event.set()
                    give_up = time.monotonic() + 15.0  # time for the shards to return logs
                if give_up is not None and time.monotonic() > give_up:
                    client.cancel(list(remaining))
                    failures.append("stopped at once: Dask shards cancelled")
                    break
                if remaining:
                    time.sleep(0.2)
            except KeyboardInterrupt:
                stop.now.set()
        _drain_dask(events, report)
    return results, failures


def _drain_dask(events, report):
    while True:
        try:
            n = events.qsize()
        except Exception:  # noqa: BLE001 - the queue is gone with the cluster
            return
        if not n:
            return
        for item in events.get(batch=n):
            report(RunEvent(**item))


__all__ = ["Campaign", "CampaignResult", "ExperimentSource", "RunProtocol", "StopSignal",
           "check_workers", "connect", "needed_paths", "plan_shards", "quiet_ompl",
           "run_campaign"]
