"""Trajectory pictures: joint curves (paper Fig 17) and the end-effector path (Fig 20).

The joint curves are drawn in degrees and millimetres as the paper draws them, the path in
millimetres.  Figures use matplotlib's Agg backend (no display) and are saved atomically.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path

import numpy as np

from asdtrrt_ompl.files import make_public_file
from asdtrrt_ompl.outputs.trajectory_csv import atomic_target


def agg_pyplot():
    """``matplotlib.pyplot`` on the Agg backend (files only, no window)."""
    import matplotlib

    # No display on the planning computer or in CI.
    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    return plt


def save_claimed(fig, path: Path, claim: Callable[[Path], Path], dpi: int = 120) -> Path:
    """Lay ``fig`` out, write it where ``claim(path)`` says (an output directory's own file)
    and close it, also when writing fails."""
    fig.tight_layout()
    try:
        path = claim(path)
        fig.savefig(path, dpi=dpi, bbox_inches="tight")
    finally:
        agg_pyplot().close(fig)
    return path


def save_png(fig, out_png, dpi: int = 130) -> Path:
    """Write ``fig`` as PNG atomically (a temporary name, then a rename) and close it,
    also when writing fails."""
    out = Path(out_png)
    try:
        tmp = atomic_target(out, ".png")
        try:
            fig.savefig(tmp, format="png", dpi=dpi)
            make_public_file(tmp)
            os.replace(tmp, out)
        finally:
            tmp.unlink(missing_ok=True)
    finally:
        agg_pyplot().close(fig)
    return out


def _limit_curve(limit, n: int, dof: int) -> np.ndarray:
    lim = np.asarray(limit, dtype=float)
    return np.broadcast_to(lim, (n, dof)) if lim.ndim == 1 else lim


def plot_joint_curves(
    times,
    q,
    qd,
    qdd,
    joint_types: Sequence[str],
    v_max,
    a_max,
    out_png,
    *,
    events: Mapping[str, float] | None = None,
    title: str | None = None,
) -> Path:
    """Joint angle, velocity and acceleration curves, as the paper's Fig 17.

    Panels: (a) revolute angles [°], (b) revolute velocities [°/s] and (c) accelerations
    [°/s²] with their ± limits dashed, (d) the prismatic joint(s): position [mm], velocity
    [mm/s] and acceleration [mm/s²] with limits.

    Parameters
    ----------
    times : array_like, shape (n,)
    q, qd, qdd : array_like, shape (n, dof), SI
    joint_types : sequence of ``"revolute"`` / ``"prismatic"``, length dof
    v_max, a_max : array_like, shape (dof,) or (n, dof)
        Limits in SI; per sample when they change over time (eq (22) derating while the
        pipe is carried), drawn as steps.
    out_png : str or Path
    events : mapping name -> time [s], optional
        Vertical markers (e.g. grasp, release).
    title : str, optional
    """
    plt = agg_pyplot()
    t = np.asarray(times, dtype=float)
    q, qd, qdd = (np.asarray(x, dtype=float) for x in (q, qd, qdd))
    n, dof = q.shape
    types = list(joint_types)
    if len(types) != dof or any(k not in ("revolute", "prismatic") for k in types):
        raise ValueError(f"joint_types must be {dof} of 'revolute'/'prismatic', got {types}")
    vl = _limit_curve(v_max, n, dof)
    al = _limit_curve(a_max, n, dof)
    rev = [j for j in range(dof) if types[j] == "revolute"]
    pri = [j for j in range(dof) if types[j] == "prismatic"]

    fig = plt.figure(figsize=(13, 9), constrained_layout=True)
    outer = fig.add_gridspec(2, 2)
    ax_a = fig.add_subplot(outer[0, 0])
    ax_b = fig.add_subplot(outer[0, 1], sharex=ax_a)
    ax_c = fig.add_subplot(outer[1, 0], sharex=ax_a)
    inner = outer[1, 1].subgridspec(3, 1)
    ax_d = [fig.add_subplot(inner[i], sharex=ax_a) for i in range(3)]
    deg = 180.0 / np.pi

    def limits(ax, lim, scale, joints, label):
        # One dashed pair per distinct limit curve (joints sharing a limit share a line).
        seen = []
        for j in joints:
            curve = lim[:, j] * scale
            if any(np.allclose(curve, s) for s in seen):
                continue
            seen.append(curve)
            ax.step(t, curve, "k--", lw=0.8, where="post", label=label if len(seen) == 1 else None)
            ax.step(t, -curve, "k--", lw=0.8, where="post")

    for j in rev:
        name = f"joint {j + 1}"
        ax_a.plot(t, q[:, j] * deg, label=name)
        ax_b.plot(t, qd[:, j] * deg, label=name)
        ax_c.plot(t, qdd[:, j] * deg, label=name)
    limits(ax_b, vl, deg, rev, "limit")
    limits(ax_c, al, deg, rev, "limit")
    ax_a.set(title="(a) revolute joint angles", ylabel="angle [°]")
    ax_b.set(title="(b) revolute joint velocities", ylabel="velocity [°/s]")
    ax_c.set(title="(c) revolute joint accelerations", ylabel="acceleration [°/s²]",
             xlabel="time [s]")
    for j in pri:
        name = f"joint {j + 1}"
        ax_d[0].plot(t, q[:, j] * 1e3, label=name)
        ax_d[1].plot(t, qd[:, j] * 1e3, label=name)
        ax_d[2].plot(t, qdd[:, j] * 1e3, label=name)
    limits(ax_d[1], vl, 1e3, pri, "limit")
    limits(ax_d[2], al, 1e3, pri, "limit")
    names = ", ".join(str(j + 1) for j in pri) or "none"
    ax_d[0].set(title=f"(d) prismatic joint {names}", ylabel="[mm]")
    ax_d[1].set(ylabel="[mm/s]")
    ax_d[2].set(ylabel="[mm/s²]", xlabel="time [s]")
    for ax in [ax_a, ax_b, ax_c, *ax_d]:
        ax.grid(True, alpha=0.3)
        for k, (name, te) in enumerate((events or {}).items()):
            ax.axvline(te, color=f"C{(k + 6) % 10}", lw=0.8, ls=":",
                       label=name if ax in (ax_a, ax_d[0]) else None)
    for ax in (ax_a, ax_b, ax_c, ax_d[0]):
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=7, loc="best")
    if title:
        fig.suptitle(title)
    return save_png(fig, out_png)


def clip_polyline(points: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> list[np.ndarray]:
    """The parts (2-point segments) of a polyline inside the box ``[lo, hi]``.

    Each segment is clipped on its own (Liang-Barsky), so an edge that leaves the box is
    cut at the box face instead of vanishing.
    """
    out = []
    for p0, p1 in zip(points[:-1], points[1:], strict=True):
        d = p1 - p0
        t0, t1 = 0.0, 1.0
        inside = True
        for k in range(3):
            if abs(d[k]) < 1e-15:
                if p0[k] < lo[k] or p0[k] > hi[k]:
                    inside = False
                    break
                continue
            ta, tb = (lo[k] - p0[k]) / d[k], (hi[k] - p0[k]) / d[k]
            t0, t1 = max(t0, min(ta, tb)), min(t1, max(ta, tb))
            if t0 > t1:
                inside = False
                break
        if inside:
            out.append(np.array([p0 + t0 * d, p0 + t1 * d]))
    return out


def plot_ee_path_3d(
    ee_xyz,
    key_points: Mapping[str, Sequence[float]],
    out_png,
    *,
    pipe_attached=None,
    pipe_ends=None,
    outline: Sequence[np.ndarray] | None = None,
    title: str | None = None,
) -> Path:
    """End-effector path in 3-D with labelled key poses, as the paper's Fig 20 (axes in mm).

    The carrying part of the path is drawn first and the free part over it, dashed: the
    descent to the grasp and the lift after it run along the same line.

    Parameters
    ----------
    ee_xyz : array_like, shape (n, 3)
        End-effector positions [m].
    key_points : mapping name -> xyz [m]
        Key poses to mark (a1, c1, a2, f, d, e, …).
    out_png : str or Path
    pipe_attached : array_like of bool, shape (n,), optional
        Draws the carrying part of the path in a second colour.
    pipe_ends : pair of (n, 3) arrays [m], optional
        Positions of the pipe's two ends (the paper's Fig 13), drawn where
        ``pipe_attached`` (or everywhere without it).
    outline : sequence of (k, 3) arrays [m], optional
        Scene wireframe (e.g. :func:`asdtrrt_ompl.outputs.task_plots.scene_outline`),
        drawn faintly and clipped to the plotted box.
    title : str, optional
    """
    plt = agg_pyplot()
    p = np.asarray(ee_xyz, dtype=float) * 1e3
    if p.ndim != 2 or p.shape[1] != 3:
        raise ValueError(f"ee_xyz must have shape (n, 3), got {p.shape}")
    att = None if pipe_attached is None else np.asarray(pipe_attached, dtype=bool)
    if att is not None and att.shape != (len(p),):
        raise ValueError(f"pipe_attached must have shape ({len(p)},), got {att.shape}")
    fig = plt.figure(figsize=(9, 7.5), constrained_layout=True)
    # Draw in the order given (zorder), not by matplotlib's per-artist depth guess, which
    # put the free path under the carried one.
    ax = fig.add_subplot(projection="3d", computed_zorder=False)
    data = [p]
    ends = []
    if pipe_ends is not None:
        for e in pipe_ends:
            e = np.asarray(e, dtype=float) * 1e3
            if e.shape != p.shape:
                raise ValueError(f"pipe_ends must be two arrays of shape {p.shape}")
            if att is not None:
                e = np.where(att[:, None], e, np.nan)
            ends.append(e)
            data.append(e[np.isfinite(e).all(axis=1)])
    keys = [np.asarray(x, dtype=float) * 1e3 for x in key_points.values()]
    everything = np.vstack(data + keys)
    lo, hi = everything.min(axis=0), everything.max(axis=0)
    pad = 0.08 * max(float(np.max(hi - lo)), 1.0)
    lo, hi = lo - pad, hi + pad
    for line in outline or ():
        for seg in clip_polyline(np.asarray(line, dtype=float) * 1e3, lo, hi):
            ax.plot(*seg.T, color="0.55", lw=0.5, alpha=0.8, zorder=1)
    for e, name, color in zip(ends, ("pipe end A", "pipe end B"), ("C4", "C6"), strict=False):
        ax.plot(*e.T, color=color, lw=1.2, ls="-", zorder=2, label=name)
    if att is None:
        ax.plot(*p.T, "C0-", lw=1.8, zorder=3, label="end-effector path")
    else:
        free = np.where(att, np.nan, 1.0)[:, None] * p
        held = np.where(att, 1.0, np.nan)[:, None] * p
        ax.plot(*held.T, "C3-", lw=1.8, zorder=3, label="carrying pipe")
        ax.plot(*free.T, color="C0", lw=2.4, ls=(0, (4, 3)), zorder=4, label="without pipe")
    for name, k in zip(key_points, keys, strict=True):
        ax.scatter(*k, color="k", s=18, depthshade=False, zorder=5)
        ax.text(*k, f" {name}", fontsize=9, zorder=6)
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_zlim(lo[2], hi[2])
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    ax.set_zlabel("z [mm]")
    # Equal scale on the three axes so the path's shape is not distorted.
    ax.set_box_aspect(hi - lo)
    ax.legend(loc="upper left", fontsize=8)
    if title:
        ax.set_title(title)
    return save_png(fig, out_png)


__all__ = ["agg_pyplot", "clip_polyline", "plot_ee_path_3d", "plot_joint_curves", "save_png"]
