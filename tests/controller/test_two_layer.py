import dataclasses
import math
from collections import deque

import numpy as np
import pytest

from i24sim.controller import ControllerParams, TwoLayerController, command_speed, desired_speed

SEG_X = 402.335 + 804.67 * np.arange(20)
SEG_V = np.linspace(30.0, 8.0, 20)
FLAT_X = np.array([0.0, 20000.0])
FLAT_20 = np.array([20.0, 20.0])  # TSE giving v_des = 20 m/s everywhere
INF = math.inf
NAN = math.nan


def authors(params=None, dt=0.1, tse=(FLAT_X, FLAT_20)):
    params = dataclasses.replace(params or ControllerParams(), variant="authors")
    ctrl = TwoLayerController(params, dt=dt)
    if tse is not None:
        ctrl.set_tse(*tse)
    return ctrl


def one(ctrl, vid, v, s, v_l, x=0.0, a_l=0.0, leader=None):
    """Step a single AV; returns its command [m/s]."""
    leaders = None if leader is None else [leader]
    return float(ctrl.step_arrays([vid], [x], [v], [s], [v_l], [a_l], leader_ids=leaders)[0])


class ScalarAuthors:
    """Reference for the authors' variant: plain Python per vehicle, deque history, polyfit."""

    def __init__(self, params, dt):
        self.p, self.dt = params, dt
        self.size = round(5.0 / dt) + 1
        self.mem = {}
        self.seg = None

    def step(self, ids, x, v, s, v_l, leader_ids):
        p, dt = self.p, self.dt
        mem, out = {}, []
        for i, vid in enumerate(ids):
            m = self.mem.get(vid) or {"prev": None, "vf": None, "hist": deque(maxlen=self.size)}
            lead = None if leader_ids is None else leader_ids[i]
            if s[i] == INF:
                m["vf"] = None
                m["hist"].clear()
            else:
                if m["vf"] is None or (leader_ids is not None and lead != m.get("leader")):
                    m["vf"] = v_l[i]
                    m["hist"].clear()
                else:
                    m["vf"] = 0.9 * m["vf"] + 0.1 * v_l[i]
                m["hist"].append(m["vf"])
            if leader_ids is not None:
                m["leader"] = lead
            hist = list(m["hist"])
            slope = np.polyfit(dt * np.arange(len(hist)), hist, 1)[0] if len(hist) >= 2 else 0.0
            a_l = min(0.0, slope)
            v_des = v[i] if self.seg is None else float(desired_speed(x[i], *self.seg, p.w))
            v_des = min(max(v_des, v[i] - 3.0 * dt), v[i] + 1.5 * dt)
            if s[i] == INF:
                v_c = min(max(v_des, 0.0), p.v_max)
            else:
                h = p.h_max if v[i] == 0 else min(max(s[i] / v[i], 0.0), p.h_max)
                blend = v[i] if m["prev"] is None else m["prev"]
                if h < 1:
                    target = blend
                elif h <= 2:
                    target = (2 - h) * blend + (h - 1) * v_des
                else:
                    target = v_des
                lower = target + p.kp * (h - p.h_des) + p.kd * (m["vf"] - v[i])
                tau = p.tau_s
                v_fs = (s[i] - p.s_min + m["vf"] * tau + 0.5 * a_l * tau**2 - 0.5 * v[i] * tau) / (
                    p.h_min + 0.5 * tau
                )
                v_c = min(max(0.0, min(lower, v_fs)), p.v_max)
            m["prev"] = v_c
            mem[vid] = m
            out.append(v_c)
        self.mem = mem
        return np.array(out)


# ---------------------------------------------------------------- construction


