"""The ``plan`` command: plan, retime and check the whole task, then write its outputs."""

from __future__ import annotations

import os
import shutil
import sys
import tempfile
from pathlib import Path

from asdtrrt_ompl.errors import CommandError


def plan_command(args) -> int:
    """``python -m asdtrrt_ompl plan PROBLEM [--planner] [--retime] [--seed] [--time] --out``.

    Writes into a temporary directory beside ``--out`` and renames it at the end, so a
    failure leaves no output directory.  Exit 0 on success, 1 when a segment fails (the
    message names it) or the final trajectory fails its re-check.
    """
    from asdtrrt_ompl.collision.world import build_world
    from asdtrrt_ompl.outputs.plan_outputs import summary_dict, write_command, write_outputs
    from asdtrrt_ompl.problem.roadway import load_problem
    from asdtrrt_ompl.task.plan import find_planner_config, run_task

    problem = load_problem(args.problem)
    retime = getattr(args, "retime", "toppra")
    seed = int(getattr(args, "seed", 1))
    limit = problem.benchmark.time_limit if getattr(args, "time", None) is None else \
        float(args.time)
    config = find_planner_config(args.planner)
    out = Path(args.out)

    def report(line: str) -> None:
        print(line, file=sys.stderr, flush=True)

    report(f"plan {problem.name}: planner {config.display_name}, retime {retime}, seed {seed}, "
           f"{limit:g} s per segment")
    result = run_task(problem, config, seed, limit, retime, report)
    if not result.success:
        raise CommandError(result.message)
    world = build_world(problem)
    summary = summary_dict(result, config, retime, seed, limit, world)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.tmp-", dir=out.parent))
    try:
        write_outputs(tmp, result, world, summary)
        write_command(tmp, f"python -m asdtrrt_ompl plan {args.problem} --planner {args.planner} "
                           f"--retime {retime} --seed {seed}"
                           + (f" --time {args.time:g}" if getattr(args, "time", None) is not None
                              else "")
                           + f" --out {args.out}")
        if out.exists():
            old = out.with_name(f".{out.name}.old-{os.getpid()}")
            out.rename(old)
            tmp.rename(out)
            shutil.rmtree(old, ignore_errors=True)
        else:
            tmp.rename(out)
    finally:
        if tmp.exists():
            shutil.rmtree(tmp, ignore_errors=True)
    print(f"wrote {out}: duration {summary['duration_s']:.2f} s, EE path "
          f"{summary['ee_path_length_mm']:.0f} mm, tilt {summary['max_pipe_tilt_deg']:.3f} deg, "
          f"planning {summary['planning_time_s']:.2f} s")
    return 0


__all__ = ["plan_command"]
