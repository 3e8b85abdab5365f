"""The Python API: what the command line does, for a script or a notebook.

>>> from asdtrrt_ompl import load_problem, plan_task, export_scene, replay
>>> problem = load_problem("problems/roadway.yaml")
>>> plan = plan_task(problem, planner="ASDTRRT", seed=1)      # plan, retime, re-check
>>> plan.duration_s, plan.summary["ee_path_length_mm"]
>>> replay(plan)                          # in Jupyter: the 3-D replay inline
>>> export_scene(problem, "out/export")   # robot.urdf, robot.srdf, scene.scene, ...

* :func:`load_problem` — a roadway problem file, validated (one-line errors);
* :func:`plan_task` — the whole pipe-installation task with one planner, as ``asdtrrt plan``
  (the planner name is checked first; a failed segment raises);
* :func:`replay` — the 3-D replay of a :class:`PlanResult` or of a directory written by
  ``asdtrrt plan``, as a :class:`Replay` that Jupyter shows inline;
* :func:`export_scene` — the ROS / MoveIt files of ``asdtrrt export``.

This module sits above the command line in the layers: it uses the commands' own checks.
"""

from __future__ import annotations

import html as html_lib
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from asdtrrt_ompl.errors import CommandError, UsageError
from asdtrrt_ompl.problem.limits import time_limit_error
from asdtrrt_ompl.problem.roadway import Problem, load_problem

#: Height [px] of the inline replay in a notebook.
INLINE_HEIGHT = 600


@dataclass(frozen=True, eq=False)
class Replay:
    """A replay page (self-contained HTML, meshcat's viewer inlined, about 1.4 MB).

    In Jupyter the object shows itself inline (:meth:`_repr_html_`: the page in an
    ``<iframe srcdoc>``); :meth:`save` writes it to a new file.
    """

    html: str
    title: str = ""

    def __repr__(self) -> str:
        # The page itself is a megabyte or more: never in a repr.
        return (f"Replay({self.title!r}: a {len(self.html) / 1e6:.1f} MB page; Jupyter shows "
                "it inline, .save(path) writes it)")

    def _repr_html_(self) -> str:
        return (f'<iframe title="{html_lib.escape(self.title, quote=True)}" '
                f'srcdoc="{html_lib.escape(self.html, quote=True)}" '
                f'style="width: 100%; height: {INLINE_HEIGHT}px; border: 0;"></iframe>')

    def save(self, path: str | Path) -> Path:
        """Write the page to ``path`` (``*.html``, a new file: an existing one is never
        replaced); returns the path."""
        from asdtrrt_ompl.files import write_atomic

        path = Path(path)
        if path.suffix.lower() not in (".html", ".htm"):
            raise UsageError(f"{path}: the replay is a web page; name it *.html")
        if path.exists() or path.is_symlink():
            raise UsageError(f"{path} exists: a replay never overwrites a file")
        path.parent.mkdir(parents=True, exist_ok=True)
        return write_atomic(path, self.html)


