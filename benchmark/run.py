#!/usr/bin/env python
"""The main job: benchmark every configured planner on a problem with ``ompl.tools.Benchmark``.

    python benchmark/run.py problems/roadway.yaml
    python benchmark/run.py problems/plane2d.yaml --quick --planners ASDTRRT,RRTConnect
    python benchmark/run.py problems/roadway.yaml --jobs 2 --seed 7
    python benchmark/run.py problems/roadway.yaml --scheduler tcp://host:8786
    python benchmark/run.py problems/roadway.yaml --equal-time

Defaults come from the problem file's ``benchmark`` section (the paper's protocol); ``--quick``
uses its quick preset.  Writes into ``--out`` (default ``results/<problem>/``, with
``-equal-time`` appended under ``--equal-time``): ``logs/*.log`` (OMPL logs), ``benchmark.db``
(OMPL's log reader: Planner Arena opens it), ``summary.csv``, ``summary.md`` (with the
targets check and, for the roadway, the whole-task table), ``plots/*.png`` and
``command.txt``.  Ctrl-C or SIGTERM stops after the run in progress and keeps every finished
run; a second signal stops at once (finished runs are still in the logs).
"""

from __future__ import annotations

import argparse
import os
import shlex
import sys
from pathlib import Path

from asdtrrt_ompl.errors import UsageError

ROOT = Path(__file__).resolve().parent.parent


def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, got {value}")
    return value


def _seed(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be >= 0, got {value}")
    return value


def _positive_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not value > 0 or value != value or value == float("inf"):
        raise argparse.ArgumentTypeError(f"must be a positive finite number, got {text}")
    return value


def parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="benchmark/run.py",
                                description="Benchmark planners on a problem with OMPL.")
    p.add_argument("problem", help="problem file (problems/roadway.yaml, problems/plane2d.yaml)")
    p.add_argument("--planners", help="comma-separated display names (default: every file in "
                   "--planner-dir)")
    p.add_argument("--planner-dir", default=None,
                   help="directory of planner YAML files (default: the package's, also at "
                   "planners/)")
    p.add_argument("--runs", type=_positive_int, help="runs per planner and experiment")
    p.add_argument("--time", type=_positive_float, help="time limit per run [s]")
    p.add_argument("--seed", type=_seed, default=0, help="campaign seed (default 0)")
    p.add_argument("--jobs", type=_positive_int, default=1,
                   help="processes (with --scheduler: shards per experiment)")
    p.add_argument("--scheduler", help="Dask distributed scheduler address (tcp://host:port)")
    p.add_argument("--out", help="output directory (default: results/<problem>/)")
    p.add_argument("--quick", action="store_true", help="the problem's quick preset (CI)")
    p.add_argument("--equal-time", action="store_true",
                   help="optimizing planners get AS-DTRRT's median time; compare path quality")
    p.add_argument("--simplify", action="store_true",
                   help="let OMPL simplify solutions (adds its 'simplified ...' columns; the "
                   "path metrics are then of the simplified path)")
    p.add_argument("--no-task", action="store_true",
                   help="skip the whole-task table (roadway problems)")
    p.add_argument("--no-plots", action="store_true", help="skip plots/")
    p.add_argument("--quiet", action="store_true", help="no progress display")
    p.add_argument("--verbose", action="store_true", help="keep OMPL's Info messages")
    return p


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    args = parser().parse_args(argv)
    try:
        return _run(args, argv)
    except UsageError as exc:
        print(f"run.py: error: {exc}", file=sys.stderr)
        return 2


def _run(args, argv) -> int:
    problem = Path(args.problem)
    if not problem.is_file():
        raise UsageError(f"{problem}: file not found")
    if args.scheduler and "://" not in args.scheduler:
        raise UsageError(f"--scheduler {args.scheduler!r}: expected an address like "
                         "tcp://host:8786")
    from asdtrrt_ompl.bench.experiments import load_experiments, problem_kind
    from asdtrrt_ompl.bench.spec import select_planners
    from asdtrrt_ompl.errors import PlannerError, ProblemError
    from asdtrrt_ompl.planners.configs import default_planner_dir, load_planner_configs

    try:
        protocol, experiments = load_experiments(problem)
        configs = select_planners(load_planner_configs(args.planner_dir or default_planner_dir()),
                                  args.planners)
    except (ProblemError, PlannerError) as exc:
        raise UsageError(str(exc).splitlines()[0]) from None
    if args.quick:
        protocol = protocol.quick()
    runs = args.runs or protocol.runs
    time_limit = args.time or protocol.time_limit
    default_out = ROOT / "results" / (problem.stem + ("-equal-time" if args.equal_time else ""))
    out = Path(args.out) if args.out else default_out
    out.mkdir(parents=True, exist_ok=True)
    command = "python benchmark/run.py " + shlex.join(argv)
    (out / "command.txt").write_text(command + "\n")

    from asdtrrt_ompl.bench.campaign import Campaign, StopSignal, quiet_ompl, run_campaign
    from asdtrrt_ompl.bench.database import build_database, read_runs
    from asdtrrt_ompl.bench.equal_time import run_equal_time
    from asdtrrt_ompl.bench.plots import make_plots
    from asdtrrt_ompl.bench.report import CampaignInfo, summary_document, whole_task_markdown
    from asdtrrt_ompl.bench.spec import ExperimentSource
    from asdtrrt_ompl.bench.summary import planner_summary

    if not args.verbose:
        quiet_ompl()
    base = Campaign(
        source=ExperimentSource(argument=str(problem.resolve())),
        experiments=tuple(e.name for e in experiments), planners=tuple(configs), runs=runs,
        time_limit=time_limit, max_iterations=protocol.max_iterations, seed=args.seed,
        out_dir=str(out), jobs=args.jobs, scheduler=args.scheduler, simplify=args.simplify)
    show = not args.quiet
    with StopSignal() as stop:
        if args.equal_time:
            result = run_equal_time(base, stop, show,
                                    warn=lambda m: print(f"run.py: {m}", file=sys.stderr))
        else:
            result = run_campaign(base, show_progress=show, stop=stop)
        stopped = stop.flag.is_set()
        if result.database is None:
            print("run.py: no run finished; nothing written", file=sys.stderr)
            return 1
        db = build_database(out / "benchmark.db", result.log_files)
        runs_df = read_runs(db)
        summary = planner_summary(runs_df)
        summary.to_csv(out / "summary.csv", index=False)
        task_md = ""
        if (problem_kind(problem) == "roadway" and not args.no_task and not args.equal_time
                and not stopped):
            task_md = whole_task_markdown(problem, configs, runs, args.seed, time_limit, out,
                                          should_stop=stop.flag.is_set,
                                          report=lambda line: print(line, file=sys.stderr))
    info = CampaignInfo(problem_name=problem.name, command=command, equal_time=args.equal_time,
                        runs=runs, time_limit=time_limit, initial_step=protocol.initial_step,
                        max_iterations=protocol.max_iterations, seed=args.seed, jobs=args.jobs,
                        scheduler=args.scheduler, stopped=stopped)
    (out / "summary.md").write_text(summary_document(info, summary, runs_df, result.failures,
                                                     task_md))
    if not args.no_plots:
        make_plots(db, out / "plots")
    print(f"wrote {out}/ (benchmark.db: {len(runs_df)} runs)", file=sys.stderr)
    return 130 if stopped else 0


if __name__ == "__main__":
    status = main()
    # nanobind reports "leaked instances" of OMPL objects at interpreter exit (noise, see
    # docs/ompl-2.0.1-notes.md); every file is written and closed by now, so leave without it.
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(status)
