#!/usr/bin/env python
"""Plots from any OMPL benchmark database: ``python benchmark/plot.py DB --out DIR``.

The command line of :mod:`asdtrrt_ompl.bench.plots`, which reads databases written by
``ompl_benchmark_statistics`` / ``ompl.tools.readBenchmarkLog`` (ours, C++ OMPL's, MoveIt's)
and draws, per experiment, box plots of time and path metrics, success bars and progress
curves.  Prints the files it wrote.
"""

from __future__ import annotations

import argparse
import sqlite3
import sys
from pathlib import Path

from asdtrrt_ompl.bench.plots import make_plots


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("db", help="OMPL benchmark database (.db)")
    parser.add_argument("--out", default=None, help="output directory (default: DB's dir/plots)")
    args = parser.parse_args(argv)
    out = args.out or str(Path(args.db).resolve().parent / "plots")
    try:
        files = make_plots(args.db, out)
    except (ValueError, sqlite3.DatabaseError) as exc:
        print(f"plot.py: error: {exc}", file=sys.stderr)
        return 2
    for f in files:
        print(f)
    return 0


if __name__ == "__main__":
    sys.exit(main())
