"""The scan-scale study: does a roadway scan of any size plan at a cost that does not grow
with its point count, with outputs that stay small?

``benchmark/scan_scale.py`` is its front end.  For every size (6 thousand to 30 million
points by default) it writes a synthetic scan (:mod:`.scans`: the roadway's surfaces, the
rock bulge and clutter near the pipe's way, in chunks) into a private scratch directory,
gives it to a copy of the problem as ``scene.point_cloud.file``, and runs, each in its own
process (:mod:`.children`): the load probe (:mod:`.probe`: the problem read and its scene
built), ``asdtrrt check``, ``asdtrrt plan`` and the clearance probe (the plan's least
distance to the raw points).  It measures each one's wall time and peak RSS, the planner's
time (``summary.json``) and the size of ``replay.html``, writes ``scan_scale.csv`` and
``summary.md`` (:mod:`.report`, with every target's verdict) into ``--out``, and the
children's logs into ``--out/logs/``.  The scans and the plans' directories are deleted at
the end (``--keep-scans`` keeps them and names the directory).

Progress is one line per step on stderr.  The first SIGINT or SIGTERM stops after the step
in progress; the sizes done are written.
"""

from __future__ import annotations

import csv
import io
import json
import shutil
import sys
import time
from pathlib import Path

import yaml

from asdtrrt_ompl.errors import UsageError
from asdtrrt_ompl.outputs.safe_dir import OutputDir
from asdtrrt_ompl.outputs.scratch import scratch_dir
from asdtrrt_ompl.studies.campaign_dir import run_in_outputs
from asdtrrt_ompl.studies.scan_scale.children import child_env, python_argv, run_child
from asdtrrt_ompl.studies.scan_scale.report import COLUMNS, summary_markdown, verdicts
from asdtrrt_ompl.studies.scan_scale.scans import write_scan
from asdtrrt_ompl.studies.scan_scale.study import LOGS, PROG, ScanScaleStudy, layout

#: The package's root (children import the package from there).
PACKAGE_ROOT = Path(__file__).resolve().parents[3]
#: Name in progress lines.
NAME = "scan_scale.py"


def say(text: str) -> None:
    print(f"{NAME}: {text}", file=sys.stderr, flush=True)


def scan_problem(base: Path, scan: Path, out: Path) -> Path:
    """A copy of the problem file ``base`` whose ``scene.point_cloud`` is the scan file
    ``scan`` (in mm) at the base's resolution (50 mm when the base has no cloud), written to
    ``out``.  Paths of the base that are relative stay relative to its directory."""
    data = yaml.safe_load(base.read_text(encoding="utf-8"))
    if not isinstance(data, dict) or not isinstance(data.get("scene"), dict):
        raise UsageError(f"--problem {base}: not a roadway problem (no scene section)")
    cloud = data["scene"].get("point_cloud") or {}
    resolution = cloud.get("resolution", 50) if isinstance(cloud, dict) else 50
    # The study's files are in mm (scans.py), stated as a user states a scan's unit: LAS's
    # default unit is the metre.
    data["scene"]["point_cloud"] = {"file": str(scan.resolve()), "unit": "mm",
                                    "resolution": resolution}
    robot = data.get("robot")
    if isinstance(robot, dict) and isinstance(robot.get("urdf"), str):
        robot["urdf"] = str((base.parent / robot["urdf"]).resolve())
    if isinstance(data["scene"].get("moveit_scene"), str):
        data["scene"]["moveit_scene"] = str((base.parent / data["scene"]["moveit_scene"])
                                            .resolve())
    out.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
    return out


