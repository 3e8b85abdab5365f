"""Scratch directories for outputs not meant to be kept (``--quick`` runs).

The system temp directory is shared by every local user, so a predictable name there could
be made first by someone else (a directory they can read, or a symlink to a place of
theirs).  A scratch directory is therefore always new (``mkdtemp``: a fresh, unpredictable
name, created exclusively), owned by the user and private (mode 700), inside a per-user
directory that is used only if it is a real directory, the user's own and private too.
"""

from __future__ import annotations

import os
import stat
import tempfile
import time
from pathlib import Path


def _private_base() -> Path:
    """``<tmp>/asdtrrt-<uid>`` when it is (or can be made) a private directory of this
    user; else the temp directory itself (the scratch directory is private either way)."""
    tmp = Path(tempfile.gettempdir())
    uid = os.getuid() if hasattr(os, "getuid") else None
    if uid is None:
        return tmp
    base = tmp / f"asdtrrt-{uid}"
    try:
        base.mkdir(mode=0o700)
    except FileExistsError:
        pass
    except OSError:
        return tmp
    try:
        info = os.lstat(base)
    except OSError:
        return tmp
    if not stat.S_ISDIR(info.st_mode) or info.st_uid != uid or info.st_mode & 0o077:
        return tmp  # a symlink, another user's, or open to others: not ours to use
    return base


def scratch_dir(name: str) -> Path:
    """A new private directory (created, mode 700) for a run whose outputs are not meant
    to be kept (``--quick``), so they never land in the committed ``results/``:
    ``<tmp>/asdtrrt-<uid>/<name>-<YYYYmmdd-HHMMSS>-<random>``.

    ``name`` is cut to a length any file system takes.
    """
    from asdtrrt_ompl.files import fit_name

    stem = f"{fit_name(name)}-{time.strftime('%Y%m%d-%H%M%S')}-"
    return Path(tempfile.mkdtemp(prefix=stem, dir=_private_base()))


__all__ = ["scratch_dir"]
