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


def first_solution_campaign(outputs, stop, part: tuple, runs: int, time_limit: float,
                            seed: int, jobs: int):
    """Run one campaign into ``outputs``: ``part`` is ``(experiment source, experiment
    names, planners)``, every planner to its first solution (no iteration cap), ``runs``
    per planner and experiment, ``jobs`` worker processes; its
    :class:`~asdtrrt_ompl.bench.CampaignResult`."""
    from asdtrrt_ompl.bench import Campaign, RunProtocol, run_campaign

    source, names, planners = part
    protocol = RunProtocol(runs=runs, time_limit=time_limit, max_iterations=0, seed=seed)
    return run_campaign(Campaign(source=source, experiments=names, planners=planners,
                                 protocol=protocol, out_dir=str(outputs.root), jobs=jobs),
                        show_progress=True, stop=stop, outputs=outputs)


def campaign_database(outputs, logs: list, stop, prog: str) -> Path | None:
    """``benchmark.db`` in ``outputs`` from the finished runs' ``logs`` (written whole, a
    second signal held back meanwhile); None, after the line ``PROG: no run finished;
    nothing written``, when there are none."""
    from asdtrrt_ompl.bench import build_database

    if not logs:
        print(f"{prog}: no run finished; nothing written", file=sys.stderr)
        return None
    with stop.deferred():
        return build_database(outputs.claim("benchmark.db"), logs, claim=outputs.claim)


def no_run_status(stop) -> int:
    """The exit status of a study in which no run finished: 128 + N after a stop, else 1."""
    return stop.exit_status() if stop.flag.is_set() else 1


def stopped_note(stop) -> str:
    """What a report's note adds after a stop: that only finished runs are counted."""
    return " STOPPED EARLY: only finished runs are counted." if stop.flag.is_set() else ""


def report_campaign(outputs, logs: list, stop, prog: str, command: str, note: str,
                    summary_markdown: Callable) -> int:
    """``benchmark.db`` from the finished runs' ``logs`` (:func:`campaign_database`) and
    ``summary.md`` from it, ``summary_markdown(runs, command, note)`` (the note says when a
    stop left runs out), printed too; the study's exit status."""
    from asdtrrt_ompl.bench import read_runs

    db = campaign_database(outputs, logs, stop, prog)
    if db is None:
        return no_run_status(stop)
    text = summary_markdown(read_runs(db), command, note + stopped_note(stop))
    outputs.write_text("summary.md", text)
    print(text)
    return stop_status(stop)


def stop_status(stop) -> int:
    """The exit status of a study whose campaigns ended: 128 + N after a stop, else 0."""
    return stop.exit_status() if stop.flag.is_set() else 0


__all__ = ["campaign_database", "campaign_outputs", "first_solution_campaign",
           "no_run_status", "report_campaign", "run_in_outputs", "stop_status", "stopped_note"]
