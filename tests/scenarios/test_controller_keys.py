"""``controller.kind`` / ``controller.params``: a controller class by path, its Params checked."""

from __future__ import annotations

import dataclasses
import sys
import textwrap

import pytest
from scenario_helpers import _error, _write

from i24sim.controller import ControllerParams
from i24sim.scenarios.schema import (
    AV,
    Scenario,
    ScenarioError,
    controller_params,
    describe_fields,
    load_scenario,
    scenario_from_dict,
)

MODULE = "i24sim_test_ctrl_keys"
KIND = f"{MODULE}:MyCtrl"

SOURCE = textwrap.dedent(
    '''
    from __future__ import annotations

    from dataclasses import dataclass

    import numpy as np

    from i24sim.controller import BaseController, param


    @dataclass(frozen=True)
    class MyParams:
        u: float = param(5.0, lo=0.0, hi=40.0, unit="m/s", doc="target speed")
        n: int = param(2, lo=1, hi=10, doc="a count")
        mode: str = param("a", choices=("a", "b"), doc="a mode")

        def __post_init__(self):
            if self.mode == "b" and self.u > 30.0:
                raise ValueError(f"MyParams.u = {self.u} (must be <= 30 with mode b)")


    class MyCtrl(BaseController):
        Params = MyParams

        def step(self, obs):
            return np.full(len(obs.ids), self.params.u)


    class NotAController:
        """No step or set_tse."""
    '''
)


@pytest.fixture
def ctrl(tmp_path, monkeypatch):
    """A controller module importable by class path (``KIND``)."""
    mod_dir = tmp_path / "mods"
    mod_dir.mkdir()
    (mod_dir / f"{MODULE}.py").write_text(SOURCE)
    monkeypatch.syspath_prepend(str(mod_dir))
    sys.modules.pop(MODULE, None)
    yield KIND
    sys.modules.pop(MODULE, None)


def _ctrl_file(tmp_path, params="", kind=KIND, name="c.toml"):
    body = f'[controller]\nkind = "{kind}"\n'
    if params:
        body += f"params = {{ {params} }}\n"
    return _write(tmp_path, name, body)


def test_default_hash_unchanged_by_the_new_keys(tmp_path):
    # the hash before controller.kind existed (and the AEB: with it on, a different simulation)
    assert dataclasses.replace(Scenario(), av=AV(aeb="off")).hash == "8a43ef926d6cedef"
    plain = load_scenario(_write(tmp_path, "a.toml", "[tse]\ndelay_s = 60\n"))
    explicit = load_scenario(
        _write(tmp_path, "b.toml", '[tse]\ndelay_s = 60\n[controller]\nkind = "two_layer"\n')
    )
    assert plain.controller.kind == "two_layer" and plain.controller.params == {}
    assert explicit.hash == plain.hash
    assert controller_params(plain) == ControllerParams()  # two_layer's Params, at Table III


def test_kind_and_params_round_trip(tmp_path, ctrl):
    s = load_scenario(_ctrl_file(tmp_path, "u = 10, mode = 'b'"))
    assert s.controller.kind == ctrl
    assert s.controller.params == {"u": 10.0, "mode": "b"}
    assert isinstance(s.controller.params["u"], float)  # converted: 10 and 10.0 are one value
    p = controller_params(s)
    assert type(p).__name__ == "MyParams" and (p.u, p.n, p.mode) == (10.0, 2, "b")
    back = scenario_from_dict(s.to_dict())
    assert back == s and back.hash == s.hash
    assert Scenario().hash != s.hash
    same = load_scenario(_ctrl_file(tmp_path, "u = 10.0, mode = 'b'", name="d.toml"))
    other = load_scenario(_ctrl_file(tmp_path, "u = 11, mode = 'b'", name="e.toml"))
    assert same.hash == s.hash != other.hash


