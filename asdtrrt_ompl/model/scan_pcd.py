"""PCD point files (PCL's format, v0.5-0.7): ``DATA ascii``, ``binary`` and
``binary_compressed``, read by our own reader.

Why not pypcd4: it reads the whole body into memory and trusts ``POINTS`` without comparing
it with the file, where a scan of any size must be read in chunks and a lying header
refused in one line.  Here a binary body is read a chunk of records at a time, an ASCII
body in chunks of rows, and a ``binary_compressed`` body (one LZF block, its
fields one after another) is decompressed whole — the format allows nothing else — with
``python-neo-lzf``.  ``POINTS`` (or ``WIDTH`` × ``HEIGHT``) must match the body exactly.

Points with a NaN coordinate are PCL's "no return" (organised clouds keep a NaN point per
missing return) and are skipped; any other non-finite value is refused by the caller.
"""

from __future__ import annotations

import io
import struct
import warnings
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from asdtrrt_ompl.errors import ProblemError
from asdtrrt_ompl.model.scan_arrays import first_line, read_records

#: Longest PCD header read [bytes] (a real one is a few hundred).
MAX_HEADER_BYTES = 64 * 1024
_TYPES = {("F", 4): "<f4", ("F", 8): "<f8", ("I", 1): "<i1", ("I", 2): "<i2",
          ("I", 4): "<i4", ("I", 8): "<i8", ("U", 1): "<u1", ("U", 2): "<u2",
          ("U", 4): "<u4", ("U", 8): "<u8"}


@dataclass(frozen=True)
class PcdHeader:
    """A PCD header: its fields, their numpy types and counts, POINTS, DATA, its length."""

    fields: tuple[str, ...]
    types: tuple[str, ...]
    counts: tuple[int, ...]
    points: int
    data: str
    length: int

    def record(self) -> np.dtype:
        """One point's record (fields renamed f0, f1, ...: PCL repeats ``_`` for padding)."""
        return np.dtype([(f"f{i}", t, (c,)) if c > 1 else (f"f{i}", t)
                         for i, (t, c) in enumerate(zip(self.types, self.counts, strict=True))])

    def xyz(self) -> list[int]:
        return [self.fields.index(c) for c in "xyz"]


def read_pcd_header(path: Path) -> PcdHeader:
    """Parse and check a PCD header (one line for any fault)."""
    entries: dict[str, list[str]] = {}
    with path.open("rb") as stream:
        head = stream.read(MAX_HEADER_BYTES)
    length = 0
    for raw in head.splitlines(keepends=True):
        length += len(raw)
        try:
            line = raw.decode("ascii").strip()
        except UnicodeDecodeError:
            raise ProblemError(f"{path}: not a PCD file: its header is not ASCII text"
                               ) from None
        if not line or line.startswith("#"):
            continue
        key, *values = line.split()
        entries[key.upper()] = values
        if key.upper() == "DATA":
            break
    else:
        raise ProblemError(f"{path}: not a PCD file: no DATA line in its first "
                           f"{MAX_HEADER_BYTES} bytes")
    for key in ("FIELDS", "SIZE", "TYPE", "WIDTH"):
        if key not in entries:
            raise ProblemError(f"{path}: not a PCD file: its header has no {key} line")
    fields = tuple(entries["FIELDS"])
    n = len(fields)
    counts = entries.get("COUNT", ["1"] * n)
    if not (len(entries["SIZE"]) == len(entries["TYPE"]) == len(counts) == n):
        raise ProblemError(f"{path}: PCD header: FIELDS, SIZE, TYPE and COUNT list "
                           f"{n}, {len(entries['SIZE'])}, {len(entries['TYPE'])} and "
                           f"{len(counts)} entries")
    try:
        sizes, counts = [int(v) for v in entries["SIZE"]], [int(v) for v in counts]
        width = int(entries["WIDTH"][0])
        height = int(entries.get("HEIGHT", ["1"])[0])
        points = int(entries.get("POINTS", [str(width * height)])[0])
    except (ValueError, IndexError):
        raise ProblemError(f"{path}: PCD header: SIZE, COUNT, WIDTH, HEIGHT and POINTS must "
                           "be integers") from None
    types = []
    for name, kind, size in zip(fields, entries["TYPE"], sizes, strict=True):
        if (kind.upper(), size) not in _TYPES:
            raise ProblemError(f"{path}: PCD field {name}: type {kind} of size {size} is not "
                               "one of F 4/8, I and U 1/2/4/8")
        types.append(_TYPES[kind.upper(), size])
    missing = [c for c in "xyz" if c not in fields]
    if missing:
        raise ProblemError(f"{path}: PCD has no field {' '.join(missing)} (FIELDS "
                           f"{' '.join(fields)})")
    for c in "xyz":
        if counts[fields.index(c)] != 1:
            raise ProblemError(f"{path}: PCD field {c} has COUNT {counts[fields.index(c)]}, "
                               "not 1")
    if min(counts) < 1 or width < 0 or height < 0 or points < 0:
        raise ProblemError(f"{path}: PCD header: COUNT must be positive and WIDTH, HEIGHT and "
                           "POINTS not negative")
    if points != width * height:
        raise ProblemError(f"{path}: PCD header: POINTS {points} is not WIDTH x HEIGHT "
                           f"({width} x {height})")
    data = (entries["DATA"] or [""])[0].lower()
    if data not in ("ascii", "binary", "binary_compressed"):
        raise ProblemError(f"{path}: PCD DATA {data!r} is not ascii, binary or "
                           "binary_compressed")
    return PcdHeader(fields, tuple(types), tuple(counts), points, data, length)


