"""Small things a user reads from the command line: the help of ``family``, the
did-you-mean of ``benchmark/run.py --planners``, OMPL's own log lines."""

from __future__ import annotations

import argparse

from asdtrrt_ompl.cli.main import build_parser


def _subcommand(name: str) -> argparse.ArgumentParser:
    parser = build_parser()
    (sub,) = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    return sub.choices[name]


def test_family_help_names_a_family_file_not_a_roadway_problem():
    (argument,) = [a for a in _subcommand("family")._actions if not a.option_strings]
    assert argument.metavar == "FAMILY"
    assert "family file" in argument.help and "problems/roadway-family.yaml" in argument.help
    assert "problem" not in argument.help.replace("problems/", "")
