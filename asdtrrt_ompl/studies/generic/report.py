"""The generic benchmark's report (``benchmark/generic.py``), from its database alone.

* :func:`world_rows` — per world (experiment) and planner: successes, median time, median
  path, and how many returned paths have a segment that clips an obstacle under the world's
  exact segment test;
* :func:`world_targets` — the targets, fixed in advance and never tuned, as ratios with
  PASS, MISS or N/A:

  1. in every world AS-DTRRT's median time ≤ 1.0 × RRTConnect+simplify's;
  2. in every world AS-DTRRT's median path ≤ 0.9 × RRTConnect+simplify's;
  3. no returned AS-DTRRT segment clips an obstacle under an exact check (every world with
     an exact segment test; the arm's validator certifies whole motions already);
  4. on the 2-D map and the approach query AS-DTRRT's median time (search and corner
     cutting) ≤ 1.5 × raw RRTConnect's (the raw search alone);
  5. the moonshot: there, ≤ 1.0 × raw RRTConnect's;

* :func:`guidance_rows` — AS-DTRRT with its automatic guidance (the checker's clearance)
  against ``ASDTRRT-noGuidance`` (no environment, the same seeds run by run), world by
  world: does the guidance help?
* :func:`check_rows` — where AS-DTRRT's checks go, world by world: its counters' medians
  (validity and motion checks, the check ratio over one verification of the returned path,
  the ``clearance()`` calls);
* :func:`summary_markdown` — all of it as ``summary.md``.

"Path" is the end-effector path where the experiment records one (the 2-D map's point path
in mm, the arm's TCP path), else the solution's length in the state space.  Statistics are
over the successful runs (exact solutions); successes are counted over all runs.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd

from asdtrrt_ompl.bench import ASDTRRT, Verdict, markdown_table, ratio, successful
from asdtrrt_ompl.studies.tables import column_median, column_numbers

SIMPLIFIED = "RRTConnect+simplify"
RAW = "RRTConnect"
UNGUIDED = "ASDTRRT-noGuidance"
#: The planners of every world, in the report's order (the unguided row only where the
#: guidance is automatic: the random worlds).
PLANNERS = (ASDTRRT, UNGUIDED, RAW, SIMPLIFIED, "BiTRRT+simplify", "RRTstar")
#: Experiments of the moonshot target (the project's own queries).
MOONSHOT = ("plane2d", "roadway-approach")
#: Limits of the targets (module docstring).
TIME_LIMIT, PATH_LIMIT, OWN_LIMIT, MOONSHOT_LIMIT = 1.0, 0.9, 1.5, 1.0
#: AS-DTRRT's counters in the check table: (database column, heading).
CHECK_COLUMNS = (("validity_checks", "validity checks"), ("motion_checks", "motion checks"),
                 ("check_ratio", "check ratio"), ("clearance_calls", "clearance() calls"))
CLIPPING = "exact_clipping_segments"


@dataclass(frozen=True)
class Stat:
    """One planner in one world."""

    runs: int
    successes: int
    time: float
    path: float
    clipping_paths: int | None  # returned paths with a clipping segment (None: not checked)


def _path_column(group: pd.DataFrame) -> str:
    if "ee_path_length_mm" in group and group["ee_path_length_mm"].notna().any():
        return "ee_path_length_mm"
    return "solution_length"


def stats(runs: pd.DataFrame) -> dict[tuple[str, str], Stat]:
    """``(experiment, planner) -> Stat`` of every pair with runs."""
    ok_all = successful(runs)
    out = {}
    for (experiment, planner), group in runs.groupby(["experiment", "planner"], sort=True):
        ok = group[ok_all.loc[group.index]]
        clipping = None
        if CLIPPING in ok and ok[CLIPPING].notna().any():
            clipping = int((column_numbers(ok, CLIPPING) > 0).sum())
        out[(experiment, planner)] = Stat(len(group), len(ok), column_median(ok, "time"),
                                          column_median(ok, _path_column(group)), clipping)
    return out


def world_rows(table: dict[tuple[str, str], Stat], experiments: Sequence[str]) -> list[list[str]]:
    """Rows of the per-world table (experiment, planner, successes, time, path, clipping)."""
    rows = []
    for experiment in experiments:
        for planner in PLANNERS:
            s = table.get((experiment, planner))
            if s is None:
                continue
            clip = "—" if s.clipping_paths is None else f"{s.clipping_paths}/{s.successes}"
            rows.append([experiment, planner, f"{s.successes}/{s.runs}", _fmt(s.time, 4),
                         _fmt(s.path, 3), clip])
    return rows


def _fmt(value: float, digits: int) -> str:
    return "—" if value != value else f"{value:.{digits}f}"


def _stat_ratio(table, experiment: str, planner: str, peer: str, field: str) -> float:
    a, b = table.get((experiment, planner)), table.get((experiment, peer))
    if a is None or b is None or not a.successes or not b.successes:
        return math.nan
    return ratio(getattr(a, field), getattr(b, field))


def world_targets(table: dict[tuple[str, str], Stat], experiments: Sequence[str]
                  ) -> list[Verdict]:
    """The verdict of each target (module docstring), worst world named."""
    lines = []
    for field, limit, what in (("time", TIME_LIMIT, "median time"),
                               ("path", PATH_LIMIT, "median path")):
        ratios = {e: _stat_ratio(table, e, ASDTRRT, SIMPLIFIED, field) for e in experiments}
        lines.append(_all_worlds(f"in every world, AS-DTRRT {what} <= {limit:g} x "
                                 f"{SIMPLIFIED}'s", ratios, limit))
    checked = {e: table[(e, ASDTRRT)] for e in experiments
               if (e, ASDTRRT) in table and table[(e, ASDTRRT)].clipping_paths is not None}
    clipping = sum(s.clipping_paths for s in checked.values())
    solved = sum(s.successes for s in checked.values())
    lines.append(Verdict("no returned AS-DTRRT segment clips an obstacle under an exact check",
                         f"{clipping} of {solved} paths in {len(checked)} worlds clip",
                         None if not checked else clipping == 0))
    ratios = {e: _stat_ratio(table, e, ASDTRRT, RAW, "time") for e in MOONSHOT if e in experiments}
    lines.append(_all_worlds(f"on the 2-D map and the approach, AS-DTRRT median time <= "
                             f"{OWN_LIMIT:g} x raw {RAW}'s", ratios, OWN_LIMIT))
    lines.append(_all_worlds(f"moonshot: on the 2-D map and the approach, AS-DTRRT median "
                             f"time <= {MOONSHOT_LIMIT:g} x raw {RAW}'s", ratios,
                             MOONSHOT_LIMIT))
    return lines


def check_rows(runs: pd.DataFrame, experiments: Sequence[str]) -> list[list[str]]:
    """AS-DTRRT's median counters per world (:data:`CHECK_COLUMNS`; "—" where absent)."""
    rows = []
    for e in experiments:
        ours = runs[(runs["experiment"] == e) & (runs["planner"] == ASDTRRT)]
        ours = ours[successful(ours)]
        if ours.empty:
            continue
        cells = [_fmt(column_median(ours, column), 2 if column == "check_ratio" else 0)
                 for column, _ in CHECK_COLUMNS]
        rows.append([e, *cells])
    return rows


