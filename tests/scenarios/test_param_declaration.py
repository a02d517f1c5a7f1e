"""One parameter declaration, one checker: the scenario tables, the controllers' ``Params`` and
the two-layer keys in ``[controller.params]`` (the old placement at the top of ``[controller]``
still accepted, with the same scenario and hash)."""

from __future__ import annotations

import dataclasses
import json
import tomllib
from pathlib import Path

import pytest
from scenario_helpers import _error, _write

from i24sim.controller import (
    BaseController,
    ControllerParams,
    FollowerStopper,
    ParamError,
    TwoLayerController,
    param,
)
from i24sim.controller.baselines import FollowerStopperParams
from i24sim.controller.declare import declared
from i24sim.coupling.loop.controllers import make_controller
from i24sim.scenarios.schema import (
    SCENARIO_DIR,
    Control,
    Scenario,
    ScenarioError,
    controller_params,
    load_scenario,
    scenario_from_dict,
)
from i24sim.scenarios.sweep import expand, load_sweep

RECORDED = json.loads((Path(__file__).parent / "shipped_hashes.json").read_text())


# ---- the hashes of everything shipped ----------------------------------------------------------


@pytest.mark.parametrize("name", sorted(RECORDED["files"]))
def test_shipped_scenario_hash_unchanged(name):
    scenario = load_scenario(SCENARIO_DIR / name)
    assert scenario.hash == RECORDED["files"][name]
    assert scenario_from_dict(scenario.to_dict()).hash == scenario.hash


@pytest.mark.parametrize("name", sorted(RECORDED["files_aeb_off"]))
def test_shipped_scenario_without_aeb_keeps_its_old_hash(name):
    """With the AEB off a shipped file is the simulation from before the AEB: the same hash."""
    scenario = load_scenario(SCENARIO_DIR / name, {"av.aeb": "off"})
    assert scenario.hash == RECORDED["files_aeb_off"][name]


@pytest.mark.parametrize("name", sorted(RECORDED["sweeps"]))
def test_shipped_sweep_cell_hashes_unchanged(name):
    hashes = [spec.scenario.hash for spec in expand(load_sweep(SCENARIO_DIR / name))]
    assert list(dict.fromkeys(hashes)) == RECORDED["sweeps"][name]


def test_platoon_ablation_row_hashes_unchanged():
    """The rows' overrides on the paper's platoon (they set controller.variant / deviations)."""
    ablation = tomllib.loads((SCENARIO_DIR / "ablations" / "platoon_ablation.toml").read_text())
    common = ablation["set"] + ablation["base"]["set"]
    got = {
        row["name"]: load_scenario("paper_platoon.toml", common + row.get("set", [])).hash
        for row in ablation["row"]
    }
    assert got == RECORDED["ablation"]


# ---- one declaration, every user ---------------------------------------------------------------


@pytest.mark.parametrize(
    ("key", "value", "rule"),
    [("h_des", 0, "(must be in (0, 10] s)"), ("tau_s", 0, "(must be in (0, 60] s)")],
)
def test_table_and_dataclass_reject_the_same_values_alike(tmp_path, key, value, rule):
    with pytest.raises(ParamError) as direct:
        ControllerParams(**{key: value})
    assert str(direct.value) == f"ControllerParams.{key} = {value} {rule}"
    new = _write(tmp_path, "new.toml", f"[controller.params]\n{key} = {value}\n")
    assert _error(new).endswith(f": controller.params.{key} = {value} {rule}")
    old = _write(tmp_path, "old.toml", f"[controller]\n{key} = {value}\n")
    assert _error(old).endswith(f": controller.{key} = {value} {rule}")


