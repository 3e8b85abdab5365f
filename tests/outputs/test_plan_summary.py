"""summary.json (asdtrrt_ompl.outputs.summary): each key once, every key listed, and a plan
written before that read in the shape written now."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from asdtrrt_ompl.names import OLD_NAMES, QUANTITIES, quantity
from asdtrrt_ompl.outputs.summary import HEADLINE_CHECKS, current_summary, plan_targets
from asdtrrt_ompl.outputs.trajectory_csv import csv_columns

ROOT = Path(__file__).resolve().parents[2]
COMMITTED = sorted((ROOT / "results").glob("**/summary.json"))
LISTED = {entry.name for entry in QUANTITIES}


def _paths(doc: dict, prefix: str = ""):
    """Every key of ``doc`` by its path (names' Paths: ``/`` between keys, ``*`` for the
    elements of a list of objects); the planners' counters are theirs to name."""
    for key, value in doc.items():
        path = prefix + key
        yield path
        if isinstance(value, dict) and key != "planner_counters":
            yield from _paths(value, path + "/")
        elif isinstance(value, list) and value and all(isinstance(v, dict) for v in value):
            for element in value:
                yield from _paths(element, path + "/*/")


def test_an_old_summary_moves_each_old_path_to_its_new_one():
    old = {"duration_s": 2.0, "collision_free": True, "safety_clearance_m": 0.05,
           "safety": {"clearance_m": 0.05, "self_clearance_m": 0.01, "pipe_swing_deg": 0.5},
           "checks": {"collision_free": True, "min_clearance_m": 0.2, "repairs": 3},
           "segments": [{"name": "a1-c1", "tcp_length_mm": 5.0},
                        {"name": "d-e", "ee_path_length_mm": 6.0}],
           "targets": {"duration_s <= 0.5 x 142 s": {"value": 2.0, "bound": 71.0,
                                                      "pass": True}}}
    before = json.dumps(old)
    assert current_summary(old) == {
        "duration_s": 2.0, "collision_free": True, "safety_clearance_m": 0.05,
        "safety": {"pipe_swing_deg": 0.5}, "checks": {"repairs": 3},
        "segments": [{"name": "a1-c1", "ee_path_length_mm": 5.0},
                     {"name": "d-e", "ee_path_length_mm": 6.0}],
        "targets": [{"id": "duration_vs_paper", "value": 2.0, "bound": 71.0, "pass": True,
                     "formula": "duration_s <= 0.5 x 142 s"}],
        "self_clearance_m": 0.01, "min_clearance_m": 0.2}
    assert json.dumps(old) == before                      # a copy: the input is unchanged
    # An old path names its quantity too.
    assert quantity("segments/*/tcp_length_mm").name == "segments/*/ee_path_length_mm"
    assert quantity("safety/clearance_m").unit == "m"


def test_where_old_and_new_paths_both_hold_a_value_the_new_one_wins():
    doc = {"min_clearance_m": 0.3, "checks": {"min_clearance_m": 0.2},
           "safety_clearance_m": 0.05, "safety": {"clearance_m": 0.04}}
    assert current_summary(doc) == {"min_clearance_m": 0.3, "checks": {},
                                    "safety_clearance_m": 0.05, "safety": {}}


def test_targets_are_a_list_of_ids_and_their_formulas_are_the_old_keys():
    targets = plan_targets(15.5, 3677.0, 0.6, 36.6)
    assert [t["id"] for t in targets] == ["duration_vs_paper", "ee_path_length_vs_paper",
                                          "pipe_tilt", "duration_vs_quintic"]
    assert [(t["bound"], t["pass"]) for t in targets] == [
        (71.0, True), (6280.0, True), (0.5, False), (pytest.approx(0.8 * 36.6), True)]
    for target in targets:
        assert set(target) == {"id", "value", "bound", "pass", "formula"}
        assert OLD_NAMES[f"targets/{target['formula']}"] == f"targets/{target['id']}"
        assert f"targets/{target['id']}" in LISTED
    assert [t["id"] for t in plan_targets(80.0, 7000.0, 0.1)] == [
        "duration_vs_paper", "ee_path_length_vs_paper", "pipe_tilt"]
    assert [t["pass"] for t in plan_targets(80.0, 7000.0, 0.1)] == [False, False, True]


@pytest.mark.parametrize("path", COMMITTED, ids=lambda p: str(p.relative_to(ROOT)))
def test_every_committed_summary_reads_with_each_key_once_and_listed(path):
    doc = current_summary(json.loads(path.read_text()))
    assert current_summary(doc) == doc
    assert not set(doc["checks"]) & set(doc)
    assert set(HEADLINE_CHECKS) <= set(doc)
    assert not {"clearance_m", "self_clearance_m"} & set(doc["safety"])
    unlisted = sorted(set(_paths(doc)) - LISTED)
    assert not unlisted
    ids = [t["id"] for t in doc["targets"]]
    assert len(ids) == len(set(ids)) and {f"targets/{i}" for i in ids} <= LISTED
    for old in OLD_NAMES:                                  # nothing left at an old path
        assert old not in set(_paths(doc)), old


def test_committed_summaries_exist_for_the_readers_to_read():
    assert {p.parent.name for p in COMMITTED} >= {"toppra", "quintic"}


def test_every_trajectory_csv_column_is_listed():
    for dof in (6, 7):
        for column in csv_columns(dof):
            assert re.sub(r"^j\d+", "j*", column) in LISTED, column
