"""Table 2 of the paper (§3.1.3) on problems/plane2d.yaml, through ompl.tools.Benchmark.

Runs, in one process and one Benchmark: AS-DTRRT, its two ablations (ASDTRRT-noAPF,
ASDTRRT-fixedStep), stock RRT* stopped at its first solution (cost threshold +inf, as the
paper's RRT* stops at first success) and stock RRTConnect; then a second Benchmark of RRT*
*optimising* for AS-DTRRT's median time ("RRT* given the same time").  Writes into --out:

* ``table.md`` / ``table.csv`` — Table 2's columns (mean time, mean path length, successes
  out of the runs) plus medians, nodes and OMPL-simplified lengths;
* ``targets.md`` — the issue's targets as ratios, PASS or MISS;
* ``plane2d.log``, ``plane2d-rrtstar-same-time.log`` — OMPL's benchmark logs, and
  ``plane2d.db`` made from them (the ``ompl_benchmark_statistics`` format);
* ``trees.png`` — both trees and the path of each planner's first run (as Fig 7/8).

Protocol as the paper: S0 = 10 mm initial step (``range`` of the stock planners too: "the
core parameters of the comparison algorithms are matched"), 5000 iterations at most
(AS-DTRRT variants; OMPL's stock planners have only the time limit), 20 s per search, 50
searches.  Every random draw comes from --seed.
"""

from __future__ import annotations

import argparse
import csv
import math
import shlex
import sys
import time
from pathlib import Path

import numpy as np
import ompl.base as ob
import ompl.geometric as og
import ompl.tools as ot
import ompl.util as ou

from asdtrrt_ompl.ompl_bridge.plane2d import make_setup
from asdtrrt_ompl.planners.asdtrrt import ASDTRRT
from asdtrrt_ompl.problem.plane2d import load_plane2d
from asdtrrt_ompl.task.plane2d import asdtrrt_params

ROOT = Path(__file__).resolve().parents[1]
EXACT = "6"  # PlannerStatus::EXACT_SOLUTION in the log's "status ENUM"
OURS = ("ASDTRRT", "ASDTRRT-noAPF", "ASDTRRT-fixedStep")


