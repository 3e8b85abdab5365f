"""Point files that are plain arrays: NumPy's ``.npy`` and CSV, both read in chunks.

Each reader yields chunks of at most ``chunk`` points, float64 n×3 in the file's unit; bad
input is one :class:`~asdtrrt_ompl.errors.ProblemError` line naming the file.
"""

from __future__ import annotations

import re
import warnings
from collections.abc import Iterator
from pathlib import Path

import numpy as np

from asdtrrt_ompl.errors import ProblemError


def first_line(exc: BaseException) -> str:
    """An exception's first line, at most 160 characters (NumPy's advice on its own
    keywords, "; use `usecols` ...", cut off: it is not the user's)."""
    text = str(exc).strip()
    line = text.splitlines()[0] if text else type(exc).__name__
    line = line.split("; use `")[0]
    return line if len(line) <= 160 else line[:157] + "..."


def read_npy(path: Path, chunk: int) -> Iterator[np.ndarray]:
    """A numeric N×3 ``.npy`` array, its header checked first, read in chunks (never
    unpickled)."""
    with path.open("rb") as stream:
        magic = stream.read(6)
    if magic != b"\x93NUMPY":
        # np.load would take anything else for a pickle (and refuse it as one).
        kind = "an .npz archive" if magic.startswith(b"PK") else \
            "a pickle" if magic[:1] == b"\x80" else "not NumPy's format"
        raise ProblemError(f"{path}: not a .npy array file ({kind}): save the points with "
                           "numpy.save")
    with path.open("rb") as stream:
        try:
            version = np.lib.format.read_magic(stream)
            if version == (1, 0):
                shape, fortran, dtype = np.lib.format.read_array_header_1_0(stream)
            elif version == (2, 0):
                shape, fortran, dtype = np.lib.format.read_array_header_2_0(stream)
            else:                      # 3.0: only for non-Latin-1 field names
                raise ValueError(f"format version {version[0]}.{version[1]} is not read")
        except ValueError as exc:
            raise ProblemError(f"{path}: not a valid .npy header: {first_line(exc)}") from None
        offset = stream.tell()
    if dtype.hasobject:
        raise ProblemError(f"{path}: holds pickled Python objects, which are never loaded "
                           "(save a plain numeric N×3 array)")
    if len(shape) != 2 or shape[1] != 3:
        raise ProblemError(f"{path}: expected an N×3 array of points (x, y, z), got shape "
                           f"{tuple(shape)}")
    if dtype.kind not in "iuf":
        raise ProblemError(f"{path}: points must be real numbers, got dtype {dtype}")
    need = offset + shape[0] * 3 * dtype.itemsize
    size = path.stat().st_size
    if size < need:
        raise ProblemError(f"{path}: truncated: its header's shape {tuple(shape)} needs "
                           f"{need} bytes, the file holds {size}")
    yield from read_records(path, offset, shape[0], np.dtype((dtype, (3,))), chunk,
                            fortran=fortran)


def read_records(path: Path, offset: int, count: int, record: np.dtype, chunk: int, *,
                 fields: tuple[str, str, str] | None = None, fortran: bool = False
                 ) -> Iterator[np.ndarray]:
    """``count`` fixed-size records from byte ``offset`` on, as float64 n×3 chunks.

    ``record`` is one point: a subarray of 3 numbers, or a structured type whose ``fields``
    are x, y, z.  ``fortran``: a 3-column array stored column after column (a ``.npy`` in
    Fortran order).  The file is read a chunk at a time into fresh buffers rather than
    memory-mapped: a map's pages, once touched, count in the process's resident memory
    until the map is closed, and a scan of tens of millions of points would hold them all.
    """
    if count == 0:
        return
    with path.open("rb") as stream:
        if fortran:                    # x for every point, then y, then z
            item = record.base
            for start in range(0, count, chunk):
                n = min(chunk, count - start)
                columns = []
                for axis in range(3):
                    stream.seek(offset + (axis * count + start) * item.itemsize)
                    columns.append(np.fromfile(stream, dtype=item, count=n))
                yield np.stack(columns, axis=1).astype(float)
            return
        stream.seek(offset)
        for start in range(0, count, chunk):
            n = min(chunk, count - start)
            table = np.fromfile(stream, dtype=record, count=n)
            if len(table) < n:         # the file shrank while it was read
                raise ProblemError(f"{path}: truncated after {start + len(table)} of {count} "
                                   "points")
            if fields is None:
                yield table.astype(float)
            else:
                yield np.stack([table[f].astype(float) for f in fields], axis=1)


def read_csv(path: Path, chunk: int) -> Iterator[np.ndarray]:
    """Three comma-separated columns x, y, z, optionally one header line, ``#`` comments."""
    # One optional header line (e.g. "x,y,z"): the first line that is neither blank nor a
    # comment, if every field of it is a name (starts with a letter or a quote).
    skip = 0
    with path.open(encoding="utf-8") as stream:
        for number, line in enumerate(stream):
            text = line.split("#", 1)[0].strip()
            if not text:
                continue
            names = [v.strip() for v in text.split(",")]
            if all(v[:1].isalpha() or v[:1] in "\"'" for v in names) and not any(
                    _is_number(v) for v in names):
                skip = number + 1
            break
    rows = 0
    with path.open(encoding="utf-8") as stream:
        for _ in range(skip):
            stream.readline()
        while True:
            try:
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore", UserWarning)   # "input contained no data"
                    table = np.loadtxt(stream, delimiter=",", comments="#", ndmin=2,
                                       dtype=float, max_rows=chunk)
            except ValueError as exc:
                # NumPy counts rows within the chunk, skipping comments and blanks: from 0
                # in a conversion error, from 1 in "the number of columns changed".
                message = first_line(exc)
                base = rows + (0 if "columns changed" in message else 1)
                message = re.sub(r"at row (\d+)",
                                 lambda m, base=base: f"in data row {base + int(m[1])}",
                                 message)
                raise ProblemError(f"{path}: cannot read points: {message}") from None
            if not table.size:
                return
            if table.shape[1] != 3:
                raise ProblemError(f"{path}: expected an N×3 array of points (x, y, z), got "
                                   f"{table.shape[1]} columns")
            rows += len(table)
            yield table
            if len(table) < chunk:
                return


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


__all__ = ["first_line", "read_csv", "read_npy", "read_records"]
