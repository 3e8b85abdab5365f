"""The ``export`` command: the arm, its pipe and the scene as files for ROS / MoveIt.

Written into ``--out`` (created if missing; a file already there is never replaced), and,
with ``--moveit-package DIR``, a MoveIt 2 config package made of them
(:mod:`asdtrrt_ompl.cli.export_package`):

==================================  ======================================================
``robot.urdf``                      the arm without the pipe, with nominal inertials (a
                                    URDF arm: its own URDF as given, and its SRDF)
``robot.srdf``                      virtual joint (none for a URDF rooted at
                                    ``world``), group ``arm``, end effector ``gripper``,
                                    distinct key poses as group states, the body pairs not
                                    to check (:mod:`asdtrrt_ompl.model.moveit`); a URDF
                                    arm without an SRDF: its group ``arm``, key poses and
                                    self-collision matrix with the setup assistant's
                                    reasons (:mod:`asdtrrt_ompl.model.urdf_arm_srdf`)
``kinematics.yaml``                 MoveIt's IK solver (KDL) of the group ``arm``
``ompl_planning.yaml``              MoveIt 2's OMPL pipeline for the group ``arm``, with
                                    its request and response adapters (Jazzy / Rolling)
``ompl_planning_humble.yaml``       the same in MoveIt 2 Humble's layout
``pipe.urdf``                       the pipe alone (its mass and inertia)
``joint_limits.yaml``               MoveIt joint limits of the free arm
``joint_limits_pipe_attached.yaml`` the same derated by eq (22) while the pipe is held
``scene.json``                      obstacles, point cloud, and which object attaches to
                                    the gripper at the grasp (with its grasp transform)
``scene.scene``                     every obstacle as a MoveIt ``.scene`` file (metres)
``scene_points.npy``                the point cloud [m], float64 (exact)
``scene_points.pcd``                the same cloud as ASCII PCD (float32) for PCL / ROS
``scene_points.bt``                 the same cloud as an OctoMap (MoveIt's occupancy map),
                                    leaf size = the collision OcTree's
==================================  ======================================================
"""

from __future__ import annotations

import os
import shutil
import sys
from pathlib import Path

from asdtrrt_ompl.errors import CommandError, UsageError
from asdtrrt_ompl.files import (
    OutputWriteError,
    reason,
    temporary_dir,
    too_long_message,
    too_long_part,
    write_error,
)

FILES = ("robot.urdf", "robot.srdf", "kinematics.yaml", "ompl_planning.yaml",
         "ompl_planning_humble.yaml", "pipe.urdf", "joint_limits.yaml",
         "joint_limits_pipe_attached.yaml", "scene.json", "scene.scene", "scene_points.npy",
         "scene_points.pcd", "scene_points.bt")


def refuse_existing(out: Path, files, command: str, flag: str = "--out") -> None:
    """Stop before any work (:class:`UsageError`) if ``--out`` (or the directory option
    ``flag``) cannot take ``files``: a name in it longer than the file system takes, a
    symlink to nothing, not a directory, a place that cannot be written (a read-only file
    system), or one of ``files`` already there (named)."""
    from asdtrrt_ompl.outputs.safe_dir import unwritable_reason

    long = too_long_part(out)
    if long is not None:
        raise UsageError(too_long_message(out, long))
    if out.is_symlink() and not out.exists():
        raise UsageError(f"{flag} {out}: a symlink to nothing ({os.readlink(out)}); give a "
                         "directory")
    if out.exists() and not out.is_dir():
        raise UsageError(f"{flag} {out}: not a directory")
    clash = next((out / n for n in files if (out / n).exists() or (out / n).is_symlink()),
                 None)
    if clash is not None:
        raise UsageError(f"{clash} exists: {command} never overwrites a file "
                         f"(choose a new {flag} directory)")
    place = out
    while not place.exists() and place != place.parent:
        place = place.parent
    if not place.is_dir():
        raise UsageError(f"{flag} {out}: cannot be created: {place} is not a directory")
    why = unwritable_reason(place)
    if why:
        raise UsageError(f"{flag} {out}: " + ("not writable" if place == out else
                                              f"cannot be created in {place}") + f" ({why})")


def staging_dir(out: Path, command: str) -> Path:
    """A new hidden directory (a short fresh name, whatever ``out``'s) for the files that
    :func:`publish_dir` moves into ``out`` at the end: inside ``out`` when it exists (so
    only ``out`` need be writable), else beside it (its parents created).  ``command`` is
    the caller's name (kept for callers; the name no longer carries it)."""
    try:
        if out.is_dir():
            return temporary_dir(out)
        out.parent.mkdir(parents=True, exist_ok=True)
        return temporary_dir(out.parent)
    except OSError as exc:
        raise write_error(out, exc) from None


def published(out: Path, tmp: Path, exc: OSError | OutputWriteError) -> OutputWriteError:
    """``exc``, raised while writing a file in the staging directory ``tmp``, as the one
    line naming the file of ``out`` it was for."""
    where = exc.path if isinstance(exc, OutputWriteError) else \
        Path(exc.filename) if exc.filename else None
    name = where.name if where is not None and where.is_relative_to(tmp) and where != tmp \
        else ""
    why = exc.reason if isinstance(exc, OutputWriteError) else reason(exc)
    return OutputWriteError(out / name if name else out, why)


