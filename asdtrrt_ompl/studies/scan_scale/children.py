"""The scan-scale study's child processes: each command run alone and measured from outside.

Each of ``check``, ``plan`` and the load probe (:mod:`.probe`) runs as its own Python
process, so its wall time and its peak resident memory are its own: the wall time is taken
around the process, the peak RSS is the kernel's ``ru_maxrss`` of that child alone
(``os.wait4``, not the running total of every child ``RUSAGE_CHILDREN`` gives).  Output and
errors go to a log file per child; the last line of its standard error is kept as the
reason of a failure.
"""

from __future__ import annotations

import os
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

#: The longest a child may run [s] before it is stopped (a 30-million-point plan takes
#: minutes, not hours).
CHILD_TIMEOUT = 3600.0


@dataclass(frozen=True)
class ChildRun:
    """One measured child process.

    Attributes
    ----------
    argv : tuple of str
    status : int
        Exit status (negative: killed by that signal; -9 after :data:`CHILD_TIMEOUT`).
    wall_s : float
        Wall time from start to exit [s].
    peak_rss_mb : float
        Peak resident set size of the child [MiB].
    stdout, stderr : str
        Its output (also in the log files).
    """

    argv: tuple[str, ...]
    status: int
    wall_s: float
    peak_rss_mb: float
    stdout: str
    stderr: str

    @property
    def ok(self) -> bool:
        return self.status == 0

    def reason(self) -> str:
        """The last non-empty line of its standard error (or its exit status)."""
        lines = [s for s in self.stderr.splitlines() if s.strip()]
        return lines[-1].strip()[:300] if lines else f"exit status {self.status}"


def run_child(argv: list[str], log_stem: Path, env: dict | None = None,
              timeout: float = CHILD_TIMEOUT) -> ChildRun:
    """Run ``argv`` and measure it; its output in ``LOG_STEM.out`` / ``LOG_STEM.err``."""
    out_path, err_path = log_stem.with_suffix(".out"), log_stem.with_suffix(".err")
    with out_path.open("wb") as out, err_path.open("wb") as err:
        start = time.perf_counter()
        proc = subprocess.Popen(argv, stdout=out, stderr=err, stdin=subprocess.DEVNULL,
                                env=env)
        deadline = start + timeout
        while True:
            pid, status, usage = os.wait4(proc.pid, os.WNOHANG)
            if pid:
                break
            if time.perf_counter() > deadline:
                proc.kill()
                pid, status, usage = os.wait4(proc.pid, 0)
                break
            time.sleep(0.02)
        wall = time.perf_counter() - start
    proc.returncode = os.waitstatus_to_exitcode(status)   # reaped here, not by Popen
    # Linux reports ru_maxrss in KiB.
    rss_mb = usage.ru_maxrss / 1024.0
    return ChildRun(tuple(argv), proc.returncode, wall, rss_mb,
                    out_path.read_text(errors="replace"), err_path.read_text(errors="replace"))


def python_argv(*args: str) -> list[str]:
    """``python ARGS...`` with this interpreter."""
    return [sys.executable, *args]


def child_env(package_root: Path) -> dict:
    """The environment of a child: this one, with the package's root first on the path."""
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(package_root), *filter(None, [
        env.get("PYTHONPATH")])])
    return env


__all__ = ["CHILD_TIMEOUT", "ChildRun", "child_env", "python_argv", "run_child"]
