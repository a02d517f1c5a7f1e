"""The CIRCLES RL controller (``controller.kind = "circles_rl"``) in the coupling and in SUMO.

The checkpoint is ``../shared``'s (the tests that need it skip without it); a scenario names it
relative to itself, as every scenario path, and the coupling resolves it.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from i24sim.controller.circles_rl import CirclesRL
from i24sim.controller.protocol import Observation
from i24sim.coupling.execution.run_folder import COMMANDS, PairFolder
from i24sim.coupling.loop.controllers import make_controller, resolved_params
from i24sim.coupling.runner import PairOptions, run_pair, validate_for_network
from i24sim.coupling.safety.harness import default_drivers
from i24sim.scenarios.schema import ScenarioError, controller_params, load_scenario

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"


def _scenario_next_to(folder: Path, checkpoint: str, extra: str = "") -> Path:
    """A scenario in ``folder`` extending the shipped paper platoon, with the RL controller."""
    path = folder / "rl.toml"
    path.write_text(
        f'extends = "{SCENARIOS / "paper_platoon.toml"}"\n{extra}\n'
        f'[controller]\nkind = "circles_rl"\n[controller.params]\ncheckpoint = "{checkpoint}"\n'
    )
    return path


def test_a_relative_checkpoint_is_resolved_against_the_scenario_file(tmp_path):
    scenario = load_scenario(_scenario_next_to(tmp_path, "models/rl.zip"))
    assert scenario.controller.params["checkpoint"] == "models/rl.zip"  # as written (and hashed)
    assert resolved_params(scenario).checkpoint == str(tmp_path.resolve() / "models" / "rl.zip")
    absolute = load_scenario(_scenario_next_to(tmp_path, "/abs/rl.zip"))
    assert resolved_params(absolute).checkpoint == "/abs/rl.zip"
    plain = load_scenario("paper_platoon.toml")  # no path field: the params as they are
    assert resolved_params(plain) == controller_params(plain)


def test_a_missing_checkpoint_fails_in_one_line_naming_the_resolved_file(tmp_path):
    scenario = load_scenario(_scenario_next_to(tmp_path, "models/rl.zip"))
    with pytest.raises(ValueError) as exc:
        make_controller(scenario, 0.1)
    assert str(exc.value) == f"{tmp_path.resolve() / 'models' / 'rl.zip'}: no such checkpoint file"
    # and before any SUMO process starts: a one-line scenario error naming the key
    with pytest.raises(ScenarioError, match=r"controller.params.checkpoint = .*rl.zip: file not"):
        validate_for_network(scenario)


@pytest.mark.sumo
def test_the_rl_controller_drives_the_paper_platoon_in_sumo(tmp_path, circles_rl_checkpoint):
    (tmp_path / "models").mkdir()
    (tmp_path / "models" / "rl.zip").symlink_to(circles_rl_checkpoint)  # not copied
    extra = '[simulation]\nhorizon_s = 60\n[platoon]\nfollowers = 50\n[av]\nactuation = "instant"'
    scenario = load_scenario(_scenario_next_to(tmp_path, "models/rl.zip", extra))
    out = run_pair(scenario, tmp_path / "pair",
                   PairOptions(jobs=1, kinds=("controlled",), record_commands=True))  # fmt: skip
    run = PairFolder(out).run("controlled")
    summary = run.summary()
    assert summary["avs"] == 2 and summary["collisions"] == 0
    commands = run.table(COMMANDS)
    assert len(commands) > 1000 and np.isfinite(commands.s_sensed).all()
    # the law SUMO's AVs got is the policy (stateless) on what they sensed, step by step
    c = {k: commands[k].to_numpy() for k in ("x", "v", "s_sensed", "v_l_sensed", "a_l_sensed")}
    obs = Observation(t=0.0, dt=0.1, ids=list(commands.id), slots=np.arange(len(commands)),
                      x=c["x"], v=c["v"], s=c["s_sensed"], v_l=c["v_l_sensed"],
                      a_l=c["a_l_sensed"], leaders=list(commands.leader))  # fmt: skip
    ctrl = make_controller(scenario, 0.1)
    assert isinstance(ctrl, CirclesRL)
    np.testing.assert_allclose(commands.v_law, ctrl.step(obs), rtol=0, atol=1e-9)
    accel = (commands.v_law - commands.v) / 0.1
    assert accel.min() >= -3.0 - 1e-9 and accel.max() <= 1.5 + 1e-9
    # instant actuation: SUMO was sent the law's speed (no AEB braking on top)
    assert summary["aeb_activations"] == 0
    np.testing.assert_allclose(commands.v_cmd, commands.v_law, atol=1e-9)


def test_the_safety_study_leaves_it_out_by_default():
    drivers = default_drivers()
    assert "circles_rl" not in drivers and "circles_rl+eq4" not in drivers
    assert {"follower_stopper+eq4", "pi_saturation+eq4", "two_layer"} <= set(drivers)
