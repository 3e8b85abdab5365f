"""Command line: ``python -m asdtrrt_ompl {check,workspace,export,plan,view,family,bench} ...``.

Also installed as the console script ``asdtrrt``.  Bad input ends in one line on stderr
naming the file and the field, with exit status 2; a failed check or plan exits 1, and so
does an output that cannot be written (a full disk: one line naming the file); Ctrl-C
or SIGTERM one line too, after the command's cleanup, with exit status 130 or 143
(:mod:`asdtrrt_ompl.cli.signals`).  The scripts of ``benchmark/`` end the same way, through
the same harness (:mod:`asdtrrt_ompl.cli.harness`).
"""

from __future__ import annotations

import argparse
import sys

from asdtrrt_ompl.cli import argtypes
from asdtrrt_ompl.cli.bench import add_arguments as add_bench_arguments
from asdtrrt_ompl.cli.bench import bench_command
from asdtrrt_ompl.cli.check import check_command
from asdtrrt_ompl.cli.export_command import export_command
from asdtrrt_ompl.cli.family import family_command
from asdtrrt_ompl.cli.harness import BAD_INPUT, error_status, leave_after, write_failed
from asdtrrt_ompl.cli.plan import plan_command
from asdtrrt_ompl.cli.signals import Stopped, stop_on_signals
from asdtrrt_ompl.cli.view import view_command
from asdtrrt_ompl.cli.workspace import workspace_command
from asdtrrt_ompl.errors import AsdtrrtError

#: What ``asdtrrt --help`` says first (the module docstring is for readers of the code).
DESCRIPTION = (
    "AS-DTRRT for a pipe-carrying mining arm: check a roadway problem, sample its "
    "workspace, export it for ROS / MoveIt, plan and retime the pipe-installation task, "
    "replay a plan in 3-D.")
EPILOG = (
    "exit status: 0 success, 1 a failed check or plan, 2 bad input (one line on stderr "
    "naming the file and the field).  'asdtrrt COMMAND --help' describes each command.")
PROBLEM_HELP = "roadway problem file (YAML, e.g. problems/roadway.yaml)"
FAMILY_HELP = "roadway family file (YAML, e.g. problems/roadway-family.yaml)"
CLEARANCE_HELP = ("safety clearance [mm] from every obstacle and the point cloud, in place "
                  "of the problem's safety.clearance (0: contact-freedom only, the paper's "
                  "setting)")
NEW_FILES_OUT_HELP = "output directory (created; an existing file is never replaced)"


def _set_ompl_log_level(verbose: bool) -> None:
    """OMPL's Info lines (one per solve) only with ``--verbose``; warnings always."""
    import ompl.util as ou

    ou.setLogLevel(ou.LogLevel.LOG_INFO if verbose else ou.LogLevel.LOG_WARN)


def _command(sub, name: str, func, help: str, description: str, *,
             problem: bool = True) -> argparse.ArgumentParser:
    """The subcommand ``name`` that runs ``func``; its first argument the problem file
    unless ``problem`` is False."""
    p = sub.add_parser(name, help=help, description=description)
    if problem:
        p.add_argument("problem", help=PROBLEM_HELP)
    p.set_defaults(func=func)
    return p


def _robot_urdf(p: argparse.ArgumentParser) -> None:
    p.add_argument("--robot-urdf", default=None, metavar="FILE.urdf",
                   help="replace the problem's arm by this URDF arm (six joints from the root "
                        "link to the link 'tcp', the pipe held by 'gripper'; the SRDF beside "
                        "it, FILE.srdf, disables collision pairs; accelerations and payload "
                        "stay the problem's)")


def _new_files_out(p: argparse.ArgumentParser) -> None:
    """``--out`` (new files only) and ``--robot-urdf``: the flags ``workspace`` and
    ``export`` end with."""
    p.add_argument("--out", required=True, metavar="DIR", help=NEW_FILES_OUT_HELP)
    _robot_urdf(p)


