"""Turning raw scenario mappings into validated dataclasses, with one-line errors.

:func:`build` is generic over dataclass field metadata (``lo``, ``hi``, ``lo_open``,
``hi_open``, ``choices``, ``unit``, ``doc``, as made by ``tables._f`` and by
:func:`i24sim.controller.protocol.param`): it converts every value to its field's type, checks
its range or choices, and rejects unknown keys. Rules across fields live in the ``check_*``
functions below; a dataclass names its rule in a ``_scenario_check`` class variable, so this
module knows nothing of the scenario tables (they import it, not the other way round).

Every error is a :class:`ScenarioError` of one line naming the file, the key and the range::

    ScenarioError: scenarios/x.toml: tse.delay_s = -5 (must be in [0, 3600] s)
"""

from __future__ import annotations

import dataclasses
import math
import types
import typing
from collections.abc import Callable, Mapping, Sequence
from typing import Any

from i24sim.controller.registry import controller_class
from i24sim.controller.stateful import DEVIATIONS

from .errors import ScenarioError

#: A dataclass's rule across its fields: ``check(obj, where, prefix)`` raises a
#: :class:`ScenarioError` or returns the object (possibly a normalized copy).
Check = Callable[[Any, str, str], Any]

#: The ``controller.kind`` configured by the ``[controller]`` keys themselves.
TWO_LAYER = "two_layer"

_LC_PARAMS = {
    "lcStrategic": (0.0, 100.0),
    "lcCooperative": (0.0, 1.0),
    "lcSpeedGain": (0.0, 100.0),
    "lcKeepRight": (0.0, 100.0),
    "lcAssertive": (0.0, 100.0),
    "lcImpatience": (-1.0, 1.0),
    "lcLookaheadLeft": (0.0, 100.0),
    "lcSpeedGainRight": (0.0, 100.0),
    "lcSigma": (0.0, 1.0),
    "lcAccelLat": (0.0, 10.0),
    "lcMaxSpeedLatStanding": (0.0, 10.0),
    "lcPushy": (0.0, 1.0),
    "lcOvertakeRight": (0.0, 1.0),
}


# ---- values ------------------------------------------------------------------------------------


def _num(x: float) -> str:
    return str(int(x)) if float(x).is_integer() else f"{x:g}"


def _one_line(exc: BaseException) -> str:
    return "; ".join(line.strip() for line in str(exc).splitlines() if line.strip())


def range_text(meta: Mapping[str, Any]) -> str:
    """The allowed range of a field's metadata, as in errors: ``must be in [0, 1] s``."""
    lo, hi = meta.get("lo"), meta.get("hi")
    unit = f" {meta['unit']}" if meta.get("unit") and not meta["unit"].startswith("[") else ""
    if lo is not None and hi is not None:
        left = "(" if meta.get("lo_open") else "["
        right = ")" if meta.get("hi_open") else "]"
        return f"must be in {left}{_num(lo)}, {_num(hi)}{right}{unit}"
    if lo is not None:
        return f"must be {'>' if meta.get('lo_open') else '>='} {_num(lo)}{unit}"
    if hi is not None:
        return f"must be {'<' if meta.get('hi_open') else '<='} {_num(hi)}{unit}"
    return "invalid"


def check_number(value: Any, meta: Mapping[str, Any], where: str, key: str) -> float:
    """``value`` as a float, if it is a number within the range of ``meta``."""
    if isinstance(value, bool) or not isinstance(value, int | float) or math.isnan(value):
        raise ScenarioError(f"{where}: {key} = {value!r} (must be a number)")
    lo, hi = meta.get("lo"), meta.get("hi")
    bad_lo = lo is not None and (value <= lo if meta.get("lo_open") else value < lo)
    bad_hi = hi is not None and (value >= hi if meta.get("hi_open") else value > hi)
    if bad_lo or bad_hi:
        raise ScenarioError(f"{where}: {key} = {value!r} ({range_text(meta)})")
    return float(value)


def _is_array(value: Any) -> bool:
    return isinstance(value, Sequence) and not isinstance(value, str)


