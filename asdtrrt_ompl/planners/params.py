"""Planner parameters, each declared once: name, default, valid range and meaning.

OMPL's C++ planners declare every parameter once with ``declareParam`` (name, setter,
getter, range); constructors, configuration files and benchmark settings all read that one
table.  The Python bindings cannot reach ``ParamSet`` (see ``docs/ompl-2.0.1-notes.md``), so
the suite's planners keep the same idea in Python: a :class:`ParamTable` of :class:`Param`
on the planner class (``PARAMS``), read by

* the constructor (keywords and their defaults, the attributes of the same names);
* :func:`~asdtrrt_ompl.planners.registry.make_planner` and the planner files' checks
  (unknown names and bad values are refused when a file is loaded, not at run time);
* the benchmark, which records every value in the database's planner settings;
* the class docstring (its parameter list is generated from the table).

A parameter that was renamed stays in its table's :attr:`ParamTable.renamed` (old name ->
new name): the constructor, :func:`~asdtrrt_ompl.planners.registry.make_planner` and the
planner files refuse the old name with a one-line hint naming the new one, rather than
silently treating it as unknown.
"""

from __future__ import annotations

import inspect
import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any

from asdtrrt_ompl.errors import PlannerParamError


@dataclass(frozen=True)
class Param:
    """One planner parameter.

    Attributes
    ----------
    name : str
        Keyword and attribute name (OMPL's name where OMPL has the parameter).
    default : object
        Value when not given.
    kind : type
        ``float``, ``int``, ``bool``, ``str`` or ``object`` (anything, not checked).
    doc : str
        What it means (one or a few sentences, shown in the class docstring).
    low, high : float, optional
        Bounds of a number (inclusive unless ``low_open``/``high_open``).
    choices : tuple of str
        Allowed values of a string.
    allow_inf : bool
        Whether +inf is a valid value of a float (NaN never is).
    """

    name: str
    default: Any
    kind: type
    doc: str
    low: float | None = None
    high: float | None = None
    low_open: bool = False
    high_open: bool = False
    choices: tuple[str, ...] = ()
    allow_inf: bool = False

    @property
    def rule(self) -> str:
        """The valid range in words, for error messages and docs."""
        if self.choices:
            return "one of " + ", ".join(repr(c) for c in self.choices)
        if self.kind is bool:
            return "true or false"
        if self.low is not None and self.high is not None:
            lo = "(" if self.low_open else "["
            hi = ")" if self.high_open else "]"
            return f"in {lo}{self.low:g}, {self.high:g}{hi}"
        if self.low is not None:
            return f"{'>' if self.low_open else '>='} {self.low:g}"
        if self.high is not None:
            return f"{'<' if self.high_open else '<='} {self.high:g}"
        return "any " + self.kind.__name__

    def coerce(self, value: Any) -> Any:
        """``value`` converted to :attr:`kind`; ValueError (one line) when it is not valid."""
        if self.kind is object:
            return value
        if self.kind is bool:
            if isinstance(value, bool | int) and value in (0, 1, True, False):
                return bool(value)
            raise ValueError(f"{self.name} must be true or false, got {value!r}")
        if self.kind is str:
            if not isinstance(value, str) or (self.choices and value not in self.choices):
                raise ValueError(f"{self.name} must be {self.rule}, got {value!r}")
            return value
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise ValueError(f"{self.name} must be a number, got {value!r}")
        if self.kind is int:
            if isinstance(value, float) and not value.is_integer():
                raise ValueError(f"{self.name} must be a whole number, got {value!r}")
            number = int(value)
        else:
            number = float(value)
            if math.isnan(number) or (math.isinf(number) and not (self.allow_inf and number > 0)):
                raise ValueError(f"{self.name} must be a finite number, got {value!r}")
        if not self._in_range(number):
            raise ValueError(f"{self.name} must be {self.rule}, got {value!r}")
        return number

    def _in_range(self, x: float) -> bool:
        if self.low is not None and (x < self.low or (self.low_open and x == self.low)):
            return False
        return not (self.high is not None
                    and (x > self.high or (self.high_open and x == self.high)))


