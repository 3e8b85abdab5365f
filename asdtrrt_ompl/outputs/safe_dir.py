"""Output directories that never lose a user's file.

The rules every command that writes a directory follows (``benchmark/run.py`` and
``asdtrrt bench``, ``benchmark/plot.py``, ``benchmark/plane2d.py``, ``asdtrrt plan``):

* ``--out`` is checked before any work (:meth:`OutputDir.check`): a path naming a file, or a
  directory that cannot be created or written, is one :class:`~asdtrrt_ompl.errors.UsageError`
  line;
* a directory that is not empty is refused, unless the caller asks to replace its own earlier
  outputs there (mode ``"force"``) or to add to them (``"resume"``);
* "our own outputs" are what the directory's marker, its manifest
  (:mod:`~asdtrrt_ompl.outputs.manifest`), lists: a file is listed *before* it is created
  (:meth:`OutputDir.claim`).  ``force`` deletes exactly those, and refuses when a file it did
  not write sits where an output would go (:class:`Layout`); every other file is left
  alone.  A directory another of our tools lists (the ``plots/`` of a benchmark directory)
  counts as that tool's too, so ``plot.py --force`` may redraw it;
* whole files are made aside and renamed into place (:meth:`OutputDir.write_text`, the
  staging directory of :mod:`~asdtrrt_ompl.outputs.staging`), so an output is never seen
  half-written; a benchmark's logs are written in place, run by run, so a benchmark
  interrupted keeps every finished run;
* one writer at a time: a run takes the directory's lock (:mod:`~asdtrrt_ompl.outputs.dir_lock`)
  before it writes or deletes anything there (:meth:`OutputDir.lock`, done by
  :meth:`OutputDir.open` at the latest); a second run into the same directory is refused in
  one line while the first one lives, and a lock left by a killed process is taken over;
* files and directories get the normal modes (0666/0777 less the umask), never the private
  0600/0700 that ``tempfile.mkstemp``/``mkdtemp`` give (a scratch directory in the shared
  temp directory is private on purpose, :mod:`~asdtrrt_ompl.outputs.scratch`);
* every temporary file is a fresh ``mkstemp`` name (:data:`~asdtrrt_ompl.files.TMP_PREFIX`),
  so a symlink planted in the directory is never written through, and an output that cannot
  be written (a full disk) is one line naming it
  (:class:`~asdtrrt_ompl.files.OutputWriteError`); a run that fails so is never marked
  complete, and leaves no lock.
"""

from __future__ import annotations

import os
import socket
import threading
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

from asdtrrt_ompl.errors import UsageError
from asdtrrt_ompl.files import (
    TMP_PREFIX,
    OutputWriteError,
    too_long_message,
    too_long_part,
    write_atomic,
)
from asdtrrt_ompl.outputs.dir_lock import LOCK, acquire, alive, holder
from asdtrrt_ompl.outputs.manifest import (
    MANIFEST,
    MANIFEST_TMP,
    add_file,
    new_manifest,
    read_manifest,
    relative,
    remove_listed,
    write_manifest,
)
from asdtrrt_ompl.outputs.scratch import scratch_dir
from asdtrrt_ompl.outputs.staging import STAGING_PREFIX, remove_stale_staging

MODES = ("new", "force", "resume")


@dataclass(frozen=True)
class Layout:
    """Where a tool writes: fixed file names, and directories whose whole content is its own.

    Under ``force`` a file at one of these places that the tool did not write makes the run
    refuse (it would have to be replaced); anything elsewhere in the directory is ignored.
    """

    files: tuple[str, ...] = ()
    dirs: tuple[str, ...] = ()
    #: Under ``force`` the directory may hold nothing but the tool's own files.
    exclusive: bool = False


def unwritable_reason(directory: Path) -> str | None:
    """Why no file can be created in ``directory`` (None if one can)."""
    name = directory / f".asdtrrt-probe-{os.getpid()}-{threading.get_ident()}"
    try:
        fd = os.open(name, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o644)
    except OSError as exc:
        return exc.strerror or type(exc).__name__
    os.close(fd)
    os.unlink(name)
    return None


def _bookkeeping(path: Path) -> bool:
    """The manifest, the lock and staging directories: ours by their names."""
    name = path.name
    return (name in (MANIFEST, MANIFEST_TMP, LOCK) or name.startswith(LOCK + ".")
            or name.startswith(TMP_PREFIX)
            or any(part.startswith(STAGING_PREFIX) for part in path.parent.parts))


