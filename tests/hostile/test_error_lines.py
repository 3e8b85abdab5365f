"""Error lines stay short whatever a hostile file puts in them: a user's text is quoted as a
bounded excerpt (:func:`asdtrrt_ompl.errors.quoted`), and every error of the package is one
line of at most :data:`~asdtrrt_ompl.errors.MAX_MESSAGE_CHARS` characters
(:func:`~asdtrrt_ompl.errors.one_line_message`; checked for every hostile test by
``conftest.py``).  A URDF with 100,000 root links once made a 789 kB line, a ``.scene``
object with a 7 MB name a 7 MB line.
"""

from __future__ import annotations

import io
from contextlib import redirect_stderr, redirect_stdout
from pathlib import Path

import pytest
import yaml

from asdtrrt_ompl.cli.main import main
from asdtrrt_ompl.errors import (
    MAX_MESSAGE_CHARS,
    QUOTED_CHARS,
    CommandError,
    KeyPoseError,
    ProblemError,
    SegmentError,
    one_line_message,
    quoted,
)

ROOT = Path(__file__).resolve().parents[2]
ROADWAY = ROOT / "problems" / "roadway.yaml"
HAND = (ROOT / "tests" / "data" / "hand_arm.urdf").read_text()

#: The short line a refusal of a hostile file must stay under here (the quoted excerpts
#: are short; only the temporary directory's path is long).
SHORT = 500


def _cli(argv) -> tuple[int, list[str]]:
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        code = main(argv)
    return code, err.getvalue().splitlines()


def test_quoted_cuts_a_long_text_and_says_how_long_it_was():
    assert quoted("drill_mast") == "'drill_mast'"
    long = "x" * 7_000_000
    shown = quoted(long)
    assert shown == f"{'x' * QUOTED_CHARS!r}... (7000000 characters)"
    assert quoted("a\nb\x1b[2J") == repr("a\nb\x1b[2J")       # escaped: one line
    assert quoted("y" * 100, 10) == f"{'y' * 10!r}... (100 characters)"
    assert quoted(12) == "'12'"


@pytest.mark.parametrize("text", [
    "line one\nline two", "a\rb", "form\x0cfeed", "next\x85line", "sep\u2028arator",
    "para\u2029graph", "nul\x00byte", "esc\x1b[31mred", "lone \ud800 surrogate",
])
def test_every_error_message_is_one_line(text):
    for exc in (ProblemError(f"f.yaml: name: {text}"), CommandError(text),
                SegmentError("home-a1", text), KeyPoseError("f.yaml", "a1", text)):
        message = str(exc)
        assert len(message.splitlines()) == 1 and message.isprintable(), repr(message)
        message.encode("utf-8")                              # writable as UTF-8


@pytest.mark.parametrize("size", [MAX_MESSAGE_CHARS + 1, 50_000, 7_000_000])
def test_an_overlong_message_keeps_its_start_and_its_end(size):
    text = "f.yaml: scene.obstacles[3].name: " + "n" * size + " is used twice"
    message = str(ProblemError(text))
    assert len(message) == MAX_MESSAGE_CHARS
    assert message.startswith("f.yaml: scene.obstacles[3].name: nnn")
    assert message.endswith("nnn is used twice") and " [...] " in message
    assert one_line_message("short") == "short"


def test_many_root_links_are_listed_as_a_few(tmp_path):
    roots = "".join(f'<link name="root_link_number_{i}"/>' for i in range(900))
    (tmp_path / "arm.urdf").write_text(HAND.replace("</robot>", roots + "</robot>"))
    code, err = _cli(["check", str(ROADWAY), "--robot-urdf", str(tmp_path / "arm.urdf")])
    assert code == 2 and len(err) == 1, err
    assert "expected one root link, found 901 ('world', 'root_link_number_0'," in err[0]
    assert err[0].endswith(", ...)") and len(err[0]) < SHORT, err[0]


def _scene_problem(tmp_path: Path, scene_text: str) -> Path:
    (tmp_path / "objects.scene").write_text(scene_text)
    data = yaml.safe_load(ROADWAY.read_text())
    data["scene"]["moveit_scene"] = "objects.scene"
    path = tmp_path / "p.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def _scene(name: str, shape: str = "box") -> str:
    return (f"s\n* {name}\n1 0 1\n0 0 0 1\n1\n{shape}\n0.1 0.1 0.1\n0 0 0\n0 0 0 1\n"
            "0 0 0 0\n0\n.\n")


@pytest.mark.parametrize(("name", "shape", "expected"), [
    ("n" * 7_000_000, "box", "object name: a name of 7000000 characters (at most 10000)"),
    ("n" * 9_000, "mesh", "(9000 characters): mesh shapes are not supported"),
    ("n" * 9_000, "torus", "(9000 characters): unknown shape type 'torus'"),
])
def test_a_long_scene_object_name_is_quoted_short(tmp_path, name, shape, expected):
    path = _scene_problem(tmp_path, _scene(name, shape))
    code, err = _cli(["check", str(path)])
    assert code == 2 and len(err) == 1 and len(err[0]) < SHORT, err[0][:600]
    assert f"{tmp_path / 'objects.scene'}: line " in err[0] and expected in err[0], err[0]


def test_a_long_value_in_a_scene_line_is_quoted_short(tmp_path):
    text = _scene("bolt").replace("0.1 0.1 0.1", "0.1 0.1 " + "9" * 3_000_000)
    code, err = _cli(["check", str(_scene_problem(tmp_path, text))])
    assert code == 2 and len(err) == 1 and len(err[0]) < SHORT, err[0][:600]
    assert "characters)" in err[0]


@pytest.mark.parametrize("where", ["link", "joint"])
def test_a_long_urdf_name_is_quoted_short(tmp_path, where):
    long = "q" * 1_000_000
    text = (HAND.replace('<link name="tcp"/>', f'<link name="tcp"/><link name="{long}"/>')
            if where == "link" else
            HAND.replace('<joint name="yaw" type="revolute">',
                         f'<joint name="{long}" type="floating">'))
    (tmp_path / "arm.urdf").write_text(text)
    code, err = _cli(["check", str(ROADWAY), "--robot-urdf", str(tmp_path / "arm.urdf")])
    assert code == 2 and len(err) == 1 and len(err[0]) < SHORT, err[0][:600]
    assert "(1000000 characters)" in err[0]


def test_the_hostile_tests_record_every_error_they_raise(every_error_is_one_bounded_line):
    """The conftest's check sees the errors raised inside the package (here by a command)."""
    code, err = _cli(["check", str(ROADWAY), "--robot-urdf", "/nonexistent/arm.urdf"])
    assert code == 2
    assert any("--robot-urdf: file not found" in m for m in every_error_is_one_bounded_line)
