"""One harness for ``asdtrrt`` and the scripts of ``benchmark/``: errors, signals, exit status.

Every command and script ends the same way:

* bad input is one line on stderr, ``PROG: error: TEXT`` (the first line of the error), with
  exit status 2; any other error of the package exits 1 (:func:`error_status`), and so does
  an output that could not be written (a full disk, a read-only place: one line naming the
  file, :func:`write_failed`);
* stdout and stderr never fail on a character the locale cannot encode (it is escaped,
  :func:`tolerant_streams`);
* a script whose campaign stops on Ctrl-C or SIGTERM after the runs in progress exits
  128 + N (:func:`run_stoppable`, with :class:`asdtrrt_ompl.bench.StopSignal`);
* it leaves through :func:`leave`: flush, then ``os._exit``, because nanobind reports
  "leaked instances" of OMPL objects at interpreter exit (noise, see
  ``docs/ompl-2.0.1-notes.md``); every file is written and closed by then.
"""

from __future__ import annotations

import os
import sys
import traceback
from collections.abc import Callable
from typing import NoReturn

from asdtrrt_ompl.errors import AsdtrrtError, PlannerError, ProblemError, UsageError
from asdtrrt_ompl.files import OutputWriteError, reason

#: Errors that mean bad input (a problem or planner file, a planner name, the command line):
#: exit status 2.  Every other error of the package (a failed segment, a command that could
#: not do its job) exits 1.
BAD_INPUT = (ProblemError, PlannerError, UsageError)
#: For scripts whose every error of the package is a refusal of their input (exit 2).
EVERY_ERROR = (AsdtrrtError,)


def one_line(exc: BaseException) -> str:
    """The first line of ``exc``'s message, or its type's name when it has none."""
    text = str(exc)
    return text.splitlines()[0] if text else type(exc).__name__


def error_status(exc: AsdtrrtError, prog: str | None, bad_input: tuple = BAD_INPUT, *,
                 whole: bool = False) -> int:
    """Print ``exc`` as ``PROG: error: TEXT`` (``error: TEXT`` without ``prog``; the whole
    message if ``whole``, else its first line); 2 if it is ``bad_input``, else 1."""
    text = str(exc) if whole else one_line(exc)
    print(f"{prog}: error: {text}" if prog else f"error: {text}", file=sys.stderr)
    if isinstance(exc, OutputWriteError):  # the job failed; the input was fine
        return 1
    return 2 if isinstance(exc, bad_input) else 1


def write_failed(exc: OSError, prog: str | None) -> int:
    """Print an ``OSError`` no writer turned into an :class:`OutputWriteError` as one line
    naming its file (``PROG: error: FILE: No space left on device``); exit status 1."""
    where = exc.filename if exc.filename is not None else type(exc).__name__
    text = f"{where}: {reason(exc)}"
    print(f"{prog}: error: {text}" if prog else f"error: {text}", file=sys.stderr)
    return 1


def tolerant_streams() -> None:
    """Make stdout and stderr escape what their encoding cannot show (``LC_ALL=C``: a
    ``\u2264`` in place of the character) instead of raising ``UnicodeEncodeError``."""
    for stream in (sys.stdout, sys.stderr):
        reconfigure = getattr(stream, "reconfigure", None)
        if reconfigure is not None:
            try:
                reconfigure(errors="backslashreplace")
            except (ValueError, OSError):
                pass  # a stream that cannot be reconfigured (closed, or not a text file)


def guarded(body: Callable[[], int], prog: str, bad_input: tuple = BAD_INPUT) -> int:
    """``body()``'s exit status; an error of the package becomes one line
    (:func:`error_status`)."""
    try:
        return body()
    except AsdtrrtError as exc:
        return error_status(exc, prog, bad_input)
    except OSError as exc:
        return write_failed(exc, prog)


def run_stoppable(body: Callable, prog: str, bad_input: tuple = BAD_INPUT, *,
                  stopped_note: str | None = None) -> int:
    """``body(stop)`` under a :class:`~asdtrrt_ompl.bench.StopSignal` ``stop``: the first
    SIGINT or SIGTERM asks it to stop after the runs in progress, a second stops at once
    (exit 128 + N, after the line ``PROG: STOPPED_NOTE`` if given); an error of the package
    becomes one line (:func:`error_status`)."""
    from asdtrrt_ompl.bench import StopSignal
    from asdtrrt_ompl.ompl_bridge.ompl_log import routed_ompl_log

    stop = StopSignal()
    try:
        with stop, routed_ompl_log():       # OMPL's messages as lines of ours
            return body(stop)
    except KeyboardInterrupt:
        if stopped_note:
            print(f"{prog}: {stopped_note}", file=sys.stderr)
        return stop.exit_status()
    except AsdtrrtError as exc:
        return error_status(exc, prog, bad_input)
    except OSError as exc:
        return write_failed(exc, prog)


def leave(status: int) -> NoReturn:
    """Flush stdout and stderr and end the process with ``status`` (module docstring)."""
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(status)


def leave_after(main: Callable[..., int | None], *args, **kwargs) -> NoReturn:
    """Run ``main(*args, **kwargs)`` and :func:`leave` with its status on every path: its
    own (0 for None), argparse's (0 for ``--help``, 2 for a bad command line), 130 for a
    Ctrl-C before any handler was in place, 1 with the traceback for a bug.  The streams
    are made :func:`tolerant_streams` first."""
    tolerant_streams()
    try:
        code = main(*args, **kwargs)
    except SystemExit as exc:
        code = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 2)
    except KeyboardInterrupt:
        code = 130
    except BaseException:  # noqa: BLE001 - a bug: show it, then still leave quietly
        traceback.print_exc()
        code = 1
    leave(0 if code is None else code)


__all__ = ["BAD_INPUT", "EVERY_ERROR", "error_status", "guarded", "leave", "leave_after",
           "one_line", "run_stoppable", "tolerant_streams", "write_failed"]
