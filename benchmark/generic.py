#!/usr/bin/env python
"""AS-DTRRT in anyone's OMPL problem: the generic benchmark, through the campaign machinery.

    python benchmark/generic.py [--seed 1] [--runs 20] [--time 10] [--jobs 2]
        [--worlds circles2d=4,boxes4d=3,boxes7d=3] [--no-plane2d] [--no-approach]
        [--out results/generic] [--force]

Worlds: random 2-D circle worlds and random 4-D and 7-D box worlds
(:mod:`asdtrrt_ompl.task.generic_worlds`: a Python validity checker with a signed-distance
``clearance()``, OMPL's discrete motion validator, every planner's defaults; drawn from
``--seed``), plus the project's 2-D map (``problems/plane2d.yaml``) and the arm's approach
query (``roadway-approach`` of ``problems/roadway.yaml``) with their experiments' own
parameters.  Planners: AS-DTRRT (defaults: in the random worlds it guides itself by the
checker's clearance), RRTConnect, RRTConnect+simplify, BiTRRT+simplify and RRT* (to its
first solution); in the random worlds also ``ASDTRRT-noGuidance`` (no environment, the
same seeds as AS-DTRRT run by run), to show what the automatic guidance does.  Every
planner runs ``--runs`` times per world with seeds derived from ``--seed``, in worker
processes (:mod:`asdtrrt_ompl.bench`).

Writes into ``--out`` (new or empty; ``--force`` replaces this script's earlier outputs,
never other files; without ``--out``: ``results/generic`` of this repository, replacing its
own earlier outputs there): ``summary.md`` (the targets, fixed in advance, PASS or MISS; the
guidance comparison; every world's table — all from the database), ``benchmark.db``,
``logs/`` and ``command.txt``.  Ctrl-C or SIGTERM stops after the runs in progress; the
report is then made from the finished runs.
"""

from __future__ import annotations

import argparse
import shlex
import sys
from pathlib import Path

from asdtrrt_ompl.cli import argtypes
from asdtrrt_ompl.cli.harness import leave_after

ROOT = Path(__file__).resolve().parents[1]


def parse_args(argv):
    from asdtrrt_ompl.task.generic_worlds import DEFAULT_WORLDS

    ap = argparse.ArgumentParser(prog="benchmark/generic.py",
                                 description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=argtypes.seed, default=1,
                    help="world and campaign seed (default 1)")
    ap.add_argument("--runs", type=argtypes.run_count, default=20,
                    help="runs per planner and world (20)")
    ap.add_argument("--time", type=argtypes.seconds, default=10.0,
                    help="time limit per run [s] (10)")
    ap.add_argument("--jobs", type=argtypes.positive_int, default=2,
                    help="worker processes at once (2)")
    ap.add_argument("--worlds", default=DEFAULT_WORLDS,
                    help=f"random worlds per family (default {DEFAULT_WORLDS}; 0 leaves a "
                    "family out)")
    ap.add_argument("--no-plane2d", action="store_true", help="leave out the 2-D map")
    ap.add_argument("--no-approach", action="store_true", help="leave out the approach query")
    ap.add_argument("--out", default=None, help="output directory (default: results/generic)")
    ap.add_argument("--force", action="store_true", help="replace this script's earlier "
                    "outputs in --out (never other files)")
    return ap.parse_args(argv)


def main(argv=None) -> int:
    from asdtrrt_ompl.cli.harness import run_stoppable
    from asdtrrt_ompl.errors import UsageError
    from asdtrrt_ompl.studies.generic.run import GenericRequest, run_generic

    argv = sys.argv[1:] if argv is None else argv
    args = parse_args(argv)
    req = GenericRequest(
        seed=args.seed, runs=args.runs, time_limit=args.time, jobs=args.jobs,
        worlds=args.worlds,
        plane2d=None if args.no_plane2d else str(ROOT / "problems" / "plane2d.yaml"),
        roadway=None if args.no_approach else str(ROOT / "problems" / "roadway.yaml"),
        out=Path(args.out) if args.out else ROOT / "results" / "generic",
        force=args.force or not args.out,
        command="python benchmark/generic.py " + shlex.join(argv))
    return run_stoppable(lambda stop: run_generic(req, stop), "generic.py", (UsageError,))


if __name__ == "__main__":
    leave_after(main)
