"""Validation at the edge: read a YAML file safely and turn it into checked values.

Every failure raises :class:`ProblemError` whose message is one line naming the file, the
field (a dotted path such as ``robot.joints[2].lower``) and what was wrong.  Values shown in
a message are cut to about :data:`SHOWN_CHARS` characters (:func:`show`).

:func:`read_yaml` reads at most :data:`MAX_FILE_BYTES`, refuses binary files, duplicate keys
and documents that alias expansion would make larger than :data:`MAX_VALUES` values or
deeper than :data:`MAX_DEPTH` levels: a few kilobytes of nested aliases ("billion laughs")
would otherwise become gigabytes the first time anything walks or prints the value.
"""

from __future__ import annotations

import math
import reprlib
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

import yaml

from asdtrrt_ompl.errors import ProblemError
from asdtrrt_ompl.problem.user_names import name_fault

#: Largest problem or planner file read [bytes] (the shipped problems are ~10 kB).
MAX_FILE_BYTES = 2 * 1024 * 1024
#: Most YAML values (scalars, lists, mappings) a file may hold once aliases are expanded.
MAX_VALUES = 250_000
#: Deepest nesting of lists and mappings.
MAX_DEPTH = 40
#: Largest integer accepted anywhere (beyond it a float loses whole numbers).
MAX_INTEGER = 2**53
#: Values in messages are cut to this many characters.
SHOWN_CHARS = 80

#: The top-level key that tells each kind of problem file (see :func:`problem_kind_of`).
KIND_KEYS = {"roadway": "robot", "plane2d": "bounds", "family": "family"}
KIND_NAMES = {"roadway": "a roadway problem", "plane2d": "a 2-D map (plane2d)",
              "family": "a roadway family file"}


class _ShortRepr(reprlib.Repr):
    """``reprlib`` with bounded work for any value, including huge integers."""

    def __init__(self):
        super().__init__()
        self.maxlevel, self.maxlist, self.maxtuple, self.maxdict = 3, 8, 8, 4
        self.maxset = self.maxfrozenset = 4
        self.maxstring, self.maxother, self.maxlong = 60, 60, 40

    def repr_int(self, x, level):
        # repr() of an integer with more than 4300 digits raises ValueError (and costs
        # quadratic time before that): describe a big one instead of printing it.
        if x.bit_length() > 128:
            return f"<integer of about {int(x.bit_length() * math.log10(2)) + 1} digits>"
        return repr(x)


_REPR = _ShortRepr()


def show(value: Any) -> str:
    """``repr(value)`` cut to about :data:`SHOWN_CHARS` characters, in bounded time."""
    try:
        text = _REPR.repr(value)
    except Exception:                             # a value whose repr itself fails
        text = f"<{type(value).__name__}>"
    return text if len(text) <= SHOWN_CHARS else text[:SHOWN_CHARS - 3] + "..."


