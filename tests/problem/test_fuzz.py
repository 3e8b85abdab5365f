"""Fuzzing the front door: malformed problem files and flags never give a traceback.

Problem files (roadway and 2-D map) are mutated field by field (deleted, given a value of
another type or an impossible value, an unknown key added), line by line (a key written
twice, the text cut or garbled, an alias bomb, binary noise) and run in-process through
``asdtrrt_ompl.cli.main.main`` as ``check``, ``plan`` (with a short time limit) and
``workspace``; the command-line flags of the three commands are fuzzed the same way.  Every
outcome must be one line on stderr naming the file (or the flag), an exit status != 0 and a
few seconds at most; inputs that are certainly malformed must exit 2 (bad input).

Hypothesis runs derandomized (the same examples every run) with a bounded number of
examples.  :func:`test_the_harness_catches_a_loader_that_crashes` and its neighbours show
that the checks fail on the behaviour they guard against.
"""

from __future__ import annotations

import contextlib
import copy
import io
import re
import time
import traceback
from dataclasses import dataclass
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from asdtrrt_ompl.cli.main import main

ROOT = Path(__file__).resolve().parents[2]
ROADWAY = ROOT / "problems" / "roadway.yaml"
PLANE2D = ROOT / "problems" / "plane2d.yaml"
ROADWAY_DATA = yaml.safe_load(ROADWAY.read_text())
PLANE2D_DATA = yaml.safe_load(PLANE2D.read_text())

#: Upper bound on one in-process command on a malformed input [s] (the defects this guards
#: against took 30-40 s or more; a malformed file is refused in well under a second).
SECONDS = 10.0
#: Longest acceptable error line (values in messages are cut to ~80 characters).
LONGEST_LINE = 600

FUZZ = settings(derandomize=True, database=None, deadline=None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])


# -- the harness --------------------------------------------------------------------------
@dataclass(frozen=True)
class Outcome:
    """What one in-process command did."""

    code: int | None
    out: str
    err: str
    seconds: float
    crash: str | None            # the traceback of an exception that escaped main()

    def err_lines(self) -> list[str]:
        return [line for line in self.err.splitlines() if line.strip()]


def run_cli(argv: list[str]) -> Outcome:
    """Run ``main(argv)`` in-process, capturing stdout, stderr, SystemExit and any crash."""
    out, err = io.StringIO(), io.StringIO()
    crash = None
    code: int | None = None
    start = time.monotonic()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = main(argv)
        except SystemExit as exc:             # argparse's refusal
            code = exc.code if isinstance(exc.code, int) else 2
        except BaseException:                 # noqa: BLE001 - exactly what we look for
            crash = traceback.format_exc()
    return Outcome(code, out.getvalue(), err.getvalue(), time.monotonic() - start, crash)


def assert_one_line_failure(outcome: Outcome, file: Path | None, *, bad_input: bool) -> None:
    """The contract for a failed command: fast, exit != 0, one short line, no traceback.

    ``file`` is the problem file the line must name (None: not checked, e.g. for a flag
    error, whose line names the flag).  ``bad_input``: the exit status must be 2.
    """
    assert outcome.crash is None, f"an exception escaped main():\n{outcome.crash[-3000:]}"
    assert "Traceback" not in outcome.err, outcome.err[-3000:]
    assert outcome.seconds < SECONDS, f"took {outcome.seconds:.1f} s"
    assert outcome.code not in (0, None), f"exit {outcome.code}, stderr {outcome.err[:300]!r}"
    if bad_input:
        assert outcome.code == 2, f"exit {outcome.code}: {outcome.err[:300]!r}"
    lines = outcome.err_lines()
    assert lines, "nothing on stderr"
    last = lines[-1]
    assert len(last) <= LONGEST_LINE, f"an error line of {len(last)} characters"
    if outcome.code == 2 and last.startswith("asdtrrt"):   # argparse: usage lines + error
        assert re.match(r"asdtrrt( \w+)?: error: ", last), last
        return
    assert len(lines) == 1, f"{len(lines)} lines on stderr: {outcome.err[:500]!r}"
    if outcome.code == 2:
        assert last.startswith("error: "), last
        if file is not None:
            assert last.startswith(f"error: {file}: "), last
    else:
        assert last.startswith(("check failed: ", "error: ")), last


def assert_acceptable(outcome: Outcome, file: Path) -> None:
    """Any outcome but a crash: success, or a failure that keeps the contract."""
    if outcome.code == 0 and outcome.crash is None:
        assert "Traceback" not in outcome.err
        assert outcome.seconds < 3 * SECONDS, f"took {outcome.seconds:.1f} s"
        return
    assert_one_line_failure(outcome, file, bad_input=False)


