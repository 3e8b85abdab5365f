#!/usr/bin/env python
"""Table 2 of the paper (§3.1.3) on problems/plane2d.yaml, through the benchmark machinery.

    python benchmark/plane2d.py [--runs 50] [--time 20] [--seed 1] [--out results/plane2d]
                                [--problem problems/plane2d.yaml] [--planners A,B,...]

The planners (default: every packaged planner file: AS-DTRRT, its ablations, its raw search,
the stock planners and the pipelines) run as one campaign of :mod:`asdtrrt_ompl.bench`, as
``benchmark/run.py`` runs them, under the problem file's protocol: the paper's 50 runs,
20 s per run, S0 = 10 mm (AS-DTRRT's initial step and the stock planners' ``range``: "the
core parameters of the comparison algorithms are matched"), 5000 iterations at most
(AS-DTRRT's variants; OMPL's stock planners have only the time limit), every planner to
its first solution (RRT*'s cost threshold +inf, as the paper's RRT* stops at first
success).  With RRTstar and ASDTRRT among the planners, the equal-time phase follows: RRT*
optimising for AS-DTRRT's median time ("RRT* given the same time", ``RRTstar-sameTime``).
Every seed is derived from --seed (per run, as in ``benchmark/run.py``).  Writes into --out:

* ``table.md`` / ``table.csv`` — Table 2's columns (mean time, mean path length, successes
  out of the runs) plus medians, standard deviations and nodes;
* ``targets.md`` — the targets (fixed in advance, never tuned) as ratios, PASS or MISS;
* ``trees.png`` — both trees and the path of each AS-DTRRT variant's first run (as Fig 7/8),
  repeated in-process with the seed the campaign derived for that run;
* ``logs/*.log`` — OMPL's benchmark logs, and ``plane2d.db`` made from them (the
  ``ompl_benchmark_statistics`` format; Planner Arena and ``benchmark/plot.py`` read it);
* ``command.txt``.

``--out`` must be new or empty; ``--force`` replaces this script's earlier outputs there
(never other files), as a run without ``--out`` does in ``results/plane2d``
(:mod:`asdtrrt_ompl.outputs.safe_dir`).  Runs execute in worker processes (a planner's crash
costs that run).  Ctrl-C or SIGTERM stops after the run in progress; the report is then
made from the finished runs.
"""

from __future__ import annotations

import argparse
import shlex
import sys
from pathlib import Path

from asdtrrt_ompl.cli import argtypes
from asdtrrt_ompl.cli.harness import leave_after

ROOT = Path(__file__).resolve().parents[1]


def parse_args(argv=None):
    from asdtrrt_ompl.studies.plane2d.report import TABLE2_PLANNERS

    ap = argparse.ArgumentParser(prog="benchmark/plane2d.py",
                                 description=__doc__.splitlines()[0])
    ap.add_argument("--problem", default=str(ROOT / "problems" / "plane2d.yaml"),
                    help="the 2-D map (default: problems/plane2d.yaml)")
    ap.add_argument("--runs", type=argtypes.run_count, default=None,
                    help="default: the problem's (50)")
    ap.add_argument("--time", type=argtypes.seconds, default=None,
                    help="s per run; default: problem's")
    ap.add_argument("--seed", type=argtypes.seed, default=1, help="campaign seed (default 1)")
    ap.add_argument("--out", default=None, help="output directory (default: results/plane2d "
                    "of this repository, replacing this script's earlier outputs there)")
    ap.add_argument("--force", action="store_true", help="write into a non-empty --out, "
                    "replacing this script's earlier outputs there (never other files)")
    ap.add_argument("--planners", default=",".join(TABLE2_PLANNERS), type=argtypes.name_list,
                    help="comma-separated display names of packaged planner files "
                    f"(default: {','.join(TABLE2_PLANNERS)})")
    return ap.parse_args(argv)


def main(argv=None) -> int:
    from asdtrrt_ompl.cli.harness import BAD_INPUT, run_stoppable
    from asdtrrt_ompl.studies.plane2d.run import Plane2DRequest, run_plane2d

    argv = sys.argv[1:] if argv is None else argv
    args = parse_args(argv)
    req = Plane2DRequest(
        problem=Path(args.problem), runs=args.runs, time_limit=args.time, seed=args.seed,
        planners=args.planners,
        out=Path(args.out) if args.out else ROOT / "results" / "plane2d",
        force=args.force or not args.out,
        command="python benchmark/plane2d.py " + shlex.join(argv))
    return run_stoppable(lambda stop: run_plane2d(req, stop), "plane2d.py", BAD_INPUT)


if __name__ == "__main__":
    leave_after(main)