def test_defaults():
    ctrl = TwoLayerController()
    assert ctrl.variant == "paper"
    assert ctrl.dt == 0.1
    assert ctrl.params == ControllerParams()
    assert not ctrl.has_tse


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"dt": 0.0}, r"dt = 0\.0 \(must be > 0"),
        ({"dt": -0.1}, r"dt = -0\.1"),
        ({"dt": math.nan}, r"dt = nan"),
        ({"dt": "0.1"}, r"dt = '0\.1'"),
        ({"params": {"kp": 1.0}}, r"params = .*ControllerParams"),
    ],
)
def test_bad_construction_raises(kwargs, message):  # a bad variant: test_controller_params
    params = kwargs.pop("params", None)
    with pytest.raises(ValueError, match=message):
        TwoLayerController(params, **kwargs)


@pytest.mark.parametrize("variant", ["paper", "authors"])
def test_bad_step_arguments_raise(variant):
    ctrl = TwoLayerController(ControllerParams(variant=variant))
    ok = np.zeros(2)
    with pytest.raises(ValueError, match=r"v has shape \(3,\) \(must be \(2,\)"):
        ctrl.step_arrays(["a", "b"], ok, np.zeros(3), ok, ok, ok)
    with pytest.raises(ValueError, match=r"leader_ids has length 1"):
        ctrl.step_arrays(["a", "b"], ok, ok, ok, ok, ok, leader_ids=["l"])
    with pytest.raises(ValueError, match=r"ids must be unique"):
        ctrl.step_arrays(["a", "a"], ok, ok, ok, ok, ok)


def test_bad_tse_raises_and_keeps_the_previous_snapshot():
    ctrl = TwoLayerController()
    ctrl.set_tse(FLAT_X, [25.0, 25.0])
    with pytest.raises(ValueError, match="strictly increasing"):
        ctrl.set_tse([1.0, 0.0], [1.0, 2.0])
    assert one(ctrl, "a", 20.0, INF, NAN) == 25.0


@pytest.mark.parametrize("variant", ["paper", "authors"])
def test_empty_step(variant):
    ctrl = TwoLayerController(ControllerParams(variant=variant))
    e = np.empty(0)
    assert ctrl.step_arrays([], e, e, e, e, e).shape == (0,)
    assert ctrl.tracked_ids == ()


# ---------------------------------------------------------------- paper variant


def test_paper_variant_is_command_speed_every_step():
    rng = np.random.default_rng(3)
    ctrl = TwoLayerController()
    ids = [f"av{i}" for i in range(30)]
    for step in range(20):
        if step % 7 == 0:
            seg_v = SEG_V + rng.normal(0.0, 2.0, SEG_V.size)
            seg_v[rng.random(SEG_V.size) < 0.2] = NAN
            ctrl.set_tse(SEG_X, seg_v)
        x = rng.uniform(-1000.0, 17000.0, 30)
        v = rng.uniform(0.0, 35.0, 30)
        s = np.where(rng.random(30) < 0.2, INF, rng.uniform(1.0, 200.0, 30))
        v_l = np.where(s == INF, NAN, rng.uniform(0.0, 35.0, 30))
        a_l = np.where(s == INF, NAN, rng.uniform(-4.0, 2.0, 30))
        got = ctrl.step_arrays(ids, x, v, s, v_l, a_l)
        np.testing.assert_array_equal(got, command_speed(x, v, s, v_l, a_l, SEG_X, seg_v))


def test_paper_variant_without_tse_uses_own_speed():
    ctrl = TwoLayerController()
    got = ctrl.step_arrays(
        ["a", "b"], [0.0, 0.0], [20.0, 13.0], [40.0, INF], [18.0, NAN], [0.0, NAN]
    )
    np.testing.assert_allclose(got, [19.0, 13.0])
    ctrl.set_tse(FLAT_X, [NAN, NAN])
    assert not ctrl.has_tse
    got = ctrl.step_arrays(
        ["a", "b"], [0.0, 0.0], [20.0, 13.0], [40.0, INF], [18.0, NAN], [0.0, NAN]
    )
    np.testing.assert_allclose(got, [19.0, 13.0])


