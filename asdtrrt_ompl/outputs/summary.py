"""summary.json: what the ``plan`` command records about a plan, written and read.

Each key appears once (every key, by its path, is listed with its unit in
:data:`asdtrrt_ompl.names.QUANTITIES`):

* who and what: ``problem``, ``problem_path`` (the file ``python -m asdtrrt_ompl view``
  rebuilds the replay from), ``planner``, ``planner_algorithm``, ``retime``, ``seed``,
  ``time_limit_per_segment_s``, ``planning_time_s``, ``wall_time_s``;
* the plan's headline values, from the re-check (:data:`HEADLINE_CHECKS`):
  ``ee_path_length_mm``, ``duration_s``, ``grasp_time_s``, the limit ratios,
  ``max_pipe_tilt_deg``, ``collision_free``;
* its safety keys (:func:`safety_summary`): ``safety_clearance_m`` (the clearance ε the plan
  kept), ``self_clearance_m``, ``min_clearance_m`` (the least distance measured from the
  robot and the pipe to every obstacle that is not an exempt contact, and the point cloud;
  at least ``safety_clearance_m``), ``min_clearance_at`` (``time_s``, ``body``,
  ``obstacle``), ``min_self_clearance_m`` and ``safety`` (the pipe swing, its allowance
  and the exempt pairs with where they are exempt);
* ``checks``: the rest of the re-check (its sample spacings, the retiming's repairs and
  certificate, where the least self-clearance was measured);
* ``alternative_retime``, ``limits`` (both phases), ``planner_step``, ``point_cloud`` (how
  the cloud was loaded: ``source``, ``raw_points``, ``voxels``, ``resolution_m``,
  ``load_time_s``, ``cropped_points``; null without a cloud), ``segments``;
* ``targets`` (:func:`plan_targets`): the paper's targets as a list of ``{id, value, bound,
  pass, formula}``, each passed when ``value <= bound``.

An earlier version wrote some keys twice and keyed the targets by their formulas;
:func:`current_summary` reads any version in the shape written now, through the paths of
:data:`asdtrrt_ompl.names.OLD_NAMES`.
"""

from __future__ import annotations

import copy
import math
from collections.abc import Mapping

from asdtrrt_ompl.collision.world import World
from asdtrrt_ompl.names import OLD_NAMES
from asdtrrt_ompl.task.plan import MAX_TILT, PAPER_DURATION_S, PAPER_EE_PATH_MM, TaskResult
from asdtrrt_ompl.task.segments import LINE_CHECKERS, LINE_NAMES

#: The re-check's values written at the top level of summary.json (not under ``checks``).
HEADLINE_CHECKS = ("ee_path_length_mm", "max_velocity_ratio", "max_acceleration_ratio",
                   "max_pipe_tilt_deg", "min_clearance_m", "min_clearance_at",
                   "min_self_clearance_m", "collision_free")


def summary_dict(result: TaskResult, config, retime: str, seed: int, time_limit: float,
                 world: World) -> dict:
    """The content of summary.json for a successful ``result`` (module docstring)."""
    plan = result.plan
    c = plan.checks
    duration = plan.trajectory.duration
    segs = [{"name": s.name, "kind": s.kind, "pipe_attached": s.pipe_attached,
             "planning_time_s": s.planning_time_s, "wall_time_s": s.wall_time_s, **s.info}
            for s in plan.segments]
    problem = world.problem
    return {
        "problem": str(problem.file.name), "problem_path": str(problem.file),
        "planner": config.display_name,
        "planner_algorithm": config.planner, "retime": retime, "seed": seed,
        "time_limit_per_segment_s": time_limit,
        "planning_time_s": result.planning_time_s, "wall_time_s": result.wall_time_s,
        "ee_path_length_mm": c["ee_path_length_mm"], "duration_s": duration,
        "grasp_time_s": plan.grasp_time_s,
        "max_velocity_ratio": c["max_velocity_ratio"],
        "max_acceleration_ratio": c["max_acceleration_ratio"],
        "max_pipe_tilt_deg": c["max_pipe_tilt_deg"],
        **safety_summary(world, c),
        "collision_free": c["collision_free"],
        "checks": {k: v for k, v in c.items() if k not in HEADLINE_CHECKS},
        "alternative_retime": plan.alternative,
        "limits": {"free_phase": {"v": plan.v_limits[0].tolist(), "a": plan.a_limits[0].tolist()},
                   "carried_phase": {"v": plan.v_limits[1].tolist(),
                                     "a": plan.a_limits[1].tolist()},
                   "pipe_mass_kg": problem.pipe.mass,
                   "payload_capacity_kg": problem.robot.payload_capacity,
                   "load_derating_factor": 1 - problem.pipe.mass
                   / problem.robot.payload_capacity},
        "planner_step": {"initial_step_m": problem.benchmark.initial_step,
                         "lever_arm_m": world.lever_arm, "range_state_units": world.step},
        "point_cloud": None if world.scene.cloud is None else world.scene.cloud.to_json(),
        "segments": segs,
        "targets": plan_targets(duration, c["ee_path_length_mm"], c["max_pipe_tilt_deg"],
                                plan.alternative.get("duration_s") if retime == "toppra"
                                else None),
    }