def _key_text(key: Any) -> str:
    """A mapping key as it appears in a dotted path (cut like :func:`show`)."""
    if isinstance(key, str):
        return key if len(key) <= 40 else key[:37] + "..."
    return show(key)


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
                               f"got {_type_name(data)}")
        self.data = data
        self.file = file
        self.path = path
        self._used: set[str] = set()

    # -- naming -------------------------------------------------------------------------
    def where(self, key: Any = None) -> str:
        if key is None:
            return self.path or "<top level>"
        key = _key_text(key)
        return f"{self.path}.{key}" if self.path else key

    def error(self, key: Any, message: str) -> ProblemError:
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
            raise self.error(key, f"expected a list, got {_type_name(value)}")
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
            raise self.error(key, f"expected a string, got {show(value)}")
        if choices is not None and value not in (choices := tuple(choices)):
            raise self.error(key, f"must be one of {', '.join(choices)}; got {show(value)}")
        return value

    def name(self, key: str, default: Any = ...) -> str:
        """A name a user gives (:func:`asdtrrt_ompl.problem.user_names.name_fault`)."""
        value = self.string(key, default)
        fault = name_fault(value)
        if fault is not None:
            raise self.error(key, fault)
        return value

    def boolean(self, key: str, default: Any = ...) -> bool:
        value = self.raw(key, default)
        if not isinstance(value, bool):
            raise self.error(key, f"expected true or false, got {show(value)}")
        return value

    def vector(self, key: str, length: int | None = None, default: Any = ..., *,
               positive: bool = False, bound: float | None = None) -> tuple[float, ...]:
        value = self.raw(key, default)
        return check_vector(value, self.file, self.where(key), length, positive=positive,
                            bound=bound)

    def file_path(self, key: str, base_dir: Path, default: Any = ...) -> Path | None:
        value = self.raw(key, default)
        if value is None:
            return None
        if not isinstance(value, str):
            raise self.error(key, f"expected a file name, got {show(value)}")
        try:
            path = (base_dir / value).resolve()
            found = path.is_file()
        except (OSError, ValueError) as exc:      # NUL in the name, name too long, a loop
            raise self.error(key, f"unusable file name {show(value)}: {_first_line(exc)}"
                             ) from None
        if not found:
            shown = str(path) if len(str(path)) <= 300 else show(str(path))
            raise self.error(key, f"file not found: {shown}")
        return path

    def reject_unknown(self) -> None:
        """Raise for any key that no accessor read (catches typos like ``lenght``)."""
        unknown = [k for k in self.data if k not in self._used]
        if unknown:
            raise self.error(unknown[0], "unknown field"
                             + (f" (known here: {', '.join(sorted(self._used))})"
                                if self._used else ""))


def _type_name(value: Any) -> str:
    return "nothing (an empty value)" if value is None else type(value).__name__


def _first_line(exc: BaseException) -> str:
    text = str(exc).strip()
    line = text.splitlines()[0] if text else type(exc).__name__
    return line if len(line) <= 160 else line[:157] + "..."


def check_number(value: Any, file: str, where: str, *, minimum: float | None = None,
                 maximum: float | None = None, positive: bool = False,
                 integer: bool = False) -> float:
    """Check one scalar; return it as float (or int when ``integer``).

    Integers beyond :data:`MAX_INTEGER` in magnitude are refused here (a float cannot hold
    them; ``float()`` of a 400-digit integer overflows).
    """
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ProblemError(f"{file}: {where}: expected a number, got {show(value)}")
    if isinstance(value, int) and abs(value) > MAX_INTEGER:
        raise ProblemError(f"{file}: {where}: {show(value)} is too large "
                           f"(at most {MAX_INTEGER:.3g} in magnitude)")
    if math.isnan(value) or math.isinf(value):
        raise ProblemError(f"{file}: {where}: must be finite, got {value!r}")
    if integer and value != int(value):
        raise ProblemError(f"{file}: {where}: expected an integer, got {value!r}")
    if integer and abs(value) > MAX_INTEGER:          # 1e300 is a whole number too
        raise ProblemError(f"{file}: {where}: {value!r} is too large "
                           f"(at most {MAX_INTEGER:.3g} in magnitude)")
    if positive and value <= 0:
        raise ProblemError(f"{file}: {where}: must be positive, got {value!r}")
    if minimum is not None and value < minimum:
        raise ProblemError(f"{file}: {where}: must be at least {minimum:g}, got {value!r}")
    if maximum is not None and value > maximum:
        raise ProblemError(f"{file}: {where}: must be at most {maximum:g}, got {value!r}")
    return int(value) if integer else float(value)


def check_vector(value: Any, file: str, where: str, length: int | None = None, *,
                 positive: bool = False, bound: float | None = None) -> tuple[float, ...]:
    """Check a list of numbers (of a given length, each at most ``bound`` in magnitude)."""
    if not isinstance(value, list | tuple):
        raise ProblemError(f"{file}: {where}: expected a list of numbers, got {show(value)}")
    if length is not None and len(value) != length:
        raise ProblemError(f"{file}: {where}: expected {length} numbers, got {len(value)}")
    return tuple(check_number(v, file, f"{where}[{i}]", positive=positive,
                              minimum=None if bound is None else -bound, maximum=bound)
                 for i, v in enumerate(value))