def test_without_the_upper_layer_the_desired_speed_is_the_cap():
    """``upper = "none"``: an ACC at ``h_des`` cruising at ``v_max``, whatever the TSE says."""
    params = ControllerParams(upper="none", v_max=31.29)
    ctrl = TwoLayerController(params)
    ctrl.set_tse(FLAT_X, [10.0, 10.0])  # a slow TSE the upper layer would follow
    x, v, s = [0.0, 0.0], [20.0, 25.0], [200.0, INF]
    got = ctrl.step_arrays(["a", "b"], x, v, s, [20.0, NAN], [0.0, NAN])
    np.testing.assert_array_equal(ctrl.last_desired_speed, [31.29, 31.29])
    ref = command_speed(
        np.array(x),
        np.array(v),
        np.array(s),
        np.array([20.0, NAN]),
        np.array([0.0, NAN]),
        FLAT_X,
        np.array([31.29, 31.29]),
        params,
    )
    np.testing.assert_array_equal(got, ref)
    with_tse = TwoLayerController(ControllerParams(v_max=31.29))
    with_tse.set_tse(FLAT_X, [10.0, 10.0])
    with_tse.step_arrays(["a", "b"], x, v, s, [20.0, NAN], [0.0, NAN])
    assert (with_tse.last_desired_speed < 31.29).all()


def test_paper_variant_is_memoryless():
    ctrl = TwoLayerController()
    ctrl.set_tse(FLAT_X, [20.0, 20.0])
    first = one(ctrl, "a", 20.0, 20.0, 20.0)
    assert [one(ctrl, "a", 20.0, 20.0, 20.0) for _ in range(3)] == [first] * 3


@pytest.mark.parametrize("kernel", ["gaussian", "triangular", "quartic"])
def test_paper_variant_with_other_kernels(kernel):
    params = ControllerParams(kernel=kernel)
    ctrl = TwoLayerController(params)
    ctrl.set_tse(SEG_X, SEG_V)
    x = np.array([0.0, 5000.0, 12000.0])
    got = ctrl.step_arrays(
        ["a", "b", "c"], x, np.full(3, 20.0), np.full(3, INF), *np.full((2, 3), NAN)
    )
    np.testing.assert_allclose(got, desired_speed(x, SEG_X, SEG_V, 3000.0, kernel), rtol=1e-14)
    np.testing.assert_allclose(ctrl.last_desired_speed, got, rtol=1e-14)


# ---------------------------------------------------------------- authors variant


def test_rate_limit_of_the_desired_speed():
    ctrl = authors(tse=(FLAT_X, np.array([30.0, 30.0])))
    assert one(ctrl, "a", 20.0, INF, NAN) == pytest.approx(20.0 + 1.5 * 0.1)
    ctrl.set_tse(FLAT_X, [5.0, 5.0])
    assert one(ctrl, "a", 20.0, INF, NAN) == pytest.approx(20.0 - 3.0 * 0.1)
    assert ctrl.last_desired_speed[0] == pytest.approx(19.7)
    ctrl.set_tse(FLAT_X, [20.1, 20.1])
    assert one(ctrl, "a", 20.0, INF, NAN) == pytest.approx(20.1)
    slow = authors(dt=0.5, tse=(FLAT_X, np.array([30.0, 30.0])))
    assert one(slow, "a", 20.0, INF, NAN) == pytest.approx(20.75)


def test_paper_variant_has_no_rate_limit():
    ctrl = TwoLayerController()
    ctrl.set_tse(FLAT_X, [30.0, 30.0])
    assert one(ctrl, "a", 20.0, INF, NAN) == 30.0


NO_KP = ControllerParams(kp=0.0)  # v_c = v_des + kd (v_l,f - v) with h > 2: exposes the filter


