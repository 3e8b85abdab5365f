"""A study's table files: ``table.csv`` (rows as they are) and ``table.md`` (as the study lays
them out), both naming the command that made them."""

from __future__ import annotations

import csv
from collections.abc import Sequence
from pathlib import Path


def write_tables(out: Path, rows: Sequence[dict], command: str, note: str,
                 markdown: Sequence[str], empty_header: str) -> None:
    """Write ``out/table.csv`` and ``out/table.md``.

    Parameters
    ----------
    rows : sequence of dict
        One row each, all with the same keys (the CSV's columns, in order).
    command : str
        The command line: the CSV's first line (a ``#`` comment) and the Markdown's first.
    note : str
        A paragraph under the command in ``table.md``.
    markdown : sequence of str
        The rest of ``table.md``, line by line.
    empty_header : str
        The CSV's one column when there is no row.
    """
    with open(out / "table.csv", "w", newline="") as f:
        f.write(f"# command: {command}\n")
        w = csv.DictWriter(f, fieldnames=list(rows[0]) if rows else [empty_header])
        w.writeheader()
        w.writerows(rows)
    lines = [f"Command: `{command}`", "", note, *markdown]
    (out / "table.md").write_text("\n".join(lines) + "\n")


__all__ = ["write_tables"]