def publish_new(src: Path, dst: Path) -> None:
    """Move ``src`` to ``dst`` unless ``dst`` exists (then :class:`CommandError`).

    A hard link is made and ``src`` removed: the link fails on an existing name, so no
    file is ever replaced, even by a file that appears meanwhile.
    """
    try:
        os.link(src, dst)
    except FileExistsError:
        raise CommandError(f"{dst} exists: this command never overwrites a file "
                           "(choose another output)") from None
    except OSError:
        # A file system without hard links: the exclusive create still refuses to replace.
        with open(src, "rb") as fin:
            try:
                with open(dst, "xb") as fout:
                    shutil.copyfileobj(fin, fout)
            except FileExistsError:
                raise CommandError(f"{dst} exists: this command never overwrites a file "
                                   "(choose another output)") from None
    src.unlink()


def publish_dir(tmp: Path, out: Path, flag: str = "--out") -> list[Path]:
    """Move every file under ``tmp`` to the same place under ``out`` (renaming ``tmp`` if
    ``out`` is new); the files, sorted.  ``flag`` is the option that named ``out``.

    Raises :class:`CommandError` naming the first file that already exists in ``out``, or
    a subdirectory of ``out`` that is a symlink or a file (before moving any).
    """
    files = sorted(p.relative_to(tmp) for p in tmp.rglob("*") if p.is_file())
    if not out.exists() and not out.is_symlink():
        try:
            tmp.rename(out)
            return [out / f for f in files]
        except OSError:
            out.mkdir(parents=True, exist_ok=True)    # created meanwhile: merge below
    if not out.is_dir():
        raise CommandError(f"{out} exists and is not a directory")
    dirs = sorted({f.parent for f in files} - {Path(".")})
    bad = next((out / d for d in dirs if (out / d).is_symlink()
                or ((out / d).exists() and not (out / d).is_dir())), None)
    if bad is not None:
        raise CommandError(f"{bad} is a symlink or a file: this command writes only into "
                           "directories of its own")
    clash = next((out / f for f in files if (out / f).exists() or (out / f).is_symlink()),
                 None)
    if clash is not None:
        raise CommandError(f"{clash} exists: this command never overwrites a file "
                           f"(choose a new {flag} directory)")
    for d in dirs:
        (out / d).mkdir(exist_ok=True)
    for f in files:
        publish_new(tmp / f, out / f)
    return [out / f for f in files]


def stage_export(problem, world, tmp: Path, warn) -> None:
    """Write the files of the module docstring for ``problem`` (its collision ``world``)
    into the (new, empty) directory ``tmp``."""
    from asdtrrt_ompl.files import write_atomic
    from asdtrrt_ompl.model.moveit import (
        HUMBLE,
        JAZZY,
        export_joint_limits,
        export_srdf,
        kinematics_yaml,
        ompl_planning_yaml,
        urdf_root_link,
    )
    from asdtrrt_ompl.model.scene_io import attach_entry, export_scene
    from asdtrrt_ompl.model.urdf import export_pipe_urdf, export_urdf
    from asdtrrt_ompl.model.urdf_arm_srdf import export_urdf_arm_srdf

    robot, scene = world.robot, world.scene
    states = {}
    for kp in world.key.values():
        if kp.q is None:
            warn(f"export: key pose {kp.name} has no configuration ({kp.reason}); "
                 "left out of robot.srdf")
        else:
            states[kp.name] = kp.q
    arm = problem.robot.urdf
    if arm is None:
        export_urdf(robot, tmp / "robot.urdf")
        # The virtual joint goes to the root link of the URDF as written.
        export_srdf(robot, tmp / "robot.srdf", states, urdf_root_link(tmp / "robot.urdf"))
    else:
        # A URDF arm is exported as given (its SRDF too, if it has one).
        write_atomic(tmp / "robot.urdf", arm.urdf.read_bytes())
        if arm.srdf is not None:
            write_atomic(tmp / "robot.srdf", arm.srdf.read_bytes())
        else:   # its group and the self-collision matrix check used
            export_urdf_arm_srdf(robot, tmp / "robot.srdf", states)
    write_atomic(tmp / "kinematics.yaml", kinematics_yaml(robot))
    write_atomic(tmp / "ompl_planning.yaml", ompl_planning_yaml(robot, distribution=JAZZY))
    write_atomic(tmp / "ompl_planning_humble.yaml",
                 ompl_planning_yaml(robot, distribution=HUMBLE))
    export_pipe_urdf(robot, tmp / "pipe.urdf")
    export_joint_limits(robot, tmp / "joint_limits.yaml")
    export_joint_limits(robot, tmp / "joint_limits_pipe_attached.yaml",
                        load_mass=problem.pipe.mass)
    export_scene(scene, tmp, attach=attach_entry(robot))


def write_export(problem, out: Path, warn=lambda line: print(line, file=sys.stderr),
                 world=None) -> list[Path]:
    """Write the files of the module docstring for ``problem`` into ``out``; the files
    written.  ``out`` must hold none of them (:func:`refuse_existing`, checked here too).
    ``world`` is the problem's collision world if the caller has built it already."""
    from asdtrrt_ompl.collision.world import build_world

    out = Path(out)
    refuse_existing(out, FILES, "export")
    world = build_world(problem) if world is None else world
    tmp = staging_dir(out, "export")
    try:
        stage_export(problem, world, tmp, warn)
        return publish_dir(tmp, out)
    except (OSError, OutputWriteError) as exc:  # a full disk, say: one line naming the file
        raise published(out, tmp, exc) from None
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


__all__ = ["FILES", "publish_dir", "publish_new", "published",
           "refuse_existing", "stage_export", "staging_dir", "write_export"]
