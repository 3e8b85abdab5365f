#!/usr/bin/env python
"""AS-DTRRT in anyone's OMPL problem: the generic benchmark, through the campaign machinery.

    python benchmark/generic.py [--seed 1] [--runs 20] [--time 10] [--jobs 2]
        [--worlds circles2d=4,boxes4d=3,boxes7d=3] [--no-plane2d] [--no-approach]
        [--out results/generic] [--force]

Worlds: random 2-D circle worlds and random 4-D and 7-D box worlds
(:mod:`asdtrrt_ompl.task.generic_worlds`: a Python validity checker with a signed-distance
``clearance()``, OMPL's discrete motion validator, every planner's defaults; drawn from
``--seed``), plus the project's 2-D map (``problems/plane2d.yaml``) and the arm's approach
query (``roadway-approach`` of ``problems/roadway.yaml``) with their experiments' own
parameters.  Planners: AS-DTRRT (defaults: in the random worlds it guides itself by the
checker's clearance), RRTConnect, RRTConnect+simplify, BiTRRT+simplify and RRT* (to its
first solution); in the random worlds also ``ASDTRRT-noGuidance`` (no environment, the
same seeds as AS-DTRRT run by run), to show what the automatic guidance does.  Every
planner runs ``--runs`` times per world with seeds derived from ``--seed``, in worker
processes (:mod:`asdtrrt_ompl.bench`).

Writes into ``--out`` (new or empty; ``--force`` replaces this script's earlier outputs,
never other files; without ``--out``: ``results/generic`` of this repository, replacing its
own earlier outputs there): ``summary.md`` (the targets, fixed in advance, PASS or MISS; the
guidance comparison; every world's table — all from the database), ``benchmark.db``,
``logs/`` and ``command.txt``.  Ctrl-C or SIGTERM stops after the runs in progress; the
report is then made from the finished runs.
"""

from __future__ import annotations

import argparse
import shlex
import sys
from pathlib import Path

from asdtrrt_ompl.cli import argtypes
from asdtrrt_ompl.cli.harness import leave_after

ROOT = Path(__file__).resolve().parents[1]
PEERS = ("ASDTRRT", "RRTConnect", "RRTConnect+simplify", "BiTRRT+simplify", "RRTstar")
LAYOUT_FILES = ("summary.md", "benchmark.db", "command.txt")


def parse_args(argv):
    from asdtrrt_ompl.task.generic_worlds import DEFAULT_WORLDS

    ap = argparse.ArgumentParser(prog="benchmark/generic.py",
                                 description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=argtypes.seed, default=1,
                    help="world and campaign seed (default 1)")
    ap.add_argument("--runs", type=argtypes.positive_int, default=20,
                    help="runs per planner and world (20)")
    ap.add_argument("--time", type=argtypes.positive_float, default=10.0,
                    help="time limit per run [s] (10)")
    ap.add_argument("--jobs", type=argtypes.positive_int, default=2,
                    help="worker processes at once (2)")
    ap.add_argument("--worlds", default=DEFAULT_WORLDS,
                    help=f"random worlds per family (default {DEFAULT_WORLDS}; 0 leaves a "
                    "family out)")
    ap.add_argument("--no-plane2d", action="store_true", help="leave out the 2-D map")
    ap.add_argument("--no-approach", action="store_true", help="leave out the approach query")
    ap.add_argument("--out", default=None, help="output directory (default: results/generic)")
    ap.add_argument("--force", action="store_true", help="replace this script's earlier "
                    "outputs in --out (never other files)")
    return ap.parse_args(argv)


def main(argv=None) -> int:
    from asdtrrt_ompl.cli.harness import run_stoppable
    from asdtrrt_ompl.errors import UsageError

    argv = sys.argv[1:] if argv is None else argv
    args = parse_args(argv)
    return run_stoppable(lambda stop: _run(args, argv, stop), "generic.py", (UsageError,))


