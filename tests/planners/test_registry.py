"""The planner registry: names, parameters, implementations, plugins and planner files."""

from __future__ import annotations

import importlib.metadata
import importlib.util
from pathlib import Path

import ompl.base as ob
import ompl.geometric as og
import ompl.util as ou
import pytest

from asdtrrt_ompl.errors import (
    PlannerParamError,
    PlannerUnavailableError,
    ProblemError,
    UnknownPlannerError,
)
from asdtrrt_ompl.planners import registry
from asdtrrt_ompl.planners.bitrrt import BiTRRT
from asdtrrt_ompl.planners.configs import (
    PlannerConfig,
    default_planner_dir,
    load_planner_configs,
)
from asdtrrt_ompl.planners.registry import implementation_of, make_planner, planner_names

ou.setLogLevel(ou.LOG_WARN)

REPO = Path(__file__).resolve().parents[2]
BENCHMARK_NAMES = ["ASDTRRT", "BiTRRT", "RRTstar", "RRTConnect", "AORRTC", "RRT"]


@pytest.fixture
def si():
    space = ob.RealVectorStateSpace(3)
    bounds = ob.RealVectorBounds(3)
    bounds.setLow(-1.0)
    bounds.setHigh(1.0)
    space.setBounds(bounds)
    info = ob.SpaceInformation(space)
    info.setStateValidityChecker(lambda s: True)
    info.setup()
    return info


def settle(planner: ob.Planner, si: ob.SpaceInformation) -> ob.Planner:
    """Give a planner a problem and set it up, as SimpleSetup and Benchmark do.

    ompl 2.0.1's AORRTC segfaults in ``clear()`` and in its destructor until ``setup()`` has
    run, so a test must not drop a fresh AORRTC.
    """
    planner.setProblemDefinition(ob.ProblemDefinition(si))
    planner.setup()
    return planner


def one_line(exc: BaseException) -> str:
    text = str(exc)
    assert "\n" not in text, text
    return text


# -- names ----------------------------------------------------------------------------------
@pytest.mark.parametrize("name", BENCHMARK_NAMES)
def test_every_benchmark_name_resolves(name, si):
    assert name in planner_names()
    planner = settle(make_planner(name, si), si)
    assert isinstance(planner, ob.Planner)
    assert planner.getName() == name


def test_unknown_name_is_a_one_line_error_listing_known_names(si):
    with pytest.raises(UnknownPlannerError) as info:
        make_planner("RRTConect", si)
    assert isinstance(info.value, ValueError)
    text = one_line(info.value)
    assert "'RRTConect'" in text and "did you mean RRTConnect" in text
    for name in BENCHMARK_NAMES:
        assert name in text


def test_stock_names_are_discovered_from_the_wheel():
    names = planner_names()
    for name in ("RRT", "RRTConnect", "RRTstar", "AORRTC", "PRM", "BITstar"):
        assert name in names
    assert names == sorted(names)


# -- parameters -----------------------------------------------------------------------------
def test_stock_parameters_are_set_by_ompl_name(si):
    planner = make_planner("RRTstar", si, range=0.3, goal_bias=0.2,
                           delay_collision_checking=False, rewire_factor=1.5)
    assert planner.getRange() == 0.3
    assert planner.getGoalBias() == 0.2
    assert planner.getDelayCC() is False
    assert planner.getRewireFactor() == 1.5
    connect = make_planner("RRTConnect", si, range=0.25, intermediate_states=True)
    assert connect.getRange() == 0.25 and connect.getIntermediateStates() is True


def test_unknown_stock_parameter_lists_the_known_ones(si):
    with pytest.raises(PlannerParamError) as info:
        make_planner("RRTConnect", si, rnage=0.1)
    text = one_line(info.value)
    assert "'rnage'" in text and "range" in text and "intermediate_states" in text


def test_bad_value_type_is_a_clear_error(si):
    with pytest.raises(PlannerParamError, match="intermediate_states"):
        make_planner("RRT", si, intermediate_states="yes")


def test_our_bitrrt_takes_its_parameters_and_seed(si):
    planner = make_planner("BiTRRT", si, range=0.1, init_temperature=50.0, seed=9)
    assert isinstance(planner, BiTRRT)
    assert (planner.range, planner.init_temperature, planner.seed) == (0.1, 50.0, 9)
    with pytest.raises(PlannerParamError) as info:
        make_planner("BiTRRT", si, temperature=1.0)
    assert "frontier_node_ratio" in one_line(info.value)
    with pytest.raises(PlannerParamError, match="range"):
        make_planner("BiTRRT", si, range=-1.0)


def test_display_name_renames_any_planner(si):
    assert make_planner("RRTConnect", si, display_name="RRTConnect-wide").getName() \
        == "RRTConnect-wide"
    assert make_planner("BiTRRT", si, display_name="BiTRRT-cold",
                        init_temperature=1.0).getName() == "BiTRRT-cold"
    with pytest.raises(PlannerParamError, match="display_name"):
        make_planner("RRT", si, display_name="")


# -- implementations ------------------------------------------------------------------------
def test_implementation_of_tells_stock_from_ours(si):
    assert implementation_of(make_planner("RRTConnect", si)) == "ompl.geometric (C++)"
    assert implementation_of(make_planner("BiTRRT", si)) == "asdtrrt_ompl (Python)"


