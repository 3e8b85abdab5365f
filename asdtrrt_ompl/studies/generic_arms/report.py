"""The generic-arms benchmark's report (``benchmark/generic_arms.py``), from its database.

Runs are grouped by arm, scene and checker variant (the experiment name
``<arm>-<scene>-q<k>-<checker>``, :func:`~asdtrrt_ompl.task.generic_arms.parse_experiment_name`)
and planner, pooling the scene's queries.  Statistics are over the successful runs (exact
solutions), successes over all runs; a ratio is one of medians, and a ratio whose
numerator or denominator is missing or zero shows as "—".

The targets, fixed in advance and never tuned (:func:`arm_targets`), each PASS or MISS
with its numbers (N/A only when the campaign did not run what the target needs):

1. isValid-only checker, in every arm and scene: (a) AS-DTRRT's median time <= 0.6 x
   RRTConnect+simplify's, (b) its median path <= 0.9 x RRTConnect+simplify's, (c) no
   AS-DTRRT path clipped under the dense audit;
2. clearance checker: (a) every AS-DTRRT run solved, (b) in every arm and scene
   AS-DTRRT's median time <= 2 x its own with the isValid-only checker;
3. moonshot, isValid-only checker, on each arm (all its scenes): AS-DTRRT's median time
   <= 2 x raw RRTConnect's.

"Path" is the solution's length in joint space [rad]; the end effector's path [m] is
shown beside it.  The tables also give the checker's calls per run (every planner) and the
planner's own counters where the database has them (AS-DTRRT records its counters; a
missing column is named, not guessed).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd

from asdtrrt_ompl.bench import ASDTRRT, Verdict, markdown_table, ratio, successful
from asdtrrt_ompl.studies.tables import column_median, column_numbers, number_text
from asdtrrt_ompl.task.generic_arms import parse_experiment_name

SIMPLIFIED, RAW = "RRTConnect+simplify", "RRTConnect"
#: The report's planner order (others follow, sorted).
PLANNERS = (ASDTRRT, RAW, SIMPLIFIED, "BiTRRT+simplify")
ISVALID, CLEARANCE = "isvalid", "clearance"
#: Limits of the targets (module docstring).
TIME_LIMIT, PATH_LIMIT, CLEARANCE_TIME_LIMIT, MOONSHOT_LIMIT = 0.6, 0.9, 2.0, 2.0
CLIPPING = "dense_audit_clipping_segments"
#: Per-run counters shown when the database has them: (column, label).
COUNTERS = (("checker_validity_calls", "checker isValid calls"),
            ("checker_clearance_calls", "checker clearance calls"),
            ("validity_checks", "planner validity checks"),
            ("motion_checks", "planner motion checks"),
            ("clearance_calls", "planner clearance calls"),
            ("check_ratio", "planner check ratio"))


@dataclass(frozen=True)
class Stat:
    """One planner's runs in one group.

    Attributes
    ----------
    runs, successes : int
    time, path, ee_path : float
        Medians over the successful runs [s, rad, m] (NaN without one).
    clipped : int or None
        Successful runs whose path the dense audit found clipping (None: not audited).
    counters : tuple of (column, median)
        The :data:`COUNTERS` the database has, medians over the successful runs.
    """

    runs: int
    successes: int
    time: float
    path: float
    ee_path: float
    clipped: int | None
    counters: tuple[tuple[str, float], ...] = ()


def tagged(runs: pd.DataFrame) -> pd.DataFrame:
    """``runs`` with ``arm``, ``scene`` and ``checker`` columns from the experiment names
    (runs of other experiments left out)."""
    parts = runs["experiment"].map(parse_experiment_name)
    keep = parts.notna()
    out = runs[keep].copy()
    out["arm"] = [p[0] for p in parts[keep]]
    out["scene"] = [p[1] for p in parts[keep]]
    out["checker"] = [p[3] for p in parts[keep]]
    return out


def present_counters(runs: pd.DataFrame) -> list[str]:
    """The :data:`COUNTERS` columns that hold a number somewhere in ``runs``."""
    return [c for c, _ in COUNTERS if len(column_numbers(runs, c))]


def _stat(group: pd.DataFrame, ok: pd.Series, counters: Sequence[str]) -> Stat:
    good = group[ok.loc[group.index]]
    clipped = None
    if len(column_numbers(good, CLIPPING)):
        clipped = int((column_numbers(good, CLIPPING) > 0).sum())
    return Stat(len(group), len(good), column_median(good, "time"),
                column_median(good, "solution_length"),
                column_median(good, "ee_path_length_m"), clipped,
                tuple((c, column_median(good, c)) for c in counters))


def stats(runs: pd.DataFrame, keys: Sequence[str] = ("arm", "scene", "checker")
          ) -> dict[tuple, Stat]:
    """``(*keys, planner) -> Stat`` (runs :func:`tagged` where they are not yet)."""
    runs = runs if "arm" in runs else tagged(runs)
    counters = present_counters(runs)
    ok = successful(runs)
    return {tuple(k): _stat(g, ok, counters)
            for k, g in runs.groupby([*keys, "planner"], sort=True)}


def _field(table: dict, key: tuple, field: str) -> float:
    s = table.get(key)
    return getattr(s, field) if s is not None and s.successes else math.nan


def _all_groups(label: str, ratios: dict[str, float], limit: float) -> Verdict:
    """A target over groups: PASS when every group has a ratio within ``limit``."""
    if not ratios:
        return Verdict(label, "not run", None)
    known = {g: r for g, r in ratios.items() if r == r}
    over = [g for g, r in known.items() if r > limit]
    cells = ", ".join(f"{g} {number_text(r)}" for g, r in ratios.items())
    detail = (f"worst {max(known.values()):.3f}, median {np.median(list(known.values())):.3f}"
              if known else "no ratio")
    return Verdict(label, f"{detail} ({cells})",
                   bool(known) and not over and len(known) == len(ratios))


def arm_targets(runs: pd.DataFrame) -> list[Verdict]:
    """The verdict of each target (module docstring)."""
    runs = runs if "arm" in runs else tagged(runs)
    table = stats(runs)
    arm_table = stats(runs, ("arm", "checker"))
    groups = sorted({(a, s) for a, s, c, _ in table})
    name = {g: f"{g[0]}-{g[1]}" for g in groups}

    def group_ratios(checker, planner, peer_checker, peer, field):
        return {name[g]: ratio(_field(table, (*g, checker, planner), field),
                               _field(table, (*g, peer_checker, peer), field))
                for g in groups if (*g, checker, planner) in table
                and (*g, peer_checker, peer) in table}

    lines = [_all_groups(f"1a isValid only: AS-DTRRT median time <= {TIME_LIMIT:g} x "
                         f"{SIMPLIFIED}'s in every arm-scene",
                         group_ratios(ISVALID, ASDTRRT, ISVALID, SIMPLIFIED, "time"),
                         TIME_LIMIT),
             _all_groups(f"1b isValid only: AS-DTRRT median path <= {PATH_LIMIT:g} x "
                         f"{SIMPLIFIED}'s in every arm-scene",
                         group_ratios(ISVALID, ASDTRRT, ISVALID, SIMPLIFIED, "path"),
                         PATH_LIMIT)]
    mine = [s for (a, sc, c, p), s in table.items() if c == ISVALID and p == ASDTRRT]
    audited = [s for s in mine if s.clipped is not None]
    clipped, paths = sum(s.clipped for s in audited), sum(s.successes for s in audited)
    lines.append(Verdict("1c isValid only: no AS-DTRRT path clipped under the dense audit",
                         f"{clipped} of {paths} paths clipped",
                         None if not mine else bool(audited) and clipped == 0))
    runs_c = [s for (a, sc, c, p), s in table.items() if c == CLEARANCE and p == ASDTRRT]
    solved, total = sum(s.successes for s in runs_c), sum(s.runs for s in runs_c)
    lines.append(Verdict("2a with clearance(): every AS-DTRRT run solved",
                         f"{solved} of {total} runs solved",
                         None if not runs_c else solved == total))
    lines.append(_all_groups(f"2b with clearance(): AS-DTRRT median time <= "
                             f"{CLEARANCE_TIME_LIMIT:g} x its isValid-only time in every "
                             "arm-scene",
                             group_ratios(CLEARANCE, ASDTRRT, ISVALID, ASDTRRT, "time"),
                             CLEARANCE_TIME_LIMIT))
    arms = sorted({a for a, c, _ in arm_table if c == ISVALID})
    moon = {a: ratio(_field(arm_table, (a, ISVALID, ASDTRRT), "time"),
                     _field(arm_table, (a, ISVALID, RAW), "time"))
            for a in arms if (a, ISVALID, ASDTRRT) in arm_table and (a, ISVALID, RAW) in arm_table}
    lines.append(_all_groups(f"3  moonshot, isValid only: AS-DTRRT median time <= "
                             f"{MOONSHOT_LIMIT:g} x raw {RAW}'s on each arm", moon,
                             MOONSHOT_LIMIT))
    return lines


def _planner_order(planners) -> list[str]:
    known = [p for p in PLANNERS if p in planners]
    return known + sorted(set(planners) - set(known))


def _group_order(key: tuple) -> tuple:
    """Arm, scene, then the isValid-only checker before the clearance one."""
    return (*key[:-1], key[-1] != ISVALID, key[-1])


def _fmt(value: float, digits: int) -> str:
    return "—" if value != value else f"{value:.{digits}f}"


def group_rows(table: dict[tuple, Stat], counters: Sequence[str]) -> list[list[str]]:
    """Rows of the per-(arm, scene, checker) table."""
    rows = []
    for arm, scene, checker in sorted({k[:3] for k in table}, key=_group_order):
        here = {k[3]: s for k, s in table.items() if k[:3] == (arm, scene, checker)}
        for planner in _planner_order(here):
            s = here[planner]
            clip = "—" if s.clipped is None else f"{s.clipped}/{s.successes}"
            values = dict(s.counters)
            rows.append([arm, scene, checker, planner, f"{s.successes}/{s.runs}",
                         _fmt(s.time, 3), _fmt(s.path, 2), _fmt(s.ee_path, 2), clip,
                         *(_fmt(values.get(c, math.nan), 0) for c in counters)])
    return rows


def check_rows(runs: pd.DataFrame, counters: Sequence[str]) -> list[list[str]]:
    """Per checker variant and planner, over every arm and scene: the counters' medians."""
    table = stats(runs, ("checker",))
    rows = []
    for checker in sorted({k[0] for k in table}, key=lambda c: _group_order((c,))):
        here = {k[1]: s for k, s in table.items() if k[0] == checker}
        for planner in _planner_order(here):
            values = dict(here[planner].counters)
            rows.append([checker, planner, f"{here[planner].successes}/{here[planner].runs}",
                         *(_fmt(values.get(c, math.nan), 0) for c in counters)])
    return rows