@dataclass(frozen=True, eq=False)
class PlanResult:
    """A planned, retimed and re-checked task (:func:`plan_task`).

    Attributes
    ----------
    problem : Problem
    planner : str
        The planner's display name.
    summary : dict
        What ``asdtrrt plan`` writes to ``summary.json`` (duration, TCP path, tilt, limit
        ratios, clearance, segments, targets, ...).
    task : asdtrrt_ompl.task.plan.TaskResult
        The task's result: ``task.plan.trajectory`` is the retimed
        :class:`~asdtrrt_ompl.trajectory.Trajectory` (joint values in rad and m).
    world : asdtrrt_ompl.collision.world.World
        The robot, scene and key poses it was planned in.
    """

    problem: Problem
    planner: str
    summary: dict
    task: object = field(repr=False)
    world: object = field(repr=False)

    @property
    def trajectory(self):
        """The retimed joint trajectory (``sample(times) -> (q, qd, qdd)``)."""
        return self.task.plan.trajectory

    @property
    def duration_s(self) -> float:
        return float(self.summary["duration_s"])

    def __repr__(self) -> str:
        """A few lines (planner, segments, duration, TCP path, least clearance), not the
        summary's thousands of characters (``summary`` holds them all)."""
        s = self.summary
        names = [str(seg.get("name", "?")) for seg in s.get("segments", ())
                 if isinstance(seg, dict)]
        at = s.get("min_clearance_at") if isinstance(s.get("min_clearance_at"), dict) else {}
        where = (f" ({at.get('body')} - {at.get('obstacle')} at t = "
                 f"{_number(at, 'time_s', '.2f')} s)" if at else "")
        return "\n".join((
            f"PlanResult: {self.planner} on {self.problem.name} ({self.problem.file}), "
            f"retime {s.get('retime', '?')}, seed {s.get('seed', '?')}",
            f"  segments: {len(names)} ({', '.join(names)})",
            f"  duration_s: {_number(s, 'duration_s', '.2f')}, ee path: "
            f"{_number(s, 'ee_path_length_mm', '.0f')} mm, planning: "
            f"{_number(s, 'planning_time_s', '.2f')} s",
            f"  least clearance: {_number(s, 'min_clearance_m', '.1f', 1e3)} mm{where}, kept "
            f"{_number(s, 'safety_clearance_m', 'g', 1e3)} mm",
            "  outputs: none written (.summary: summary.json's content; replay(plan): the "
            "3-D replay)"))

    def samples(self, dt: float = 0.1) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(times, q, pipe_attached)`` every ``dt`` seconds (trajectory.csv's rows)."""
        plan = self.task.plan
        times, q, _, _ = plan.trajectory.sample_uniform(dt)
        return times, q, times >= plan.grasp_time_s - 1e-9


def _number(values: dict, key: str, spec: str, scale: float = 1.0) -> str:
    """``values[key] * scale`` formatted with ``spec``, or ``?`` where it is missing."""
    try:
        return format(float(values[key]) * scale, spec)
    except (KeyError, TypeError, ValueError):
        return "?"


def plan_task(problem: Problem | str | Path, planner: str = "ASDTRRT", *, retime: str = "toppra",
              seed: int = 1, time_limit: float | None = None, report=None,
              verbose: bool = False) -> PlanResult:
    """Plan, retime and re-check the whole task with one planner (``asdtrrt plan``).

    Parameters
    ----------
    problem : Problem or path
        A loaded problem, or a roadway problem file.
    planner : str
        A display name of the shipped planner files (``ASDTRRT``, ``DTRRT``,
        ``RRTConnect+cut``, ...) or a registry name (``RRTConnect``, ...); checked before any
        work.
    retime : ``"toppra"`` | ``"quintic"``
    seed : int
    time_limit : float, optional
        Seconds per planned segment (default: the problem's benchmark limit).
    report : callable, optional
        Called with a line per segment and step (default: silent).
    verbose : bool
        Let OMPL print its Info lines (one per solve) while planning; otherwise only its
        warnings and errors (the level is restored afterwards).  Either way each comes as
        one line ``OMPL <level>: <text>`` on ``sys.stderr``.

    Raises
    ------
    UsageError
        ``retime`` or ``time_limit`` is not one (the rule of ``asdtrrt plan --time``).
    UnknownPlannerError
        The planner name is unknown (the message lists the known ones).
    CommandError
        A segment failed, or the final trajectory failed its re-check (the message says
        which).
    """
    from asdtrrt_ompl.cli.plan import planner_config_or_refuse, problem_sha256
    from asdtrrt_ompl.collision.world import build_world
    from asdtrrt_ompl.outputs.summary import summary_dict
    from asdtrrt_ompl.task.plan import run_task

    if retime not in ("toppra", "quintic"):
        raise UsageError(f"retime: {retime!r} is not toppra or quintic")
    if time_limit is not None and (why := time_limit_error(time_limit)) is not None:
        raise UsageError(f"time_limit: {why}")
    config = planner_config_or_refuse(planner)
    if not isinstance(problem, Problem):
        problem = load_problem(problem)
    limit = problem.benchmark.time_limit if time_limit is None else float(time_limit)
    import ompl.util as ou

    from asdtrrt_ompl.ompl_bridge.ompl_log import routed_ompl_log

    level = ou.getLogLevel()
    if not verbose:
        ou.setLogLevel(ou.LogLevel.LOG_WARN)
    try:
        # OMPL's messages as lines of ours on sys.stderr: a notebook shows them in the cell.
        with routed_ompl_log():
            result = run_task(problem, config, int(seed), limit, retime,
                              report or (lambda line: None))
    finally:
        ou.setLogLevel(level)
    if not result.success:
        raise CommandError(result.message)
    world = build_world(problem)
    summary = summary_dict(result, config, retime, int(seed), limit, world)
    summary["problem_sha256"] = problem_sha256(problem.file)    # as plan writes it
    return PlanResult(problem=problem, planner=config.display_name, summary=summary,
                      task=result, world=world)


def replay(plan: PlanResult | str | Path, *, problem: str | Path | None = None,
           dt: float = 0.1) -> Replay:
    """The 3-D replay of a plan: a :class:`PlanResult`, or a directory written by
    ``asdtrrt plan`` (``problem`` overrides the problem file its ``summary.json`` names).

    The page is the one ``plan`` writes (``dt``: seconds between animation keys, the
    control cycle of ``trajectory.csv`` by default).
    """
    if isinstance(plan, PlanResult):
        from asdtrrt_ompl.outputs.plan_outputs import replay_key_points, replay_title
        from asdtrrt_ompl.outputs.replay import clearance_from_summary, replay_page_html

        robot, scene = plan.world.robot, plan.world.scene
        title = replay_title(plan.summary)
        page = replay_page_html(robot, scene, *plan.samples(dt), title=title,
                                key_points=replay_key_points(plan.problem, robot),
                                clearance=clearance_from_summary(plan.summary))
        return Replay(page, title)
    from asdtrrt_ompl.cli.view import replay_of_directory

    return Replay(replay_of_directory(plan, problem), str(plan))


def export_scene(problem: Problem | str | Path, out_dir: str | Path) -> list[Path]:
    """Write the ROS / MoveIt files of ``asdtrrt export`` into ``out_dir`` (new or without
    those files): ``robot.urdf``, ``robot.srdf``, ``kinematics.yaml``,
    ``ompl_planning.yaml``, ``pipe.urdf``, the joint limits, ``scene.json``,
    ``scene.scene`` and the point cloud.  Returns the files written."""
    from asdtrrt_ompl.cli.export import write_export

    if not isinstance(problem, Problem):
        problem = load_problem(problem)
    return write_export(problem, Path(out_dir), warn=lambda line: warnings.warn(line,
                                                                                stacklevel=3))


__all__ = ["PlanResult", "Replay", "export_scene", "load_problem", "plan_task", "replay"]
