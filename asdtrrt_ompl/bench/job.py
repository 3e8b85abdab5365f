"""A benchmark campaign as ``asdtrrt bench`` / ``benchmark/run.py`` runs it, end to end.

:func:`run_job` checks everything before any work (the problem, the planners, ``--out``, a
resumed campaign's protocol, that every experiment can be set up, that a Dask scheduler
answers), then opens the output directory (:class:`~asdtrrt_ompl.outputs.safe_dir.OutputDir`:
its manifest is what ``--force`` and ``--resume`` recognise), runs the campaign, and writes
the database (from every log of the campaign, earlier parts included), ``summary.csv``,
``summary.md`` and ``plots/``.  Work the layer above adds after the campaign (the roadway's
whole task, say) comes as :class:`FollowUp` objects: they run in the job's process and add
their own files and a section of ``summary.md``.

A resumed campaign (``--resume``) keeps the protocol recorded in the manifest (problem file
content, planner setups, the :class:`~asdtrrt_ompl.bench.spec.RunProtocol` but its runs);
options that contradict it are refused.  Its runs are numbered after the campaign's last,
its logs are a new part (``logs/partN-*.log``), and the manifest entries of its follow-ups
are carried over (so a follow-up can continue its own numbering).
"""

from __future__ import annotations

import abc
import hashlib
import io
import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass, fields, replace
from pathlib import Path
from typing import Any

from asdtrrt_ompl.bench.spec import (
    ProtocolDefaults,
    RunProtocol,
    describe_field,
    protocol_from_record,
    protocol_keys,
    protocol_record,
)
from asdtrrt_ompl.errors import AsdtrrtError, CommandError, UsageError
from asdtrrt_ompl.outputs.safe_dir import Layout, OutputDir, scratch_dir

TOOL = "asdtrrt bench"
#: Where the benchmark writes (its ``--force`` replaces these, never other files), besides
#: its follow-ups' files.
FILES = ("benchmark.db", "summary.csv", "summary.md", "command.txt")
DIRS = ("logs", "plots")
#: Where a roadway family's job writes its scenes (the workers read them there).
SCENES = "scenes"
_HINT = ("give a new or empty directory, --force to replace this tool's earlier outputs "
         "there, or --resume to add runs to its campaign")


@dataclass(frozen=True)
class JobRequest:
    """What the command line asked for.

    ``protocol`` holds the :class:`~asdtrrt_ompl.bench.spec.RunProtocol` fields the command
    line set, as ``(field name, value)`` pairs; the others come from the problem file (its
    quick preset with ``quick``) or, with ``resume``, from the campaign.
    """

    problem: Path
    planners: str | None = None
    planner_dir: str | None = None
    protocol: tuple[tuple[str, Any], ...] = ()
    jobs: int = 1
    scheduler: str | None = None
    out: str | None = None
    force: bool = False
    resume: bool = False
    quick: bool = False
    equal_time: bool = False
    no_plots: bool = False
    quiet: bool = False
    verbose: bool = False
    robot_urdf: Path | None = None


def experiment_source(req: JobRequest):
    """Where workers rebuild the experiments: the problem file, or (``--robot-urdf``) the
    problem with its arm replaced."""
    from asdtrrt_ompl.bench.problem_file import robot_source_argument
    from asdtrrt_ompl.bench.spec import ExperimentSource

    if req.robot_urdf is None:
        return ExperimentSource(argument=str(req.problem.resolve()))
    return ExperimentSource(loader="asdtrrt_ompl.bench.problem_file:load_experiments_with_robot",
                            argument=robot_source_argument(req.problem, req.robot_urdf))


def local_workers(req: JobRequest) -> int:
    """Processes for this machine's own parallel work (drawing a family's scenes, the whole
    task): ``--jobs`` here, one per CPU when a Dask scheduler takes the runs."""
    cpus = os.cpu_count() or 1
    return max(1, cpus if req.scheduler else min(req.jobs, cpus))


def robot_record(req: JobRequest) -> dict:
    """The manifest's record of ``--robot-urdf`` (nothing without it)."""
    if req.robot_urdf is None:
        return {}
    return {"robot urdf": str(Path(req.robot_urdf).resolve()),
            "robot urdf sha256": sha256(Path(req.robot_urdf))}