def summary_markdown(runs: pd.DataFrame, command: str, note: str) -> str:
    """``summary.md``: command, protocol note, targets, check counts, every group's table."""
    runs = tagged(runs)
    counters = present_counters(runs)
    labels = dict(COUNTERS)
    missing = [c for c, _ in COUNTERS if c not in counters]
    heads = [f"median {labels[c]}" for c in counters]
    parts = ["# Generic arms: AS-DTRRT on published arms, as a new OMPL user runs it", "",
             f"Command: `{command}`", "", note, "",
             "## Targets (fixed in advance, never tuned)", "", "```",
             *(v.line for v in arm_targets(runs)),
             "```", "",
             "## Checks per run", "",
             "Medians over the successful runs of every arm and scene.  The checker's calls "
             "count everything from the run's start to its record (the solve and OMPL's own "
             "checks of the returned path); the planner's counters are what it reports "
             "itself.", ""]
    if missing:
        parts += [f"Not in the database (no planner recorded them): {', '.join(missing)}.", ""]
    parts += [markdown_table(["checker", "planner", "successes", *heads],
                             check_rows(runs, counters)), "",
              "## Every arm, scene and checker", "",
              "Median time (s, the whole solve), median path (joint space, rad), median end-"
              "effector path (m), clipped = solved runs whose path has a segment in collision "
              "under the dense audit.", "",
              markdown_table(["arm", "scene", "checker", "planner", "successes",
                              "median time s", "median path rad", "median ee path m",
                              "clipped paths", *heads], group_rows(stats(runs), counters)), ""]
    return "\n".join(parts)


__all__ = ["CLIPPING", "COUNTERS", "PLANNERS", "Stat", "arm_targets", "check_rows",
           "group_rows", "present_counters", "stats", "summary_markdown", "tagged"]
