"""A benchmark campaign as ``asdtrrt bench`` / ``benchmark/run.py`` runs it, end to end.

:func:`run_job` checks everything before any work (the problem, the planners, ``--out``, a
resumed campaign's protocol, that every experiment can be set up, that a Dask scheduler
answers), then opens the output directory (:class:`~asdtrrt_ompl.outputs.safe_dir.OutputDir`:
its manifest is what ``--force`` and ``--resume`` recognise), runs the campaign, and writes
the database (from every log of the campaign, earlier parts included), ``summary.csv``,
``summary.md``, ``plots/`` and, for the roadway, the whole task (``task_runs.csv``).

A resumed campaign (``--resume``) keeps the protocol recorded in the manifest (problem file
content, planner setups, time limit, seed, OMPL simplification); options that contradict it
are refused.  Its runs are numbered after the campaign's last, its logs are a new part
(``logs/partN-*.log``), and the whole-task trials continue their numbering too.
"""

from __future__ import annotations

import hashlib
import io
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from asdtrrt_ompl.errors import AsdtrrtError, CommandError, UsageError
from asdtrrt_ompl.outputs.safe_dir import Layout, OutputDir, scratch_dir

TOOL = "asdtrrt bench"
#: Where the benchmark writes (its ``--force`` replaces these, never other files).
LAYOUT = Layout(files=("benchmark.db", "summary.csv", "summary.md", "task_runs.csv",
                       "command.txt"), dirs=("logs", "plots"))
_HINT = ("give a new or empty directory, --force to replace this tool's earlier outputs "
         "there, or --resume to add runs to its campaign")


@dataclass(frozen=True)
class JobRequest:
    """What the command line asked for (``None``: not given)."""

    problem: Path
    planners: str | None = None
    planner_dir: str | None = None
    runs: int | None = None
    time: float | None = None
    seed: int | None = None
    jobs: int = 1
    scheduler: str | None = None
    out: str | None = None
    force: bool = False
    resume: bool = False
    quick: bool = False
    equal_time: bool = False
    simplify: bool = False
    no_task: bool = False
    no_plots: bool = False
    quiet: bool = False
    verbose: bool = False


@dataclass(frozen=True)
class Job:
    """The protocol a job runs (a resumed campaign's, or the request's)."""

    configs: tuple
    runs: int
    time_limit: float
    seed: int
    simplify: bool
    first_run: int = 0
    part: int = 0
    runs_done: tuple[int, ...] = ()
    commands: tuple[str, ...] = ()
    task_trials: int = 0

    @property
    def total_runs(self) -> int:
        return sum(self.runs_done) + self.runs


def config_record(config) -> dict:
    """A planner setup as the manifest records it (JSON)."""
    return {"display_name": config.display_name, "planner": config.planner,
            "params": [[k, v] for k, v in config.params], "factory": config.factory,
            "postprocess": config.postprocess, "post_budget": config.post_budget}


