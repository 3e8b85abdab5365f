"""The Dask scheduler of ``bench --scheduler``: its address, and every wait on it bounded.

* :func:`scheduler_address` checks the address at the edge: ``tcp://host:port`` (the only
  scheme the campaign supports: its tasks need nothing of TLS or in-process clusters), a
  host and a port in 1..65535;
* :func:`connect` makes the ``distributed.Client`` in a thread of its own and waits for it
  at most ``timeout`` seconds in short slices, so that a port that accepts and never
  answers costs that long, not the minutes of ``distributed``'s own retries, and a stop
  request (SIGINT/SIGTERM) ends the wait at once;
* :func:`wait_for_workers` waits, the same way, until the scheduler has a worker: a
  scheduler without workers would hold the campaign for ever.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable
from urllib.parse import urlsplit

from asdtrrt_ompl.errors import CommandError, UsageError

#: Seconds to wait for a Dask scheduler before giving up.
CONNECT_TIMEOUT = 5.0
#: Seconds to wait for the scheduler's first worker before giving up.
WORKER_TIMEOUT = 30.0
#: Seconds between two looks at a stop request while waiting.
POLL = 0.1


def scheduler_address(text: str) -> str:
    """``text`` if it is a ``tcp://host:port`` address, else :class:`UsageError` in one line.

    Raises
    ------
    UsageError
        ``--scheduler '<text>': <why>; expected an address like tcp://host:8786``.
    """
    shown = repr(text[:80])

    def bad(why: str) -> UsageError:
        return UsageError(f"--scheduler {shown}: {why}; expected an address like "
                          "tcp://host:8786")

    if "://" not in text:
        raise bad("no scheme")
    scheme = text.split("://", 1)[0]
    if scheme != "tcp":
        raise bad(f"the scheme {scheme[:20]!r} is not supported (only tcp)")
    try:
        parts = urlsplit(text)
        port = parts.port
    except ValueError as exc:  # "tcp://[::1", "tcp://h:99999", "tcp://h:x"
        raise bad(str(exc).splitlines()[0][:80] if str(exc) else "unreadable") from None
    if not parts.hostname:
        raise bad("no host")
    if port is None:
        raise bad("no port")
    if not 1 <= port <= 65535:
        raise bad(f"port {port} is not in 1..65535")
    if parts.path not in ("", "/") or parts.query or parts.fragment or parts.username:
        raise bad("more than host and port")
    return text


def _wait(what: Callable[[], object], timeout: float, should_stop: Callable[[], bool],
          describe: str) -> object:
    """``what()`` run in a daemon thread, waited for at most ``timeout`` seconds.

    A stop request raises :class:`KeyboardInterrupt` (the command's stop path); the
    thread is left behind (a daemon: it dies with the process).  ``what``'s exception is
    raised here; the timeout raises :class:`TimeoutError` naming ``describe``.
    """
    box: dict[str, object] = {}
    done = threading.Event()

    def target() -> None:
        try:
            box["value"] = what()
        except BaseException as exc:  # noqa: BLE001 - handed to the waiting thread
            box["error"] = exc
        finally:
            done.set()

    threading.Thread(target=target, daemon=True, name="asdtrrt-dask-wait").start()
    end = time.monotonic() + timeout
    while not done.wait(min(POLL, max(0.0, end - time.monotonic()))):
        if should_stop():
            raise KeyboardInterrupt
        if time.monotonic() >= end:
            raise TimeoutError(describe)
    if "error" in box:
        raise box["error"]  # type: ignore[misc]
    return box["value"]


def _client_class():
    try:
        from distributed import Client
    except ImportError:
        raise UsageError("--scheduler needs the 'distributed' package "
                         "(pip install 'asdtrrt-ompl[dask]')") from None
    return Client


def connect(address: str, timeout: float = CONNECT_TIMEOUT,
            should_stop: Callable[[], bool] = lambda: False, client_class=None):
    """A ``distributed.Client`` of ``address`` (checked by :func:`scheduler_address`),
    or one line saying why not, within ``timeout`` seconds.

    ``client_class`` stands in for ``distributed.Client`` (tests).

    Raises
    ------
    UsageError
        A bad address, or ``distributed`` is not installed.
    CommandError
        The scheduler did not answer within ``timeout`` seconds.
    KeyboardInterrupt
        ``should_stop()`` became true while waiting.
    """
    scheduler_address(address)
    client_class = client_class or _client_class()
    try:
        return _wait(lambda: client_class(address, timeout=f"{timeout}s"), timeout,
                     should_stop, "no answer")
    except (OSError, TimeoutError) as exc:
        text = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise CommandError(f"--scheduler {address}: cannot reach the scheduler within "
                           f"{timeout:g} s ({text[:120]})") from None


def worker_count(client) -> int:
    """How many workers the client's scheduler has now (asked, not the client's cache)."""
    return len(client.nthreads())


def wait_for_workers(client, address: str, timeout: float = WORKER_TIMEOUT,
                     should_stop: Callable[[], bool] = lambda: False,
                     count: Callable[[object], int] = worker_count,
                     answer_timeout: float = CONNECT_TIMEOUT) -> int:
    """Wait until the scheduler has a worker, at most ``timeout`` seconds; its count.

    Each question to the scheduler (``count(client)``) waits at most ``answer_timeout``.

    Raises
    ------
    CommandError
        No worker joined within ``timeout`` seconds (or the scheduler stopped answering).
    KeyboardInterrupt
        ``should_stop()`` became true while waiting.
    """
    end = time.monotonic() + timeout
    while True:
        try:
            n = _wait(lambda: count(client), answer_timeout, should_stop,
                      f"no answer within {answer_timeout:g} s")
        except (OSError, TimeoutError) as exc:
            raise CommandError(f"--scheduler {address}: the scheduler stopped answering "
                               f"({str(exc).splitlines()[0][:120] if str(exc) else 'no answer'})"
                               ) from None
        if n:
            return int(n)
        if time.monotonic() >= end:
            raise CommandError(f"--scheduler {address}: the scheduler has no worker, and none "
                               f"joined within {timeout:g} s")
        if should_stop():
            raise KeyboardInterrupt
        time.sleep(POLL)


__all__ = ["CONNECT_TIMEOUT", "POLL", "WORKER_TIMEOUT", "connect", "scheduler_address",
           "wait_for_workers", "worker_count"]
