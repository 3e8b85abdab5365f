"""A study's output directory while its campaigns run: one way in and out for every study.

:func:`run_in_outputs` opens the directory and runs a study under a stop signal;
:func:`campaign_outputs` opens the checked :class:`~asdtrrt_ompl.outputs.safe_dir.OutputDir`,
and on the way out marks it ``complete`` or ``stopped`` (a stop was requested); bad input
found only after the directory was opened (an error of the package before any run wrote to
its log) rolls the directory back, so it leaves nothing behind.
"""

from __future__ import annotations

import contextlib
import sys
from collections.abc import Callable, Iterator
from pathlib import Path

from asdtrrt_ompl.errors import AsdtrrtError


@contextlib.contextmanager
def campaign_outputs(outputs, stop, prog: str, command: str, shown: Path) -> Iterator[None]:
    """Open ``outputs``, say where it writes (``PROG: writing into SHOWN/``, the directory
    as the user named it), record ``command`` in ``command.txt``; roll back or mark its
    status on the way out (module docstring).  ``stop`` is the run's
    :class:`~asdtrrt_ompl.bench.StopSignal`."""
    outputs.open()
    try:
        print(f"{prog}: writing into {shown}/", file=sys.stderr)
        outputs.write_text("command.txt", command + "\n")
        yield
    except AsdtrrtError:
        logs = outputs.root / "logs"
        if not (logs.is_dir() and any(p.stat().st_size for p in logs.glob("*.log"))):
            outputs.rollback()  # bad input found late: leave nothing behind
        raise
    finally:
        if outputs.locked:
            outputs.set_status("stopped" if stop.flag.is_set() else "complete")


def run_in_outputs(outputs, command: str, run: Callable) -> int:
    """Open ``outputs`` (its manifest records ``command``), run ``run(stop)`` under a
    :class:`~asdtrrt_ompl.bench.StopSignal` (the first signal asks it to stop after the
    runs in progress), mark the directory ``stopped`` or ``complete``; ``run``'s status."""
    from asdtrrt_ompl.bench import StopSignal

    outputs.open({"command": command})
    with StopSignal() as stop:
        status = run(stop)
    outputs.set_status("stopped" if stop.flag.is_set() else "complete")
    return status


def stop_status(stop) -> int:
    """The exit status of a study whose campaigns ended: 128 + N after a stop, else 0."""
    return stop.exit_status() if stop.flag.is_set() else 0


__all__ = ["campaign_outputs", "run_in_outputs", "stop_status"]
