"""``asdtrrt bench PROBLEM`` (and ``benchmark/run.py PROBLEM``): the benchmark campaign.

    asdtrrt bench problems/roadway.yaml
    asdtrrt bench problems/plane2d.yaml --quick --planners ASDTRRT,RRTConnect
    asdtrrt bench problems/roadway.yaml --jobs 2 --seed 7 --out runs/roadway
    asdtrrt bench problems/roadway.yaml --resume --out runs/roadway --runs 10

Defaults come from the problem file's ``benchmark`` section (the paper's protocol); ``--quick``
uses its quick preset.  A roadway family file (``problems/roadway-family.yaml``) is drawn
first; its scenes go into ``scenes/`` of the output, every scene's transport and approach is
an experiment, and the family report (:mod:`asdtrrt_ompl.studies.family.followup`) leads
``summary.md``.  Writes ``logs/*.log`` (OMPL logs), ``benchmark.db`` (OMPL's log
reader: Planner Arena opens it), ``summary.csv``, ``summary.md`` (targets, failures and, for
the roadway, the whole-task table), ``task_runs.csv``, ``plots/*.png`` and ``command.txt``
into ``--out``; without it, into ``results/<problem>/`` (replacing this tool's earlier
outputs there, as ``--force`` does), or with ``--quick`` into a new scratch directory under
the system's temporary directory (printed).  A directory that is not empty is refused
unless ``--force`` (replace this tool's outputs there, never other files) or ``--resume``
(add runs to its campaign) is given; the rules are in
:mod:`asdtrrt_ompl.outputs.safe_dir`.

Runs execute in worker processes (one per shard, replaced after a crash), a fresh planner per
run: a planner that crashes its process costs that run (a CRASH row), one that overruns its
limit is killed and recorded as a timeout.  Ctrl-C or SIGTERM stops after the runs in
progress and keeps every finished run (exit 130 / 143); a second signal stops at once.
Bad input ends in one line ``<prog>: error: ...`` with exit status 2, a job that could not
be done with exit status 1.
"""

from __future__ import annotations

import argparse
import os
import shlex
import sys
from pathlib import Path

from asdtrrt_ompl.bench import JobRequest, run_job
from asdtrrt_ompl.bench.dask_scheduler import scheduler_address
from asdtrrt_ompl.cli import argtypes
from asdtrrt_ompl.cli.harness import leave_after, run_stoppable
from asdtrrt_ompl.errors import UsageError

#: The on/off options after --force/--resume, with their help texts.
SWITCHES = (
    ("--quick", "the problem's quick preset (CI)"),
    ("--equal-time", "optimizing planners get AS-DTRRT's median time; compare path quality"),
    ("--simplify", "let OMPL simplify solutions (adds its 'simplified ...' columns; the path "
     "metrics are then of the simplified path)"),
    ("--no-task", "skip the whole-task trials (a roadway problem's Table 3; a family's "
                  "whole task per scene)"),
    ("--no-plots", "skip plots/"),
    ("--quiet", "no progress display"),
    ("--verbose", "keep OMPL's Info messages"),
)


# -- the command line ---------------------------------------------------------------------
def add_arguments(p: argparse.ArgumentParser) -> None:
    """The options of ``benchmark/run.py`` and ``asdtrrt bench`` (one list for both)."""
    p.add_argument("problem", help="problem file (problems/roadway.yaml, problems/plane2d.yaml)")
    p.add_argument("--planners", type=argtypes.name_list,
                   help="comma-separated display names (default: every file in --planner-dir)")
    p.add_argument("--planner-dir", default=None, type=argtypes.directory,
                   help="directory of planner YAML files (default: the package's, also at "
                   "planners/)")
    p.add_argument("--runs", type=argtypes.run_count, help="runs per planner and experiment "
                   "(default: the problem's; with --resume: runs to add)")
    p.add_argument("--time", type=argtypes.seconds, help="time limit per run [s] (default: "
                   "the problem's)")
    p.add_argument("--seed", type=argtypes.seed, default=None,
                   help=f"campaign seed in 0..{argtypes.MAX_SEED} (default 0)")
    p.add_argument("--clearance", type=argtypes.millimetres, default=None, metavar="MM",
                   help="safety clearance [mm] every planner keeps, in place of the problem's "
                   "safety.clearance (roadway problems; 0: contact-freedom only, the paper's "
                   "setting)")
    p.add_argument("--jobs", type=argtypes.positive_int, default=DEFAULT_JOBS,
                   help="shards run at once, each in its own worker process (with "
                   f"--scheduler: shards per experiment; default {DEFAULT_JOBS}: one per "
                   "CPU, at most 2, so the same command shards alike on most machines)")
    p.add_argument("--scheduler", help="Dask distributed scheduler address (tcp://host:port); "
                   "its workers must see the problem at this machine's absolute path")
    p.add_argument("--robot-urdf", default=None, metavar="FILE.urdf",
                   help="roadway problems: replace the arm by this URDF arm (as on 'plan'; the "
                   "SRDF beside it disables collision pairs)")
    p.add_argument("--out", help="output directory (default: results/<problem>/; with --quick "
                   "a new scratch directory under the system's temporary directory)")
    mode = p.add_mutually_exclusive_group()
    mode.add_argument("--force", action="store_true",
                      help="write into a non-empty --out, replacing this tool's earlier "
                      "outputs there (never other files)")
    mode.add_argument("--resume", action="store_true",
                      help="add runs to the campaign in --out (same protocol; run numbers "
                      "continue; earlier runs are kept)")
    talk = p.add_mutually_exclusive_group()
    for flag, text in SWITCHES:
        (talk if flag in ("--quiet", "--verbose") else p).add_argument(
            flag, action="store_true", help=text)


