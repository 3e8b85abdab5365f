"""A PlanResult or a Replay shown in a notebook or a console: a few lines, not the
summary's or the page's megabytes."""

from __future__ import annotations

import json
from pathlib import Path
from types import SimpleNamespace

from asdtrrt_ompl.api import PlanResult, Replay

ROOT = Path(__file__).resolve().parents[1]
SUMMARY = json.loads((ROOT / "results" / "roadway-plan" / "toppra" / "summary.json")
                     .read_text())


def _plan(summary: dict) -> PlanResult:
    problem = SimpleNamespace(name="roadway", file=ROOT / "problems" / "roadway.yaml",
                              padding="x" * 20000)       # a problem's own repr is long too
    return PlanResult(problem=problem, planner="ASDTRRT", summary=summary, task=None,
                      world=None)


def test_plan_result_repr_is_a_few_lines_naming_what_a_user_looks_for():
    text = repr(_plan(SUMMARY))
    assert len(text) < 700 and len(text.splitlines()) <= 6
    assert text.startswith("PlanResult: ASDTRRT on roadway")
    names = [s["name"] for s in SUMMARY["segments"]]
    assert f"segments: {len(names)} ({', '.join(names)})" in text
    assert f"duration_s: {SUMMARY['duration_s']:.2f}" in text
    assert f"ee path: {SUMMARY['ee_path_length_mm']:.0f} mm" in text
    assert f"least clearance: {SUMMARY['min_clearance_m'] * 1e3:.1f} mm" in text
    assert SUMMARY["min_clearance_at"]["obstacle"] in text
    assert not hasattr(PlanResult, "_repr_html_")    # Jupyter shows the same few lines


def test_plan_result_repr_survives_a_summary_without_its_keys():
    text = repr(_plan({}))
    assert "duration_s: ?" in text and "segments: 0 ()" in text


def test_replay_repr_does_not_print_the_page():
    page = Replay(html="<html>" + "x" * 1_400_000 + "</html>", title="roadway")
    text = repr(page)
    assert len(text) < 200 and "1.4 MB" in text and "roadway" in text
    assert "xxxx" not in text
