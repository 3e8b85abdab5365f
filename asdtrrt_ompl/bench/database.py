"""OMPL logs → the benchmark database (Planner Arena's schema), and reading it back.

The database is built by OMPL's own log reader (``ompl.tools.readBenchmarkLog``).  Shards
of one experiment arrive as separate logs, which the reader stores as separate experiment
rows; :func:`merge_experiments` then folds rows of the same experiment name into one, so an
experiment is one row whatever the number of processes that ran it.  The reader also keeps
one planner-settings row per distinct settings text, and OMPL's ``projection.cellsize.*``
values are estimated by sampling in each process, so :func:`merge_planner_configs` folds the
rows of one planner that differ only there.
"""

from __future__ import annotations

import contextlib
import io
import os
import sqlite3
from collections.abc import Callable, Iterable
from pathlib import Path

import pandas as pd

from asdtrrt_ompl.bench.log_check import check_log
from asdtrrt_ompl.files import write_error
from asdtrrt_ompl.names import current_name


def build_database(db_path: str | Path, log_files: Iterable[str | Path],
                   claim: Callable[[Path], Path] | None = None) -> Path:
    """Replace ``db_path`` by the database of ``log_files`` (merged per experiment name).

    The database is built in ``<db_path>.tmp-<pid>`` and renamed into place (both paths are
    passed to ``claim`` first, when given); the temporary file is removed however the build
    ends.

    Raises
    ------
    CommandError
        A log is damaged (:func:`~asdtrrt_ompl.bench.log_check.check_log`: one line naming it).
    asdtrrt_ompl.files.OutputWriteError
        The database could not be written (``database or disk is full``); the database
        there before is kept.
    """
    import ompl.tools as ot

    db_path = Path(db_path)
    files = [str(f) for f in log_files]
    if not files:
        raise ValueError("no OMPL log files to build a database from")
    for f in files:  # OMPL's reader trusts its input: a log cut short is refused first
        check_log(f)
    tmp = Path(f"{db_path}.tmp-{os.getpid()}")
    if claim is not None:
        claim(db_path)
        claim(tmp)
    leftovers = (tmp, Path(f"{tmp}-journal"))
    for p in leftovers:  # named after this process: a leftover of ours
        p.unlink(missing_ok=True)
    try:
        # The reader prints a line per file and planner; keep the console for the progress.
        with contextlib.redirect_stdout(io.StringIO()), _logs_read_as_utf8(ot.readBenchmarkLog):
            ot.readBenchmarkLog(str(tmp), files, False)
        merge_experiments(tmp)
        merge_planner_configs(tmp)
        os.replace(tmp, db_path)
    except (OSError, sqlite3.Error) as exc:
        raise write_error(db_path, exc) from None
    finally:
        for p in leftovers:
            p.unlink(missing_ok=True)
    return db_path


@contextlib.contextmanager
def _logs_read_as_utf8(reader):
    """Make OMPL's log reader (``ompl._benchmark_statistics``) open the logs as UTF-8.

    It opens them with the locale's encoding, so under ``LC_ALL=C`` a log naming a problem
    ``plane2d-\u00e9`` fails with ``UnicodeDecodeError``; the logs are UTF-8 (OMPL writes a
    name's bytes as they are).  The module's ``open`` is shadowed while it reads.
    """
    import builtins
    import sys

    module = sys.modules.get(getattr(reader, "__module__", ""), None)
    if module is None:
        yield
        return

    def utf8_open(file, mode="r", *args, **kwargs):
        if "b" not in mode and not args and "encoding" not in kwargs:
            kwargs["encoding"] = "utf-8"
        return builtins.open(file, mode, *args, **kwargs)
    had = "open" in vars(module)
    before = vars(module).get("open")
    module.open = utf8_open
    try:
        yield
    finally:
        if had:
            module.open = before
        else:
            del module.open


