#!/usr/bin/env python
"""AS-DTRRT on published arms, as a new OMPL user runs it: the generic-arms benchmark.

    python benchmark/generic_arms.py [--seed 1] [--runs 5] [--time 10] [--jobs 2]
        [--arms ur5,panda] [--scenes table,bookshelf,cage] [--queries 3]
        [--checkers isvalid,clearance] [--planners ASDTRRT,RRTConnect,RRTConnect+simplify]
        [--out results/generic-arms] [--force]

Arms: example-robot-data's UR5 (6 joints) and Panda (7 arm joints, fingers locked), from
the optional extra (``pip install -e '.[arms]'``; without it this script says so in one
line and exits 2).  Scenes: a table, a bookshelf and a cage of boxes sized by the arm's
reach, each with ``--queries`` seeded queries (start and goal with the end effector in
the scene's target regions, not directly connectable).  The user's checker in two
variants (``isvalid``: ``isValid`` only; ``clearance``: also ``clearance()``, the minimum
signed distance over every pair), OMPL's discrete motion validator at validity resolution
0.005 of the extent, every planner's defaults (:mod:`asdtrrt_ompl.task.generic_arms`).
Every returned path is audited at ten times the validator's density.  Every planner runs
``--runs`` times per query with seeds derived from ``--seed``, in worker processes
(:mod:`asdtrrt_ompl.bench`).

Writes into ``--out`` (new or empty; ``--force`` replaces this script's earlier outputs,
never other files; without ``--out``: ``results/generic-arms`` of this repository,
replacing its own earlier outputs there): ``summary.md`` (the targets, fixed in advance,
PASS or MISS; checks per run; every arm, scene and checker's table — all from the
database), ``benchmark.db``, ``logs/`` and ``command.txt``.  Ctrl-C or SIGTERM stops after
the runs in progress; the report is then made from the finished runs.
"""

from __future__ import annotations

import argparse
import shlex
import sys
from pathlib import Path

from asdtrrt_ompl.cli import argtypes
from asdtrrt_ompl.cli.harness import leave_after

ROOT = Path(__file__).resolve().parents[1]
PLANNERS = "ASDTRRT,RRTConnect,RRTConnect+simplify"


def parse_args(argv):
    ap = argparse.ArgumentParser(prog="benchmark/generic_arms.py",
                                 description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=argtypes.seed, default=1,
                    help="query and campaign seed (default 1)")
    ap.add_argument("--runs", type=argtypes.run_count, default=5,
                    help="runs per planner and query (5)")
    ap.add_argument("--time", type=argtypes.seconds, default=10.0,
                    help="time limit per run [s] (10)")
    ap.add_argument("--jobs", type=argtypes.positive_int, default=2,
                    help="worker processes at once (2)")
    ap.add_argument("--arms", type=argtypes.name_list, default="ur5,panda",
                    help="arms (default ur5,panda)")
    ap.add_argument("--scenes", type=argtypes.name_list, default="table,bookshelf,cage",
                    help="scenes (default table,bookshelf,cage)")
    ap.add_argument("--queries", type=argtypes.positive_int, default=3,
                    help="queries per arm and scene (3)")
    ap.add_argument("--checkers", type=argtypes.name_list, default="isvalid,clearance",
                    help="checker variants (default isvalid,clearance)")
    ap.add_argument("--planners", type=argtypes.name_list, default=PLANNERS,
                    help=f"planner display names from the planner files (default {PLANNERS})")
    ap.add_argument("--out", default=None, help="output directory (default: "
                    "results/generic-arms)")
    ap.add_argument("--force", action="store_true", help="replace this script's earlier "
                    "outputs in --out (never other files)")
    return ap.parse_args(argv)


def main(argv=None) -> int:
    from asdtrrt_ompl.cli.harness import run_stoppable
    from asdtrrt_ompl.errors import UsageError
    from asdtrrt_ompl.studies.generic_arms.run import ArmsRequest, run_arms

    argv = sys.argv[1:] if argv is None else argv
    args = parse_args(argv)
    req = ArmsRequest(
        seed=args.seed, runs=args.runs, time_limit=args.time, jobs=args.jobs, arms=args.arms,
        scenes=args.scenes, queries=args.queries, checkers=args.checkers,
        planners=args.planners, out=Path(args.out) if args.out else ROOT / "results" /
        "generic-arms", force=args.force or not args.out,
        command="python benchmark/generic_arms.py " + shlex.join(argv))
    return run_stoppable(lambda stop: run_arms(req, stop), "generic_arms.py", (UsageError,))


if __name__ == "__main__":
    leave_after(main)
