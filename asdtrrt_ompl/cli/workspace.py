"""The ``workspace`` command: the paper's Monte Carlo workspace (Fig 5) as a picture and CSV.

``workspace.png`` and ``workspace.csv`` are written into a temporary directory (inside
``--out`` if it exists, else beside it) and moved into it at the end; a file of that name
already in ``--out`` is never replaced, and an ``--out`` that cannot be written is refused
(the command stops before sampling, naming it).
"""

from __future__ import annotations

import shutil
from pathlib import Path

FILES = ("workspace.png", "workspace.csv")


def workspace_command(args) -> int:
    """Sample the reachable TCP positions, free and pipe-level, and write them."""
    import numpy as np

    from asdtrrt_ompl.cli.export import publish_dir, published, refuse_existing, staging_dir
    from asdtrrt_ompl.collision.world import build_robot
    from asdtrrt_ompl.files import OutputWriteError
    from asdtrrt_ompl.model.workspace import pipe_axis_segment, sample_workspace
    from asdtrrt_ompl.outputs.workspace_plot import plot_workspace, write_workspace_csv
    from asdtrrt_ompl.problem.roadway import load_problem

    problem = load_problem(args.problem, robot_urdf=getattr(args, "robot_urdf", None))
    robot = build_robot(problem)
    out = Path(args.out)
    refuse_existing(out, FILES, "workspace")
    rng = np.random.default_rng(args.seed)
    free = sample_workspace(robot, args.samples, rng, pipe_constraint=False)
    level = sample_workspace(robot, args.samples, rng, pipe_constraint=True)
    tmp = staging_dir(out, "workspace")
    try:
        write_workspace_csv(tmp / "workspace.csv", free.points, level.points)
        # The green line of Fig 5: the pipe's axis at one pipe-level sample.
        axis = pipe_axis_segment(robot, level.joints[0]) if len(level.joints) else None
        plot_workspace(free.points, level.points, tmp / "workspace.png", pipe_axis=axis,
                       title=f"{problem.name}: Monte Carlo workspace, {args.samples} samples "
                             f"each (seed {args.seed})")
        publish_dir(tmp, out)
    except (OSError, OutputWriteError) as exc:  # a full disk, say: one line naming the file
        raise published(out, tmp, exc) from None
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print(f"wrote {out / 'workspace.png'} and {out / 'workspace.csv'} "
          f"({len(free.points)} free, {len(level.points)} pipe-level samples)")
    return 0


__all__ = ["workspace_command"]