def test_a_plug_in_is_declared_and_checked_the_same_way():
    @dataclasses.dataclass(frozen=True)
    class GapParams:
        gap: float = param(10.0, lo=0.0, hi=50.0, lo_open=True, unit="m", doc="target gap")

    class Gap(BaseController):
        Params = GapParams

    assert declared(dataclasses.fields(GapParams)[0]).rule() == "must be in (0, 50] m"
    with pytest.raises(ValueError, match=r"^GapParams\.gap = 0 \(must be in \(0, 50\] m\)$"):
        Gap(GapParams(gap=0))  # a Params without __post_init__ is checked by BaseController
    assert isinstance(Gap(GapParams(gap=5)).params.gap, float)
    with pytest.raises(ValueError, match=r"^FollowerStopperParams\.u = 200 \(must be in"):
        FollowerStopper(FollowerStopperParams(u=200))


def test_two_layer_is_a_base_controller_built_like_any_kind(tmp_path):
    s = load_scenario(_write(tmp_path, "a.toml", '[controller.params]\nvariant = "authors"\n'))
    ctrl = make_controller(s, 0.1)
    assert isinstance(ctrl, TwoLayerController) and isinstance(ctrl, BaseController)
    assert ctrl.params == ControllerParams(variant="authors") and len(ctrl.deviations) == 4


# ---- the two placements of the two-layer keys --------------------------------------------------

OLD = '[controller]\nvariant = "paper"\nkp = 3\nv_max = 31.29\ndeviations = ["prev_command"]\n'
NEW = (
    '[controller]\nkind = "two_layer"\n[controller.params]\nvariant = "paper"\nkp = 3.0\n'
    'v_max = 31.29\ndeviations = ["prev_command"]\n'
)


def test_old_and_new_placement_give_one_scenario_and_hash(tmp_path):
    old = load_scenario(_write(tmp_path, "old.toml", OLD))
    new = load_scenario(_write(tmp_path, "new.toml", NEW))
    assert old == new and old.hash == new.hash
    assert old.controller == Control(
        params={"variant": "paper", "kp": 3.0, "v_max": 31.29, "deviations": ("prev_command",)}
    )
    assert controller_params(old) == ControllerParams(
        kp=3.0, v_max=31.29, deviations=("prev_command",)
    )


def test_placements_mix_through_extends_and_set_but_not_twice(tmp_path):
    _write(tmp_path, "base.toml", "[controller]\nv_max = 31.29\n")
    child = _write(tmp_path, "child.toml", 'extends = "base.toml"\n[controller.params]\nkp = 3\n')
    s = load_scenario(child, ["controller.kd=1"])
    assert controller_params(s) == ControllerParams(kp=3.0, kd=1.0, v_max=31.29)
    msg = _error(child, ["controller.kp=4"])
    assert "controller.kp is given twice" in msg
    assert s.with_overrides({"controller.kp": 4}).controller.params["kp"] == 4.0


def test_another_kind_ignores_the_old_placement_but_its_hash_keeps_it(tmp_path):
    path = _write(tmp_path, "fs.toml", '[controller]\nkind = "follower_stopper"\nv_max = 31.29\n')
    s = load_scenario(path)
    assert controller_params(s) == FollowerStopperParams()  # v_max 40: two_layer's key unused
    assert s.controller.unused == {"v_max": 31.29}
    assert s.to_dict()["controller"] == {"v_max": 31.29, "kind": "follower_stopper", "params": {}}
    assert scenario_from_dict(s.to_dict()) == s
    plain = load_scenario(_write(tmp_path, "p.toml", '[controller]\nkind = "follower_stopper"\n'))
    assert plain.hash != s.hash  # as before: the hash always counted the two-layer keys
    with pytest.raises(ScenarioError, match=r"controller.kp = -1 \(must be in \[0, 100\]\)"):
        load_scenario(path, ["controller.kp=-1"])


def test_two_layer_params_are_its_declared_keys(tmp_path):
    msg = _error(_write(tmp_path, "t.toml", "[controller]\nparams = { u = 1 }\n"))
    assert "unknown key controller.params.u (allowed in controller.params: deviations," in msg
    assert Scenario().controller == Control() and controller_params(Scenario()) == (
        ControllerParams()
    )
