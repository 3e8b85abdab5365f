"""An ASCII locale (``LC_ALL=C``, ``PYTHONUTF8=0``): text files are UTF-8, streams escape.

Every text file is read and written as UTF-8 whatever the locale, and the commands' stdout
and stderr escape a character their encoding cannot show instead of failing.  Run in a
subprocess, since the locale is fixed when Python starts.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PLANE2D = ROOT / "problems" / "plane2d.yaml"
ROADWAY = ROOT / "problems" / "roadway.yaml"
NAME = "plane2d-\u00e9\u2264\u4e2d"


def _ascii_env() -> dict:
    env = {k: v for k, v in os.environ.items()
           if not k.startswith(("LC_", "PYTHONIOENCODING", "PYTHONUTF8", "LANG"))}
    return dict(env, LC_ALL="C", PYTHONUTF8="0", PYTHONCOERCECLOCALE="0",
                PYTHONPATH=str(ROOT))


def _run(argv, **kwargs) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, *argv], cwd=ROOT, env=_ascii_env(),
                          capture_output=True, timeout=600, **kwargs)


def test_the_subprocess_really_has_an_ascii_locale():
    done = _run(["-c", "import locale, sys; print(locale.getpreferredencoding(False), "
                       "sys.stdout.encoding)"])
    assert done.returncode == 0
    assert "utf" not in done.stdout.decode().lower(), done.stdout


@pytest.mark.parametrize("name", [NAME, "\u00fcber-\U0001f600"])
def test_bench_writes_utf8_files_and_prints_in_an_ascii_locale(tmp_path, name):
    problem = tmp_path / "problem.yaml"
    problem.write_text(re.sub(r"(?m)^name: plane2d$", f"name: {name}",
                              PLANE2D.read_text(encoding="utf-8")), encoding="utf-8")
    out = tmp_path / "bench"
    done = _run(["-m", "asdtrrt_ompl", "bench", str(problem), "--planners", "RRTConnect",
                 "--runs", "1", "--time", "1", "--no-plots", "--out", str(out)])
    err = done.stderr.decode("utf-8", errors="replace")
    # 1: a run missing the map's targets is fine; the report is what is checked.
    assert done.returncode in (0, 1) and "(benchmark.db: 1 runs)" in err, err
    assert "Traceback" not in err and "UnicodeEncodeError" not in err
    summary = (out / "summary.md").read_text(encoding="utf-8")
    assert name in summary
    assert not [p for p in out.rglob("*") if p.name.endswith(".tmp")]


@pytest.mark.slow
def test_a_name_the_locale_cannot_show_is_escaped_on_the_console(tmp_path):
    problem = tmp_path / "problem.yaml"
    problem.write_text(re.sub(r"(?m)^name: roadway$", f"name: {NAME}",
                              ROADWAY.read_text(encoding="utf-8")), encoding="utf-8")
    done = _run(["-m", "asdtrrt_ompl", "check", str(problem)])
    out = done.stdout.decode("ascii")   # nothing but ASCII reached the console
    err = done.stderr.decode("ascii")
    assert "Traceback" not in err and "UnicodeEncodeError" not in err, err
    assert "\\xe9\\u2264\\u4e2d" in out + err
