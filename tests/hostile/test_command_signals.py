"""Ctrl-C and SIGTERM at a stage of every command: one line, exit 128 + N, no staging
directory or partial file left.  The signal is real (sent to this process from inside the
stage), so the handlers are the ones a user's Ctrl-C meets.
"""

from __future__ import annotations

import io
import os
import signal
from contextlib import redirect_stderr, redirect_stdout

import pytest

from asdtrrt_ompl.cli.main import main


def _signalling(original, signum):
    def stage(*args, **kwargs):
        os.kill(os.getpid(), signum)  # the handler raises here, inside the stage
        return original(*args, **kwargs)
    return stage


#: command -> (argv after the command, module, function of a stage inside it)
STAGES = {
    "export": (["--out", "{out}"], "asdtrrt_ompl.model.urdf", "export_pipe_urdf"),
    "workspace": (["--samples", "200", "--out", "{out}"], "asdtrrt_ompl.outputs.workspace_plot",
                  "plot_workspace"),
    "check": ([], "asdtrrt_ompl.collision.world", "build_world"),
}


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM])
@pytest.mark.parametrize("command", sorted(STAGES))
def test_a_signal_inside_a_command_is_one_line_and_leaves_nothing(tmp_path, monkeypatch,
                                                                  command, signum,
                                                                  roadway_path):
    import importlib

    argv, module, name = STAGES[command]
    target = importlib.import_module(module)
    monkeypatch.setattr(target, name, _signalling(getattr(target, name), signum))
    out = tmp_path / "out"
    err = io.StringIO()
    before = signal.getsignal(signal.SIGTERM)
    with redirect_stdout(io.StringIO()), redirect_stderr(err):
        code = main([command, str(roadway_path), *[a.format(out=out) for a in argv]])
    assert signal.getsignal(signal.SIGTERM) == before  # handlers restored
    lines = err.getvalue().strip().splitlines()
    assert code == 128 + signum
    assert lines[-1] == f"asdtrrt {command}: stopped by {signal.Signals(signum).name}", lines
    assert not any("Traceback" in line for line in lines)
    assert not out.exists() or not any(out.iterdir())
    assert sorted(p.name for p in tmp_path.iterdir()) in ([], ["out"])  # no staging beside
