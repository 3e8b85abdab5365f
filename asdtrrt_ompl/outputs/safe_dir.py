"""Output directories that never lose a user's file: checks, a manifest of what we wrote.

The rules every command that writes a directory follows (``benchmark/run.py`` and
``asdtrrt bench``, ``benchmark/plot.py``, ``benchmark/plane2d.py``, ``asdtrrt plan``):

* ``--out`` is checked before any work (:meth:`OutputDir.check`): a path naming a file, or a
  directory that cannot be created or written, is one :class:`~asdtrrt_ompl.errors.UsageError`
  line;
* a directory that is not empty is refused, unless the caller asks to replace its own earlier
  outputs there (mode ``"force"``) or to add to them (``"resume"``);
* "our own outputs" are the files listed in a manifest (:data:`MANIFEST`) that the tool
  updates *before* it creates each file (:meth:`OutputDir.claim`), so even a killed run
  leaves everything it made recognisable.  ``force`` deletes exactly those, and refuses when
  a file it did not write sits where an output would go (:class:`Layout`); every other file
  in the directory is left alone.  A manifest in a parent directory counts too, so
  ``plot.py --force`` may redraw the ``plots/`` of a benchmark directory;
* one writer at a time: a run takes the directory's lock (:data:`LOCK`, created with
  ``O_EXCL`` and naming the writing process) before it writes or deletes anything there
  (:meth:`OutputDir.lock`, done by :meth:`OutputDir.open` at the latest); a second run into
  the same directory is refused in one line while the first one lives, and a lock left by a
  killed process is taken over;
* files and directories get the normal modes (0666/0777 less the umask), never the private
  0600/0700 that ``tempfile.mkstemp``/``mkdtemp`` give.
"""

from __future__ import annotations

import json
import os
import socket
import threading
import time
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path, PurePosixPath

from asdtrrt_ompl.errors import UsageError
from asdtrrt_ompl.outputs.dir_lock import LOCK, acquire, alive, holder
from asdtrrt_ompl.outputs.scratch import scratch_dir

#: The manifest's file name, in every directory a tool of this package writes.
MANIFEST = ".asdtrrt-manifest.json"
_MANIFEST_TMP = MANIFEST + ".tmp"
MODES = ("new", "force", "resume")
#: Directories our tools write into before moving the files into place (a killed run may
#: leave one; what is in it is ours).
STAGING_PREFIX = ".asdtrrt-staging-"
_FORMAT = 1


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


def _relative(rel: str | Path) -> str:
    """A manifest entry: a relative POSIX path without ``..`` (anything else is refused)."""
    text = PurePosixPath(Path(rel).as_posix())
    if text.is_absolute() or ".." in text.parts or not text.parts:
        raise ValueError(f"not a relative output path: {rel!r}")
    return str(text)


def read_manifest(directory: str | Path) -> dict | None:
    """The manifest of ``directory``, or None (no manifest, or not one of ours)."""
    path = Path(directory) / MANIFEST
    try:
        data = json.loads(path.read_text())
    except (OSError, ValueError):
        return None
    if not isinstance(data, dict) or data.get("format") != _FORMAT:
        return None
    files = data.get("files", [])
    dirs = data.get("dirs", [])
    if not isinstance(files, list) or not isinstance(dirs, list):
        return None
    try:
        data["files"] = sorted({_relative(f) for f in files if isinstance(f, str)})
        data["dirs"] = sorted({_relative(d) for d in dirs if isinstance(d, str)})
    except ValueError:
        return None
    return data


