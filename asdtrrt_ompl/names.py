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

Paths
-----
A key inside an object of ``summary.json`` is named by its path: the keys from the top
joined by ``/`` (``checks/repairs``).  ``*`` stands for every element of a list
(``segments/*/waypoints``), and in a list of objects that carry an ``id`` the id names its
object (``targets/duration_vs_paper``).  A name without ``/`` is a top-level key or a
column; in a column name ``*`` stands for a joint's number (``j*_vel``).  :data:`OLD_NAMES`
uses the same paths: ``"checks/min_clearance_m": "min_clearance_m"`` says that the key
moved from under ``checks`` to the top level.  An old path with ``*`` and its new path share
their keys up to the ``*``: the key moves within each element.  A summary.json of any
version is read in the current shape through
:func:`asdtrrt_ompl.outputs.summary.current_summary`.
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
        The SI unit, ``"1"`` for a count or a ratio, or ``""`` for text, a flag or a
        group of keys.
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
    Quantity("problem", "", "the problem file's name"),
    Quantity("problem_path", "", "the problem file planned, which view rebuilds the replay from"),
    Quantity("problem_sha256", "", "SHA-256 of the problem file's bytes as planned"),
    Quantity("robot_urdf", "", "the URDF the arm was read from (only from plan --robot-urdf)"),
    Quantity("planner", "", "the planner's display name"),
    Quantity("planner_algorithm", "", "the planner's registry name"),
    Quantity("retime", "", "the retimer: toppra or quintic"),
    Quantity("seed", "1", "the seed every random choice flows from"),
    Quantity("time_limit_per_segment_s", "s", "each planned segment's time limit"),
    Quantity("planning_time_s", "s", "the planners' solve times summed over the planned segments"),
    Quantity("wall_time_s", "s", "the whole plan: planning, retiming and checks"),
    Quantity("duration_s", "s", "the retimed trajectory's duration"),
    Quantity("ee_path_length_mm", "mm", "the end-effector (tool centre point) path length"),
    Quantity("grasp_time_s", "s", "when the gripper takes the pipe (the free phase's end)"),
    Quantity("max_velocity_ratio", "1", "the largest joint speed over its limit"),
    Quantity("max_acceleration_ratio", "1", "the largest joint acceleration over its limit"),
    Quantity("max_pipe_tilt_deg", "deg", "the carried pipe's largest tilt from level"),
    Quantity("safety_clearance_m", "m", "the clearance the plan kept from every obstacle"),
    Quantity("self_clearance_m", "m", "the distance the plan kept between the robot's own bodies"),
    Quantity("min_clearance_m", "m",
             "the least distance measured to an obstacle that is not an exempt contact"),
    Quantity("min_clearance_at", "", "where min_clearance_m was measured"),
    Quantity("min_clearance_at/time_s", "s", "its time on the trajectory"),
    Quantity("min_clearance_at/body", "", "the robot's body (or the pipe)"),
    Quantity("min_clearance_at/obstacle", "", "the obstacle"),
    Quantity("min_self_clearance_m", "m",
             "the least distance measured between the robot's own bodies"),
    Quantity("collision_free", "", "whether every re-check sample kept its clearance"),
    Quantity("safety", "", "the safety section as planned, beyond the two clearances"),
    Quantity("safety/pipe_swing_deg", "deg", "the pipe's swing the clearance allows for"),
    Quantity("safety/pipe_swing_allowance_m", "m",
             "the distance that swing adds at the pipe's ends"),
    Quantity("safety/exempt", "", "the pairs exempt from the clearance"),
    Quantity("safety/exempt/*/pair", "", "the two bodies"),
    Quantity("safety/exempt/*/where", "", "where they are exempt"),
    Quantity("checks", "", "the re-check's details"),
    Quantity("checks/collision_times_s", "s",
             "the first ten sample times that broke the clearance"),
    Quantity("checks/min_self_clearance_at", "", "where min_self_clearance_m was measured"),
    Quantity("checks/min_self_clearance_at/time_s", "s", "its time on the trajectory"),
    Quantity("checks/min_self_clearance_at/body", "", "one body"),
    Quantity("checks/min_self_clearance_at/obstacle", "", "the other body"),
    Quantity("checks/rest_speed_at_start_grasp_release", "rad/s or m/s",
             "the largest joint speed at the start, the grasp and the release"),
    Quantity("checks/recheck_dt_s", "s", "the re-check's sample spacing"),
    Quantity("checks/ratio_dt_s", "s", "the limit ratios' sample spacing"),
    Quantity("checks/clearance_dt_s", "s", "the clearance measurement's sample spacing"),
    Quantity("checks/clearance_refine_dt_s", "s",
             "the spacing the least clearances are refined at"),
    Quantity("checks/retime_time_s", "s", "retiming and certifying both phases"),
    Quantity("checks/repairs", "1", "waypoints the retiming inserted until the certificate held"),
    Quantity("checks/waypoints_free", "1", "waypoints of the free phase"),
    Quantity("checks/waypoints_carried", "1", "waypoints of the carried phase"),
    Quantity("checks/certificate", "", "the swept certificate's work"),
    Quantity("checks/certificate/certified_intervals", "1",
             "time intervals the certificate proved"),
    Quantity("checks/certificate/certificate_checks", "1", "distance queries the certificate made"),
    Quantity("checks/certificate/certify_time_s", "s", "the certificate's time"),
    Quantity("alternative_retime", "", "the other retimer on the same joint path"),
    Quantity("alternative_retime/retime", "", "its name"),
    Quantity("alternative_retime/duration_s", "s", "its trajectory's duration"),
    Quantity("alternative_retime/ee_path_length_mm", "mm", "its end-effector path length"),
    Quantity("alternative_retime/error", "", "why it failed (only then)"),
    Quantity("limits", "", "the joint limits of both phases and the load"),
    Quantity("limits/free_phase", "", "the limits with the free arm"),
    Quantity("limits/free_phase/v", "rad/s or m/s", "each joint's velocity limit"),
    Quantity("limits/free_phase/a", "rad/s^2 or m/s^2", "each joint's acceleration limit"),
    Quantity("limits/carried_phase", "", "the limits with the pipe carried"),
    Quantity("limits/carried_phase/v", "rad/s or m/s", "each joint's velocity limit"),
    Quantity("limits/carried_phase/a", "rad/s^2 or m/s^2", "each joint's acceleration limit"),
    Quantity("limits/pipe_mass_kg", "kg", "the pipe's mass"),
    Quantity("limits/payload_capacity_kg", "kg", "the arm's payload capacity"),
    Quantity("limits/load_derating_factor", "1",
             "the carried phase's limits over the free phase's"),
    Quantity("planner_step", "", "the planners' step"),
    Quantity("planner_step/initial_step_m", "m", "the problem's initial step at the tool"),
    Quantity("planner_step/lever_arm_m", "m", "the lever arm that turns it into joint units"),
    Quantity("planner_step/range_state_units", "1", "the step in the state space's units"),
    # the point cloud as loaded (model/scan_load.py: CloudStats)
    Quantity("point_cloud", "", "how the point cloud was loaded (null without one)"),
    Quantity("point_cloud/source", "", "the scan's file, or generated"),
    Quantity("point_cloud/raw_points", "1", "points read from the file (or generated)"),
    Quantity("point_cloud/voxels", "1", "OcTree leaves the points occupy"),
    Quantity("point_cloud/resolution_m", "m", "the voxel (OcTree leaf) size"),
    Quantity("point_cloud/load_time_s", "s", "reading (or generating) and voxelising the points"),
    Quantity("point_cloud/cropped_points", "1",
             "points dropped outside the roadway grown by scene.point_cloud.crop_margin"),
    Quantity("segments", "", "the task's segments in order"),
    Quantity("segments/*/name", "", "the segment, by its key poses (a2-f)"),
    Quantity("segments/*/kind", "", "planned or straight"),
    Quantity("segments/*/pipe_attached", "", "whether the pipe is held"),
    Quantity("segments/*/planning_time_s", "s",
             "the planner's solve time (0 for a straight segment)"),
    Quantity("segments/*/wall_time_s", "s", "everything for the segment"),
    Quantity("segments/*/waypoints", "1", "waypoints of its joint polyline"),
    Quantity("segments/*/ee_path_length_mm", "mm",
             "its end-effector path length along the polyline"),
    Quantity("segments/*/planner", "", "the planner's display name (planned segments)"),
    Quantity("segments/*/status", "", "the planner's status"),
    Quantity("segments/*/states_raw", "1", "states of the planner's path"),
    Quantity("segments/*/states_simplified", "1", "states after simplifying"),
    Quantity("segments/*/simplified", "", "whether simplifying changed the path"),
    Quantity("segments/*/path_length_state_raw", "1", "the planner's path length in state units"),
    Quantity("segments/*/path_length_state", "1", "the simplified path's length in state units"),
    Quantity("segments/*/space", "", "the state space planned in"),
    Quantity("segments/*/planner_counters", "",
             "the planner's counters, named as the planner names them"),
    Quantity("targets", "", "the paper's targets, each value against its bound"),
    Quantity("targets/*/id", "", "the target's id"),
    Quantity("targets/*/value", "", "the plan's value, in the target's unit"),
    Quantity("targets/*/bound", "", "the largest value that passes"),
    Quantity("targets/*/pass", "", "whether value <= bound"),
    Quantity("targets/*/formula", "", "the target as people read it"),
    Quantity("targets/duration_vs_paper", "s", "duration_s against half the paper's 142 s"),
    Quantity("targets/ee_path_length_vs_paper", "mm",
             "ee_path_length_mm against the paper's 6280 mm"),
    Quantity("targets/pipe_tilt", "deg", "max_pipe_tilt_deg against the 0.5 deg budget"),
    Quantity("targets/duration_vs_quintic", "s",
             "duration_s against 0.8 x the quintic retiming of the same path (TOPP-RA only)"),
    Quantity("t", "s", "trajectory.csv: the sample's time (every 100 ms)"),
    Quantity("j*", "rad or m", "trajectory.csv: joint *'s position"),
    Quantity("j*_vel", "rad/s or m/s", "trajectory.csv: joint *'s velocity"),
    Quantity("j*_acc", "rad/s^2 or m/s^2", "trajectory.csv: joint *'s acceleration"),
    Quantity("ee_x", "m", "trajectory.csv: the end effector's x"),
    Quantity("ee_y", "m", "trajectory.csv: the end effector's y"),
    Quantity("ee_z", "m", "trajectory.csv: the end effector's z"),
    Quantity("pipe_attached", "", "trajectory.csv: 1 while the pipe is held, else 0"),
    # --- benchmark runs and studies ---
    Quantity("quintic_duration_s", "s",
             "the duration of the same joint path retimed by quintic segments (a whole-task "
             "trial)"),
    Quantity("quintic_ee_path_length_mm", "mm",
             "the end-effector path length of the quintic retiming (a whole-task trial)"),
)

