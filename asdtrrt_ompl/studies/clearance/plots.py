"""The safety-clearance study's ``clearance.png``: successes, time, path and duration
against ε, one line per planner."""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from asdtrrt_ompl.outputs.plots import agg_pyplot

#: The panels of clearance.png: (summary column, axis label, log scale).
PANELS = (("success rate", "successes / runs", False),
          ("time s median", "median planning time / s", True),
          ("ee path mm mean", "end-effector path / mm (mean)", False),
          ("trajectory duration s mean", "TOPP-RA duration / s (mean)", False))


def draw(summary: pd.DataFrame, path: Path, command: str) -> Path:
    """``clearance.png``: each panel of :data:`PANELS` against ε, one line per planner, one
    row of panels per experiment."""
    plt = agg_pyplot()
    data = summary.assign(**{"success rate": summary["successes"] / summary["runs"]})
    experiments = sorted(data["experiment"].unique())
    fig, axes = plt.subplots(len(experiments), len(PANELS), squeeze=False,
                             figsize=(4.2 * len(PANELS), 3.6 * len(experiments)))
    for row, experiment in enumerate(experiments):
        group = data[data["experiment"] == experiment]
        for col, (column, label, log) in enumerate(PANELS):
            ax = axes[row][col]
            for planner in dict.fromkeys(group["planner"]):
                g = group[group["planner"] == planner].sort_values("clearance_mm")
                if column in g:
                    ax.plot(g["clearance_mm"], g[column], marker="o", label=planner)
            ax.set_xlabel("safety clearance ε / mm")
            ax.set_ylabel(label)
            if log:
                ax.set_yscale("log")
            if column == "success rate":
                ax.set_ylim(-0.05, 1.05)
            ax.set_title(experiment, fontsize=9)
            ax.grid(alpha=0.3)
    axes[0][0].legend(fontsize=7)
    fig.suptitle(f"How the planners degrade as the safety clearance grows\n{command}",
                 fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


__all__ = ["PANELS", "draw"]
