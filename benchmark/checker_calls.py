#!/usr/bin/env python
"""What each planner costs in validity-checker calls on the generic benchmark's worlds.

    python benchmark/checker_calls.py [--seed 1] [--worlds circles2d=4,boxes4d=3,boxes7d=3]
        [--runs 10] [--out results/generic/checker_calls.md] [--force]

Wall-clock times on a shared machine move with its load; the number of times a planner asks
the user's checker (``isValid`` and ``clearance``, counted in the worlds' Python checker)
does not.  In the random worlds of ``benchmark/generic.py`` (the same worlds for the same
``--seed``), AS-DTRRT (with and without its automatic guidance, seeds 1..runs),
RRTConnect and RRTConnect+simplify (OMPL's global seed fixed once, so a run of this script
repeats) solve each world ``--runs`` times in this process; the table gives the median calls
per solve and the median path length, and AS-DTRRT's calls as a share of
RRTConnect+simplify's.  ``--out`` is a new file (``--force`` replaces it).
"""

from __future__ import annotations

import argparse
import shlex
import sys
from pathlib import Path

from asdtrrt_ompl.cli import argtypes
from asdtrrt_ompl.cli.harness import EVERY_ERROR, guarded, leave_after

ROOT = Path(__file__).resolve().parents[1]
PLANNERS = ("ASDTRRT", "ASDTRRT-noGuidance", "RRTConnect", "RRTConnect+simplify")


def parse_args(argv):
    from asdtrrt_ompl.task.generic_worlds import DEFAULT_WORLDS

    ap = argparse.ArgumentParser(prog="benchmark/checker_calls.py",
                                 description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=argtypes.seed, default=1, help="world seed (default 1)")
    ap.add_argument("--worlds", default=DEFAULT_WORLDS, help=f"default {DEFAULT_WORLDS}")
    ap.add_argument("--runs", type=argtypes.run_count, default=10,
                    help="solves per planner and world (10)")
    ap.add_argument("--out", default=str(ROOT / "results" / "generic" / "checker_calls.md"))
    ap.add_argument("--force", action="store_true", help="replace --out if it exists")
    return ap.parse_args(argv)


def solve(experiment, planner: str, run: int) -> tuple[int, float]:
    """``(checker calls, path length)`` of one solve (path nan when unsolved)."""
    import ompl.geometric as og

    from asdtrrt_ompl.planners.asdtrrt import ASDTRRT
    from asdtrrt_ompl.planners.pipeline import PostProcessed

    ss = experiment.make_setup()
    si = ss.getSpaceInformation()
    if planner == "RRTConnect":
        p = og.RRTConnect(si)
    elif planner == "RRTConnect+simplify":
        p = PostProcessed(og.RRTConnect(si), "simplify", 1.0)
    else:
        # the worlds' own parameters (a point robot: clearance_lipschitz = 1)
        p = ASDTRRT(si, seed=run + 1, auto_environment=planner == "ASDTRRT",
                    **experiment.planner_params("ASDTRRT"))
    ss.setPlanner(p)
    checker = si.getStateValidityChecker()
    checker.calls = 0
    ss.solve(10.0)
    length = ss.getSolutionPath().length() if ss.haveExactSolutionPath() else float("nan")
    return checker.calls, length


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    args = parse_args(argv)
    return guarded(lambda: _run(args, argv), "checker_calls.py", EVERY_ERROR)


def _run(args, argv) -> int:
    from asdtrrt_ompl.errors import UsageError

    out = Path(args.out)
    if out.exists() and not args.force:
        raise UsageError(f"{out} exists (--force replaces it)")
    import numpy as np
    import ompl.util as ou

    from asdtrrt_ompl.bench import markdown_table
    from asdtrrt_ompl.planners.seeding import derive_seed, seed_global_rng
    from asdtrrt_ompl.task.generic_worlds import (
        FAMILY_SPECS,
        draw_worlds,
        family_rng,
        parse_world_counts,
    )

    worlds = parse_world_counts(args.worlds)
    ou.setLogLevel(ou.LOG_WARN)
    seed_global_rng(derive_seed(args.seed, "checker calls", "global"))
    rows = []
    for family, count in worlds.items():
        for experiment in draw_worlds(FAMILY_SPECS[family], count, family_rng(args.seed,
                                                                              family)):
            median = {}
            for planner in PLANNERS:
                calls, lengths = zip(*(solve(experiment, planner, k) for k in range(args.runs)),
                                     strict=True)
                median[planner] = (float(np.median(calls)), float(np.nanmedian(lengths)))
            ref = median["RRTConnect+simplify"][0]
            rows.append([experiment.name]
                        + [f"{median[p][0]:.0f} ({median[p][1]:.3f})" for p in PLANNERS]
                        + [f"{median['ASDTRRT'][0] / ref:.2f}"])
            print(" | ".join(rows[-1]), flush=True)
    command = "python benchmark/checker_calls.py " + shlex.join(argv)
    text = "\n".join([
        "# Validity-checker calls per solve on the generic benchmark's worlds", "",
        f"Command: `{command}`", "",
        f"Median over {args.runs} solves per planner and world of the calls of the world's "
        "Python checker (isValid and clearance), with the median path length in brackets. "
        "A count does not depend on the machine's load, unlike a time.", "",
        markdown_table(["world", *PLANNERS, "ASDTRRT / RRTConnect+simplify calls"], rows), ""])
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(text, encoding="utf-8")
    return 0


if __name__ == "__main__":
    leave_after(main)
