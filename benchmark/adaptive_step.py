#!/usr/bin/env python
"""Does AS-DTRRT's adaptive step act? The paper's Fig 7 claim tested, and its Fig 9 chart.

    python benchmark/adaptive_step.py [--problem problems/plane2d.yaml] [--experiment NAME]
                                      [--runs N] [--time T] [--seed S] [--jobs J]
                                      [--fig-run R] --out DIR [--force]
    python benchmark/adaptive_step.py --trend DB [--experiment NAME] [--planners A,B,...]
                                      --out DIR [--force]

The study (:mod:`asdtrrt_ompl.studies.adaptive_step.variants`): AS-DTRRT with APF guidance and the
shrink-retry on, under five step settings — fixed S0; eq (12) as printed and in the prose's
form, each with the query-scaled alpha and with the paper's literal alpha (0.8 per mm,
converted to the state units) — each with the raw path and with the corner cutting
(``+cut``), as one benchmark campaign with paired seeds, under the problem's protocol
(the 2-D map: Table 2's 50 runs, 20 s, S0 = 10 mm; a roadway problem: its
``roadway-transport`` experiment, 10 runs).  Writes into --out: ``table.md`` /
``table.csv``, ``steps.png`` (step histograms per variant), ``findings.md`` (generated from
the numbers), ``fig7_trees.png`` (2-D map only: one run of fixed vs adaptive step, both
trees, raw and cut path), ``benchmark.db`` and ``logs/``, ``command.txt``.

``--trend DB`` draws the paper's Fig 9 analogue (time, path and successes across the
planners, raw-path planners and pipelines apart) of every experiment of any benchmark
database, or of ``--experiment``, to ``DIR/trend_<experiment>.png``.

--out must be new or empty; ``--force`` replaces this tool's own earlier outputs there
(never another file).  Ctrl-C or SIGTERM stops after the runs in progress; the tables are
then made from the finished runs.
"""

from __future__ import annotations

import argparse
import math
import shlex
import sys
from pathlib import Path

from asdtrrt_ompl.cli import argtypes
from asdtrrt_ompl.cli.harness import EVERY_ERROR, guarded, leave_after
from asdtrrt_ompl.errors import UsageError

ROOT = Path(__file__).resolve().parents[1]
PROG = "benchmark/adaptive_step.py"


def parse_args(argv=None):
    ap = argparse.ArgumentParser(prog=PROG, description=__doc__.splitlines()[0])
    ap.add_argument("--problem", default=str(ROOT / "problems" / "plane2d.yaml"))
    ap.add_argument("--experiment", default=None,
                    help="experiment to study (default: the 2-D map's one; roadway-transport)"
                    "; with --trend: the experiment to draw (default: every one)")
    ap.add_argument("--runs", type=argtypes.run_count, default=None,
                    help="default: the problem's")
    ap.add_argument("--time", type=argtypes.seconds, default=None,
                    help="s per run; default: problem's")
    ap.add_argument("--seed", type=argtypes.seed, default=1, help="campaign seed (default 1)")
    ap.add_argument("--jobs", type=argtypes.positive_int, default=1,
                    help="worker processes (default 1)")
    ap.add_argument("--fig-run", type=argtypes.nonnegative_int, default=0,
                    help="run drawn in fig7_trees.png")
    ap.add_argument("--out", required=True, help="output directory (new or empty)")
    ap.add_argument("--force", action="store_true",
                    help="replace this tool's own earlier outputs in --out")
    ap.add_argument("--trend", metavar="DB", default=None,
                    help="draw the Fig 9 trend chart of this benchmark database instead")
    ap.add_argument("--planners", default=None, type=argtypes.name_list,
                    help="with --trend: comma-separated planners, in this order")
    return ap.parse_args(argv)


def _check(args) -> None:
    if args.runs is not None and args.runs < 1:
        raise UsageError(f"--runs must be at least 1, got {args.runs}")
    if args.time is not None and not (0 < args.time < math.inf):
        raise UsageError(f"--time must be a positive finite number, got {args.time}")
    if args.seed < 0:
        raise UsageError(f"--seed must be >= 0, got {args.seed}")
    if args.jobs < 1:
        raise UsageError(f"--jobs must be at least 1, got {args.jobs}")
    if args.fig_run < 0:
        raise UsageError(f"--fig-run must be >= 0, got {args.fig_run}")


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    args = parse_args(argv)
    command = f"python {PROG} " + shlex.join(argv)
    return guarded(lambda: _run(args, command), "adaptive_step.py", EVERY_ERROR)


def _run(args, command: str) -> int:
    _check(args)
    return _study(args, command) if args.trend is None else _trend(args, command)


def _study(args, command: str) -> int:
    from asdtrrt_ompl.studies.adaptive_step.run import StudyRequest, run_in

    req = StudyRequest(problem=Path(args.problem), experiment=args.experiment, runs=args.runs,
                       time_limit=args.time, seed=args.seed, jobs=args.jobs,
                       fig_run=args.fig_run, command=command)
    return run_in(req, Path(args.out), args.force, PROG)


def _trend(args, command: str) -> int:
    from asdtrrt_ompl.studies.trend.run import draw_trends

    return draw_trends(Path(args.trend), args.experiment, args.planners, Path(args.out),
                       args.force, PROG, command)


if __name__ == "__main__":
    leave_after(main)
