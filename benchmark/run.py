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
import importlib.util
import os
import shlex
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent


class UsageError(Exception):
    """A bad command line; printed as one line."""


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
                   help="directory of planner YAML files (default: the package's, also at planners/)")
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


def _load_plot_module():
    spec = importlib.util.spec_from_file_location("benchmark_plot", HERE / "plot.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _select(configs, wanted: str | None):
    if not wanted:
        return configs
    names = [n.strip() for n in wanted.split(",") if n.strip()]
    by_name = {c.display_name: c for c in configs}
    unknown = [n for n in names if n not in by_name]
    if unknown:
        raise UsageError(f"unknown planner(s) {', '.join(unknown)}; configured planners: "
                         + ", ".join(sorted(by_name)))
    if len(set(names)) != len(names):
        raise UsageError(f"--planners lists a planner twice: {wanted}")
    return [by_name[n] for n in names]


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    args = parser().parse_args(argv)
    try:
        return _run(args, argv)
    except UsageError as exc:
        print(f"run.py: error: {exc}", file=sys.stderr)
        return 2


def _run(args, argv) -> int:
    from asdtrrt_ompl.errors import ProblemError

    problem = Path(args.problem)
    if not problem.is_file():
        raise UsageError(f"{problem}: file not found")
    if args.scheduler and "://" not in args.scheduler:
        raise UsageError(f"--scheduler {args.scheduler!r}: expected an address like "
                         "tcp://host:8786")
    from asdtrrt_ompl.bench.experiments import load_experiments, problem_kind
    from asdtrrt_ompl.errors import PlannerError
    from asdtrrt_ompl.planners.configs import default_planner_dir, load_planner_configs

    try:
        protocol, experiments = load_experiments(problem)
        configs = _select(load_planner_configs(args.planner_dir or default_planner_dir()),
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
    from asdtrrt_ompl.bench.spec import ExperimentSource, PlannerSpec
    from asdtrrt_ompl.bench.summary import (
        ASDTRRT,
        check_targets,
        planner_summary,
        successful,
        summary_markdown,
    )

    if not args.verbose:
        quiet_ompl()
    specs = tuple(PlannerSpec.from_config(c) for c in configs)
    base = Campaign(
        source=ExperimentSource(argument=str(problem.resolve())),
        experiments=tuple(e.name for e in experiments), planners=specs, runs=runs,
        time_limit=time_limit, max_iterations=protocol.max_iterations, seed=args.seed,
        out_dir=str(out), jobs=args.jobs, scheduler=args.scheduler, simplify=args.simplify)
    show = not args.quiet
    with StopSignal() as stop:
        if args.equal_time:
            result = _equal_time(base, specs, stop, show, ASDTRRT, successful, read_runs)
        else:
            result = run_campaign(base, show_progress=show, stop=stop)
        stopped = stop.flag.is_set()
        logs = result.log_files
        if result.database is None:
            print("run.py: no run finished; nothing written", file=sys.stderr)
            return 1
        db = build_database(out / "benchmark.db", logs)
        runs_df = read_runs(db)
        summary = planner_summary(runs_df)
        summary.to_csv(out / "summary.csv", index=False)
        task_md = ""
        if (problem_kind(problem) == "roadway" and not args.no_task and not args.equal_time
                and not stopped):
            task_md = _whole_task(problem, configs, runs, args.seed, time_limit, out, stop)
    md = [f"# Benchmark: {problem.name}", "", f"Command: `{command}`", "",
          f"Protocol: {'equal time' if args.equal_time else 'first solution'}; {runs} runs, "
          f"{time_limit:g} s per run, initial step {protocol.initial_step:g}, "
          f"max iterations {protocol.max_iterations}, seed {args.seed}, jobs {args.jobs}"
          + (f", scheduler {args.scheduler}" if args.scheduler else "")
          + (" — STOPPED EARLY: only finished runs are counted" if stopped else ""), "",
          "Statistics over successful (exact) runs; successes over all runs.", "",
          summary_markdown(summary), "", "## Targets (issue 3, never tuned)", "", "```",
          *check_targets(runs_df, equal_time=args.equal_time), "```"]
    if result.failures:
        md += ["", "## Failures", ""] + [f"- {f}" for f in result.failures]
    if task_md:
        md += ["", "## Whole task (paper Table 3 layout)", "", task_md]
    (out / "summary.md").write_text("\n".join(md) + "\n")
    if not args.no_plots:
        _load_plot_module().make_plots(db, out / "plots")
    print(f"wrote {out}/ (benchmark.db: {len(runs_df)} runs)", file=sys.stderr)
    return 130 if stopped else 0


def _equal_time(base, specs, stop, show, asdtrrt, successful, read_runs):
    """Phase 1: AS-DTRRT to its first solution; phase 2: peers, optimizing ones for
    AS-DTRRT's median time per experiment (full time, no cost threshold)."""
    from dataclasses import replace

    from asdtrrt_ompl.bench.campaign import CampaignResult, run_campaign

    ours = tuple(s for s in specs if s.display_name == asdtrrt)
    if not ours:
        raise UsageError(f"--equal-time needs the planner {asdtrrt} in --planners")
    peers = tuple(s for s in specs if s.display_name != asdtrrt)
    first = run_campaign(replace(base, planners=ours, log_prefix="asdtrrt-"),
                         show_progress=show, stop=stop)
    if first.database is None or stop.flag.is_set() or not peers:
        return first
    df = read_runs(first.database)
    df = df[successful(df)]
    limits = []
    for experiment in base.experiments:
        times = df.loc[df["experiment"] == experiment, "time"]
        if times.empty:
            print(f"run.py: {asdtrrt} never succeeded on {experiment}: peers keep "
                  f"{base.time_limit:g} s", file=sys.stderr)
            continue
        median = float(times.median())
        limits += [(experiment, s.display_name, median) for s in peers if s.optimizing]
    second = run_campaign(replace(base, planners=peers, first_solution=False,
                                  time_limits=tuple(limits), log_prefix="peers-"),
                          show_progress=show, stop=stop)
    return CampaignResult(second.database, first.log_files + second.log_files,
                          first.results + second.results, stop.flag.is_set(),
                          first.failures + second.failures)


def _whole_task(problem, configs, runs, seed, time_limit, out, stop) -> str:
    from asdtrrt_ompl.bench.summary import task_table
    from asdtrrt_ompl.bench.whole_task import run_whole_task

    try:
        table = run_whole_task(str(problem), configs, runs, seed, time_limit,
                               should_stop=stop.flag.is_set,
                               report=lambda line: print(line, file=sys.stderr))
    except ModuleNotFoundError as exc:
        if exc.name != "asdtrrt_ompl.task.plan":
            raise
        return "(not run: asdtrrt_ompl.task.plan does not exist yet)"
    table.to_csv(out / "task_runs.csv", index=False)
    return task_table(table) if len(table) else "(no whole-task trial finished)"


if __name__ == "__main__":
    status = main()
    # nanobind reports "leaked instances" of OMPL objects at interpreter exit (noise, see
    # NOTES-ompl.md); every file is written and closed by now, so leave without it.
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(status)
