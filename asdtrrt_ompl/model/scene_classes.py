"""Obstacle classes of the roadway scene, for colours and labels (replay, ``.scene`` export).

A problem file names its obstacles freely; the class is read from the name: the roadway
shell (``floor``, ``roof``, ``wall_*``), the ``vehicle``, the pipe bin (``bin_*`` but the
pipe lying in it), the placement ``bracket*``, the pipe to be installed (``grasp_pipe``),
other pipes (names holding ``pipe``), and everything else as clutter.  The point cloud is a
class of its own (``rock scan``).
"""

from __future__ import annotations

from asdtrrt_ompl.model.scene import GRASP_PIPE, SHELL_NAMES, VEHICLE

#: Class -> RGBA (0..1), in the order legends list them.
CLASS_RGBA: dict[str, tuple[float, float, float, float]] = {
    "roadway": (0.55, 0.50, 0.45, 0.25),
    "rock scan": (0.45, 0.40, 0.35, 1.0),
    "vehicle": (0.95, 0.75, 0.10, 0.6),
    "pipe bin": (0.40, 0.55, 0.85, 0.7),
    "bracket": (0.10, 0.70, 0.65, 0.9),
    "pipe to install": (1.00, 0.50, 0.05, 0.9),
    "pipes": (0.60, 0.35, 0.75, 0.8),
    "clutter": (0.50, 0.52, 0.60, 0.8),
}


def obstacle_class(name: str) -> str:
    """The class of an obstacle of the scene, from its name (see the module docstring)."""
    if name in SHELL_NAMES:
        return "roadway"
    if name == VEHICLE:
        return "vehicle"
    if name == GRASP_PIPE:
        return "pipe to install"
    if "pipe" in name:
        return "pipes"
    if name.startswith("bin_"):
        return "pipe bin"
    if name.startswith("bracket"):
        return "bracket"
    return "clutter"


def class_rgba(name: str) -> tuple[float, float, float, float]:
    """RGBA of the obstacle ``name``'s class."""
    return CLASS_RGBA[obstacle_class(name)]


__all__ = ["CLASS_RGBA", "class_rgba", "obstacle_class"]
