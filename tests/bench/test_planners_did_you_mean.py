"""``benchmark/run.py --planners`` with a mistyped name: one line that says which name was
meant, exit 2 -- as ``plan --planner`` does."""

from __future__ import annotations

from pathlib import Path

import pytest

from asdtrrt_ompl.bench.spec import select_planners
from asdtrrt_ompl.errors import UsageError, did_you_mean
from asdtrrt_ompl.planners.configs import default_planner_dir, load_planner_configs

ROOT = Path(__file__).resolve().parents[2]


def test_did_you_mean_names_the_closest_or_nothing():
    assert did_you_mean("RRTConect", ["RRTConnect", "RRTstar"]) == " (did you mean RRTConnect?)"
    assert did_you_mean("Zzzz", ["RRTConnect", "RRTstar"]) == ""


def test_select_planners_hints_each_mistyped_name():
    configs = load_planner_configs(default_planner_dir())
    with pytest.raises(UsageError) as info:
        select_planners(configs, "ASDTRR,RRTConect,Zzzz")
    message = str(info.value)
    assert message.startswith("--planners: unknown planner(s) ASDTRR (did you mean ASDTRRT?), "
                              "RRTConect (did you mean RRTConnect?), Zzzz; configured")


def test_run_py_says_did_you_mean_in_one_line_exit_2(capsys, tmp_path):
    from asdtrrt_ompl.cli.bench import main

    status = main([str(ROOT / "problems" / "plane2d.yaml"), "--planners", "RRTConect",
                   "--quick", "--out", str(tmp_path / "out")])
    err = capsys.readouterr().err
    assert status == 2
    assert len(err.strip().splitlines()) == 1
    assert "unknown planner(s) RRTConect (did you mean RRTConnect?)" in err
    assert not (tmp_path / "out").exists()
