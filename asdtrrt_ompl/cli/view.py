"""The ``view`` command: re-create a plan directory's 3-D replay (``replay.html``).

Reads the directory's ``trajectory.csv`` and ``summary.json`` and the problem file that
``summary.json`` names (``problem_path``; ``--problem`` overrides it, e.g. for a directory
copied from another machine), and writes the page of
:mod:`asdtrrt_ompl.outputs.replay`: to ``DIR/replay.html`` when that file does not exist,
else to ``--out``.  An existing file is never replaced.  A damaged ``trajectory.csv`` (cut
short, edited) is one line naming the file and its first bad row; a problem file whose
content differs from the one planned (``summary.json``'s ``problem_sha256``) is a warning.
"""

from __future__ import annotations

import json
import math
import os
import sys
import tempfile
from pathlib import Path

import numpy as np

from asdtrrt_ompl.errors import UsageError

#: Largest TCP difference [m] between trajectory.csv's ee columns and the problem's
#: kinematics at its joint values: beyond it the trajectory is not this problem's.
EE_TOLERANCE = 1e-3


def _summary(directory: Path) -> dict:
    """The directory's summary.json, in the shape written now (an older plan's too)."""
    from asdtrrt_ompl.outputs.summary import current_summary

    path = directory / "summary.json"
    if not path.is_file():
        raise UsageError(f"{path}: not found (view needs a directory written by plan)")
    try:
        doc = json.loads(path.read_text())
    except (OSError, ValueError) as exc:
        raise UsageError(f"{path}: not valid JSON: {exc}") from None
    if not isinstance(doc, dict):
        raise UsageError(f"{path}: expected a JSON object")
    return current_summary(doc)


def _problem_path(args, directory: Path, summary: dict) -> Path:
    if getattr(args, "problem", None):
        return Path(args.problem)
    named = summary.get("problem_path")
    if isinstance(named, str) and Path(named).is_file():
        return Path(named)
    name = summary.get("problem_path") or summary.get("problem")
    if not isinstance(name, str) or not name:
        raise UsageError(f"{directory / 'summary.json'}: problem_path: missing; pass "
                         "--problem PATH")
    # A directory made elsewhere: the same file name beside it, here, or in problems/.
    for candidate in (directory / Path(name).name, Path(name), Path("problems") / Path(name).name):
        if candidate.is_file():
            return candidate
    raise UsageError(f"{directory / 'summary.json'}: problem_path: {name} not found; pass "
                     "--problem PATH")


def _check_rows(path: Path) -> None:
    """Refuse a damaged table in one line: a row of the wrong width, a field that is not
    a finite number, times that go back (a file cut short or edited by hand)."""
    try:
        with path.open(newline="") as fh:
            header = fh.readline().rstrip("\r\n").split(",")
            width, last = len(header), -math.inf
            for number, line in enumerate(fh, start=2):
                fields = line.rstrip("\r\n").split(",")
                if len(fields) != width:
                    raise UsageError(f"{path}: damaged at line {number}: {len(fields)} "
                                     f"fields, the header has {width} (cut short or edited? "
                                     "re-run plan)")
                values = [_number(field, path, number) for field in fields]
                if not all(math.isfinite(v) for v in values) or values[0] < last:
                    raise UsageError(f"{path}: damaged at line {number}: a value that is "
                                     "not finite, or a time before the previous row's "
                                     "(re-run plan)")
                last = values[0]
    except UnicodeDecodeError:
        raise UsageError(f"{path}: damaged: not a text file (re-run plan)") from None
    except OSError as exc:
        raise UsageError(f"{path}: cannot be read ({exc.strerror or exc})") from None


def _number(field: str, path: Path, line: int) -> float:
    """``field`` as a number, or the one line that says the table is damaged there."""
    try:
        return float(field)
    except ValueError:
        raise UsageError(f"{path}: damaged at line {line}: {field[:30]!r} is not a number "
                         "(re-run plan)") from None


def _warn_if_changed(problem_path: Path, summary: dict, directory: Path) -> None:
    """One warning line when the problem file is not the one planned (content hash)."""
    import hashlib

    planned = summary.get("problem_sha256")
    if not isinstance(planned, str):
        return
    if hashlib.sha256(problem_path.read_bytes()).hexdigest() != planned:
        print(f"warning: {problem_path} differs from the problem {directory / 'trajectory.csv'}"
              " was planned for (summary.json's problem_sha256): the replay shows that plan "
              "in this problem's scene", file=sys.stderr)


