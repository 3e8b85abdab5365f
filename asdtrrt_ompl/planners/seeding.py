"""Every seed of the package: OMPL's global seed, planners' own seeds, derived seeds.

* :func:`seed_global_rng` fixes OMPL's process-wide seed (stock planners draw from it),
  once per process: only the first call here reaches OMPL, whoever makes it (the benchmark
  or the task).
* :func:`restart_global_rng` restarts OMPL's seed generator, whatever the process drew
  before: every RNG made after it (a fresh planner's, a fresh sampler's) draws the same
  seeds in a new process and in one that has planned before.  ``ompl.util.RNG.setSeed``
  after the first RNG logs "Random number generation already started" but does reseed the
  generator that seeds every later RNG; only the very first RNG of a process would take
  the seed itself, so one is made first, and every restart follows the same path.
* :func:`draw_global_seed` draws a seed from OMPL's global RNG: the default seed of a
  Python planner built without one.
* :func:`derive_seed` turns any parts (campaign seed, experiment, planner, run index,
  segment, ...) into a seed that is the same in every process and on every machine, so a
  run can be repeated on its own whatever the sharding.
"""

from __future__ import annotations

import hashlib

import ompl.util as ou

#: Seeds lie in 1 .. SEED_HIGH (OMPL's RNG takes positive 31-bit seeds).
SEED_HIGH = 2**31 - 1

_GLOBAL_SEEDED: list[int] = []


def derive_seed(*parts: object) -> int:
    """A seed in 1 … 2**31-2 from any parts (SHA-256 of their text: stable everywhere)."""
    digest = hashlib.sha256("\x1f".join(map(str, parts)).encode()).digest()
    return int.from_bytes(digest[:8], "little") % (SEED_HIGH - 1) + 1


def draw_global_seed() -> int:
    """A seed drawn from OMPL's global RNG.

    A fresh ``ou.RNG()`` takes its seed from OMPL's global seed generator, which
    :func:`seed_global_rng` fixes when called at process start.
    """
    return int(ou.RNG().uniformInt(1, SEED_HIGH))


def seed_global_rng(seed: int) -> int:
    """Fix OMPL's global seed once per process; return the seed in use."""
    if not _GLOBAL_SEEDED:
        ou.RNG.setSeed(int(seed))
        _GLOBAL_SEEDED.append(int(seed))
    return int(ou.RNG.getSeed())


def restart_global_rng(seed: int) -> None:
    """Restart OMPL's seed generator at ``seed`` (module docstring): the RNGs made after
    this call draw the same seeds whatever came before in the process.  RNGs made before
    keep their streams, so everything that draws must be made after it."""
    level = ou.getLogLevel()
    ou.setLogLevel(ou.LogLevel.LOG_NONE)  # the "already started" message is expected here
    try:
        ou.RNG()                          # the generator is past its first seed from here on
        ou.RNG.setSeed(int(seed))
    finally:
        ou.setLogLevel(level)


def check_seed(value) -> int:
    """``value`` as a planner seed; ValueError unless it is an integer in 1..SEED_HIGH."""
    if isinstance(value, bool) or int(value) != value:
        raise ValueError(f"seed must be a whole number, got {value!r}")
    value = int(value)
    if not 0 < value <= SEED_HIGH:
        raise ValueError(f"seed must be in 1..{SEED_HIGH}, got {value}")
    return value
