"""Stage, then rename into place: outputs made whole in a staging directory first.

A command whose outputs are only useful together (``asdtrrt plan``: the trajectory, its
summary, the pictures and the replay) writes them into a staging directory inside the
output directory (:data:`STAGING_PREFIX` and the pid), then renames each file into place,
claimed in the manifest just before.  A failure or a signal removes the staging directory;
the output directory is then as before, or (files moved already) lists them as a stopped
run's, which ``--force`` replaces.  A staging directory left by a killed run is ours by its name,
and ``--force`` clears it (:func:`remove_stale_staging`).
"""

from __future__ import annotations

import os
import shutil
from collections.abc import Callable
from pathlib import Path

from asdtrrt_ompl.files import TMP_PREFIX, write_error

#: Directories our tools write into before moving the files into place (a killed run may
#: leave one; what is in it is ours).
STAGING_PREFIX = ".asdtrrt-staging-"


def remove_stale_staging(root: Path) -> None:
    """Delete the staging directories and temporary files (ours by name) that a killed run
    left in ``root``."""
    for p in root.iterdir():
        if p.name.startswith(TMP_PREFIX) and (p.is_symlink() or p.is_file()):
            p.unlink()  # a temporary file a killed write left (a link is removed, not followed)
        elif p.name.startswith(STAGING_PREFIX) and p.is_dir() and not p.is_symlink():
            shutil.rmtree(p, ignore_errors=True)


def write_staged(outputs, write: Callable[[Path], object]) -> None:
    """Run ``write(directory)`` in a staging directory of ``outputs`` (an
    :class:`~asdtrrt_ompl.outputs.safe_dir.OutputDir`, locked), then move every file it made
    into place, each claimed first, with the normal modes (a writer using ``mkstemp`` leaves
    0600); the run is then complete.  A failure (a signal too) removes the staging directory
    and undoes the opening (:meth:`~asdtrrt_ompl.outputs.safe_dir.OutputDir.discard`)."""
    staging = outputs.root / f"{STAGING_PREFIX}{os.getpid()}"
    try:
        outputs.open()
        try:
            staging.mkdir()
        except OSError as exc:
            raise write_error(staging, exc) from None
        write(staging)
        mask = os.umask(0)
        os.umask(mask)
        for made in sorted(p for p in staging.rglob("*") if p.is_file()):
            os.chmod(made, 0o666 & ~mask)
            target = outputs.claim(made.relative_to(staging))
            try:
                os.replace(made, target)
            except OSError as exc:
                raise write_error(target, exc) from None
        shutil.rmtree(staging, ignore_errors=True)  # this run's own, now empty, directory
        outputs.set_status("complete")
    except BaseException:  # a signal too: the staging directory never stays
        shutil.rmtree(staging, ignore_errors=True)
        try:
            outputs.discard()
        except OSError:
            pass  # a full disk: the error being handled is what the user hears of
        raise


__all__ = ["STAGING_PREFIX", "remove_stale_staging", "write_staged"]
