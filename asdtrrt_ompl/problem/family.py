"""The roadway family file (``problems/roadway-family.yaml``): validated once, here.

A family file names a base roadway problem, a seed, a scene count and the physical ranges
the generator (:mod:`asdtrrt_ompl.problem.family_draw`, validated draws in
:mod:`asdtrrt_ompl.task.family`) draws every scene from.  Every range is ``[low, high]`` in
the file's units (mm, kg per metre, points) and must lie inside the envelope of
:data:`RANGES`; a range the file leaves out takes its default, the one documented there
and in docs/roadway-family.md.  Each error is one line naming the file, the field and what
was wrong.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from asdtrrt_ompl.problem.fields import Fields, read_yaml, show
from asdtrrt_ompl.problem.limits import MAX_RUNS, read_time_limit


@dataclass(frozen=True)
class RangeRule:
    """One drawn quantity: its default range, the envelope a file's range must lie in, and
    why the default is realistic (docs/roadway-family.md repeats it)."""

    default: tuple[float, float]
    envelope: tuple[float, float]
    integer: bool
    unit: str
    why: str


#: ``section.key`` -> rule.  Lengths in mm.  The defaults perturb the paper's scene
#: (``problems/roadway.yaml``) within what coal-mine roadways and their equipment show.
RANGES: dict[str, RangeRule] = {
    "roadway.width": RangeRule(
        (5600, 6200), (4000, 8000), True, "mm",
        "rectangular coal roadways for a pipe-installation vehicle are 5-6.5 m wide; the "
        "arm's 4.3 m stroke must still reach the far wall from the deck"),
    "roadway.height": RangeRule(
        (4400, 5200), (3000, 7000), True, "mm",
        "main roadways are 4-5.5 m high once bolted; lower ones leave the boom no room to "
        "swing the pipe over the vehicle"),
    "roadway.length": RangeRule(
        (5600, 6400), (5400, 12000), True, "mm",
        "the modelled stretch is the vehicle's 5.2 m plus a few hundred mm either end: what "
        "the arm can reach from one stand"),
    "vehicle.wall_gap": RangeRule(
        (200, 450), (50, 1500), True, "mm",
        "the vehicle parks close to the rib opposite the bracket so the arm reaches across "
        "the corridor; 0.2-0.45 m is what drivers keep from that rib"),
    "vehicle.x_offset": RangeRule(
        (-200, 200), (-3000, 3000), True, "mm",
        "where it stops along the roadway varies by a few hundred mm between stands"),
    "bracket.height": RangeRule(
        (1850, 2350), (1200, 3500), True, "mm",
        "pipe brackets are bolted at 1.8-2.4 m, below the cable trays and above the walkway"),
    "bracket.x_offset": RangeRule(
        (-700, 300), (-3000, 3000), True, "mm",
        "the next bracket pair is rarely centred on the vehicle; the driver stops within "
        "about a metre of it"),
    "pipe.length": RangeRule(
        (3200, 4200), (1000, 4300), True, "mm",
        "drainage and compressed-air pipes come in 3-4.5 m sections; 4.2 m is what the "
        "4.4 m bin holds"),
    "pipe.linear_mass": RangeRule(
        (40, 55), (1, 150), False, "kg/m",
        "steel pipe of 150 mm OD and 15-20 mm wall weighs 40-64 kg/m; with 4.2 m at most "
        "231 kg, under 30 % of the rated 800 kg payload (eq (22) derates the limits by the "
        "load share)"),
    "roof_bolts.count": RangeRule(
        (4, 12), (0, 40), True, "",
        "bolt tails hang from the roof at about 1 m spacing; a stretch shows 4-12 of them "
        "near the arm"),
    "installed_pipes.count": RangeRule(
        (1, 3), (0, 6), True, "",
        "earlier pipe runs along the ribs: one to three per roadway side"),
    "installed_pipes.radius": RangeRule(
        (50, 125), (20, 300), True, "mm", "100-250 mm pipes (water, air, gas drainage)"),
    "cable_trays.count": RangeRule(
        (0, 2), (0, 4), True, "", "power and signal cables on the ribs above the brackets"),
    "ducts.count": RangeRule(
        (1, 1), (0, 2), True, "", "one flexible ventilation duct hangs from the roof"),
    "ducts.radius": RangeRule(
        (300, 450), (100, 700), True, "mm", "ventilation ducts are 600-900 mm across"),
    "drill_masts.count": RangeRule(
        (1, 2), (0, 3), True, "",
        "a roof-bolting rig beside the vehicle is what makes the installation scene hard; "
        "one or two masts stand in the corridor"),
    "drill_masts.height": RangeRule(
        (1600, 2300), (500, 4000), True, "mm", "bolting-rig masts stowed at 1.6-2.3 m"),
    "drill_masts.width": RangeRule(
        (800, 1200), (200, 3000), True, "mm", "mast footprint along the roadway"),
    "drill_masts.depth": RangeRule(
        (500, 900), (200, 2000), True, "mm", "mast footprint across the roadway"),
    "fans.count": RangeRule(
        (1, 2), (0, 3), True, "", "local auxiliary fans hang in the corridor: one or two"),
    "fans.drop": RangeRule(
        (600, 1000), (0, 3000), True, "mm", "fans hang on 0.6-1 m chains below the roof"),
    "fans.size": RangeRule(
        (800, 1200), (200, 3000), True, "mm", "fan housing length and breadth (0.8-1.2 m)"),
    "fans.height": RangeRule(
        (1000, 1400), (200, 3000), True, "mm", "fan housing height with its cradle"),
    "cloud.count": RangeRule(
        (4000, 8000), (500, 100000), True, "points",
        "a LiDAR sweep thinned to 50 mm leaves some thousands of points on walls and roof"),
    "cloud.roughness": RangeRule(
        (10, 25), (0, 200), True, "mm", "shotcrete and meshed rib surfaces vary by 1-3 cm"),
    "cloud.bulge_radius": RangeRule(
        (300, 600), (0, 1500), True, "mm", "a rock bulge or spall on the bracket's rib"),
}
#: The bracket sides a family may draw: the +y wall of the base scene or its mirror image.
SIDES = ("+y", "-y")
#: Most scenes and redraws of one family (generation time stays bounded).
MAX_SCENES = 500
MAX_REDRAWS = 1000


@dataclass(frozen=True)
class FamilyBenchmark:
    """The benchmark protocol every scene gets (its ``benchmark`` section), the family's
    quick preset (``quick.scenes`` scenes, the first ones of the family), the planners
    the family benchmark runs when ``--planners`` names none (empty: every planner file),
    and the whole-task trials per planner and scene after the campaign (``task_trials``;
    ``quick.task_trials`` under ``--quick``; 0: none)."""

    runs: int
    time_limit: float
    quick_scenes: int
    quick_runs: int
    quick_time_limit: float
    planners: tuple[str, ...] = ()
    task_trials: int = 1
    quick_task_trials: int = 1


@dataclass(frozen=True)
class FamilySpec:
    """A validated family file (lengths in mm, as the scene files are written).

    Attributes
    ----------
    file : Path
    name : str
        The family's name; scene ``k`` (from 1) is ``<name>-<kk>``.
    base : Path
        The base roadway problem the scenes perturb.
    seed, count, max_redraws : int
        Scene ``k`` draws from its own stream of ``seed`` (so the first scenes do not depend
        on ``count``); a refused draw is redrawn from the same stream at most
        ``max_redraws`` times.
    min_gap : float
        Least vertical opening [mm] between the corridor's standing and hanging clutter
        (see :func:`asdtrrt_ompl.problem.family_draw.corridor_gap`): a draw below it is
        refused (the transport would have no way through).
    ranges : tuple of (key, (low, high))
        Every key of :data:`RANGES`, the file's range or the default.
    sides : tuple of str
        Bracket sides drawn from (:data:`SIDES`).
    benchmark : FamilyBenchmark
    """

    file: Path
    name: str
    base: Path
    seed: int
    count: int
    max_redraws: int
    min_gap: float
    ranges: tuple[tuple[str, tuple[float, float]], ...]
    sides: tuple[str, ...]
    benchmark: FamilyBenchmark

    def range(self, key: str) -> tuple[float, float]:
        return dict(self.ranges)[key]


def is_family(top: Fields) -> bool:
    """Whether a file's top level is a family file (it has ``family``)."""
    return top.has("family")


