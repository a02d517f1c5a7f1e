"""The CIRCLES RL cruise controller (``controller.kind = "circles_rl"``) in pure numpy.

The reference values are the README's of ``../shared/reference/circles_rl`` (the tests that need
the checkpoint skip without it): the policy's mean action for nine states, and its closed loop
behind one leader with the training's failsafe and ballistic update (dt = 0.1 s), reproduced
here in a harness of our own (:func:`follow`).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from i24sim.controller import SAFETY_SPEED, Observation
from i24sim.controller.circles_rl import (
    FREE_GAP,
    CirclesRL,
    CirclesRLParams,
    failsafe_speed,
    stopping_distance,
)
from i24sim.controller.registry import controller_class
from i24sim.controller.safety import eq4_speed
from i24sim.controller.sb3 import CheckpointError
from i24sim.scenarios.errors import ScenarioError
from i24sim.scenarios.schema import load_scenario

DT = 0.1  # [s] the training's step
LENGTH = 5.0  # [m] the training's vehicle length
INF, NAN = math.inf, math.nan

# (v [m/s], v_l [m/s], s [m], mean acceleration [m/s^2]): the README's nine reference outputs
REFERENCE = [
    (0, 0, 10, -0.02807),
    (10, 10, 20, -0.18034),
    (20, 20, 40, -0.25138),
    (20, 15, 30, -1.04939),
    (30, 30, 90, +0.05952),
    (30, 25, 60, -0.87436),
    (25, 30, 120, +1.87934),
    (5, 0, 8, -1.32671),
    (33, 33, 200, +0.99852),
]
#: Gap [m] after 150 s behind a constant leader (README), by leader speed [m/s].
STEADY_GAP = {10.0: 29.9, 20.0: 56.7, 30.0: 86.8}
#: Gap range [m] with the 60-s +-5 m/s sinusoid from 150 s (README), by mean leader speed.
SINE_GAPS = {10.0: (12.0, 47.0), 20.0: (34.0, 76.0), 30.0: (57.0, 109.0)}


@pytest.fixture(scope="module")
def rl(circles_rl_checkpoint) -> CirclesRL:
    return CirclesRL(CirclesRLParams(checkpoint=str(circles_rl_checkpoint)), dt=DT)


def _obs(v, s, v_l, a_l=0.0) -> Observation:
    v, s, v_l, a_l = (np.atleast_1d(np.asarray(x, dtype=float)) for x in (v, s, v_l, a_l))
    n = v.size
    return Observation(t=0.0, dt=DT, ids=[f"av{i}" for i in range(n)], slots=np.arange(n),
                       x=np.zeros(n), v=v, s=s, v_l=v_l, a_l=a_l,
                       leaders=["l" if np.isfinite(g) else "" for g in s])  # fmt: skip


# ---- the network --------------------------------------------------------------------------------


def test_the_nine_reference_outputs_within_1e5(rl):
    v, v_l, s, expected = (np.array(c, dtype=float) for c in zip(*REFERENCE, strict=True))
    got = rl.acceleration(v, v_l, s)
    np.testing.assert_allclose(got, expected, rtol=0, atol=1e-5)


def test_the_command_is_the_speed_after_one_step_of_the_clipped_action(rl):
    v, v_l, s = np.array([25.0, 20.0, 30.0]), np.array([30.0, 20.0, 30.0]), np.array([120, 40, 90])
    a = np.clip(rl.acceleration(v, v_l, s), -3.0, 1.5)
    cmd = rl.step(_obs(v, s, v_l))
    assert a[0] == 1.5  # +1.879 clipped to the action space
    np.testing.assert_allclose(cmd, v + a * DT, rtol=0, atol=1e-12)
    np.testing.assert_allclose(rl.last_accel, a, rtol=0, atol=1e-9)
    assert np.all(np.isinf(rl.diagnostics()[SAFETY_SPEED]))  # the failsafe did not act


# ---- the failsafe -------------------------------------------------------------------------------


def test_the_leaders_stopping_distance_is_the_discrete_sum():
    # braking 0.3 m/s per step from 10 m/s: one step at 10 m/s, then 9.7, 9.4, ... 0.1 m/s
    speeds = [10.0] + [10.0 - 0.3 * k for k in range(1, 34)]
    assert stopping_distance(10.0, 3.0, DT) == pytest.approx(DT * sum(speeds), abs=1e-9)
    assert stopping_distance(0.0, 3.0, DT) == 0.0


def test_the_failsafe_speed_stops_in_the_room_it_has():
    s = np.array([0.5, 2.5, 5.0, 20.0, 60.0, 150.0])
    v_l = np.array([0.0, 0.0, 0.0, 0.0, 10.0, 30.0])
    v_safe = failsafe_speed(s, v_l, DT)
    room = s + stopping_distance(v_l, 3.0, DT) - 2.5
    assert np.all(v_safe[room <= 0] == 0.0)
    # braking 3 m/s^2 from v_safe in 0.1-s steps covers exactly the room (the formula's h + rest)
    for v0, d in zip(v_safe[room > 0], room[room > 0], strict=True):
        r = 3.0 * DT
        n = math.floor(v0 / r)
        covered = n * (n - 1) * r * DT / 2 + n * r * DT + (v0 - n * r) * (n * DT + DT)
        assert covered == pytest.approx(d, abs=1e-9)
        assert abs(v0 - math.sqrt(2 * 3.0 * d)) < 3.0 * DT * 2  # near the continuous answer
    assert np.all(np.diff(failsafe_speed(np.linspace(3, 100, 50), 0.0, DT)) > 0)


def test_the_failsafe_brakes_where_the_policy_would_not(circles_rl_checkpoint):
    path = str(circles_rl_checkpoint)
    on = CirclesRL(CirclesRLParams(checkpoint=path), dt=DT)
    off = CirclesRL(CirclesRLParams(checkpoint=path, failsafe="off"), dt=DT)
    obs = _obs([30.0, 20.0], [15.0, 40.0], [0.0, 20.0])  # closing on a stopped car; cruising
    cmd_on, cmd_off = on.step(obs), off.step(obs)
    assert cmd_on[0] == pytest.approx(30.0 - 3.0 * DT)  # the failsafe brakes at b = 3 m/s^2
    assert cmd_off[0] > cmd_on[0]  # the policy alone brakes less
    assert cmd_on[1] == cmd_off[1]  # no failsafe where there is room
    v_safety = on.diagnostics()[SAFETY_SPEED]
    assert v_safety[0] == cmd_on[0] and math.isinf(v_safety[1])
    assert np.all(np.isinf(off.diagnostics()[SAFETY_SPEED]))


def test_eq4_can_be_layered_on_top(circles_rl_checkpoint):
    p = CirclesRLParams(checkpoint=str(circles_rl_checkpoint), safety="eq4")
    ctrl = CirclesRL(p, dt=DT)
    obs = _obs([20.0, 20.0], [25.0, 200.0], [15.0, 20.0], a_l=[-1.0, 0.0])
    cmd = ctrl.step(obs)
    v_fs = eq4_speed(obs.s, obs.v, obs.v_l, obs.a_l)
    assert np.all(cmd <= np.maximum(v_fs, 0.0) + 1e-12)
    assert np.all(ctrl.diagnostics()[SAFETY_SPEED] <= v_fs)


# ---- no leader ----------------------------------------------------------------------------------


def test_without_a_leader_it_sees_a_virtual_one_at_its_own_speed(rl):
    v = np.array([0.0, 15.0, 30.0, 39.99])
    cmd = rl.step(_obs(v, [INF] * 4, [NAN] * 4, a_l=[NAN] * 4))
    a = np.clip(rl.acceleration(v, v, np.full(4, FREE_GAP)), -3.0, 1.5)
    np.testing.assert_allclose(cmd, np.minimum(v + a * DT, 40.0), rtol=0, atol=1e-12)
    assert np.all(a[:3] > 0.5)  # its own gap closing: it speeds up, as towards a far leader
    assert cmd[-1] <= 40.0  # v_max caps it
    assert np.all(np.isinf(rl.diagnostics()[SAFETY_SPEED]))
    assert rl.step(_obs([], [], [])).shape == (0,)


# ---- the closed-loop references -----------------------------------------------------------------


def follow(ctrl: CirclesRL, v0: float, gap0: float, steps: int, leader_speed) -> np.ndarray:
    """Gaps [m] after each step of one AV behind a leader, the training's ballistic update.

    Both start at ``v0`` [m/s], ``gap0`` [m] apart (bumper to bumper); ``leader_speed(t)``
    gives the leader's speed [m/s] and acceleration [m/s^2] at time ``t`` [s]. Per step the
    controller sees the exact state, then both move: ``x += max(v dt + a dt^2 / 2, 0)``,
    ``v = max(v + a dt, 0)`` (the command).
    """
    x_l, x, v = gap0 + LENGTH, 0.0, v0
    gaps = np.empty(steps)
    for k in range(steps):
        u, a_l = leader_speed(k * DT)
        cmd = ctrl.step(_obs(v, x_l - x - LENGTH, u, a_l))[0]
        a = ctrl.last_accel[0]
        x += max(v * DT + a * DT * DT / 2.0, 0.0)
        v = cmd
        x_l += u * DT + a_l * DT * DT / 2.0
        gaps[k] = x_l - x - LENGTH
    return gaps


@pytest.mark.parametrize("speed", sorted(STEADY_GAP))
def test_behind_a_constant_leader_the_readme_gaps_after_150_s(rl, speed):
    # Tolerance 0.1 m: the README rounds to 0.1 m; the loop settles within 150 s from any of
    # these starts (the end gap agrees to 0.01 m from 10, 20 or 50 m).
    ends = [follow(rl, speed, gap0, 1500, lambda t: (speed, 0.0))[-1] for gap0 in (10, 20, 50)]
    assert max(ends) - min(ends) < 0.01
    assert ends[1] == pytest.approx(STEADY_GAP[speed], abs=0.1)
    # "about 2.9-3.0 s": 2.99 / 2.84 / 2.89 s (the README's own gaps give 56.7 / 20 = 2.84 s)
    assert 2.8 <= ends[1] / speed <= 3.0


@pytest.mark.parametrize("speed", sorted(SINE_GAPS))
def test_behind_a_sinusoidal_leader_the_readme_gap_ranges_without_collision(rl, speed):
    w = 2.0 * math.pi / 60.0  # [rad/s] a 60-s period

    def leader(t: float) -> tuple[float, float]:
        if t < 150.0:
            return speed, 0.0
        return speed + 5.0 * math.sin(w * (t - 150.0)), 5.0 * w * math.cos(w * (t - 150.0))

    gaps = follow(rl, speed, 20.0, 1500 + 3000, leader)[1499:]  # from 150 s, five periods
    low, high = SINE_GAPS[speed]
    # Tolerance 1 m: the README gives the range in whole metres (ours: 12.5-46.5,
    # 34.5-76.0, 57.2-108.5 m); the swing is periodic after the first period.
    assert gaps.min() == pytest.approx(low, abs=1.0)
    assert gaps.max() == pytest.approx(high, abs=1.0)
    assert gaps.min() > 2.5  # no collision, and the failsafe's margin kept


# ---- the scenario's view ------------------------------------------------------------------------


def test_it_is_a_builtin_kind():
    assert controller_class("circles_rl") is CirclesRL


def test_a_scenario_without_a_checkpoint_is_a_one_line_error():
    with pytest.raises(ScenarioError) as exc:
        load_scenario("paper_platoon.toml", ["controller.kind=circles_rl"])
    message = str(exc.value)
    assert "\n" not in message and "controller.params.checkpoint = ''" in message


def test_a_missing_checkpoint_is_a_one_line_error_naming_it(tmp_path):
    path = tmp_path / "missing.zip"
    with pytest.raises(CheckpointError, match=f"^{path}: no such checkpoint file$"):
        CirclesRL(CirclesRLParams(checkpoint=str(path)))
    with pytest.raises(ValueError, match="a_min"):
        CirclesRLParams(checkpoint="x.zip", a_min=0.0, a_max=0.0)
