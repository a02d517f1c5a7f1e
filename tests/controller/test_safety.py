"""The safety layer (eq. (4) of the seed paper) on the two baselines of Stern et al. 2018.

Pure numpy: the filter's known answers, its diagnostics, and a closed loop behind a leader that
brakes hard, with and without the filter.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from i24sim.controller import (
    DESIRED_SPEED,
    SAFETY_SPEED,
    ControllerParams,
    FollowerStopper,
    PISaturation,
    safety_speed,
)
from i24sim.controller.baselines import (
    FollowerStopperParams,
    PISaturationParams,
    follower_stopper_speed,
)
from i24sim.controller.protocol import Observation
from i24sim.controller.safety import SAFETY_LAYERS, SafetyLayer, eq4_filter, eq4_speed

INF = math.inf
NAN = math.nan
TABLE_III = ControllerParams()
FS_FIXED = FollowerStopperParams(u_source="fixed")  # U = 30 m/s: faster than the leaders here
KINDS = {
    "follower_stopper": (FollowerStopper, FS_FIXED),
    "pi_saturation": (PISaturation, PISaturationParams()),
}


def controller(kind: str, safety: str):
    """A baseline with the given safety layer (FollowerStopper with the fixed U = 30 m/s)."""
    cls, params = KINDS[kind]
    return cls(replace(params, safety=safety), dt=0.1)


def obs(v, s, v_l, a_l, t=0.0):
    """An observation of AVs in slots 0, 1, ...; a leader where ``s`` is finite."""
    v = np.atleast_1d(np.asarray(v, dtype=float))
    n = v.size
    s = np.broadcast_to(np.asarray(s, dtype=float), (n,))
    v_l = np.where(np.isfinite(s), np.broadcast_to(np.asarray(v_l, dtype=float), (n,)), NAN)
    a_l = np.where(np.isfinite(s), np.broadcast_to(np.asarray(a_l, dtype=float), (n,)), NAN)
    return Observation(
        t=t, dt=0.1, ids=[f"av{k}" for k in range(n)], slots=np.arange(n), x=np.full(n, NAN),
        v=v, s=s, v_l=v_l, a_l=a_l, leaders=["lead" if np.isfinite(g) else "" for g in s],
    )  # fmt: skip


# ---------------------------------------------------------------- the filter itself


def test_eq4_speed_is_the_two_layer_safety_speed_and_inf_without_leader():
    s, v = np.array([20.0, 8.0, INF]), np.full(3, 25.0)
    v_l, a_l = np.array([20.0, 25.0, NAN]), np.array([-2.0, 0.0, NAN])
    got = eq4_speed(s, v, v_l, a_l)
    np.testing.assert_array_equal(got[:2], safety_speed(s[:2], v[:2], v_l[:2], a_l[:2]))
    assert got[2] == INF
    # (20 - 5 + 20 * 5 - 2 * 12.5 - 25 * 2.5) / (0.5 + 2.5), Table III
    assert got[0] == pytest.approx((20.0 - 5.0 + 100.0 - 25.0 - 62.5) / 3.0)


def test_eq4_speed_takes_table_iii_from_the_two_layer_params_and_other_values():
    assert eq4_speed(10.0, 0.0, 0.0, 0.0) == pytest.approx(
        (10.0 - TABLE_III.s_min) / (TABLE_III.h_min + TABLE_III.tau_s / 2)
    )
    tighter = ControllerParams(s_min=2.0, h_min=1.0, tau_s=2.0)
    assert eq4_speed(10.0, 0.0, 0.0, 0.0, tighter) == pytest.approx(8.0 / 2.0)


def test_unknown_leader_acceleration_counts_as_zero():
    assert eq4_speed(30.0, 20.0, 20.0, NAN) == eq4_speed(30.0, 20.0, 20.0, 0.0)


def test_filter_caps_and_never_commands_below_zero():
    got = eq4_filter(np.array([20.0, 20.0, 20.0, 20.0]), np.array([30.0, 12.0, -4.0, INF]))
    np.testing.assert_array_equal(got, [20.0, 12.0, 0.0, 20.0])


def test_layer_rejects_unknown_kinds():
    assert SAFETY_LAYERS == ("none", "eq4")
    with pytest.raises(ValueError, match="must be one of none, eq4"):
        SafetyLayer("aeb")


# ---------------------------------------------------------------- the option on the baselines


@pytest.mark.parametrize("cls", [FollowerStopperParams, PISaturationParams])
def test_default_is_none_and_unknown_values_are_rejected(cls):
    assert cls().safety == "none"
    with pytest.raises(ValueError, match=r"safety = 'aeb' \(must be one of none, eq4\)"):
        cls(safety="aeb")


SCENES = st.tuples(
    st.floats(0.0, 40.0),  # v [m/s]
    st.one_of(st.floats(-2.0, 200.0), st.just(INF)),  # s [m]
    st.floats(0.0, 40.0),  # v_l [m/s]
    st.floats(-9.0, 3.0),  # a_l [m/s^2]
)


@settings(max_examples=200, deadline=None)
@given(scenes=st.lists(SCENES, min_size=1, max_size=6), kind=st.sampled_from(sorted(KINDS)))
def test_eq4_never_commands_above_v_fs_and_equals_the_law_below_it(scenes, kind):
    v, s, v_l, a_l = (np.array(c) for c in zip(*scenes, strict=True))
    o = obs(v, s, v_l, a_l)
    plain, safe = controller(kind, "none"), controller(kind, "eq4")
    law, got = plain.step(o), safe.step(o)
    v_fs = eq4_speed(o.s, o.v, o.v_l, o.a_l)
    assert np.all(got <= np.maximum(v_fs, 0.0)) and np.all(got >= 0.0)
    np.testing.assert_array_equal(got, np.minimum(law, np.maximum(v_fs, 0.0)))
    free = law <= v_fs  # where v_fs is larger (or no leader): the unfiltered command
    np.testing.assert_array_equal(got[free], law[free])
    np.testing.assert_array_equal(safe.diagnostics()[SAFETY_SPEED], v_fs)


def test_follower_stopper_known_answer():
    # AV at 25 m/s, 10 m behind a leader at 25 m/s that starts braking at 3 m/s^2: no closing
    # speed yet, so beyond dx_3 = 6 m FollowerStopper commands U = 30 m/s; eq. (4):
    # v_fs = (10 - 5 + 125 - 37.5 - 62.5) / (0.5 + 2.5) = 10 m/s.
    o = obs(25.0, 10.0, 25.0, -3.0)
    assert follower_stopper_speed(o.s, o.v, o.v_l, 30.0, FS_FIXED)[0] == 30.0
    assert controller("follower_stopper", "eq4").step(o)[0] == pytest.approx(10.0)
    assert controller("follower_stopper", "none").step(o)[0] == 30.0


@pytest.mark.parametrize("kind", sorted(KINDS))
def test_safety_speed_diagnostic_only_with_eq4(kind):
    o = obs([20.0, 20.0], [30.0, INF], 20.0, 0.0)
    plain, safe = controller(kind, "none"), controller(kind, "eq4")
    plain.step(o)
    safe.step(o)
    assert set(plain.diagnostics()) == {DESIRED_SPEED}
    diag = safe.diagnostics()
    assert set(diag) == {DESIRED_SPEED, SAFETY_SPEED}
    assert diag[SAFETY_SPEED][1] == INF
    assert diag[SAFETY_SPEED][0] == pytest.approx(eq4_speed(30.0, 20.0, 20.0, 0.0))
    np.testing.assert_array_equal(diag[DESIRED_SPEED], plain.diagnostics()[DESIRED_SPEED])


def test_pi_remembers_the_filtered_command():
    ctrl = controller("pi_saturation", "eq4")
    o = obs(25.0, 8.0, 20.0, -3.0)
    cmd = ctrl.step(o)
    assert ctrl._prev[0] == cmd[0]  # the recursion's v_cmd is the command the AV applies


def test_pi_without_avs():
    ctrl = controller("pi_saturation", "eq4")
    assert ctrl.step(obs(np.empty(0), np.empty(0), np.empty(0), np.empty(0))).size == 0
    assert ctrl.diagnostics()[SAFETY_SPEED].size == 0


# ---------------------------------------------------------------- closed loop: a leader brakes

DT = 0.1  # [s] control step, as the coupling's
V0 = 25.0  # [m/s] cruise speed of leader and AV
LEAD_DECEL = 5.0  # [m/s^2] the leader's hard braking, 25 -> 0 m/s in 5 s
AV_BRAKE = 9.0  # [m/s^2] bound of the AV's braking (the kinematic model's)
AV_ACCEL = 3.0  # [m/s^2] bound of the AV's acceleration (only matters while closing in)
LAG = 0.5  # [s] the [av] default first-order actuation lag (coupling/av/actuation.py)
CRUISE_S = 120.0  # [s] behind a leader at V0 first, from START_GAP: the AV settles at its gap
START_GAP = 30.0  # [m]


def drive(ctrl, gap: float, cruise_s: float, lag: bool) -> tuple[float, float]:
    """Follow a leader at V0 for ``cruise_s``, then it brakes at LEAD_DECEL to a stop.

    The AV starts at V0 ``gap`` behind. Its speed follows the command (``lag``: through the
    first-order lag, never above the command's ``v_safety``, as the actuation model does)
    within -AV_BRAKE and +AV_ACCEL; positions advance with the mean speed of the step.

    Returns:
        ``(gap at the start of the braking [m], smallest gap from then on [m])``; the loop stops
        at contact (gap <= 0).
    """
    alpha = 1.0 - math.exp(-DT / LAG)
    x_l, v_l, x, v = gap, V0, 0.0, V0
    n_cruise = round(cruise_s / DT)
    n = n_cruise + round((V0 / LEAD_DECEL + 10.0) / DT)
    at_brake, smallest = gap, INF
    for k in range(n):
        a_l = -LEAD_DECEL if k >= n_cruise and v_l > 0.0 else 0.0
        s = x_l - x
        if k == n_cruise:
            at_brake = s
        if k >= n_cruise:
            smallest = min(smallest, s)
        if s <= 0.0:
            break
        cmd = float(ctrl.step(obs(v, s, v_l, a_l, t=k * DT))[0])
        if lag:
            v_fs = ctrl.diagnostics().get(SAFETY_SPEED, [INF])[0]
            cmd = min(v + alpha * (cmd - v), max(v_fs, 0.0))
        v_new = min(max(cmd, v - AV_BRAKE * DT, 0.0), v + AV_ACCEL * DT)
        v_l_new = max(v_l + a_l * DT, 0.0)
        x += 0.5 * (v + v_new) * DT
        x_l += 0.5 * (v_l + v_l_new) * DT
        v, v_l = v_new, v_l_new
    return at_brake, smallest


def equilibrium_gap(kind: str, safety: str) -> float:
    """The gap [m] the baseline settles at behind a leader at V0 (CRUISE_S from START_GAP)."""
    return drive(controller(kind, safety), START_GAP, CRUISE_S, lag=False)[0]


def test_equilibrium_gaps():
    """Measured: the published laws settle at a few metres at 25 m/s, eq. (4) at 17.5 m."""
    # FollowerStopper (U = 30 > 25 m/s): at dx_2 = 5.25 m, where it commands v_l
    assert equilibrium_gap("follower_stopper", "none") == pytest.approx(5.25, abs=0.1)
    # PI with saturation: closes while U > v_l and stops at dx_s = 4 m (alpha = 0)
    assert equilibrium_gap("pi_saturation", "none") == pytest.approx(4.0, abs=0.1)
    # eq. (4) at v = v_l, a_l = 0: v_fs = v at s = s_min + h_min v = 5 + 0.5 * 25
    for kind in KINDS:
        assert equilibrium_gap(kind, "eq4") == pytest.approx(17.5, abs=0.1)


@pytest.mark.parametrize("lag", [False, True], ids=["kinematic", "first_order"])
@pytest.mark.parametrize("kind", sorted(KINDS))
def test_eq4_never_reaches_the_braking_leader(kind, lag):
    """From its own equilibrium, and from the published law's (a gap eq. (4) never allows)."""
    at, smallest = drive(controller(kind, "eq4"), START_GAP, CRUISE_S, lag)
    assert at == pytest.approx(17.5, abs=0.1)
    assert smallest > 10.0  # measured: 12.25 m
    short = equilibrium_gap(kind, "none")
    at, smallest = drive(controller(kind, "eq4"), short, 0.0, lag)
    assert smallest == pytest.approx(short)  # the filter brakes at once: the gap only grows


@pytest.mark.parametrize("lag", [False, True], ids=["kinematic", "first_order"])
def test_without_the_filter_pi_runs_into_the_braking_leader(lag):
    """Measured: PI with saturation reacts only inside dx_s + gamma = 6 m and collides."""
    assert drive(controller("pi_saturation", "none"), START_GAP, 0.0, lag)[1] <= 0.0
    at, smallest = drive(controller("pi_saturation", "none"), START_GAP, CRUISE_S, lag)
    assert 3.5 < at < 4.1  # measured: 4.0 m (kinematic), 3.7 m (first-order)
    if lag:  # from its equilibrium: contact with the actuation lag
        assert smallest <= 0.0
    else:  # with instant tracking it stops 1.5 m short
        assert 0.0 < smallest < 2.0


@pytest.mark.parametrize("lag", [False, True], ids=["kinematic", "first_order"])
def test_without_the_filter_follower_stopper_stops_short_here(lag):
    """Measured: FollowerStopper alone, braking up to 9 m/s^2, stops 3.8-5.3 m short of this
    leader (its stop threshold dx_1 = 4.5 m + dv_-^2 / 3 grows with the closing speed): this
    case does not reproduce its freeway collisions (docs/controllers.md)."""
    for gap, cruise in ((START_GAP, CRUISE_S), (START_GAP, 0.0)):
        smallest = drive(controller("follower_stopper", "none"), gap, cruise, lag)[1]
        assert 3.0 < smallest < 6.0