# -- mutations of the parsed file ---------------------------------------------------------
def _paths(node, prefix=()):
    """Every (path, value) of a parsed YAML tree, the root excluded."""
    found = []
    items = node.items() if isinstance(node, dict) else enumerate(node) \
        if isinstance(node, list) else ()
    for key, value in items:
        path = (*prefix, key)
        found.append((path, value))
        found.extend(_paths(value, path))
    return found


ROADWAY_PATHS = _paths(ROADWAY_DATA)
PLANE2D_PATHS = _paths(PLANE2D_DATA)


def _parent(data, path):
    node = data
    for key in path[:-1]:
        node = node[key]
    return node


def _category(value) -> str:
    if isinstance(value, bool):
        return "bool"
    if isinstance(value, int | float):
        return "number"
    return {str: "str", list: "list", dict: "dict", type(None): "none"}[type(value)]


#: Values of every category; a replacement of another category than the original is a
#: certainly-malformed input (see _certainly_bad for the few fields that take None).
OTHER_VALUES = ["text", 7, 2.5, True, None, [], {}, [1, 2, 3], {"zz": 1}, "1e3", [[1, 2]]]
#: Numbers that no field accepts (non-finite, beyond every field's bound, too many digits).
IMPOSSIBLE_NUMBERS = [float("nan"), float("inf"), float("-inf"), 1e300, -1e300, 10**400]
#: Numbers that some fields accept and others refuse.
EDGE_NUMBERS = [0, -1, 1, 1e-300, 1e-9, 1e6, 1e9, 2**53 + 1, 0.5, -1e6]

#: Deleting these (any path starting with one) leaves a valid file.
ROADWAY_OPTIONAL = {("robot", "mount", "rpy"), ("scene", "obstacles"), ("scene", "point_cloud"),
                    ("scene", "grasp_pipe", "rpy"), ("task", "key_poses", "f"),
                    ("task", "carry_axis"), ("benchmark", "quick")}
PLANE2D_OPTIONAL = {("obstacles",)}
#: Fields whose value may be None.
NULLABLE = {("scene", "point_cloud")}


def _optional(path, optional) -> bool:
    if any(path[:len(p)] == p for p in optional):
        return True
    # An obstacle (or its rpy), a key pose's rpy, the point cloud's optional parts.
    p = tuple("#" if isinstance(k, int) else k for k in path)
    return p in {("scene", "obstacles", "#"), ("scene", "obstacles", "#", "rpy"),
                 ("scene", "point_cloud", "roughness"), ("scene", "point_cloud", "bulge"),
                 ("task", "key_poses", p[2] if len(p) > 2 else "", "rpy"),
                 ("obstacles", "rectangles"), ("obstacles", "circles"), ("obstacles", "points"),
                 ("obstacles", "rectangles", "#"), ("obstacles", "circles", "#"),
                 ("obstacles", "points", "xy", "#")}


@st.composite
def field_mutations(draw, base, paths, optional):
    """(mutated data, certainly_bad, description) from one change of one field."""
    data = copy.deepcopy(base)
    kind = draw(st.sampled_from(["delete", "retype", "impossible", "edge", "unknown"]))
    if kind in ("impossible", "edge"):
        paths = [(p, v) for p, v in paths if _category(v) == "number"]
    elif kind == "unknown":
        paths = [((), data)] + [(p, v) for p, v in paths if isinstance(v, dict)]
    path, value = draw(st.sampled_from(paths))
    if kind == "unknown":
        (_parent(data, path)[path[-1]] if path else data)["zz_unknown_field"] = 1
        return data, True, f"unknown key under {path}"
    parent = _parent(data, path)
    if kind == "delete":
        del parent[path[-1]]
        return data, not _optional(path, optional), f"delete {path}"
    if kind == "retype":
        new = draw(st.sampled_from([v for v in OTHER_VALUES
                                    if _category(v) != _category(value)]))
        parent[path[-1]] = new
        nullable = new is None and path in NULLABLE
        return data, not nullable, f"{path} = {new!r}"
    new = draw(st.sampled_from(IMPOSSIBLE_NUMBERS if kind == "impossible" else EDGE_NUMBERS))
    parent[path[-1]] = new
    return data, kind == "impossible", f"{path} = {new!r}"


def _dump(data) -> str:
    return yaml.safe_dump(data, sort_keys=False, width=1000)


_KEY_LINE = re.compile(r"^(\s*)[A-Za-z_]\w*:\s*[^\s#]")


