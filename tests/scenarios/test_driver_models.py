"""``drivers.model``: Table I (default) and the calibrated I-24 driver of Wang et al. 2024."""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
from scenario_helpers import _error, _write

from i24sim.coupling.sumo.vehicle_types import AV_TYPE, HUMAN_TYPE, av_drivers, vtype_xml
from i24sim.scenarios.drivers import I24_CALIBRATED
from i24sim.scenarios.schema import SCENARIO_DIR, Drivers, load_scenario, scenario_from_dict

RECORDED = json.loads((Path(__file__).parent / "shipped_hashes.json").read_text())
CALIBRATED = ["drivers.model=i24_calibrated"]


def _vtype(scenario, av: bool) -> dict[str, str]:
    return ET.fromstring(vtype_xml(AV_TYPE if av else HUMAN_TYPE, scenario, av)).attrib


def test_table1_is_the_default_and_keeps_every_hash():
    moderate = load_scenario("i24_moderate.toml")
    assert moderate.drivers.model == "table1"
    assert moderate.hash == RECORDED["files"]["i24_moderate.toml"]
    explicit = load_scenario("i24_moderate.toml", ["drivers.model=table1"])
    assert explicit == moderate and explicit.hash == moderate.hash


def test_one_key_gives_the_calibrated_driver_and_a_new_hash():
    moderate = load_scenario("i24_moderate.toml")
    calibrated = load_scenario("i24_moderate.toml", CALIBRATED)
    d = calibrated.drivers
    assert (d.tau, d.accel, d.decel, d.min_gap) == (1.6604, 2.3655, 3.2076, 2.9439)
    assert (d.emergency_decel, d.delta, d.max_speed_ms, d.speed_factor) == (8.0, 4.0, 35.4663,
                                                                             "1.0")  # fmt: skip
    assert d.lc == I24_CALIBRATED["lc"] and d.lane_change_model == "LC2013"
    assert d.length == moderate.drivers.length  # not part of the preset
    assert calibrated.hash != moderate.hash
    again = scenario_from_dict(calibrated.to_dict())
    assert again == calibrated and again.hash == calibrated.hash


def test_written_vtypes_of_both_models():
    table1 = load_scenario("i24_moderate.toml")
    calibrated = load_scenario("i24_moderate.toml", CALIBRATED)
    human = _vtype(calibrated, av=False)
    assert {k: human[k] for k in ("carFollowModel", "accel", "decel", "emergencyDecel", "tau",
                                  "minGap", "delta", "speedFactor", "maxSpeed",
                                  "laneChangeModel")} == {
        "carFollowModel": "IDM", "accel": "2.3655", "decel": "3.2076", "emergencyDecel": "8.0",
        "tau": "1.6604", "minGap": "2.9439", "delta": "4.0", "speedFactor": "1.0",
        "maxSpeed": "35.4663", "laneChangeModel": "LC2013",
    }  # fmt: skip
    assert {k: float(human[k]) for k in I24_CALIBRATED["lc"]} == I24_CALIBRATED["lc"]
    old = _vtype(table1, av=False)
    assert (old["tau"], old["accel"], old["decel"], old["minGap"]) == ("1.0", "1.3", "2.0", "2.0")
    assert old["speedFactor"] == "normc(1.05,0.08,0.80,1.25)"
    assert "maxSpeed" not in old and not any(k.startswith("lc") for k in old)
    # the AV type is the same vehicle under both models: [av]'s limits, Table I's inheritance
    assert _vtype(calibrated, av=True) == _vtype(table1, av=True)
    av = _vtype(calibrated, av=True)
    assert (av["accel"], av["decel"], av["emergencyDecel"]) == ("1.5", "3.0", "9.0")
    assert (av["tau"], av["minGap"], av["speedFactor"]) == ("1.0", "2.0", old["speedFactor"])
    assert av_drivers(calibrated).min_gap == Drivers().min_gap  # the fleet's gap offset


def test_a_key_at_the_presets_value_is_accepted(tmp_path):
    text = (
        '[drivers]\nmodel = "i24_calibrated"\ntau = 1.6604\nspeed_factor = "1"\nlength = 4.5\n'
        "lc = { lcAssertive = 4.8156, lcSigma = 0.2 }\n"
    )
    path = _write(tmp_path, "s.toml", text)
    d = load_scenario(path).drivers
    assert d.tau == 1.6604 and d.length == 4.5
    assert d.lc == {**I24_CALIBRATED["lc"], "lcSigma": 0.2}


@pytest.mark.parametrize(
    ("text", "key", "preset"),
    [
        ("tau = 1.0", "drivers.tau = 1 s", "1.6604 s"),
        ('speed_factor = "normc(1.05,0.08,0.80,1.25)"', "drivers.speed_factor", "'1.0'"),
        ("lc = { lcAssertive = 1.0 }", "drivers.lc.lcAssertive = 1", "4.8156"),
        ('lane_change_model = "SL2015"', "drivers.lane_change_model = 'SL2015'", "'LC2013'"),
    ],
)
def test_a_key_that_contradicts_the_preset_is_one_line_error(tmp_path, text, key, preset):
    path = _write(tmp_path, "s.toml", f'[drivers]\nmodel = "i24_calibrated"\n{text}\n')
    msg = _error(path)
    assert key in msg and f"sets {preset}" in msg and 'drivers.model = "table1"' in msg


def test_the_platoon_spells_table1_out_so_the_preset_is_refused():
    msg = _error(SCENARIO_DIR / "paper_platoon.toml", CALIBRATED)
    assert "drivers.accel = 1.3 m/s^2 contradicts" in msg


def test_with_overrides_switches_the_whole_preset():
    table1 = load_scenario("i24_moderate.toml")
    calibrated = table1.with_overrides({"drivers.model": "i24_calibrated"})
    assert calibrated == load_scenario("i24_moderate.toml", CALIBRATED)
    assert calibrated.with_overrides({"drivers.model": "table1"}) == table1
    tau = table1.with_overrides({"drivers.model": "i24_calibrated", "drivers.tau": 1.6604})
    assert tau == calibrated
