"""Scratch directories for outputs not meant to be kept (``--quick`` runs)."""

from __future__ import annotations

import getpass
import os
import tempfile
import time
from pathlib import Path


def scratch_dir(name: str) -> Path:
    """A new directory path under the system temp directory (not created yet).

    ``<tmp>/asdtrrt-<user>/<name>-<YYYYmmdd-HHMMSS>-<pid>``: for runs whose outputs are not
    meant to be kept (``--quick``), so they never land in the committed ``results/``.
    """
    try:
        user = getpass.getuser()
    except (KeyError, OSError):
        user = str(os.getuid()) if hasattr(os, "getuid") else "user"
    base = Path(tempfile.gettempdir()) / f"asdtrrt-{user}"
    stem = f"{name}-{time.strftime('%Y%m%d-%H%M%S')}-{os.getpid()}"
    path, k = base / stem, 1
    while path.exists():
        path, k = base / f"{stem}-{k}", k + 1
    return path


__all__ = ["scratch_dir"]
