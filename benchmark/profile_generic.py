#!/usr/bin/env python
"""Where AS-DTRRT's time goes on the generic benchmark's worlds: a cProfile summary.

    python benchmark/profile_generic.py --family circles2d [--worlds 10] [--seeds 3]
        [--seed 1] [--out results/generic/profiles/circles2d.txt]

Solves ``--worlds`` worlds of a family (drawn from ``--seed`` as ``benchmark/generic.py``
draws them) ``--seeds`` times each with AS-DTRRT's defaults (for ``plane2d`` and
``approach`` the one query with its experiment's parameters), in this process under
cProfile, and writes a short text summary: the solves' total and median wall time (with the
profiler's overhead), then the functions with the most own time and the most cumulative
time, as shares of the total.  The summary is for comparing versions of the planner, not a
benchmark (``benchmark/generic.py`` is).  ``--out`` is a new file (``--force`` replaces it).
"""

from __future__ import annotations

import argparse
import cProfile
import io
import os
import pstats
import shlex
import sys
import time
from pathlib import Path

from asdtrrt_ompl.cli import argtypes
from asdtrrt_ompl.cli.harness import EVERY_ERROR, guarded, leave_after

ROOT = Path(__file__).resolve().parents[1]
FAMILIES = ("circles2d", "boxes4d", "boxes7d", "plane2d", "approach")


def parse_args(argv):
    ap = argparse.ArgumentParser(prog="benchmark/profile_generic.py",
                                 description=__doc__.splitlines()[0])
    ap.add_argument("--family", choices=FAMILIES, required=True)
    ap.add_argument("--worlds", type=argtypes.positive_int, default=10,
                    help="worlds of the family (default 10)")
    ap.add_argument("--seeds", type=argtypes.positive_int, default=3,
                    help="solves per world (default 3)")
    ap.add_argument("--seed", type=argtypes.seed, default=1, help="world seed (default 1)")
    ap.add_argument("--param", action="append", default=[], metavar="NAME=VALUE",
                    help="an AS-DTRRT parameter (true/false or a number), e.g. "
                    "auto_environment=false; repeatable")
    ap.add_argument("--top", type=argtypes.positive_int, default=15,
                    help="functions listed per table")
    ap.add_argument("--out", required=True, help="summary file to write")
    ap.add_argument("--force", action="store_true", help="replace --out if it exists")
    return ap.parse_args(argv)


def queries(family: str, worlds: int, seed: int):
    """``(make_setup, planner keyword arguments)`` of every query to profile."""
    if family == "plane2d":
        from asdtrrt_ompl.problem.plane2d import load_plane2d
        from asdtrrt_ompl.task.plane2d import plane2d_experiment

        e = plane2d_experiment(load_plane2d(ROOT / "problems" / "plane2d.yaml"))
        return [(e.make_setup, e.planner_params("ASDTRRT"))]
    if family == "approach":
        from asdtrrt_ompl.problem.roadway import load_problem
        from asdtrrt_ompl.task.roadway import roadway_experiments

        e = next(x for x in roadway_experiments(load_problem(ROOT / "problems" / "roadway.yaml"))
                 if x.name == "roadway-approach")
        return [(e.make_setup, e.planner_params("ASDTRRT"))]
    from asdtrrt_ompl.task.generic_worlds import FAMILY_SPECS, draw_worlds, family_rng

    spec = FAMILY_SPECS[family]
    return [(e.make_setup, {}) for e in draw_worlds(spec, worlds, family_rng(seed, family))]


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    args = parse_args(argv)
    return guarded(lambda: _run(args, argv), "profile_generic.py", EVERY_ERROR)


def _run(args, argv) -> int:
    from asdtrrt_ompl.errors import UsageError

    out = Path(args.out)
    if out.exists() and not args.force:
        raise UsageError(f"{out} exists (--force replaces it)")
    import numpy as np
    import ompl.util as ou

    from asdtrrt_ompl.planners.asdtrrt import ASDTRRT

    ou.setLogLevel(ou.LOG_WARN)
    extra = dict(_param(text) for text in args.param)
    todo = queries(args.family, args.worlds, args.seed)
    times: list[float] = []
    solved = 0
    profile = cProfile.Profile()
    for make_setup, params in todo:
        for k in range(args.seeds):
            ss = make_setup()
            ss.setPlanner(ASDTRRT(ss.getSpaceInformation(), seed=k + 1, **params, **extra))
            t0 = time.perf_counter()
            profile.enable()
            ss.solve(30.0)
            profile.disable()
            times.append(time.perf_counter() - t0)
            solved += bool(ss.haveExactSolutionPath())
    total = sum(times)
    lines = [f"# AS-DTRRT profile: {args.family}", "",
             "python benchmark/profile_generic.py " + shlex.join(argv), "",
             f"{len(times)} solves ({solved} solved), {total:.3f} s under cProfile, median "
             f"{1000 * float(np.median(times)):.1f} ms per solve", ""]
    for key, title in (("tottime", "own time"), ("cumulative", "cumulative time")):
        stream = io.StringIO()
        stats = pstats.Stats(profile, stream=stream)
        stats.sort_stats(key)
        lines += [f"## top {args.top} by {title} (share of the solves' total)", "",
                  f"{'share':>6} {'calls':>9}  function"]
        for func in stats.fcn_list[: args.top]:  # sorted by sort_stats
            cc, nc, tt, ct, _ = stats.stats[func]
            share = (tt if key == "tottime" else ct) / total
            lines.append(f"{100 * share:5.1f}% {nc:9d}  {_name(func)}")
        lines.append("")
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text("\n".join(lines), encoding="utf-8")
    print("\n".join(lines))
    return 0


def _param(text: str) -> tuple[str, object]:
    name, sep, value = text.partition("=")
    if not sep:
        from asdtrrt_ompl.errors import UsageError

        raise UsageError(f"--param {text!r}: expected NAME=VALUE")
    low = value.strip().lower()
    if low in ("true", "false"):
        return name.strip(), low == "true"
    return name.strip(), float(value)


def _name(func) -> str:
    """``module.py:line(function)`` with the path cut to the package or the file name."""
    file, line, name = func
    marker = "asdtrrt_ompl" + os.sep
    if marker in file:
        file = "asdtrrt_ompl/" + file.split(marker, 1)[1]
    elif file != "~":
        file = Path(file).name
    return f"{file}:{line}({name})" if file != "~" else name


if __name__ == "__main__":
    leave_after(main)