def load_family(path: str | Path) -> FamilySpec:
    """Read and validate a family file.

    Raises
    ------
    ProblemError
        One line naming the file, the field and what was wrong.
    """
    top, base_dir = read_yaml(path)
    name = top.name("name")
    if not name or "/" in name or name.strip() != name:
        raise top.error("name", f"expected a plain name (no '/', no surrounding spaces), got "
                                f"{show(name)}")
    fam = top.sub("family")
    base = fam.file_path("base", base_dir)
    seed = int(fam.number("seed", minimum=0, maximum=2**32 - 1, integer=True))
    count = int(fam.number("count", 24, minimum=1, maximum=MAX_SCENES, integer=True))
    max_redraws = int(fam.number("max_redraws", 50, minimum=0, maximum=MAX_REDRAWS,
                                 integer=True))
    min_gap = float(fam.number("min_gap", 550, minimum=0, maximum=5000))
    ranges, sides = _ranges(fam.sub("ranges", {}))
    fam.reject_unknown()
    bench = _benchmark(top.sub("benchmark"), count)
    top.reject_unknown()
    return FamilySpec(file=Path(path).resolve(), name=name, base=base, seed=seed, count=count,
                      max_redraws=max_redraws, min_gap=min_gap, ranges=ranges, sides=sides,
                      benchmark=bench)


