#!/usr/bin/env python
"""Does a roadway scan of any size plan at a cost that does not grow with its point count?

    python benchmark/scan_scale.py [--problem problems/roadway.yaml]
        [--sizes 6e3,6e5,3e6,1e7,3e7] [--format npy|las|laz] [--seed S] [--keep-scans]
        --out DIR [--force]

For every size (:mod:`asdtrrt_ompl.studies.scan_scale.run`) a synthetic scan of the
roadway's surfaces, its rock bulge and clutter near the pipe's way is written in chunks to
a scratch directory and given to a copy of the problem as ``scene.point_cloud.file``; then
the load, ``asdtrrt check``, ``asdtrrt plan`` and the plan's least clearance to the raw
points are each measured in a process of their own (wall time, peak RSS, planner time,
``replay.html``'s size).  Writes into --out ``scan_scale.csv``, ``summary.md`` (the
targets, fixed in advance, each PASS or MISS), ``command.txt`` and ``logs/`` (every child's
output).  The scans are deleted at the end unless ``--keep-scans``.

--out must be new or empty; ``--force`` replaces this tool's own earlier outputs there
(never another file).  Ctrl-C or SIGTERM stops after the step in progress.
"""

from __future__ import annotations

import argparse
import shlex
import sys
from pathlib import Path

from asdtrrt_ompl.cli import argtypes
from asdtrrt_ompl.cli.harness import EVERY_ERROR, guarded, leave_after

ROOT = Path(__file__).resolve().parents[1]
PROG = "benchmark/scan_scale.py"


def parse_args(argv=None):
    from asdtrrt_ompl.studies.scan_scale.scans import FORMATS
    from asdtrrt_ompl.studies.scan_scale.study import DEFAULT_SIZES

    ap = argparse.ArgumentParser(prog=PROG, description=__doc__.splitlines()[0])
    ap.add_argument("--problem", default=str(ROOT / "problems" / "roadway.yaml"),
                    help="the roadway problem the scans are of (default: %(default)s)")
    ap.add_argument("--sizes", default=",".join(f"{s:.0e}".replace("e+0", "e")
                                                for s in DEFAULT_SIZES),
                    help="comma-separated scan sizes [points] (default: %(default)s)")
    ap.add_argument("--format", default="npy", choices=FORMATS,
                    help="scan file format (default: %(default)s)")
    ap.add_argument("--seed", type=argtypes.seed, default=1,
                    help="seed of the scans and the plans (default 1)")
    ap.add_argument("--keep-scans", action="store_true",
                    help="keep the scans and the plans' directories (named at the end)")
    ap.add_argument("--out", required=True, help="output directory (new or empty)")
    ap.add_argument("--force", action="store_true",
                    help="replace this tool's own earlier outputs in --out")
    return ap.parse_args(argv)


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    args = parse_args(argv)
    command = f"python {PROG} " + shlex.join(argv)
    return guarded(lambda: _study(args, command), "scan_scale.py", EVERY_ERROR)


def _study(args, command: str) -> int:
    from asdtrrt_ompl.studies.scan_scale.run import run_in
    from asdtrrt_ompl.studies.scan_scale.study import study_from_flags

    study = study_from_flags(args.problem, args.sizes, args.format, args.seed,
                             args.keep_scans, command)
    return run_in(study, Path(args.out), args.force)


if __name__ == "__main__":
    leave_after(main)