def sha256(path: Path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def output_dir(req: JobRequest, default_root: str | Path | None = None
               ) -> tuple[OutputDir, str]:
    """The job's output directory (not checked yet) and a note for the user."""
    stem = req.problem.stem + ("-equal-time" if req.equal_time else "")
    if req.out:
        mode = "force" if req.force else "resume" if req.resume else "new"
        return OutputDir(req.out, TOOL, LAYOUT, mode, hint=_HINT), ""
    if req.quick and not req.resume:
        path = scratch_dir(stem)
        return (OutputDir(path, TOOL, LAYOUT, "new", hint=_HINT),
                f"--quick without --out: writing into the scratch directory {path}")
    root = Path(default_root) if default_root is not None else Path.cwd()
    path = root / "results" / stem
    note = ""
    if not req.resume and path.is_dir() and any(path.iterdir()):
        note = (f"replacing this tool's earlier outputs in {path} (other files there are "
                "kept; give --out to write elsewhere)")
    return OutputDir(path, TOOL, LAYOUT, "resume" if req.resume else "force",
                     flag="output directory", hint=_HINT), note


def resolve(req: JobRequest, protocol, previous: dict | None, problem_sha: str, available,
            where: str = "") -> Job:
    """The protocol of the job: the request's, or (``--resume``) the campaign's, which the
    request may not contradict.

    Raises
    ------
    UsageError
        One line naming what differs from the campaign being resumed.
    """
    from asdtrrt_ompl.bench.spec import select_planners

    quick = protocol.quick() if req.quick else protocol
    if previous is None:
        configs = select_planners(available, req.planners)
        return Job(tuple(configs), req.runs or quick.runs, req.time or quick.time_limit,
                   0 if req.seed is None else req.seed, req.simplify)
    keys = ("problem sha256", "planners", "time limit", "max iterations", "seed", "simplify",
            "equal time", "runs", "next run", "commands")
    if any(k not in previous for k in keys):
        raise UsageError(f"--resume: the campaign record in {where} is incomplete")

    def differs(what: str) -> UsageError:
        return UsageError(f"--resume: {what} differs from the campaign in {where} (a resumed "
                          "campaign keeps its protocol)")

    if previous["problem sha256"] != problem_sha:
        raise differs(f"the content of {req.problem}")
    if previous["equal time"]:
        raise UsageError(f"--resume: the campaign in {where} is an --equal-time campaign, "
                         "which cannot be extended")
    names = [p["display_name"] for p in previous["planners"]]
    configs = select_planners(available, req.planners or names)
    for config in configs:
        old = next((p for p in previous["planners"] if p["display_name"] == config.display_name),
                   None)
        if old is None or old != config_record(config):
            raise differs(f"the setup of planner {config.display_name}")
    if [c.display_name for c in configs] != names:
        raise differs("the list of planners")
    requested = req.time if req.time is not None else (quick.time_limit if req.quick else None)
    if requested is not None and requested != previous["time limit"]:
        raise differs(f"the time limit ({requested:g} s, not {previous['time limit']:g} s)")
    if req.seed is not None and req.seed != previous["seed"]:
        raise differs(f"the seed ({req.seed}, not {previous['seed']})")
    if req.simplify and not previous["simplify"]:
        raise differs("--simplify")
    if protocol.max_iterations != previous["max iterations"]:
        raise differs("the iteration cap")
    runs = req.runs or (quick.runs if req.quick else previous["runs"][0])
    return Job(tuple(configs), runs, previous["time limit"], previous["seed"],
               previous["simplify"], first_run=previous["next run"],
               part=len(previous["runs"]), runs_done=tuple(previous["runs"]),
               commands=tuple(previous["commands"]),
               task_trials=int(previous.get("task trials", 0)))


def check_experiments(experiments) -> None:
    """Build every experiment's setup once, so that a problem whose query cannot be set up
    (an unreachable key pose: a SegmentError naming it) fails now, in one line."""
    for experiment in experiments:
        try:
            experiment.make_setup()
        except AsdtrrtError:
            raise
        except Exception as exc:  # noqa: BLE001 - any failure to build the query
            text = str(exc).splitlines()[0] if str(exc) else ""
            raise CommandError(f"experiment {experiment.name}: cannot be set up: "
                               f"{type(exc).__name__}: {text}") from exc


def run_job(req: JobRequest, command: str, stop, say: Callable[[str], None],
            default_root: str | Path | None = None) -> int:
    """Run the job; its exit status (0, 1 for a failed job, 2 for bad input found late,
    128 + signal when stopped)."""
    from asdtrrt_ompl.bench.campaign import Campaign, connect, quiet_ompl, run_campaign
    from asdtrrt_ompl.bench.equal_time import run_equal_time
    from asdtrrt_ompl.bench.experiments import load_experiments
    from asdtrrt_ompl.bench.spec import ExperimentSource, select_planners
    from asdtrrt_ompl.planners.configs import default_planner_dir, load_planner_configs

    protocol, experiments = load_experiments(req.problem)
    available = load_planner_configs(req.planner_dir or default_planner_dir())
    select_planners(available, req.planners)  # an unknown name is bad input: say so first
    outputs, note = output_dir(req, default_root)
    outputs.check()
    previous = (outputs.previous or {}).get("meta") if req.resume else None
    job = resolve(req, protocol, previous, sha256(req.problem), available, str(outputs.root))
    # OMPL's global seed can be set once per process, before anything draws from it: this
    # process's is the one the whole task's first trial would set (run_task seeds it so),
    # fixed now because checking the experiments below draws from it.
    from asdtrrt_ompl.planners.seeding import derive_seed, seed_global_rng

    seed_global_rng(derive_seed(job.seed, "whole task", job.task_trials) % (2**31 - 2) + 1)
    check_experiments(experiments)
    if req.scheduler:
        connect(req.scheduler).close()
    outputs.open(meta={
        "problem": str(req.problem.resolve()), "problem sha256": sha256(req.problem),
        "planners": [config_record(c) for c in job.configs], "time limit": job.time_limit,
        "max iterations": protocol.max_iterations, "seed": job.seed,
        "simplify": job.simplify, "equal time": req.equal_time,
        "runs": [*job.runs_done, job.runs], "next run": job.first_run + job.runs,
        "commands": [*job.commands, command], "task trials": job.task_trials})
    if note:
        say(note)
    say(f"writing into {outputs.root}/")
    try:
        outputs.write_text("command.txt", "\n".join([*job.commands, command]) + "\n")
        if not req.verbose:
            quiet_ompl()
        base = Campaign(
            source=ExperimentSource(argument=str(req.problem.resolve())),
            experiments=tuple(e.name for e in experiments), planners=job.configs,
            runs=job.runs, time_limit=job.time_limit, max_iterations=protocol.max_iterations,
            seed=job.seed, out_dir=str(outputs.root), jobs=req.jobs, scheduler=req.scheduler,
            simplify=job.simplify, first_run=job.first_run,
            log_prefix=f"part{job.part}-" if job.part else "", quiet=not req.verbose)
        show = not req.quiet
        if req.equal_time:
            result = run_equal_time(base, stop, show, warn=say, outputs=outputs)
        else:
            result = run_campaign(base, show_progress=show, stop=stop, outputs=outputs)
        return _finish(req, job, protocol, outputs, stop, result, command, say)
    finally:
        outputs.set_status("stopped" if stop.flag.is_set() else "complete")


def _write_csv(outputs: OutputDir, rel: str, table) -> None:
    buffer = io.StringIO()
    table.to_csv(buffer, index=False)
    outputs.write_text(rel, buffer.getvalue())


def _finish(req: JobRequest, job: Job, protocol, outputs: OutputDir, stop, result,
            command: str, say) -> int:
    import pandas as pd

    from asdtrrt_ompl.bench.database import build_database, read_runs
    from asdtrrt_ompl.bench.experiments import problem_kind
    from asdtrrt_ompl.bench.plots import make_plots
    from asdtrrt_ompl.bench.report import CampaignInfo, summary_document, whole_task_markdown
    from asdtrrt_ompl.bench.summary import planner_summary, task_planners

    out = outputs.root
    logs = sorted(p for p in (out / "logs").glob("*.log") if outputs.owned(p))
    stopped = stop.flag.is_set()
    if not logs:
        for _, message, _ in dict.fromkeys(result.errors):
            say(f"error: {message}")
        say("no run finished; nothing recorded")
        return stop.exit_status() if stopped else 1
    with stop.deferred():
        db = build_database(out / "benchmark.db", logs, claim=outputs.claim)
    runs_df = read_runs(db)
    summary = planner_summary(runs_df)
    _write_csv(outputs, "summary.csv", summary)
    info = CampaignInfo(problem_name=req.problem.name, command=command,
                        equal_time=req.equal_time, runs=job.total_runs,
                        time_limit=job.time_limit, initial_step=protocol.initial_step,
                        max_iterations=protocol.max_iterations, seed=job.seed, jobs=req.jobs,
                        scheduler=req.scheduler, stopped=stopped, earlier=job.commands)
    failures = list(result.failures)
    outputs.write_text("summary.md", summary_document(info, summary, runs_df, failures))
    outputs.remove_own_in("plots")  # plots of the database before this part are stale
    if not req.no_plots:
        make_plots(db, out / "plots", claim=outputs.claim)
    if (problem_kind(req.problem) == "roadway" and not req.no_task and not req.equal_time
            and not stopped):
        previous = None
        if job.task_trials and (out / "task_runs.csv").is_file():
            previous = pd.read_csv(out / "task_runs.csv")
        table, task_md = whole_task_markdown(
            req.problem, task_planners(job.configs), job.runs, job.seed, job.time_limit,
            should_stop=stop.flag.is_set, report=say, first_trial=job.task_trials,
            previous=previous)
        _write_csv(outputs, "task_runs.csv", table)
        if len(table):
            outputs.set_meta(**{"task trials": int(table["trial"].max()) + 1})
        outputs.write_text("summary.md", summary_document(info, summary, runs_df, failures,
                                                          task_md))
    for _, message, _ in dict.fromkeys(result.errors):
        say(f"error: {message}")
    say(f"wrote {out}/ (benchmark.db: {len(runs_df)} runs)")
    if stop.flag.is_set():
        return stop.exit_status()
    if result.errors:
        return 2 if all(bad for _, _, bad in result.errors) else 1
    return 1 if failures else 0


__all__ = ["LAYOUT", "TOOL", "Job", "JobRequest", "check_experiments", "config_record",
           "output_dir", "resolve", "run_job"]
