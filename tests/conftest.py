"""Test-session settings shared by every test module."""

from __future__ import annotations

import os
import sys

import matplotlib

# Tests draw pictures; they never need a display.
matplotlib.use("Agg")

_EXIT_STATUS: list[int] = []


def pytest_sessionfinish(session, exitstatus):
    _EXIT_STATUS.append(int(exitstatus))


def pytest_unconfigure(config):
    # nanobind prints "leaked instances" reports for OMPL objects at interpreter exit
    # (noise, see docs/ompl-2.0.1-notes.md); leave right after pytest's own summary so that the
    # summary stays the last thing a reader (or CI) sees.  The exit status is pytest's.
    if _EXIT_STATUS:
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(_EXIT_STATUS[-1])
