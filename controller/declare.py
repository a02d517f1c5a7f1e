"""Declared parameters: one declaration (range, unit, doc, source) and one checker.

Every tunable number or choice of i24sim is declared once, next to its default, with
:func:`param` (a dataclass field carrying a :class:`Param` in its metadata), and checked by one
function, :func:`check_value`. Its users: the scenario tables (``scenarios/tables.py``), every
controller's ``Params`` (:class:`~.params.ControllerParams` and the plug-ins'), and the network
facts (``sumo_net/facts.py``). A frozen ``Params`` dataclass checks itself with
:func:`check_fields` in ``__post_init__``, so a value is rejected the same way whether it comes
from a scenario file or from Python::

    ParamError: ControllerParams.h_des = 0 (must be in (0, 10] s)
    ScenarioError: scenarios/x.toml: controller.params.h_des = 0 (must be in (0, 10] s)

Pure Python, no SUMO: the lowest layer, so every package above can import it.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import types
import typing
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

#: The metadata key of a field's :class:`Param`.
PARAM = "param"


class ParamError(ValueError):
    """A value outside its declaration; the message is one line ``key = value (rule)``."""


def number_text(x: float) -> str:
    """A bound as errors print it: ``10`` for 10.0, ``0.5`` for 0.5."""
    return str(int(x)) if float(x).is_integer() else f"{x:g}"


@dataclass(frozen=True)
class Param:
    """The declaration of one parameter: its allowed values, unit, meaning and origin.

    Attributes:
        lo: lower bound, or None.
        hi: upper bound, or None.
        lo_open: whether ``lo`` itself is out of range.
        hi_open: whether ``hi`` itself is out of range.
        choices: the allowed strings (of a string, or of each element of a tuple), or None.
        unit: unit of the value (``"s"``, ``"m/s^2"``; ``"[s, factor]"`` for arrays: not printed
            after the range).
        doc: what it means, one line.
        source: where the default comes from (``"Table III"``), if anywhere.
        path: whether the value (a string) is a file path; a scenario's relative path is then
            resolved against the scenario file's folder when the run starts (by the coupling).
    """

    lo: float | None = None
    hi: float | None = None
    lo_open: bool = False
    hi_open: bool = False
    choices: tuple[str, ...] | None = None
    unit: str = ""
    doc: str = ""
    source: str = ""
    path: bool = False

    def allowed(self) -> str:
        """The allowed values without a verb: ``[0, 3600] s``, ``> 0``, ``a | b``, or ``""``."""
        if self.choices:
            return " | ".join(self.choices)
        if self.lo is None and self.hi is None:
            return ""
        return self.rule().removeprefix("must be ").removeprefix("in ")

    def describe(self) -> str:
        """The doc, and the source after a comma when there is one (for tables of keys)."""
        return f"{self.doc}, {self.source}" if self.doc and self.source else self.doc or self.source

    def rule(self) -> str:
        """The range as errors print it: ``must be in [0, 3600] s``, ``must be >= 0``."""
        unit = f" {self.unit}" if self.unit and not self.unit.startswith("[") else ""
        lo, hi = self.lo, self.hi
        if lo is not None and hi is not None:
            left = "(" if self.lo_open else "["
            right = ")" if self.hi_open else "]"
            return f"must be in {left}{number_text(lo)}, {number_text(hi)}{right}{unit}"
        if lo is not None:
            return f"must be {'>' if self.lo_open else '>='} {number_text(lo)}{unit}"
        if hi is not None:
            return f"must be {'<' if self.hi_open else '<='} {number_text(hi)}{unit}"
        return "invalid"

    def number(self, value: Any, key: str) -> float:
        """``value`` as a float, if it is a finite number within the range.

        Raises:
            ParamError: ``key = value (must be ...)``.
        """
        if isinstance(value, bool) or not isinstance(value, int | float) or math.isnan(value):
            raise ParamError(f"{key} = {value!r} (must be a number)")
        lo, hi = self.lo, self.hi
        bad_lo = lo is not None and (value <= lo if self.lo_open else value < lo)
        bad_hi = hi is not None and (value >= hi if self.hi_open else value > hi)
        if bad_lo or bad_hi:
            raise ParamError(f"{key} = {value!r} ({self.rule()})")
        if not math.isfinite(value):
            raise ParamError(f"{key} = {value!r} (must be finite)")
        return float(value)


#: The declaration of a field declared without one: any value of its type.
UNDECLARED = Param()


def param(
    default: Any,
    *,
    lo: float | None = None,
    hi: float | None = None,
    lo_open: bool = False,
    hi_open: bool = False,
    choices: Sequence[str] | None = None,
    unit: str = "",
    doc: str = "",
    source: str = "",
    path: bool = False,
) -> Any:
    """A dataclass field with its :class:`Param` (the arguments but ``default`` are its fields).

    A ``dict`` or ``list`` default becomes a ``default_factory`` of a copy.
    """
    spec = Param(
        lo=lo,
        hi=hi,
        lo_open=lo_open,
        hi_open=hi_open,
        choices=tuple(choices) if choices is not None else None,
        unit=unit,
        doc=doc,
        source=source,
        path=path,
    )
    meta = {PARAM: spec}
    if isinstance(default, dict | list):
        return dataclasses.field(default_factory=lambda: type(default)(default), metadata=meta)
    return dataclasses.field(default=default, metadata=meta)


def declared(f: dataclasses.Field) -> Param:
    """The :class:`Param` of a dataclass field (:data:`UNDECLARED` if it has none)."""
    return f.metadata.get(PARAM, UNDECLARED)


def leaf_type(tp: Any) -> Any:
    """``float`` of ``float | None``, ``tuple`` of ``tuple[str, ...]``, ``dict`` of ``dict``."""
    if isinstance(tp, types.UnionType) or typing.get_origin(tp) is typing.Union:
        tp = typing.get_args(tp)[0]
    return typing.get_origin(tp) or tp


def _is_array(value: Any) -> bool:
    return isinstance(value, Sequence) and not isinstance(value, str)


def _check_string(value: Any, spec: Param, key: str) -> str:
    if not isinstance(value, str):
        raise ParamError(f"{key} = {value!r} (must be a string)")
    if spec.choices and value not in spec.choices:
        raise ParamError(f"{key} = {value!r} (must be one of {', '.join(spec.choices)})")
    return value


def _check_array(tp: type, value: Any, spec: Param, key: str) -> list | tuple:
    if not _is_array(value):
        raise ParamError(f"{key} must be an array")
    if spec.choices:
        for item in value:
            if item not in spec.choices:
                raise ParamError(f"{key} = {item!r} (must be among {', '.join(spec.choices)})")
    if tp is tuple:
        return tuple(value)
    return [list(v) if _is_array(v) else v for v in value]


def check_value(tp: Any, value: Any, spec: Param, key: str) -> Any:
    """The one checker: ``value`` converted to ``tp`` if it is allowed by ``spec``.

    Args:
        tp: the field's type: ``bool``, ``int``, ``float`` (ints become floats), ``str``,
            ``dict``, ``list`` or ``tuple`` (or a union/generic of one, see :func:`leaf_type`).
        value: the value to check.
        spec: its declaration.
        key: how errors name it (``"controller.params.h_des"``, ``"ControllerParams.h_des"``).

    Raises:
        ParamError: one line naming ``key``, the value and the rule.
    """
    tp = leaf_type(tp)
    if tp is bool:
        if not isinstance(value, bool):
            raise ParamError(f"{key} = {value!r} (must be true or false)")
        return value
    if tp is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ParamError(f"{key} = {value!r} (must be an integer)")
        spec.number(value, key)
        return value
    if tp is float:
        return spec.number(value, key)
    if tp is str:
        return _check_string(value, spec, key)
    if tp is dict:
        if not isinstance(value, Mapping):
            raise ParamError(f"{key} must be a table")
        return dict(value)
    if tp is list or tp is tuple:
        return _check_array(tp, value, spec, key)
    raise TypeError(f"{key}: unsupported field type {tp!r}")


@functools.cache
def field_types(cls: type) -> dict[str, Any]:
    """The resolved type of every field of dataclass ``cls`` (cached per class)."""
    hints = typing.get_type_hints(cls)
    return {f.name: hints[f.name] for f in dataclasses.fields(cls)}


def check_fields(obj: Any) -> None:
    """Check (and convert in place) every field of a frozen dataclass against its declaration.

    For a ``Params`` dataclass's ``__post_init__``: ints of ``float`` fields are stored as
    floats, arrays of ``tuple`` fields as tuples.

    Raises:
        ParamError: ``Class.field = value (rule)``.
    """
    cls = type(obj)
    types_ = field_types(cls)
    for f in dataclasses.fields(obj):
        value = getattr(obj, f.name)
        converted = check_value(types_[f.name], value, declared(f), f"{cls.__name__}.{f.name}")
        if converted is not value:
            object.__setattr__(obj, f.name, converted)
