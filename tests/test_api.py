"""The Python API: the README's example runs as written; the names are exported; a Replay
shows itself inline in Jupyter."""

from __future__ import annotations

import html
import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
#: A plan directory written by ``plan --seed 1`` before summary.json had each key once.
COMMITTED = ROOT / "results" / "roadway-plan" / "toppra"


def _readme_example() -> str:
    text = (ROOT / "README.md").read_text()
    section = text[text.index("## Python API"):]
    return re.search(r"```python\n(.*?)```", section, re.S).group(1)


@pytest.mark.slow
def test_the_readme_example_runs(tmp_path):
    script = tmp_path / "example.py"
    script.write_text(_readme_example())
    done = subprocess.run([sys.executable, str(script)], cwd=ROOT, capture_output=True,
                          text=True, timeout=600)
    assert done.returncode == 0, done.stderr[-3000:]
    lines = done.stdout.strip().splitlines()
    assert re.fullmatch(r"\d+\.\d\d s, TCP path \d+ mm", lines[0]), lines
    assert "'robot.srdf'" in lines[1] and "'scene.scene'" in lines[1]


def test_plan_task_gives_what_plan_writes_and_a_replay_of_it(roadway_problem, roadway_plan):
    from asdtrrt_ompl import Replay, replay
    from asdtrrt_ompl.cli.plan import problem_sha256
    from asdtrrt_ompl.outputs.summary import current_summary

    problem, plan = roadway_problem, roadway_plan    # plan_task(problem, "ASDTRRT", seed=1)
    assert plan.planner == "ASDTRRT" and plan.summary["collision_free"] is True
    assert plan.summary["problem_sha256"] == problem_sha256(problem.file)
    assert plan.duration_s == pytest.approx(plan.trajectory.duration)
    # The summary as plan writes it now, with the targets of the committed plan of this
    # seed, which was written before each key appeared once.
    assert current_summary(plan.summary) == plan.summary
    committed = json.loads((COMMITTED / "summary.json").read_text())
    assert plan.summary["targets"] == current_summary(committed)["targets"]
    times, q, attached = plan.samples(0.1)
    assert q.shape == (len(times), 6) and attached.any() and not attached.all()
    page = replay(plan)
    assert isinstance(page, Replay) and "replay-info" in page.html


def test_the_api_names_are_exported():
    import asdtrrt_ompl
    from asdtrrt_ompl import api

    for name in ("load_problem", "plan_task", "replay", "export_scene", "PlanResult",
                 "Replay"):
        assert name in asdtrrt_ompl.__all__
        assert getattr(asdtrrt_ompl, name) is getattr(api, name)


def test_a_wrong_planner_name_fails_before_any_work(monkeypatch, roadway_path):
    import asdtrrt_ompl.task.plan as task_plan
    from asdtrrt_ompl import plan_task
    from asdtrrt_ompl.errors import UnknownPlannerError

    monkeypatch.setattr(task_plan, "run_task", lambda *a, **k: pytest.fail("planned"))
    with pytest.raises(UnknownPlannerError, match="did you mean DTRRT"):
        plan_task(roadway_path, planner="DTRR")


def test_a_replay_shows_inline_and_saves_once(tmp_path):
    from asdtrrt_ompl import Replay
    from asdtrrt_ompl.errors import UsageError

    page = '<!DOCTYPE html><html><body><p class="x">a & "b"</p></body></html>'
    shown = Replay(page, "t")._repr_html_()
    assert shown.startswith("<iframe ") and 'srcdoc="' in shown
    srcdoc = re.search(r'srcdoc="([^"]*)"', shown).group(1)
    assert html.unescape(srcdoc) == page                    # the page, intact, in the frame
    path = Replay(page).save(tmp_path / "r.html")
    assert path.read_text() == page
    with pytest.raises(UsageError, match="never overwrites"):
        Replay(page).save(path)
    with pytest.raises(UsageError, match=r"\*\.html"):
        Replay(page).save(tmp_path / "r.txt")


def test_replay_of_a_plan_directory_is_the_view_commands_page(tmp_path):
    from asdtrrt_ompl import replay
    from asdtrrt_ompl.errors import UsageError

    with pytest.raises(UsageError, match="not a directory"):
        replay(tmp_path / "missing")
    with pytest.raises(UsageError, match="summary.json: not found"):
        replay(tmp_path)
    # A committed directory, its summary.json written before each key appeared once: the
    # page plan wrote then, byte for byte.
    page = replay(COMMITTED, problem=ROOT / "problems" / "roadway.yaml")
    assert page.html.encode() == (COMMITTED / "replay.html").read_bytes()
