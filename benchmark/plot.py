#!/usr/bin/env python
"""Plots from any OMPL benchmark database: ``python benchmark/plot.py DB --out DIR``.

The command line of :func:`asdtrrt_ompl.bench.make_plots`, which reads databases written by
``ompl_benchmark_statistics`` / ``ompl.tools.readBenchmarkLog`` (ours, C++ OMPL's, MoveIt's)
and draws, per experiment, box plots of time and path metrics, success bars and progress
curves.  Prints the files it wrote.  ``--out`` (default: the database's directory/plots)
must be new or empty, or, with ``--force``, hold nothing but plots this package drew (they
are replaced; any other file makes it refuse).  The rules are in
:mod:`asdtrrt_ompl.outputs.safe_dir`.
"""

from __future__ import annotations

import argparse
import sqlite3
from pathlib import Path

from asdtrrt_ompl.cli.harness import EVERY_ERROR, guarded, leave_after
from asdtrrt_ompl.errors import UsageError

TOOL = "asdtrrt plot"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="plot.py", description=__doc__.splitlines()[0])
    parser.add_argument("db", help="OMPL benchmark database (.db)")
    parser.add_argument("--out", default=None,
                        help="output directory (default: the database's directory/plots)")
    parser.add_argument("--force", action="store_true",
                        help="replace the plots this package drew in --out (never other "
                        "files)")
    args = parser.parse_args(argv)
    return guarded(lambda: _plot(args), "plot.py", EVERY_ERROR)


def _plot(args) -> int:
    from asdtrrt_ompl.bench import make_plots, read_database
    from asdtrrt_ompl.outputs.safe_dir import Layout, OutputDir

    out = args.out or str(Path(args.db).resolve().parent / "plots")
    try:
        read_database(args.db)  # a file that is not a database fails before anything is made
    except (ValueError, sqlite3.DatabaseError) as exc:
        raise UsageError(str(exc)) from None
    outputs = OutputDir(out, TOOL, Layout(exclusive=True), "force" if args.force else "new",
                        hint="give a new or empty directory, or --force to replace the "
                        "plots drawn there before").check()
    outputs.open()
    try:
        files = make_plots(args.db, out, claim=outputs.claim)
    except (ValueError, sqlite3.DatabaseError) as exc:
        raise UsageError(str(exc)) from None
    outputs.set_status("complete")
    for f in files:
        print(f)
    return 0


if __name__ == "__main__":
    leave_after(main)
