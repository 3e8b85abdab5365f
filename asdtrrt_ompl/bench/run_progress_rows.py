"""Progress rows of a run for which OMPL records none (Python planners, planners behind a
wrapper): what Planner Arena's Progress tab draws.

OMPL samples a planner's declared progress properties on a thread every
``timeBetweenUpdates``; a Python planner cannot declare any (``docs/ompl-2.0.1-notes.md``),
and with the 0.05-0.5 s interval the paper's time limits imply, a run of a fraction of a
second got 1-4 rows, too few for Planner Arena's loess fit (span 0.1 over every run of a
planner: it fails with ``svddc failed``, and with very few rows the process crashed).

:class:`ProgressRecorder` samples the validator's counters densely whatever the run's length:

* a sample is taken at each of the first :data:`EAGER_ROWS` validator calls (full check
  or cheap cheap check), then at the first call after the current spacing has passed since
  the last sample, and by a thread at that spacing while
  the planner runs Python code (so a stretch without validator calls is covered; the
  thread wakes at most every :data:`THREAD_SPACING`, so it costs the planner little);
* the spacing starts at :data:`FIRST_SPACING` and doubles (every other sample dropped)
  only when more than :data:`MAX_SAMPLES` are held, so a run of a few milliseconds still
  gets a sample per quarter millisecond;
* every planner gets these rows; a stock optimizing planner that runs to its time limit
  (``--equal-time``) keeps OMPL's own rows too (:func:`with_native`), while in a
  first-solution run OMPL's rows are dropped (sampled every ``timeBetweenUpdates``, a run of
  milliseconds has none or one, and ``best cost`` is infinite until the run's end);
* after the run, the samples taken before its end (OMPL's recorded ``time``; the validator
  is also called after the solve, when OMPL checks the solution) are thinned to at most
  ``2 x`` :data:`TARGET_ROWS`, evenly over the run (:func:`thin`), and their mean spacing is
  recorded in the run as ``progress interval REAL``.

Rows carry ``time``, ``validator motion checks`` and ``validator valid motions`` (each row
every key: OMPL's log writer needs it), one per sample; there is no row at time 0 (every
run's would tie there, and with few rows per run the tie makes the fit singular).  A run
makes at least 5 rows once its planner has called the validator 5 times.  Neither
the best cost (a first-solution run has one only at its end: the ``solution length``
column) nor the iterations (known from the planner's counters only after the run: the
``iterations`` column) are progress rows: a property with one value per run cannot be
fitted.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable

#: First spacing of the samples [s].
FIRST_SPACING = 0.00025
#: Validator calls sampled whatever the spacing (a run of a millisecond still gets rows).
EAGER_ROWS = 10
#: A run's rows: at most twice this many, spread evenly over the run.
TARGET_ROWS = 40
#: Samples held during a run before the spacing doubles (memory bound of a long run).
MAX_SAMPLES = 4096
#: Shortest wait of the sampling thread [s]: each wake takes the interpreter lock from the
#: planner, so the thread only covers stretches without validator calls.
THREAD_SPACING = 0.01
#: The progress properties of our rows (sorted: OMPL's writer prints values in that order).
PROGRESS_NAMES = ["time REAL", "validator motion checks INTEGER",
                  "validator valid motions INTEGER"]


class ProgressRecorder:
    """Samples ``(time, motion checks, valid motions)`` of a counting validator during a
    solve (see the module docstring).

    ``counter`` has ``calls``, ``valid`` and ``armed`` (the runner's counting validator);
    without one, only the run's end is recorded.  :meth:`tick` is what the validator calls
    after each check; :meth:`start` and :meth:`stop` bracket the solve.  ``clock`` gives
    seconds (``time.perf_counter``, the clock OMPL's run times are compared with; a test
    passes its own).
    """

    def __init__(self, counter=None, clock: Callable[[], float] = time.perf_counter):
        self.counter = counter
        self.clock = clock
        self.samples: list[tuple[float, int, int]] = []
        self.spacing = FIRST_SPACING
        self.t0 = 0.0
        self._next = 0.0
        self._lock = threading.Lock()
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self._running = False

    def start(self) -> None:
        self.samples = []
        self.spacing, self._next = FIRST_SPACING, FIRST_SPACING
        self._stop.clear()
        if self.counter is not None:
            self._thread = threading.Thread(target=self._loop, daemon=True)
            self._thread.start()
            self.counter.armed = True
        # After the thread has started (that takes milliseconds): OMPL starts the run's clock
        # when this pre-run event returns.
        self.t0 = self.clock()
        self._running = self.counter is not None

    def tick(self) -> None:
        """Take a sample if the spacing has passed since the last one (cheap otherwise)."""
        if not self._running:
            return
        t = self.clock() - self.t0
        if t < self._next and len(self.samples) >= EAGER_ROWS:
            return
        with self._lock:
            if not self._running or (t < self._next and len(self.samples) >= EAGER_ROWS):
                return
            c = self.counter
            self.samples.append((t, c.calls, c.valid))
            if len(self.samples) > MAX_SAMPLES:
                self.samples = self.samples[1::2]
                self.spacing *= 2.0
            self._next = t + self.spacing

    def _loop(self) -> None:
        while not self._stop.wait(max(self.spacing, THREAD_SPACING)):
            self.tick()

    def stop(self) -> None:
        with self._lock:
            self._running = False
        if self.counter is not None:
            self.counter.armed = False
        self._stop.set()
        if self._thread is not None:
            self._thread.join()
            self._thread = None

    def rows(self, end: float) -> tuple[list[str], list[dict[str, str]], float]:
        """``(property names, rows, mean spacing [s])`` for a run that ended at ``end`` s.

        Only samples before the end count (the validator's calls after it are OMPL's check
        of the solution, not the planner's work), so the rows' counts are the planner's own.
        """
        from asdtrrt_ompl.bench.records import log_value

        if self.counter is None:
            return (["time REAL"], [{"time REAL": log_value(end)}] if end > 0.0 else [],
                    float("nan"))
        kept = thin([s for s in self.samples if 0.0 < s[0] < end], 2 * TARGET_ROWS)
        rows = [{"time REAL": log_value(t), "validator motion checks INTEGER": str(calls),
                 "validator valid motions INTEGER": str(valid)} for t, calls, valid in kept]
        return list(PROGRESS_NAMES), rows, spacing_of([t for t, _, _ in kept])


def thin(items: list, most: int) -> list:
    """At most ``most`` of ``items`` (sorted by time), evenly spread, first and last kept."""
    n = len(items)
    if n <= most:
        return list(items)
    picks = sorted({round(k * (n - 1) / (most - 1)) for k in range(most)})
    return [items[i] for i in picks]


def spacing_of(times: list[float]) -> float:
    """Mean spacing [s] of sample times (nan for fewer than two)."""
    return (times[-1] - times[0]) / (len(times) - 1) if len(times) > 1 else float("nan")


def with_native(native_names: list[str], native_rows: list[dict], names: list[str],
                rows: list[dict]) -> tuple[list[str], list[dict]]:
    """Our rows and OMPL's own (a stock optimizing planner's ``best cost``, ``iterations``,
    sampled every ``timeBetweenUpdates`` until the time limit) in one list: OMPL's thinned
    like ours (:func:`thin`), each row holding every property (``nan`` where its source has
    none, an empty value in the database), sorted by time."""
    union = sorted(set(native_names) | set(names))
    out = []
    for row in [*rows, *thin(native_rows, 2 * TARGET_ROWS)]:
        out.append({k: row.get(k, "nan") for k in union})

    def when(r):
        try:
            return float(r["time REAL"])
        except ValueError:
            return float("inf")

    return union, sorted(out, key=when)


__all__ = ["EAGER_ROWS", "FIRST_SPACING", "MAX_SAMPLES", "PROGRESS_NAMES", "TARGET_ROWS",
           "THREAD_SPACING", "ProgressRecorder", "spacing_of", "thin", "with_native"]