def _convert(tp: Any, value: Any, meta: Mapping[str, Any], where: str, key: str) -> Any:
    """Validate and convert one leaf value."""
    if tp is bool:
        if not isinstance(value, bool):
            raise ScenarioError(f"{where}: {key} = {value!r} (must be true or false)")
        return value
    if tp is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ScenarioError(f"{where}: {key} = {value!r} (must be an integer)")
        check_number(value, meta, where, key)
        return value
    if tp is float:
        return check_number(value, meta, where, key)
    if tp is str:
        if not isinstance(value, str):
            raise ScenarioError(f"{where}: {key} = {value!r} (must be a string)")
        choices = meta.get("choices")
        if choices and value not in choices:
            raise ScenarioError(f"{where}: {key} = {value!r} (must be one of {', '.join(choices)})")
        return value
    if tp is dict:
        if not isinstance(value, Mapping):
            raise ScenarioError(f"{where}: {key} must be a table")
        return dict(value)
    if tp is list:
        if not _is_array(value):
            raise ScenarioError(f"{where}: {key} must be an array")
        return [list(v) if _is_array(v) else v for v in value]
    if tp is tuple:
        if not _is_array(value):
            raise ScenarioError(f"{where}: {key} must be an array")
        return tuple(value)
    raise TypeError(f"unsupported field type {tp!r}")


def _leaf_type(tp: Any) -> Any:
    """``float`` of ``float | None``, ``tuple`` of ``tuple[float, ...]``, ..."""
    if isinstance(tp, types.UnionType) or typing.get_origin(tp) is typing.Union:
        tp = typing.get_args(tp)[0]
    return typing.get_origin(tp) or tp


# ---- dataclasses -------------------------------------------------------------------------------


def _field_values(cls: type, raw: Mapping[str, Any], where: str, prefix: str) -> dict[str, Any]:
    """The converted values of the keys of ``raw`` (nested dataclasses built)."""
    hints = typing.get_type_hints(cls)
    fields = {f.name: f for f in dataclasses.fields(cls) if not f.metadata.get("internal")}
    unknown = sorted(set(raw) - set(fields))
    if unknown:
        allowed = ", ".join(sorted(fields)) or "none"
        raise ScenarioError(
            f"{where}: unknown key {prefix}{unknown[0]} (allowed in "
            f"{prefix.rstrip('.') or 'the top level'}: {allowed})"
        )
    values = {}
    for name, f in fields.items():
        if name not in raw:
            continue
        tp = _leaf_type(hints[name])
        if dataclasses.is_dataclass(tp):
            if not isinstance(raw[name], Mapping):
                raise ScenarioError(f"{where}: {prefix}{name} must be a table")
            values[name] = build(tp, raw[name], where, f"{prefix}{name}.")
        else:
            values[name] = _convert(tp, raw[name], f.metadata, where, f"{prefix}{name}")
    return values


def _construct(cls: type, values: Mapping[str, Any], where: str, prefix: str) -> Any:
    """``cls(**values)``, a ``ValueError`` of its ``__post_init__`` made a one-line error."""
    try:
        return cls(**values)
    except ScenarioError:
        raise
    except ValueError as exc:
        raise ScenarioError(
            f"{where}: {prefix.rstrip('.') or 'scenario'}: {_one_line(exc)}"
        ) from None


def build(cls: type, raw: Mapping[str, Any], where: str, prefix: str) -> Any:
    """Build a (nested) dataclass from a raw mapping, rejecting unknown keys.

    Args:
        cls: the dataclass; its fields' metadata give the ranges and choices, its
            ``_scenario_check`` class variable (a :data:`Check`, optional) the rules across
            fields. Fields with ``metadata={"internal": True}`` are not keys.
        raw: key -> value, as read from TOML (tables for nested dataclasses).
        where: what the errors name first (the file, and the ``--set`` overrides).
        prefix: the dotted key of ``cls`` in the file (``"tse."``; ``""`` at the top level).

    Raises:
        ScenarioError: one line, for an unknown key or an invalid value.
    """
    obj = _construct(cls, _field_values(cls, raw, where, prefix), where, prefix)
    check = getattr(cls, "_scenario_check", None)
    return obj if check is None else check(obj, where, prefix)


def set_dotted(raw: dict[str, Any], key: str, value: Any, origin: str) -> None:
    """Set ``raw["a"]["b"] = value`` for ``key = "a.b"`` (creating tables on the way)."""
    parts = key.split(".")
    node = raw
    for part in parts[:-1]:
        child = node.get(part)
        if child is None:
            child = node[part] = {}
        if not isinstance(child, dict):
            raise ScenarioError(f"{origin}: {key}: {part} is not a table")
        node = child
    node[parts[-1]] = value