def _all_worlds(what: str, ratios: dict[str, float], limit: float) -> Verdict:
    known = {e: r for e, r in ratios.items() if r == r}
    if not known:
        return Verdict(what, "no world with both planners solved", None)
    worst = max(known, key=known.get)
    misses = [e for e, r in known.items() if r > limit]
    middle = float(np.median(list(known.values())))
    detail = f"worst {worst} {known[worst]:.3f}, median {middle:.3f}"
    if misses:
        detail += f"; over the limit in {len(misses)} of {len(ratios)}: " + ", ".join(
            f"{e} {known[e]:.2f}" for e in misses)
    if len(known) < len(ratios):
        detail += f"; {len(ratios) - len(known)} world(s) without a ratio"
    return Verdict(what, detail, not misses and len(known) == len(ratios))


def guidance_rows(table: dict[tuple[str, str], Stat], experiments: Sequence[str]
                  ) -> list[list[str]]:
    """Guided AS-DTRRT against ``ASDTRRT-noGuidance`` per world: time and path ratios."""
    rows = []
    for e in experiments:
        t = _stat_ratio(table, e, ASDTRRT, UNGUIDED, "time")
        p = _stat_ratio(table, e, ASDTRRT, UNGUIDED, "path")
        if t == t or p == p:
            g, u = table[(e, ASDTRRT)], table[(e, UNGUIDED)]
            rows.append([e, f"{g.successes}/{g.runs}", f"{u.successes}/{u.runs}",
                         _fmt(t, 3), _fmt(p, 3)])
    return rows


