"""OMPL's own messages reach stderr as one line of ours each (``OMPL error: ...``), never
as OMPL's two lines ending in a path of its sources; ``--verbose`` still shows its Info.

Each case runs in a subprocess: OMPL writes to the process's file descriptors, which only
a fresh process's captured stderr shows whole."""

from __future__ import annotations

import subprocess
import sys
import textwrap
from pathlib import Path

from asdtrrt_ompl.ompl_bridge.ompl_log import ompl_line

ROOT = Path(__file__).resolve().parents[2]

#: A solve whose start state is invalid: OMPL warns ("Skipping invalid start state") and
#: errs ("Motion planning start tree could not be initialized!"), then says in an Info
#: line that it found nothing.
FAILING_SOLVE = textwrap.dedent("""
    def failing_solve(args=None):
        import ompl.base as ob
        import ompl.geometric as og
        from asdtrrt_ompl.ompl_bridge.convert import new_state

        space = ob.RealVectorStateSpace(2)
        bounds = ob.RealVectorBounds(2)
        bounds.setLow(0.0)
        bounds.setHigh(1.0)
        space.setBounds(bounds)
        ss = og.SimpleSetup(space)
        ss.setStateValidityChecker(lambda s: s[0] > 0.5)
        si = ss.getSpaceInformation()
        ss.setPlanner(og.RRTConnect(si))
        ss.setStartAndGoalStates(new_state(si, [0.1, 0.1]), new_state(si, [0.9, 0.9]))
        ss.solve(0.05)
        return 0
    """)


def _run(script: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", FAILING_SOLVE + textwrap.dedent(script)],
                          cwd=ROOT, capture_output=True, text=True, timeout=120)


def _ompl_lines(stderr: str) -> list[str]:
    return [line for line in stderr.splitlines() if "RRTConnect" in line
            or "solution" in line]


def test_a_command_shows_each_ompl_message_as_one_line_of_ours(tmp_path):
    done = _run(f"""
        import asdtrrt_ompl.cli.main as cli
        cli.plan_command = failing_solve
        raise SystemExit(cli.main(["plan", "problems/roadway.yaml", "--out",
                                   {str(tmp_path / "out")!r}]))
        """)
    assert done.returncode == 0, done.stderr
    assert _ompl_lines(done.stderr) == [
        "OMPL warning: RRTConnect: Skipping invalid start state (invalid state)",
        "OMPL error: RRTConnect: Motion planning start tree could not be initialized!"]
    assert "at line" not in done.stderr and "/ompl/" not in done.stderr
    assert "Error:" not in done.stderr and "Info:" not in done.stderr + done.stdout


def test_verbose_still_shows_ompls_info_lines_in_our_format(tmp_path):
    done = _run(f"""
        import asdtrrt_ompl.cli.main as cli
        cli.plan_command = failing_solve
        raise SystemExit(cli.main(["plan", "problems/roadway.yaml", "--out",
                                   {str(tmp_path / "out")!r}, "--verbose"]))
        """)
    assert done.returncode == 0, done.stderr
    lines = _ompl_lines(done.stderr)
    assert lines[-1].startswith("OMPL info: No solution found after ")
    assert "OMPL error: RRTConnect: Motion planning start tree could not be initialized!" \
        in lines
    assert "Info:" not in done.stdout + done.stderr


def test_the_benchmark_scripts_route_it_too():
    done = _run("""
        from asdtrrt_ompl.cli.harness import run_stoppable
        raise SystemExit(run_stoppable(lambda stop: failing_solve(), "script.py"))
        """)
    assert done.returncode == 0, done.stderr
    assert "OMPL error: RRTConnect: Motion planning start tree could not be initialized!" \
        in done.stderr
    assert "at line" not in done.stderr


def test_outside_a_command_ompl_writes_as_before():
    done = _run("failing_solve()\n")
    assert "at line" in done.stderr and "OMPL error:" not in done.stderr


def test_ompl_line_drops_the_source_location_and_keeps_the_level():
    assert ompl_line("Error:   RRTConnect: no tree", "info") == "OMPL error: RRTConnect: no tree"
    assert ompl_line("         at line 219 in /project/src/ompl/x.cpp", "error") is None
    assert ompl_line("", "error") is None
    assert ompl_line("  a second line of a message", "warning") == \
        "OMPL warning: a second line of a message"