OLD_NAMES: dict[str, str] = {
    # --- planners: a solve's counters (benchmark columns) ---
    "shortcut_motion_checks": "cut_motion_checks",
    # --- plan outputs: summary.json, trajectory.csv ---
    "operation_time": "duration_s",
    "ee_path_mm": "ee_path_length_mm",
    "tcp_length_mm": "ee_path_length_mm",
    # each key once: the re-check's headline values only at the top level
    "checks/collision_free": "collision_free",
    "checks/max_pipe_tilt_deg": "max_pipe_tilt_deg",
    "checks/max_velocity_ratio": "max_velocity_ratio",
    "checks/max_acceleration_ratio": "max_acceleration_ratio",
    "checks/min_clearance_m": "min_clearance_m",
    "checks/min_clearance_at": "min_clearance_at",
    "checks/min_self_clearance_m": "min_self_clearance_m",
    "checks/ee_path_length_mm": "ee_path_length_mm",
    "safety/clearance_m": "safety_clearance_m",
    "safety/self_clearance_m": "self_clearance_m",
    "segments/*/tcp_length_mm": "segments/*/ee_path_length_mm",
    # the targets: a list of {id, value, bound, pass, formula}, once keyed by the formula
    "targets/duration_s <= 0.5 x 142 s": "targets/duration_vs_paper",
    "targets/ee_path_length_mm <= 6280": "targets/ee_path_length_vs_paper",
    "targets/max_pipe_tilt_deg <= 0.5": "targets/pipe_tilt",
    "targets/duration_s <= 0.8 x quintic (same path)": "targets/duration_vs_quintic",
    # --- benchmark runs and studies ---
    "quintic_operation_time": "quintic_duration_s",
    "quintic_ee_path_mm": "quintic_ee_path_length_mm",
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
