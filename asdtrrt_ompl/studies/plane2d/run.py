"""Table 2 of the paper (§3.1.3) on the 2-D map, from start to finish
(``benchmark/plane2d.py`` is its front end).

The planners run as one campaign under the problem file's protocol; with RRTstar and
ASDTRRT among them, the equal-time phase follows (``RRTstar-sameTime``: RRT* optimising for
AS-DTRRT's median time).  Writes ``table.md`` / ``table.csv``, ``targets.md``, ``trees.png``
(:mod:`.report`), ``logs/``, ``plane2d.db`` and ``command.txt``.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass, replace
from pathlib import Path

from asdtrrt_ompl.bench import (
    Campaign,
    ExperimentSource,
    build_database,
    check_experiments,
    equal_time_phase,
    load_experiments,
    median_times,
    problem_kind,
    quiet_ompl,
    read_runs,
    run_campaign,
    select_planners,
)
from asdtrrt_ompl.errors import PlannerError, ProblemError, UsageError
from asdtrrt_ompl.outputs.safe_dir import Layout, OutputDir
from asdtrrt_ompl.planners.configs import default_planner_dir, load_planner_configs
from asdtrrt_ompl.problem.plane2d import load_plane2d
from asdtrrt_ompl.studies.campaign_dir import campaign_outputs
from asdtrrt_ompl.studies.plane2d.report import (
    SAME_TIME,
    draw_trees,
    first_run_trees,
    plane2d_targets,
    table_lines,
    table_rows,
    write_targets,
)
from asdtrrt_ompl.studies.tables import write_tables

PROG = "plane2d.py"
LAYOUT_FILES = ("table.md", "table.csv", "targets.md", "trees.png", "plane2d.db",
                "benchmark.db", "command.txt")


@dataclass(frozen=True)
class Plane2DRequest:
    """What Table 2 runs (the flags of ``benchmark/plane2d.py``): the map's ``problem``
    file, ``runs`` and ``time_limit`` (None: the problem's), the campaign ``seed``, the
    comma-separated ``planners``, ``out``, ``force`` and the ``command`` that
    ``command.txt`` records."""

    problem: Path
    runs: int | None
    time_limit: float | None
    seed: int
    planners: str
    out: Path
    force: bool
    command: str


def run_plane2d(req: Plane2DRequest, stop) -> int:
    """Run Table 2's campaign of ``req`` and write its report; the exit status (0, 1 when no
    run finished, 128 + N after a stop by ``stop``, a
    :class:`~asdtrrt_ompl.bench.StopSignal`)."""
    if not req.problem.is_file():
        raise UsageError(f"{req.problem}: file not found")
    try:
        if problem_kind(req.problem) != "plane2d":
            raise UsageError(f"{req.problem}: not a 2-D map (benchmark/run.py runs the others)")
        defaults, (experiment,) = load_experiments(req.problem)
        problem = load_plane2d(req.problem)
        configs = select_planners(load_planner_configs(default_planner_dir()), req.planners)
    except (ProblemError, PlannerError) as exc:
        raise UsageError(str(exc).splitlines()[0]) from None
    names = [c.display_name for c in configs]
    protocol = replace(defaults.protocol, runs=req.runs or defaults.protocol.runs,
                       time_limit=req.time_limit or defaults.protocol.time_limit,
                       seed=req.seed)
    outputs = OutputDir(req.out, PROG, Layout(files=LAYOUT_FILES, dirs=("logs",)),
                        "force" if req.force else "new", hint="give a new or empty "
                        "directory, or --force to replace this script's earlier outputs "
                        "there").check()
    check_experiments([experiment])  # a query that cannot be set up: before any file
    with campaign_outputs(outputs, stop, PROG, req.command, req.out):
        outputs.claim_all(["table.md", "table.csv", "targets.md", "trees.png"])
        quiet_ompl()
        base = Campaign(source=ExperimentSource(argument=str(req.problem.resolve())),
                        experiments=(experiment.name,), planners=tuple(configs),
                        protocol=protocol, out_dir=str(req.out))
        return _campaign(outputs, base, configs, names, experiment, problem,
                         defaults.initial_step, req.command, stop)


def _campaign(outputs, base, configs, names, experiment, problem, initial_step, command,
              stop) -> int:
    out = outputs.root
    protocol = base.protocol
    result = run_campaign(base, show_progress=True, stop=stop, outputs=outputs)
    if result.database is None:
        print(f"{PROG}: no run finished; nothing written", file=sys.stderr)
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


__all__ = ["Plane2DRequest", "run_plane2d"]
