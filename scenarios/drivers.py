"""The human drivers' models: the seed paper's Table I (default) and the calibrated I-24 driver.

``drivers.model`` names a model. ``"table1"`` is the ``[drivers]`` keys as they are (their
defaults are the paper's Table I IDM). ``"i24_calibrated"`` is the vehicle type of a SUMO
corridor of I-24 westbound MM 57.4-54.1 calibrated against TDOT RDS detector speeds (Wang,
de Souza, Zhang, Karbowski 2024, "Calibrating Microscopic Traffic Models with Macroscopic
Data", SSRN 5065262): the preset supplies every key of :data:`I24_CALIBRATED`. A key of the
preset may still be written, with the preset's value (a resolved scenario written back, or a
file that spells the preset out); any other value is a one-line error naming the file and the
key, since it would make a driver that is neither the calibrated one nor Table I (a variant is
``drivers.model = "table1"`` with every key given). Keys outside the preset (``length``,
``noise``, ``action_step_s``, lane-change parameters it does not name) stay free.

The AV type inherits from ``[drivers]`` what the AV's own keys (``[av]``: accel, decel,
emergencyDecel) do not give; :func:`av_inherited` keeps that inheritance Table I's whatever the
model, so a run with the calibrated humans changes the humans only.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from typing import Any

from i24sim.controller.declare import number_text

from .checks import check_drivers
from .errors import ScenarioError

#: The models of ``drivers.model``.
DRIVER_MODELS = ("table1", "i24_calibrated")

#: The calibrated I-24 driver (Wang, de Souza, Zhang, Karbowski 2024, SSRN 5065262: the vType of
#: their calibrated I-24 WB MM 57.4-54.1 corridor, rounded to 4 decimals). ``speed_factor`` is
#: their ``speedFactor="1"``: SUMO draws it with its default deviation 0.1, as in their runs.
I24_CALIBRATED: dict[str, Any] = {
    "car_following": "IDM",
    "accel": 2.3655,  # [m/s^2]
    "decel": 3.2076,  # [m/s^2]
    "emergency_decel": 8.0,  # [m/s^2]
    "tau": 1.6604,  # [s]
    "min_gap": 2.9439,  # [m]
    "delta": 4.0,
    "speed_factor": "1.0",
    "max_speed_ms": 35.4663,  # [m/s]
    "lane_change_model": "LC2013",
    "lc": {
        "lcStrategic": 0.5092,
        "lcCooperative": 0.8854,
        "lcAssertive": 4.8156,
        "lcSpeedGain": 1.1639,
        "lcKeepRight": 0.0,
        "lcOvertakeRight": 0.877,
    },
}
#: Each model's preset (``table1``: none, the keys as given).
PRESETS: dict[str, dict[str, Any]] = {"table1": {}, "i24_calibrated": I24_CALIBRATED}
#: Units of the preset's numbers, for the error messages.
_UNITS = {"accel": "m/s^2", "decel": "m/s^2", "emergency_decel": "m/s^2", "tau": "s",
          "min_gap": "m", "max_speed_ms": "m/s"}  # fmt: skip


def normalise_drivers(
    raw: Mapping[str, Any], where: str, prefix: str
) -> tuple[dict[str, Any], dict[str, Any]]:
    """The ``[drivers]`` table with the model's preset filled in where a key is not given.

    ``lc`` is merged: the preset's lane-change parameters, then those given. Whether a given
    key agrees with the preset is :func:`check_drivers_table`'s (after conversion).
    """
    table = dict(raw)
    preset = PRESETS.get(table.get("model", "table1"), {})
    for key, value in preset.items():
        if key == "lc":
            given = table.get("lc", {})
            table["lc"] = {**value, **given} if isinstance(given, Mapping) else given
        else:
            table.setdefault(key, value)
    return table, {}


def _shown(key: str, value: Any) -> str:
    if isinstance(value, str):
        return repr(value)
    unit = _UNITS.get(key)
    return number_text(value) + (f" {unit}" if unit else "")


def _contradiction(where: str, key: str, value: Any, preset: Any, model: str) -> ScenarioError:
    name = key.rpartition(".")[2]
    return ScenarioError(
        f"{where}: {key} = {_shown(name, value)} contradicts drivers.model = {model!r} (which"
        f' sets {_shown(name, preset)}; remove the key, or use drivers.model = "table1" and'
        " give every driver key)"
    )


def check_drivers_table(obj: Any, where: str, prefix: str) -> Any:
    """The lane-change parameters' ranges, and every key of the model's preset at its value."""
    obj = check_drivers(obj, where, prefix)
    preset = PRESETS[obj.model]
    for key, value in preset.items():
        if key == "lc":
            for name, v in value.items():
                if not _same(obj.lc.get(name, v), v):
                    raise _contradiction(where, f"{prefix}lc.{name}", obj.lc[name], v, obj.model)
            continue
        given = getattr(obj, key)
        if not _same(given, value):
            raise _contradiction(where, f"{prefix}{key}", given, value, obj.model)
    return obj


def _same(given: Any, preset: Any) -> bool:
    """Whether a key's value is the preset's (a speed factor ``"1"`` is ``"1.0"``)."""
    if isinstance(preset, str):
        try:
            return float(given) == float(preset)
        except ValueError:
            return given == preset
    return float(given) == float(preset)


def preset_keys() -> frozenset[str]:
    """Every ``[drivers]`` key some model's preset sets."""
    return frozenset(k for preset in PRESETS.values() for k in preset)


def av_inherited(drivers: Any) -> Any:
    """The ``[drivers]`` values the AV type inherits: those of ``table1`` for a preset's keys.

    The AV type takes ``car_following``, ``tau``, ``min_gap``, ``delta``, ``length``,
    ``speed_factor`` (SUMO caps a commanded speed at the lane limit times the vehicle's speed
    factor), ``lane_change_model`` and ``lc`` from ``[drivers]`` (``accel``, ``decel``,
    ``emergency_decel`` are ``[av]``'s; ``max_speed_ms``, ``action_step_s`` and the noise are
    the humans' only). With a preset those keys hold the preset's values, so the AV type gets
    the defaults (Table I) back: the AV is the same vehicle under every model.
    """
    preset = PRESETS[drivers.model]
    if not preset:
        return drivers
    defaults = {
        f.name: f.default if f.default is not dataclasses.MISSING else f.default_factory()
        for f in dataclasses.fields(drivers)
        if f.name in preset
    }
    kept_lc = {k: v for k, v in drivers.lc.items() if k not in preset.get("lc", {})}
    return dataclasses.replace(drivers, **{**defaults, "lc": kept_lc}, model="table1")