def _ranges(f: Fields) -> tuple[tuple[tuple[str, tuple[float, float]], ...], tuple[str, ...]]:
    sections: dict[str, Fields] = {}
    out = []
    for key, rule in RANGES.items():
        section, item = key.split(".")
        if section not in sections:
            sections[section] = f.sub(section, {})
        sub = sections[section]
        value = sub.raw(item, list(rule.default))
        out.append((key, _one_range(sub, item, value, rule)))
    sides = SIDES
    bracket = sections["bracket"]
    if bracket.has("sides"):
        value = bracket.raw("sides")
        if (not isinstance(value, list) or not value
                or any(v not in SIDES for v in value) or len(set(value)) != len(value)):
            raise bracket.error("sides", f"expected a list of distinct sides out of "
                                         f"{', '.join(SIDES)}, got {show(value)}")
        sides = tuple(value)
    for key in f.data:
        if key not in sections:
            raise f.error(key, "unknown range section (known: "
                               f"{', '.join(sorted(sections))})")
    for sub in sections.values():
        sub.reject_unknown()
    return tuple(out), sides


def _one_range(f: Fields, item: str, value, rule: RangeRule) -> tuple[float, float]:
    lo_env, hi_env = rule.envelope
    unit = f" {rule.unit}" if rule.unit else ""
    if (not isinstance(value, list) or len(value) != 2
            or any(isinstance(v, bool) or not isinstance(v, int | float) for v in value)):
        raise f.error(item, f"expected a range [low, high] of two numbers, got {show(value)}")
    lo, hi = (float(v) for v in value)
    if not (lo == lo and hi == hi):
        raise f.error(item, f"expected finite numbers, got {show(value)}")
    if rule.integer and (lo != int(lo) or hi != int(hi)):
        raise f.error(item, f"expected whole numbers, got {show(value)}")
    if lo > hi:
        raise f.error(item, f"low {lo:g} is above high {hi:g}")
    if lo < lo_env or hi > hi_env:
        raise f.error(item, f"[{lo:g}, {hi:g}]{unit} leaves the envelope [{lo_env:g}, "
                            f"{hi_env:g}]{unit} the generator supports")
    return (int(lo), int(hi)) if rule.integer else (lo, hi)


def _benchmark(f: Fields, count: int) -> FamilyBenchmark:
    quick = f.sub("quick", {})
    runs = int(f.number("runs", minimum=1, maximum=MAX_RUNS, integer=True))
    time_limit = read_time_limit(f, "time_limit")
    scenes = int(quick.number("scenes", min(4, count), minimum=1, maximum=MAX_SCENES,
                              integer=True))
    if scenes > count:
        raise quick.error("scenes", f"{scenes} quick scenes, but the family has only {count}")
    planners = f.raw("planners", [])
    if not isinstance(planners, list) or any(not isinstance(p, str) or not p.strip()
                                             for p in planners):
        raise f.error("planners", f"expected a list of planner display names, got "
                                  f"{show(planners)}")
    task_trials = int(f.number("task_trials", 1, minimum=0, maximum=MAX_RUNS, integer=True))
    spec = FamilyBenchmark(
        planners=tuple(p.strip() for p in planners), runs=runs, time_limit=time_limit,
        quick_scenes=scenes, task_trials=task_trials,
        quick_task_trials=int(quick.number("task_trials", task_trials, minimum=0,
                                           maximum=MAX_RUNS, integer=True)),
        quick_runs=int(quick.number("runs", 1, minimum=1, maximum=MAX_RUNS, integer=True)),
        quick_time_limit=read_time_limit(quick, "time_limit", min(10.0, time_limit)))
    quick.reject_unknown()
    f.reject_unknown()
    return spec


__all__ = ["RANGES", "SIDES", "FamilyBenchmark", "FamilySpec", "RangeRule", "is_family",
           "load_family"]