@st.composite
def text_mutations(draw, source: Path):
    """(text or bytes, certainly_bad, description) from one change of the file's text."""
    text = source.read_text()
    lines = text.splitlines(keepends=True)
    kind = draw(st.sampled_from(["duplicate_key", "truncate", "insert", "noise", "bomb",
                                 "recursive", "binary", "huge_int"]))
    if kind == "duplicate_key":
        candidates = [i for i, line in enumerate(lines) if _KEY_LINE.match(line)]
        i = draw(st.sampled_from(candidates))
        return "".join(lines[:i + 1] + [lines[i]] + lines[i + 1:]), True, f"line {i + 1} twice"
    if kind == "truncate":
        cut = draw(st.integers(0, len(text) - 1))
        return text[:cut], False, f"cut at {cut}"
    if kind == "insert":
        at = draw(st.integers(0, len(text)))
        junk = draw(st.text(alphabet=st.sampled_from(list("[]{}:,-&*!|>'\"#%@` \t\n?x1")),
                            min_size=1, max_size=8))
        return text[:at] + junk + text[at:], False, f"insert {junk!r} at {at}"
    if kind == "noise":
        return draw(st.binary(min_size=0, max_size=300)), True, "random bytes"
    if kind == "bomb":
        levels = ["lol0: &l0 [x, x, x, x, x, x, x, x, x, x]"]
        levels += [f"lol{k}: &l{k} [" + ", ".join([f"*l{k - 1}"] * 10) + "]"
                   for k in range(1, 10)]
        return text + "\n".join(levels) + "\n", True, "alias bomb"
    if kind == "recursive":
        return text + "loop: &loop [1, *loop]\n", True, "recursive alias"
    if kind == "binary":
        return b"\x89PNG\r\n\x1a\n\x00" + text.encode(), True, "binary header"
    digits = draw(st.integers(31, 2000))
    candidates = [i for i, line in enumerate(lines) if re.search(r":\s*\d+\s*(#.*)?$", line)]
    i = draw(st.sampled_from(candidates))
    line = re.sub(r"(:\s*)\d+", lambda m: m[1] + "9" * digits, lines[i], count=1)
    return "".join(lines[:i] + [line] + lines[i + 1:]), True, f"{digits}-digit integer"


def _write(directory: Path, content) -> Path:
    path = directory / "fuzzed.yaml"
    if isinstance(content, bytes):
        path.write_bytes(content)
    else:
        path.write_text(content)
    return path


def _command(kind: str, path: Path, out: Path) -> list[str]:
    if kind == "plan":
        return ["plan", str(path), "--time", "0.5", "--out", str(out / "plan")]
    if kind == "workspace":
        return ["workspace", str(path), "--samples", "50", "--out", str(out / "ws")]
    return ["check", str(path)]


@pytest.fixture(scope="module")
def workdir(tmp_path_factory) -> Path:
    return tmp_path_factory.mktemp("fuzz")


def _judge(workdir: Path, content, certainly_bad: bool, command: str, what: str) -> None:
    path = _write(workdir, content)
    outcome = run_cli(_command(command if certainly_bad else "check", path, workdir))
    try:
        if certainly_bad:
            assert_one_line_failure(outcome, path, bad_input=True)
        else:
            assert_acceptable(outcome, path)
    except AssertionError as exc:
        raise AssertionError(f"{command} after {what}: {exc}") from None


COMMANDS = st.sampled_from(["check", "check", "plan", "workspace"])
PLANE2D_COMMANDS = st.sampled_from(["check", "check", "check", "plan"])


# -- the fuzz tests -----------------------------------------------------------------------
@pytest.mark.slow
@settings(FUZZ, max_examples=60)      # a valid roadway file costs a world build (1-3 s)
@given(mutation=field_mutations(ROADWAY_DATA, ROADWAY_PATHS, ROADWAY_OPTIONAL),
       command=COMMANDS)
def test_fuzzed_roadway_fields(workdir, mutation, command):
    data, bad, what = mutation
    _judge(workdir, _dump(data), bad, command, what)


@pytest.mark.slow
@settings(FUZZ, max_examples=90)
@given(mutation=field_mutations(PLANE2D_DATA, PLANE2D_PATHS, PLANE2D_OPTIONAL),
       command=PLANE2D_COMMANDS)
def test_fuzzed_plane2d_fields(workdir, mutation, command):
    data, bad, what = mutation
    _judge(workdir, _dump(data), bad, command, what)


@pytest.mark.slow
@settings(FUZZ, max_examples=60)
@given(source=st.sampled_from([ROADWAY, PLANE2D]), data=st.data(), command=COMMANDS)
def test_fuzzed_yaml_text(workdir, source, data, command):
    content, bad, what = data.draw(text_mutations(source))
    _judge(workdir, content, bad, command, what)


BAD_TIME = ["0", "-5", "nan", "inf", "-inf", "", "abc", "1e400", "1e7", "-0", "0x10", "1,5"]
BAD_SEED = ["-1", "-5", "1.5", "abc", "", "4294967296", "9" * 50, "9" * 5000, "1e3", "0x1"]
BAD_SAMPLES = ["0", "-3", "abc", "1e3", "1000001", "9" * 5000, "", "2.5"]


