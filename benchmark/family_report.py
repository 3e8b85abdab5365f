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
    from asdtrrt_ompl.studies.family.followup import report_again

    print(report_again(Path(args.campaign), Path(args.out)))
    return 0


if __name__ == "__main__":
    leave_after(main)
