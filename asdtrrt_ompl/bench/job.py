"""A benchmark campaign as ``asdtrrt bench`` / ``benchmark/run.py`` runs it, end to end.

:func:`run_job` checks everything before any work (the problem, the planners, ``--out``, a
resumed campaign's protocol, that every experiment can be set up, that a Dask scheduler
answers), then opens the output directory (:class:`~asdtrrt_ompl.outputs.safe_dir.OutputDir`:
its manifest is what ``--force`` and ``--resume`` recognise), runs the campaign, and hands over
to the report (:mod:`~asdtrrt_ompl.bench.job_report`).  Its parts:

``job_protocol``  the request, and the protocol it resolves to (a resumed campaign's own);
``follow_up``     work the layer above adds after the campaign (the roadway's whole task);
``job_report``    the database, ``summary.csv``, ``summary.md``, ``plots/``, the exit status.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from pathlib import Path

from asdtrrt_ompl.bench.follow_up import FinishedJob, FollowUp, process_seed
from asdtrrt_ompl.bench.job_protocol import (
    Job,
    JobRequest,
    campaign_logs,
    campaign_record,
    left_out_runs,
    resolve,
    sha256,
)
from asdtrrt_ompl.bench.job_report import finish
from asdtrrt_ompl.bench.spec import ProtocolDefaults, select_planners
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


@dataclass(frozen=True)
class _Checked:
    """A job checked before any work: what it runs, on what, and where it writes."""

    request: JobRequest
    source: object
    defaults: ProtocolDefaults
    experiments: tuple
    outputs: OutputDir
    note: str
    job: Job
    left_out: tuple
    meta: dict


def _check(req: JobRequest, default_root: str | Path | None,
           follow_ups: Sequence[FollowUp], should_stop: Callable[[], bool] = lambda: False
           ) -> _Checked:
    """Check everything before any work (the problem, the planners, ``--out``, a resumed
    campaign's protocol, the experiments, the Dask scheduler and a worker of it, waited for
    until ``should_stop()``); change nothing on disk."""
    from asdtrrt_ompl.bench.dask_scheduler import connect, wait_for_workers
    from asdtrrt_ompl.bench.problem_file import load_experiments
    from asdtrrt_ompl.bench.summary import ASDTRRT
    from asdtrrt_ompl.planners.configs import default_planner_dir, load_planner_configs
    from asdtrrt_ompl.planners.seeding import seed_global_rng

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
    seed = process_seed(follow_ups, job, meta)
    if seed is not None:
        seed_global_rng(seed)
    if not defaults.experiments_checked:
        check_experiments(experiments)
    if req.equal_time and not any(c.display_name == ASDTRRT for c in job.configs):
        raise UsageError(f"--equal-time needs the planner {ASDTRRT} in --planners")
    if req.scheduler:
        client = connect(req.scheduler, should_stop=should_stop)
        try:
            wait_for_workers(client, req.scheduler, should_stop=should_stop)
        finally:
            client.close()
    return _Checked(req, source, defaults, tuple(experiments), outputs, note, job, left_out, meta)


def run_job(req: JobRequest, command: str, stop, say: Callable[[str], None],
            default_root: str | Path | None = None, follow_ups: Sequence[FollowUp] = ()
            ) -> int:
    """Run the job, then its ``follow_ups``; its exit status (0, 1 for a failed job, 2 for
    bad input found late, 128 + signal when stopped)."""
    checked = _check(req, default_root, follow_ups, stop.flag.is_set)
    req, job, outputs = checked.request, checked.job, checked.outputs
    outputs.open(meta=campaign_record(req, job, command, checked.meta))
    if checked.note:
        say(checked.note)
    say(f"writing into {outputs.root}/")
    if checked.left_out:
        say(f"resuming: {sum(len(items) for _, items in checked.left_out)} runs the earlier "
            f"stop left out, then {job.protocol.runs} new runs per planner")
    failed = True
    try:
        result = _run_campaign(checked, command, stop, say)
        done = FinishedJob(req, job, outputs, checked.meta, stop.flag.is_set, say)
        experiments = checked.experiments
        shared = ", ".join(f"{k} {v}" for k, v in experiments[0].settings.items()) \
            if experiments else ""
        status = finish(done, checked.defaults, stop, result, command, follow_ups, shared)
        failed = False
        return status
    except AsdtrrtError:
        if not _recorded_runs(outputs):
            # Bad input found late, before any run: leave nothing behind, so the corrected
            # command is not refused as "not empty".
            outputs.rollback()
        raise
    finally:
        # Complete only when the report was written: a job that failed on the way (a full
        # disk while building the database, say) keeps its runs, listed as a stopped job's.
        if outputs.locked:
            try:
                outputs.set_status("stopped" if failed or stop.flag.is_set() else "complete")
            except OSError:
                if not failed:
                    raise
                # the disk is full: the error being handled is what the user hears of


def _run_campaign(checked: _Checked, command: str, stop, say: Callable[[str], None]):
    """Write ``command.txt`` (and a family's scenes), then run the campaign (its equal-time
    form with ``--equal-time``); the campaign's result."""
    from asdtrrt_ompl.bench.campaign import Campaign, quiet_ompl, run_campaign
    from asdtrrt_ompl.bench.equal_time import run_equal_time
    from asdtrrt_ompl.bench.problem_file import family_source

    req, job, outputs = checked.request, checked.job, checked.outputs
    outputs.write_text("command.txt", "\n".join([*job.commands, command]) + "\n")
    if not req.verbose:
        quiet_ompl()
    source = family_source(req.problem, req.quick, lambda name, text: outputs.write_text(
        f"{SCENES}/{name}", text)) or checked.source
    base = Campaign(
        source=source,
        experiments=tuple(e.name for e in checked.experiments), planners=job.configs,
        protocol=job.protocol, out_dir=str(outputs.root), jobs=req.jobs,
        scheduler=req.scheduler, first_run=job.first_run, missing=checked.left_out,
        log_prefix=f"part{job.part}-" if job.part else "", quiet=not req.verbose)
    show = not req.quiet
    if req.equal_time:
        return run_equal_time(base, stop, show, warn=say, outputs=outputs)
    return run_campaign(base, show_progress=show, stop=stop, outputs=outputs)


def _recorded_runs(outputs: OutputDir) -> bool:
    """Whether a log of this campaign (any part) holds a run."""
    return any(p.stat().st_size for p in campaign_logs(outputs))


__all__ = ["DIRS", "FILES", "SCENES", "TOOL", "check_experiments", "experiment_source", "layout",
           "local_workers", "output_dir", "run_job"]