class ParamTable:
    """The parameters of one planner class, in declaration order (and former names)."""

    def __init__(self, params: Iterable[Param], renamed: Mapping[str, str] | None = None):
        self._params = {p.name: p for p in params}
        self._renamed = dict(renamed or {})

    @property
    def renamed(self) -> Mapping[str, str]:
        """Former parameter names -> their current names (refused with a hint)."""
        return MappingProxyType(self._renamed)

    def __iter__(self):
        return iter(self._params.values())

    def __contains__(self, name: str) -> bool:
        return name in self._params

    def __getitem__(self, name: str) -> Param:
        return self._params[name]

    def names(self) -> tuple[str, ...]:
        return tuple(self._params)

    def defaults(self) -> dict[str, Any]:
        return {p.name: p.default for p in self}

    def refuse_renamed(self, owner: str, names: Iterable[str]) -> None:
        """PlannerParamError ``"<owner>: <old>: renamed to <new>"`` for a former name."""
        for name in names:
            if name in self.renamed:
                raise PlannerParamError(f"{owner}: {name}: renamed to {self.renamed[name]}")

    def check(self, owner: str, values: dict[str, Any]) -> dict[str, Any]:
        """Every value of ``values`` coerced; ValueError ``"<owner>: <name> must be ..."``.

        A former name is a PlannerParamError naming the new one (:meth:`refuse_renamed`).
        Any other unknown name is a TypeError, as for any unexpected keyword (listing the
        known ones).
        """
        self.refuse_renamed(owner, values)
        out = {}
        for key, value in values.items():
            if key not in self._params:
                raise TypeError(f"{owner}: unknown parameter {key!r} (known: "
                                 + ", ".join(self.names()) + ")")
            try:
                out[key] = self._params[key].coerce(value)
            except ValueError as exc:
                raise ValueError(f"{owner}: {exc}") from None
        return out

    def numpydoc(self) -> str:
        """The table as the ``Parameters`` entries of a NumPy-style docstring."""
        lines = []
        for p in self:
            kind = {"object": "object, optional"}.get(p.kind.__name__, p.kind.__name__)
            default = f"{p.default!r}" if p.kind is not object else "None"
            lines.append(f"{p.name} : {kind}")
            rule = "" if p.kind in (object, bool) else f" Valid: {p.rule}."
            lines.append(f"    {p.doc}{rule} Default: {default}.")
        return "\n".join(lines)

    def signature(self, leading: Iterable[inspect.Parameter] = ()) -> inspect.Signature:
        """A constructor signature ``(si, *, <params>)`` for :func:`inspect.signature`."""
        params = list(leading) + [
            inspect.Parameter(p.name, inspect.Parameter.KEYWORD_ONLY, default=p.default)
            for p in self]
        return inspect.Signature(params)


def declare(*params: Param, renamed: Mapping[str, str] | None = None) -> ParamTable:
    """A :class:`ParamTable` of ``params`` (names must be unique).

    ``renamed`` maps former names to current ones: each new name must be declared, and no
    former name may be declared again.
    """
    names = [p.name for p in params]
    if len(set(names)) != len(names):
        raise ValueError(f"duplicate parameter names in {names}")
    for old, new in (renamed or {}).items():
        if new not in names or old in names:
            raise ValueError(f"rename {old!r} -> {new!r}: {new!r} must be declared and "
                             f"{old!r} must not be")
    return ParamTable(params, renamed)


def numeric(name: str, default: float, doc: str, *, low: float | None = 0.0,
            high: float | None = None, low_open: bool = False, high_open: bool = False,
            allow_inf: bool = False) -> Param:
    """A float parameter (default: ``>= 0``)."""
    return Param(name, float(default), float, doc, low=low, high=high, low_open=low_open,
                 high_open=high_open, allow_inf=allow_inf)


def integer(name: str, default: int, doc: str, *, low: int | None = 0) -> Param:
    """An int parameter (default: ``>= 0``)."""
    return Param(name, int(default), int, doc, low=low)


def switch(name: str, default: bool, doc: str) -> Param:
    """A boolean parameter."""
    return Param(name, bool(default), bool, doc)


def choice(name: str, default: str, choices: tuple[str, ...], doc: str) -> Param:
    """A string parameter with fixed choices."""
    return Param(name, default, str, doc, choices=tuple(choices))


def anything(name: str, doc: str, default: Any = None) -> Param:
    """A parameter whose value is an object (not checked here)."""
    return Param(name, default, object, doc)