def plan_targets(duration_s: float, ee_path_length_mm: float, max_pipe_tilt_deg: float,
                 quintic_duration_s: float | None = None) -> list[dict]:
    """The paper's targets (Table 3, §4.2) as ``{id, value, bound, pass, formula}``.

    ``quintic_duration_s``, the quintic retiming of the same path, adds the TOPP-RA target
    ``duration_vs_quintic`` (none when it is missing or zero).
    """
    rows = [("duration_vs_paper", f"duration_s <= 0.5 x {PAPER_DURATION_S:g} s", duration_s,
             0.5 * PAPER_DURATION_S),
            ("ee_path_length_vs_paper", f"ee_path_length_mm <= {PAPER_EE_PATH_MM:g}",
             ee_path_length_mm, PAPER_EE_PATH_MM),
            ("pipe_tilt", f"max_pipe_tilt_deg <= {math.degrees(MAX_TILT):g}", max_pipe_tilt_deg,
             math.degrees(MAX_TILT))]
    if quintic_duration_s:
        rows.append(("duration_vs_quintic", "duration_s <= 0.8 x quintic (same path)",
                     duration_s, 0.8 * quintic_duration_s))
    return [{"id": key, "value": value, "bound": bound, "pass": value <= bound,
             "formula": formula} for key, formula, value, bound in rows]


def safety_summary(world: World, checks: dict) -> dict:
    """The safety keys of summary.json (module docstring) from the world and the re-check."""
    safety, clearances = world.problem.safety, world.clearances
    exempt = [{"pair": ["column", "vehicle"],
               "where": "always: the column stands on the deck (its distance never changes)"}]
    for segment, checker in LINE_CHECKERS.items():
        for body, obstacle in world.exempt[checker]:
            exempt.append({"pair": [body, obstacle],
                           "where": f"{LINE_NAMES[segment]} (segment {segment}), "
                                    "kept contact-free"})
    return {
        "safety_clearance_m": safety.clearance,
        "self_clearance_m": safety.self_clearance,
        "min_clearance_m": checks["min_clearance_m"],
        "min_clearance_at": checks["min_clearance_at"],
        "min_self_clearance_m": checks["min_self_clearance_m"],
        "safety": {"pipe_swing_deg": math.degrees(safety.pipe_swing),
                   "pipe_swing_allowance_m": clearances.pipe_allowance,
                   "exempt": exempt},
    }


def current_summary(doc: Mapping) -> dict:
    """A summary.json object of any version, in the shape written now (a copy).

    Every old path of :data:`~asdtrrt_ompl.names.OLD_NAMES` found in ``doc`` moves to its
    new path, where a value already there wins; targets keyed by their formulas become the
    list of :func:`plan_targets`, each with the id its formula's path maps to.
    """
    out = copy.deepcopy(dict(doc))
    targets = out.get("targets")
    if isinstance(targets, Mapping):
        out["targets"] = [_listed_target(formula, record) for formula, record in targets.items()]
    for old, new in OLD_NAMES.items():
        _move(out, old.split("/"), new.split("/"))
    return out


def _listed_target(formula: str, record) -> dict:
    """A target once keyed by its formula, as an element of the targets list."""
    new = OLD_NAMES.get(f"targets/{formula}", f"targets/{formula}")
    fields = dict(record) if isinstance(record, Mapping) else {"value": record}
    return {"id": new.split("/", 1)[1], **fields, "formula": formula}


def _move(node, old: list[str], new: list[str]) -> None:
    """Move the value at path ``old`` of ``node`` to path ``new`` (see names' Paths)."""
    if "*" in old:
        star = old.index("*")
        within = _at(node, old[:star])
        for element in within if isinstance(within, list) else []:
            _move(element, old[star + 1:], new[star + 1:])
        return
    parent = _at(node, old[:-1])
    if not isinstance(parent, dict) or old[-1] not in parent:
        return
    value = parent.pop(old[-1])
    target = node
    for key in new[:-1]:
        target = target.setdefault(key, {}) if isinstance(target, dict) else None
    if isinstance(target, dict):
        target.setdefault(new[-1], value)


def _at(node, keys: list[str]):
    """The value at the dict path ``keys`` of ``node`` (None where there is none)."""
    for key in keys:
        node = node.get(key) if isinstance(node, dict) else None
    return node


__all__ = ["HEADLINE_CHECKS", "current_summary", "plan_targets", "safety_summary",
           "summary_dict"]