class OutputDir:
    """One tool's output directory for one run (see the module docstring).

    Parameters
    ----------
    root : path
        The directory.
    tool : str
        Who writes (recorded in the manifest; ``resume`` needs a manifest of the same tool).
    layout : Layout
    mode : {"new", "force", "resume"}
    flag : str
        The option that named ``root``, for messages (``--out``).
    hint : str
        What the user can do about a non-empty directory (the tool's own options).
    """

    def __init__(self, root: str | Path, tool: str, layout: Layout = Layout(), mode: str = "new",
                 flag: str = "--out", hint: str = ""):
        if mode not in MODES:
            raise ValueError(f"mode must be one of {MODES}, got {mode!r}")
        # Absolute, so that every path made from it (``root / "plots" / name``) is claimed
        # as the file it is, whatever the current directory; messages name it as given.
        self.root = Path(os.path.abspath(root))
        self._given = Path(root)
        self.tool = tool
        self.layout = layout
        self.mode = mode
        self.flag = flag
        self.hint = hint or "give a new or empty directory"
        #: The manifest found by :meth:`check` (None: none of ours).
        self.previous: dict | None = None
        self.created = False
        self.checked = False
        self.locked = False
        self._manifest: dict | None = None
        self._lock = threading.Lock()
        self._read: dict[Path, dict | None] = {}

    def _error(self, what: str) -> UsageError:
        return UsageError(f"{self.flag} {self._given}: {what}")

    # -- before any work ------------------------------------------------------------------
    def check(self) -> OutputDir:
        """Refuse a path that cannot take this tool's outputs; change nothing.

        Raises
        ------
        UsageError
            ``root`` is a file (or below one), cannot be written, is not empty (mode
            ``new``), holds no campaign of this tool (``resume``), holds a file this tool did
            not write where an output goes (``force``, ``resume``), or another live process
            is writing into it, or a name in it is longer than the file system takes.
        """
        long = too_long_part(self.root)
        if long is not None:
            raise UsageError(too_long_message(self._given, long, self.flag))
        if self.root.exists() or self.root.is_symlink():
            self._check_existing()
        else:
            self._check_creatable()
        self.checked = True
        return self

    def _check_existing(self) -> None:
        root = self.root
        if not root.is_dir():
            raise self._error("not a directory")
        self._refuse_live_writer(holder(root))
        why = unwritable_reason(root)
        if why:
            raise self._error(f"not writable ({why})")
        self.previous = read_manifest(root)
        if self.mode == "resume" and (self.previous or {}).get("tool") != self.tool:
            raise self._error(f"nothing to resume: no outputs of {self.tool} here (no "
                              f"{MANIFEST} written by it)")
        entries = sorted(p.name for p in root.iterdir())
        if entries:
            self._check_nonempty(entries)

    def _check_creatable(self) -> None:
        parent = self.root.parent
        while not parent.exists() and parent != parent.parent:
            parent = parent.parent
        if not parent.is_dir():
            raise self._error(f"cannot be created: {parent} is not a directory")
        why = unwritable_reason(parent)
        if why:
            raise self._error(f"cannot be created in {parent} ({why})")
        if self.mode == "resume":
            raise self._error("nothing to resume: the directory does not exist")

    def _refuse_live_writer(self, pid: int | None) -> None:
        if pid is not None:
            raise self._error(f"another process (pid {pid}) is writing into it")

    def _check_nonempty(self, entries: list[str]) -> None:
        shown = ", ".join(entries[:3]) + (", ..." if len(entries) > 3 else "")
        if self.mode == "new":
            raise self._error(f"not empty ({len(entries)} entries: {shown}); {self.hint}")
        previous = self.previous or {}
        if self.previous is not None and previous.get("tool") != self.tool:
            raise self._error(f"holds the outputs of {previous.get('tool')}; choose "
                              f"another {self.flag}")
        if previous.get("status") == "running":
            self._refuse_live_writer(alive(previous.get("writer")))
        foreign = [str(p.relative_to(self.root)) for p in self._output_places()
                   if not self.owned(p)]
        if foreign:
            listed = ", ".join(foreign[:4]) + (", ..." if len(foreign) > 4 else "")
            why = "" if self.previous is not None else \
                f" (there is no {MANIFEST}: outputs written before this tool kept one?)"
            raise self._error(f"holds files this tool did not write where it writes its "
                              f"outputs ({listed}){why}; move them away or choose another "
                              f"{self.flag}")

    def _output_places(self) -> list[Path]:
        """Existing paths this tool might replace or delete."""
        if self.layout.exclusive:
            return _files_under(self.root)
        places = [p for p in (self.root / name for name in self.layout.files)
                  if p.exists() or p.is_symlink()]
        for name in self.layout.dirs:
            d = self.root / name
            if d.is_symlink() or (d.exists() and not d.is_dir()):
                places.append(d)
            elif d.is_dir():
                places += _files_under(d)
        return places

    # -- ownership ------------------------------------------------------------------------
    def owned(self, path: str | Path) -> bool:
        """Whether ``path`` is ours: listed by this run's manifest, or by the manifest on
        disk of the root, of the directory holding the root (a tool that lists the root as
        one of its directories: a benchmark's ``plots/``), or of the directory holding
        ``path`` below the root (the plots a ``plot.py`` redrew there)."""
        path = Path(os.path.abspath(path))
        if _bookkeeping(path):
            return True
        if self._manifest is not None and _listed(self._manifest, self.root, path):
            return True
        places = [self.root, self.root.parent]
        if path.parent != self.root and path.parent.is_relative_to(self.root):
            places.append(path.parent)
        return any(_listed(self._manifest_of(d), d, path) for d in places)

    def _manifest_of(self, directory: Path) -> dict | None:
        if directory not in self._read:
            self._read[directory] = read_manifest(directory)
        return self._read[directory]

    # -- opening --------------------------------------------------------------------------
    def lock(self) -> OutputDir:
        """Create the directory if needed and take its lock; change nothing else.  Runs
        :meth:`check` first if the caller did not.

        Raises
        ------
        UsageError
            Another live process holds the lock.
        OutputWriteError
            The directory or the lock could not be written (a full disk); a directory made
            here is removed again.
        """
        if not self.checked:
            self.check()
        try:
            self.root.mkdir(parents=True)
            self.created = True
        except FileExistsError:
            self.created = False
        except OSError as exc:
            raise OutputWriteError(self.root, exc.strerror or type(exc).__name__) from None
        try:
            self._refuse_live_writer(acquire(self.root))
        except BaseException:
            if self.created:
                _remove_if_empty(self.root)
            raise
        self.locked = True
        return self

    def open(self, meta: dict | None = None) -> OutputDir:
        """Take the lock (:meth:`lock`) and start this run's manifest, over a resumed run's;
        under ``force`` first delete our old outputs (and a killed run's staging)."""
        if not self.locked:
            self.lock()
        if self.mode == "force":
            remove_listed(self.root)
            self._read.clear()
            if self.layout.exclusive:
                for p in sorted(self.root.rglob("*"), reverse=True):
                    if (p.is_file() or p.is_symlink()) and self.owned(p) and p.name != LOCK:
                        p.unlink()
            remove_stale_staging(self.root)
            self._read.clear()
        base = self.previous if self.mode == "resume" else None
        self._manifest = new_manifest(self.tool, base, meta)
        try:
            self.set_status("running")
        except OutputWriteError:
            self._manifest = None  # nothing of this run is on disk: undo the lock too
            self.unlock()
            raise
        return self

    # -- while writing --------------------------------------------------------------------
    @property
    def meta(self) -> dict:
        """The tool's own record in the manifest (a campaign's protocol, say)."""
        return (self._manifest or self.previous or {}).get("meta", {})

    def _write_manifest(self) -> None:
        write_manifest(self.root, self._manifest)

    def relative(self, rel: str | Path) -> str:
        """``rel`` as a manifest entry: a path relative to the root, or an absolute one under
        it (never a path relative to the current directory)."""
        rel = Path(rel)
        if rel.is_absolute():
            rel = Path(os.path.abspath(rel)).relative_to(self.root)
        elif (not self._given.is_absolute() and self._given.parts
              and rel.parts[:len(self._given.parts)] == self._given.parts):
            # A path built from the root as the user gave it (``Path(args.out) / name``),
            # relative to the current directory: the same file as ``name`` under the root.
            rel = rel.relative_to(self._given)
        return relative(rel)

    def claim(self, rel: str | Path) -> Path:
        """Record ``rel`` as this tool's output (before creating it) and return its path.

        Raises
        ------
        UsageError
            If a file that this tool did not write is already there.
        """
        if self._manifest is None:
            raise RuntimeError("OutputDir.open() first")
        rel_text = self.relative(rel)
        path = self.root / rel_text
        with self._lock:
            if rel_text not in self._manifest["files"]:
                if (path.exists() or path.is_symlink()) and not self.owned(path):
                    raise self._error(f"{rel_text} exists and was not written by this tool")
                add_file(self._manifest, rel_text)
                self._write_manifest()
        path.parent.mkdir(parents=True, exist_ok=True)
        return path

    def claim_all(self, rels: Iterable[str | Path]) -> list[Path]:
        return [self.claim(r) for r in rels]

    def write_text(self, rel: str | Path, text: str) -> Path:
        """Write a small text file (claimed first; UTF-8) aside, under a fresh temporary
        name, then rename it into place (:func:`~asdtrrt_ompl.files.write_atomic`)."""
        return write_atomic(self.claim(rel), text)

    def set_meta(self, **values) -> None:
        with self._lock:
            self._manifest["meta"].update(values)
            self._write_manifest()

    def remove_own_in(self, rel_dir: str) -> None:
        """Delete this tool's files under ``rel_dir`` (stale plots before redrawing)."""
        sub = self.root / relative(rel_dir)
        if not sub.is_dir():
            return
        if (sub / MANIFEST).exists():
            remove_listed(sub)
        self._read.clear()
        for p in sorted(sub.rglob("*"), reverse=True):
            if (p.is_file() or p.is_symlink()) and self.owned(p):
                p.unlink()

    # -- the ways out -----------------------------------------------------------------------
    def set_status(self, status: str) -> None:
        """``running`` (with this process as the writer), or the end of the run:
        ``complete`` or ``stopped`` (the lock is given up)."""
        try:
            with self._lock:
                self._manifest["status"] = status
                self._manifest["writer"] = ({"host": socket.gethostname(), "pid": os.getpid()}
                                            if status == "running" else None)
                self._write_manifest()
        finally:
            # A manifest that cannot be written (a full disk) still gives the lock up: it
            # says "running" for a process that is gone, which the next run takes over.
            if status != "running":
                self.unlock()

    def unlock(self) -> None:
        """Give the lock up; a directory :meth:`lock` created and nothing was written into
        goes again."""
        if not self.locked:
            return
        (self.root / LOCK).unlink(missing_ok=True)
        self.locked = False
        if self.created and self._manifest is None:
            _remove_if_empty(self.root)

    def _earlier_files(self) -> list[str]:
        """The files a resumed run's manifest listed before this run."""
        return list((self.previous or {}).get("files", [])) if self.mode == "resume" else []

    def discard(self) -> None:
        """End a run that stopped early: with nothing written, undo :meth:`open` (a directory
        this run created goes again, an existing one gets its earlier manifest back); else
        keep what was written, listed as a stopped run's.  The lock is given up."""
        if self._manifest is not None and self._manifest["files"] != self._earlier_files():
            try:
                self.set_status("stopped")
            except OutputWriteError:
                pass  # a full disk: the error being handled is what the user hears of
            return
        if self._manifest is not None and self.created:
            for name in (MANIFEST, MANIFEST_TMP, LOCK):
                (self.root / name).unlink(missing_ok=True)
            self.locked = False
            _remove_if_empty(self.root)
        elif self._manifest is not None and self.previous is None:
            (self.root / MANIFEST).unlink(missing_ok=True)
        self._manifest = None
        self.unlock()

    def rollback(self) -> None:
        """Undo this run when it failed before any result (bad input found late): delete
        the files it claimed (never an earlier run's), then :meth:`discard`."""
        if self._manifest is None:
            self.unlock()
            return
        before = set(self._earlier_files())
        for rel in sorted(set(self._manifest["files"]) - before, reverse=True):
            path = self.root / rel
            if path.is_file() or path.is_symlink():
                path.unlink()
            for parent in path.relative_to(self.root).parents:
                if str(parent) != "." and parent.as_posix() not in before:
                    _remove_if_empty(self.root / parent)
        with self._lock:
            self._manifest["files"] = sorted(before)
            if self.mode == "resume" and self.previous is not None:
                self._manifest = dict(self.previous)
                self._write_manifest()
        self.discard()


def _files_under(directory: Path) -> list[Path]:
    return [p for p in directory.rglob("*") if p.is_file() or p.is_symlink()]


def _listed(manifest: dict | None, directory: Path, path: Path) -> bool:
    """Whether ``manifest`` (of ``directory``) lists ``path``."""
    if manifest is None or not path.is_relative_to(directory):
        return False
    return path.relative_to(directory).as_posix() in manifest["files"]


def _remove_if_empty(directory: Path) -> None:
    try:
        directory.rmdir()
    except OSError:
        pass  # something is in it (or it is gone): leave it


__all__ = ["LOCK", "MANIFEST", "STAGING_PREFIX", "Layout", "OutputDir", "read_manifest",
           "scratch_dir", "unwritable_reason"]
