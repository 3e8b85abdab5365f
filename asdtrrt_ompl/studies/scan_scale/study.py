"""What the scan-scale study runs: :class:`ScanScaleStudy`, its defaults, its targets fixed
in advance, its output layout, and the study the flags of ``benchmark/scan_scale.py`` ask
for, checked."""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from asdtrrt_ompl.errors import UsageError
from asdtrrt_ompl.outputs.safe_dir import Layout
from asdtrrt_ompl.studies.scan_scale.scans import FORMATS

#: The front end named in the output directory's manifest.
PROG = "benchmark/scan_scale.py"
#: Scan sizes [points] unless others are asked for: 6 thousand to 30 million.
DEFAULT_SIZES = (6_000, 600_000, 3_000_000, 10_000_000, 30_000_000)
#: Most points a scan of the study may have.
MAX_SIZE = 100_000_000
#: The files of the study (besides ``logs/``, one log pair per child process).
FILES = ("command.txt", "scan_scale.csv", "summary.md")
LOGS = "logs"

# -- the targets, fixed before any run ----------------------------------------------------
#: ``plan`` wall after the load, at the largest scan, at most this times its wall at the
#: smallest.
PLAN_WALL_RATIO = 1.5
#: The load (the scan read and its OcTree built) at the largest scan at most this long per
#: 10 million points [s] (a scan under 10 million points: at most this long).
LOAD_S_PER_10M = 10.0
#: Peak resident memory of every ``check`` and ``plan`` process at most this [MiB] (2 GB).
RSS_LIMIT_MB = 2048.0
#: ``replay.html`` at most this [MB, 10⁶ bytes].
REPLAY_LIMIT_MB = 10.0


def layout() -> Layout:
    """Where the study writes."""
    return Layout(files=FILES, dirs=(LOGS,))


@dataclass(frozen=True)
class ScanScaleStudy:
    """What the study runs: one synthetic scan per size, each checked and planned.

    Attributes
    ----------
    problem : Path
        The roadway problem whose scene the scans are of (its ``scene.point_cloud`` is
        replaced by each scan file, at its resolution).
    sizes : tuple of int
        Points per scan, ascending.
    scan_format : str
        ``npy``, ``las`` or ``laz`` (:data:`~asdtrrt_ompl.studies.scan_scale.scans.FORMATS`).
    seed : int
        Seed of the scans and of every plan.
    keep_scans : bool
        Keep the scans and the plans' directories (a scratch directory, named at the end).
    command : str
        The command line, for ``command.txt`` and the report.
    """

    problem: Path
    sizes: tuple[int, ...] = DEFAULT_SIZES
    scan_format: str = "npy"
    seed: int = 1
    keep_scans: bool = False
    command: str = ""


def parse_sizes(text: str) -> tuple[int, ...]:
    """``--sizes``: comma-separated point counts (``6e3``, ``30000000``), ascending;
    UsageError for one that is not a whole number of points in range, or is listed twice."""
    values = []
    for part in (p.strip() for p in text.split(",")):
        try:
            value = float(part)
        except ValueError:
            raise UsageError(f"--sizes: expected comma-separated point counts, got "
                             f"{part!r}") from None
        if not (math.isfinite(value) and value == int(value) and 1 <= value <= MAX_SIZE):
            raise UsageError(f"--sizes: {part} is not a number of points (a whole number "
                             f"from 1 to {MAX_SIZE:.0e})")
        values.append(int(value))
    if len(set(values)) != len(values):
        raise UsageError(f"--sizes lists a size twice: {text}")
    return tuple(sorted(values))


def study_from_flags(problem: str, sizes: str, scan_format: str, seed: int,
                     keep_scans: bool, command: str) -> ScanScaleStudy:
    """The study the flags of ``benchmark/scan_scale.py`` ask for, every one checked
    (UsageError naming the flag)."""
    if not Path(problem).is_file():
        raise UsageError(f"--problem {problem}: file not found")
    if scan_format not in FORMATS:
        raise UsageError(f"--format {scan_format}: one of {', '.join(FORMATS)}")
    if seed < 0:
        raise UsageError(f"--seed must be at least 0, got {seed}")
    return ScanScaleStudy(problem=Path(problem), sizes=parse_sizes(sizes),
                          scan_format=scan_format, seed=seed, keep_scans=keep_scans,
                          command=command)


__all__ = ["DEFAULT_SIZES", "FILES", "LOAD_S_PER_10M", "LOGS", "MAX_SIZE", "PLAN_WALL_RATIO",
           "PROG", "REPLAY_LIMIT_MB", "RSS_LIMIT_MB", "ScanScaleStudy", "layout",
           "parse_sizes", "study_from_flags"]