@dataclass(frozen=True)
class Job:
    """What a job runs: the planners and the protocol (a resumed campaign's, or the
    request's), and where it continues the campaign."""

    configs: tuple
    protocol: RunProtocol
    first_run: int = 0
    part: int = 0
    runs_done: tuple[int, ...] = ()
    commands: tuple[str, ...] = ()

    @property
    def total_runs(self) -> int:
        return sum(self.runs_done) + self.protocol.runs


@dataclass(frozen=True)
class FinishedJob:
    """What a :class:`FollowUp` gets once the campaign is done: the job, where it wrote,
    and how to talk to the user.

    Attributes
    ----------
    request : JobRequest
    job : Job
    outputs : OutputDir
        The job's output directory (open; claim files there before writing them).
    meta : dict
        The manifest entries of the campaign being resumed (empty for a new campaign).
    should_stop : callable
        True once a stop was requested (poll it between pieces of work).
    say : callable
        Prints one line for the user.
    """

    request: JobRequest
    job: Job
    outputs: OutputDir
    meta: dict
    should_stop: Callable[[], bool]
    say: Callable[[str], None]


class FollowUp(abc.ABC):
    """Work a job does in its own process after its campaign, owned by the layer above
    ``bench/``, which passes it to :func:`run_job`.

    It runs only when the campaign was not stopped and :meth:`wanted` says so, writes its
    own files (listed in :attr:`files`, part of the job's output layout) and keeps its own
    manifest entries (``outputs.set_meta``; a resumed job carries them over).
    """

    #: Files it writes into the output directory.
    files: tuple[str, ...] = ()
    #: Its section leads ``summary.md`` (before the campaign's tables) instead of following.
    leads: bool = False

    def process_seed(self, job: Job, meta: dict) -> int | None:
        """OMPL's global seed the job's process must have for this work, or None.

        The job fixes it before anything draws from OMPL's global RNG (checking the
        experiments does), since it can be set only once per process; ``meta`` as in
        :class:`FinishedJob`.
        """
        return None

    def wanted(self, request: JobRequest, kind: str) -> bool:
        """Whether it runs for ``request`` on a problem of ``kind`` (``"roadway"``, ...)."""
        return True

    @abc.abstractmethod
    def run(self, done: FinishedJob) -> str:
        """Do the work; return a section of ``summary.md`` (Markdown, "" for none)."""


def config_record(config) -> dict:
    """A planner setup as the manifest records it (JSON)."""
    record = {"display_name": config.display_name, "planner": config.planner,
              "params": [[k, v] for k, v in config.params], "factory": config.factory,
              "postprocess": config.postprocess, "post_budget": config.post_budget}
    if config.seed_group is not None:  # absent otherwise: older records stay equal
        record["seed_group"] = config.seed_group
    return record