def _probe(directory: Path) -> str | None:
    """Why no file can be created in ``directory`` (None if one can)."""
    name = directory / f".asdtrrt-probe-{os.getpid()}-{threading.get_ident()}"
    try:
        fd = os.open(name, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o644)
    except OSError as exc:
        return exc.strerror or type(exc).__name__
    os.close(fd)
    os.unlink(name)
    return None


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
        self._abs = Path(os.path.abspath(root))
        self.tool = tool
        self.layout = layout
        self.mode = mode
        self.flag = flag
        self.hint = hint or "give a new or empty directory"
        self.previous: dict | None = None
        self.created = False
        self._manifest: dict | None = None
        self._lock = threading.Lock()
        self._ancestors: dict[Path, dict | None] = {}
        self.checked = False
        self.locked = False

    # -- before any work ------------------------------------------------------------------
    def _error(self, what: str) -> UsageError:
        return UsageError(f"{self.flag} {self._given}: {what}")

    def check(self) -> OutputDir:
        """Refuse a path that cannot take this tool's outputs; change nothing.

        Raises
        ------
        UsageError
            ``root`` is a file (or below one), cannot be written, is not empty (mode
            ``new``), holds no campaign of this tool (``resume``), holds a file this tool did
            not write where an output goes (``force``, ``resume``), or another live process
            is writing into it.
        """
        root = self.root
        if root.exists() or root.is_symlink():
            if not root.is_dir():
                raise self._error("not a directory")
            self._refuse_live_writer()
            why = _probe(root)
            if why:
                raise self._error(f"not writable ({why})")
            entries = sorted(p.name for p in root.iterdir())
            self.previous = read_manifest(root)
            if self.mode == "resume" and (self.previous is None
                                          or self.previous.get("tool") != self.tool):
                raise self._error(f"nothing to resume: no outputs of {self.tool} here (no "
                                  f"{MANIFEST} written by it)")
            if entries:
                self._check_nonempty(entries)
        else:
            parent = root.parent
            while not parent.exists() and parent != parent.parent:
                parent = parent.parent
            if not parent.is_dir():
                raise self._error(f"cannot be created: {parent} is not a directory")
            why = _probe(parent)
            if why:
                raise self._error(f"cannot be created in {parent} ({why})")
            if self.mode == "resume":
                raise self._error("nothing to resume: the directory does not exist")
        self.checked = True
        return self

    def _refuse_live_writer(self) -> None:
        pid = holder(self.root)
        if pid is not None:
            raise self._error(f"another process (pid {pid}) is writing into it")

    def _check_nonempty(self, entries: list[str]) -> None:
        shown = ", ".join(entries[:3]) + (", ..." if len(entries) > 3 else "")
        if self.mode == "new":
            raise self._error(f"not empty ({len(entries)} entries: {shown}); {self.hint}")
        if self.previous is not None and self.previous.get("tool") != self.tool:
            raise self._error(f"holds the outputs of {self.previous.get('tool')}; choose "
                              f"another {self.flag}")
        pid = alive((self.previous or {}).get("writer")) \
            if (self.previous or {}).get("status") == "running" else None
        if pid is not None:
            raise self._error(f"another process (pid {pid}) is writing into it")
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
        places = []
        if self.layout.exclusive:
            return [p for p in self.root.rglob("*") if p.is_file() or p.is_symlink()]
        for name in self.layout.files:
            p = self.root / name
            if p.exists() or p.is_symlink():
                places.append(p)
        for name in self.layout.dirs:
            d = self.root / name
            if d.is_symlink() or (d.exists() and not d.is_dir()):
                places.append(d)
            elif d.is_dir():
                places += [p for p in d.rglob("*") if p.is_file() or p.is_symlink()]
        return places

    # -- ownership ------------------------------------------------------------------------
    def _manifest_of(self, directory: Path) -> dict | None:
        if directory not in self._ancestors:
            self._ancestors[directory] = read_manifest(directory)
        return self._ancestors[directory]

    def owned(self, path: str | Path) -> bool:
        """Whether ``path`` is listed by a manifest of its directory or of a parent."""
        path = Path(os.path.abspath(path))
        if path.name in (MANIFEST, _MANIFEST_TMP, LOCK) or path.name.startswith(
                LOCK + ".") or any(
                part.startswith(STAGING_PREFIX) for part in path.parent.parts):
            return True
        if self._manifest is not None:
            try:
                if path.relative_to(self._abs).as_posix() in self._manifest["files"]:
                    return True
            except ValueError:
                pass
        for parent in [path.parent, *path.parent.parents]:
            data = self._manifest_of(parent)
            if data is None:
                continue
            try:
                rel = path.relative_to(parent).as_posix()
            except ValueError:
                continue
            if rel in data["files"]:
                return True
        return False

    # -- opening --------------------------------------------------------------------------
    def open(self, meta: dict | None = None) -> OutputDir:
        """Create the directory and its manifest; under ``force`` delete our old outputs.

        Runs :meth:`check` first if the caller did not.
        """
        if not self.locked:
            self.lock()
        if self.mode == "force":
            self._remove_own(self.root)
            if self.layout.exclusive:
                for p in sorted(self.root.rglob("*"), reverse=True):
                    if (p.is_file() or p.is_symlink()) and self.owned(p) and p.name != LOCK:
                        p.unlink()
            self._remove_stale_staging()
        base = self.previous if (self.mode == "resume" and self.previous) else None
        self._manifest = {
            "format": _FORMAT, "tool": self.tool,
            "files": list(base["files"]) if base else [],
            "dirs": list(base["dirs"]) if base else [],
            "meta": dict(base.get("meta", {})) if base else {},
            "created": base.get("created") if base else time.strftime("%Y-%m-%d %H:%M:%S"),
        }
        if meta:
            self._manifest["meta"].update(meta)
        self.set_status("running")
        return self

    def lock(self) -> OutputDir:
        """Create the directory if needed and take its lock (:data:`LOCK`); change nothing
        else.  Runs :meth:`check` first if the caller did not.

        Raises
        ------
        UsageError
            Another live process holds the lock.
        """
        if not self.checked:
            self.check()
        try:
            self.root.mkdir(parents=True)
            self.created = True
        except FileExistsError:
            self.created = False
        pid = acquire(self.root)
        if pid is not None:
            raise self._error(f"another process (pid {pid}) is writing into it")
        self.locked = True
        return self

    def unlock(self) -> None:
        """Give the lock up; a directory :meth:`lock` created and nothing was written into
        goes again."""
        if not self.locked:
            return
        (self.root / LOCK).unlink(missing_ok=True)
        self.locked = False
        if self.created and self._manifest is None:
            try:
                self.root.rmdir()
            except OSError:
                pass  # something is in it: leave it

    def _remove_stale_staging(self) -> None:
        """Delete staging directories (ours by name) that a killed run left behind."""
        import shutil

        for p in self.root.iterdir():
            if p.name.startswith(STAGING_PREFIX) and p.is_dir() and not p.is_symlink():
                shutil.rmtree(p, ignore_errors=True)

    def _remove_own(self, directory: Path) -> None:
        """Delete the files the manifests of ``directory`` (and of its listed directories)
        list; then the listed directories that are left empty."""
        data = read_manifest(directory)
        if data is None:
            return
        for rel in data["dirs"]:
            sub = directory / rel
            if sub.is_dir() and not sub.is_symlink() and (sub / MANIFEST).exists():
                self._remove_own(sub)
        for rel in data["files"]:
            p = directory / rel
            if p.is_symlink() or p.is_file():
                p.unlink()
        for rel in sorted(data["dirs"], key=lambda r: -r.count("/")):
            sub = directory / rel
            for name in (MANIFEST, _MANIFEST_TMP):
                if (sub / name).is_file():
                    (sub / name).unlink()
            try:
                sub.rmdir()
            except OSError:
                pass  # not empty (a user's file) or gone: leave it
        self._ancestors.clear()

    def remove_own_in(self, rel_dir: str) -> None:
        """Delete this tool's files under ``rel_dir`` (stale plots before redrawing)."""
        sub = self.root / _relative(rel_dir)
        if not sub.is_dir():
            return
        if (sub / MANIFEST).exists():
            self._remove_own(sub)
        self._ancestors.clear()
        for p in sorted(sub.rglob("*"), reverse=True):
            if (p.is_file() or p.is_symlink()) and self.owned(p):
                p.unlink()

    # -- while writing --------------------------------------------------------------------
    @property
    def meta(self) -> dict:
        """The tool's own record in the manifest (a campaign's protocol, say)."""
        return (self._manifest or self.previous or {}).get("meta", {})

    def _write_manifest(self) -> None:
        tmp = self.root / _MANIFEST_TMP
        tmp.write_text(json.dumps(self._manifest, indent=1, sort_keys=True) + "\n")
        os.replace(tmp, self.root / MANIFEST)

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
                self._manifest["files"].append(rel_text)
                self._manifest["files"].sort()
                parents = PurePosixPath(rel_text).parents
                for parent in list(parents)[:-1]:
                    if str(parent) not in self._manifest["dirs"]:
                        self._manifest["dirs"].append(str(parent))
                self._write_manifest()
        path.parent.mkdir(parents=True, exist_ok=True)
        return path

    def relative(self, rel: str | Path) -> str:
        """``rel`` as a manifest entry: a path relative to the root, or an absolute one under
        it (never a path relative to the current directory)."""
        rel = Path(rel)
        if rel.is_absolute():
            rel = Path(os.path.abspath(rel)).relative_to(self._abs)
        elif (not self._given.is_absolute() and self._given.parts
              and rel.parts[:len(self._given.parts)] == self._given.parts):
            # A path built from the root as the user gave it (``Path(args.out) / name``),
            # relative to the current directory: the same file as ``name`` under the root.
            rel = rel.relative_to(self._given)
        return _relative(rel)

    def claim_all(self, rels: Iterable[str | Path]) -> list[Path]:
        return [self.claim(r) for r in rels]

    def write_text(self, rel: str | Path, text: str) -> Path:
        """Write a small text file (claimed first) atomically."""
        path = self.claim(rel)
        tmp = self.claim(f"{self.relative(rel)}.tmp")
        tmp.write_text(text)
        os.replace(tmp, path)
        return path

    def set_meta(self, **values) -> None:
        with self._lock:
            self._manifest["meta"].update(values)
            self._write_manifest()

    def discard(self) -> None:
        """Undo :meth:`open` when nothing was written: a directory this run created goes
        again (with its manifest); an existing one gets its earlier manifest back.  The lock
        is given up in any case."""
        if self._manifest is None or self._manifest["files"] != (
                (self.previous or {}).get("files", []) if self.mode == "resume" else []):
            if self._manifest is not None:
                self.set_status("stopped")
            self.unlock()
            return
        manifest = self.root / MANIFEST
        if self.created:
            manifest.unlink(missing_ok=True)
            (self.root / _MANIFEST_TMP).unlink(missing_ok=True)
            (self.root / LOCK).unlink(missing_ok=True)
            self.locked = False
            try:
                self.root.rmdir()
            except OSError:
                pass
        elif self.previous is None:
            manifest.unlink(missing_ok=True)
        self._manifest = None
        self.unlock()

    def rollback(self) -> None:
        """Undo this run when it failed before any result (bad input found late): delete
        the files it claimed (never an earlier run's), then :meth:`discard`."""
        if self._manifest is None:
            self.unlock()
            return
        before = set((self.previous or {}).get("files", [])) if self.mode == "resume" else set()
        for rel in sorted(set(self._manifest["files"]) - before, reverse=True):
            path = self.root / rel
            if path.is_file() or path.is_symlink():
                path.unlink()
            for parent in path.relative_to(self.root).parents:
                if str(parent) != "." and parent.as_posix() not in before:
                    try:
                        (self.root / parent).rmdir()
                    except OSError:
                        pass
        with self._lock:
            self._manifest["files"] = sorted(before)
            if self.mode == "resume" and self.previous is not None:
                self._manifest = dict(self.previous)
                self._write_manifest()
        self.discard()

    def set_status(self, status: str) -> None:
        """``running`` (with this process as the writer), ``complete`` or ``stopped``."""
        with self._lock:
            self._manifest["status"] = status
            self._manifest["writer"] = ({"host": socket.gethostname(), "pid": os.getpid()}
                                        if status == "running" else None)
            self._write_manifest()
        if status != "running":
            self.unlock()


__all__ = ["LOCK", "MANIFEST", "Layout", "OutputDir", "read_manifest", "scratch_dir"]