def test_stock_bitrrt_wins_when_the_wheel_binds_it(si, monkeypatch):
    assert not hasattr(og, "BiTRRT"), "the wheel now binds BiTRRT: this test needs updating"
    # Stand in a stock class under the name, as a future wheel would provide it.
    monkeypatch.setattr(og, "BiTRRT", og.RRTConnect, raising=False)
    planner = make_planner("BiTRRT", si, range=0.2)
    assert isinstance(planner, og.RRTConnect)
    assert implementation_of(planner) == "ompl.geometric (C++)"
    monkeypatch.delattr(og, "BiTRRT")
    assert implementation_of(make_planner("BiTRRT", si)) == "asdtrrt_ompl (Python)"


# -- plugins --------------------------------------------------------------------------------
def fake_entry_points(monkeypatch, *entries):
    points = [importlib.metadata.EntryPoint(name, value, registry.ENTRY_POINT_GROUP)
              for name, value in entries]

    def entry_points(**kw):
        return [p for p in points if kw.get("group") in (None, p.group)]

    monkeypatch.setattr(importlib.metadata, "entry_points", entry_points)


def test_an_entry_point_plugin_is_found_and_made(si, monkeypatch):
    fake_entry_points(monkeypatch, ("GuestTRRT", "asdtrrt_ompl.planners.bitrrt:BiTRRT"))
    assert "GuestTRRT" in planner_names()
    planner = make_planner("GuestTRRT", si, range=0.15, display_name="GuestTRRT")
    assert isinstance(planner, BiTRRT) and planner.range == 0.15
    assert planner.getName() == "GuestTRRT"
    assert registry.planner_params("GuestTRRT") >= {"range", "seed"}


def test_a_plugin_cannot_shadow_a_builtin_and_a_broken_one_fails_clearly(si, monkeypatch):
    fake_entry_points(monkeypatch, ("RRTConnect", "somewhere:Else"),
                      ("Broken", "no_such_module_xyz:Planner"))
    with pytest.warns(UserWarning, match="RRTConnect"):
        names = planner_names()
    assert names.count("RRTConnect") == 1 and "Broken" in names
    assert isinstance(make_planner("RRTConnect", si), og.RRTConnect)  # the stock one
    with pytest.warns(UserWarning), pytest.raises(PlannerUnavailableError) as info:
        make_planner("Broken", si)
    assert "no_such_module_xyz" in one_line(info.value)


# -- planner files --------------------------------------------------------------------------
def test_the_repository_planner_files_load(si):
    configs = load_planner_configs(REPO / "planners")
    assert [c.display_name for c in configs] == \
        [c.display_name for c in load_planner_configs(default_planner_dir())]
    by_name = {c.display_name: c for c in configs}
    assert set(by_name) == {"ASDTRRT", "ASDTRRT-noAPF", "ASDTRRT-fixedStep", "ASDTRRT-noRetry",
                            "ASDTRRT-raw", "ASDTRRT-eager", "DTRRT", "RRTstar", "RRTConnect",
                            "RRTConnect+simplify", "RRTConnect+cut", "BiTRRT",
                            "BiTRRT+simplify", "AORRTC"}
    assert by_name["ASDTRRT-noAPF"].kwargs == {"apf": False}
    assert by_name["ASDTRRT-fixedStep"].kwargs == {"adaptive_step": False}
    assert by_name["ASDTRRT-raw"].kwargs == {"cut_corners": False}
    assert by_name["DTRRT"].kwargs == {"apf": False, "adaptive_step": False,
                                       "shrink_retry": False}
    assert by_name["RRTConnect+simplify"].postprocess == "simplify"
    assert by_name["RRTConnect+cut"].postprocess == "cut"
    for config in configs:
        assert isinstance(config, PlannerConfig)
        assert settle(config.make(si), si).getName() == config.display_name


def test_config_overrides_win_and_configs_are_frozen(si, tmp_path):
    f = tmp_path / "wide.yaml"
    f.write_text("planner: RRTConnect\nname: RRTConnect-wide\nparams:\n  range: 0.5\n")
    (config,) = load_planner_configs([f])
    assert config.make(si).getRange() == 0.5
    assert config.make(si, range=0.1).getRange() == 0.1
    with pytest.raises(AttributeError):
        config.planner = "RRT"


@pytest.mark.parametrize("text, where, what", [
    ("planner: RRTConnect\nparms: {}\n", "parms", "unknown field"),
    ("planner: ASDTRRT\nparams:\n  simplify: false\n", "params.simplify",
     "renamed to cut_corners"),
    ("planner: RRTConect\n", "planner", "known planners: "),
    ("planner: RRTConnect\nparams:\n  rnage: 0.1\n", "params.rnage", "unknown parameter"),
    ("planner: BiTRRT\nparams:\n  range: [1, 2]\n", "params.range", "expected a number"),
    ("planner: RRTConnect\nparams: 3\n", "params", "expected a mapping"),
    ("planner: RRTConnect\nname: ''\n", "name", "must not be empty"),
    ("planner: [RRT\n", "", "invalid YAML"),
])
def test_planner_file_errors_are_one_line(tmp_path, text, where, what):
    f = tmp_path / "bad.yaml"
    f.write_text(text)
    with pytest.raises(ProblemError) as info:
        load_planner_configs(f)
    line = one_line(info.value)
    assert line.startswith(str(f)), line
    assert f": {where}: " in line if where else True, line
    assert what in line, line


def test_duplicate_display_names_are_rejected(tmp_path):
    (tmp_path / "a.yaml").write_text("planner: RRTConnect\n")
    (tmp_path / "b.yaml").write_text("planner: RRT\nname: RRTConnect\n")
    with pytest.raises(ProblemError) as info:
        load_planner_configs(tmp_path)
    assert "already used by" in one_line(info.value)


def test_empty_planner_directory_is_an_error(tmp_path):
    with pytest.raises(ProblemError, match="no planner files"):
        load_planner_configs(tmp_path)
