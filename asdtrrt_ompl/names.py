"""The project's vocabulary: one word per idea, one name per quantity with its unit.

Words
-----
solve
    One call of a planner's ``solve``: a search, its cuts and its final check.
run
    One benchmark run: one solve of one planner on one experiment, one row of the
    benchmark database's ``runs`` table.
cut
    Shortening a path by replacing a stretch of it with one straight motion (the corner
    cutting of the paper's §3.1.2, and ``shorten()`` for another planner's path).  A cut is
    accepted only after the full check of its new motion.
cheap check, full check
    The two levels of a motion check.  The cheap check samples the motion at the state
    validity checker's resolution; the full check samples it at the final density, or, on
    the arm, is the swept certificate.  A motion's full check implies its cheap check.

Names
-----
:data:`QUANTITIES` lists every quantity that leaves the program (benchmark columns,
``summary.json`` keys, CSV columns) once, with its unit.  :data:`OLD_NAMES` maps a name an
earlier version wrote to the name written now: readers accept both, writers only the new.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass


@dataclass(frozen=True)
class Quantity:
    """One quantity as it is written out.

    Attributes
    ----------
    name : str
        The key or column name, ending in its unit where it has one (``_s``, ``_m``,
        ``_mm``, ``_rad``, ``_deg``).
    unit : str
        The SI unit, or ``"1"`` for a count or a ratio.
    meaning : str
        What it is, in one line.
    """

    name: str
    unit: str
    meaning: str


QUANTITIES: tuple[Quantity, ...] = (
    # --- planners: a solve's counters (benchmark columns) ---
    Quantity("validity_checks", "1", "state validity checks a solve asked for"),
    Quantity("cheap_motion_checks", "1", "cheap motion checks a solve asked for"),
    Quantity("full_motion_checks", "1", "full motion checks a solve asked for"),
    Quantity("cut_motion_checks", "1", "motion checks a solve's cuts asked for"),
    Quantity("check_ratio", "1",
             "a solve's checks over the checks that verify its returned path once"),
    Quantity("clearance_guidance_share", "1",
             "guidance by clearance()'s share of a solve's work, as clearance_share bounds it"),
    Quantity("clearance_guidance_seconds", "s", "a solve's seconds in guidance by clearance()"),
    # --- plan outputs: summary.json, trajectory.csv ---
    Quantity("duration_s", "s", "the retimed trajectory's duration"),
    Quantity("ee_path_length_mm", "mm", "the end-effector (tool centre point) path length"),
    # --- benchmark runs and studies ---
)

OLD_NAMES: dict[str, str] = {
    # --- planners: a solve's counters (benchmark columns) ---
    "shortcut_motion_checks": "cut_motion_checks",
    # --- plan outputs: summary.json, trajectory.csv ---
    "operation_time": "duration_s",
    "ee_path_mm": "ee_path_length_mm",
    "tcp_length_mm": "ee_path_length_mm",
    # --- benchmark runs and studies ---
}


def current_name(name: str) -> str:
    """The name written now for ``name`` (itself when it is not an old name)."""
    return OLD_NAMES.get(name, name)


def with_current_names(record: Mapping[str, object]) -> dict[str, object]:
    """``record`` with every old key renamed to its current name.

    Where both an old key and its current name are present, the current one wins.
    """
    out = {current_name(key): value for key, value in record.items() if key in OLD_NAMES}
    out.update({key: value for key, value in record.items() if key not in OLD_NAMES})
    return out


def quantity(name: str) -> Quantity:
    """The listed quantity called ``name`` (or its current name).

    Raises
    ------
    KeyError
        When no quantity of that name is listed.
    """
    wanted = current_name(name)
    for entry in QUANTITIES:
        if entry.name == wanted:
            return entry
    raise KeyError(f"no quantity named {name!r} in asdtrrt_ompl.names.QUANTITIES")
