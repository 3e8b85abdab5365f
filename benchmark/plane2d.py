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
from asdtrrt_ompl.errors import UsageError

ROOT = Path(__file__).resolve().parents[1]


def parse_args(argv=None):
    from asdtrrt_ompl.studies.plane2d_report import TABLE2_PLANNERS

    ap = argparse.ArgumentParser(prog="benchmark/plane2d.py",
                                 description=__doc__.splitlines()[0])
    ap.add_argument("--problem", default=str(ROOT / "problems" / "plane2d.yaml"),
                    help="the 2-D map (default: problems/plane2d.yaml)")
    ap.add_argument("--runs", type=argtypes.positive_int, default=None,
                    help="default: the problem's (50)")
    ap.add_argument("--time", type=argtypes.positive_float, default=None,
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

    argv = sys.argv[1:] if argv is None else argv
    args = parse_args(argv)
    return run_stoppable(lambda stop: _run(args, argv, stop), "plane2d.py", BAD_INPUT)


def _run(args, argv, stop) -> int:
    from dataclasses import replace

    from asdtrrt_ompl.bench import (
        Campaign,
        ExperimentSource,
        check_experiments,
        load_experiments,
        problem_kind,
        quiet_ompl,
        select_planners,
    )
    from asdtrrt_ompl.errors import AsdtrrtError, PlannerError, ProblemError
    from asdtrrt_ompl.outputs.safe_dir import Layout, OutputDir
    from asdtrrt_ompl.planners.configs import default_planner_dir, load_planner_configs
    from asdtrrt_ompl.problem.plane2d import load_plane2d

    problem_path = Path(args.problem)
    if not problem_path.is_file():
        raise UsageError(f"{problem_path}: file not found")
    try:
        if problem_kind(problem_path) != "plane2d":
            raise UsageError(f"{problem_path}: not a 2-D map (benchmark/run.py runs the others)")
        defaults, (experiment,) = load_experiments(problem_path)
        problem = load_plane2d(problem_path)
        packaged = load_planner_configs(default_planner_dir())
        configs = select_planners(packaged, args.planners)
    except (ProblemError, PlannerError) as exc:
        raise UsageError(str(exc).splitlines()[0]) from None
    names = [c.display_name for c in configs]
    protocol = replace(defaults.protocol, runs=args.runs or defaults.protocol.runs,
                       time_limit=args.time or defaults.protocol.time_limit, seed=args.seed)
    out = Path(args.out) if args.out else ROOT / "results" / "plane2d"
    layout = Layout(files=LAYOUT_FILES, dirs=("logs",))
    outputs = OutputDir(out, "plane2d.py", layout, "force" if args.force or not args.out
                        else "new", hint="give a new or empty directory, or --force to "
                        "replace this script's earlier outputs there").check()
    check_experiments([experiment])  # a query that cannot be set up: before any file
    outputs.open()
    try:
        print(f"plane2d.py: writing into {out}/", file=sys.stderr)
        command = "python benchmark/plane2d.py " + shlex.join(argv)
        outputs.write_text("command.txt", command + "\n")
        outputs.claim_all(["table.md", "table.csv", "targets.md", "trees.png"])
        quiet_ompl()
        base = Campaign(source=ExperimentSource(argument=str(problem_path.resolve())),
                        experiments=(experiment.name,), planners=tuple(configs),
                        protocol=protocol, out_dir=str(out))
        return _campaign(outputs, base, configs, names, experiment, problem,
                         defaults.initial_step, command, stop)
    except AsdtrrtError:
        logs = out / "logs"
        if not (logs.is_dir() and any(p.stat().st_size for p in logs.glob("*.log"))):
            outputs.rollback()  # bad input found late: leave nothing behind
        raise
    finally:
        if outputs.locked:
            outputs.set_status("stopped" if stop.flag.is_set() else "complete")


def _campaign(outputs, base, configs, names, experiment, problem, initial_step, command,
              stop) -> int:
    from dataclasses import replace

    from asdtrrt_ompl.bench import (
        build_database,
        equal_time_phase,
        median_times,
        read_runs,
        run_campaign,
    )
    from asdtrrt_ompl.studies.plane2d_report import (
        SAME_TIME,
        draw_trees,
        first_run_trees,
        plane2d_targets,
        table_lines,
        table_rows,
        write_targets,
    )
    from asdtrrt_ompl.studies.tables import write_tables

    out = outputs.root
    protocol = base.protocol
    result = run_campaign(base, show_progress=True, stop=stop, outputs=outputs)
    if result.database is None:
        print("plane2d.py: no run finished; nothing written", file=sys.stderr)
        return stop.exit_status() if stop.flag.is_set() else 1
    if "ASDTRRT" in names and "RRTstar" in names and not stop.flag.is_set():
        rrtstar = next(c for c in configs if c.display_name == "RRTstar")
        result = equal_time_phase(base, result, (replace(rrtstar, display_name=SAME_TIME),),
                                  stop, log_prefix="rrtstar-same-time-", outputs=outputs)
    stopped = stop.flag.is_set()
    # Each phase left its own benchmark.db; the report's database holds both phases.
    with stop.deferred():
        db = build_database(outputs.claim("plane2d.db"), result.log_files,
                            claim=outputs.claim)
    (out / "benchmark.db").unlink(missing_ok=True)  # written by this run's phases
    runs_df = read_runs(db)
    rows = table_rows(runs_df, [*names, SAME_TIME])
    same_time = median_times(db, [experiment.name]).get(experiment.name, float("nan"))
    note = (f"{protocol.runs} runs per planner, {protocol.time_limit:g} s limit, S0 = range = "
            f"{initial_step:g} mm, AS-DTRRT variants capped at "
            f"{protocol.max_iterations} iterations, campaign seed {protocol.seed} (each run's seed "
            "derived from it). Time = OMPL's solve time (post-processing included); path = the "
            "path each planner returned, raw paths and pipelines in separate tables. RRTstar "
            "stops at its "
            f"first solution; {SAME_TIME} optimises for AS-DTRRT's median time "
            f"({same_time:.4f} s)."
            + (" STOPPED EARLY: only finished runs are counted." if stopped else ""))
    write_tables(out, rows, command, note, table_lines(rows), empty_header="planner")
    for r in rows:
        print(f"{r['planner']:20s} mean {r['mean time s']:.4f} s  {r['mean path mm']:.2f} mm  "
              f"{r['successes']}/{r['runs']}  median {r['median time s']:.4f} s "
              f"{r['median path mm']:.2f} mm  nodes {r['median nodes']:.0f}")
    for line in write_targets(out, plane2d_targets(rows), command):
        print(line)
    captures = first_run_trees(experiment, configs, protocol, runs_df)
    if captures:
        draw_trees(out, problem, captures, rows, command)
    print(f"wrote {out}/ ({db.name}: {len(runs_df)} runs)", file=sys.stderr)
    return stop.exit_status() if stopped else 0


LAYOUT_FILES = ("table.md", "table.csv", "targets.md", "trees.png", "plane2d.db",
                "benchmark.db", "command.txt")


if __name__ == "__main__":
    leave_after(main)
