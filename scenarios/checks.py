"""Turning raw scenario mappings into validated dataclasses, with one-line errors.

:func:`build` is generic over dataclass fields declared with
:func:`i24sim.controller.declare.param` (the scenario tables' fields and every controller's
``Params``): it converts every value to its field's type and checks it with the one checker,
:func:`i24sim.controller.declare.check_value`, and rejects unknown keys. Rules across fields
live in the ``check_*`` functions below; a dataclass names its rule in a ``_scenario_check``
class variable (and an optional rewrite of its raw table in ``_scenario_normalise``), so this
module knows nothing of the scenario tables (they import it, not the other way round).

Every error is a :class:`ScenarioError` of one line naming the file, the key and the range::

    ScenarioError: scenarios/x.toml: tse.delay_s = -5 (must be in [0, 3600] s)
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Mapping
from typing import Any

from i24sim.controller.declare import (
    Param,
    ParamError,
    check_value,
    declared,
    field_types,
    number_text,
)
from i24sim.controller.params import ControllerParams
from i24sim.controller.registry import controller_class

from .errors import ScenarioError

#: A dataclass's rule across its fields: ``check(obj, where, prefix)`` raises a
#: :class:`ScenarioError` or returns the object (possibly a normalized copy).
Check = Callable[[Any, str, str], Any]

#: A dataclass's rewrite of its raw table before it is built: ``normalise(raw, where,
#: prefix)`` returns the table to build and the values of internal fields it sets.
Normalise = Callable[[Mapping[str, Any], str, str], tuple[dict[str, Any], dict[str, Any]]]

#: The paper's controller, ``controller.kind``'s default.
TWO_LAYER = "two_layer"
#: The two-layer controller's keys, accepted also at the top of ``[controller]`` (where they
#: were before ``[controller.params]``).
TWO_LAYER_KEYS = tuple(f.name for f in dataclasses.fields(ControllerParams))

#: SUMO's lane-change parameters a scenario may set (``drivers.lc``), with their ranges.
_LC_PARAMS = {
    "lcStrategic": Param(lo=0.0, hi=100.0),
    "lcCooperative": Param(lo=0.0, hi=1.0),
    "lcSpeedGain": Param(lo=0.0, hi=100.0),
    "lcKeepRight": Param(lo=0.0, hi=100.0),
    "lcAssertive": Param(lo=0.0, hi=100.0),
    "lcImpatience": Param(lo=-1.0, hi=1.0),
    "lcLookaheadLeft": Param(lo=0.0, hi=100.0),
    "lcSpeedGainRight": Param(lo=0.0, hi=100.0),
    "lcSigma": Param(lo=0.0, hi=1.0),
    "lcAccelLat": Param(lo=0.0, hi=10.0),
    "lcMaxSpeedLatStanding": Param(lo=0.0, hi=10.0),
    "lcPushy": Param(lo=0.0, hi=1.0),
    "lcOvertakeRight": Param(lo=0.0, hi=1.0),
}
#: A time of ``demand.profile`` [s] and its factor.
_PROFILE_TIME = Param(lo=0.0, unit="s")
_PROFILE_FACTOR = Param(lo=0.0, hi=3.0)
#: ``drivers.noise_params.sigma`` of the acceleration noise [m/s^2].
_NOISE_SIGMA = Param(lo=0.0, hi=10.0, unit="m/s^2")


# ---- values ------------------------------------------------------------------------------------


def _one_line(exc: BaseException) -> str:
    return "; ".join(line.strip() for line in str(exc).splitlines() if line.strip())


def check_number(value: Any, spec: Param, where: str, key: str) -> float:
    """``value`` as a float, if :meth:`Param.number` allows it; else a :class:`ScenarioError`."""
    try:
        return spec.number(value, key)
    except ParamError as exc:
        raise ScenarioError(f"{where}: {exc}") from None


# ---- dataclasses -------------------------------------------------------------------------------


def _field_values(cls: type, raw: Mapping[str, Any], where: str, prefix: str) -> dict[str, Any]:
    """The converted values of the keys of ``raw`` (nested dataclasses built)."""
    hints = field_types(cls)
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
        tp = hints[name]
        if dataclasses.is_dataclass(tp):
            if not isinstance(raw[name], Mapping):
                raise ScenarioError(f"{where}: {prefix}{name} must be a table")
            values[name] = build(tp, raw[name], where, f"{prefix}{name}.")
            continue
        try:
            values[name] = check_value(tp, raw[name], declared(f), f"{prefix}{name}")
        except ParamError as exc:
            raise ScenarioError(f"{where}: {exc}") from None
    return values


def _construct(cls: type, values: Mapping[str, Any], where: str, prefix: str) -> Any:
    """``cls(**values)``, a ``ValueError`` of its ``__post_init__`` made a one-line error.

    A message naming a field as ``Class.field`` names it by its key instead (``prefix + field``).
    """
    try:
        return cls(**values)
    except ScenarioError:
        raise
    except ValueError as exc:
        message = _one_line(exc)
        own = f"{cls.__name__}."
        if message.startswith(own) and prefix:
            raise ScenarioError(f"{where}: {prefix}{message.removeprefix(own)}") from None
        raise ScenarioError(f"{where}: {prefix.rstrip('.') or 'scenario'}: {message}") from None


def build(cls: type, raw: Mapping[str, Any], where: str, prefix: str) -> Any:
    """Build a (nested) dataclass from a raw mapping, rejecting unknown keys.

    Args:
        cls: the dataclass; its fields' declarations give the ranges and choices, its
            ``_scenario_check`` class variable (a :data:`Check`, optional) the rules across
            fields, its ``_scenario_normalise`` (a :data:`Normalise`, optional) a rewrite of
            ``raw`` first. Fields with ``metadata={"internal": True}`` are not keys.
        raw: key -> value, as read from TOML (tables for nested dataclasses).
        where: what the errors name first (the file, and the ``--set`` overrides).
        prefix: the dotted key of ``cls`` in the file (``"tse."``; ``""`` at the top level).

    Raises:
        ScenarioError: one line, for an unknown key or an invalid value.
    """
    internal: dict[str, Any] = {}
    normalise = getattr(cls, "_scenario_normalise", None)
    if normalise is not None:
        raw, internal = normalise(raw, where, prefix)
    values = {**_field_values(cls, raw, where, prefix), **internal}
    obj = _construct(cls, values, where, prefix)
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


def check_demand_table(obj: Any, where: str, prefix: str) -> Any:
    """The ``[demand]`` table's rules: ramp flows in range, a time-ordered profile.

    The profile is ``[[time_s, factor], ...]``; the demand a run builds from the table is
    ``coupling/sumo/demand.py``'s.
    """
    spec = {f.name: declared(f) for f in dataclasses.fields(obj)}
    for table in ("on_ramp_vph", "off_ramp_share"):
        for ramp, value in getattr(obj, table).items():
            check_number(value, spec[table], where, f"{prefix}{table}.{ramp}")
    prof = obj.profile
    if not prof or any(len(p) != 2 for p in prof):
        raise ScenarioError(f"{where}: {prefix}profile must be [[time_s, factor], ...]")
    for t, factor in prof:
        check_number(t, _PROFILE_TIME, where, f"{prefix}profile time")
        check_number(factor, _PROFILE_FACTOR, where, f"{prefix}profile factor")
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
        check_number(value, _LC_PARAMS[name], where, f"{prefix}lc.{name}")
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


def _params_class(kind: str, where: str, prefix: str) -> type:
    """The ``Params`` dataclass of ``kind``'s controller."""
    try:
        cls = controller_class(kind)
    except ValueError as exc:
        raise ScenarioError(f"{where}: {prefix}kind = {_one_line(exc)}") from None
    params_cls = getattr(cls, "Params", None)
    if not (isinstance(params_cls, type) and dataclasses.is_dataclass(params_cls)):
        raise ScenarioError(
            f"{where}: {prefix}kind = {kind!r}: {cls.__name__} has no Params dataclass (see"
            " i24sim.controller.protocol)"
        )
    return params_cls


