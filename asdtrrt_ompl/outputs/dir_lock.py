"""One writer per output directory: a lock file created with ``O_EXCL``.

The lock (:data:`LOCK`) names the writing process (host and pid).  Creating it is atomic,
so of two runs started at once into the same directory exactly one gets it; a lock whose
process is gone (killed with SIGKILL, say) is taken over.  Used by
:class:`~asdtrrt_ompl.outputs.safe_dir.OutputDir`.
"""

from __future__ import annotations

import json
import os
import socket
from pathlib import Path

from asdtrrt_ompl.files import write_error

#: The lock file of a directory being written (JSON: host and pid of the writer).
LOCK = ".asdtrrt-lock"


def alive(writer: object) -> int | None:
    """The pid of a live process on this host that ``writer`` (``{"host", "pid"}``) names,
    other than this one, or None."""
    if not isinstance(writer, dict) or writer.get("host") != socket.gethostname():
        return None
    pid = writer.get("pid")
    if not isinstance(pid, int) or pid == os.getpid() or pid <= 0:
        return None
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return None
    except PermissionError:
        return pid
    return pid


def holder(directory: Path) -> int | None:
    """The pid of the live process (not this one) holding ``directory``'s lock, or None."""
    try:
        writer = json.loads((Path(directory) / LOCK).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    return alive(writer)


def acquire(directory: Path) -> int | None:
    """Take ``directory``'s lock for this process; None on success, else the pid of the live
    process holding it.

    The record is written to a file of this process first and then hard-linked to
    :data:`LOCK`: the link fails if the lock exists, so a lock is never seen half-written.

    Raises
    ------
    asdtrrt_ompl.files.OutputWriteError
        The record could not be written (a full disk); nothing is left behind.
    """
    path = Path(directory) / LOCK
    mine = Path(directory) / f"{LOCK}.{os.getpid()}"
    try:
        _write_new(mine, json.dumps({"host": socket.gethostname(), "pid": os.getpid()}) + "\n")
        return _link(mine, path, directory)
    except OSError as exc:
        raise write_error(path, exc) from None
    finally:
        mine.unlink(missing_ok=True)


def _write_new(path: Path, text: str) -> None:
    """Write ``text`` into a new file ``path``; a file there (a planted symlink, a leftover
    of a process whose pid this one reuses) is removed first, never written through."""
    path.unlink(missing_ok=True)
    fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_NOFOLLOW", 0),
                 0o666)
    with os.fdopen(fd, "w", encoding="utf-8") as fh:
        fh.write(text)


def _link(mine: Path, path: Path, directory: Path) -> int | None:
    """Link ``mine`` to the lock ``path`` (:func:`acquire`)."""
    for _ in range(3):
        try:
            os.link(mine, path)
            return None
        except FileExistsError:
            pid = holder(directory)
            if pid is not None:
                return pid
            try:
                writer = json.loads(path.read_text(encoding="utf-8"))
            except (OSError, ValueError):
                writer = None
            if isinstance(writer, dict) and writer.get("pid") == os.getpid() and \
                    writer.get("host") == socket.gethostname():
                return None  # ours already
            # Left by a process that is gone: take it over.
            path.unlink(missing_ok=True)
    # Others keep taking and dropping it: whoever holds it now wins.
    return holder(directory) or -1


__all__ = ["LOCK", "acquire", "alive", "holder"]
