"""The ``export`` command: ``--out DIR`` (the files of :mod:`asdtrrt_ompl.cli.export`),
``--moveit-package DIR`` (the config package of :mod:`asdtrrt_ompl.cli.export_package`), or
both from one collision world.  Both directories are checked before any work, so a refusal
of the second leaves the first untouched.
"""

from __future__ import annotations

from pathlib import Path

from asdtrrt_ompl.cli.export import FILES, refuse_existing, write_export
from asdtrrt_ompl.cli.export_package import (
    package_files,
    refuse_package_dir,
    write_moveit_package,
)
from asdtrrt_ompl.errors import UsageError


def export_command(args) -> int:
    """Write the files of the module docstring into ``args.out`` and, with
    ``--moveit-package``, the MoveIt 2 config package into that directory."""
    from asdtrrt_ompl.collision.world import build_world
    from asdtrrt_ompl.problem.roadway import load_problem

    out = None if args.out is None else Path(args.out)
    package = getattr(args, "moveit_package", None)
    package = None if package is None else Path(package)
    if out is None and package is None:
        raise UsageError("export: give --out DIR, --moveit-package DIR or both")
    problem = load_problem(args.problem, robot_urdf=getattr(args, "robot_urdf", None))
    if out is not None:
        refuse_existing(out, FILES, "export")
    if package is not None:
        refuse_package_dir(package, package_files(problem))
    world = build_world(problem)
    if out is not None:
        written = write_export(problem, out, world=world)
        print(f"wrote {out}: " + ", ".join(p.name for p in written))
    if package is not None:
        written = write_moveit_package(problem, package, world=world,
                                       distribution=getattr(args, "ros_distro", "jazzy"))
        print(f"wrote the MoveIt 2 config package {package}: "
              + ", ".join(str(p.relative_to(package)) for p in written))
    return 0


__all__ = ["export_command"]
