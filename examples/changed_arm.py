#!/usr/bin/env python
"""Export a changed arm as URDF + SRDF, to plan the roadway task with ``--robot-urdf``.

    python examples/changed_arm.py --out /tmp/changed-arm
    python -m asdtrrt_ompl plan problems/roadway.yaml \
        --robot-urdf /tmp/changed-arm/robot.urdf --out /tmp/plan-changed-arm

The arm is the paper's with other dimensions: a column 101 mm taller (d1 = 760 mm), a
shoulder offset 20 mm longer (a1 = 220 mm) and an outer boom 200 mm shorter (2000 mm, so
that the retracted telescope still clears the gripper at the home pose).  ``--out`` must be
new or empty (``asdtrrt export`` writes there: robot.urdf, robot.srdf, the scene, ...).
"""

import argparse
import dataclasses
import sys
from pathlib import Path

from asdtrrt_ompl.cli.export import write_export
from asdtrrt_ompl.errors import AsdtrrtError
from asdtrrt_ompl.problem.roadway import load_problem
from asdtrrt_ompl.problem.units import MM

ROOT = Path(__file__).resolve().parent.parent

#: The changed dimensions [mm].
COLUMN_D1, SHOULDER_A1, OUTER_BOOM_LENGTH = 760.0, 220.0, 2000.0


def changed_problem(path: Path = ROOT / "problems" / "roadway.yaml"):
    """The roadway problem with the changed arm (module docstring)."""
    problem = load_problem(path)
    robot = problem.robot
    dh = list(robot.dh)
    dh[0] = dataclasses.replace(dh[0], d=COLUMN_D1 * MM)
    dh[1] = dataclasses.replace(dh[1], a=SHOULDER_A1 * MM)
    geometry = dataclasses.replace(robot.geometry, outer_boom_length=OUTER_BOOM_LENGTH * MM)
    return dataclasses.replace(problem, robot=dataclasses.replace(
        robot, name="pipe_installer_changed", dh=tuple(dh), geometry=geometry))


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", required=True, help="new or empty output directory")
    args = parser.parse_args()
    try:
        written = write_export(changed_problem(), Path(args.out))
    except AsdtrrtError as exc:
        print(f"changed_arm.py: error: {exc}", file=sys.stderr)
        return 2
    print(f"wrote {args.out}: " + ", ".join(p.name for p in written))
    return 0


if __name__ == "__main__":
    sys.exit(main())
