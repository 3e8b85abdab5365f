"""Summary tables: raw paths and pipelines are never mixed; every target is reported."""

from __future__ import annotations

import pandas as pd

from asdtrrt_ompl.bench.summary import is_pipeline, planner_summary, summary_markdown
from asdtrrt_ompl.bench.targets import target_lines


def runs(experiment: str, planners: dict[str, tuple[float, float]], n: int = 3) -> pd.DataFrame:
    rows = []
    for planner, (time_s, path) in planners.items():
        for k in range(n):
            rows.append({"experiment": experiment, "planner": planner, "status": 6,
                         "time": time_s + 0.01 * k, "solution_length": 1.0,
                         "ee_path_length_mm": path + k})
    return pd.DataFrame(rows)


def test_pipelines_are_told_from_raw_planners():
    assert is_pipeline("ASDTRRT") and is_pipeline("ASDTRRT-noAPF") and is_pipeline("DTRRT")
    assert is_pipeline("RRTConnect+simplify") and is_pipeline("BiTRRT+simplify")
    assert not is_pipeline("ASDTRRT-raw")
    assert not any(map(is_pipeline, ("RRTConnect", "RRTstar", "BiTRRT", "AORRTC")))


def test_summary_has_separate_raw_and_pipeline_tables():
    df = runs("roadway-transport", {"ASDTRRT": (0.3, 2000.0), "ASDTRRT-raw": (0.2, 3000.0),
                                    "RRTConnect": (0.5, 4000.0),
                                    "RRTConnect+simplify": (2.0, 2800.0)})
    md = summary_markdown(planner_summary(df))
    raw, pipe = md.split("### roadway-transport: pipelines")
    assert "raw paths" in raw and "| RRTConnect |" in raw and "| ASDTRRT-raw |" in raw
    assert "| ASDTRRT |" not in raw and "RRTConnect+simplify" not in raw
    assert "| ASDTRRT |" in pipe and "| RRTConnect+simplify |" in pipe
    assert "| RRTConnect |" not in pipe and "ASDTRRT-raw" not in pipe


def test_every_target_is_reported_met_missed_or_not_applicable():
    df = pd.concat([
        runs("roadway-transport", {"ASDTRRT": (0.28, 2000.0), "ASDTRRT-raw": (0.25, 3000.0),
                                   "RRTConnect": (0.5, 4000.0),
                                   "RRTConnect+simplify": (2.0, 2800.0),
                                   "RRTConnect+cut": (0.35, 2010.0), "RRTstar": (1.0, 5000.0)}),
        runs("roadway-approach", {"ASDTRRT": (0.2, 3000.0), "RRTConnect": (0.1, 5000.0)}),
    ])
    lines = target_lines(df)
    text = "\n".join(lines)
    assert "PASS  ASDTRRT median time <= 0.6 x RRTConnect " in text       # 0.29 <= 0.306
    assert "PASS  ASDTRRT median time <= 0.25 x RRTConnect+simplify" in text
    assert "PASS  ASDTRRT median ee path <= 0.8 x RRTConnect+simplify" in text
    assert "PASS  ASDTRRT median time <= RRTConnect+cut" in text
    assert "PASS  ASDTRRT median ee path <= 1.02 x RRTConnect+cut" in text
    assert "PASS  ASDTRRT-raw median ee path <= 0.79 x RRTstar" in text
    assert "N/A   ASDTRRT median time < BiTRRT+simplify" in text and "not run" in text
    approach = text.split("roadway-approach:")[1].split("roadway-transport:")[0]
    assert "MISS  ASDTRRT median time <= RRTConnect" in approach        # 0.21 > 0.11


def test_an_ee_path_that_is_the_path_length_gets_no_column_of_its_own():
    # The 2-D map: the state is the point (mm), so its "ee path" is the solution length.
    df = runs("plane2d", {"ASDTRRT": (0.01, 1.0), "RRTConnect": (0.005, 1.0)})
    df["solution_length"] = df["ee_path_length_mm"] * (1 + 1e-7)   # OMPL keeps 6 digits
    md = summary_markdown(planner_summary(df))
    assert "path length (μ ± σ)" in md and "ee path mm" not in md
    arm = runs("roadway-transport", {"ASDTRRT": (0.3, 2000.0)})
    assert "ee path mm (μ ± σ)" in summary_markdown(planner_summary(arm))
