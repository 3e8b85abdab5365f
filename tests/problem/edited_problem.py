"""Problem files edited for a test (not a test file): the problem tests import it."""

from __future__ import annotations

from pathlib import Path

import yaml


def write_edited(source: Path, edit, out: Path) -> Path:
    """Write ``source`` (a problem file) to ``out`` after ``edit`` (called with its parsed
    content, changes it in place); returns ``out``."""
    data = yaml.safe_load(source.read_text())
    edit(data)
    out.write_text(yaml.safe_dump(data, sort_keys=False))
    return out
