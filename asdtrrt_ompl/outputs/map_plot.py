"""The paper's 2-D map on a matplotlib axis: obstacles, start, goal, the map's bounds.

The pictures that draw trees or paths on the map (Table 2's ``trees.png``, the adaptive-step
study's ``fig7_trees.png``) start from :func:`draw_map`.
"""

from __future__ import annotations

from asdtrrt_ompl.problem.plane2d import Plane2DProblem


def draw_map(ax, problem: Plane2DProblem, colour: str = "0.3") -> None:
    """Draw the obstacles of ``problem`` (in ``colour``), its start (square) and goal (star)
    on ``ax``, and fit ``ax`` to the map's bounds (equal aspect, mm)."""
    from matplotlib.patches import Circle, Rectangle

    for r in problem.rectangles:
        ax.add_patch(Rectangle(r.low, r.high[0] - r.low[0], r.high[1] - r.low[1],
                               color=colour))
    for c in problem.discs:
        ax.add_patch(Circle(c.centre, c.radius, color=colour))
    # Above whatever is drawn on the map afterwards (trees, paths).
    ax.plot(*problem.start, "ks", ms=7, zorder=3)
    ax.plot(*problem.goal, "k*", ms=11, zorder=3)
    ax.set(xlim=(problem.low[0], problem.high[0]), ylim=(problem.low[1], problem.high[1]),
           aspect="equal", xlabel="x / mm", ylabel="y / mm")


__all__ = ["draw_map"]
