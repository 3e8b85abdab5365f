"""The adaptive-step study: paired seeds, its table and findings, the Fig 9 trend chart, and
``benchmark/adaptive_step.py`` end to end on a few runs of the 2-D map."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from asdtrrt_ompl.bench import RunProtocol, is_pipeline, replay_run, run_seed
from asdtrrt_ompl.planners.asdtrrt import STEP_HIST_EDGES
from asdtrrt_ompl.studies.adaptive_step.findings import acts_word, findings_markdown, paired
from asdtrrt_ompl.studies.adaptive_step.variants import (
    COMMON_SEED_NAME,
    STEP_SETTINGS,
    study_configs,
    study_variants,
    variant_params,
    variant_rows,
)
from asdtrrt_ompl.studies.trend.chart import trend_rows

ROOT = Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "benchmark" / "adaptive_step.py"


def test_variants_cover_every_step_setting_raw_and_cut():
    variants = study_variants()
    names = [v.name for v in variants]
    assert len(names) == len(set(names)) == 2 * len(STEP_SETTINGS)
    # The summary's classification holds for the names: +cut is a pipeline, the rest raw.
    assert all(is_pipeline(v.name) == v.cut for v in variants)
    fixed = variant_params(variants[0], 0.8)
    assert fixed["adaptive_step"] is False and "rho_form" not in fixed
    paper = next(v for v in variants if v.name == "AS-prose-paper+cut")
    assert variant_params(paper, 123.0) == {"apf": True, "shrink_retry": True,
                                            "adaptive_step": True, "cut_corners": True,
                                            "rho_form": "prose", "alpha": 123.0}
    query = next(v for v in variants if v.name == "AS-printed-query")
    assert variant_params(query, 123.0)["alpha"] == 0.0  # the planner's query-scaled default


def test_seeds_are_paired_and_raw_and_cut_variants_grow_the_same_trees(plane2d_path):
    from asdtrrt_ompl.bench import load_experiments

    defaults, (experiment,) = load_experiments(plane2d_path)
    variants = [v for v in study_variants() if v.setting.label in ("AS-fixed",
                                                                    "AS-printed-query")]
    configs = study_configs(variants, 0.8)
    # Plain AS-DTRRT setups of the registry, paired by their seed group alone.
    assert {(c.planner, c.factory, c.seed_name) for c in configs} == {
        ("ASDTRRT", None, COMMON_SEED_NAME)}
    protocol = RunProtocol(runs=2, time_limit=5.0,
                           max_iterations=defaults.protocol.max_iterations, seed=7)
    by_name = {}
    for config in configs:
        planner, _, _ = replay_run(experiment, config, protocol, 1)
        assert planner.seed == run_seed(7, experiment.name, COMMON_SEED_NAME, 1)
        by_name[config.display_name] = planner
    raw, cut = by_name["AS-printed-query"], by_name["AS-printed-query+cut"]
    assert raw.counters["nodes"] == cut.counters["nodes"]
    np.testing.assert_array_equal(raw.last_solve.raw_path, cut.last_solve.raw_path)
    # cut_corners off: the raw path
    np.testing.assert_array_equal(raw.last_solve.path, raw.last_solve.raw_path)
    assert cut.counters["path length"] <= cut.counters["path length raw"]
    # Same seed, another step rule: the fixed step's steps never exceed S0.
    fixed = by_name["AS-fixed"]
    assert fixed.counters["step max"] <= fixed.counters["S0"] * (1 + 1e-9)
    assert raw.counters["step max"] > raw.counters["S0"]


def _runs(planner: str, nodes, lengths, hist=(0, 0, 0, 5, 5, 0, 0, 0), experiment="map"):
    rows = []
    for r, (n, length) in enumerate(zip(nodes, lengths, strict=True)):
        row = {"experiment": experiment, "planner": planner, "run": r, "status": 6,
               "time": 0.01 * n, "nodes": n, "solution_length": length, "S0": 10.0,
               "step_mean": 9.0, "step_max": 10.0 if hist[5:] == (0, 0, 0) else 19.0,
               "environment_queries": 2 * n}
        row.update({f"step_hist_{i}": c for i, c in enumerate(hist)})
        rows.append(row)
    return rows


@pytest.mark.slow
def test_table_and_findings_follow_the_numbers():
    n = 12
    base = list(range(20, 20 + n))
    df = pd.DataFrame(
        _runs("AS-fixed", base, [100.0] * n)
        + _runs("AS-printed-query", [b // 2 for b in base], [99.5] * n,
                hist=(0, 0, 0, 2, 4, 2, 1, 1))
        + _runs("AS-prose-paper", base, [100.0] * n, hist=(0, 0, 0, 4, 6, 0, 0, 0)))
    variants = [v for v in study_variants() if not v.cut
                and v.setting.label in ("AS-fixed", "AS-printed-query", "AS-prose-paper")]
    rows = variant_rows(df, variants, "map")
    assert [r["variant"] for r in rows] == ["AS-fixed", "AS-printed-query", "AS-prose-paper"]
    pq = rows[1]
    assert pq["step hist 5"] == 2 * n and pq["share of steps > 1.25 S0"] == pytest.approx(0.4)
    assert pq["median nodes"] == np.median([b // 2 for b in base])
    assert pq["mean step / S0"] == pytest.approx(0.9) and pq["max step / S0"] == 1.9

    halved = paired(df, "AS-printed-query", "AS-fixed", "nodes")
    assert halved.pairs == n and halved.ratio == pytest.approx(0.5, abs=0.03)
    assert halved.p_value < 0.05 and halved.verdict == "lower"
    same = paired(df, "AS-prose-paper", "AS-fixed", "nodes")
    assert same.p_value == 1.0 and same.verdict == "no clear difference"
    path = paired(df, "AS-printed-query", "AS-fixed", "solution_length")
    assert path.verdict == "no clear difference"  # 0.5 % shorter: inside the 2 % tolerance

    text = findings_markdown(df, rows, variants, "map", "cmd", 0.8)
    assert "**AS-printed-query**" in text and "The step **acts**." in text
    assert "12/12 paired runs identical" in text and "The step **does not act**." in text
    assert "AS-prose-paper: the adaptive step does not act" in text
    assert "AS-printed-query: the adaptive step helps" in text
    assert "nan" not in text.lower()


def test_acts_word():
    assert acts_word(0.3, 1.8, 0, 10) == "acts"
    assert acts_word(0.01, 1.1, 0, 10) == "acts weakly"
    assert acts_word(0.3, 1.8, 10, 10) == "does not act"   # every run as with the fixed step
    assert acts_word(0.0, 1.0, 2, 10) == "does not act"    # no step longer than S0


def test_trend_rows_keep_raw_paths_and_pipelines_apart():
    df = pd.DataFrame([
        {"experiment": "e", "planner": p, "plannerid": i, "status": s, "time": t,
         "solution_length": 2.0, "ee_path_length_mm": mm}
        for i, (p, s, t, mm) in enumerate([
            ("ASDTRRT", 6, 0.3, 2000.0), ("RRTConnect", 6, 0.5, 4000.0),
            ("RRTConnect+cut", 6, 0.6, 2100.0), ("RRTConnect", 5, 20.0, float("nan")),
            ("ASDTRRT-raw", 6, 0.2, 3000.0)])])
    rows = trend_rows(df, "e")
    assert [(r["planner"], r["group"]) for r in rows] == [
        ("RRTConnect", "raw"), ("ASDTRRT-raw", "raw"), ("ASDTRRT", "pipeline"),
        ("RRTConnect+cut", "pipeline")]
    rrtc = rows[0]
    assert (rrtc["runs"], rrtc["successes"], rrtc["time mean"]) == (2, 1, 0.5)
    moved = trend_rows(df, "e", raw=["ASDTRRT"])[0]
    assert (moved["planner"], moved["group"]) == ("ASDTRRT", "raw")
    with pytest.raises(ValueError, match="not in experiment e"):
        trend_rows(df, "e", planners=["BiTRRT"])
    with pytest.raises(ValueError, match="it holds: e"):
        trend_rows(df, "x")


def _script(*args, cwd=ROOT):
    return subprocess.run([sys.executable, str(SCRIPT), *map(str, args)], cwd=cwd,
                          capture_output=True, text=True, timeout=300)


@pytest.fixture(scope="module")
def study_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("adaptive") / "study"
    done = _script("--runs", 3, "--time", 5, "--seed", 3, "--out", out)
    assert done.returncode == 0, done.stderr[-2000:]
    return out


@pytest.mark.slow
def test_script_writes_every_output_from_one_campaign(study_dir):
    for name in ("table.md", "table.csv", "steps.png", "fig7_trees.png", "findings.md",
                 "command.txt", "benchmark.db"):
        assert (study_dir / name).stat().st_size > 0, name
    table = pd.read_csv(study_dir / "table.csv", comment="#")
    assert len(table) == 2 * len(STEP_SETTINGS) and set(table["runs"]) == {3}
    n_bins = len(STEP_HIST_EDGES) - 1
    assert list(table.columns[-n_bins:]) == [f"step hist {i}" for i in range(n_bins)]
    findings = (study_dir / "findings.md").read_text()
    assert findings.count("paired runs identical") == len(STEP_SETTINGS) - 1
    assert (study_dir / "command.txt").read_text().startswith(
        "python benchmark/adaptive_step.py --runs 3")


@pytest.mark.slow
def test_script_refuses_a_used_directory_and_bad_input_in_one_line(study_dir, tmp_path):
    done = _script("--runs", 1, "--out", study_dir)
    assert done.returncode == 2 and "not empty" in done.stderr
    assert len(done.stderr.strip().splitlines()) == 1
    done = _script("--runs", 0, "--out", tmp_path / "x")
    # Refused by the shared argument type, as every command refuses it (argparse's line).
    assert done.returncode == 2 and "argument --runs: must be at least 1" in done.stderr
    assert not (tmp_path / "x").exists()
    done = _script("--experiment", "nowhere", "--out", tmp_path / "y")
    assert done.returncode == 2 and "not an experiment of" in done.stderr
    assert len(done.stderr.strip().splitlines()) == 1


@pytest.mark.slow
def test_trend_cli_draws_every_experiment_of_a_database(study_dir, tmp_path):
    done = _script("--trend", study_dir / "benchmark.db", "--out", tmp_path / "trend")
    assert done.returncode == 0, done.stderr[-2000:]
    assert (tmp_path / "trend" / "trend_plane2d.png").stat().st_size > 0
    done = _script("--trend", study_dir / "benchmark.db", "--experiment", "nope",
                   "--out", tmp_path / "trend2")
    assert done.returncode == 2 and "it holds: plane2d" in done.stderr


@pytest.mark.parametrize("ee_of", [lambda length: length * (1 + 1e-7), lambda length: None])
def test_the_ee_path_column_is_left_out_where_it_repeats_the_path(ee_of):
    from asdtrrt_ompl.studies.adaptive_step.variants import table_lines

    runs = _runs("AS-fixed", [20, 21, 22], [100.0, 101.0, 102.0])
    for r in runs:
        ee = ee_of(r["solution_length"])
        if ee is not None:   # the 2-D map: the state is the point, its path the ee path
            r["ee_path_length_mm"] = ee
    variants = [v for v in study_variants() if not v.cut and v.setting.label == "AS-fixed"]
    rows = variant_rows(pd.DataFrame(runs), variants, "map")
    assert "median ee path mm" not in rows[0]
    assert "ee path" not in "\n".join(table_lines(rows))
    # On the arm the ee path (mm) is another quantity than the joint-space path: kept.
    for r in runs:
        r["ee_path_length_mm"] = 2000.0 + r["solution_length"]
    rows = variant_rows(pd.DataFrame(runs), variants, "map")
    assert rows[0]["median ee path mm"] == 2101.0
    header = table_lines(rows)[1]
    assert "| median path | median ee path mm |" in header
