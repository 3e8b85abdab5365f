"""A symlink planted where a tool of this package writes is never written through.

Every temporary file is a fresh ``mkstemp`` name (exclusive, unpredictable), renamed into
place; the lock's record is created with ``O_EXCL | O_NOFOLLOW``.  So a link planted at the
names earlier versions wrote through (``.asdtrrt-manifest.json.tmp``, ``summary.md.tmp``,
a log's ``.tmp``, the lock's record) leaves the file it points to, outside ``--out``, as it
was.  Scratch directories (``bench --quick`` without ``--out``) are new, private (mode 700)
and the user's own, whatever another local user made in the shared temp directory.
"""

from __future__ import annotations

import io
import os
import stat
import tempfile
from contextlib import redirect_stderr, redirect_stdout
from pathlib import Path

import pytest

from asdtrrt_ompl.cli import bench as cli_bench
from asdtrrt_ompl.cli.main import main
from asdtrrt_ompl.outputs.dir_lock import LOCK
from asdtrrt_ompl.outputs.manifest import MANIFEST, MANIFEST_TMP
from asdtrrt_ompl.outputs.scratch import scratch_dir

ROOT = Path(__file__).resolve().parents[2]
PLANE2D = ROOT / "problems" / "plane2d.yaml"
BENCH = [str(PLANE2D), "--planners", "RRTConnect", "--runs", "1", "--time", "1", "--no-plots",
         "--quiet"]
VICTIM_TEXT = "a file outside --out, not to be touched\n"


def _bench(argv) -> tuple[int, str]:
    err = io.StringIO()
    with redirect_stdout(io.StringIO()), redirect_stderr(err):
        code = cli_bench.main(argv, prog="run.py")
    return code, err.getvalue()


@pytest.fixture(scope="module")
def benched(tmp_path_factory) -> Path:
    """A finished benchmark directory, copied by each test."""
    out = tmp_path_factory.mktemp("benched") / "bench"
    code, err = _bench([*BENCH, "--out", str(out)])
    assert code == 0, err
    return out


def _copy(src: Path, dst: Path) -> Path:
    import shutil

    shutil.copytree(src, dst, symlinks=True)
    return dst


def _plant(out: Path, rel: str, victim: Path) -> Path:
    link = out / rel
    link.parent.mkdir(parents=True, exist_ok=True)
    link.unlink(missing_ok=True)
    link.symlink_to(victim)
    return link


def _logs(out: Path) -> list[str]:
    return sorted(str(p.relative_to(out)) for p in (out / "logs").glob("*.log"))


@pytest.mark.parametrize("mode", ["--resume", "--force"])
@pytest.mark.parametrize("where", ["manifest", "summary", "log", "lock"])
def test_bench_never_writes_through_a_planted_symlink(tmp_path, benched, mode, where):
    out = _copy(benched, tmp_path / "bench")
    victim = tmp_path / "victim.txt"
    victim.write_text(VICTIM_TEXT, encoding="utf-8")
    rel = {"manifest": MANIFEST_TMP, "summary": "summary.md.tmp",
           "log": f"{_logs(out)[0]}.tmp", "lock": f"{LOCK}.{os.getpid()}"}[where]
    _plant(out, rel, victim)
    code, err = _bench([*BENCH, mode, "--out", str(out)])
    assert code == 0, err
    assert victim.read_text(encoding="utf-8") == VICTIM_TEXT
    assert victim.is_file() and not victim.is_symlink()
    assert (out / MANIFEST).is_file() and not (out / MANIFEST).is_symlink()


@pytest.mark.parametrize("rel", [MANIFEST_TMP, f"{LOCK}.{os.getpid()}"])
def test_a_plan_directory_under_force_never_writes_through_a_planted_symlink(tmp_path, rel):
    from asdtrrt_ompl.outputs.safe_dir import Layout, OutputDir

    out = tmp_path / "plan"
    out.mkdir()
    victim = tmp_path / "victim.txt"
    victim.write_text(VICTIM_TEXT, encoding="utf-8")
    _plant(out, rel, victim)
    # plan's own steps (lock, manifest, a file written aside), without the planning.
    outputs = OutputDir(out, "asdtrrt plan", Layout(exclusive=True), "force").check()
    outputs.open()
    outputs.write_text("summary.json", "{}\n")
    outputs.set_status("complete")
    assert victim.read_text(encoding="utf-8") == VICTIM_TEXT
    assert (out / "summary.json").read_text(encoding="utf-8") == "{}\n"
    assert not (out / LOCK).exists()


def test_export_never_writes_through_a_planted_temporary_name(tmp_path):
    # export's temporary directory has a fresh name: a link planted at the name earlier
    # versions used (".OUT.export-...") is never the one used.
    out = tmp_path / "ros"
    victim_dir = tmp_path / "elsewhere"
    victim_dir.mkdir()
    (tmp_path / ".ros.export-x").symlink_to(victim_dir)
    err = io.StringIO()
    with redirect_stdout(io.StringIO()), redirect_stderr(err):
        code = main(["export", str(ROOT / "problems" / "roadway.yaml"), "--out", str(out)])
    assert code == 0, err.getvalue()
    assert list(victim_dir.iterdir()) == []
    assert (out / "robot.urdf").is_file()


# -- scratch directories ----------------------------------------------------------------------
@pytest.fixture
def shared_tmp(tmp_path, monkeypatch) -> Path:
    """A stand-in for the shared temp directory."""
    shared = tmp_path / "shared"
    shared.mkdir()
    monkeypatch.setattr(tempfile, "tempdir", str(shared))
    return shared


def _private(path: Path) -> bool:
    info = os.lstat(path)
    return (stat.S_ISDIR(info.st_mode) and info.st_uid == os.getuid()
            and stat.S_IMODE(info.st_mode) == 0o700)


def test_scratch_directories_are_new_private_and_never_the_same(shared_tmp):
    first, second = scratch_dir("plane2d"), scratch_dir("plane2d")
    assert first != second and first.is_dir() and second.is_dir()
    assert list(first.iterdir()) == [] and _private(first) and _private(first.parent)
    assert first.is_relative_to(shared_tmp)


@pytest.mark.parametrize("planted", ["symlink", "other user", "open to all"])
def test_a_base_another_user_made_is_never_used(shared_tmp, tmp_path, planted):
    base = shared_tmp / f"asdtrrt-{os.getuid()}"
    theirs = tmp_path / "theirs"
    theirs.mkdir()
    if planted == "symlink":
        base.symlink_to(theirs)
    else:
        base.mkdir()
        if planted == "other user":
            if os.getuid() != 0:
                pytest.skip("only root can give a directory to another user")
            os.chown(base, 54321, 54321)
        else:
            os.chmod(base, 0o777)
    path = scratch_dir("plane2d")
    assert _private(path) and not path.is_relative_to(theirs)
    assert path.parent == shared_tmp
    assert list(theirs.iterdir()) == []


def test_a_long_scratch_name_is_cut(shared_tmp):
    path = scratch_dir("n" * 400)
    assert len(path.name.encode()) <= 255 and _private(path)