@st.composite
def bad_flags(draw):
    """An argv of check/plan/workspace with one bad flag (or a missing/unknown one)."""
    command = draw(st.sampled_from(["plan", "workspace", "check"]))
    problem = str(draw(st.sampled_from([ROADWAY, PLANE2D])))
    argv = [command, problem]
    if command == "plan":
        flag = draw(st.sampled_from(["--time", "--seed", "--retime", "--bogus", "no-out"]))
        values = {"--time": BAD_TIME, "--seed": BAD_SEED, "--retime": ["cubic", ""],
                  "--bogus": ["1"], "no-out": [None]}[flag]
    elif command == "workspace":
        flag = draw(st.sampled_from(["--samples", "--seed", "--bogus", "no-out"]))
        values = {"--samples": BAD_SAMPLES, "--seed": BAD_SEED, "--bogus": ["1"],
                  "no-out": [None]}[flag]
    else:
        flag = draw(st.sampled_from(["--bogus", "--time"]))
        values = ["1"]
    value = draw(st.sampled_from(values))
    if flag != "no-out":
        argv += [flag, value]
        if command != "check":
            argv += ["--out", "unused-out"]
    return argv


@settings(FUZZ, max_examples=60)
@given(argv=bad_flags())
def test_fuzzed_flags_are_refused_by_argparse(argv):
    outcome = run_cli(argv)
    assert_one_line_failure(outcome, None, bad_input=True)
    assert re.match(rf"asdtrrt( {argv[0]})?: error: ", outcome.err_lines()[-1]), outcome.err


# -- the harness can fail -----------------------------------------------------------------
def test_the_harness_catches_a_loader_that_crashes(tmp_path, monkeypatch):
    """With the old reader (``yaml.safe_load(path.read_text())``) a binary file crashes."""
    from asdtrrt_ompl.problem import fields

    binary = _write(tmp_path, b"\x89PNG\r\n\x1a\n\x00\xff\xfe")
    for module in ("asdtrrt_ompl.bench.problem_file", "asdtrrt_ompl.problem.roadway"):
        monkeypatch.setattr(f"{module}.read_yaml", _old_read_yaml(fields))
    outcome = run_cli(["check", str(binary)])
    assert outcome.crash is not None and "UnicodeDecodeError" in outcome.crash
    with pytest.raises(AssertionError, match="escaped main"):
        assert_one_line_failure(outcome, binary, bad_input=True)


def _old_read_yaml(fields):
    def read_yaml(path):
        path = Path(path)
        return fields.Fields(yaml.safe_load(path.read_text()), str(path)), path.parent
    return read_yaml


def test_the_harness_catches_a_long_or_multi_line_message(tmp_path, monkeypatch):
    """Values printed whole (``repr``, as before) make a line the harness refuses."""
    from asdtrrt_ompl.problem import fields

    monkeypatch.setattr(fields, "show", repr)
    data = copy.deepcopy(ROADWAY_DATA)
    data["name"] = list(range(400))
    path = _write(tmp_path, _dump(data))
    outcome = run_cli(["check", str(path)])
    assert outcome.code == 2
    with pytest.raises(AssertionError, match="an error line of"):
        assert_one_line_failure(outcome, path, bad_input=True)
    two = Outcome(2, "", "error: a\nerror: b\n", 0.1, None)
    with pytest.raises(AssertionError, match="2 lines"):
        assert_one_line_failure(two, None, bad_input=True)
    slow = Outcome(2, "", "error: x\n", SECONDS + 1, None)
    with pytest.raises(AssertionError, match="took"):
        assert_one_line_failure(slow, None, bad_input=True)


def test_the_harness_catches_a_malformed_file_that_is_accepted(tmp_path, monkeypatch):
    """A loader that ignores the mass/capacity rule fails the certainly-bad check."""
    from asdtrrt_ompl.problem import roadway

    data = copy.deepcopy(ROADWAY_DATA)
    data["pipe"]["mass"] = data["robot"]["payload_capacity"]
    path = _write(tmp_path, _dump(data))
    outcome = run_cli(["check", str(path)])
    assert_one_line_failure(outcome, path, bad_input=True)        # refused today
    original = roadway._pipe

    def heavy_pipe_allowed(f):
        pipe = original(f)
        return roadway.PipeSpec(pipe.length, pipe.outer_diameter, pipe.wall_thickness, 0.0)

    monkeypatch.setattr(roadway, "_pipe", heavy_pipe_allowed)
    outcome = run_cli(["check", str(path)])
    with pytest.raises(AssertionError, match="exit 0"):
        assert_one_line_failure(outcome, path, bad_input=True)