def parse_args(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--problem", default=str(ROOT / "problems" / "plane2d.yaml"))
    ap.add_argument("--runs", type=int, default=None, help="default: the problem's (50)")
    ap.add_argument("--time", type=float, default=None, help="s per run; default: problem's")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--out", default="results/plane2d")
    return ap.parse_args(argv)


class Progress:
    """Runs done and a time-left estimate on stderr (the Benchmark's own goes to stdout)."""

    def __init__(self, total: int, worst_case: float):
        self.total, self.done, self.t0 = total, 0, time.monotonic()
        self.worst = worst_case

    def tick(self, label: str) -> None:
        self.done += 1
        elapsed = time.monotonic() - self.t0
        left = elapsed / self.done * (self.total - self.done)
        sys.stderr.write(
            f"\r[plane2d] {self.done}/{self.total} runs, {elapsed:6.1f} s elapsed, "
            f"~{left:6.1f} s left (at most {self.worst:.0f} s) {label:24s}"
        )
        sys.stderr.flush()
        if self.done == self.total:
            sys.stderr.write("\n")


def stock(cls, si, name: str, step: float):
    planner = cls(si)
    planner.setRange(step)
    planner.setName(name)
    return planner


def run_benchmark(ss, planners, name, max_time, runs, progress, captures):
    """One ompl.tools.Benchmark; returns its recorded data and our planners' counters."""
    b = ot.Benchmark(ss, name)
    by_name = {}
    for p in planners:
        b.addPlanner(p)
        by_name[p.getName()] = p
    counters: dict[str, list[dict]] = {p.getName(): [] for p in planners if isinstance(p, ASDTRRT)}

    def post_run(planner, run):
        # An exception escaping an event callback aborts the Benchmark: catch everything.
        try:
            pname = planner.getName()
            mine = by_name.get(pname)
            if isinstance(mine, ASDTRRT):
                counters[pname].append(dict(mine.counters))
            if pname not in captures:
                captures[pname] = capture(ss, mine if isinstance(mine, ASDTRRT) else planner)
            progress.tick(pname)
        except Exception as exc:  # noqa: BLE001
            sys.stderr.write(f"\n[plane2d] post-run capture failed: {exc}\n")

    b.setPostRunEvent(post_run)
    req = ot.Request(max_time, 4096.0, runs)
    req.displayProgress = False
    req.saveConsoleOutput = False
    b.benchmark(req)
    return b, counters


def capture(ss, planner):
    """Trees (edges) and path of a run, for the picture."""
    path = None
    if ss.haveExactSolutionPath():
        p = ss.getSolutionPath()
        path = np.array([[p.getState(i)[0], p.getState(i)[1]] for i in range(p.getStateCount())])
    if isinstance(planner, ASDTRRT):
        trees = [t.edges() for t in (planner.start_tree, planner.goal_tree) if t is not None]
        return {"trees": trees, "path": path, "raw": planner.raw_path}
    pd = ob.PlannerData(ss.getSpaceInformation())
    planner.getPlannerData(pd)
    edges = []
    for i in range(pd.numVertices()):
        a = pd.getVertex(i).getState()
        for j in pd.getEdges(i):
            b = pd.getVertex(j).getState()
            edges.append([[a[0], a[1]], [b[0], b[1]]])
    return {"trees": [np.array(edges).reshape(-1, 2, 2)], "path": path, "raw": None}


def inject(b, counters):
    """Our planners' counters as run properties (they land in the log and the database)."""
    exp = b.getRecordedExperimentData()
    for pe in exp.planners:
        name = pe.name.removeprefix("geometric_")
        rows = counters.get(name)
        for j, run in enumerate(pe.runs):
            if rows is not None and j < len(rows):
                for key, value in rows[j].items():
                    if key != "nodes":  # written once below, as the column all planners share
                        run[f"{key} REAL"] = repr(float(value))
                run["nodes INTEGER"] = str(int(rows[j].get("nodes", 0)))
            elif rows is None:
                run["nodes INTEGER"] = run.to_dict().get("graph states INTEGER", "0")
    return exp


def summarise(exp, total_runs):
    rows = []
    for pe in exp.planners:
        runs = [r.to_dict() for r in pe.runs]
        ok = [r for r in runs if r["status ENUM"] == EXACT and r["correct solution BOOLEAN"] == "1"]
        t = np.array([float(r["time REAL"]) for r in ok])
        length = np.array([float(r["solution length REAL"]) for r in ok])
        simp = np.array([float(r.get("simplified solution length REAL", "nan")) for r in ok])
        nodes = np.array([float(r.get("nodes INTEGER", "nan")) for r in ok])
        rows.append(
            {
                "planner": pe.name.removeprefix("geometric_"),
                "mean time s": _stat(np.mean, t),
                "mean path mm": _stat(np.mean, length),
                "successes": len(ok),
                "runs": total_runs,
                "median time s": _stat(np.median, t),
                "median path mm": _stat(np.median, length),
                "std time s": _stat(np.std, t),
                "std path mm": _stat(np.std, length),
                "median nodes": _stat(np.median, nodes),
                "median OMPL-simplified path mm": _stat(np.median, simp),
            }
        )
    return rows


def _stat(fn, a):
    return float(fn(a)) if len(a) else math.nan


def write_tables(out: Path, rows, command: str, note: str):
    cols = list(rows[0])
    with open(out / "table.csv", "w", newline="") as f:
        f.write(f"# command: {command}\n")
        w = csv.DictWriter(f, fieldnames=cols)
        w.writeheader()
        w.writerows(rows)
    lines = [
        f"Command: `{command}`",
        "",
        note,
        "",
        "| Search algorithm | Average time /s | Average path /mm | Successful trials | "
        "Median time /s | Median path /mm | Median nodes | Median OMPL-simplified path /mm |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r['planner']} | {r['mean time s']:.4f} | {r['mean path mm']:.3f} | "
            f"{r['successes']}/{r['runs']} | {r['median time s']:.4f} | "
            f"{r['median path mm']:.3f} | {r['median nodes']:.0f} | "
            f"{r['median OMPL-simplified path mm']:.3f} |"
        )
    lines += [
        "",
        "Paper's Table 2 (MATLAB, its own map): RRT* 17.661 s / 120.344 mm / 45; "
        "D-RRT 4.263 / 127.852 / 50; Bi-RRT* 1.172 / 118.326 / 50; "
        "A-RRT 10.364 / 110.314 / 48; AS-DTRRT 0.696 / 114.436 / 50.",
    ]
    (out / "table.md").write_text("\n".join(lines) + "\n")


def targets(rows, runs):
    r = {row["planner"]: row for row in rows}
    a, c = r["ASDTRRT"], r["RRTConnect"]
    fixed, same = r["ASDTRRT-fixedStep"], r["RRTstar-sameTime"]
    checks = [
        ("AS-DTRRT succeeds in every run", f"{a['successes']}/{runs}", a["successes"] == runs),
        (
            "median time <= RRTConnect's",
            f"{a['median time s']:.4f} s / {c['median time s']:.4f} s = "
            f"{a['median time s'] / c['median time s']:.2f}",
            a["median time s"] <= c["median time s"],
        ),
        (
            "median path <= 0.8 x RRTConnect's",
            f"{a['median path mm']:.2f} / {c['median path mm']:.2f} = "
            f"{a['median path mm'] / c['median path mm']:.3f}",
            a["median path mm"] <= 0.8 * c["median path mm"],
        ),
        (
            "median path <= RRT* given the same time",
            f"{a['median path mm']:.2f} / {same['median path mm']:.2f} = "
            f"{a['median path mm'] / same['median path mm']:.3f} "
            f"(RRT* solved {same['successes']}/{runs} in {a['median time s']:.4f} s)",
            a["median path mm"] <= same["median path mm"],
        ),
        (
            "adaptive step: fewer nodes than fixed step",
            f"{a['median nodes']:.0f} / {fixed['median nodes']:.0f} = "
            f"{a['median nodes'] / fixed['median nodes']:.2f}",
            a["median nodes"] < fixed["median nodes"],
        ),
        (
            "adaptive step: less time than fixed step",
            f"{a['median time s']:.4f} s / {fixed['median time s']:.4f} s = "
            f"{a['median time s'] / fixed['median time s']:.2f}",
            a["median time s"] < fixed["median time s"],
        ),
    ]
    return checks


def write_targets(out: Path, checks, command: str):
    lines = [
        f"Command: `{command}`",
        "",
        "Targets of issue 4 as ratios from this one run "
        "(medians over successful runs; RRTConnect's path is its raw path, as the "
        "planners returned them).",
        "",
        "| Target | Measured | Result |",
        "|---|---|---|",
    ]
    for name, measured, ok in checks:
        lines.append(f"| {name} | {measured} | {'PASS' if ok else 'MISS'} |")
    (out / "targets.md").write_text("\n".join(lines) + "\n")
    for name, measured, ok in checks:
        print(f"{'PASS' if ok else 'MISS'}  {name}: {measured}")


def draw(out: Path, problem, captures, rows, command: str):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Circle as CirclePatch
    from matplotlib.patches import Rectangle as RectPatch

    names = [r["planner"] for r in rows if r["planner"] in captures]
    cols = 3
    fig, axes = plt.subplots(
        math.ceil(len(names) / cols), cols, figsize=(5 * cols, 5 * math.ceil(len(names) / cols))
    )
    by_name = {r["planner"]: r for r in rows}
    for ax, name in zip(np.ravel(axes), names, strict=False):
        for r in problem.rectangles:
            ax.add_patch(RectPatch(r.low, r.high[0] - r.low[0], r.high[1] - r.low[1], color="0.3"))
        for c in problem.discs:
            ax.add_patch(CirclePatch(c.centre, c.radius, color="0.3"))
        cap = captures[name]
        for k, edges in enumerate(cap["trees"]):
            colour = ("tab:blue", "tab:green")[k % 2]
            for e in edges:
                ax.plot(e[:, 0], e[:, 1], color=colour, lw=0.6)
        if cap.get("raw") is not None:
            ax.plot(cap["raw"][:, 0], cap["raw"][:, 1], "--", color="tab:red", lw=1)
        if cap["path"] is not None:
            ax.plot(cap["path"][:, 0], cap["path"][:, 1], "-o", color="tab:red", lw=2, ms=3)
        ax.plot(*problem.start, "ks", ms=7)
        ax.plot(*problem.goal, "k*", ms=11)
        ax.set(
            xlim=(problem.low[0], problem.high[0]),
            ylim=(problem.low[1], problem.high[1]),
            aspect="equal",
            xlabel="x / mm",
            ylabel="y / mm",
        )
        nodes = sum(len(t) for t in cap["trees"])
        ax.set_title(
            f"{name}: run 1, {nodes} edges\nmedian {by_name[name]['median time s']:.3f}"
            f" s, {by_name[name]['median path mm']:.1f} mm",
            fontsize=9,
        )
    for ax in np.ravel(axes)[len(names) :]:
        ax.axis("off")
    fig.suptitle(
        f"plane2d: start tree blue, goal tree green (one tree for RRT*), path red "
        f"(dashed: before corner cutting)\n{command}",
        fontsize=8,
    )
    fig.tight_layout()
    fig.savefig(out / "trees.png", dpi=110)
    plt.close(fig)


def main(argv=None) -> int:
    args = parse_args(argv)
    # The global seed only takes effect before OMPL's first RNG exists: set it first thing.
    ou.RNG.setSeed(args.seed)
    ou.setLogLevel(ou.LOG_WARN)
    command = "python benchmark/plane2d.py " + " ".join(
        shlex.quote(a) for a in (argv if argv is not None else sys.argv[1:])
    )
    problem = load_plane2d(args.problem)
    runs = args.runs or problem.benchmark.runs
    limit = args.time or problem.benchmark.time_limit
    step = problem.benchmark.initial_step
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "command.txt").write_text(command + "\n")

    ss = make_setup(problem)
    si = ss.getSpaceInformation()
    # RRT* stops at its first solution: every path meets a cost threshold of +inf.
    objective = ob.PathLengthOptimizationObjective(si)
    objective.setCostThreshold(ob.Cost(math.inf))
    ss.setOptimizationObjective(objective)
    params = asdtrrt_params(problem)
    planners = [
        ASDTRRT(si, seed=args.seed, **params),
        ASDTRRT(si, seed=args.seed + 1, apf=False, name="ASDTRRT-noAPF", **params),
        ASDTRRT(si, seed=args.seed + 2, adaptive_step=False, name="ASDTRRT-fixedStep", **params),
        stock(og.RRTstar, si, "RRTstar", step),
        stock(og.RRTConnect, si, "RRTConnect", step),
    ]
    progress = Progress(runs * (len(planners) + 1), runs * limit * len(planners))
    captures: dict = {}
    b, counters = run_benchmark(ss, planners, "plane2d", limit, runs, progress, captures)
    exp = inject(b, counters)
    b.saveResultsToFile(str(out / "plane2d.log"))
    rows = summarise(exp, runs)

    # RRT* given the same time: optimising (threshold 0 is never met) for AS-DTRRT's median.
    same_time = next(r for r in rows if r["planner"] == "ASDTRRT")["median time s"]
    ss2 = make_setup(problem)
    si2 = ss2.getSpaceInformation()
    ss2.setOptimizationObjective(ob.PathLengthOptimizationObjective(si2))
    ss2.getOptimizationObjective().setCostThreshold(ob.Cost(0.0))
    b2, _ = run_benchmark(
        ss2,
        [stock(og.RRTstar, si2, "RRTstar-sameTime", step)],
        "plane2d-rrtstar-same-time",
        same_time,
        runs,
        progress,
        captures,
    )
    exp2 = inject(b2, {})
    b2.saveResultsToFile(str(out / "plane2d-rrtstar-same-time.log"))
    rows += summarise(exp2, runs)

    try:
        db = out / "plane2d.db"
        db.unlink(missing_ok=True)
        ot.readBenchmarkLog(
            str(db), [str(out / "plane2d.log"), str(out / "plane2d-rrtstar-same-time.log")], False
        )
    except Exception as exc:  # noqa: BLE001 - the tables and logs stand without the DB
        sys.stderr.write(f"[plane2d] database not written: {exc}\n")

    note = (
        f"{runs} runs per planner, {limit:g} s limit, S0 = range = {step:g} mm, "
        f"AS-DTRRT variants capped at {problem.benchmark.max_iterations} iterations, "
        f"seed {args.seed}. Time = OMPL's solve time; path = the path each planner "
        f"returned (AS-DTRRT's after its corner cutting, stock planners' raw). "
        f"RRTstar stops at its first solution; RRTstar-sameTime optimises for "
        f"AS-DTRRT's median time ({same_time:.4f} s)."
    )
    write_tables(out, rows, command, note)
    for r in rows:
        print(
            f"{r['planner']:20s} mean {r['mean time s']:.4f} s  {r['mean path mm']:.2f} mm  "
            f"{r['successes']}/{runs}  median {r['median time s']:.4f} s "
            f"{r['median path mm']:.2f} mm  nodes {r['median nodes']:.0f}"
        )
    write_targets(out, targets(rows, runs), command)
    draw(out, problem, captures, rows, command)
    return 0


if __name__ == "__main__":
    sys.exit(main())