def _parts(args, worlds) -> list[tuple]:
    """``(experiment source, experiment names, planners)`` of each campaign to run: the
    random worlds with the unguided twin, the project's own queries without it."""
    from asdtrrt_ompl.bench import ExperimentSource, check_experiments, select_planners
    from asdtrrt_ompl.planners.configs import (
        PlannerConfig,
        default_planner_dir,
        load_planner_configs,
    )
    from asdtrrt_ompl.studies.generic_report import UNGUIDED
    from asdtrrt_ompl.task.generic_worlds import load_generic, loader_argument

    peers = tuple(select_planners(load_planner_configs(default_planner_dir()), PEERS))
    # paired with AS-DTRRT run by run: the same seeds, so the rows differ by the guidance
    unguided = PlannerConfig(UNGUIDED, "ASDTRRT", (("auto_environment", False),),
                             source="benchmark/generic.py", seed_group="ASDTRRT")
    loader = "asdtrrt_ompl.task.generic_worlds:load_generic"
    own = loader_argument(
        args.seed, {}, plane2d=None if args.no_plane2d else str(ROOT / "problems" /
                                                                 "plane2d.yaml"),
        roadway=None if args.no_approach else str(ROOT / "problems" / "roadway.yaml"))
    parts = []
    for argument, planners in ((loader_argument(args.seed, worlds) if worlds else None,
                                (*peers[:1], unguided, *peers[1:])), (own, peers)):
        experiments = load_generic(argument)[1] if argument else []
        if experiments:
            check_experiments(experiments)  # a query that cannot be set up: before any file
            parts.append((ExperimentSource(loader, argument),
                          tuple(e.name for e in experiments), planners))
    return parts


def _run(args, argv, stop) -> int:
    from asdtrrt_ompl.bench import quiet_ompl
    from asdtrrt_ompl.errors import AsdtrrtError, UsageError
    from asdtrrt_ompl.outputs.safe_dir import Layout, OutputDir
    from asdtrrt_ompl.task.generic_worlds import parse_world_counts

    worlds = parse_world_counts(args.worlds)
    if not worlds and args.no_plane2d and args.no_approach:
        raise UsageError("nothing to run: no worlds, --no-plane2d and --no-approach")
    out = Path(args.out) if args.out else ROOT / "results" / "generic"
    outputs = OutputDir(out, "generic.py", Layout(files=LAYOUT_FILES, dirs=("logs",)),
                        "force" if args.force or not args.out else "new",
                        hint="give a new or empty directory, or --force to replace this "
                        "script's earlier outputs there").check()
    quiet_ompl()
    parts = _parts(args, worlds)
    outputs.open()
    try:
        print(f"generic.py: writing into {out}/", file=sys.stderr)
        command = "python benchmark/generic.py " + shlex.join(argv)
        outputs.write_text("command.txt", command + "\n")
        return _campaigns(args, parts, outputs, command, stop)
    except AsdtrrtError:
        logs = out / "logs"
        if not (logs.is_dir() and any(p.stat().st_size for p in logs.glob("*.log"))):
            outputs.rollback()  # bad input found late: leave nothing behind
        raise
    finally:
        if outputs.locked:
            outputs.set_status("stopped" if stop.flag.is_set() else "complete")


def _campaigns(args, parts, outputs, command, stop) -> int:
    from asdtrrt_ompl.bench import Campaign, RunProtocol, build_database, read_runs, run_campaign
    from asdtrrt_ompl.studies.generic_report import summary_markdown

    protocol = RunProtocol(runs=args.runs, time_limit=args.time, max_iterations=0,
                           seed=args.seed)
    logs = []
    for source, names, planners in parts:
        if stop.flag.is_set():
            break
        result = run_campaign(Campaign(source=source, experiments=names, planners=planners,
                                       protocol=protocol, out_dir=str(outputs.root),
                                       jobs=args.jobs),
                              show_progress=True, stop=stop, outputs=outputs)
        logs += result.log_files
    if not logs:
        print("generic.py: no run finished; nothing written", file=sys.stderr)
        return stop.exit_status() if stop.flag.is_set() else 1
    with stop.deferred():
        db = build_database(outputs.claim("benchmark.db"), logs, claim=outputs.claim)
    note = (f"{args.runs} runs per planner and world, {args.time:g} s limit per run, "
            f"{args.jobs} worker process(es) on this machine; campaign and world seed "
            f"{args.seed} (every run's seed derived from it); every planner to its first "
            "solution; random worlds with every planner's defaults (OMPL's discrete motion "
            "validator, a Python checker whose clearance() is a signed distance), the 2-D map "
            "and the approach with their experiments' parameters. Ratios are of medians."
            + (" STOPPED EARLY: only finished runs are counted." if stop.flag.is_set()
               else ""))
    text = summary_markdown(read_runs(db), command, note)
    outputs.write_text("summary.md", text)
    print(text)
    return stop.exit_status() if stop.flag.is_set() else 0


if __name__ == "__main__":
    leave_after(main)