# ---- rules across fields -----------------------------------------------------------------------


def check_demand(obj: Any, where: str, prefix: str) -> Any:
    """Ramp tables in range; the profile is ``[[time_s, factor], ...]`` in time order."""
    meta = {f.name: f.metadata for f in dataclasses.fields(obj)}
    for table in ("on_ramp_vph", "off_ramp_share"):
        for ramp, value in getattr(obj, table).items():
            check_number(value, meta[table], where, f"{prefix}{table}.{ramp}")
    prof = obj.profile
    if not prof or any(len(p) != 2 for p in prof):
        raise ScenarioError(f"{where}: {prefix}profile must be [[time_s, factor], ...]")
    for t, factor in prof:
        check_number(t, {"lo": 0.0}, where, f"{prefix}profile time")
        check_number(factor, {"lo": 0.0, "hi": 3.0}, where, f"{prefix}profile factor")
    times = [p[0] for p in prof]
    if times != sorted(times):
        raise ScenarioError(f"{where}: {prefix}profile times must increase")
    return obj


def check_drivers(obj: Any, where: str, prefix: str) -> Any:
    """Known SUMO lane-change parameters, each in its range."""
    for name, value in obj.lc.items():
        if name not in _LC_PARAMS:
            raise ScenarioError(
                f"{where}: unknown key {prefix}lc.{name} (allowed: {', '.join(_LC_PARAMS)})"
            )
        lo, hi = _LC_PARAMS[name]
        check_number(value, {"lo": lo, "hi": hi}, where, f"{prefix}lc.{name}")
    return obj


def check_lane_changes(obj: Any, where: str, prefix: str) -> Any:
    """Every probability fit is three finite numbers."""
    for name in ("cut_in_slow", "cut_in_fast", "cut_out"):
        coeffs = getattr(obj, name)
        if len(coeffs) != 3 or not all(
            isinstance(c, int | float) and not isinstance(c, bool) and math.isfinite(c)
            for c in coeffs
        ):
            raise ScenarioError(
                f"{where}: {prefix}{name} = {coeffs!r} (must be three numbers [c0, c1, c2])"
            )
    return obj


def _params_class(kind: str, where: str, prefix: str) -> type | None:
    """The ``Params`` dataclass of ``kind``'s controller (None for two_layer)."""
    try:
        cls = controller_class(kind)
    except ValueError as exc:
        raise ScenarioError(f"{where}: {prefix}kind = {_one_line(exc)}") from None
    if kind == TWO_LAYER:
        return None
    params_cls = getattr(cls, "Params", None)
    if not (isinstance(params_cls, type) and dataclasses.is_dataclass(params_cls)):
        raise ScenarioError(
            f"{where}: {prefix}kind = {kind!r}: {cls.__name__} has no Params dataclass (see"
            " i24sim.controller.protocol)"
        )
    return params_cls


def check_control(obj: Any, where: str, prefix: str) -> Any:
    """``kind`` names a controller; ``params`` builds its ``Params`` (kept converted)."""
    params_cls = _params_class(obj.kind, where, prefix)
    if params_cls is None:
        if obj.params:
            raise ScenarioError(
                f"{where}: {prefix}params = {obj.params!r} ({TWO_LAYER} is configured by the"
                " [controller] keys)"
            )
        return obj
    where_params = f"{prefix}params."
    values = _field_values(params_cls, obj.params, where, where_params)
    _construct(params_cls, values, where, where_params)
    return dataclasses.replace(obj, params=values)  # 10 and 10.0 are one value (and one hash)


def controller_params(scenario: Any) -> object:
    """The ``Params`` instance of the scenario's controller, None for ``two_layer``.

    The coupling constructs the controller as ``cls(params, dt=dt)`` with
    ``cls = controller_class(scenario.controller.kind)``.

    Raises:
        ScenarioError: as loading does, for a scenario built without validation.
    """
    c = scenario.controller
    where = scenario.source or "scenario"
    params_cls = _params_class(c.kind, where, "controller.")
    if params_cls is None:
        return None
    return build(params_cls, c.params, where, "controller.params.")


