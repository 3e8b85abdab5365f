"""What a benchmark job runs: the request, and the protocol it resolves to.

A new campaign takes its planners and :class:`~asdtrrt_ompl.bench.spec.RunProtocol` from the
command line and the problem file (:func:`resolve`).  A resumed campaign (``--resume``) keeps
the protocol its output directory's manifest records (:func:`campaign_record`: problem file
content, planner setups, the protocol but its runs); options that contradict it are refused.
Its runs are numbered after the campaign's last, and the runs an earlier stop left out are
found in its logs (:func:`left_out_runs`).
"""

from __future__ import annotations

import hashlib
from collections.abc import Sequence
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
    select_planners,
)
from asdtrrt_ompl.errors import UsageError
from asdtrrt_ompl.outputs.safe_dir import OutputDir
from asdtrrt_ompl.problem.limits import MAX_RUNS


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


def robot_record(req: JobRequest) -> dict:
    """The manifest's record of ``--robot-urdf`` (nothing without it)."""
    if req.robot_urdf is None:
        return {}
    return {"robot urdf": str(Path(req.robot_urdf).resolve()),
            "robot urdf sha256": sha256(Path(req.robot_urdf))}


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


def campaign_record(req: JobRequest, job: Job, command: str, meta: dict) -> dict:
    """The manifest's record of the campaign (what :func:`resolve` reads back on
    ``--resume``), over ``meta``: a resumed campaign's entries (its follow-ups' among them)."""
    return {**meta,
            "problem": str(req.problem.resolve()), "problem sha256": sha256(req.problem),
            **robot_record(req),
            "planners": [config_record(c) for c in job.configs],
            **protocol_record(job.protocol), "equal time": req.equal_time,
            "runs": [*job.runs_done, job.protocol.runs],
            "next run": job.first_run + job.protocol.runs,
            "commands": [*job.commands, command]}


def resolve(req: JobRequest, defaults: ProtocolDefaults, previous: dict | None,
            problem_sha: str, available, where: str = "") -> Job:
    """The job: the request's planners and protocol, or (``--resume``) the campaign's, which
    the request may not contradict (it may add runs).

    Raises
    ------
    UsageError
        One line naming what differs from the campaign being resumed.
    """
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
    job = Job(tuple(configs), replace(recorded, runs=asked.get("runs", recorded.runs)),
              first_run=previous["next run"], part=len(previous["runs"]),
              runs_done=tuple(previous["runs"]), commands=tuple(previous["commands"]))
    if job.first_run + job.protocol.runs > MAX_RUNS:
        raise UsageError(f"--resume: {job.protocol.runs} more runs would make "
                         f"{job.first_run + job.protocol.runs} in the campaign in {where}; a "
                         f"campaign holds at most {MAX_RUNS} runs per planner and experiment")
    return job


def campaign_logs(outputs: OutputDir) -> list[Path]:
    """The campaign's logs in ``outputs`` (every part), in name order."""
    return sorted(p for p in (outputs.root / "logs").glob("*.log") if outputs.owned(p))


def left_out_runs(outputs: OutputDir, job: Job, experiments: Sequence[str]
                  ) -> tuple[tuple[str, tuple[tuple[int, int], ...]], ...]:
    """The runs ``0 … job.first_run - 1`` of every experiment and planner that no log of the
    campaign in ``outputs`` holds (a stop left them out), as ``(experiment, ((run, planner
    index), ...))`` in run order."""
    import tempfile

    from asdtrrt_ompl.bench.database import build_database, read_runs

    logs = campaign_logs(outputs)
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


__all__ = ["Job", "JobRequest", "campaign_logs", "campaign_record", "config_record",
           "left_out_runs", "resolve", "robot_record", "sha256"]