def family_of(experiment: str) -> str:
    """``circles2d-w3`` -> ``circles2d``; other experiments are their own family."""
    head, sep, tail = experiment.rpartition("-w")
    return head if sep and tail.isdigit() else experiment


def guidance_findings(rows: list[list[str]]) -> list[str]:
    """One line per family: the median time and path ratios, guided / unguided."""
    by_family: dict[str, list[tuple[float, float]]] = {}
    for e, _, _, t, p in rows:
        by_family.setdefault(family_of(e), []).append((float(t) if t != "—" else math.nan,
                                                        float(p) if p != "—" else math.nan))
    lines = []
    for family, pairs in by_family.items():
        t = np.array([x for x, _ in pairs])
        p = np.array([y for _, y in pairs])
        faster = int((t < 1.0).sum())
        shorter = int((p < 1.0).sum())
        lines.append(f"{family}: median time ratio {np.nanmedian(t):.3f} (guided faster in "
                     f"{faster} of {len(pairs)} worlds), median path ratio "
                     f"{np.nanmedian(p):.3f} (shorter in {shorter} of {len(pairs)})")
    return lines


def summary_markdown(runs: pd.DataFrame, command: str, note: str) -> str:
    """``summary.md``: the command, the protocol note, targets, guidance, per-world table."""
    experiments = list(dict.fromkeys(runs["experiment"]))
    table = stats(runs)
    guidance = guidance_rows(table, experiments)
    parts = ["# Generic benchmark: AS-DTRRT in anyone's OMPL problem", "",
             f"Command: `{command}`", "", note, "",
             "## Targets (fixed in advance, never tuned)", "", "```",
             *(v.line for v in world_targets(table, experiments)), "```", ""]
    if guidance:
        parts += ["## Does the automatic guidance help? (ASDTRRT / ASDTRRT-noGuidance)", "",
                  *[f"- {line}" for line in guidance_findings(guidance)], "",
                  markdown_table(["world", "guided successes", "unguided successes",
                                  "median time ratio", "median path ratio"], guidance), ""]
    checks = check_rows(runs, experiments)
    if checks:
        parts += ["## Where AS-DTRRT's checks go", "",
                  "Medians over its successful runs: validity checks are the isValid calls "
                  "the planner and its motion-check service made themselves (inside "
                  "si.checkMotion they are not seen), motion checks those of both levels, "
                  "the check ratio the solve's checks over what verifying the returned "
                  "path once at the full level costs.", "",
                  markdown_table(["world", *[h for _, h in CHECK_COLUMNS]], checks), ""]
    parts += ["## Every world", "",
              "Median time (s, the whole solve: search and post-processing) and median path "
              "over the successful runs; clipping = returned paths with a segment that "
              "enters an obstacle under the world's exact segment test.", "",
              markdown_table(["world", "planner", "successes", "median time s",
                              "median path", "clipping paths"],
                             world_rows(table, experiments)), ""]
    return "\n".join(parts)


__all__ = ["MOONSHOT", "PLANNERS", "SIMPLIFIED", "Stat", "UNGUIDED", "check_rows",
           "family_of", "guidance_findings", "guidance_rows", "stats", "summary_markdown",
           "world_rows", "world_targets"]
