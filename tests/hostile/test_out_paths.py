"""``--out`` places no command can write: one line, exit status 2, before any work.

* a read-only place (a read-only file system is simulated: ``os.open`` and ``os.mkdir``
  raise ``EROFS`` below it, as the kernel would; the tests run as root, where a mode 0555
  directory would not stop a write);
* a component longer than the file system takes (256 bytes, in ASCII and in UTF-8), while a
  legal 240-byte name works, its temporary names staying short;
* a dangling symlink;
* a problem ``name:`` of 300 characters, whose log and plot file names are cut to fit.
"""

from __future__ import annotations

import errno
import io
import os
import re
from contextlib import redirect_stderr, redirect_stdout
from pathlib import Path

import pytest

from asdtrrt_ompl.cli import bench as cli_bench
from asdtrrt_ompl.cli.main import main

ROOT = Path(__file__).resolve().parents[2]
ROADWAY = ROOT / "problems" / "roadway.yaml"
PLANE2D = ROOT / "problems" / "plane2d.yaml"
FAMILY = ROOT / "problems" / "roadway-family.yaml"

#: Every command writing a directory, as ``argv`` before ``--out DIR``.
COMMANDS = {
    "plan": ["plan", str(ROADWAY)],
    "export": ["export", str(ROADWAY)],
    "workspace": ["workspace", str(ROADWAY), "--samples", "10"],
    "family": ["family", str(FAMILY), "--count", "1", "--quiet"],
    "bench": ["bench", str(PLANE2D), "--planners", "RRTConnect", "--runs", "1", "--time", "1",
              "--no-plots", "--quiet"],
}


def _main(argv) -> tuple[int, list[str]]:
    err = io.StringIO()
    with redirect_stdout(io.StringIO()), redirect_stderr(err):
        code = main(argv)
    return code, err.getvalue().strip().splitlines()


def _refusal(line: str, out: Path) -> bool:
    """Whether ``line`` is the one line refusing ``--out out`` (``bench`` names itself)."""
    return re.match(r"(asdtrrt \w+: )?error: ", line) is not None and f"--out {out}: " in line


def read_only(monkeypatch, place: Path) -> None:
    """Make ``place`` and everything below it behave as a read-only file system."""
    real_open, real_mkdir = os.open, os.mkdir

    def below(path) -> bool:
        return Path(os.path.abspath(os.fsdecode(path))).is_relative_to(place)

    def fake_open(path, flags, *args, **kwargs):
        writes = flags & (os.O_WRONLY | os.O_RDWR | os.O_CREAT | os.O_TRUNC)
        if writes and below(path):
            raise OSError(errno.EROFS, os.strerror(errno.EROFS), os.fsdecode(path))
        return real_open(path, flags, *args, **kwargs)

    def fake_mkdir(path, *args, **kwargs):
        if below(path):
            raise OSError(errno.EROFS, os.strerror(errno.EROFS), os.fsdecode(path))
        return real_mkdir(path, *args, **kwargs)
    monkeypatch.setattr(os, "open", fake_open)
    monkeypatch.setattr(os, "mkdir", fake_mkdir)


@pytest.mark.parametrize("command", sorted(COMMANDS))
@pytest.mark.parametrize("new", [False, True])
def test_every_command_refuses_a_read_only_out_in_one_line(tmp_path, monkeypatch, command,
                                                           new):
    ro = tmp_path / "ro"
    ro.mkdir()
    out = ro / "out" if new else ro
    read_only(monkeypatch, ro)
    code, err = _main([*COMMANDS[command], "--out", str(out)])
    assert code == 2, err
    assert len(err) == 1 and _refusal(err[0], out) and "Read-only file system" in err[0], err
    assert list(ro.iterdir()) == []


@pytest.mark.parametrize("command", sorted(COMMANDS))
@pytest.mark.parametrize("name", ["a" * 256, "é" * 128, "x" * 300])
def test_every_command_refuses_an_out_name_too_long_in_one_line(tmp_path, command, name):
    for out in (tmp_path / name, tmp_path / name / "below"):
        code, err = _main([*COMMANDS[command], "--out", str(out)])
        assert code == 2, err
        assert len(err) == 1 and "a name longer than the file system takes" in err[0] and \
            f"({len(name.encode())} bytes" in err[0], err
        assert len(err[0]) < 300
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("command", ["export", "workspace"])
@pytest.mark.parametrize("existed", [False, True])
def test_a_legal_long_out_name_works_and_its_temporary_names_stay_short(tmp_path, command,
                                                                        existed):
    out = tmp_path / ("n" * 240)
    if existed:
        out.mkdir()
    code, err = _main([*COMMANDS[command], "--out", str(out)])
    assert code == 0, err
    assert sorted(p.name for p in tmp_path.iterdir()) == [out.name]
    assert not [p for p in out.iterdir() if p.name.startswith(".")]


@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_every_command_refuses_a_dangling_symlink_as_out(tmp_path, command):
    out = tmp_path / "out"
    out.symlink_to(tmp_path / "nowhere")
    code, err = _main([*COMMANDS[command], "--out", str(out)])
    assert code == 2, err
    assert len(err) == 1 and _refusal(err[0], out), err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"] and out.is_symlink()
    assert not (tmp_path / "nowhere").exists()


@pytest.mark.slow
@pytest.mark.parametrize("length", [300, 1000])
def test_a_long_problem_name_gives_short_file_names(tmp_path, length):
    text = PLANE2D.read_text(encoding="utf-8")
    name = "p" * (length - 1) + "é"
    problem = tmp_path / "long.yaml"
    problem.write_text(re.sub(r"(?m)^name: plane2d$", f"name: {name}", text), encoding="utf-8")
    out = tmp_path / "bench"
    err = io.StringIO()
    with redirect_stdout(io.StringIO()), redirect_stderr(err):
        code = cli_bench.main([str(problem), "--planners", "RRTConnect", "--runs", "1",
                               "--time", "1", "--quiet", "--out", str(out)], prog="run.py")
    assert code == 0, err.getvalue()
    names = [p.name for p in out.rglob("*")]
    assert names and max(len(n.encode()) for n in names) <= 255
    assert list((out / "logs").glob("*.log"))
    assert (out / "summary.md").is_file()