# -- reading ------------------------------------------------------------------------------
_Loader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
_MERGE_TAG = "tag:yaml.org,2002:merge"


def read_yaml(path: str | Path) -> tuple[Fields, Path]:
    """Read a YAML file into a top-level :class:`Fields`; one-line errors for everything.

    Refused: a missing or unreadable file, one over :data:`MAX_FILE_BYTES`, binary or
    non-UTF-8 content, YAML syntax errors, unsafe tags, duplicate keys (naming the key and
    both lines), recursive aliases, more than :data:`MAX_VALUES` values after alias
    expansion or nesting deeper than :data:`MAX_DEPTH`, and a top level that is not a mapping.
    """
    path = Path(path)
    try:
        if not path.is_file():
            raise ProblemError(f"{path}: file not found" if not path.exists()
                               else f"{path}: not a regular file")
        size = path.stat().st_size
        if size > MAX_FILE_BYTES:
            raise ProblemError(f"{path}: file too large ({size} bytes; a problem file may have "
                               f"at most {MAX_FILE_BYTES} bytes)")
        data = path.read_bytes()[:MAX_FILE_BYTES + 1]
    except OSError as exc:
        raise ProblemError(f"{path}: cannot read: {exc.strerror or _first_line(exc)}") from None
    if len(data) > MAX_FILE_BYTES:                # grew while we looked
        raise ProblemError(f"{path}: file too large (more than {MAX_FILE_BYTES} bytes)")
    nul = data.find(b"\x00")
    if nul >= 0:
        raise ProblemError(f"{path}: not a text file (a NUL byte at offset {nul}); "
                           "expected YAML")
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise ProblemError(f"{path}: not UTF-8 text (byte 0x{data[exc.start]:02x} at offset "
                           f"{exc.start}); expected YAML") from None
    value = _parse(text, str(path))
    if value is None:
        raise ProblemError(f"{path}: <top level>: the file is empty (expected a mapping)")
    return Fields(value, str(path)), path.parent


def _parse(text: str, file: str) -> Any:
    """Compose the node graph, check its expanded size and keys, then construct values."""
    loader = _Loader(text)
    try:
        try:
            node = loader.get_single_node()
            if node is None:
                return None
            _check_nodes(node, file)
            return loader.construct_document(node)
        except yaml.YAMLError as exc:
            mark = getattr(exc, "problem_mark", None)
            at = f" at line {mark.line + 1}" if mark is not None else ""
            problem = getattr(exc, "problem", None) or _first_line(exc)
            raise ProblemError(f"{file}: invalid YAML{at}: {problem}") from None
        except (ValueError, OverflowError, TypeError, RecursionError) as exc:
            # The constructors' own failures: an integer of over 4300 digits, a bad date,
            # an unhashable key.
            if isinstance(exc, ProblemError):
                raise
            raise ProblemError(f"{file}: invalid YAML value: {_first_line(exc)}") from None
    finally:
        loader.dispose()


