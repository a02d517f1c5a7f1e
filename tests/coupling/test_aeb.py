"""The AEB layer (``coupling/av/aeb.py``): the required deceleration and the brake's rule."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

from i24sim.coupling.av.aeb import EVENT_COLUMNS, EmergencyBrake, required_decel
from i24sim.scenarios.schema import AV

DT = 0.1


def _closest_gap(s: float, v: float, v_l: float, b: float, a: float, dt: float = 1e-3) -> float:
    """Smallest gap [m] when the follower brakes at ``a`` and the leader at ``b`` to a stop."""
    gap = s
    while v > 0.0:
        v, v_l = max(v - a * dt, 0.0), max(v_l - b * dt, 0.0)
        s += (v_l - v) * dt
        gap = min(gap, s)
    return gap


def test_closed_forms():
    # constant-speed leader: (v - v_l)^2 / (2 d)
    assert required_decel(22.0, 20.0, 10.0, 0.0, 2.0) == pytest.approx(100.0 / 40.0)
    # stationary leader: v^2 / (2 d)
    assert required_decel(52.0, 20.0, 0.0, 0.0, 2.0) == pytest.approx(400.0 / 100.0)
    # the leader stops first: both stopping distances
    expect = 20.0**2 / (2.0 * (30.0 + 20.0**2 / (2.0 * 6.0)))
    assert required_decel(32.0, 20.0, 20.0, -6.0, 2.0) == pytest.approx(expect)


def test_no_conflict_gives_zero_and_inside_the_margin_gives_inf():
    assert required_decel(30.0, 10.0, 15.0, 0.0, 2.0) == 0.0  # opening
    assert required_decel(np.inf, 30.0, np.nan, np.nan, 2.0) == 0.0  # no leader
    assert math.isinf(required_decel(1.0, 5.0, 5.0, 0.0, 2.0))
    assert required_decel(1.0, 0.0, 0.0, 0.0, 2.0) == 0.0  # stopped inside the margin


@pytest.mark.parametrize("seed", range(5))
def test_braking_at_the_required_deceleration_keeps_exactly_the_margin(seed):
    rng = np.random.default_rng(seed)
    for _ in range(40):
        s, v, v_l = rng.uniform(5, 80), rng.uniform(1, 35), rng.uniform(0, 35)
        b = rng.choice([0.0, rng.uniform(0.5, 8.0)])
        a = float(required_decel(s, v, v_l, -b, 2.0))
        if a < 0.05 or not math.isfinite(a):
            continue
        assert _closest_gap(s, v, v_l, b, a) == pytest.approx(2.0, abs=0.05)
        assert _closest_gap(s, v, v_l, b, 0.95 * a) < 2.0  # any less braking is too little


def _state(v, slots=(0,), ids=("av",)):
    return SimpleNamespace(ids=list(ids), slots=np.array(slots), v=np.array(v, dtype=float))


def _sensed(s, v_l, a_l=0.0):
    n = len(np.atleast_1d(s))
    return (np.array(np.atleast_1d(s), float), np.array(np.atleast_1d(v_l), float),
            np.full(n, a_l), ["lead"] * n)  # fmt: skip


def test_engages_beyond_decel_brakes_within_bounds_and_releases():
    aeb = EmergencyBrake(decel=3.0, emergency_decel=9.0, margin=2.0, dt=DT)
    # 20 m/s onto a stopped car 40 m ahead: needs 400 / 76 = 5.3 m/s^2
    out = aeb.apply(0.0, _state([20.0]), _sensed(40.0, 0.0), np.array([19.7]))
    assert out[0] == pytest.approx(20.0 - 400.0 / 76.0 * DT)
    # a gentler need (2 m/s^2) while engaged and closing: braked at decel, not released
    out = aeb.apply(0.1, _state([19.0]), _sensed(92.25, 0.0), np.array([19.0]))
    assert out[0] == pytest.approx(19.0 - 3.0 * DT)
    # the AV no longer closes in: released, the command passes unchanged
    out = aeb.apply(0.2, _state([5.0]), _sensed(30.0, 6.0), np.array([5.2]))
    assert out[0] == 5.2
    assert aeb.summary() == {"aeb_activations": 1, "aeb_time_s": 0.2, "aeb_peak_decel": 5.263}
    table = aeb.table()
    assert tuple(table.columns) == EVENT_COLUMNS and len(table) == 1
    assert table.iloc[0].a_req == pytest.approx(400.0 / 76.0)


def test_never_brakes_less_than_the_command_or_beyond_emergency_decel():
    aeb = EmergencyBrake(decel=3.0, emergency_decel=9.0, margin=2.0, dt=DT)
    state = _state([30.0, 30.0, 30.0], slots=(0, 1, 2), ids=("a", "b", "c"))
    cmd = np.array([0.0, 29.5, 29.9])
    out = aeb.apply(0.0, state, _sensed([10.0, 10.0, 300.0], [0.0, 0.0, 0.0]), cmd)
    assert out[0] == 0.0  # the command already brakes harder
    assert out[1] == pytest.approx(30.0 - 9.0 * DT)  # needs more than 9: 9
    assert out[2] == 29.9  # 300 m: the ACC's own braking suffices


def test_off_builds_nothing():
    assert EmergencyBrake.from_scenario(AV(aeb="off"), DT) is None
    aeb = EmergencyBrake.from_scenario(AV(), DT)
    assert (aeb.decel, aeb.emergency_decel, aeb.margin) == (3.0, 9.0, 2.0)


def test_the_screen_never_skips_an_av_that_needs_the_aeb():
    """Only AVs with v^2 > 2 decel d are evaluated: the same braking as evaluating all."""
    rng = np.random.default_rng(7)
    n = 2000
    v = rng.uniform(0, 35, n)
    s, v_l, a_l = rng.uniform(0, 120, n), rng.uniform(0, 35, n), -rng.uniform(0, 8, n)
    s[::9] = np.inf
    aeb = EmergencyBrake(decel=3.0, emergency_decel=9.0, margin=2.0, dt=DT)
    ids = [f"a{i}" for i in range(n)]
    out = aeb.apply(0.0, _state(v, slots=range(n), ids=ids), (s, v_l, a_l, [""] * n), v.copy())
    a_req = required_decel(s, v, v_l, a_l, 2.0)
    active = a_req > 3.0
    assert active.any() and (~active).any()
    brake = np.minimum(9.0, np.maximum(3.0, a_req))
    expect = np.where(active, np.minimum(v, np.maximum(v - brake * DT, 0.0)), v)
    np.testing.assert_array_equal(out, expect)


def test_avs_driven_by_sumo_are_left_alone():
    aeb = EmergencyBrake(decel=3.0, emergency_decel=9.0, margin=2.0, dt=DT)
    state = _state([20.0, 20.0], slots=(0, 1), ids=("ramp", "main"))
    sensed = _sensed([40.0, 40.0], [0.0, 0.0])
    out = aeb.apply(0.0, state, sensed, np.array([19.7, 19.7]), np.array([True, False]))
    assert out[0] == 19.7 and out[1] < 19.7
    assert aeb.table().av.tolist() == ["main"] and aeb.last_active.tolist() == [False, True]