def normalise_control(
    raw: Mapping[str, Any], where: str, prefix: str
) -> tuple[dict[str, Any], dict[str, Any]]:
    """The ``[controller]`` table with the two-layer keys of the old placement moved.

    Before ``[controller.params]``, the two-layer controller's keys (:data:`TWO_LAYER_KEYS`)
    sat at the top of ``[controller]``, whatever ``kind`` said; they are still accepted there
    (checked under the key given). With ``kind = "two_layer"`` they move into ``params`` (a key
    in both places is an error). With another kind the simulation ignores them, as it always
    did, but they stay in the internal field ``unused``: the hash has always counted them, so
    scenarios from before keep their hash (and their runs).

    Returns:
        ``(table, {"unused": values})``: the table to build, and the converted values of the
        old-placement keys when another kind ignores them (else ``{}``).
    """
    table = {k: v for k, v in raw.items() if k not in TWO_LAYER_KEYS}
    old = {k: v for k, v in raw.items() if k in TWO_LAYER_KEYS}
    if not old:
        return table, {}
    values = _field_values(ControllerParams, old, where, prefix)
    _construct(ControllerParams, values, where, prefix)
    if table.get("kind", TWO_LAYER) != TWO_LAYER:
        return table, {"unused": values}
    params = table.get("params", {})
    if not isinstance(params, Mapping):
        raise ScenarioError(f"{where}: {prefix}params must be a table")
    twice = sorted(set(old) & set(params))
    if twice:
        raise ScenarioError(
            f"{where}: {prefix}{twice[0]} is given twice (at the top of [controller] and in"
            " [controller.params]; keep one)"
        )
    table["params"] = {**old, **params}
    return table, {}