def replay_of_directory(directory: str | Path, problem: str | Path | None = None) -> str:
    """The replay page (HTML) of a plan directory written by ``plan``.

    Reads ``trajectory.csv`` and ``summary.json`` and the problem file that ``summary.json``
    names (``problem`` overrides it), checks that the trajectory is that problem's (a
    warning when the file's content differs from the one planned), and marks the least
    clearance where ``summary.json`` records it.

    Raises
    ------
    UsageError
        One line naming the file and what is wrong (missing, damaged, another problem's).
    """
    from asdtrrt_ompl.collision.world import build_robot, build_scene
    from asdtrrt_ompl.outputs.plan_outputs import (
        replay_inputs,
        replay_key_points,
        replay_title,
    )
    from asdtrrt_ompl.outputs.replay import clearance_from_summary, replay_page_html
    from asdtrrt_ompl.outputs.trajectory_csv import read_trajectory_csv
    from asdtrrt_ompl.problem.roadway import load_problem

    directory = Path(directory)
    if not directory.is_dir():
        raise UsageError(f"{directory}: not a directory")
    summary = _summary(directory)
    args = type("Args", (), {"problem": problem})()
    problem_path = _problem_path(args, directory, summary)
    urdf = summary.get("robot_urdf")          # a plan made with --robot-urdf
    problem = load_problem(problem_path, robot_urdf=urdf if isinstance(urdf, str) else None)
    robot, scene = build_robot(problem), build_scene(problem)

    csv_path = directory / "trajectory.csv"
    if not csv_path.is_file():
        raise UsageError(f"{csv_path}: not found (view needs a directory written by plan)")
    _check_rows(csv_path)
    try:
        table = read_trajectory_csv(csv_path)
    except (OSError, ValueError) as exc:
        text = str(exc)
        raise UsageError(text if text.startswith(str(csv_path)) else f"{csv_path}: {text}"
                         ) from None
    if table.q.shape[1] != len(robot.joint_names) or len(table.times) == 0:
        raise UsageError(f"{csv_path}: {table.q.shape[1]} joint columns and "
                         f"{len(table.times)} rows; problem {problem.name} has "
                         f"{len(robot.joint_names)} joints")
    gap = float(np.max(np.linalg.norm(robot.fk_batch(table.q)[:, :3, 3] - table.ee_xyz,
                                      axis=1)))
    if gap > EE_TOLERANCE:
        raise UsageError(f"{csv_path}: ee_x/ee_y/ee_z differ from problem {problem.file}'s "
                         f"kinematics by up to {gap * 1e3:.1f} mm: not a plan of this problem "
                         "(pass --problem PATH)")
    _warn_if_changed(problem_path, summary, directory)  # a plan that fits, of another file
    return replay_page_html(robot, scene, *replay_inputs(table), title=replay_title(summary),
                            key_points=replay_key_points(problem, robot),
                            clearance=clearance_from_summary(summary))


def view_command(args) -> int:
    """Write the replay page of the plan directory ``args.directory``."""
    from asdtrrt_ompl.cli.export import publish_new
    from asdtrrt_ompl.files import write_atomic

    directory = Path(args.directory)
    if not directory.is_dir():
        raise UsageError(f"{directory}: not a directory")
    out = Path(args.out) if getattr(args, "out", None) else directory / "replay.html"
    if out.exists() or out.is_symlink():
        raise UsageError(f"{out} exists: view never overwrites a file (pass --out NEW.html)")
    if out.suffix.lower() not in (".html", ".htm"):
        raise UsageError(f"--out {out}: the replay is a web page; name it *.html")
    page = replay_of_directory(directory, getattr(args, "problem", None))
    out.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{out.name}.", suffix=".tmp", dir=out.parent)
    os.close(fd)
    tmp = Path(tmp)
    try:
        write_atomic(tmp, page)
        publish_new(tmp, out)
    finally:
        tmp.unlink(missing_ok=True)
    print(f"wrote {out} ({out.stat().st_size / 1e6:.1f} MB): open it in a browser")
    return 0


__all__ = ["replay_of_directory", "view_command"]