def check_scenario(obj: Any, where: str, prefix: str) -> Any:
    """Rules across tables: noise parameters, the platoon's tables, the TSE file feed, times."""
    d = obj.drivers
    if d.noise == "acceleration":
        allowed = {"sigma": (0.0, 10.0), "record": None}
        for name, value in d.noise_params.items():
            if name not in allowed:
                raise ScenarioError(
                    f"{where}: unknown key drivers.noise_params.{name} (allowed with noise ="
                    f" acceleration: {', '.join(allowed)})"
                )
            if name == "record":
                if not isinstance(value, bool):
                    raise ScenarioError(
                        f"{where}: drivers.noise_params.record = {value!r} (must be true or false)"
                    )
            else:
                lo, hi = allowed[name]
                check_number(value, {"lo": lo, "hi": hi, "unit": "m/s^2"}, where,
                             f"drivers.noise_params.{name}")  # fmt: skip
    c = obj.controller
    if c.deviations:
        unknown = [d for d in c.deviations if d not in DEVIATIONS]
        if unknown:
            raise ScenarioError(
                f"{where}: controller.deviations = {unknown[0]!r} (must be among"
                f" {', '.join(DEVIATIONS)})"
            )
        if c.variant != "paper":
            raise ScenarioError(
                f"{where}: controller.deviations needs variant = paper (authors has all four)"
            )
    if obj.lane_changes.enabled and obj.simulation.kind != "platoon":
        raise ScenarioError(
            f'{where}: lane_changes.enabled = true (needs simulation.kind = "platoon"; the'
            " network uses SUMO's own lane changes)"
        )
    if obj.tse.feed == "files":
        for key in ("segments_file", "speeds_file"):
            if not getattr(obj.tse, key):
                raise ScenarioError(f"{where}: tse.{key} is empty (needed with tse.feed = files)")
        if obj.tse.min_confidence > 0 and not obj.tse.confidence_file:
            raise ScenarioError(
                f"{where}: tse.min_confidence = {_num(obj.tse.min_confidence)} needs "
                "tse.confidence_file"
            )
    sim = obj.simulation
    _check_planner(obj, where)
    if sim.warmup_s >= sim.horizon_s:
        raise ScenarioError(
            f"{where}: simulation.warmup_s = {sim.warmup_s:g} (must be < simulation.horizon_s"
            f" = {sim.horizon_s:g})"
        )
    if obj.outputs.fcd_period_s and obj.outputs.fcd_period_s < sim.step_s - 1e-9:
        raise ScenarioError(
            f"{where}: outputs.fcd_period_s = {obj.outputs.fcd_period_s:g} (must be 0 or >= "
            f"simulation.step_s = {sim.step_s:g})"
        )
    return obj


def _multiple_of_step(value: float, step: float) -> bool:
    """Whether ``value`` [s] is a whole number of steps ``step`` [s]."""
    return abs(value / step - round(value / step)) < 1e-6


def _check_planner(obj: Any, where: str) -> None:
    """The planner's times are whole steps; its other keys need a planner and a network."""
    p, step = obj.planner, obj.simulation.step_s
    for key in ("period_s", "latency_s", "ping_period_s"):
        value = getattr(p, key)
        if value and not _multiple_of_step(value, step):
            raise ScenarioError(
                f"{where}: planner.{key} = {_num(value)} (must be a whole number of"
                f" simulation.step_s = {_num(step)} s)"
            )
    if p.period_s:
        if p.period_s < step:
            raise ScenarioError(
                f"{where}: planner.period_s = {_num(p.period_s)} (must be 0 or >="
                f" simulation.step_s = {_num(step)} s)"
            )
        if obj.simulation.kind != "network":
            raise ScenarioError(
                f"{where}: planner.period_s = {_num(p.period_s)} (the planner needs"
                ' simulation.kind = "network")'
            )
        return
    for key, default in (("latency_s", 0.0), ("loss", 0.0), ("max_age_s", 0.0),
                         ("method", "none")):  # fmt: skip
        value = getattr(p, key)
        if value != default:
            shown = _num(value) if isinstance(value, float) else repr(value)
            raise ScenarioError(
                f"{where}: planner.{key} = {shown} needs a planner (set planner.period_s > 0)"
            )