def check_control(obj: Any, where: str, prefix: str) -> Any:
    """``kind`` names a controller; ``params`` builds its ``Params`` (kept converted)."""
    params_cls = _params_class(obj.kind, where, prefix)
    where_params = f"{prefix}params."
    values = _field_values(params_cls, obj.params, where, where_params)
    _construct(params_cls, values, where, where_params)
    return dataclasses.replace(obj, params=values)  # 10 and 10.0 are one value (and one hash)


def controller_params(scenario: Any) -> object:
    """The ``Params`` instance of the scenario's controller (two_layer: ``ControllerParams``).

    The coupling constructs the controller as ``cls(params, dt=dt)`` with
    ``cls = controller_class(scenario.controller.kind)``, for every kind.

    Raises:
        ScenarioError: as loading does, for a scenario built without validation.
    """
    c = scenario.controller
    where = scenario.source or "scenario"
    params_cls = _params_class(c.kind, where, "controller.")
    return build(params_cls, c.params, where, "controller.params.")


def check_scenario(obj: Any, where: str, prefix: str) -> Any:
    """Rules across tables: noise parameters, the platoon's tables, the TSE file feed, times."""
    d = obj.drivers
    if d.noise == "acceleration":
        allowed = ("sigma", "record")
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
                check_number(value, _NOISE_SIGMA, where, f"drivers.noise_params.{name}")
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
                f"{where}: tse.min_confidence = {number_text(obj.tse.min_confidence)} needs "
                "tse.confidence_file"
            )
    if obj.tse.feed == "run":
        _check_tse_run(obj.tse, where)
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


#: The TSE's realism knobs, already in a recorded run's snapshots (``tse.feed = "run"``).
_RECORDED_KNOBS = ("delay_s", "bias_ms", "noise_std_ms", "dropout")


def _check_tse_run(tse: Any, where: str) -> None:
    """``tse.feed = "run"``: a run folder, and no realism knob applied a second time."""
    if not tse.run:
        raise ScenarioError(f"{where}: tse.run is empty (needed with tse.feed = run)")
    for key in _RECORDED_KNOBS:
        value = getattr(tse, key)
        if value:
            raise ScenarioError(
                f"{where}: tse.{key} = {number_text(value)} with tse.feed = run (the recorded"
                " snapshots already carry the recording run's delay, bias, noise and dropout;"
                " set 0)"
            )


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
                f"{where}: planner.{key} = {number_text(value)} (must be a whole number of"
                f" simulation.step_s = {number_text(step)} s)"
            )
    if p.period_s:
        if p.period_s < step:
            raise ScenarioError(
                f"{where}: planner.period_s = {number_text(p.period_s)} (must be 0 or >="
                f" simulation.step_s = {number_text(step)} s)"
            )
        if obj.simulation.kind != "network":
            raise ScenarioError(
                f"{where}: planner.period_s = {number_text(p.period_s)} (the planner needs"
                ' simulation.kind = "network")'
            )
        return
    for key, default in (("latency_s", 0.0), ("loss", 0.0), ("max_age_s", 0.0),
                         ("method", "none")):  # fmt: skip
        value = getattr(p, key)
        if value != default:
            shown = number_text(value) if isinstance(value, float) else repr(value)
            raise ScenarioError(
                f"{where}: planner.{key} = {shown} needs a planner (set planner.period_s > 0)"
            )
