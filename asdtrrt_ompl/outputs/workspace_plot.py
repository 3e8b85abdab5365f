"""The Monte Carlo workspace (paper Fig 5) as a CSV table and a four-panel picture.

The samples come from :func:`asdtrrt_ompl.model.workspace.sample_workspace`: TCP positions
[m, world frame] without the pipe constraint (cyan, as in Fig 5) and with the pipe held
level along the carry axis (red), plus optionally one pipe's central axis (green).  Both
files are written atomically (a temporary name, then a rename).
"""

from __future__ import annotations

import csv
import os
from pathlib import Path

import numpy as np

from asdtrrt_ompl.files import make_public_file
from asdtrrt_ompl.outputs.plots import save_png
from asdtrrt_ompl.outputs.trajectory_csv import atomic_target

FREE_COLOR = "cyan"
PIPE_COLOR = "red"
AXIS_COLOR = "green"
#: Opacity of the free samples, drawn under the pipe-level ones.
FREE_ALPHA = 0.5


def write_workspace_csv(path: str | Path, points_free: np.ndarray | None,
                        points_pipe: np.ndarray | None) -> Path:
    """Write the samples as CSV: ``set,x,y,z`` with set = ``free`` or ``pipe``, metres."""
    path = Path(path)
    tmp = atomic_target(path, ".csv")
    try:
        _write_rows(tmp, points_free, points_pipe)
        make_public_file(tmp)
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)
    return path


def _write_rows(path: Path, points_free, points_pipe) -> None:
    with open(path, "w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow(["set", "x", "y", "z"])
        for label, pts in (("free", points_free), ("pipe", points_pipe)):
            if pts is None:
                continue
            for x, y, z in np.asarray(pts, dtype=float).reshape(-1, 3):
                w.writerow([label, repr(float(x)), repr(float(y)), repr(float(z))])


def plot_workspace(points_free: np.ndarray | None, points_pipe: np.ndarray | None,
                   out_png: str | Path, *, pipe_axis: np.ndarray | None = None,
                   title: str | None = None) -> Path:
    """Four panels like Fig 5: (a) 3-D, (b) Y-Z, (c) X-Z, (d) X-Y; cyan free, red pipe.

    Parameters
    ----------
    points_free, points_pipe : (n, 3) arrays or None
        TCP positions [m] without and with the pipe constraint.
    out_png : path
    pipe_axis : (2, 3) array, optional
        A pipe's central axis drawn in green (e.g.
        :func:`asdtrrt_ompl.model.workspace.pipe_axis_segment`).
    title : str, optional
    """
    from matplotlib.figure import Figure  # no pyplot: no GUI backend, no global state

    fig = Figure(figsize=(12, 10), dpi=100)
    sets = [(np.asarray(p).reshape(-1, 3), c, lab) for p, c, lab in
            ((points_free, FREE_COLOR, "without pipe"), (points_pipe, PIPE_COLOR, "with pipe"))
            if p is not None]
    # Drawing order is the list order (computed_zorder off): matplotlib's default sorts whole
    # scatter collections by their mean depth and put the large cyan cloud over the red one.
    # The free set, drawn first, is made faint so that the pipe-level set inside it shows.
    ax = fig.add_subplot(2, 2, 1, projection="3d", computed_zorder=False)
    for k, (p, c, lab) in enumerate(sets):
        ax.scatter(p[:, 0], p[:, 1], p[:, 2], s=2, c=c, label=lab, depthshade=False,
                   alpha=FREE_ALPHA if c == FREE_COLOR else 1.0, zorder=1 + k,
                   edgecolors="none")
    if pipe_axis is not None:
        ax.plot(*np.asarray(pipe_axis).T, color=AXIS_COLOR, lw=3, label="pipe axis",
                zorder=1 + len(sets))
    everything = np.vstack([p for p, _, _ in sets] or [np.zeros((1, 3))])
    ax.set_box_aspect(np.maximum(np.ptp(everything, axis=0), 1e-3))   # true proportions
    ax.set_xlabel("X [m]")
    ax.set_ylabel("Y [m]")
    ax.set_zlabel("Z [m]")
    ax.set_title("(a) X-Y-Z")
    legend = ax.legend(loc="upper left", markerscale=6)
    for handle in legend.legend_handles:
        handle.set_alpha(1.0)        # the faint free samples' marker legible in the legend
    for k, (i, j, name) in enumerate(((1, 2, "(b) Y-Z"), (0, 2, "(c) X-Z"), (0, 1, "(d) X-Y"))):
        a = fig.add_subplot(2, 2, k + 2)
        for k, (p, c, _) in enumerate(sets):
            a.scatter(p[:, i], p[:, j], s=2, c=c, zorder=1 + k, edgecolors="none",
                      alpha=FREE_ALPHA if c == FREE_COLOR else 1.0)
        if pipe_axis is not None:
            seg = np.asarray(pipe_axis)
            a.plot(seg[:, i], seg[:, j], color=AXIS_COLOR, lw=2, zorder=1 + len(sets))
        a.set_xlabel("XYZ"[i] + " [m]")
        a.set_ylabel("XYZ"[j] + " [m]")
        a.set_aspect("equal", adjustable="datalim")
        a.grid(True, lw=0.3)
        a.set_title(name)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return save_png(fig, out_png, dpi=100)


__all__ = ["plot_workspace", "write_workspace_csv"]
