"""The marker of an output directory a tool of this package wrote: its manifest.

The manifest (:data:`MANIFEST`, JSON) names the tool, lists every file the tool created
there (each listed *before* it is created, so even a killed run leaves what it made
recognisable), the directories it made, the tool's own record (``meta``: a campaign's
protocol, say) and the run's status (``running`` with the writing process, ``complete`` or
``stopped``).  What it lists is ours to replace; nothing else is.
"""

from __future__ import annotations

import json
import time
from pathlib import Path, PurePosixPath

from asdtrrt_ompl.files import write_atomic

#: The manifest's file name, in every directory a tool of this package writes.
MANIFEST = ".asdtrrt-manifest.json"
#: The temporary manifest of earlier versions (they rewrote the manifest through this fixed
#: name; it is now a fresh ``mkstemp`` name, :func:`~asdtrrt_ompl.files.write_atomic`): a
#: leftover is still ours to delete, never a file to write through.
MANIFEST_TMP = MANIFEST + ".tmp"
_FORMAT = 1


def relative(rel: str | Path) -> str:
    """A manifest entry: a relative POSIX path without ``..`` (anything else is refused)."""
    text = PurePosixPath(Path(rel).as_posix())
    if text.is_absolute() or ".." in text.parts or not text.parts:
        raise ValueError(f"not a relative output path: {rel!r}")
    return str(text)


def read_manifest(directory: str | Path) -> dict | None:
    """The manifest of ``directory``, or None (no manifest, or not one of ours)."""
    path = Path(directory) / MANIFEST
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    if not isinstance(data, dict) or data.get("format") != _FORMAT:
        return None
    files = data.get("files", [])
    dirs = data.get("dirs", [])
    if not isinstance(files, list) or not isinstance(dirs, list):
        return None
    try:
        data["files"] = sorted({relative(f) for f in files if isinstance(f, str)})
        data["dirs"] = sorted({relative(d) for d in dirs if isinstance(d, str)})
    except ValueError:
        return None
    return data


def new_manifest(tool: str, base: dict | None, meta: dict | None) -> dict:
    """A manifest for a run of ``tool``: empty, or continuing ``base`` (a resumed run's)."""
    data = {"format": _FORMAT, "tool": tool,
            "files": list(base["files"]) if base else [],
            "dirs": list(base["dirs"]) if base else [],
            "meta": dict(base.get("meta", {})) if base else {},
            "created": base.get("created") if base else time.strftime("%Y-%m-%d %H:%M:%S")}
    data["meta"].update(meta or {})
    return data


def write_manifest(directory: Path, data: dict) -> None:
    """Write ``data`` as ``directory``'s manifest, atomically (a reader sees the old one or
    the new one), through a fresh temporary file (a symlink planted beside it is never
    followed).

    Raises
    ------
    asdtrrt_ompl.files.OutputWriteError
        The manifest could not be written (a full disk, say); the old one stays.
    """
    write_atomic(directory / MANIFEST, json.dumps(data, indent=1, sort_keys=True) + "\n")


def add_file(data: dict, rel: str) -> None:
    """List ``rel`` (a :func:`relative` entry) and the directories above it in ``data``."""
    data["files"].append(rel)
    data["files"].sort()
    for parent in list(PurePosixPath(rel).parents)[:-1]:
        if str(parent) not in data["dirs"]:
            data["dirs"].append(str(parent))


def remove_listed(directory: Path) -> None:
    """Delete the files the manifest of ``directory`` (and those of the directories it
    lists) lists; then the listed directories left empty.  Nothing else is touched."""
    data = read_manifest(directory)
    if data is None:
        return
    for rel in data["dirs"]:
        sub = directory / rel
        if sub.is_dir() and not sub.is_symlink() and (sub / MANIFEST).exists():
            remove_listed(sub)
    for rel in data["files"]:
        p = directory / rel
        if p.is_symlink() or p.is_file():
            p.unlink()
    for rel in sorted(data["dirs"], key=lambda r: -r.count("/")):
        sub = directory / rel
        for name in (MANIFEST, MANIFEST_TMP):
            if (sub / name).is_file() or (sub / name).is_symlink():
                (sub / name).unlink()
        try:
            sub.rmdir()
        except OSError:
            pass  # not empty (a user's file) or gone: leave it


__all__ = ["MANIFEST", "MANIFEST_TMP", "add_file", "new_manifest", "read_manifest", "relative",
           "remove_listed", "write_manifest"]
