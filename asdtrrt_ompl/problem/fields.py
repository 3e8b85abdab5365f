"""Validation at the edge: turn a parsed YAML mapping into checked values.

Every failure raises :class:`ProblemError` whose message is one line naming the file, the
field (a dotted path such as ``robot.joints[2].lower``) and what was wrong.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

import yaml

from asdtrrt_ompl.errors import ProblemError


class Fields:
    """A cursor over one mapping of a YAML file, which knows its own dotted path.

    Parameters
    ----------
    data : Mapping
        The mapping to read.
    file : str
        The file name, for messages.
    path : str
        Dotted path of this mapping inside the file ("" for the top level).
    """

    def __init__(self, data: Any, file: str, path: str = ""):
        if not isinstance(data, Mapping):
            raise ProblemError(f"{file}: {path or '<top level>'}: expected a mapping, "
                               f"got {type(data).__name__}")
        self.data = data
        self.file = file
        self.path = path
        self._used: set[str] = set()

    # -- naming -------------------------------------------------------------------------
    def where(self, key: str | None = None) -> str:
        if key is None:
            return self.path or "<top level>"
        return f"{self.path}.{key}" if self.path else key

    def error(self, key: str | None, message: str) -> ProblemError:
        return ProblemError(f"{self.file}: {self.where(key)}: {message}")

    # -- access -------------------------------------------------------------------------
    def has(self, key: str) -> bool:
        return key in self.data

    def raw(self, key: str, default: Any = ...):
        self._used.add(key)
        if key not in self.data:
            if default is ...:
                raise self.error(key, "missing required field")
            return default
        return self.data[key]

    def sub(self, key: str, default: Any = ...) -> Fields:
        value = self.raw(key, default)
        return Fields(value, self.file, self.where(key))

    def items(self, key: str, default: Any = ...) -> list[Fields]:
        value = self.raw(key, default)
        if not isinstance(value, list):
            raise self.error(key, f"expected a list, got {type(value).__name__}")
        return [Fields(v, self.file, f"{self.where(key)}[{i}]") for i, v in enumerate(value)]

    def number(self, key: str, default: Any = ..., *, minimum: float | None = None,
               maximum: float | None = None, positive: bool = False,
               integer: bool = False) -> float:
        value = self.raw(key, default)
        return check_number(value, self.file, self.where(key), minimum=minimum,
                            maximum=maximum, positive=positive, integer=integer)

    def string(self, key: str, default: Any = ..., *, choices: Iterable[str] | None = None
               ) -> str:
        value = self.raw(key, default)
        if not isinstance(value, str):
            raise self.error(key, f"expected a string, got {type(value).__name__}")
        if choices is not None and value not in (choices := tuple(choices)):
            raise self.error(key, f"must be one of {', '.join(choices)}; got {value!r}")
        return value

    def boolean(self, key: str, default: Any = ...) -> bool:
        value = self.raw(key, default)
        if not isinstance(value, bool):
            raise self.error(key, f"expected true or false, got {value!r}")
        return value

    def vector(self, key: str, length: int | None = None, default: Any = ..., *,
               positive: bool = False) -> tuple[float, ...]:
        value = self.raw(key, default)
        return check_vector(value, self.file, self.where(key), length, positive=positive)

    def file_path(self, key: str, base_dir: Path, default: Any = ...) -> Path | None:
        value = self.raw(key, default)
        if value is None:
            return None
        if not isinstance(value, str):
            raise self.error(key, f"expected a file name, got {type(value).__name__}")
        path = (base_dir / value).resolve()
        if not path.is_file():
            raise self.error(key, f"file not found: {path}")
        return path

    def reject_unknown(self) -> None:
        """Raise for any key that no accessor read (catches typos like ``lenght``)."""
        unknown = [k for k in self.data if k not in self._used]
        if unknown:
            raise self.error(str(unknown[0]), "unknown field"
                             + (f" (known here: {', '.join(sorted(self._used))})"
                                if self._used else ""))


def check_number(value: Any, file: str, where: str, *, minimum: float | None = None,
                 maximum: float | None = None, positive: bool = False,
                 integer: bool = False) -> float:
    """Check one scalar; return it as float (or int when ``integer``)."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ProblemError(f"{file}: {where}: expected a number, got {value!r}")
    if math.isnan(value) or math.isinf(value):
        raise ProblemError(f"{file}: {where}: must be finite, got {value!r}")
    if integer and value != int(value):
        raise ProblemError(f"{file}: {where}: expected an integer, got {value!r}")
    if positive and value <= 0:
        raise ProblemError(f"{file}: {where}: must be positive, got {value!r}")
    if minimum is not None and value < minimum:
        raise ProblemError(f"{file}: {where}: must be at least {minimum}, got {value!r}")
    if maximum is not None and value > maximum:
        raise ProblemError(f"{file}: {where}: must be at most {maximum}, got {value!r}")
    return int(value) if integer else float(value)


def check_vector(value: Any, file: str, where: str, length: int | None = None, *,
                 positive: bool = False) -> tuple[float, ...]:
    """Check a list of numbers (of a given length); return it as a tuple of floats."""
    if not isinstance(value, list | tuple):
        raise ProblemError(f"{file}: {where}: expected a list of numbers, got {value!r}")
    if length is not None and len(value) != length:
        raise ProblemError(f"{file}: {where}: expected {length} numbers, got {len(value)}")
    return tuple(check_number(v, file, f"{where}[{i}]", positive=positive)
                 for i, v in enumerate(value))


def read_yaml(path: str | Path) -> tuple[Fields, Path]:
    """Read a YAML file into a top-level :class:`Fields`; clear errors for I/O and syntax."""
    path = Path(path)
    if not path.is_file():
        raise ProblemError(f"{path}: file not found")
    try:
        data = yaml.safe_load(path.read_text())
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        at = f" at line {mark.line + 1}" if mark is not None else ""
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise ProblemError(f"{path}: invalid YAML{at}: {problem}") from None
    return Fields(data, str(path)), path.parent
