#!/usr/bin/env python
"""BiTRRT vs RRTConnect on a 6-D box problem, through the benchmark machinery.

    python benchmark/bitrrt_vs_rrtconnect.py [--runs 20] [--time 10] [--seed 1]
        [--out results/bitrrt] [--force]

Both planners come from :func:`asdtrrt_ompl.make_planner` with OMPL's default parameters, so
"BiTRRT" is whichever implementation the registry hands out (the database records which).
The problem is :mod:`asdtrrt_ompl.task.boxes6d` (scene seed = ``--seed``); the campaign
(worker processes, a fresh planner per run, per-run seeds derived from ``--seed``) is
:mod:`asdtrrt_ompl.bench`'s, as for ``benchmark/run.py``.  Writes ``comparison.md`` (the
command first), ``benchmark.db``, ``logs/`` and ``command.txt`` into ``--out`` (new or
empty; ``--force`` replaces this script's earlier outputs there, never other files).
"""

from __future__ import annotations

import argparse
import shlex
import sys
from pathlib import Path

from asdtrrt_ompl.cli import argtypes
from asdtrrt_ompl.cli.harness import leave_after

ROOT = Path(__file__).resolve().parents[1]
PLANNERS = ("BiTRRT", "RRTConnect")


def parse_args(argv):
    ap = argparse.ArgumentParser(prog="benchmark/bitrrt_vs_rrtconnect.py",
                                 description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=argtypes.run_count, default=20,
                    help="runs per planner (default 20)")
    ap.add_argument("--time", type=argtypes.seconds, default=10.0,
                    help="time limit per run [s]")
    ap.add_argument("--seed", type=argtypes.seed, default=1,
                    help="scene and campaign seed (default 1)")
    ap.add_argument("--out", default=str(ROOT / "results" / "bitrrt"),
                    help="output directory (default: results/bitrrt)")
    ap.add_argument("--force", action="store_true",
                    help="replace this script's earlier outputs in --out (never other files)")
    return ap.parse_args(argv)


def main(argv=None) -> int:
    from asdtrrt_ompl.cli.harness import run_stoppable
    from asdtrrt_ompl.errors import UsageError

    argv = sys.argv[1:] if argv is None else argv
    args = parse_args(argv)
    return run_stoppable(lambda stop: _run(args, argv, stop), "bitrrt_vs_rrtconnect.py",
                         (UsageError,))


def _run(args, argv, stop) -> int:
    from asdtrrt_ompl.bench import (
        Campaign,
        ExperimentSource,
        RunProtocol,
        markdown_table,
        planner_summary,
        quiet_ompl,
        read_runs,
        run_campaign,
    )
    from asdtrrt_ompl.errors import UsageError
    from asdtrrt_ompl.outputs.safe_dir import Layout, OutputDir
    from asdtrrt_ompl.planners.configs import PlannerConfig
    from asdtrrt_ompl.task.boxes6d import GOAL, NAME, START

    if args.runs < 1 or not 0 < args.time < float("inf") or args.seed < 0:
        raise UsageError("--runs must be >= 1, --time positive and finite, --seed >= 0")
    outputs = OutputDir(args.out, "bitrrt_vs_rrtconnect.py",
                        Layout(files=("comparison.md", "benchmark.db", "command.txt"),
                               dirs=("logs",)),
                        "force" if args.force else "new",
                        hint="give a new or empty directory, or --force").check()
    outputs.open()
    command = "python benchmark/bitrrt_vs_rrtconnect.py " + shlex.join(argv)
    outputs.write_text("command.txt", command + "\n")
    quiet_ompl()
    campaign = Campaign(
        source=ExperimentSource("asdtrrt_ompl.task.boxes6d:load_boxes6d", str(args.seed)),
        experiments=(NAME,), planners=tuple(PlannerConfig(n, n) for n in PLANNERS),
        protocol=RunProtocol(runs=args.runs, time_limit=args.time, max_iterations=0,
                             seed=args.seed),
        out_dir=str(outputs.root))
    try:
        result = run_campaign(campaign, show_progress=True, stop=stop, outputs=outputs)
        if result.database is None:
            print("bitrrt_vs_rrtconnect.py: no run finished", file=sys.stderr)
            return 1
        runs = read_runs(result.database)
        summary = planner_summary(runs)
        rows = []
        for _, r in summary.iterrows():
            rows.append([r["planner"], f"{r['successes']}/{r['runs']}",
                         f"{r['time s median']:.4f}",
                         f"{r['time s mean']:.4f} ± {r['time s std']:.4f}",
                         f"{r['path length median']:.4f}",
                         f"{r['path length mean']:.3f} ± {r['path length std']:.3f}"])
        text = "\n".join([
            "# BiTRRT vs RRTConnect, 6-D box problem", "", "```", command, "```", "",
            f"Unit 6-cube, a wall across x0 = 0.5 with one window and 40 random boxes of "
            f"side 0.25 (scene seed {args.seed}); start {START.tolist()}, goal "
            f"{GOAL.tolist()}. {args.runs} runs each, {args.time:g} s limit per run, "
            "OMPL's default parameters (RRTConnect range 0.2 x max extent, BiTRRT range "
            "0.035 x max extent); path length is the planner's own (unsimplified) path. "
            "Which BiTRRT ran is in the database's planner settings (`implementation`). "
            "Times are wall clock on this 2-core machine.", "",
            markdown_table(["planner", "success", "median time s", "time mean ± sd s",
                            "median path length", "path length mean ± sd"], rows), ""])
        outputs.write_text("comparison.md", text)
        print(text)
    finally:
        outputs.set_status("stopped" if stop.flag.is_set() else "complete")
    return stop.exit_status() if stop.flag.is_set() else 0


if __name__ == "__main__":
    leave_after(main)
