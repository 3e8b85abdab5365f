"""Write a file atomically: a fresh temporary name beside the target, then one rename.

A reader never sees a half-written file under the final name, and an interrupted write
leaves at most a hidden :data:`TMP_PREFIX` file.  The temporary file is made by
``mkstemp`` (``O_EXCL``, an unpredictable name), so a symlink planted beside the target is
never followed, and its name is short whatever the target's (a legal 255-byte target name
stays legal).  The file gets the permissions a plain ``open(path, "w")`` would give
(``0o666`` less the umask), not ``mkstemp``'s private ``0o600``.

A write that fails (a full disk, a quota, a read-only file system, a name too long) is an
:class:`OutputWriteError`: one line naming the file, with exit status 1 in the commands;
the temporary file is removed.

A base module, like :mod:`asdtrrt_ompl.errors`: every layer that writes files may use it
(the model's exports, the plan outputs, the commands' fresh directories).
"""

from __future__ import annotations

import hashlib
import os
import tempfile
from pathlib import Path

from asdtrrt_ompl.errors import CommandError

#: The prefix of every temporary file and directory this package makes beside an output.
TMP_PREFIX = ".asdtrrt-tmp-"
#: The longest file name most file systems take [bytes] (when ``pathconf`` cannot tell).
NAME_MAX = 255


class OutputWriteError(CommandError):
    """An output could not be written (no space, a quota, a read-only place...): one line
    naming the file and the system's reason."""

    def __init__(self, path: str | Path, reason: str):
        super().__init__(f"cannot write {path}: {reason}")
        self.path = Path(path)
        self.reason = reason


def reason(exc: BaseException) -> str:
    """The system's words for ``exc`` (``No space left on device``), without the path."""
    if isinstance(exc, OSError) and exc.strerror:
        return exc.strerror
    text = str(exc)
    return text.splitlines()[0] if text else type(exc).__name__


def write_error(path: str | Path, exc: BaseException) -> OutputWriteError:
    """``exc`` (an ``OSError``, a ``sqlite3.Error``...) raised while writing ``path``, as an
    :class:`OutputWriteError`."""
    return OutputWriteError(path, reason(exc))


def name_max(directory: str | Path) -> int:
    """The longest file name [bytes] the file system of ``directory`` (or of its nearest
    existing ancestor) takes."""
    directory = Path(os.path.abspath(directory))
    # os.path.exists, not Path.exists: a name too long is "not there", never an error.
    while not os.path.exists(directory) and directory != directory.parent:
        directory = directory.parent
    try:
        return int(os.pathconf(directory, "PC_NAME_MAX"))
    except (OSError, ValueError, AttributeError):
        return NAME_MAX


def too_long_part(path: str | Path) -> str | None:
    """The first component of ``path`` longer than its file system takes, or None."""
    path = Path(os.path.abspath(path))
    limit = name_max(path.parent)
    for part in path.parts:
        if len(os.fsencode(part)) > limit:
            return part
    return None


def fit_name(text: str, limit: int = 100) -> str:
    """``text`` as part of a file name: unchanged when its UTF-8 form fits in ``limit``
    bytes, else cut there and ended by 8 hex digits of its SHA-256 (so that two long names
    sharing their start stay two names).  The default leaves room for the prefixes and
    suffixes the writers add, within any file system's 255 bytes."""
    raw = text.encode("utf-8")
    if len(raw) <= limit:
        return text
    digest = hashlib.sha256(raw).hexdigest()[:8]
    head = raw[:limit - 9].decode("utf-8", errors="ignore")
    return f"{head}-{digest}"


def path_excerpt(path: str | Path, limit: int = 100) -> str:
    """``path`` for a message: whole when short, else its start and end around ``...``."""
    text = str(path)
    return text if len(text) <= limit else f"{text[:limit - 30]}...{text[-27:]}"


def too_long_message(path: str | Path, part: str, flag: str = "--out") -> str:
    """The one line refusing ``path`` because of its component ``part`` (bounded)."""
    return (f"{flag} {path_excerpt(path)}: a name longer than the file system takes "
            f"({len(os.fsencode(part))} bytes: {part[:40]}...)")


def _umask() -> int:
    # os.umask can only be read by setting it; set it straight back.
    mask = os.umask(0)
    os.umask(mask)
    return mask


def make_public_file(path: str | Path) -> Path:
    """Give a file made by ``mkstemp`` (``0o600``) a plain ``open``'s mode."""
    os.chmod(path, 0o666 & ~_umask())
    return Path(path)


def make_public_dir(path: str | Path) -> Path:
    """Give a directory made by ``mkdtemp`` (``0o700``) a plain ``mkdir``'s mode."""
    os.chmod(path, 0o777 & ~_umask())
    return Path(path)


def temporary_dir(directory: str | Path) -> Path:
    """A new directory (``mkdtemp``: fresh, unpredictable, short name) in ``directory``,
    with a plain ``mkdir``'s mode."""
    return make_public_dir(tempfile.mkdtemp(prefix=TMP_PREFIX, dir=directory))


def _write_all(fd: int, raw: bytes, target: Path) -> None:
    """Write ``raw`` to the open file ``fd`` (a temporary file for ``target``) and close it:
    where a full disk shows."""
    with os.fdopen(fd, "wb") as fh:
        fh.write(raw)


def write_atomic(path: str | Path, data: bytes | str) -> Path:
    """Write ``data`` (text as UTF-8, whatever the locale) to ``path`` atomically; returns
    the path.

    The parent directory is created if missing.  An existing ``path`` is replaced: the
    caller decides whether it may be (the commands write into fresh directories).

    Raises
    ------
    OutputWriteError
        The file could not be written (the temporary file is gone again).
    """
    path = Path(path)
    # surrogateescape: text holding a command line or a path read in an ASCII locale keeps
    # the bytes it came as (a UTF-8 --out stays UTF-8), instead of failing.
    raw = data.encode("utf-8", "surrogateescape") if isinstance(data, str) else bytes(data)
    tmp = None
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=TMP_PREFIX, suffix=".tmp", dir=path.parent)
        _write_all(fd, raw, path)
        make_public_file(tmp)
        os.replace(tmp, path)
    except OSError as exc:
        raise write_error(path, exc) from None
    finally:
        if tmp is not None:
            Path(tmp).unlink(missing_ok=True)
    return path


__all__ = ["NAME_MAX", "TMP_PREFIX", "OutputWriteError", "fit_name", "make_public_dir",
           "make_public_file", "name_max", "path_excerpt", "reason", "temporary_dir",
           "too_long_message", "too_long_part", "write_atomic", "write_error"]