def build_parser(prog: str = "run.py") -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog=prog, description="Benchmark planners on a problem with "
                                "OMPL (runs in worker processes: a crash costs one run).")
    add_arguments(p)
    return p


def command_line(prog: str, args: argparse.Namespace) -> str:
    """The command that reproduces ``args`` (what ``command.txt`` records)."""
    parts = [args.problem]
    for flag, value in (("--planners", args.planners), ("--planner-dir", args.planner_dir),
                        ("--runs", args.runs), ("--time", args.time), ("--seed", args.seed),
                        ("--clearance", args.clearance),
                        ("--scheduler", args.scheduler), ("--robot-urdf", args.robot_urdf),
                        ("--out", args.out)):
        if value is not None:
            parts += [flag, str(value)]
    if args.jobs != DEFAULT_JOBS:
        parts += ["--jobs", str(args.jobs)]
    for flag in ("force", "resume", "quick", "equal_time", "simplify", "no_task", "no_plots"):
        if getattr(args, flag):
            parts.append("--" + flag.replace("_", "-"))
    return f"{prog} {shlex.join(parts)}"


# -- entry points -------------------------------------------------------------------------
def main(argv: list[str] | None = None, prog: str = "run.py",
         default_root: str | Path | None = None) -> int:
    """Parse ``argv`` and run; the exit status (argparse's 2 for a bad command line)."""
    args = build_parser(prog).parse_args(sys.argv[1:] if argv is None else argv)
    return run(args, prog, f"python benchmark/{prog}" if prog.endswith(".py") else prog,
               default_root)


def bench_command(args: argparse.Namespace) -> int:
    """``asdtrrt bench`` (registered by :mod:`asdtrrt_ompl.cli.main`)."""
    return run(args, "asdtrrt bench", "asdtrrt bench", None)


def entry_point(argv: list[str] | None = None, prog: str = "run.py",
                default_root: str | Path | None = None) -> None:
    """Run :func:`main` and leave with its status on every path, flushed and without
    nanobind's noise (:func:`asdtrrt_ompl.cli.harness.leave_after`)."""
    leave_after(main, argv, prog, default_root)


def run(args: argparse.Namespace, prog: str, command_prog: str,
        default_root: str | Path | None) -> int:
    """Run the campaign of ``args``; every error of the package becomes one line."""
    return run_stoppable(lambda stop: _run(args, prog, command_prog, default_root, stop), prog,
                         stopped_note="stopped at once; finished runs are in the logs")


# -- the campaign -------------------------------------------------------------------------
#: ``--jobs`` by default: one worker per CPU, at most 2.  A stock planner's runs depend on
#: the sharding (each worker process has its own OMPL global seed), so a fixed default keeps
#: the same command's shards the same on most machines; 2 is what the targets are timed on.
DEFAULT_JOBS = min(2, os.cpu_count() or 1)


def local_job_limit() -> int:
    """Most shards run at once without a scheduler (each is a worker process)."""
    return 4 * (os.cpu_count() or 1)


def request_of(args: argparse.Namespace) -> JobRequest:
    """The parsed command line as a :class:`~asdtrrt_ompl.bench.JobRequest`: the protocol
    fields it sets (``--simplify`` only when given: off is the default, not a request)."""
    given = {"runs": args.runs, "time_limit": args.time, "seed": args.seed,
             "simplify": True if args.simplify else None, "clearance": args.clearance}
    return JobRequest(
        problem=Path(args.problem), planners=args.planners, planner_dir=args.planner_dir,
        protocol=tuple((k, v) for k, v in given.items() if v is not None), jobs=args.jobs,
        scheduler=args.scheduler, out=args.out, force=args.force, resume=args.resume,
        quick=args.quick, equal_time=args.equal_time, no_plots=args.no_plots,
        quiet=args.quiet, verbose=args.verbose,
        robot_urdf=None if args.robot_urdf is None else Path(args.robot_urdf))


def _run(args, prog: str, command_prog: str, default_root, stop) -> int:
    request = request_of(args)
    if not request.problem.is_file():
        raise UsageError(f"{request.problem}: file not found")
    if request.robot_urdf is not None and not request.robot_urdf.is_file():
        raise UsageError(f"--robot-urdf: file not found: {request.robot_urdf}")
    most = local_job_limit()
    if not request.scheduler and request.jobs > most:
        raise UsageError(f"--jobs {request.jobs}: at most {most} worker processes at once on "
                         "this machine (4 per CPU); use --scheduler for more")
    if request.scheduler:
        scheduler_address(request.scheduler)
    if request.resume and request.equal_time:
        raise UsageError("--resume cannot extend an --equal-time campaign (its peers' limits "
                         "come from the first phase's median); start a new one")
    from asdtrrt_ompl.studies.family.followup import FamilyReport
    from asdtrrt_ompl.studies.family.task import FamilyTask
    from asdtrrt_ompl.studies.whole_task.followup import WholeTask

    return run_job(request, command_line(command_prog, args), stop,
                   say=lambda line: print(f"{prog}: {line}", file=sys.stderr),
                   default_root=default_root,
                   follow_ups=(WholeTask(enabled=not args.no_task),
                               FamilyTask(enabled=not args.no_task),
                               FamilyReport(task=not args.no_task)))


__all__ = ["SWITCHES", "add_arguments", "bench_command", "build_parser", "command_line",
           "entry_point", "main", "request_of", "run"]
