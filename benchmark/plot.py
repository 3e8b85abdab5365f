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
import os
import sqlite3
import sys
from pathlib import Path

from asdtrrt_ompl.errors import UsageError

TOOL = "asdtrrt plot"


def main(argv: list[str] | None = None) -> int:
    from asdtrrt_ompl.bench import make_plots, read_database
    from asdtrrt_ompl.outputs.safe_dir import Layout, OutputDir

    parser = argparse.ArgumentParser(prog="plot.py", description=__doc__.splitlines()[0])
    parser.add_argument("db", help="OMPL benchmark database (.db)")
    parser.add_argument("--out", default=None,
                        help="output directory (default: the database's directory/plots)")
    parser.add_argument("--force", action="store_true",
                        help="replace the plots this package drew in --out (never other "
                        "files)")
    args = parser.parse_args(argv)
    out = args.out or str(Path(args.db).resolve().parent / "plots")
    try:
        read_database(args.db)  # a file that is not a database fails before anything is made
        outputs = OutputDir(out, TOOL, Layout(exclusive=True),
                            "force" if args.force else "new",
                            hint="give a new or empty directory, or --force to replace the "
                            "plots drawn there before").check()
        outputs.open()
        files = make_plots(args.db, out, claim=outputs.claim)
        outputs.set_status("complete")
    except UsageError as exc:
        print(f"plot.py: error: {exc}", file=sys.stderr)
        return 2
    except (ValueError, sqlite3.DatabaseError) as exc:
        print(f"plot.py: error: {exc}", file=sys.stderr)
        return 2
    for f in files:
        print(f)
    return 0


if __name__ == "__main__":
    status = main()
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(status)  # without nanobind's "leaked instances" report (docs/ompl-2.0.1-notes.md)
