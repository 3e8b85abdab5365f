"""PLY point files (``plyfile``): ``x y z`` of the ``vertex`` element, in any encoding.

When the first element is the vertex element, with numbers only (what scanners write), the
body is read a chunk at a time: binary as fixed-size records of the header's types, ASCII
as rows of text (``numpy.loadtxt``).  Any other layout is read by ``plyfile`` (its binary
bodies memory-mapped).  Other properties
and elements are ignored.  A header that declares more vertices than the body holds is
refused in one line.
"""

from __future__ import annotations

import io
import warnings
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import plyfile

from asdtrrt_ompl.errors import ProblemError
from asdtrrt_ompl.model.scan_arrays import first_line, read_records


def read_ply(path: Path, chunk: int) -> Iterator[np.ndarray]:
    """Chunks of a PLY file's vertices (float64 n×3, the file's unit)."""
    header, offset = _header(path)
    vertex = _vertex_element(path, header)
    first = header.elements[0].name == "vertex" and not any(
        isinstance(p, plyfile.PlyListProperty) for p in vertex.properties)
    if first and header.text:
        yield from _ascii_vertices(path, vertex, chunk)
        return
    if first:
        record = vertex.dtype(header.byte_order)
        need = offset + vertex.count * record.itemsize
        size = path.stat().st_size
        if size < need:
            raise ProblemError(f"{path}: truncated: the header declares {vertex.count} "
                               f"vertices ({need} bytes with the header), the file holds "
                               f"{size}")
        yield from read_records(path, offset, vertex.count, record, chunk,
                                fields=("x", "y", "z"))
        return
    try:
        ply = plyfile.PlyData.read(str(path))      # binary bodies are memory-mapped
    except plyfile.PlyParseError as exc:
        raise _parse_error(path, exc) from None
    data = ply["vertex"].data
    for start in range(0, len(data), chunk):
        part = data[start:start + chunk]
        yield np.stack([np.asarray(part[c], dtype=float) for c in "xyz"], axis=1)


def _header(path: Path):
    with path.open("rb") as stream:
        try:
            # plyfile's own header parser (what PlyData.read runs first), so that the
            # header is checked before any body is read.
            header = plyfile.PlyData._parse_header(stream)
            return header, stream.tell()
        except plyfile.PlyParseError as exc:
            raise _parse_error(path, exc) from None
        except UnicodeDecodeError:
            raise ProblemError(f"{path}: not a valid PLY file: the header is not ASCII "
                               "text") from None


def _parse_error(path: Path, exc: Exception) -> ProblemError:
    message = first_line(exc)
    what = "truncated" if "end-of-file" in message else "not a valid PLY file"
    return ProblemError(f"{path}: {what}: {message}")


def _vertex_element(path: Path, header):
    names = [e.name for e in header.elements]
    if "vertex" not in names:
        raise ProblemError(f"{path}: PLY has no vertex element (it has "
                           f"{', '.join(names) or 'none'})")
    vertex = header["vertex"]
    props = [p.name for p in vertex.properties]
    missing = [c for c in "xyz" if c not in props]
    if missing:
        raise ProblemError(f"{path}: PLY vertex element lacks propert"
                           f"{'y' if len(missing) == 1 else 'ies'} {' '.join(missing)}")
    for c in "xyz":
        if isinstance(vertex.ply_property(c), plyfile.PlyListProperty):
            raise ProblemError(f"{path}: PLY vertex property {c} is a list, not a number")
    return vertex


def _ascii_vertices(path: Path, vertex, chunk: int) -> Iterator[np.ndarray]:
    names = [p.name for p in vertex.properties]
    columns = [names.index(c) for c in "xyz"]
    count, rows = vertex.count, 0
    with path.open("rb") as raw:
        plyfile.PlyData._parse_header(raw)            # to the first byte of the body
        stream = io.TextIOWrapper(raw, encoding="ascii", errors="strict")
        while rows < count:
            want = min(chunk, count - rows)
            try:
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore", UserWarning)   # "input contained no data"
                    table = np.loadtxt(stream, dtype=float, ndmin=2, max_rows=want,
                                       comments=None)
            except (ValueError, UnicodeDecodeError) as exc:
                raise ProblemError(f"{path}: cannot read vertex {rows + 1} or after: "
                                   f"{first_line(exc)}") from None
            if len(table) and table.shape[1] != len(names):
                raise ProblemError(f"{path}: vertex rows have {table.shape[1]} values, the "
                                   f"header declares {len(names)} properties")
            if len(table) < want:
                raise ProblemError(f"{path}: truncated: the header declares {count} vertices, "
                                   f"the file holds {rows + len(table)}")
            rows += len(table)
            yield table[:, columns]


__all__ = ["read_ply"]