def test_leader_speed_filter():
    ctrl = authors(NO_KP)
    # s = 400, v = 20: h = 20 > 2, so v_c = v_des + 0.5 (v_l,f - 20) while v_fs does not bind
    assert one(ctrl, "a", 20.0, 400.0, 20.0) == pytest.approx(20.0)
    assert one(ctrl, "a", 20.0, 400.0, 10.0) == pytest.approx(20.0 + 0.5 * (19.0 - 20.0))
    assert one(ctrl, "a", 20.0, 400.0, 10.0) == pytest.approx(20.0 + 0.5 * (18.1 - 20.0))
    paper = TwoLayerController(NO_KP)
    paper.set_tse(FLAT_X, [20.0, 20.0])
    assert one(paper, "a", 20.0, 400.0, 10.0) == pytest.approx(15.0)


def test_leader_change_restarts_the_filter():
    ctrl = authors(NO_KP)
    one(ctrl, "a", 20.0, 400.0, 20.0, leader="h1")
    assert one(ctrl, "a", 20.0, 400.0, 10.0, leader="h1") == pytest.approx(19.5)
    # a new leader: the filter restarts at its raw speed
    assert one(ctrl, "a", 20.0, 400.0, 10.0, leader="h2") == pytest.approx(15.0)
    assert one(ctrl, "a", 20.0, 400.0, 10.0, leader="h2") == pytest.approx(15.0)


def test_losing_the_leader_restarts_the_filter():
    ctrl = authors(NO_KP)
    one(ctrl, "a", 20.0, 400.0, 20.0)
    one(ctrl, "a", 20.0, INF, NAN)
    assert one(ctrl, "a", 20.0, 400.0, 10.0) == pytest.approx(15.0)


def test_leader_acceleration_is_estimated_not_taken_from_the_caller():
    # constant leader speed: estimated a_l = 0, so the caller's a_l = -8 has no effect
    params = ControllerParams(kp=0.0, kd=0.0)
    ctrl = authors(params)
    for _ in range(5):
        got = one(ctrl, "a", 20.0, 30.0, 20.0, a_l=-8.0)
    # h = 1.5: v_target = 20 (blend of 20 and v_des = 20); v_fs = (30 - 5 + 100 - 50) / 3 = 25
    assert got == pytest.approx(20.0)
    # the paper uses a_l = -8: v_fs = (75 - 100) / 3 < 0, so the command is 0
    paper = TwoLayerController(params)
    paper.set_tse(FLAT_X, [20.0, 20.0])
    assert one(paper, "a", 20.0, 30.0, 20.0, a_l=-8.0) == 0.0


def run_leader_ramp(ctrl, v_l0, accel, steps=300, dt=0.1):
    """Follow a leader at constant acceleration; returns (last command, last filtered v_l)."""
    filtered = v_l0
    for k in range(steps):
        v_l = v_l0 + accel * dt * k
        filtered = v_l if k == 0 else 0.9 * filtered + 0.1 * v_l
        got = one(ctrl, "a", 20.0, 50.0, v_l)
    return got, filtered


def test_leader_acceleration_of_a_braking_leader():
    # a leader braking at 1 m/s^2 for 30 s: once the filter's transient has decayed, the
    # least-squares slope of the filtered speed over 5 s is exactly -1
    params = ControllerParams(kp=0.0, kd=0.0)
    got, filtered = run_leader_ramp(authors(params), 40.0, -1.0)
    # h = 2.5: v_target = v_des = 20.15 (rate limited); v_fs = (50 - 5 + 5 v_l,f - 12.5 - 50) / 3
    assert got == pytest.approx((50.0 - 5.0 + 5.0 * filtered - 12.5 - 50.0) / 3.0, abs=1e-9)
    assert got < 20.15


def test_leader_acceleration_of_an_accelerating_leader_is_zero():
    # a_l = min(0, slope): a speeding-up leader counts as a_l = 0
    params = ControllerParams(kp=0.0, kd=0.0)
    got, filtered = run_leader_ramp(authors(params), 0.0, 0.2)
    assert got == pytest.approx((50.0 - 5.0 + 5.0 * filtered - 50.0) / 3.0, abs=1e-9)
    assert got < 20.15


