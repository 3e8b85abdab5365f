#!/usr/bin/env python
"""The roadway family's report again, from a finished (or stopped) family campaign.

    python benchmark/family_report.py results/roadway-family --out DIR

Reads ``benchmark.db`` and ``scenes/family.json`` of the campaign directory and writes
``family.md`` (the section that leads the campaign's ``summary.md``), ``family_ratios.csv``,
``family_summary.csv`` and ``plots/family_ratios.png``, ``plots/family_tightness.png`` into
``--out`` (new or empty): what a stopped campaign, whose follow-ups do not run, lacks.
"""

from __future__ import annotations

import argparse
import io
import json
from pathlib import Path

from asdtrrt_ompl.cli.harness import EVERY_ERROR, guarded, leave_after


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="benchmark/family_report.py",
                                 description=__doc__.splitlines()[0])
    ap.add_argument("campaign", help="a family campaign's output directory")
    ap.add_argument("--out", required=True, help="output directory (new or empty)")
    args = ap.parse_args(argv)
    return guarded(lambda: _report(args), "family_report.py", EVERY_ERROR)


def _report(args) -> int:
    from asdtrrt_ompl.bench import SCENES, read_runs
    from asdtrrt_ompl.errors import UsageError
    from asdtrrt_ompl.outputs.safe_dir import Layout, OutputDir
    from asdtrrt_ompl.studies.family_plots import ratio_plot, tightness_plot
    from asdtrrt_ompl.studies.family_report import report_markdown
    from asdtrrt_ompl.task.family import INDEX

    root = Path(args.campaign)
    db, index = root / "benchmark.db", root / SCENES / INDEX
    for path in (db, index):
        if not path.is_file():
            raise UsageError(f"{path}: file not found")
    outputs = OutputDir(args.out, "family_report.py", Layout(exclusive=True), "new").check()
    runs = read_runs(db)
    text, ratios, agg = report_markdown(runs, json.loads(index.read_text()),
                                        "Made again from the campaign's database.")
    outputs.open()
    outputs.write_text("family.md", text)
    for name, table in (("family_ratios.csv", ratios), ("family_summary.csv", agg)):
        buffer = io.StringIO()
        table.to_csv(buffer, index=False)
        outputs.write_text(name, buffer.getvalue())
    ratio_plot(ratios, outputs.root / "plots" / "family_ratios.png", outputs.claim)
    tightness_plot(ratios, outputs.root / "plots" / "family_tightness.png", outputs.claim)
    outputs.set_status("complete")
    print(text)
    return 0


if __name__ == "__main__":
    leave_after(main)
