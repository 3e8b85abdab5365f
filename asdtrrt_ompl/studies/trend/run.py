"""The paper's Fig 9 for every experiment of a benchmark database, into an output directory
(``benchmark/adaptive_step.py --trend DB`` is its front end): one ``trend_<experiment>.png``
per experiment (:func:`~asdtrrt_ompl.studies.trend.chart.trend_chart`) and ``command.txt``.
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

from asdtrrt_ompl.errors import UsageError
from asdtrrt_ompl.outputs.safe_dir import Layout, OutputDir
from asdtrrt_ompl.studies.trend.chart import experiments_in, trend_chart


def draw_trends(db: Path, experiment: str | None, planners: str | None, out: Path,
                force: bool, tool: str, command: str) -> int:
    """Draw the trend chart of ``experiment`` (None: of every one) of the database ``db``,
    with the comma-separated ``planners`` in this order (None: every planner), into the
    directory ``out`` (new or empty; ``force``: replace ``tool``'s earlier outputs there);
    0, or UsageError naming the flag whose value cannot be drawn."""
    if not db.is_file():
        raise UsageError(f"--trend {db}: file not found")
    try:
        names = experiments_in(db)
    except Exception as exc:  # noqa: BLE001 - any unreadable database is one line
        raise UsageError(f"--trend {db}: not a benchmark database ({type(exc).__name__}: "
                         f"{str(exc).splitlines()[0] if str(exc) else ''})") from None
    if experiment is not None:
        if experiment not in names:
            raise UsageError(f"--experiment {experiment}: not in {db} (it holds: "
                             f"{', '.join(names) or 'none'})")
        names = [experiment]
    order = [p.strip() for p in planners.split(",") if p.strip()] if planners else None
    files = {n: f"trend_{re.sub(r'[^A-Za-z0-9_.-]+', '_', n)}.png" for n in names}
    outputs = OutputDir(out, tool, Layout(files=("command.txt", *files.values())),
                        mode="force" if force else "new",
                        hint="give a new or empty directory, or --force to replace this "
                        "tool's own outputs there").check()
    outputs.open({"command": command})
    outputs.write_text("command.txt", command + "\n")
    for name, file in files.items():
        try:
            path = trend_chart(db, name, outputs.claim(file), order,
                               title=f"{name}: time, path and successes across the planners "
                               f"(mean ± std over successful runs; open circle: median)\n"
                               f"{command}")
        except ValueError as exc:
            raise UsageError(str(exc)) from None
        print(f"wrote {path}", file=sys.stderr)
    outputs.set_status("complete")
    return 0


__all__ = ["draw_trends"]