def _check_nodes(root: yaml.Node, file: str) -> None:
    """Refuse duplicate keys, recursive aliases, too many values or too deep nesting.

    Works on the composed node graph, where an alias is a second reference to its anchor's
    node: each node's expanded size is computed once (memoised by identity), so a bomb is
    measured in time proportional to its text, not to its expansion.
    """
    sizes: dict[int, int] = {}
    active: set[int] = set()

    def line(node) -> int:
        return node.start_mark.line + 1

    def walk(node, where: str, depth: int) -> int:
        ident = id(node)
        if ident in sizes:
            return sizes[ident]
        if ident in active:
            raise ProblemError(f"{file}: {where or '<top level>'}: an alias refers to a "
                               f"value that contains it (recursive structure, line "
                               f"{line(node)})")
        if depth > MAX_DEPTH:
            raise ProblemError(f"{file}: {where or '<top level>'}: nested more than "
                               f"{MAX_DEPTH} levels deep (line {line(node)})")
        if isinstance(node, yaml.ScalarNode):
            _check_scalar(node, file, where)
        active.add(ident)
        total = 1
        if isinstance(node, yaml.SequenceNode):
            for i, child in enumerate(node.value):
                total += walk(child, f"{where}[{i}]", depth + 1)
                if total > MAX_VALUES:
                    break
        elif isinstance(node, yaml.MappingNode):
            seen: dict[Any, yaml.Node] = {}
            for key_node, value_node in node.value:
                name = _scalar_key(key_node)
                if name is not None:
                    if name in seen:
                        raise ProblemError(
                            f"{file}: {_join(where, name[1])}: duplicate key (at "
                            f"{_position(seen[name])} and {_position(key_node)}; YAML "
                            "would keep only the last)")
                    seen[name] = key_node
                total += walk(key_node, where, depth + 1)
                child = where if name is None else _join(where, name[1])
                total += walk(value_node, child, depth + 1)
                if total > MAX_VALUES:
                    break
        active.discard(ident)
        if total > MAX_VALUES:
            raise ProblemError(f"{file}: {where or '<top level>'}: more than {MAX_VALUES} "
                               "values once aliases are expanded (an alias bomb?)")
        sizes[ident] = total
        return total

    walk(root, "", 0)


#: Longest scalar accepted [characters], and most digits of an integer (2**53 has 16).
MAX_SCALAR_CHARS = 10_000
MAX_INTEGER_DIGITS = 30


def _check_scalar(node, file: str, where: str) -> None:
    """Refuse absurdly long scalars before they are constructed (with their field)."""
    text = node.value
    if len(text) > MAX_SCALAR_CHARS:
        raise ProblemError(f"{file}: {where or '<top level>'}: a value of {len(text)} "
                           f"characters (at most {MAX_SCALAR_CHARS}; line "
                           f"{node.start_mark.line + 1})")
    if node.tag == "tag:yaml.org,2002:int" and len(text) > MAX_INTEGER_DIGITS:
        raise ProblemError(f"{file}: {where or '<top level>'}: an integer of {len(text)} "
                           f"digits is too large (at most {MAX_INTEGER:.3g} in magnitude)")


def _position(node) -> str:
    mark = node.start_mark
    return f"line {mark.line + 1} column {mark.column + 1}"


def _scalar_key(node) -> tuple[str, Any] | None:
    """``(tag, comparable key)`` of a plain mapping key, None for merge and complex keys."""
    if not isinstance(node, yaml.ScalarNode) or node.tag == _MERGE_TAG:
        return None
    value = node.value
    if node.tag == "tag:yaml.org,2002:int":
        # 1, 01, 0x1 and 1_0 are spellings of the same integer key.
        try:
            value = int(value.replace("_", ""), 0)
        except ValueError:
            pass
    return node.tag, value


def _join(where: str, key: Any) -> str:
    key = _key_text(key)
    return f"{where}.{key}" if where else key


def problem_kind_of(top: Fields) -> str | None:
    """``"roadway"``, ``"plane2d"`` or ``"family"`` from the top-level keys (see
    :data:`KIND_KEYS`)."""
    for kind, key in KIND_KEYS.items():
        if top.has(key):
            return kind
    return None


def require_kind(top: Fields, kind: str, hint: str = "") -> None:
    """Raise one line when the file is the other kind of problem (instead of "missing robot").

    ``hint`` tells where the other kind goes, e.g. "check and benchmark/run.py take 2-D maps".
    """
    found = problem_kind_of(top)
    if found is None or found == kind:
        return
    raise ProblemError(f"{top.file}: <top level>: this is {KIND_NAMES[found]} (it has "
                       f"{KIND_KEYS[found]!r}), but {KIND_NAMES[kind]} (with "
                       f"{KIND_KEYS[kind]!r}) is needed here" + (f"; {hint}" if hint else ""))
