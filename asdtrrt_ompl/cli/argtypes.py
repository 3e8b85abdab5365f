"""Argument types of the command line: each refuses a bad value with argparse's one line.

``argparse`` turns the :class:`argparse.ArgumentTypeError` raised here into
``asdtrrt plan: error: argument --time: must be a positive finite number, got 'nan'`` and
exit status 2, before any file is read.
"""

from __future__ import annotations

import argparse
import math
import os

from asdtrrt_ompl.problem.limits import MAX_RUNS, MAX_TIME_LIMIT, time_limit_error

#: Largest seed (seeds are 32-bit, as most generators take them).
MAX_SEED = 2**32 - 1
#: Longest time limit [s] (about 11 days): a planned segment's, a benchmark run's.
MAX_SECONDS = MAX_TIME_LIMIT
#: Most Monte Carlo samples of ``workspace``.
MAX_SAMPLES = 1_000_000


def _int(text: str) -> int:
    # int() refuses "1.5" and "1e3" as it should.
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None


def _whole(text: str) -> int:
    # The length guard keeps int() of a 5000-digit string (ValueError in Python >= 3.11)
    # and its cost out of the way.
    if len(text.strip()) > 30:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text[:30]!r}...")
    return _int(text)


def _in_range(value: int, low: int, high: int | None, allowed: str) -> int:
    """``value`` if ``low <= value`` (and ``value <= high``), else argparse's one line
    "must be ``allowed``, got ``value``"."""
    if not low <= value or (high is not None and value > high):
        raise argparse.ArgumentTypeError(f"must be {allowed}, got {value}")
    return value


def seed(text: str) -> int:
    """A seed in 0 .. :data:`MAX_SEED`."""
    return _in_range(_whole(text), 0, MAX_SEED, f"in 0..{MAX_SEED}")


def seconds(text: str) -> float:
    """A time limit [s]: positive, finite, at most :data:`MAX_SECONDS` (the rule of
    :func:`asdtrrt_ompl.problem.limits.time_limit_error`, as for problem files and the API)."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number of seconds, got {text[:30]!r}"
                                         ) from None
    why = time_limit_error(value, repr(text[:30]))
    if why is not None:
        raise argparse.ArgumentTypeError(why)
    return value


def run_count(text: str) -> int:
    """A number of runs in 1 .. :data:`MAX_RUNS` (the problem files' limit: what a campaign
    holds)."""
    value = _in_range(_whole(text), 1, None, "at least 1")
    if value > MAX_RUNS:
        raise argparse.ArgumentTypeError(f"must be at most {MAX_RUNS} (the most runs a "
                                         f"campaign holds), got {value}")
    return value


def samples(text: str) -> int:
    """A sample count in 1 .. :data:`MAX_SAMPLES`."""
    return _in_range(_whole(text), 1, MAX_SAMPLES, f"in 1..{MAX_SAMPLES}")


# -- the benchmark's options (asdtrrt bench, benchmark/run.py) ------------------------------
def positive_int(text: str) -> int:
    """A whole number of at least 1 (runs, jobs)."""
    return _in_range(_whole(text), 1, None, "at least 1")


def nonnegative_int(text: str) -> int:
    """A whole number of at least 0 (a run index)."""
    return _in_range(_whole(text), 0, None, ">= 0")


def positive_float(text: str) -> float:
    """A positive, finite number (a time limit per run [s])."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not value > 0 or value != value or value == float("inf"):
        raise argparse.ArgumentTypeError(f"must be a positive finite number, got {text[:30]}")
    return value


def nonnegative_float(text: str) -> float:
    """A finite number of at least 0 (a carried mass [kg])."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text[:30]!r}") from None
    if not (math.isfinite(value) and value >= 0):
        raise argparse.ArgumentTypeError(f"must be a finite number >= 0, got {text[:30]}")
    return value


def name_list(text: str) -> str:
    """A comma-separated list of names (``--planners``): no empty name, none twice."""
    names = [n.strip() for n in text.split(",")]
    if not any(names):
        raise argparse.ArgumentTypeError(f"expected comma-separated names, got {text[:30]!r}")
    if not all(names):
        raise argparse.ArgumentTypeError(f"an empty name in {text[:60]!r} (a stray comma?)")
    if len(set(names)) != len(names):
        raise argparse.ArgumentTypeError(f"a name given twice in {text[:60]!r}")
    return ",".join(names)


def directory(text: str) -> str:
    """An existing directory (``--planner-dir``)."""
    if not text:
        raise argparse.ArgumentTypeError("expected a directory, got ''")
    if not os.path.exists(text):
        raise argparse.ArgumentTypeError(f"{text[:80]}: no such directory")
    if not os.path.isdir(text):
        raise argparse.ArgumentTypeError(f"{text[:80]}: not a directory")
    return text


def millimetres(text: str) -> float:
    """A number of millimetres (``--clearance``); its range is checked where the value is
    used, as the problem file's is (:func:`asdtrrt_ompl.problem.safety.with_clearance`)."""
    if len(text.strip()) > 30:
        raise argparse.ArgumentTypeError(f"expected a number of mm, got {text[:30]!r}...")
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number of mm, got {text!r}") from None


__all__ = ["MAX_SAMPLES", "MAX_SECONDS", "MAX_SEED", "directory", "millimetres", "name_list",
           "nonnegative_float", "nonnegative_int", "positive_float", "positive_int",
           "run_count", "samples",
           "seconds", "seed"]
