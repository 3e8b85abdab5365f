"""A study's table files: ``table.csv`` (rows as they are) and ``table.md`` (as the study lays
them out), both naming the command that made them; and the cells the family tables share
(:func:`column_numbers`, :func:`column_median`, :func:`number_text`)."""

from __future__ import annotations

import csv
import math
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
    with open(out / "table.csv", "w", newline="", encoding="utf-8") as f:
        f.write(f"# command: {command}\n")
        w = csv.DictWriter(f, fieldnames=list(rows[0]) if rows else [empty_header])
        w.writeheader()
        w.writerows(rows)
    lines = [f"Command: `{command}`", "", note, *markdown]
    (out / "table.md").write_text("\n".join(lines) + "\n", encoding="utf-8")


def column_numbers(frame, column: str):
    """A DataFrame column read as numbers, those that are (an empty array without the
    column)."""
    import numpy as np
    import pandas as pd

    if column not in frame:
        return np.array([])
    return pd.to_numeric(frame[column], errors="coerce").dropna().to_numpy(float)


def column_median(frame, column: str) -> float:
    """The median of a DataFrame column read as numbers (NaN without the column or a
    number in it)."""
    import numpy as np

    values = column_numbers(frame, column)
    return float(np.median(values)) if len(values) else math.nan


def number_text(value: float) -> str:
    """A ratio or time as a table cell: three decimals, a dash for NaN."""
    return "—" if value != value else f"{value:.3f}"


__all__ = ["column_median", "column_numbers", "number_text", "write_tables"]
