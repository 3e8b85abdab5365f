"""A benchmark worker process: runs its share of a shard and streams the records back.

    python -m asdtrrt_ompl.bench.worker FD

The supervisor (:mod:`asdtrrt_ompl.bench.supervisor`) starts it, writes a pickled
:class:`WorkerJob` to its standard input and reads length-prefixed pickled messages from
file descriptor ``FD``: ``("settings", (planner index, settings))`` and
``("start", (run, planner index))`` before each run,
``("made", seed or None)`` once its planner is made, ``("record", (RunRecord, LogHeader |
None))`` after it, then ``("done", None)`` or
``("error", (class name, message, bad input?))``.  Instead of a :class:`WorkerJob` it may
get any picklable job with ``global_seed``, ``quiet`` and ``execute(emit, should_stop)``
(:func:`~asdtrrt_ompl.bench.supervisor.run_isolated`: work of the layers above, such as a
whole-task trial); what it emits comes back as ``("result", object)`` messages.  Any byte
on standard input, or its end (the supervisor is gone), asks the worker to stop after the
run in progress.  The process
ignores SIGINT (a terminal sends it to the whole process group; the supervisor decides),
fixes OMPL's global seed before anything draws from it, and leaves with ``os._exit`` so
nanobind's "leaked instances" report at interpreter exit never reaches the console.

Running each run in a worker process is what makes a native crash (a segfault in a stock
planner) cost only the run in progress: the supervisor sees the process die, records that
run as a crash and starts a new worker for the remaining runs.
"""

from __future__ import annotations

import os
import pickle
import signal
import struct
import sys
import threading
from dataclasses import dataclass

from asdtrrt_ompl.bench.spec import ShardTask

_LENGTH = struct.Struct("<Q")


@dataclass(frozen=True)
class WorkerJob:
    """What one worker process runs.

    Attributes
    ----------
    task : ShardTask
    items : tuple of (run, planner index)
        The runs still to do, in order.
    global_seed : int
        OMPL's global seed for this process (stock planners draw from it).
    quiet : bool
        Keep OMPL to warnings and errors.
    """

    task: ShardTask
    items: tuple[tuple[int, int], ...]
    global_seed: int
    quiet: bool = True


def frame(message: object) -> bytes:
    """One message as the worker writes it."""
    data = pickle.dumps(message, protocol=pickle.HIGHEST_PROTOCOL)
    return _LENGTH.pack(len(data)) + data


def unframe(buffer: bytearray) -> list:
    """Take every complete message off the front of ``buffer``."""
    out = []
    while len(buffer) >= _LENGTH.size:
        (n,) = _LENGTH.unpack_from(buffer)
        if len(buffer) < _LENGTH.size + n:
            break
        out.append(pickle.loads(bytes(buffer[_LENGTH.size:_LENGTH.size + n])))
        del buffer[:_LENGTH.size + n]
    return out


def quiet_ompl() -> None:
    """OMPL's Info lines (a dozen per run) would drown the progress display: warnings only."""
    import ompl.util as ou

    ou.setLogLevel(ou.LogLevel.LOG_WARN)


def _watch_stdin(stop: threading.Event) -> None:
    try:
        sys.stdin.buffer.read(1)
    except (OSError, ValueError):
        pass
    stop.set()


def main(argv: list[str]) -> int:
    """Run the job read from stdin, writing messages to file descriptor ``argv[0]``."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    out = os.fdopen(int(argv[0]), "wb", buffering=0)
    lock = threading.Lock()
    stop = threading.Event()

    def emit(kind: str, payload: object) -> None:
        try:
            with lock:
                out.write(frame((kind, payload)))
        except OSError:  # the supervisor is gone: nobody to run for
            stop.set()

    job: WorkerJob = pickle.load(sys.stdin.buffer)
    from asdtrrt_ompl.planners.seeding import seed_global_rng

    seed_global_rng(job.global_seed)  # before anything draws from OMPL's global RNG
    if job.quiet:
        quiet_ompl()
    threading.Thread(target=_watch_stdin, args=(stop,), daemon=True).start()
    code = 0
    from asdtrrt_ompl.ompl_bridge.ompl_log import routed_ompl_log

    routing = routed_ompl_log()             # OMPL's messages as lines of ours, on stderr
    routing.__enter__()
    try:
        from asdtrrt_ompl.bench.runner import run_items
        from asdtrrt_ompl.errors import PlannerError, ProblemError, UsageError

        bad_input = (PlannerError, ProblemError, UsageError)
        try:
            # (Not isinstance: run as ``-m``, this module is __main__, the job's class is
            # the imported module's.)
            if hasattr(job, "execute"):  # an isolated job (supervisor.run_isolated)
                job.execute(lambda result: emit("result", result), stop.is_set)
            else:
                run_items(job.task, list(job.items), job.global_seed, stop.is_set,
                          on_start=lambda run, index: emit("start", (run, index)),
                          on_record=lambda record, header: emit("record", (record, header)),
                          on_made=lambda seed: emit("made", seed),
                          on_settings=lambda index, common: emit("settings",
                                                                 (index, common)))
            emit("done", None)
        except Exception as exc:  # noqa: BLE001 - reported to the supervisor as one line
            text = str(exc).splitlines()[0] if str(exc) else ""
            emit("error", (type(exc).__name__, text, isinstance(exc, bad_input)))
            code = 1
    finally:
        routing.__exit__(None, None, None)  # (a with block would indent the whole job)
        sys.stdout.flush()
        sys.stderr.flush()
        out.close()
    return code


if __name__ == "__main__":
    try:
        status = main(sys.argv[1:])
    except BaseException:  # noqa: BLE001 - a broken job: say why, then leave quietly
        import traceback

        traceback.print_exc()
        status = 1
    sys.stderr.flush()
    os._exit(status)