def sha256(path: Path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def layout(follow_ups: Sequence[FollowUp] = (), dirs: tuple[str, ...] = ()) -> Layout:
    """Where a job with ``follow_ups`` writes (and in ``dirs``: a family's ``scenes``)."""
    return Layout(files=FILES + tuple(f for fu in follow_ups for f in fu.files),
                  dirs=DIRS + dirs)


def output_dir(req: JobRequest, default_root: str | Path | None = None,
               follow_ups: Sequence[FollowUp] = ()) -> tuple[OutputDir, str]:
    """The job's output directory (not checked yet) and a note for the user."""
    from asdtrrt_ompl.bench.problem_file import problem_kind

    where = layout(follow_ups, (SCENES,) if problem_kind(req.problem) == "family" else ())
    stem = req.problem.stem + ("-equal-time" if req.equal_time else "")
    if req.out:
        mode = "force" if req.force else "resume" if req.resume else "new"
        return OutputDir(req.out, TOOL, where, mode, hint=_HINT), ""
    if req.quick and not req.resume:
        path = scratch_dir(stem)
        return (OutputDir(path, TOOL, where, "new", hint=_HINT),
                f"--quick without --out: writing into the scratch directory {path}")
    root = Path(default_root) if default_root is not None else Path.cwd()
    path = root / "results" / stem
    note = ""
    if not req.resume and path.is_dir() and any(path.iterdir()):
        note = (f"replacing this tool's earlier outputs in {path} (other files there are "
                "kept; give --out to write elsewhere)")
    return OutputDir(path, TOOL, where, "resume" if req.resume else "force",
                     flag="output directory", hint=_HINT), note


def resolve(req: JobRequest, defaults: ProtocolDefaults, previous: dict | None,
            problem_sha: str, available, where: str = "") -> Job:
    """The job: the request's planners and protocol, or (``--resume``) the campaign's, which
    the request may not contradict (it may add runs).

    Raises
    ------
    UsageError
        One line naming what differs from the campaign being resumed.
    """
    from asdtrrt_ompl.bench.spec import select_planners

    base = defaults.quick() if req.quick else defaults.protocol
    given = dict(req.protocol)
    if previous is None:
        configs = select_planners(available, req.planners)
        return Job(tuple(configs), replace(base, **given))
    keys = ("problem sha256", "planners", *protocol_keys(), "equal time", "runs", "next run",
            "commands")
    if any(k not in previous for k in keys):
        raise UsageError(f"--resume: the campaign record in {where} is incomplete")

    def differs(what: str) -> UsageError:
        return UsageError(f"--resume: {what} differs from the campaign in {where} (a resumed "
                          "campaign keeps its protocol)")

    if previous["problem sha256"] != problem_sha:
        raise differs(f"the content of {req.problem}")
    recorded_arm = {k: previous[k] for k in ("robot urdf", "robot urdf sha256") if k in previous}
    if recorded_arm != robot_record(req):
        raise differs("the arm (--robot-urdf and its content)")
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
    recorded = protocol_from_record(previous, runs=previous["runs"][0])
    # What this request sets: the problem's iteration cap, the quick preset's runs and time
    # limit, the options given.  Only the runs (the runs to add) may differ.
    asked = {"max_iterations": defaults.protocol.max_iterations}
    if req.quick:
        asked.update(runs=base.runs, time_limit=base.time_limit)
    asked.update(given)
    for f in fields(RunProtocol):
        old = getattr(recorded, f.name)
        if f.name != "runs" and f.name in asked and asked[f.name] != old:
            what, new_text = describe_field(f.name, asked[f.name])
            raise differs(f"{what} ({new_text}, not {describe_field(f.name, old)[1]})")
    return Job(tuple(configs), replace(recorded, runs=asked.get("runs", recorded.runs)),
               first_run=previous["next run"], part=len(previous["runs"]),
               runs_done=tuple(previous["runs"]), commands=tuple(previous["commands"]))


def left_out_runs(outputs: OutputDir, job: Job, experiments: Sequence[str]
                  ) -> tuple[tuple[str, tuple[tuple[int, int], ...]], ...]:
    """The runs ``0 … job.first_run - 1`` of every experiment and planner that no log of the
    campaign in ``outputs`` holds (a stop left them out), as ``(experiment, ((run, planner
    index), ...))`` in run order."""
    import tempfile

    from asdtrrt_ompl.bench.database import build_database, read_runs

    logs = sorted(p for p in (outputs.root / "logs").glob("*.log") if outputs.owned(p))
    done: set[tuple[str, str, int]] = set()
    if logs:
        with tempfile.TemporaryDirectory(prefix="asdtrrt-resume-") as tmp:
            runs = read_runs(build_database(Path(tmp) / "done.db", logs))
        done = {(str(e), str(p), int(r)) for e, p, r in
                zip(runs["experiment"], runs["planner"], runs["run"], strict=True)}
    names = [c.display_name for c in job.configs]
    out = []
    for experiment in experiments:
        items = tuple((run, i) for run in range(job.first_run) for i, name in enumerate(names)
                      if (experiment, name, run) not in done)
        if items:
            out.append((experiment, items))
    return tuple(out)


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
            default_root: str | Path | None = None, follow_ups: Sequence[FollowUp] = ()
            ) -> int:
    """Run the job, then its ``follow_ups``; its exit status (0, 1 for a failed job, 2 for
    bad input found late, 128 + signal when stopped)."""
    from asdtrrt_ompl.bench.campaign import Campaign, connect, quiet_ompl, run_campaign
    from asdtrrt_ompl.bench.equal_time import run_equal_time
    from asdtrrt_ompl.bench.problem_file import family_source, load_experiments
    from asdtrrt_ompl.bench.spec import select_planners
    from asdtrrt_ompl.bench.summary import ASDTRRT
    from asdtrrt_ompl.planners.configs import default_planner_dir, load_planner_configs

    asked_clearance = dict(req.protocol).get("clearance")
    source = experiment_source(req)
    defaults, experiments = load_experiments(req.problem, asked_clearance, req.robot_urdf,
                                             quick=req.quick, workers=local_workers(req))
    if not req.planners and defaults.planners:  # the problem's own default set
        req = replace(req, planners=",".join(defaults.planners))
    available = load_planner_configs(req.planner_dir or default_planner_dir())
    select_planners(available, req.planners)  # an unknown name is bad input: say so first
    outputs, note = output_dir(req, default_root, follow_ups)
    outputs.check()
    previous = (outputs.previous or {}).get("meta") if req.resume else None
    job = resolve(req, defaults, previous, sha256(req.problem), available, str(outputs.root))
    if job.protocol.clearance != asked_clearance:   # a resumed campaign's own clearance
        _, experiments = load_experiments(req.problem, job.protocol.clearance, req.robot_urdf,
                                          quick=req.quick, workers=local_workers(req))
    left_out = left_out_runs(outputs, job, [e.name for e in experiments]) if previous else ()
    if left_out and "runs" not in dict(req.protocol):
        # Resuming a stopped campaign: fill what the stop left out, add no new runs.
        job = replace(job, protocol=replace(job.protocol, runs=0))
    meta = dict(previous or {})
    # OMPL's global seed can be set once per process, before anything draws from it: the
    # one a follow-up needs (the whole task's first trial), fixed now because checking the
    # experiments below draws from it.
    from asdtrrt_ompl.planners.seeding import seed_global_rng

    seeds = [s for s in (f.process_seed(job, meta) for f in follow_ups) if s is not None]
    if seeds:
        seed_global_rng(seeds[0])
    if not defaults.experiments_checked:
        check_experiments(experiments)
    if req.equal_time and not any(c.display_name == ASDTRRT for c in job.configs):
        raise UsageError(f"--equal-time needs the planner {ASDTRRT} in --planners")
    if req.scheduler:
        connect(req.scheduler).close()
    outputs.open(meta={
        **meta,  # a resumed campaign's follow-up entries
        "problem": str(req.problem.resolve()), "problem sha256": sha256(req.problem),
        **robot_record(req),
        "planners": [config_record(c) for c in job.configs],
        **protocol_record(job.protocol), "equal time": req.equal_time,
        "runs": [*job.runs_done, job.protocol.runs],
        "next run": job.first_run + job.protocol.runs, "commands": [*job.commands, command]})
    if note:
        say(note)
    say(f"writing into {outputs.root}/")
    if left_out:
        say(f"resuming: {sum(len(items) for _, items in left_out)} runs the earlier stop left "
            f"out, then {job.protocol.runs} new runs per planner")
    try:
        outputs.write_text("command.txt", "\n".join([*job.commands, command]) + "\n")
        if not req.verbose:
            quiet_ompl()
        source = family_source(req.problem, req.quick, lambda name, text: outputs.write_text(
            f"{SCENES}/{name}", text)) or source
        base = Campaign(
            source=source,
            experiments=tuple(e.name for e in experiments), planners=job.configs,
            protocol=job.protocol, out_dir=str(outputs.root), jobs=req.jobs,
            scheduler=req.scheduler, first_run=job.first_run, missing=left_out,
            log_prefix=f"part{job.part}-" if job.part else "", quiet=not req.verbose)
        show = not req.quiet
        if req.equal_time:
            result = run_equal_time(base, stop, show, warn=say, outputs=outputs)
        else:
            result = run_campaign(base, show_progress=show, stop=stop, outputs=outputs)
        done = FinishedJob(req, job, outputs, meta, stop.flag.is_set, say)
        shared = ", ".join(f"{k} {v}" for k, v in experiments[0].settings.items()) \
            if experiments else ""
        return _finish(done, defaults, stop, result, command, follow_ups, shared)
    except AsdtrrtError:
        if not _recorded_runs(outputs):
            # Bad input found late, before any run: leave nothing behind, so the corrected
            # command is not refused as "not empty".
            outputs.rollback()
        raise
    finally:
        if outputs.locked:
            outputs.set_status("stopped" if stop.flag.is_set() else "complete")


