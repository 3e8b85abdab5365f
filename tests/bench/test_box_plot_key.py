"""The benchmark's box plots say what their marks are and that their panels do not share a
y-axis (read from the matplotlib figure's texts)."""

from __future__ import annotations

import numpy as np

from asdtrrt_ompl.bench.plots import BOX_KEY, SEPARATE_AXES, _box_figure, planner_colours
from asdtrrt_ompl.outputs.plots import agg_pyplot

RNG = np.random.default_rng(3)
GROUPS = {"RRTConnect": RNG.gamma(2.0, 1.0, 30), "BiTRRT": RNG.gamma(2.0, 1.5, 30),
          "RRTConnect+simplify": RNG.gamma(2.0, 0.2, 30), "ASDTRRT": RNG.gamma(2.0, 0.1, 30)}


def _texts(fig) -> list[str]:
    return [t.get_text() for t in fig.findobj(lambda a: hasattr(a, "get_text"))]


def test_two_panels_say_they_have_their_own_y_axes_and_explain_the_marks():
    plt = agg_pyplot()
    fig = _box_figure(plt, GROUPS, "planning time [s]", "roadway", planner_colours(GROUPS))
    try:
        raw, pipelines = fig.axes
        assert raw.get_ylim() != pipelines.get_ylim()          # they are separate
        for ax in (raw, pipelines):
            assert "own y-axis" in ax.get_ylabel()
        legend = pipelines.get_legend()
        labels = [t.get_text() for t in legend.get_texts()]
        assert labels == list(BOX_KEY)
        assert legend.get_title().get_text() == SEPARATE_AXES
        words = " ".join(labels)
        for mark in ("median", "mean", "quartiles", "whiskers", "outliers"):
            assert mark in words
        # The key's marks are the plot's own: the mean a triangle, the median a line.
        handles = legend.legend_handles
        assert handles[1].get_marker() == "^"
        assert handles[0].get_linestyle() == "-"
        assert any(SEPARATE_AXES in t for t in _texts(fig))
    finally:
        plt.close(fig)


def test_one_panel_explains_the_marks_without_the_axis_note():
    plt = agg_pyplot()
    raw = {k: v for k, v in GROUPS.items() if k in ("RRTConnect", "BiTRRT")}
    fig = _box_figure(plt, raw, "solution length", "roadway", planner_colours(raw))
    try:
        (ax,) = fig.axes
        assert ax.get_ylabel() == "solution length"
        legend = ax.get_legend()
        assert [t.get_text() for t in legend.get_texts()] == list(BOX_KEY)
        assert legend.get_title().get_text() == ""
    finally:
        plt.close(fig)
