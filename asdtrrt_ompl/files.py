"""Write a file atomically: a temporary name beside the target, then one rename.

A reader never sees a half-written file under the final name, and an interrupted export
leaves at most a hidden ``.NAME.*.tmp`` file.  The file gets the permissions a plain
``open(path, "w")`` would give (``0o666`` less the umask), not ``mkstemp``'s private
``0o600``.

A base module, like :mod:`asdtrrt_ompl.errors`: every layer that writes files may use it
(the model's exports, the plan outputs, the commands' fresh directories).
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path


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


def write_atomic(path: str | Path, data: bytes | str) -> Path:
    """Write ``data`` (text as UTF-8) to ``path`` atomically; returns the path.

    The parent directory is created if missing.  An existing ``path`` is replaced: the
    caller decides whether it may be (the commands write into fresh directories).
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    raw = data.encode("utf-8") if isinstance(data, str) else bytes(data)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(raw)
        make_public_file(tmp)
        os.replace(tmp, path)
    finally:
        Path(tmp).unlink(missing_ok=True)
    return path


__all__ = ["make_public_dir", "make_public_file", "write_atomic"]