def measure_size(study: ScanScaleStudy, points: int, work: Path, logs: Path) -> dict:
    """Write the scan of ``points`` and run every child on it; the table's row."""
    row: dict = {k: None for k in COLUMNS}
    row["points"] = points
    env = child_env(PACKAGE_ROOT)
    scan = work / f"scan-{points}.{study.scan_format}"
    started = time.perf_counter()
    say(f"{points:,} points: writing {scan.name}")
    write_scan(scan, _scene_spec(study.problem), points, study.seed, study.scan_format)
    row["file_mb"] = scan.stat().st_size / 1e6
    say(f"{points:,} points: {row['file_mb']:.1f} MB written in "
        f"{time.perf_counter() - started:.1f} s")
    problem = scan_problem(study.problem, scan, work / f"scan-{points}.yaml")
    stem = logs / f"{points}"
    failures = []

    load = run_child(python_argv("-m", "asdtrrt_ompl.studies.scan_scale.probe", "load",
                                 str(problem)), stem.with_name(f"{points}-load"), env)
    if load.ok:
        probe = json.loads(load.stdout.strip().splitlines()[-1])
        row["load_s"], row["octree_leaves"] = probe["load_s"], probe["octree_leaves"]
        say(f"{points:,} points: load {row['load_s']:.1f} s, {row['octree_leaves']:,} "
            "OcTree leaves")
    else:
        failures.append(f"load: {load.reason()}")
        say(f"{points:,} points: load failed: {load.reason()}")

    check = run_child(python_argv("-m", "asdtrrt_ompl", "check", str(problem)),
                      stem.with_name(f"{points}-check"), env)
    row.update(check_status=check.status, check_wall_s=check.wall_s,
               check_rss_mb=check.peak_rss_mb)
    say(f"{points:,} points: check {'ok' if check.ok else 'FAILED'} in {check.wall_s:.1f} s, "
        f"{check.peak_rss_mb:.0f} MB")
    if not check.ok:
        failures.append(f"check: {check.reason()}")

    plan_dir = work / f"plan-{points}"
    plan = run_child(python_argv("-m", "asdtrrt_ompl", "plan", str(problem), "--seed",
                                 str(study.seed), "--out", str(plan_dir)),
                     stem.with_name(f"{points}-plan"), env)
    row.update(plan_status=plan.status, plan_wall_s=plan.wall_s, plan_rss_mb=plan.peak_rss_mb)
    if row["load_s"] is not None:
        row["plan_after_load_s"] = plan.wall_s - row["load_s"]
    if plan.ok:
        summary = json.loads((plan_dir / "summary.json").read_text(encoding="utf-8"))
        row["planner_s"] = summary.get("planning_time_s")
        replay = plan_dir / "replay.html"
        row["replay_mb"] = replay.stat().st_size / 1e6 if replay.is_file() else None
        say(f"{points:,} points: plan ok in {plan.wall_s:.1f} s (planner "
            f"{row['planner_s']:.2f} s), {plan.peak_rss_mb:.0f} MB, replay.html "
            f"{row['replay_mb'] or 0:.1f} MB")
        near = run_child(python_argv("-m", "asdtrrt_ompl.studies.scan_scale.probe",
                                     "clearance", str(problem), str(plan_dir), str(scan)),
                         stem.with_name(f"{points}-clearance"), env)
        if near.ok:
            measured = json.loads(near.stdout.strip().splitlines()[-1])
            row.update(least_cloud_clearance_mm=measured["least_cloud_clearance_mm"],
                       cloud_required_mm=measured["required_mm"],
                       cloud_clearance_body=measured["body"])
            say(f"{points:,} points: least clearance to the raw points "
                f"{row['least_cloud_clearance_mm']:.1f} mm ({measured['body']}, needs "
                f"{measured['required_mm']:.1f} mm)")
        else:
            failures.append(f"clearance: {near.reason()}")
    else:
        failures.append(f"plan: {plan.reason()}")
        say(f"{points:,} points: plan FAILED in {plan.wall_s:.1f} s: {plan.reason()}")
    row["failure"] = "; ".join(failures)
    if not study.keep_scans:
        scan.unlink()
        shutil.rmtree(plan_dir, ignore_errors=True)
    return row


def _scene_spec(problem: Path):
    from asdtrrt_ompl.problem.roadway import load_problem

    return load_problem(problem).scene


def table_csv(rows: list[dict]) -> str:
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=COLUMNS, lineterminator="\n")
    writer.writeheader()
    for r in rows:
        writer.writerow({k: ("" if r.get(k) is None else r[k]) for k in COLUMNS})
    return buf.getvalue()


def run_in(study: ScanScaleStudy, out: Path, force: bool) -> int:
    """Run ``study`` into the directory ``out`` (new or empty; ``force``: replace this
    study's earlier outputs there); the exit status."""
    _scene_spec(study.problem)            # a problem that does not load: refused first
    outputs = OutputDir(out, PROG, layout(), mode="force" if force else "new",
                        hint="give a new or empty directory, or --force to replace this "
                        "tool's own outputs there").check()
    return run_in_outputs(outputs, study.command,
                          lambda stop: run_scan_scale(study, outputs, stop))


def run_scan_scale(study: ScanScaleStudy, outputs, stop) -> int:
    """Every size, then the study's files; the exit status (0 when every size was run,
    whatever the verdicts, which ``summary.md`` gives; the signal's after a stop)."""
    outputs.write_text("command.txt", study.command + "\n")
    logs = outputs.root / LOGS
    logs.mkdir(exist_ok=True)
    work = scratch_dir("scan-scale")
    rows = []
    try:
        for k, points in enumerate(study.sizes):
            if stop.flag.is_set():
                break
            say(f"[{k + 1}/{len(study.sizes)}] {points:,} points")
            for suffix in ("load", "check", "plan", "clearance"):
                for ext in (".out", ".err"):
                    outputs.claim(f"{LOGS}/{points}-{suffix}{ext}")
            rows.append(measure_size(study, points, work, logs))
    finally:
        if study.keep_scans:
            say(f"scans and plans kept in {work}/")
        else:
            shutil.rmtree(work, ignore_errors=True)
    if not rows:
        say("no size was run; nothing written")
        return stop.exit_status() if stop.flag.is_set() else 1
    outputs.write_text("scan_scale.csv", table_csv(rows))
    outputs.write_text("summary.md", summary_markdown(rows, study, stop.flag.is_set()))
    for v in verdicts(rows):
        say(f"{v.status}  {v.target}: {v.measured}")
    say(f"wrote {outputs.root}/")
    if stop.flag.is_set():
        return stop.exit_status()
    return 0


__all__ = ["measure_size", "run_in", "run_scan_scale", "scan_problem", "table_csv"]
