"""The controller's trajectory table: a CSV at the 100 ms control cycle, written atomically.

The table is sampled at the control cycle (paper §4.2) with columns ``t, j1..j6,
j1_vel..j6_vel, j1_acc..j6_acc, ee_x, ee_y, ee_z, pipe_attached`` in SI units (s; rad or m;
rad/s or m/s; rad/s² or m/s²; end effector in m; 0/1 flag).

Every file is written to a temporary name in the target directory and renamed into place
(:func:`atomic_target`, also used for the plots), so an interrupted run never leaves a
half-written file under the final name.
"""

from __future__ import annotations

import os
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from asdtrrt_ompl.files import TMP_PREFIX, make_public_file


def csv_columns(dof: int = 6) -> list[str]:
    """Column names of the trajectory CSV for ``dof`` joints (``j1..j{dof}``)."""
    joints = [f"j{i + 1}" for i in range(dof)]
    return (
        ["t"]
        + joints
        + [f"{j}_vel" for j in joints]
        + [f"{j}_acc" for j in joints]
        + ["ee_x", "ee_y", "ee_z", "pipe_attached"]
    )


@dataclass(frozen=True, eq=False)
class TrajectoryTable:
    """The contents of a trajectory CSV (SI units, one row per sample)."""

    times: np.ndarray  # (n,) s
    q: np.ndarray  # (n, dof) rad or m
    qd: np.ndarray  # (n, dof) rad/s or m/s
    qdd: np.ndarray  # (n, dof) rad/s² or m/s²
    ee_xyz: np.ndarray  # (n, 3) m
    pipe_attached: np.ndarray  # (n,) bool


def atomic_target(path: Path, suffix: str) -> Path:
    """A new empty temporary file beside ``path`` (parents created), to be renamed onto it.

    It has a plain ``open``'s mode (``0o666`` less the umask), not ``mkstemp``'s ``0o600``.
    """
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=TMP_PREFIX, suffix=suffix, dir=path.parent)
    os.close(fd)
    return make_public_file(tmp)


def write_trajectory_csv(path, times, q, qd, qdd, ee_xyz, pipe_attached) -> Path:
    """Write the controller table.

    Parameters
    ----------
    path : str or Path
        Output file (parent directories are created).
    times : array_like, shape (n,)
        Sample times [s], non-decreasing.
    q, qd, qdd : array_like, shape (n, dof)
        Joint positions, velocities, accelerations (SI).
    ee_xyz : array_like, shape (n, 3)
        End-effector (tool centre point) position [m].
    pipe_attached : array_like, shape (n,)
        Whether the pipe is held at each sample (written as 0/1).

    Returns
    -------
    Path
        The written file.
    """
    path = Path(path)
    t = np.asarray(times, dtype=float)
    n = t.shape[0] if t.ndim == 1 else -1
    arrays = {"q": q, "qd": qd, "qdd": qdd}
    mats = {k: np.asarray(v, dtype=float) for k, v in arrays.items()}
    ee = np.asarray(ee_xyz, dtype=float)
    att = np.asarray(pipe_attached)
    if n < 0:
        raise ValueError(f"times must be 1-D, got shape {t.shape}")
    dof = mats["q"].shape[1] if mats["q"].ndim == 2 else -1
    for k, m in mats.items():
        if m.shape != (n, dof):
            raise ValueError(f"{k} must have shape ({n}, dof), got {m.shape}")
    if ee.shape != (n, 3):
        raise ValueError(f"ee_xyz must have shape ({n}, 3), got {ee.shape}")
    if att.shape != (n,):
        raise ValueError(f"pipe_attached must have shape ({n},), got {att.shape}")
    if n > 1 and np.any(np.diff(t) < 0.0):
        raise ValueError("times must be non-decreasing")
    body = np.column_stack([t, mats["q"], mats["qd"], mats["qdd"], ee, att.astype(bool)])
    # 12 significant digits: below 1e-11 relative, far finer than any joint sensor.
    fmt = ["%.12g"] * (body.shape[1] - 1) + ["%d"]
    tmp = atomic_target(path, ".csv")
    try:
        np.savetxt(tmp, body, fmt=fmt, delimiter=",", header=",".join(csv_columns(dof)),
                   comments="")
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)
    return path


def read_trajectory_csv(path) -> TrajectoryTable:
    """Read a table written by :func:`write_trajectory_csv`.

    Raises
    ------
    ValueError
        If the header is not exactly the expected column list.
    """
    path = Path(path)
    with path.open(encoding="utf-8") as f:
        header = f.readline().strip().split(",")
    dof = (len(header) - 5) // 3
    if dof < 1 or header != csv_columns(dof):
        raise ValueError(f"{path}: unexpected columns {header}")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return TrajectoryTable(
        times=data[:, 0],
        q=data[:, 1 : 1 + dof],
        qd=data[:, 1 + dof : 1 + 2 * dof],
        qdd=data[:, 1 + 2 * dof : 1 + 3 * dof],
        ee_xyz=data[:, 1 + 3 * dof : 4 + 3 * dof],
        pipe_attached=data[:, -1].astype(bool),
    )


__all__ = ["TrajectoryTable", "atomic_target", "csv_columns", "read_trajectory_csv",
           "write_trajectory_csv"]
