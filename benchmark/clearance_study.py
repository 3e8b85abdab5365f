#!/usr/bin/env python
"""How do the planners degrade as the safety clearance grows? (eq (21)'s ε)

    python benchmark/clearance_study.py [--problem problems/roadway.yaml]
        [--clearance 0,25,50,100] [--planners A,B,...] [--experiment NAME[,NAME]]
        [--runs N] [--time T] [--seed S] [--jobs J] --out DIR [--force]

One benchmark campaign per clearance ε [mm] (:mod:`asdtrrt_ompl.studies.clearance.run`):
every planner (default: ASDTRRT, RRTConnect, RRTConnect+simplify, RRTConnect+cut,
BiTRRT+simplify, RRTstar) on the roadway experiments (default: ``roadway-transport``;
``--experiment all`` for every one) under the same protocol and seeds, keeping ε.  Writes
into --out ``summary.md``, ``summary.csv``, ``clearance.png``, ``command.txt`` and, per ε,
``eps-<ε>/`` (``benchmark.db``, ``logs/``).  A clearance the task's key poses or straight
lines cannot keep is refused before any run.

--out must be new or empty; ``--force`` replaces this tool's own earlier outputs there
(never another file).  Ctrl-C or SIGTERM stops after the runs in progress.
"""

from __future__ import annotations

import argparse
import shlex
import sys
from pathlib import Path

from asdtrrt_ompl.cli import argtypes
from asdtrrt_ompl.cli.harness import EVERY_ERROR, guarded, leave_after

ROOT = Path(__file__).resolve().parents[1]
PROG = "benchmark/clearance_study.py"


def parse_args(argv=None):
    from asdtrrt_ompl.studies.clearance.study import DEFAULT_CLEARANCES, MAIN_PLANNERS

    ap = argparse.ArgumentParser(prog=PROG, description=__doc__.splitlines()[0])
    ap.add_argument("--problem", default=str(ROOT / "problems" / "roadway.yaml"))
    ap.add_argument("--clearance", default=",".join(f"{c:g}" for c in DEFAULT_CLEARANCES),
                    help="comma-separated clearances [mm] (default: %(default)s)")
    ap.add_argument("--planners", type=argtypes.name_list, default=",".join(MAIN_PLANNERS),
                    help="comma-separated planner display names (default: %(default)s)")
    ap.add_argument("--experiment", default="roadway-transport",
                    help="comma-separated experiments, or 'all' (default: %(default)s)")
    ap.add_argument("--runs", type=argtypes.run_count, default=None,
                    help="runs per planner and clearance (default: the problem's)")
    ap.add_argument("--time", type=argtypes.seconds, default=None,
                    help="s per run (default: the problem's)")
    ap.add_argument("--seed", type=argtypes.seed, default=1, help="campaign seed (default 1)")
    ap.add_argument("--jobs", type=argtypes.positive_int, default=1,
                    help="shards at once (default 1)")
    ap.add_argument("--out", required=True, help="output directory (new or empty)")
    ap.add_argument("--force", action="store_true",
                    help="replace this tool's own earlier outputs in --out")
    return ap.parse_args(argv)


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    args = parse_args(argv)
    command = f"python {PROG} " + shlex.join(argv)
    return guarded(lambda: _study(args, command), "clearance_study.py", EVERY_ERROR)


def _study(args, command: str) -> int:
    from asdtrrt_ompl.studies.clearance.run import run_in
    from asdtrrt_ompl.studies.clearance.study import study_from_flags

    study = study_from_flags(args.problem, args.clearance, args.planners, args.experiment,
                             args.runs, args.time, args.seed, args.jobs, command)
    return run_in(study, Path(args.out), args.force)


if __name__ == "__main__":
    leave_after(main)
