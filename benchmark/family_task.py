#!/usr/bin/env python
"""The whole task in every scene of a finished family campaign.

    python benchmark/family_task.py results/roadway-family --out DIR [--trials N] [--jobs J]

Reads the campaign directory's manifest (its planners, seed, time limit and clearance) and
its ``scenes/``, plans and retimes the whole installation task with every planner of the
whole-task table in every scene (``--trials`` per planner and scene, default 1; in
supervised worker processes, ``--jobs`` at once) and writes ``family_task.md`` (the
section ``benchmark/run.py`` adds when the family file's ``benchmark.task_trials`` is set),
``family_task_runs.csv`` and ``command.txt`` into ``--out`` (new or empty).  Ctrl-C stops
after the trials in progress and writes what finished.
"""

from __future__ import annotations

import argparse
import io
import os
import shlex
import sys
from pathlib import Path

from asdtrrt_ompl.cli import argtypes
from asdtrrt_ompl.cli.harness import EVERY_ERROR, guarded, leave_after


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="benchmark/family_task.py",
                                 description=__doc__.splitlines()[0])
    ap.add_argument("campaign", help="a family campaign's output directory")
    ap.add_argument("--out", required=True, help="output directory (new or empty)")
    ap.add_argument("--trials", type=argtypes.positive_int, default=1,
                    help="trials per planner and scene (default 1)")
    ap.add_argument("--jobs", type=argtypes.positive_int, default=min(2, os.cpu_count() or 1),
                    help="worker processes at once (default: one per CPU, at most 2)")
    ap.add_argument("--quiet", action="store_true", help="no line per trial")
    args = ap.parse_args(argv)
    return guarded(lambda: _task(args, argv), "family_task.py", EVERY_ERROR)


def _task(args, argv) -> int:
    from asdtrrt_ompl.bench import SCENES, StopSignal, select_planners
    from asdtrrt_ompl.bench.spec import protocol_from_record
    from asdtrrt_ompl.errors import UsageError
    from asdtrrt_ompl.outputs.safe_dir import Layout, OutputDir, read_manifest
    from asdtrrt_ompl.planners.configs import default_planner_dir, load_planner_configs
    from asdtrrt_ompl.studies.family_task import FAMILY_TASK_RUNS, family_whole_task
    from asdtrrt_ompl.task.family import INDEX

    root = Path(args.campaign)
    say = (lambda line: None) if args.quiet else (
        lambda line: print(f"family_task.py: {line}", file=sys.stderr))
    index = root / SCENES / INDEX
    manifest = read_manifest(root)
    if not index.is_file() or manifest is None or "planners" not in manifest.get("meta", {}):
        raise UsageError(f"{root}: not a family campaign's directory (no {SCENES}/{INDEX} "
                         "or no campaign manifest)")
    meta = manifest["meta"]
    protocol = protocol_from_record(meta, 1)
    configs = select_planners(load_planner_configs(default_planner_dir()),
                              ",".join(p["display_name"] for p in meta["planners"]))
    outputs = OutputDir(args.out, "family_task.py", Layout(exclusive=True), "new").check()
    outputs.open()
    outputs.write_text("command.txt", "python benchmark/family_task.py "
                       + shlex.join(sys.argv[1:] if argv is None else argv) + "\n")
    with StopSignal() as stop:
        table, text = family_whole_task(root, configs, args.trials, protocol.seed,
                                        protocol.time_limit, protocol.clearance,
                                        args.jobs, stop.flag.is_set, say)
    if len(table):
        buffer = io.StringIO()
        table.to_csv(buffer, index=False)
        outputs.write_text(FAMILY_TASK_RUNS, buffer.getvalue())
    outputs.write_text("family_task.md", text or "(no whole-task trial finished)\n")
    outputs.set_status("stopped" if stop.flag.is_set() else "complete")
    print(text)
    return 0


if __name__ == "__main__":
    leave_after(main)