def read_pcd(path: Path, chunk: int) -> Iterator[np.ndarray]:
    """Chunks of a PCD file's points (float64 n×3, the file's unit; NaN points skipped)."""
    header = read_pcd_header(path)
    reader = {"ascii": _ascii, "binary": _binary, "binary_compressed": _compressed}
    for part in reader[header.data](path, header, chunk):
        keep = ~np.isnan(part).any(axis=1)
        yield part if keep.all() else part[keep]


def _binary(path: Path, header: PcdHeader, chunk: int) -> Iterator[np.ndarray]:
    record = header.record()
    body = path.stat().st_size - header.length
    held = body // record.itemsize
    if held != header.points:
        raise ProblemError(f"{path}: PCD header says POINTS {header.points}, the binary data "
                           f"holds {held} records of {record.itemsize} bytes"
                           + (" (truncated?)" if held < header.points else ""))
    names = tuple(f"f{i}" for i in header.xyz())
    yield from read_records(path, header.length, header.points, record, chunk, fields=names)


def _ascii(path: Path, header: PcdHeader, chunk: int) -> Iterator[np.ndarray]:
    starts = np.cumsum((0, *header.counts))
    columns = [int(starts[i]) for i in header.xyz()]
    rows = 0
    with path.open("rb") as raw:
        raw.seek(header.length)
        stream = io.TextIOWrapper(raw, encoding="ascii")
        while True:
            try:
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore", UserWarning)   # "input contained no data"
                    table = np.loadtxt(stream, dtype=float, ndmin=2, usecols=columns,
                                       max_rows=min(chunk, header.points - rows + 1))
            except (ValueError, UnicodeDecodeError) as exc:
                raise ProblemError(f"{path}: cannot read PCD point {rows + 1} or after: "
                                   f"{first_line(exc)}") from None
            rows += len(table)
            if rows > header.points:
                raise ProblemError(f"{path}: PCD header says POINTS {header.points}, the "
                                   "ASCII data has more rows")
            if not len(table):
                break
            yield table
    if rows != header.points:
        raise ProblemError(f"{path}: PCD header says POINTS {header.points}, the ASCII data "
                           f"has {rows} rows (truncated?)")


def _compressed(path: Path, header: PcdHeader, chunk: int) -> Iterator[np.ndarray]:
    record = header.record()
    with path.open("rb") as stream:
        stream.seek(header.length)
        sizes = stream.read(8)
        if len(sizes) < 8:
            raise ProblemError(f"{path}: truncated: no compressed PCD data after the header")
        packed, unpacked = struct.unpack("<II", sizes)
        if unpacked != header.points * record.itemsize:
            raise ProblemError(f"{path}: PCD header says POINTS {header.points} "
                               f"({header.points * record.itemsize} bytes), the compressed "
                               f"data says {unpacked} bytes")
        blob = stream.read(packed)
    if len(blob) < packed:
        raise ProblemError(f"{path}: truncated: the compressed PCD data needs {packed} bytes, "
                           f"the file holds {len(blob)}")
    if header.points == 0:
        return
    try:
        import lzf
    except ImportError:
        raise ProblemError(f"{path}: reading binary_compressed PCD needs the python-neo-lzf "
                           "package (pip install python-neo-lzf)") from None
    try:
        data = lzf.decompress(blob, unpacked)
    except ValueError as exc:
        raise ProblemError(f"{path}: corrupt compressed PCD data: {first_line(exc)}") from None
    if data is None or len(data) != unpacked:
        raise ProblemError(f"{path}: corrupt compressed PCD data: it does not decompress to "
                           f"{unpacked} bytes")
    del blob
    # Field after field, each for every point.
    offsets = np.cumsum([0] + [header.points * record[i].itemsize
                               for i in range(len(header.fields))])
    xyz = [np.frombuffer(data, dtype=header.types[i], count=header.points,
                         offset=int(offsets[i])) for i in header.xyz()]
    for start in range(0, header.points, chunk):
        yield np.stack([np.asarray(v[start:start + chunk], dtype=float) for v in xyz], axis=1)


__all__ = ["PcdHeader", "read_pcd", "read_pcd_header"]
