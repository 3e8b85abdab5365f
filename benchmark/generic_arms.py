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
LAYOUT_FILES = ("summary.md", "benchmark.db", "command.txt")
LOADER = "asdtrrt_ompl.task.generic_arms:load_arms"


def parse_args(argv):
    ap = argparse.ArgumentParser(prog="benchmark/generic_arms.py",
                                 description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=argtypes.seed, default=1,
                    help="query and campaign seed (default 1)")
    ap.add_argument("--runs", type=argtypes.positive_int, default=5,
                    help="runs per planner and query (5)")
    ap.add_argument("--time", type=argtypes.positive_float, default=10.0,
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

    argv = sys.argv[1:] if argv is None else argv
    args = parse_args(argv)
    return run_stoppable(lambda stop: _run(args, argv, stop), "generic_arms.py", (UsageError,))


def _setup(args):
    """``(experiment source, experiment names, planners)``, every input checked."""
    from asdtrrt_ompl.bench import ExperimentSource, check_experiments, select_planners
    from asdtrrt_ompl.errors import CommandError, UsageError
    from asdtrrt_ompl.planners.configs import default_planner_dir, load_planner_configs
    from asdtrrt_ompl.task import arm_models
    from asdtrrt_ompl.task.arm_checker import CHECKERS
    from asdtrrt_ompl.task.arm_scenes import SCENES
    from asdtrrt_ompl.task.generic_arms import campaign_argument, load_arms, parse_names

    arms = parse_names(args.arms, list(arm_models.CATALOGUE), "--arms")
    scenes = parse_names(args.scenes, list(SCENES), "--scenes")
    checkers = parse_names(args.checkers, list(CHECKERS), "--checkers")
    planners = tuple(select_planners(load_planner_configs(default_planner_dir()),
                                     args.planners))
    share = arm_models.robot_data_share()
    if share is None:
        raise UsageError("example-robot-data (the UR5 and Panda files) is not installed; "
                         f"install the extra: {arm_models.INSTALL_HINT}")
    specs = [arm_models.catalogue_arm(a, share) for a in arms]
    try:
        argument = campaign_argument(specs, scenes, checkers, args.seed, args.queries)
    except (ValueError, RuntimeError) as exc:
        raise CommandError(f"cannot make the queries: {str(exc).splitlines()[0]}") from exc
    experiments = load_arms(argument)[1]
    check_experiments(experiments)  # a query that cannot be set up: before any file
    return (ExperimentSource(LOADER, argument), tuple(e.name for e in experiments),
            planners)


def _run(args, argv, stop) -> int:
    from asdtrrt_ompl.bench import quiet_ompl
    from asdtrrt_ompl.errors import AsdtrrtError
    from asdtrrt_ompl.outputs.safe_dir import Layout, OutputDir

    out = Path(args.out) if args.out else ROOT / "results" / "generic-arms"
    outputs = OutputDir(out, "generic_arms.py", Layout(files=LAYOUT_FILES, dirs=("logs",)),
                        "force" if args.force or not args.out else "new",
                        hint="give a new or empty directory, or --force to replace this "
                        "script's earlier outputs there").check()
    quiet_ompl()
    source, names, planners = _setup(args)
    outputs.open()
    try:
        print(f"generic_arms.py: writing into {out}/", file=sys.stderr)
        command = "python benchmark/generic_arms.py " + shlex.join(argv)
        outputs.write_text("command.txt", command + "\n")
        return _campaign(args, source, names, planners, outputs, command, stop)
    except AsdtrrtError:
        logs = out / "logs"
        if not (logs.is_dir() and any(p.stat().st_size for p in logs.glob("*.log"))):
            outputs.rollback()  # bad input found late: leave nothing behind
        raise
    finally:
        if outputs.locked:
            outputs.set_status("stopped" if stop.flag.is_set() else "complete")


def _campaign(args, source, names, planners, outputs, command, stop) -> int:
    from asdtrrt_ompl.bench import Campaign, RunProtocol, build_database, read_runs, run_campaign
    from asdtrrt_ompl.studies.generic_arms_report import summary_markdown
    from asdtrrt_ompl.task.arm_checker import AUDIT_FACTOR, RESOLUTION

    protocol = RunProtocol(runs=args.runs, time_limit=args.time, max_iterations=0,
                           seed=args.seed)
    result = run_campaign(Campaign(source=source, experiments=names, planners=planners,
                                   protocol=protocol, out_dir=str(outputs.root),
                                   jobs=args.jobs),
                          show_progress=True, stop=stop, outputs=outputs)
    if not result.log_files:
        print("generic_arms.py: no run finished; nothing written", file=sys.stderr)
        return stop.exit_status() if stop.flag.is_set() else 1
    with stop.deferred():
        db = build_database(outputs.claim("benchmark.db"), result.log_files,
                            claim=outputs.claim)
    note = (f"{args.runs} runs per planner and query, {args.time:g} s limit per run, "
            f"{args.jobs} worker process(es) on this machine; arms {args.arms}, scenes "
            f"{args.scenes}, {args.queries} queries per arm and scene, checkers "
            f"{args.checkers}; query and campaign seed {args.seed} (every run's seed derived "
            "from it); every planner with its defaults, to its first solution; OMPL's "
            f"discrete motion validator at validity resolution {RESOLUTION:g} of the extent; "
            f"every returned path audited at 1/{AUDIT_FACTOR} of the validator's longest "
            "valid segment. RRTConnect+simplify is RRTConnect followed by OMPL's "
            "PathSimplifier.simplify(path, 1 s) inside the timed solve. Ratios are of medians."
            + (" STOPPED EARLY: only finished runs are counted." if stop.flag.is_set()
               else ""))
    text = summary_markdown(read_runs(db), command, note)
    outputs.write_text("summary.md", text)
    print(text)
    return stop.exit_status() if stop.flag.is_set() else 0


if __name__ == "__main__":
    leave_after(main)
