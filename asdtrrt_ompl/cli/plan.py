"""The ``plan`` command: plan, retime and check the whole task, then write its outputs."""

from __future__ import annotations

import hashlib
import sys
from pathlib import Path

from asdtrrt_ompl.cli.signals import Stopped
from asdtrrt_ompl.errors import CommandError, UnknownPlannerError
from asdtrrt_ompl.outputs.safe_dir import Layout, OutputDir, read_manifest
from asdtrrt_ompl.outputs.staging import write_staged

#: Who writes a plan's directory (its manifest says so).
TOOL = "asdtrrt plan"


def plan_command(args) -> int:
    """``python -m asdtrrt_ompl plan PROBLEM [--planner] [--retime] [--seed] [--time]
    [--clearance] --out``.

    ``--out`` is checked and locked before planning (:mod:`asdtrrt_ompl.outputs.safe_dir`):
    it must be a new or empty directory (with ``--force``, where the parser offers it: one
    holding only an earlier plan's outputs, which are replaced once the new ones are
    ready), and no other run may be writing into it (a second ``plan`` into the same
    ``--out`` is refused at once); no other file is ever deleted or replaced.  The outputs
    are written into a staging directory inside ``--out`` and moved into place when all are
    written, so a failure or a signal leaves no output (and no directory, if this run
    created it).  Exit 0 on success, 1 when a segment fails (the message names it) or the
    final trajectory fails its re-check, 130/143 on Ctrl-C/SIGTERM.
    """
    from asdtrrt_ompl.collision.world import build_world
    from asdtrrt_ompl.problem.roadway import load_problem
    from asdtrrt_ompl.problem.safety import with_clearance
    from asdtrrt_ompl.task.plan import run_task

    config = planner_config_or_refuse(args.planner)
    problem = load_problem(args.problem, robot_urdf=getattr(args, "robot_urdf", None))
    clearance = getattr(args, "clearance", None)
    if clearance is not None:
        problem = with_clearance(problem, clearance)
    retime = getattr(args, "retime", "toppra")
    seed = int(getattr(args, "seed", 1))
    limit = problem.benchmark.time_limit if getattr(args, "time", None) is None else \
        float(args.time)
    out = Path(args.out)
    outputs = OutputDir(out, TOOL, Layout(exclusive=True),
                        "force" if getattr(args, "force", False) else "new",
                        hint="give a new or empty directory").check().lock()
    try:
        return _plan(args, problem, config, retime, seed, limit, outputs, run_task,
                     build_world)
    except Stopped as exc:
        outputs.unlock()
        exc.note = _left(outputs)
        raise
    finally:
        outputs.unlock()


def problem_sha256(path) -> str:
    """SHA-256 of a problem file's bytes (recorded in summary.json)."""
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def _left(outputs: OutputDir) -> str:
    """What a stopped run leaves in ``outputs`` (for the one line)."""
    if not outputs.root.exists():
        return f"nothing written (the new directory {outputs.root} removed again)"
    manifest = read_manifest(outputs.root) or {}
    if manifest.get("status") == "stopped" and manifest.get("files"):
        return f"{outputs.root} holds this run's incomplete outputs (--force replaces them)"
    return f"nothing written to {outputs.root}"


def _plan(args, problem, config, retime, seed, limit, outputs, run_task, build_world) -> int:
    from asdtrrt_ompl.outputs.plan_outputs import write_command, write_outputs
    from asdtrrt_ompl.outputs.summary import summary_dict
    from asdtrrt_ompl.problem.safety import describe

    out = Path(args.out)
    clearance = getattr(args, "clearance", None)

    def report(line: str) -> None:
        print(line, file=sys.stderr, flush=True)

    report(f"plan {problem.name}: planner {config.display_name}, retime {retime}, seed {seed}, "
           f"{limit:g} s per segment; {describe(problem.safety)}")
    result = run_task(problem, config, seed, limit, retime, report)
    if not result.success:
        raise CommandError(result.message)
    world = build_world(problem)
    summary = summary_dict(result, config, retime, seed, limit, world)
    # What view compares a --problem with (the file's bytes as planned).
    summary["problem_sha256"] = problem_sha256(args.problem)
    robot_urdf = getattr(args, "robot_urdf", None)
    if robot_urdf is not None:       # what view needs to rebuild the same arm
        summary["robot_urdf"] = str(problem.robot.urdf.urdf)
    command = (f"python -m asdtrrt_ompl plan {args.problem} --planner {args.planner} "
               f"--retime {retime} --seed {seed}"
               + (f" --time {args.time:g}" if getattr(args, "time", None) is not None else "")
               + (f" --clearance {clearance:g}" if clearance is not None else "")
               + (f" --robot-urdf {robot_urdf}" if robot_urdf is not None else "")
               + f" --out {args.out}")
    write_staged(outputs, lambda d: (write_outputs(d, result, world, summary),
                                     write_command(d, command)))
    print(f"wrote {out}: duration {summary['duration_s']:.2f} s, EE path "
          f"{summary['ee_path_length_mm']:.0f} mm, tilt {summary['max_pipe_tilt_deg']:.3f} deg, "
          f"least clearance {summary['min_clearance_m'] * 1000:.1f} mm (kept "
          f"{summary['safety_clearance_m'] * 1000:g} mm), planning "
          f"{summary['planning_time_s']:.2f} s")
    return 0


def planner_config_or_refuse(name: str):
    """The planner setup ``plan --planner NAME`` runs, or :class:`UnknownPlannerError` at once.

    Checked before the problem is loaded, so a wrong name costs no planning; the message
    lists the display names of the shipped planner files (``DTRRT``, ``RRTConnect+cut``,
    ...) and the registry's planner names.
    """
    from asdtrrt_ompl.errors import did_you_mean
    from asdtrrt_ompl.planners.configs import default_planner_dir, load_planner_configs
    from asdtrrt_ompl.planners.registry import planner_names
    from asdtrrt_ompl.task.plan import find_planner_config

    config = find_planner_config(name)
    registry = planner_names()
    if config.source or config.planner in registry:
        return config
    directory = default_planner_dir()
    shipped = [c.display_name for c in load_planner_configs(directory)] \
        if directory.is_dir() else []
    known = sorted(set(shipped) | set(registry), key=str.lower)
    raise UnknownPlannerError(f"--planner: unknown planner {name!r}{did_you_mean(name, known)}"
                              "; known: " + ", ".join(known))


__all__ = ["plan_command", "planner_config_or_refuse", "problem_sha256"]
