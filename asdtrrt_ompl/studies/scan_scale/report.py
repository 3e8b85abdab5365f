"""The scan-scale study's table and ``summary.md``: the measurements and every target's
verdict, PASS or MISS (a target whose measurement is missing, because a command failed at
that size, is a MISS that says why)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from asdtrrt_ompl.studies.scan_scale.study import (
    LOAD_S_PER_10M,
    PLAN_WALL_RATIO,
    REPLAY_LIMIT_MB,
    RSS_LIMIT_MB,
    ScanScaleStudy,
)

#: The table's columns, in order (units in the names).
COLUMNS = ("points", "file_mb", "octree_leaves", "load_s", "check_status", "check_wall_s",
           "check_rss_mb", "plan_status", "plan_wall_s", "plan_after_load_s", "planner_s",
           "plan_rss_mb", "replay_mb", "least_cloud_clearance_mm", "cloud_required_mm",
           "cloud_clearance_body", "failure")


@dataclass(frozen=True)
class Verdict:
    """One target: what it asks, what was measured, PASS or MISS."""

    target: str
    measured: str
    passed: bool

    @property
    def status(self) -> str:
        return "PASS" if self.passed else "MISS"


def _num(row: dict, key: str) -> float:
    value = row.get(key)
    try:
        value = float(value)
    except (TypeError, ValueError):
        return math.nan
    return value


def _ok(row: dict, command: str) -> bool:
    return row.get(f"{command}_status") == 0


def verdicts(rows: Sequence[dict]) -> list[Verdict]:
    """Every target of :mod:`.study` against the measured ``rows`` (ascending sizes)."""
    if not rows:
        return []
    small, large = rows[0], rows[-1]
    out = []
    # 1. plan wall after the load, largest vs smallest.
    text = (f"`plan` wall after the load at {large['points']:,} points ≤ {PLAN_WALL_RATIO:g} × "
            f"at {small['points']:,}")
    a, b = _num(large, "plan_after_load_s"), _num(small, "plan_after_load_s")
    if _ok(large, "plan") and _ok(small, "plan") and b > 0:
        out.append(Verdict(text, f"{a:.1f} s vs {b:.1f} s: {a / b:.2f} ×",
                           a <= PLAN_WALL_RATIO * b))
    else:
        out.append(Verdict(text, "not measured: " + _why(large if not _ok(large, "plan")
                                                         else small, "plan"), False))
    # 2. load time per 10 million points, at the largest scan.
    # A scan under 10 million points is allowed the load of 10 million (a fixed cost, the
    # problem read and the OcTree set up, would otherwise dominate the ratio).
    allowed = LOAD_S_PER_10M * max(large["points"], 10_000_000) / 1e7
    text = (f"load ≤ {LOAD_S_PER_10M:g} s per 10 million points (at {large['points']:,}: "
            f"≤ {allowed:g} s)")
    load = _num(large, "load_s")
    if math.isfinite(load):
        out.append(Verdict(text, f"{load:.2f} s", load <= allowed))
    else:
        out.append(Verdict(text, "not measured: " + _why(large, "load"), False))
    # 3. peak RSS of every check and plan.
    text = f"peak RSS ≤ {RSS_LIMIT_MB / 1024:g} GB (every `check` and `plan`)"
    rss = [(_num(r, f"{c}_rss_mb"), r["points"], c) for r in rows for c in ("check", "plan")]
    rss = [x for x in rss if math.isfinite(x[0])]
    missing = [r for r in rows if not (_ok(r, "check") and _ok(r, "plan"))]
    if rss:
        top = max(rss)
        measured = f"{top[0]:.0f} MB (`{top[2]}`, {top[1]:,} points)"
        if missing:
            measured += f"; {len(missing)} size(s) failed before their peak"
        out.append(Verdict(text, measured, top[0] <= RSS_LIMIT_MB and not missing))
    else:
        out.append(Verdict(text, "not measured", False))
    # 4. replay.html size, every plan.
    text = f"replay.html ≤ {REPLAY_LIMIT_MB:g} MB (every plan)"
    sizes = [(_num(r, "replay_mb"), r["points"]) for r in rows]
    measured_sizes = [s for s in sizes if math.isfinite(s[0])]
    if measured_sizes:
        top = max(measured_sizes)
        unmeasured = len(sizes) - len(measured_sizes)
        out.append(Verdict(text, f"{top[0]:.1f} MB ({top[1]:,} points)"
                           + (f"; {unmeasured} plan(s) wrote none" if unmeasured else ""),
                           top[0] <= REPLAY_LIMIT_MB and not unmeasured))
    else:
        out.append(Verdict(text, "not measured: no plan wrote a replay", False))
    # 5. the safety clearance from the raw points, every plan.
    text = "each plan keeps its safety clearance from the scan's raw points"
    margins = [(_num(r, "least_cloud_clearance_mm") - _num(r, "cloud_required_mm"),
                r["points"]) for r in rows]
    known = [m for m in margins if math.isfinite(m[0])]
    if known:
        worst = min(known)
        out.append(Verdict(text, f"least margin {worst[0]:.1f} mm ({worst[1]:,} points)"
                           + ("" if len(known) == len(rows)
                              else f"; {len(rows) - len(known)} size(s) not measured"),
                           worst[0] >= 0 and len(known) == len(rows)))
    else:
        out.append(Verdict(text, "not measured", False))
    return out


def _why(row: dict, what: str) -> str:
    return row.get("failure") or f"{what} failed at {row['points']:,} points"


def _cell(value) -> str:
    if isinstance(value, float):
        return "" if not math.isfinite(value) else f"{value:.3g}" if abs(value) < 100 \
            else f"{value:.0f}"
    if isinstance(value, int):
        return f"{value:,}"
    return str(value if value is not None else "")


def summary_markdown(rows: Sequence[dict], study: ScanScaleStudy, stopped: bool) -> str:
    """``summary.md``: what was run, the table and the targets."""
    lines = ["# Scan scale: a roadway scan of any size", "",
             f"Made by `{study.command}`." if study.command else "", "",
             f"Problem `{_shown(study.problem)}`; synthetic scans (`{study.scan_format}`, seed "
             f"{study.seed}) of the roadway's surfaces, its rock bulge and clutter, each "
             "given as `scene.point_cloud.file` at the problem's resolution, then `check` "
             "and `plan` each in its own process.", ""]
    if stopped:
        lines += ["**Stopped before every size was run**: the table holds the sizes that "
                  "were.", ""]
    lines += ["## Targets (fixed before the runs)", "", "| target | measured | verdict |",
              "|---|---|---|"]
    lines += [f"| {v.target} | {v.measured} | {v.status} |" for v in verdicts(rows)]
    shown = ("points", "load_s", "check_wall_s", "plan_wall_s", "plan_after_load_s",
             "planner_s", "check_rss_mb", "plan_rss_mb", "replay_mb",
             "least_cloud_clearance_mm")
    head = ("points", "load s", "`check` wall s", "`plan` wall s", "`plan` after load s",
            "planner s", "`check` RSS MB", "`plan` RSS MB", "replay.html MB",
            "least clearance to the cloud mm")
    lines += ["", "## Measurements", "", "| " + " | ".join(head) + " |",
              "|" + "---|" * len(head)]
    for r in rows:
        lines.append("| " + " | ".join(_cell(r.get(k)) for k in shown) + " |")
    failures = [r for r in rows if r.get("failure")]
    if failures:
        lines += ["", "Failures:", ""]
        lines += [f"* {r['points']:,} points: {r['failure']}" for r in failures]
    lines += ["", "Load: reading the problem and building its scene (the scan read and "
              "checked, its OcTree built) in a process of its own. `plan` after load: "
              "`plan`'s wall less that load. RSS: each process's peak resident memory "
              "(`ru_maxrss`). Least clearance to the cloud: the least exact distance from "
              "the arm's and the pipe's bodies to the scan's raw points at the rows of "
              "`trajectory.csv` and nine configurations between each two, with the body's "
              "required distance in `scan_scale.csv`.", ""]
    return "\n".join(lines)


def _shown(path) -> str:
    """``path`` as the reader of ``summary.md`` would type it: relative to the working
    directory when it lies inside it (the repository, for the committed results)."""
    from pathlib import Path

    try:
        return str(Path(path).resolve().relative_to(Path.cwd().resolve()))
    except ValueError:
        return str(path)


__all__ = ["COLUMNS", "Verdict", "summary_markdown", "verdicts"]
