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

from asdtrrt_ompl.errors import UsageError, quoted
from asdtrrt_ompl.problem.user_names import name_fault

#: Largest TCP difference [m] between trajectory.csv's ee columns and the problem's
#: kinematics at its joint values: beyond it the trajectory is not this problem's.
EE_TOLERANCE = 1e-3


#: Largest summary.json read [bytes] (plan writes about 20 kB).
MAX_SUMMARY_BYTES = 16 * 2**20


def _summary(directory: Path) -> dict:
    """The directory's summary.json, in the shape written now (an older plan's too), with
    every field ``view`` reads checked (:data:`SUMMARY_FIELDS`)."""
    from asdtrrt_ompl.outputs.summary import current_summary

    path = directory / "summary.json"
    if not path.is_file():
        raise UsageError(f"{path}: not found (view needs a directory written by plan)")
    try:
        size = path.stat().st_size
        if size > MAX_SUMMARY_BYTES:
            raise UsageError(f"{path}: file too large ({size} bytes; at most "
                             f"{MAX_SUMMARY_BYTES}): not a summary written by plan")
        doc = json.loads(path.read_bytes())
    except (OSError, ValueError, RecursionError) as exc:
        raise UsageError(f"{path}: not valid JSON: {exc}") from None
    if not isinstance(doc, dict):
        raise UsageError(f"{path}: expected a JSON object")
    summary = current_summary(doc)
    check_summary_fields(summary, path)
    return summary


def _text(value) -> str | None:
    if not isinstance(value, str):
        return f"expected a string, got {_json_type(value)}"
    fault = name_fault(value)
    return None if fault is None else fault.replace("a name", "the text", 1)


def _non_negative(value) -> str | None:
    if isinstance(value, bool) or not isinstance(value, int | float):
        return f"expected a number, got {_json_type(value)}"
    if not math.isfinite(value) or value < 0:
        return f"expected a finite number at least 0, got {value!r}"
    return None


def _finite(value) -> str | None:
    if isinstance(value, bool) or not isinstance(value, int | float):
        return f"expected a number, got {_json_type(value)}"
    return None if math.isfinite(value) else f"expected a finite number, got {value!r}"


def _seed(value) -> str | None:
    if isinstance(value, bool) or not isinstance(value, int) or value < 0:
        return f"expected a whole number at least 0, got {_json_type(value)}"
    return None


def _sha256(value) -> str | None:
    if not isinstance(value, str) or len(value) != 64 or \
            not all(c in "0123456789abcdef" for c in value):
        return f"expected 64 hexadecimal digits, got {_json_type(value)}"
    return None


def _place(value) -> str | None:
    if not isinstance(value, dict):
        return f"expected an object {{time_s, body, obstacle}}, got {_json_type(value)}"
    for key, check in (("time_s", _non_negative), ("body", _text), ("obstacle", _text)):
        fault = check(value.get(key)) if key in value else "missing"
        if fault is not None:
            return f"{key}: {fault}"
    return None


def _json_type(value) -> str:
    """A JSON value named for a message (a short excerpt of a string)."""
    if value is None:
        return "null"
    if isinstance(value, str):
        return f"the string {quoted(value, 40)}"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int | float):
        return repr(value) if isinstance(value, float) or abs(value) < 10**30 else "a big integer"
    return "an object" if isinstance(value, dict) else "a list"


#: Every field of summary.json that ``view`` reads, with its check (each may be absent:
#: an older plan's summary lacks some) and whether null is accepted.
SUMMARY_FIELDS = {
    "problem": (_text, False), "problem_path": (_text, False), "robot_urdf": (_text, True),
    "problem_sha256": (_sha256, False), "planner": (_text, False), "retime": (_text, False),
    "seed": (_seed, False), "duration_s": (_non_negative, False),
    "ee_path_length_mm": (_non_negative, False), "min_clearance_m": (_finite, True),
    "min_clearance_at": (_place, True),
}


def check_summary_fields(summary: dict, path: Path) -> None:
    """Raise one line naming ``path`` and the field for a field of the wrong type or out of
    range (:data:`SUMMARY_FIELDS`)."""
    for key, (check, nullable) in SUMMARY_FIELDS.items():
        if key not in summary or (nullable and summary[key] is None):
            continue
        fault = check(summary[key])
        if fault is not None:
            raise UsageError(f"{path}: {key}: {fault} (not a summary written by plan; re-run "
                             "plan)")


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
        with path.open(newline="", encoding="utf-8") as fh:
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
    from asdtrrt_ompl.collision.world import build_world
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
    # The world plan builds (its collision checker prepares the robot's and the scene's
    # geometries, which moves coal's closest points in the last digits): the same page,
    # byte for byte, in a fresh process as in the one that planned.
    world = build_world(problem)
    robot, scene = world.robot, world.scene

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
    from asdtrrt_ompl.files import TMP_PREFIX, write_atomic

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
    # a short fresh name whatever the target's length (a 240-byte name stays legal)
    fd, tmp = tempfile.mkstemp(prefix=TMP_PREFIX, dir=out.parent)
    os.close(fd)
    tmp = Path(tmp)
    try:
        write_atomic(tmp, page)
        publish_new(tmp, out)
    finally:
        tmp.unlink(missing_ok=True)
    print(f"wrote {out} ({out.stat().st_size / 1e6:.1f} MB): open it in a browser")
    return 0


__all__ = ["MAX_SUMMARY_BYTES", "SUMMARY_FIELDS", "check_summary_fields", "replay_of_directory",
           "view_command"]
