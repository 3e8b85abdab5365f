"""Write a shard's OMPL benchmark log from plain records, through OMPL's own writer.

The supervising process (:mod:`asdtrrt_ompl.bench.supervisor`) holds the records its worker
processes send and rewrites the shard's log after every run, so the log survives a worker
that dies.  OMPL's writer needs a ``SimpleSetup`` only to exist: everything it writes comes
from the recorded experiment data filled in here, so a one-dimensional stand-in setup
serves, and the supervisor never builds the experiment itself.

OMPL's writer prints a run's properties as the union over the planner's runs (a missing
value is empty) but a progress sample's values in its keys' sorted order without gaps, so
progress names are sorted and every sample gets every key (``nan`` where unknown).
"""

from __future__ import annotations

import datetime
import os
import socket
import tempfile
import threading
from dataclasses import dataclass

import ompl.base as ob
import ompl.geometric as og
import ompl.tools as ot
import ompl.util as ou

from asdtrrt_ompl.bench.records import PlannerRecord, log_value
from asdtrrt_ompl.files import TMP_PREFIX, make_public_file, write_error

#: Memory limit per run recorded in the log [MB] (OMPL's Request field; not enforced).
MAX_MEM_MB = 4096.0


@dataclass(frozen=True)
class LogHeader:
    """The experiment-level fields OMPL fills in during ``benchmark()``."""

    host: str
    cpu_info: str
    setup_info: str
    start_time: datetime.datetime

    @classmethod
    def from_benchmark(cls, bench: ot.Benchmark) -> LogHeader:
        data = bench.getRecordedExperimentData()
        return cls(data.host, data.cpuInfo, data.setupInfo, data.startTime)

    @classmethod
    def fallback(cls) -> LogHeader:
        """For a shard none of whose runs OMPL finished recording."""
        return cls(socket.gethostname(), "", "(no run finished: nothing recorded the setup)\n",
                   datetime.datetime.now())


_STANDIN: list = []
_LOG_LEVEL = threading.Lock()


def _standin_setup() -> og.SimpleSetup:
    if not _STANDIN:
        space = ob.RealVectorStateSpace(1)
        bounds = ob.RealVectorBounds(1)
        bounds.setLow(0.0)
        bounds.setHigh(1.0)
        space.setBounds(bounds)
        _STANDIN.append(og.SimpleSetup(space))
    return _STANDIN[0]


def _lines(text: str) -> str:
    """``text`` ending with a newline (when not empty)."""
    return text if not text or text.endswith("\n") else text + "\n"


def _runprops(d: dict[str, str]) -> ot.RunProperties:
    rp = ot.RunProperties()
    for k, v in d.items():
        rp[k] = v
    return rp


def _progress(record: PlannerRecord) -> list[list[dict[str, str]]]:
    names = record.progress_names
    series = record.progress + [[]] * (len(record.runs) - len(record.progress))
    return [[{n: sample.get(n, "nan") for n in names} for sample in run] for run in series]


def write_log(path: str, name: str, header: LogHeader, records: list[PlannerRecord],
              limits: list[float], global_seed: int, duration: float) -> None:
    """Write the OMPL log of ``records`` (one per planner, in order) to ``path`` atomically.

    ``limits`` are the planners' time limits (recorded per planner as ``time limit``; the
    log's own limit is the largest).  Planners without runs are left out.
    """
    writer = ot.Benchmark(_standin_setup(), name)
    data = writer.getRecordedExperimentData()
    data.host, data.cpuInfo = header.host, header.cpu_info
    # OMPL's reader takes a multi-line value's end only at a line's start.
    data.setupInfo, data.startTime = _lines(header.setup_info), header.start_time
    data.cpuInfo = _lines(header.cpu_info)
    data.name = name
    data.seed = int(global_seed)
    data.maxTime = max(limits) if limits else 0.0
    data.maxMem = MAX_MEM_MB
    data.totalDuration = float(duration)
    data.runCount = max((len(r.runs) for r in records), default=0)
    planners = []
    for record, limit in zip(records, limits, strict=True):
        if not record.runs:
            continue
        pe = ot.PlannerExperiment()
        pe.name = record.name
        pe.common = _runprops({**record.common, "time limit": log_value(float(limit))})
        pe.runs = [_runprops(r) for r in record.runs]
        if record.progress_names and any(record.progress):
            pe.progressPropertyNames = list(record.progress_names)
            pe.runsProgressData = _progress(record)
        planners.append(pe)
    data.planners = planners
    # A fresh temporary name (mkstemp: exclusive, unpredictable), never a fixed one that a
    # planted symlink could point elsewhere: OMPL's writer follows links.
    directory = os.path.dirname(os.path.abspath(path))
    tmp = None
    try:
        os.makedirs(directory, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=TMP_PREFIX, suffix=".tmp", dir=directory)
        os.close(fd)
        with _LOG_LEVEL:  # shards write from several threads; the level is process-wide
            level = ou.getLogLevel()
            ou.setLogLevel(ou.LogLevel.LOG_WARN)  # the writer announces every save
            try:
                saved = writer.saveResultsToFile(tmp)
            finally:
                ou.setLogLevel(level)
        if saved is False:
            raise OSError(0, "OMPL could not write the log", path)
        make_public_file(tmp)
        os.replace(tmp, path)
        tmp = None
    except OSError as exc:
        raise write_error(path, exc) from None
    finally:
        if tmp is not None and os.path.lexists(tmp):
            os.unlink(tmp)


__all__ = ["MAX_MEM_MB", "LogHeader", "write_log"]