def test_unknown_kind(tmp_path):
    msg = _error(_ctrl_file(tmp_path, kind="nope"))
    assert "controller.kind = 'nope' (must be one of two_layer" in msg
    assert "class path 'package.module:Class'" in msg


@pytest.mark.parametrize(
    ("kind", "expected"),
    [
        ("i24sim_no_such_module_xyz:C", "module i24sim_no_such_module_xyz does not import"),
        (f"{MODULE}:Missing", f"{MODULE} has no class Missing"),
        (f"{MODULE}:NotAController", "NotAController has no step(obs) and set_tse"),
    ],
)
def test_bad_class_path(tmp_path, ctrl, kind, expected):
    msg = _error(_ctrl_file(tmp_path, kind=kind))
    assert f"controller.kind = '{kind}'" in msg and expected in msg


def test_unknown_params_key(tmp_path, ctrl):
    msg = _error(_ctrl_file(tmp_path, "speed = 3"))
    assert "unknown key controller.params.speed (allowed in controller.params: mode, n, u)" in msg


@pytest.mark.parametrize(
    ("params", "expected"),
    [
        ("u = 50", "controller.params.u = 50 (must be in [0, 40] m/s)"),
        ("u = -1.5", "controller.params.u = -1.5 (must be in [0, 40] m/s)"),
        ("n = 0", "controller.params.n = 0 (must be in [1, 10])"),
        ("n = 2.5", "controller.params.n = 2.5 (must be an integer)"),
        ("mode = 'c'", "controller.params.mode = 'c' (must be one of a, b)"),
        ("u = 'fast'", "controller.params.u = 'fast' (must be a number)"),
    ],
)
def test_bad_params_value_names_file_key_and_range(tmp_path, ctrl, params, expected):
    assert expected in _error(_ctrl_file(tmp_path, params))


def test_params_post_init_error_is_one_line(tmp_path, ctrl):
    msg = _error(_ctrl_file(tmp_path, "u = 35, mode = 'b'"))
    assert "controller.params.u = 35.0 (must be <= 30 with mode b)" in msg


def test_params_of_another_kind_with_two_layer_rejected(tmp_path):
    path = _ctrl_file(tmp_path, "u = 1", kind="two_layer", name="t2.toml")
    assert "unknown key controller.params.u (allowed in controller.params: deviations" in _error(
        path
    )


def test_set_overrides_params(tmp_path, ctrl):
    path = _ctrl_file(tmp_path, "u = 10, n = 3")
    whole = load_scenario(path, ["controller.params={u=12.0}"])
    assert whole.controller.params == {"u": 12.0}  # the table is replaced
    assert controller_params(whole).n == 2
    one = load_scenario(path, ["controller.params.u=12"])
    assert one.controller.params == {"u": 12.0, "n": 3}
    assert whole.hash != one.hash
    assert "with overrides controller.params.u" in _error(path, ["controller.params.u=99"])
    assert "unknown key controller.params.x" in _error(path, ["controller.params={x=1}"])
    via = Scenario().with_overrides({"controller.kind": ctrl, "controller.params": {"u": 7}})
    assert controller_params(via).u == 7.0
    with pytest.raises(ScenarioError, match="controller.params.u = 70"):
        via.with_overrides({"controller.params.u": 70})


def test_extends_replaces_params_whole(tmp_path, ctrl):
    _ctrl_file(tmp_path, "u = 10, n = 3", name="base.toml")
    child = _write(
        tmp_path, "child.toml", 'extends = "base.toml"\n[controller]\nparams = { n = 4 }\n'
    )
    s = load_scenario(child)
    assert s.controller.kind == ctrl and s.controller.params == {"n": 4}


def test_describe_fields_lists_kind_and_params():
    rows = {row[0]: row for row in describe_fields()}
    assert (
        rows["controller.kind"][1] == '"two_layer"' and "class path" in rows["controller.kind"][3]
    )
    assert rows["controller.params"][1] == "{}" and "Params" in rows["controller.params"][3]