def _recorded_runs(outputs: OutputDir) -> bool:
    """Whether a log of this campaign (any part) holds a run."""
    logs = outputs.root / "logs"
    return logs.is_dir() and any(p.stat().st_size for p in logs.glob("*.log")
                                 if outputs.owned(p))


def run_counts(runs_df, names: Sequence[str]) -> tuple[tuple[str, int], ...]:
    """Finished runs of each planner in ``names`` (over every experiment) in the database."""
    have = runs_df["planner"].value_counts() if len(runs_df) else {}
    return tuple((name, int(have.get(name, 0))) for name in names)


def write_csv(outputs: OutputDir, rel: str, table) -> None:
    """Write the DataFrame ``table`` as ``rel`` in ``outputs`` (no index column)."""
    buffer = io.StringIO()
    table.to_csv(buffer, index=False)
    outputs.write_text(rel, buffer.getvalue())


def _finish(done: FinishedJob, defaults: ProtocolDefaults, stop, result, command: str,
            follow_ups: Sequence[FollowUp], shared: str = "") -> int:
    from asdtrrt_ompl.bench.database import build_database, read_runs
    from asdtrrt_ompl.bench.plots import make_plots
    from asdtrrt_ompl.bench.problem_file import problem_kind
    from asdtrrt_ompl.bench.report import CampaignInfo, summary_document
    from asdtrrt_ompl.bench.summary import planner_summary

    req, job, outputs, say = done.request, done.job, done.outputs, done.say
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
    write_csv(outputs, "summary.csv", summary)
    counts = run_counts(runs_df, [c.display_name for c in job.configs])
    expected = job.total_runs * max(1, runs_df["experiment"].nunique())
    short = any(n < expected for _, n in counts)
    info = CampaignInfo(problem_name=req.problem.name, command=command,
                        equal_time=req.equal_time, protocol=job.protocol,
                        total_runs=job.total_runs, initial_step=defaults.initial_step,
                        jobs=req.jobs, scheduler=req.scheduler, stopped=stopped or short,
                        earlier=job.commands,
                        run_counts=counts if (stopped or short) else (),
                        expected_runs=expected, shared=shared)
    failures = list(result.failures)
    outputs.write_text("summary.md", summary_document(info, summary, runs_df, failures))
    outputs.remove_own_in("plots")  # plots of the database before this part are stale
    if not req.no_plots:
        make_plots(db, out / "plots", claim=outputs.claim)
    if not stopped:
        kind = problem_kind(req.problem)
        done_sections = [(f.leads, text) for f in follow_ups
                         if f.wanted(req, kind) and (text := f.run(done))]
        sections = [text for leads, text in done_sections if not leads]
        leading = [text for leads, text in done_sections if leads]
        if stop.flag.is_set():  # stopped during the follow-ups: their sections are partial
            info = replace(info, stopped=True)
            sections.append("(stopped by a signal during this work: the sections above hold "
                            "what finished)")
        if sections or leading:
            outputs.write_text("summary.md", summary_document(info, summary, runs_df,
                                                              failures, sections, leading))
    for _, message, _ in dict.fromkeys(result.errors):
        say(f"error: {message}")
    say(f"wrote {out}/ (benchmark.db: {len(runs_df)} runs)")
    if stop.flag.is_set():
        return stop.exit_status()
    if result.errors:
        return 2 if all(bad for _, _, bad in result.errors) else 1
    return 1 if failures else 0


__all__ = ["DIRS", "FILES", "SCENES", "TOOL", "FinishedJob", "FollowUp", "Job", "JobRequest",
           "check_experiments", "config_record", "layout", "left_out_runs", "local_workers",
           "output_dir", "resolve", "run_counts", "run_job", "write_csv"]
