"""Command line: ``python -m asdtrrt_ompl {check,workspace,export,plan} PROBLEM ...``.

Also installed as the console script ``asdtrrt``.  Bad input ends in one line on stderr
naming the file and the field, with exit status 2; a failed check or plan exits 1.
"""

from __future__ import annotations

import argparse
import sys

from asdtrrt_ompl.cli.check import check_command
from asdtrrt_ompl.cli.export import export_command
from asdtrrt_ompl.cli.plan import plan_command
from asdtrrt_ompl.cli.workspace import workspace_command
from asdtrrt_ompl.errors import AsdtrrtError, PlannerError, ProblemError, UsageError

#: Errors that mean bad input (a problem or planner file, a planner name, the command line):
#: exit status 2.  Every other error of the package (a failed segment, a command that could
#: not do its job) exits 1.
BAD_INPUT = (ProblemError, PlannerError, UsageError)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="asdtrrt", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("check", help="validate a problem and check its key poses")
    p.add_argument("problem")
    p.set_defaults(func=check_command)
    p = sub.add_parser("workspace", help="Monte Carlo workspace picture (paper Fig 5)")
    p.add_argument("problem")
    p.add_argument("--samples", type=int, default=10000)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", required=True)
    p.set_defaults(func=workspace_command)
    p = sub.add_parser("export", help="write robot.urdf, scene.json, scene_points.npy")
    p.add_argument("problem")
    p.add_argument("--out", required=True)
    p.set_defaults(func=export_command)
    p = sub.add_parser("plan", help="plan and retime the pipe-installation task")
    p.add_argument("problem")
    p.add_argument("--planner", default="ASDTRRT")
    p.add_argument("--retime", choices=("toppra", "quintic"), default="toppra")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--time", type=float, default=None,
                   help="planning time limit per segment [s] (default: the problem's)")
    p.add_argument("--out", required=True)
    p.set_defaults(func=plan_command)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Run one command; its exit status (2 for bad input, 1 for a failure, 0 for success)."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if getattr(args, "samples", 1) is not None and getattr(args, "samples", 1) < 1:
        parser.error("--samples must be at least 1")
    try:
        return args.func(args)
    except AsdtrrtError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2 if isinstance(exc, BAD_INPUT) else 1


def entry_point() -> None:
    """Console-script entry: run :func:`main` and exit with its status.

    nanobind reports "leaked instances" of OMPL objects at interpreter exit (noise, see
    ``docs/ompl-2.0.1-notes.md``); leaving with ``os._exit`` after flushing keeps a command's
    output to what it printed itself.
    """
    import os

    code = main()
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(code)


if __name__ == "__main__":
    entry_point()
