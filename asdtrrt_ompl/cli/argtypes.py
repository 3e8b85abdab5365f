"""Argument types of the command line: each refuses a bad value with argparse's one line.

``argparse`` turns the :class:`argparse.ArgumentTypeError` raised here into
``asdtrrt plan: error: argument --time: must be a positive finite number, got 'nan'`` and
exit status 2, before any file is read.
"""

from __future__ import annotations

import argparse
import math

#: Largest seed (seeds are 32-bit, as most generators take them).
MAX_SEED = 2**32 - 1
#: Longest planning time per segment [s] (about 11 days).
MAX_SECONDS = 1e6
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


def seed(text: str) -> int:
    """A seed in 0 .. :data:`MAX_SEED`."""
    value = _whole(text)
    if not 0 <= value <= MAX_SEED:
        raise argparse.ArgumentTypeError(f"must be in 0..{MAX_SEED}, got {value}")
    return value


def seconds(text: str) -> float:
    """A positive, finite time [s] of at most :data:`MAX_SECONDS`."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number of seconds, got {text[:30]!r}"
                                         ) from None
    if not (math.isfinite(value) and 0 < value <= MAX_SECONDS):
        raise argparse.ArgumentTypeError(f"must be a positive finite number of seconds of at "
                                         f"most {MAX_SECONDS:g}, got {text[:30]!r}")
    return value


def samples(text: str) -> int:
    """A sample count in 1 .. :data:`MAX_SAMPLES`."""
    value = _whole(text)
    if not 1 <= value <= MAX_SAMPLES:
        raise argparse.ArgumentTypeError(f"must be in 1..{MAX_SAMPLES}, got {value}")
    return value


# -- the benchmark's options (asdtrrt bench, benchmark/run.py) ------------------------------
def positive_int(text: str) -> int:
    """A whole number of at least 1 (runs, jobs)."""
    value = _int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, got {value}")
    return value


def nonnegative_int(text: str) -> int:
    """A whole number of at least 0 (the campaign seed)."""
    value = _int(text)
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be >= 0, got {value}")
    return value


def positive_float(text: str) -> float:
    """A positive, finite number (a time limit per run [s])."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not value > 0 or value != value or value == float("inf"):
        raise argparse.ArgumentTypeError(f"must be a positive finite number, got {text}")
    return value

__all__ = ["MAX_SAMPLES", "MAX_SECONDS", "MAX_SEED", "nonnegative_int", "positive_float",
           "positive_int", "samples", "seconds", "seed"]
