#!/usr/bin/env python
"""Do returned paths enter obstacles between the validator's samples?  A dense re-check.

    python benchmark/dense_recheck.py [--runs 20] [--seed 1] [--out results/dense-recheck]

On the 2-D map (``problems/plane2d.yaml``), whose motion validator samples motions every
``collision_resolution`` (0.5 mm), a path can pass between two samples through an obstacle's
corner; a shortcutting planner that bisects for the deepest accepted cut finds exactly those
gaps.  Each planner solves the map ``--runs`` times (seeds derived from ``--seed``, as in the
benchmark) and every returned path is re-checked with the map's exact segment test (no
samples).  Writes ``table.md`` (per planner: paths entering an obstacle, the deepest
penetration in mm, the median path length) and ``command.txt`` into ``--out`` (new or empty;
``--force`` replaces this script's earlier outputs).
"""

from __future__ import annotations

import argparse
import math
import shlex
import sys
from pathlib import Path

from asdtrrt_ompl.cli import argtypes
from asdtrrt_ompl.cli.harness import EVERY_ERROR, guarded, leave_after

ROOT = Path(__file__).resolve().parents[1]
PLANNERS = ("ASDTRRT", "ASDTRRT-raw", "RRTConnect", "RRTConnect+cut", "RRTConnect+simplify",
            "BiTRRT")


def penetration(geometry, path) -> float:
    """Deepest penetration [mm, > 0] of the polyline into an obstacle (0 if it misses all)."""
    import numpy as np

    deepest = 0.0
    for a, b in zip(path[:-1], path[1:], strict=True):
        if geometry.segment_free(a, b):
            continue
        n = max(2, math.ceil(float(np.linalg.norm(b - a)) / 0.001))
        points = a + (b - a) * np.linspace(0.0, 1.0, n)[:, None]
        inside = ~geometry.free_mask(points)
        deepest = max(deepest, max(-geometry.signed_distance(p) for p in points[inside]))
    return deepest


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    ap = argparse.ArgumentParser(prog="benchmark/dense_recheck.py",
                                 description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=argtypes.run_count, default=20,
                    help="solves per planner (default 20)")
    ap.add_argument("--seed", type=argtypes.seed, default=1, help="seed (default 1)")
    ap.add_argument("--time", type=argtypes.seconds, default=5.0,
                    help="time limit per solve [s]")
    ap.add_argument("--out", default=str(ROOT / "results" / "dense-recheck"))
    ap.add_argument("--force", action="store_true",
                    help="replace this script's earlier outputs in --out (never other files)")
    args = ap.parse_args(argv)
    return guarded(lambda: _run(args, argv), "dense_recheck.py", EVERY_ERROR)


def _run(args, argv) -> int:
    import numpy as np
    import ompl.base as ob
    import ompl.util as ou

    from asdtrrt_ompl.bench import markdown_table
    from asdtrrt_ompl.ompl_bridge.convert import path_values
    from asdtrrt_ompl.outputs.safe_dir import Layout, OutputDir
    from asdtrrt_ompl.planners.configs import default_planner_dir, load_planner_configs
    from asdtrrt_ompl.planners.seeding import derive_seed, seed_global_rng
    from asdtrrt_ompl.problem.plane2d import Plane2DGeometry, load_plane2d
    from asdtrrt_ompl.task.plane2d import plane2d_experiment

    ou.setLogLevel(ou.LOG_WARN)
    seed_global_rng(derive_seed(args.seed, "dense recheck", "global"))
    outputs = OutputDir(args.out, "dense_recheck.py", Layout(files=("table.md", "command.txt")),
                        "force" if args.force else "new").check()
    outputs.open()
    command = "python benchmark/dense_recheck.py " + shlex.join(argv)
    outputs.write_text("command.txt", command + "\n")
    problem = load_plane2d(ROOT / "problems" / "plane2d.yaml")
    geometry = Plane2DGeometry(problem)
    experiment = plane2d_experiment(problem)
    configs = {c.display_name: c for c in load_planner_configs(default_planner_dir())}
    rows = []
    for name in PLANNERS:
        config = configs[name]
        entered, deepest, lengths, solved = 0, 0.0, [], 0
        for run in range(args.runs):
            ss = experiment.make_setup()
            params = experiment.planner_params(config.planner)
            if config.planner in ("ASDTRRT", "BiTRRT"):
                params["seed"] = derive_seed(args.seed, "dense recheck", name, run)
            planner = config.make(ss.getSpaceInformation(), **params)
            ss.setPlanner(planner)
            ss.solve(ob.timedPlannerTerminationCondition(args.time))
            if not ss.haveExactSolutionPath():
                continue
            solved += 1
            path = path_values(ss.getSolutionPath(), 2)
            depth = penetration(geometry, path)
            entered += depth > 0.0
            deepest = max(deepest, depth)
            lengths.append(float(np.sum(np.linalg.norm(np.diff(path, axis=0), axis=1))))
        rows.append([name, f"{solved}/{args.runs}", f"{entered}/{solved}", f"{deepest:.3f}",
                     f"{np.median(lengths):.1f}" if lengths else "—"])
        print(f"{name:22s} entered {entered}/{solved}, deepest {deepest:.3f} mm", flush=True)
    text = "\n".join([
        "# Dense re-check on problems/plane2d.yaml", "", f"Command: `{command}`", "",
        f"{args.runs} solves per planner ({args.time:g} s limit); every returned path "
        "re-checked with the map's exact segment test. The map's validator samples motions "
        f"every {problem.collision_resolution:g} mm, so any planner's path may cross an "
        "obstacle's corner between two samples; the depth says by how much.", "",
        markdown_table(["planner", "solved", "paths entering an obstacle",
                        "deepest penetration mm", "median path mm"], rows), ""])
    outputs.write_text("table.md", text)
    outputs.set_status("complete")
    return 0


if __name__ == "__main__":
    leave_after(main)