def build_parser() -> argparse.ArgumentParser:
    from asdtrrt_ompl import __version__

    parser = argparse.ArgumentParser(prog="asdtrrt", description=DESCRIPTION, epilog=EPILOG)
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}",
                        help="print the version and exit")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND",
                                title="commands", help="one of:")
    p = _command(sub, "check", check_command, "validate a problem and check its key poses",
                 "Validate a problem file, summarise robot, pipe and scene, and check that "
                 "every key pose is reachable and keeps its clearance (exit 1 naming the "
                 "first that is not).")
    p.add_argument("--clearance", type=argtypes.millimetres, default=None, metavar="MM",
                   help=CLEARANCE_HELP + " (roadway problems)")
    _robot_urdf(p)
    p = _command(sub, "workspace", workspace_command,
                 "Monte Carlo workspace picture (paper Fig 5)",
                 "Sample reachable TCP positions with and without the pipe held level; write "
                 "workspace.png and workspace.csv.")
    p.add_argument("--samples", type=argtypes.samples, default=10000,
                   help="samples of each set (default: %(default)s)")
    p.add_argument("--seed", type=argtypes.seed, default=0,
                   help="random seed of the sampling (default: %(default)s)")
    _new_files_out(p)
    p = _command(sub, "export", export_command, "write the arm, pipe and scene for ROS / MoveIt",
                 "Write into --out: robot.urdf (the arm, no pipe), robot.srdf (MoveIt's "
                 "groups, key poses, disabled collision pairs), kinematics.yaml, "
                 "ompl_planning.yaml (MoveIt 2 Jazzy / Rolling layout, with request and "
                 "response adapters), ompl_planning_humble.yaml (Humble layout), pipe.urdf, "
                 "joint_limits.yaml, joint_limits_pipe_attached.yaml, scene.json, "
                 "scene.scene (MoveIt's scene geometry as text), scene_points.npy, "
                 "scene_points.pcd and scene_points.bt (an OctoMap).  With --moveit-package "
                 "DIR, also a MoveIt 2 config "
                 "package <robot>_moveit_config in DIR: package.xml, CMakeLists.txt, "
                 ".setup_assistant, launch/demo.launch.py, launch/move_group.launch.py, "
                 "launch/moveit_rviz.launch.py, launch/rsp.launch.py, "
                 "launch/spawn_controllers.launch.py, "
                 "launch/static_virtual_joint_tfs.launch.py, config/<robot>.urdf (with a "
                 "ros2_control mock system), config/<robot>.srdf, config/kinematics.yaml, "
                 "config/joint_limits.yaml, config/ompl_planning.yaml, "
                 "config/moveit_controllers.yaml, config/ros2_controllers.yaml, "
                 "config/initial_positions.yaml and config/moveit.rviz.  Give --out, "
                 "--moveit-package or both.")
    p.add_argument("--out", default=None, metavar="DIR", help=NEW_FILES_OUT_HELP)
    p.add_argument("--moveit-package", default=None, metavar="DIR",
                   help="also write a MoveIt 2 config package into DIR (created; an existing "
                        "file is never replaced), named <robot>_moveit_config whatever DIR "
                        "is called: copy it into a colcon workspace's src/")
    p.add_argument("--ros-distro", choices=("jazzy", "humble"), default="jazzy",
                   help="MoveIt 2 layout of the package's config/ompl_planning.yaml: jazzy "
                        "(also Rolling's) or humble (default: %(default)s)")
    _robot_urdf(p)
    p = _command(sub, "plan", plan_command, "plan and retime the pipe-installation task",
                 "Plan every segment of the task, retime the whole path, re-check it, and "
                 "write trajectory.csv, joint_trajectory.json, summary.json, the pictures, "
                 "replay.html and the ROS 2 bag rosbag/.")
    p.add_argument("--planner", default="ASDTRRT",
                   help="planner: a display name of the shipped planner files (planners/*.yaml) "
                        "or an OMPL planner name (default: %(default)s)")
    p.add_argument("--retime", choices=("toppra", "quintic"), default="toppra",
                   help="time parameterisation (default: %(default)s)")
    p.add_argument("--seed", type=argtypes.seed, default=1,
                   help="seed of every random choice (default: %(default)s)")
    p.add_argument("--time", type=argtypes.seconds, default=None,
                   help="planning time limit per segment [s] (default: the problem's)")
    p.add_argument("--clearance", type=argtypes.millimetres, default=None, metavar="MM",
                   help=CLEARANCE_HELP)
    p.add_argument("--out", required=True, metavar="DIR",
                   help="output directory (new or empty)")
    p.add_argument("--force", action="store_true",
                   help="replace this command's own earlier outputs in --out (never other "
                        "files)")
    p.add_argument("--verbose", action="store_true",
                   help="also print OMPL's Info lines (one per planner run)")
    _robot_urdf(p)
    p = _command(sub, "view", view_command, "re-create a plan directory's 3-D replay",
                 "Write replay.html (offline, self-contained) from a plan directory's "
                 "trajectory.csv and summary.json and the problem file summary.json names.",
                 problem=False)
    p.add_argument("directory", metavar="DIR", help="a directory written by 'plan'")
    p.add_argument("--problem", default=None, metavar="PROBLEM",
                   help="problem file (default: the one summary.json names)")
    p.add_argument("--out", default=None, metavar="FILE.html",
                   help="page to write (default: DIR/replay.html; never replaced)")
    p = _command(sub, "family", family_command, "draw a roadway family and write its scenes",
                 "Draw the scenes of a roadway family file (problems/roadway-family.yaml) from "
                 "its seed, redraw any whose key poses are unreachable or in collision, and "
                 "write each as an ordinary roadway problem file plus family.json (drawn "
                 "parameters, corridor opening, redraws).  Same file, same bytes.",
                 problem=False)
    p.add_argument("problem", metavar="FAMILY", help=FAMILY_HELP)
    p.add_argument("--out", required=True, metavar="DIR",
                   help="output directory (new or empty)")
    p.add_argument("--count", type=argtypes.positive_int, default=None,
                   help="only the first N scenes (default: the family's count)")
    p.add_argument("--jobs", type=argtypes.positive_int, default=1,
                   help="processes drawing scenes at once (the family is the same whatever "
                        "the number)")
    p.add_argument("--quiet", action="store_true", help="no line per scene")
    p = _command(sub, "bench", bench_command,
                 "benchmark planners on a problem with OMPL (benchmark/run.py)",
                 "Run the problem's benchmark campaign (the paper's protocol; --quick for its "
                 "quick preset) through OMPL's Benchmark (worker processes, a fresh planner "
                 "per run) and write the database, summaries and plots.", problem=False)
    add_bench_arguments(p)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Run one command; its exit status (2 for bad input, 1 for a failure, 0 for success)."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if getattr(args, "samples", 1) is not None and getattr(args, "samples", 1) < 1:
        parser.error("--samples must be at least 1")
    if args.command == "plan":
        # bench sets the level of its own worker processes.
        _set_ompl_log_level(args.verbose)
    from asdtrrt_ompl.ompl_bridge.ompl_log import routed_ompl_log

    try:
        # OMPL's messages as one line of ours each (no source location of OMPL's).
        with stop_on_signals(), routed_ompl_log():
            return args.func(args)
    except Stopped as exc:
        print(f"asdtrrt {args.command}: stopped by {exc.name}"
              + (f"; {exc.note}" if exc.note else ""), file=sys.stderr)
        return exc.exit_status
    except KeyboardInterrupt:  # before the handlers were in place
        print(f"asdtrrt {args.command}: stopped by SIGINT", file=sys.stderr)
        return 130
    except AsdtrrtError as exc:
        return error_status(exc, None, BAD_INPUT, whole=True)
    except OSError as exc:  # an output no writer turned into one line (a full disk, ...)
        return write_failed(exc, None)


def entry_point() -> None:
    """Console-script entry: run :func:`main` and leave with its status
    (:func:`asdtrrt_ompl.cli.harness.leave_after`: flushed, without nanobind's noise)."""
    leave_after(main)


if __name__ == "__main__":
    entry_point()