def test_first_step_blends_ego_speed_then_previous_command():
    # h = 1: v_target = blend; gap reg = 2 (1 - 2) + 0.5 (20 - 20) = -2
    ctrl = authors()
    assert one(ctrl, "a", 20.0, 20.0, 20.0) == pytest.approx(18.0)
    assert one(ctrl, "a", 20.0, 20.0, 20.0) == pytest.approx(16.0)
    assert one(ctrl, "a", 20.0, 20.0, 20.0) == pytest.approx(14.0)
    paper = TwoLayerController()
    paper.set_tse(FLAT_X, [20.0, 20.0])
    assert one(paper, "a", 20.0, 20.0, 20.0) == pytest.approx(18.0)


def test_memory_is_keyed_by_id_and_forgotten_when_absent():
    ctrl = authors()
    args = dict(x=[0.0, 0.0], v=[20.0, 20.0], s=[20.0, 20.0], v_l=[20.0, 20.0], a_l=[0.0, 0.0])
    np.testing.assert_allclose(ctrl.step_arrays(["a", "b"], **args), [18.0, 18.0])
    np.testing.assert_allclose(ctrl.step_arrays(["a", "b"], **args), [16.0, 16.0])
    # order swapped, "c" new: memory follows the id, not the position
    three = {k: v + [v[0]] for k, v in args.items()}
    np.testing.assert_allclose(ctrl.step_arrays(["c", "b", "a"], **three), [18.0, 14.0, 14.0])
    assert ctrl.tracked_ids == ("c", "b", "a")
    # "b" leaves for one step and is forgotten
    np.testing.assert_allclose(ctrl.step_arrays(["a", "c"], **args), [12.0, 16.0])
    np.testing.assert_allclose(ctrl.step_arrays(["b", "a"], **args), [18.0, 10.0])


def test_reset_forgets_everything():
    ctrl = authors()
    one(ctrl, "a", 20.0, 20.0, 20.0)
    ctrl.reset()
    assert not ctrl.has_tse and ctrl.tracked_ids == ()
    assert one(ctrl, "a", 20.0, 20.0, 20.0) == pytest.approx(18.0)


@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize("with_leader_ids", [False, True])
def test_authors_variant_equals_a_scalar_reference(seed, with_leader_ids):
    # AVs enter, leave and reorder; leaders come, go and change; TSE updates now and then
    rng = np.random.default_rng(seed)
    params = ControllerParams()
    ctrl = TwoLayerController(dataclasses.replace(params, variant="authors"), dt=0.1)
    ref = ScalarAuthors(params, 0.1)
    pool = [f"av{i}" for i in range(8)]
    leader_of = {vid: "h0" for vid in pool}
    for step in range(120):
        if step % 40 == 5:
            seg_v = SEG_V + rng.normal(0.0, 3.0, SEG_V.size)
            seg_v[rng.random(SEG_V.size) < 0.2] = NAN
            ctrl.set_tse(SEG_X, seg_v)
            ref.seg = (SEG_X, seg_v)
        present = [vid for vid in pool if rng.random() < 0.9]
        rng.shuffle(present)
        n = len(present)
        for vid in present:
            if rng.random() < 0.03:
                leader_of[vid] = f"h{rng.integers(5)}"
        x = rng.uniform(0.0, 16000.0, n)
        v = np.where(rng.random(n) < 0.05, 0.0, rng.uniform(0.0, 32.0, n))
        s = np.where(rng.random(n) < 0.1, INF, rng.uniform(2.0, 120.0, n))
        v_l = np.where(s == INF, NAN, rng.uniform(0.0, 32.0, n))
        a_l = np.where(s == INF, NAN, rng.uniform(-3.0, 1.0, n))
        leaders = [leader_of[vid] for vid in present] if with_leader_ids else None
        got = ctrl.step_arrays(present, x, v, s, v_l, a_l, leader_ids=leaders)
        want = ref.step(present, x, v, s, v_l, leaders)
        np.testing.assert_allclose(got, want, rtol=1e-9, atol=1e-9)
