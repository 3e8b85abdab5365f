"""``plan`` against a concurrent writer and signals at each of its stages.

* two runs into one new ``--out``: the second is refused at once, naming the first;
* Ctrl-C or SIGTERM while planning, retiming or writing: one line, exit 130/143, and no
  staging directory, lock or half-made directory left (a plain rerun is accepted);
* a staging directory and lock left by a killed (SIGKILL) run: ``--force`` clears them.
"""

from __future__ import annotations

import json
import signal

import pytest
from hostile_run import Command

from asdtrrt_ompl.cli.signals import Stopped
from asdtrrt_ompl.outputs.dir_lock import LOCK
from asdtrrt_ompl.outputs.safe_dir import MANIFEST, STAGING_PREFIX, Layout, OutputDir, read_manifest
from asdtrrt_ompl.outputs.staging import write_staged

PLAN = ["plan", "problems/roadway.yaml", "--time", "5"]
#: The line plan prints once --out is locked, before it plans.
STARTED = r"^plan roadway: planner"


def _leftovers(out) -> list[str]:
    if not out.exists():
        return []
    return sorted(p.name for p in out.iterdir()
                  if p.name.startswith(STAGING_PREFIX) or p.name.startswith(LOCK))


@pytest.mark.slow
def test_a_second_plan_into_the_same_out_is_refused_while_the_first_runs(tmp_path):
    out = tmp_path / "plan"
    first = Command([*PLAN, "--out", str(out)])
    try:
        first.wait_for(STARTED)
        first.signal(signal.SIGSTOP)  # frozen while holding the lock: no race in the test
        second = Command([*PLAN, "--seed", "2", "--out", str(out)])
        assert second.finish() == 2
        assert second.lines[-1].endswith(f"another process (pid {first.proc.pid}) is writing "
                                         "into it"), second.lines
        assert not any("Traceback" in line for line in second.lines)
        first.signal(signal.SIGTERM)
        first.signal(signal.SIGCONT)
        assert first.finish() == 143
        assert first.lines[-1].startswith("asdtrrt plan: stopped by SIGTERM; nothing written")
        assert not out.exists()
    finally:
        first.kill()


@pytest.mark.slow
@pytest.mark.parametrize("signum, marker", [
    (signal.SIGINT, r"^segment a2-f"),          # while planning
    (signal.SIGTERM, r"^retimed"),              # writing the outputs (pictures, replay)
])
def test_a_signal_during_plan_is_one_line_and_leaves_nothing_half_made(tmp_path, signum,
                                                                       marker):
    out = tmp_path / "plan"
    cmd = Command([*PLAN, "--out", str(out)])
    try:
        cmd.wait_for(marker)
        cmd.signal(signum)
        code = cmd.finish()
    finally:
        cmd.kill()
    if code == 0:  # it finished before the signal came: nothing to check but its outputs
        assert json.loads((out / MANIFEST).read_text())["status"] == "complete"
        return
    assert code == 128 + signum, cmd.lines
    last = cmd.lines[-1]
    assert last.startswith(f"asdtrrt plan: stopped by {signal.Signals(signum).name}"), last
    assert not any("Traceback" in line for line in cmd.lines), cmd.lines
    _assert_clean(out)


def _assert_clean(out, existed: bool = False) -> None:
    """No staging directory or lock; the directory gone (if this run made it) unless it
    holds outputs its manifest lists as a stopped run's."""
    assert _leftovers(out) == []
    if out.exists():
        manifest = read_manifest(out)
        if manifest is None:
            assert existed and not any(out.iterdir()), sorted(p.name for p in out.iterdir())
        else:
            assert manifest["status"] == "stopped" and manifest["files"], manifest


class _Boom:
    """Raise a Stopped (as the signal handler does) at the n-th call of a method."""

    def __init__(self, n: int):
        self.n = n

    def __call__(self, original):
        def wrapped(*args, **kwargs):
            self.n -= 1
            if self.n == 0:
                raise Stopped(signal.SIGTERM)
            return original(*args, **kwargs)
        return wrapped


@pytest.mark.parametrize("existed", [False, True])
@pytest.mark.parametrize("where, n", [("_write_manifest", 1), ("write", 1), ("claim", 1),
                                      ("claim", 3), ("set_status", 2)])
def test_a_signal_at_every_step_of_writing_leaves_nothing_half_made(tmp_path, monkeypatch,
                                                                    where, n, existed):
    out = tmp_path / "plan"
    if existed:
        out.mkdir()
    outputs = OutputDir(out, "asdtrrt plan", Layout(exclusive=True), "new").check().lock()
    boom = _Boom(n)

    def write(directory):
        for name in ("a.csv", "b.json", "sub/c.png", "d.html"):
            (directory / name).parent.mkdir(exist_ok=True)
            (directory / name).write_text(name)
            if where == "write" and name == "b.json":
                boom(lambda: None)()

    if where != "write":
        monkeypatch.setattr(OutputDir, where, boom(getattr(OutputDir, where)))
    with pytest.raises(Stopped):
        try:
            write_staged(outputs, write)
        finally:
            outputs.unlock()
    monkeypatch.undo()
    _assert_clean(out, existed)


@pytest.mark.slow
def test_force_clears_what_a_killed_plan_left(tmp_path):
    out = tmp_path / "plan"
    cmd = Command([*PLAN, "--out", str(out)])
    try:
        cmd.wait_for(STARTED)
        cmd.signal(signal.SIGKILL)
        cmd.finish()
    finally:
        cmd.kill()
    assert (out / LOCK).exists()  # the killed run's lock, its pid gone
    staging = out / f"{STAGING_PREFIX}{cmd.proc.pid}"
    staging.mkdir(exist_ok=True)
    (staging / "trajectory.csv").write_text("partial\n")
    plain = Command([*PLAN, "--out", str(out)])
    assert plain.finish() == 2 and "not empty" in plain.lines[-1]
    forced = Command([*PLAN, "--out", str(out), "--force"])
    assert forced.finish() == 0, forced.lines
    assert _leftovers(out) == []
    assert (out / "trajectory.csv").read_text() != "partial\n"
