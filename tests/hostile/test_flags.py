"""One validation for every command's flags: every parser of the package and of
``benchmark/`` refuses the same bad values the same way (exit 2, argparse's one line).

The static test reads every ``add_argument`` call in the package and the scripts, so a new
flag that takes ``type=int`` (a seed of 10**20 accepted, ``--runs -3`` accepted) fails here
before anyone runs it; the runtime tests feed the bad values to each parser.
"""

from __future__ import annotations

import ast
import importlib.util
import sys
from pathlib import Path

import pytest

from asdtrrt_ompl.cli import argtypes
from asdtrrt_ompl.cli import bench as cli_bench
from asdtrrt_ompl.cli.main import build_parser

REPO = Path(__file__).resolve().parents[2]
SOURCES = sorted([*(REPO / "asdtrrt_ompl").rglob("*.py"), *(REPO / "benchmark").glob("*.py")])
#: Flags whose values must come through one of the named argtypes.
REQUIRED_TYPES = {"--seed": {"seed"}, "--planners": {"name_list"},
                  "--planner-dir": {"directory"}, "--time": {"seconds"},
                  "--runs": {"run_count"}}


def _add_argument_calls():
    for path in SOURCES:
        tree = ast.parse(path.read_text(), str(path))
        for node in ast.walk(tree):
            if (isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute)
                    and node.func.attr == "add_argument"):
                flags = [a.value for a in node.args if isinstance(a, ast.Constant)
                         and isinstance(a.value, str)]
                kinds = {k.arg: k.value for k in node.keywords}
                yield path.relative_to(REPO), node.lineno, flags, kinds


def _type_name(value) -> str | None:
    if isinstance(value, ast.Name):
        return value.id
    if isinstance(value, ast.Attribute):
        return value.attr
    return None


@pytest.mark.slow
def test_no_flag_takes_a_bare_int_or_float():
    bare = [f"{path}:{line} {flags}" for path, line, flags, kinds in _add_argument_calls()
            if "type" in kinds and _type_name(kinds["type"]) in ("int", "float")]
    assert not bare, "flags typed int/float (no range check): " + "; ".join(bare)


@pytest.mark.slow
def test_seed_planner_list_and_directory_flags_share_one_type():
    wrong = []
    for path, line, flags, kinds in _add_argument_calls():
        for flag in flags:
            allowed = REQUIRED_TYPES.get(flag)
            if allowed and ("type" not in kinds or _type_name(kinds["type"]) not in allowed):
                wrong.append(f"{path}:{line} {flag}")
    assert not wrong, "flags without their shared argtype: " + "; ".join(wrong)


def _script_parser(name: str):
    """``parse_args`` of ``benchmark/<name>.py``."""
    spec = importlib.util.spec_from_file_location(f"_script_{name}", REPO / "benchmark" /
                                                  f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module.parse_args


def _refused(parse, argv, capsys) -> str:
    with pytest.raises(SystemExit) as info:
        parse(argv)
    assert info.value.code == 2, argv
    err = capsys.readouterr().err.strip().splitlines()
    assert err and "error:" in err[-1], err
    return err[-1]


TOO_BIG = str(argtypes.MAX_SEED + 1)
HUGE = "99999999999999999999"


@pytest.mark.parametrize("argv", [
    ["plan", "p.yaml", "--out", "d", "--seed", TOO_BIG],
    ["workspace", "p.yaml", "--out", "d", "--seed", HUGE],
    ["bench", "p.yaml", "--seed", HUGE],
    ["bench", "p.yaml", "--seed", TOO_BIG],
    ["bench", "p.yaml", "--seed", "-1"],
    ["bench", "p.yaml", "--planners", ""],
    ["bench", "p.yaml", "--planners", ","],
    ["bench", "p.yaml", "--planners", "ASDTRRT,,RRTConnect"],
    ["bench", "p.yaml", "--planners", "ASDTRRT,ASDTRRT"],
    ["bench", "p.yaml", "--planner-dir", __file__],
    ["bench", "p.yaml", "--planner-dir", "/no/such/dir"],
    ["bench", "p.yaml", "--quiet", "--verbose"],
    ["bench", "p.yaml", "--runs", "1" * 40],
])
def test_asdtrrt_refuses(argv, capsys):
    _refused(build_parser().parse_args, argv, capsys)


@pytest.mark.parametrize("argv", [
    ["p.yaml", "--seed", HUGE], ["p.yaml", "--planners", ""],
    ["p.yaml", "--planner-dir", __file__], ["p.yaml", "--quiet", "--verbose"],
])
def test_run_py_refuses(argv, capsys):
    _refused(cli_bench.build_parser().parse_args, argv, capsys)


@pytest.mark.parametrize("script", ["plane2d", "adaptive_step", "bitrrt_vs_rrtconnect"])
@pytest.mark.parametrize("flag, value", [("--seed", TOO_BIG), ("--seed", "-1"),
                                         ("--runs", "0"), ("--time", "nan"),
                                         ("--time", "inf")])
def test_benchmark_scripts_refuse(script, flag, value, capsys):
    parse = _script_parser(script)
    extra = ["--out", "x"] if script == "adaptive_step" else []
    _refused(parse, [*extra, flag, value], capsys)


def test_the_largest_seed_is_accepted_everywhere():
    args = build_parser().parse_args(["bench", "p.yaml", "--seed", str(argtypes.MAX_SEED)])
    assert args.seed == argtypes.MAX_SEED
    assert _script_parser("plane2d")(["--seed", str(argtypes.MAX_SEED)]).seed == \
        argtypes.MAX_SEED


def test_bench_refuses_more_local_worker_processes_than_the_machine_takes(tmp_path, capsys):
    jobs = cli_bench.local_job_limit() + 1
    code = cli_bench.main([str(REPO / "problems" / "plane2d.yaml"), "--jobs", str(jobs),
                           "--runs", str(jobs), "--out", str(tmp_path / "o")])
    assert code == 2 and "at most" in capsys.readouterr().err
    assert not (tmp_path / "o").exists()
