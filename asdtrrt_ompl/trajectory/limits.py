"""Joint limits of the retimers: validation, and derating for the carried load, eq (22).

The unloaded limits are the paper's §4.2 (revolute 20 °/s, 20 °/s²; prismatic 250 mm/s,
250 mm/s², in SI in the problem file); while the pipe is carried they are scaled by
``1 - m/m_max`` (eq (22)).
"""

from __future__ import annotations

import numpy as np


def derated_limits(
    v_max: np.ndarray, a_max: np.ndarray, load_mass: float, payload_capacity: float
) -> tuple[np.ndarray, np.ndarray]:
    """Joint limits derated for a carried load, eq (22).

    ``|q̇| ≤ v_max (1 - m/m_max)`` and ``|q̈| ≤ a_max (1 - m/m_max)``.

    Parameters
    ----------
    v_max, a_max : array_like, shape (dof,)
        Unloaded velocity [rad/s or m/s] and acceleration [rad/s² or m/s²] limits.
    load_mass : float
        Carried mass m [kg] (0 when nothing is held).
    payload_capacity : float
        Rated payload m_max [kg]; must exceed ``load_mass``.

    Returns
    -------
    v, a : ndarray, shape (dof,)
        New arrays (the inputs are not modified).
    """
    v = positive_vector(v_max, "v_max")
    a = positive_vector(a_max, "a_max")
    if not payload_capacity > 0.0:
        raise ValueError(f"payload_capacity must be positive, got {payload_capacity}")
    if not 0.0 <= load_mass < payload_capacity:
        raise ValueError(
            f"load_mass must be in [0, payload_capacity={payload_capacity}), got {load_mass}"
        )
    factor = 1.0 - load_mass / payload_capacity
    return v * factor, a * factor


def positive_vector(x, name: str, dof: int | None = None) -> np.ndarray:
    """``x`` as a new 1-D float array of finite positive limits (ValueError otherwise).

    With ``dof`` the shape must be ``(dof,)``; ``name`` is used in the error message.
    """
    arr = np.array(x, dtype=float)
    if arr.ndim != 1 or (dof is not None and arr.shape[0] != dof):
        want = f"({dof},)" if dof is not None else "(dof,)"
        raise ValueError(f"{name} must have shape {want}, got {arr.shape}")
    if not np.all(np.isfinite(arr)) or np.any(arr <= 0.0):
        raise ValueError(f"{name} must be finite and positive, got {arr}")
    return arr


__all__ = ["derated_limits", "positive_vector"]
