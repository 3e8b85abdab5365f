#!/usr/bin/env python
"""The main job: benchmark every configured planner on a problem with ``ompl.tools.Benchmark``.

    python benchmark/run.py problems/roadway.yaml
    python benchmark/run.py problems/plane2d.yaml --quick --planners ASDTRRT,RRTConnect
    python benchmark/run.py problems/roadway.yaml --jobs 2 --seed 7 --out runs/roadway
    python benchmark/run.py problems/roadway.yaml --scheduler tcp://host:8786
    python benchmark/run.py problems/roadway.yaml --equal-time
    python benchmark/run.py problems/roadway.yaml --resume --out runs/roadway --runs 10
    python benchmark/run.py problems/roadway-family.yaml          # the family benchmark

The same command is installed as ``asdtrrt bench`` (:mod:`asdtrrt_ompl.cli.bench`, which
documents every option); this front end only makes the default output directory this
repository's ``results/<problem>/`` whatever the current directory.
"""

from pathlib import Path

from asdtrrt_ompl.cli.bench import entry_point

ROOT = Path(__file__).resolve().parent.parent

if __name__ == "__main__":
    entry_point(prog="run.py", default_root=ROOT)
