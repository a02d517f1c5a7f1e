"""A user-defined controller from a class path runs on the platoon and on the I-24 network."""

from __future__ import annotations

import textwrap

import numpy as np
import pandas as pd
import pytest

from i24sim.coupling.execution.run_folder import AV_STEPS, COMMANDS, PairFolder
from i24sim.coupling.runner import PairOptions, run_pair
from i24sim.scenarios.schema import ScenarioError, load_scenario

pytestmark = pytest.mark.sumo

#: The controller a user would write (docs/controllers.md has the same shape).
USER_MODULE = '''
from dataclasses import dataclass

import numpy as np

from i24sim.controller import BaseController, param


class TimeGapFollower(BaseController):
    """Drive at the leader's speed, corrected toward a time gap; cruise without a leader."""

    @dataclass(frozen=True)
    class Params:
        gain: float = param(0.2, lo=0.0, hi=5.0, unit="1/s", doc="gap-error gain")
        time_gap: float = param(2.0, lo=0.5, hi=5.0, unit="s", doc="time gap to keep")
        cruise: float = param(30.0, lo=0.0, hi=40.0, unit="m/s", doc="speed with no leader")

    def step(self, obs):
        p = self.params
        target = obs.v_l + p.gain * (obs.s - p.time_gap * obs.v)
        self._v_des = np.where(np.isfinite(obs.s), target, p.cruise)
        return np.clip(self._v_des, 0.0, p.cruise)

    def diagnostics(self):
        return {"v_des": self._v_des}
'''


@pytest.fixture
def user_module(tmp_path, monkeypatch):
    (tmp_path / "user_ctrl.py").write_text(textwrap.dedent(USER_MODULE))
    monkeypatch.syspath_prepend(str(tmp_path))
    return "user_ctrl:TimeGapFollower"


def _expected(commands: pd.DataFrame, gain: float, time_gap: float, cruise: float) -> np.ndarray:
    target = commands.v_l_sensed + gain * (commands.s_sensed - time_gap * commands.v)
    return np.clip(np.where(np.isfinite(commands.s_sensed), target, cruise), 0.0, cruise)


def test_user_controller_on_the_platoon(tmp_path, user_module):
    scenario = load_scenario(
        "paper_platoon.toml",
        [
            "simulation.horizon_s=60",
            "simulation.warmup_s=10",
            "platoon.followers=50",
            f'controller.kind="{user_module}"',
            "controller.params={gain=0.3, time_gap=1.5}",
            'av.actuation="instant"',
        ],
    )
    out = run_pair(scenario, tmp_path / "pair", PairOptions(record_commands=True))
    run = PairFolder(out).run("controlled")
    assert run.summary()["avs"] == 2
    commands = run.table(COMMANDS)
    assert len(commands) > 1000
    # the law the loop applied is the user's, on what the AVs sensed
    np.testing.assert_allclose(commands.v_law, _expected(commands, 0.3, 1.5, 30.0), atol=1e-9)
    np.testing.assert_allclose(commands.v_des, commands.v_law, atol=1e-9)
    # instant actuation: SUMO was sent the law's speed, braking bounded at av.decel (3 m/s^2)
    # by the actuation itself (the AEB never engaged)
    assert run.summary()["aeb_activations"] == 0
    bounded = np.maximum(commands.v_law, commands.v - 3.0 * 0.1)
    np.testing.assert_allclose(commands.v_cmd, bounded, atol=1e-9)
    assert (commands.v_cmd > commands.v_law + 1e-6).any()  # the bound did act here
    assert run.summary()["collisions"] == 0


def test_user_controller_on_the_network(tmp_path, user_module):
    scenario = load_scenario(
        "i24_moderate.toml",
        [
            "simulation.horizon_s=240",
            "simulation.warmup_s=60",
            f'controller.kind="{user_module}"',
            "av.penetration=0.1",
            'av.actuation="instant"',
        ],
    )
    out = run_pair(scenario, tmp_path / "pair", PairOptions(kinds=("controlled",)))
    run = PairFolder(out).run("controlled")
    assert run.summary()["avs"] > 0
    steps = run.table(AV_STEPS)
    driven = steps[steps.command >= 0]
    assert len(driven) > 100
    # the user's cruise cap (instant actuation), braked toward at most at av.decel (3 m/s^2)
    assert (driven.command <= np.maximum(30.0, driven.v - 3.0 * 0.1) + 1e-5).all()
    assert (driven.command <= 30.0 + 1e-5).mean() > 0.9


def test_bad_user_params_fail_at_load(user_module):
    with pytest.raises(ScenarioError, match=r"controller\.params\.gain = 9 \(must be in \[0, 5\]"):
        load_scenario(
            "paper_platoon.toml", [f'controller.kind="{user_module}"', "controller.params={gain=9}"]
        )
