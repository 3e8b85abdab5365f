#!/usr/bin/env python
"""The whole task in every scene of a finished family campaign.

    python benchmark/family_task.py results/roadway-family --out DIR [--trials N] [--jobs J]

Reads the campaign directory's manifest (its planners, seed, time limit and clearance) and
its ``scenes/``, plans and retimes the whole installation task with every planner of the
whole-task table in every scene (``--trials`` per planner and scene, default 1; in
supervised worker processes, ``--jobs`` at once) and writes ``family_task.md`` (the
section ``benchmark/run.py`` adds when the family file's ``benchmark.task_trials`` is set),
``family_task_runs.csv`` and ``command.txt`` into ``--out`` (new or empty).  Ctrl-C stops
after the trials in progress and writes what finished.
"""

from __future__ import annotations

import argparse
import os
import shlex
import sys
from pathlib import Path

from asdtrrt_ompl.cli import argtypes
from asdtrrt_ompl.cli.harness import EVERY_ERROR, guarded, leave_after


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="benchmark/family_task.py",
                                 description=__doc__.splitlines()[0])
    ap.add_argument("campaign", help="a family campaign's output directory")
    ap.add_argument("--out", required=True, help="output directory (new or empty)")
    ap.add_argument("--trials", type=argtypes.positive_int, default=1,
                    help="trials per planner and scene (default 1)")
    ap.add_argument("--jobs", type=argtypes.positive_int, default=min(2, os.cpu_count() or 1),
                    help="worker processes at once (default: one per CPU, at most 2)")
    ap.add_argument("--quiet", action="store_true", help="no line per trial")
    args = ap.parse_args(argv)
    return guarded(lambda: _task(args, argv), "family_task.py", EVERY_ERROR)


def _task(args, argv) -> int:
    from asdtrrt_ompl.studies.family.task import task_again

    say = (lambda line: None) if args.quiet else (
        lambda line: print(f"family_task.py: {line}", file=sys.stderr))
    command = "python benchmark/family_task.py " + shlex.join(sys.argv[1:] if argv is None
                                                               else argv)
    print(task_again(Path(args.campaign), Path(args.out), args.trials, args.jobs, say,
                     command))
    return 0


if __name__ == "__main__":
    leave_after(main)