def merge_experiments(db_path: str | Path) -> None:
    """Fold experiment rows that share a name into the first one (runs re-pointed)."""
    with sqlite3.connect(db_path) as conn:
        rows = conn.execute("SELECT id, name, totaltime, runcount, seed, timelimit "
                            "FROM experiments ORDER BY id").fetchall()
        groups: dict[str, list[tuple]] = {}
        for row in rows:
            groups.setdefault(row[1], []).append(row)
        for group in groups.values():
            if len(group) < 2:
                continue
            keep = group[0][0]
            others = [r[0] for r in group[1:]]
            marks = ",".join("?" * len(others))
            conn.execute(f"UPDATE runs SET experimentid=? WHERE experimentid IN ({marks})",
                         [keep, *others])
            seeds = ",".join(str(r[4]) for r in group)
            conn.execute("UPDATE experiments SET totaltime=?, runcount=?, seed=?, timelimit=? "
                         "WHERE id=?",
                         (sum(r[2] or 0.0 for r in group), sum(max(r[3] or 0, 0) for r in group),
                          seeds, max(r[5] or 0.0 for r in group), keep))
            conn.execute(f"DELETE FROM experiments WHERE id IN ({marks})", others)


#: Settings that OMPL estimates by sampling, so that every process records its own values.
_SAMPLED_SETTINGS = ("projection.cellsize",)


def _stable_settings(text: str | None) -> str:
    lines = (text or "").split("\n;")
    return "\n;".join(line for line in lines
                      if not line.strip().startswith(_SAMPLED_SETTINGS))


def merge_planner_configs(db_path: str | Path) -> None:
    """Fold planner-settings rows of one name that differ only in sampled settings, and a
    row whose settings are a part of another's only (a run that failed in its planner's
    setup, before OMPL recorded the space's parameters) into that one."""
    with sqlite3.connect(db_path) as conn:
        rows = conn.execute("SELECT id, name, settings FROM plannerConfigs ORDER BY id"
                            ).fetchall()
        groups: dict[tuple[str, str], list[int]] = {}
        for pid, name, settings in rows:
            groups.setdefault((name, _stable_settings(settings)), []).append(pid)
        lines = {key: set(key[1].split("\n;")) for key in groups}
        for key, ids in groups.items():
            fuller = [k for k in groups if k[0] == key[0] and lines[key] < lines[k]]
            if len(fuller) == 1 and not any(lines[fuller[0]] < lines[k] for k in groups
                                            if k[0] == key[0]):
                groups[fuller[0]].extend(ids)
                ids.clear()
        for ids in groups.values():
            if len(ids) < 2:
                continue
            keep, others = min(ids), [i for i in ids if i != min(ids)]
            marks = ",".join("?" * len(others))
            conn.execute("UPDATE plannerConfigs SET settings=(SELECT settings FROM "
                         "plannerConfigs WHERE id=?) WHERE id=?", (ids[0], keep))
            conn.execute(f"UPDATE runs SET plannerid=? WHERE plannerid IN ({marks})",
                         [keep, *others])
            conn.execute(f"DELETE FROM plannerConfigs WHERE id IN ({marks})", others)


def read_runs(db_path: str | Path) -> pd.DataFrame:
    """Every run with its experiment and planner names (columns as in the DB, an old
    column under its current name: :func:`asdtrrt_ompl.names.current_name`).

    Works on any OMPL benchmark database; adds ``experiment`` and ``planner`` columns.
    """
    with sqlite3.connect(db_path) as conn:
        runs = pd.read_sql_query("SELECT * FROM runs", conn).rename(columns=current_name)
        exps = pd.read_sql_query("SELECT id, name FROM experiments", conn)
        planners = pd.read_sql_query("SELECT id, name FROM plannerConfigs", conn)
    runs = runs.merge(exps.rename(columns={"id": "experimentid", "name": "experiment"}),
                      on="experimentid", how="left")
    runs = runs.merge(planners.rename(columns={"id": "plannerid", "name": "planner"}),
                      on="plannerid", how="left")
    runs["planner"] = runs["planner"].map(display_planner_name)
    return runs


def display_planner_name(name: str) -> str:
    """OMPL prefixes planner names with their kind (``geometric_RRTConnect``); drop it."""
    for prefix in ("geometric_", "control_", "multilevel_"):
        if isinstance(name, str) and name.startswith(prefix):
            return name[len(prefix):]
    return name
