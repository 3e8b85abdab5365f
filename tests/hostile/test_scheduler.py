"""``bench --scheduler``: a bad address is one line before any work, and every wait on a
scheduler is bounded and ends at a stop request (SIGINT/SIGTERM): a port that accepts and
never answers, a scheduler without workers.

The waits are tested with a local socket that accepts and never answers (a thread here)
and, where ``distributed`` is installed, a real scheduler with no worker; the timeouts are
injected, so the tests take a second or so.
"""

from __future__ import annotations

import signal
import socket
import subprocess
import sys
import threading
import time
from dataclasses import dataclass
from pathlib import Path

import pytest

from asdtrrt_ompl.bench.dask_scheduler import connect, scheduler_address, wait_for_workers
from asdtrrt_ompl.errors import CommandError, UsageError

ROOT = Path(__file__).resolve().parents[2]
BAD = ["tcp://[::1", "inproc://x", "tls://127.0.0.1:1", "tcp://127.0.0.1", "tcp://:8786",
       "tcp://host:99999", "tcp://host:port", "127.0.0.1:8786", "tcp://h:1/path", "ws://h:1"]
#: An upper bound only (a loaded machine is slow, never fast): far below distributed's own
#: minutes of retries, far above the injected timeouts.
PATIENT = 20.0


@pytest.mark.parametrize("address", BAD)
def test_a_bad_address_is_one_line(address):
    with pytest.raises(UsageError) as err:
        scheduler_address(address)
    assert "\n" not in str(err.value) and "expected an address like tcp://host:8786" in \
        str(err.value)


@pytest.mark.parametrize("address", ["tcp://127.0.0.1:8786", "tcp://[::1]:8786",
                                     "tcp://scheduler.example:1"])
def test_a_good_address_passes(address):
    assert scheduler_address(address) == address


@pytest.mark.parametrize("address", BAD[:4])
def test_bench_refuses_a_bad_address_before_any_work(tmp_path, address):
    out = tmp_path / "o"
    done = subprocess.run([sys.executable, "-m", "asdtrrt_ompl", "bench",
                           str(ROOT / "problems" / "plane2d.yaml"), "--scheduler", address,
                           "--out", str(out)], cwd=ROOT, capture_output=True, text=True,
                          timeout=120)
    assert done.returncode == 2, done.stderr[-2000:]
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and "--scheduler" in lines[0] and "Traceback" not in done.stderr
    assert not out.exists()


@pytest.fixture
def silent_port():
    """A port that accepts connections and never answers."""
    server = socket.socket()
    server.bind(("127.0.0.1", 0))
    server.listen(8)
    held: list[socket.socket] = []
    closing = threading.Event()
    accepted = threading.Event()  # a client is waiting for an answer

    def accept() -> None:
        while not closing.is_set():
            try:
                conn, _ = server.accept()
            except OSError:
                return
            held.append(conn)
            accepted.set()

    thread = threading.Thread(target=accept, daemon=True)
    thread.start()
    yield SilentPort(f"tcp://127.0.0.1:{server.getsockname()[1]}", accepted)
    closing.set()
    server.close()
    for conn in held:
        conn.close()


@dataclass(frozen=True)
class SilentPort:
    address: str
    accepted: threading.Event


class _WaitsForAnswer:
    """Stands in for ``distributed.Client``: connects, then waits for the handshake."""

    def __init__(self, address: str, timeout: str):
        host, port = address.removeprefix("tcp://").rsplit(":", 1)
        self.sock = socket.create_connection((host, int(port)))
        self.sock.recv(1)  # never answered

    def close(self) -> None:
        self.sock.close()


def test_a_port_that_never_answers_costs_the_timeout_only(silent_port):
    t0 = time.monotonic()
    with pytest.raises(CommandError, match=r"cannot reach the scheduler within 0\.3 s"):
        connect(silent_port.address, timeout=0.3, client_class=_WaitsForAnswer)
    assert time.monotonic() - t0 < PATIENT


def test_a_stop_request_ends_the_wait_for_a_silent_port(silent_port):
    asked = threading.Event()
    threading.Timer(0.2, asked.set).start()
    with pytest.raises(KeyboardInterrupt):  # the command's stop path (exit 128 + signal)
        connect(silent_port.address, timeout=3600.0, should_stop=asked.is_set,
                client_class=_WaitsForAnswer)


def test_a_client_that_fails_at_once_is_one_line():
    class Refused:
        def __init__(self, address, timeout):
            raise OSError("Timed out trying to connect to tcp://127.0.0.1:1 after 0.3 s")

    with pytest.raises(CommandError, match=r"^--scheduler tcp://127\.0\.0\.1:1: cannot reach"):
        connect("tcp://127.0.0.1:1", timeout=0.3, client_class=Refused)


def test_a_scheduler_without_workers_is_waited_for_a_bounded_time():
    with pytest.raises(CommandError, match=r"has no worker, and none joined within 0\.3 s"):
        wait_for_workers(object(), "tcp://h:1", timeout=0.3, count=lambda client: 0)
    joined = iter([0, 0, 2])
    assert wait_for_workers(object(), "tcp://h:1", timeout=PATIENT,
                            count=lambda client: next(joined)) == 2


def test_a_stop_request_ends_the_wait_for_workers():
    asked = threading.Event()
    threading.Timer(0.2, asked.set).start()
    with pytest.raises(KeyboardInterrupt):
        wait_for_workers(object(), "tcp://h:1", timeout=3600.0, should_stop=asked.is_set,
                         count=lambda client: 0)


def test_a_scheduler_that_stops_answering_while_counting_is_one_line():
    def hangs(client):
        threading.Event().wait()

    with pytest.raises(CommandError, match="stopped answering"):
        wait_for_workers(object(), "tcp://h:1", timeout=3600.0, count=hangs,
                         answer_timeout=0.3)


def test_a_real_scheduler_with_no_worker_and_a_real_silent_port(silent_port):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=0, processes=True, dashboard_address=None
                                  ) as cluster:
        with connect(cluster.scheduler_address, timeout=10.0) as client:
            with pytest.raises(CommandError, match="has no worker"):
                wait_for_workers(client, cluster.scheduler_address, timeout=0.5)
    t0 = time.monotonic()
    with pytest.raises(CommandError, match=r"within 0\.5 s"):
        connect(silent_port.address, timeout=0.5)
    assert time.monotonic() - t0 < PATIENT


def test_sigterm_stops_bench_waiting_for_a_silent_scheduler(tmp_path, silent_port):
    pytest.importorskip("distributed")
    out = tmp_path / "o"
    proc = subprocess.Popen([sys.executable, "-m", "asdtrrt_ompl", "bench",
                             str(ROOT / "problems" / "plane2d.yaml"), "--planners",
                             "RRTConnect", "--scheduler", silent_port.address, "--out",
                             str(out)], cwd=ROOT, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    try:
        assert silent_port.accepted.wait(PATIENT * 6), "bench never reached the scheduler"
        proc.send_signal(signal.SIGTERM)  # while it waits for the scheduler's answer
        _, err = proc.communicate(timeout=PATIENT)
    finally:
        proc.kill()
    assert proc.returncode == 128 + signal.SIGTERM, err[-2000:]
    assert "Traceback" not in err and "within" not in err
    assert not out.exists()
