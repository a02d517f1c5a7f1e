"""The speed planner: estimation on a planted field, delivery, settings, and SUMO runs."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest

from i24sim.controller import ControllerParams, TwoLayerController
from i24sim.coupling.execution.run_folder import AV_STEPS, COMMANDS, FCD, PINGS, PLANNER, SUMMARY
from i24sim.coupling.runner import PairOptions, run_pair
from i24sim.coupling.tse.estimation import ASM, Data, fuse, interpolate, predict
from i24sim.coupling.tse.planner import PING_COLUMNS, PLANNER_COLUMNS, Delivery, Pings, Profile
from i24sim.scenarios.schema import Planner, ScenarioError, load_scenario
from i24sim.tools.analysis.planner_errors import (
    estimator_errors,
    planner_metrics,
    replay_errors,
    true_field,
)
from i24sim.tools.report.planner import plot_update

ASM_DEFAULT = ASM()
WAVE = 18.0 / 3.6  # [m/s] upstream speed of the planted jam (the ASM's default)


def planted(x: np.ndarray, t: float) -> np.ndarray:
    """A free road at 28 m/s with a 1-km jam at 4 m/s whose head moves upstream at WAVE [m/s]."""
    head = 9000.0 - WAVE * t
    inside = (x <= head) & (x >= head - 1000.0)
    return np.where(inside, 4.0, 28.0)


def segment_means(t: float, bounds: np.ndarray) -> np.ndarray:
    """The planted field's mean over each segment at time ``t`` [s] (an ideal TSE) [m/s]."""
    fine = np.linspace(bounds[0], bounds[-1], 20001)
    v = planted(fine, t)
    idx = np.clip(np.searchsorted(bounds, fine, side="right") - 1, 0, len(bounds) - 2)
    return np.bincount(idx, v, len(bounds) - 1) / np.bincount(idx, None, len(bounds) - 1)


def rmse(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.sqrt(np.mean((a - b) ** 2)))


@pytest.fixture(scope="module")
def field():
    """The planted field, its 180-s-old TSE and a minute of 1 Hz pings from 12 probes."""
    bounds = np.arange(0.0, 14000.1, 804.67 * 1.0)
    centres = 0.5 * (bounds[:-1] + bounds[1:])
    now, delay = 900.0, 180.0
    tse = segment_means(now - delay, bounds)  # measured `delay` ago (an instantaneous mean)
    grid = np.arange(50.0, 14000.0, 100.0)
    rng = np.random.default_rng(4)
    start = rng.uniform(0, 14000, 12)
    xs, ts, vs = [], [], []
    for x0 in start:  # each probe drives through the field for 60 s before `now`
        x = x0
        for t in np.arange(now - 60.0, now + 0.5, 1.0):
            v = planted(np.array([x]), t)[0]
            xs.append(x)
            ts.append(t)
            vs.append(v)
            x += v
    pings = Data(np.array(xs), np.array(ts), np.array(vs))
    return {"centres": centres, "tse": tse, "grid": grid, "now": now, "delay": delay,
            "pings": pings, "truth": planted(grid, now)}  # fmt: skip


def test_prediction_moves_the_jam_upstream_by_the_wave_speed_times_the_age(field):
    f = field
    raw = interpolate(f["centres"], f["tse"], f["grid"])
    pred = predict(ASM_DEFAULT, f["centres"], f["tse"], f["grid"], f["delay"])
    slow_raw = f["grid"][np.argmin(raw)]
    slow_pred = f["grid"][np.argmin(pred)]
    assert slow_raw - slow_pred == pytest.approx(WAVE * f["delay"], abs=100.0)
    assert rmse(pred, f["truth"]) < 0.8 * rmse(raw, f["truth"])


def test_fusion_with_fresh_pings_beats_the_delayed_tse_by_a_third(field):
    f = field
    raw = interpolate(f["centres"], f["tse"], f["grid"])
    now = np.full(len(f["grid"]), f["now"])
    tse = Data(f["grid"], now, raw, 100.0 / 804.67)  # the planner's weighting: 1 per segment
    fused, support = fuse(ASM_DEFAULT, f["grid"], f["now"], [tse, f["pings"]])
    assert np.all(np.isfinite(fused)) and support.max() > 1.0
    assert rmse(fused, f["truth"]) < (2 / 3) * rmse(raw, f["truth"])
    # without pings the fusion is the (smoothed) TSE: no better than the TSE itself
    alone, _ = fuse(ASM_DEFAULT, f["grid"], f["now"], [tse])
    assert rmse(alone, f["truth"]) > 0.9 * rmse(raw, f["truth"])


def test_fuse_ignores_missing_data_and_is_nan_without_any():
    asm = ASM()
    x = np.array([0.0, 500.0])
    v, support = fuse(asm, x, 0.0, [Data(np.array([np.nan]), np.array([0.0]), np.array([3.0]))])
    assert np.isnan(v).all() and np.all(support == 0)
    v, _ = fuse(asm, x, 0.0, [Data(np.array([100.0]), np.array([0.0]), np.array([10.0]))])
    assert np.allclose(v, 10.0)
    with pytest.raises(ValueError, match="age_s"):
        predict(asm, x, np.array([1.0, 2.0]), x, -1.0)


def _profile(version: int, made_at: float) -> Profile:
    return Profile(version, made_at, np.array([0.0, 1000.0]), np.array([10.0, 20.0]))


def test_delivery_latency_an_av_sees_profile_k_only_latency_after_it_was_made():
    d = Delivery(latency_s=5.0, loss=0.0, max_age_s=0.0, rng=np.random.default_rng(0))
    slots = np.array([0, 1, 2])
    d.publish(_profile(0, 60.0))
    for t in (60.0, 62.0, 64.9):
        assert d.arrivals(t, slots) == []
        assert np.all(d.held(t, slots) == -1)
    assert [p.version for p in d.arrivals(65.0, slots)] == [0]
    assert np.all(d.held(65.0, slots) == 0)
    d.publish(_profile(1, 120.0))
    assert d.arrivals(124.0, slots) == [] and np.all(d.held(124.0, slots) == 0)
    assert d.arrivals(125.0, slots)[0].version == 1


def test_delivery_loss_keeps_the_last_profile_and_new_avs_get_the_newest():
    d = Delivery(latency_s=0.0, loss=0.5, max_age_s=0.0, rng=np.random.default_rng(1))
    slots = np.arange(400)
    d.publish(_profile(0, 60.0))
    d.arrivals(60.0, slots)
    first = d.held(60.0, slots)
    assert set(np.unique(first)) == {-1, 0}
    assert 0.4 < (first == 0).mean() < 0.6
    d.publish(_profile(1, 120.0))
    d.arrivals(120.0, slots)
    second = d.held(120.0, slots)
    missed = second != 1
    # a lost broadcast is not applied: those AVs keep what they had
    assert np.array_equal(second[missed], first[missed])
    assert d.lost == int((first == -1).sum() + missed.sum()) and d.sent == 800
    assert d.held(121.0, np.array([400]))[0] == 1  # an AV entering now holds the newest


def test_delivery_drops_a_stale_profile():
    d = Delivery(latency_s=0.0, loss=0.0, max_age_s=90.0, rng=np.random.default_rng(0))
    slots = np.array([0, 1])
    d.publish(_profile(0, 60.0))
    d.arrivals(60.0, slots)
    assert np.all(d.held(150.0, slots) == 0)
    assert np.all(d.held(150.1, slots) == -1)


def test_pings_draw_the_connected_share_and_add_noise():
    knobs = Planner(period_s=60.0, probe_share=0.2, gps_noise_m=5.0, speed_noise_ms=1.0)
    pings = Pings(knobs, np.random.default_rng(3))
    pings.admit([f"h{i}" for i in range(1000)])
    assert 150 < pings.drawn < 250 and len(pings.probes) == pings.drawn
    pings.drop({pings.probes[0]})
    assert len(pings.probes) == pings.drawn - 1
    x, v = np.full(500, 1000.0), np.full(500, 20.0)
    pings.add(10.0, [f"a{i}" for i in range(500)], x, v, av=True)
    table = pings.table()
    assert list(table.columns) == list(PING_COLUMNS)
    assert table["x"].std() == pytest.approx(5.0, rel=0.15)
    assert table["v"].std() == pytest.approx(1.0, rel=0.15)
    recent = pings.recent(10.0 + 300.0, 198.0)
    assert len(recent.v) == 0  # older than the history window


def test_each_av_gets_the_desired_speed_of_the_profile_it_holds():
    params = ControllerParams()
    both = TwoLayerController(params, dt=0.1)
    slow = (np.array([0.0, 20000.0]), np.array([10.0, 10.0]))
    fast = (np.array([0.0, 20000.0]), np.array([30.0, 30.0]))
    both.set_tse(*slow)  # version 0
    both.set_tse(*fast)  # version 1
    ids, x = ["a", "b", "c"], np.array([1000.0, 2000.0, 3000.0])
    v, s = np.full(3, 20.0), np.full(3, np.inf)
    nan = np.full(3, np.nan)
    both.step_arrays(ids, x, v, s, nan, nan, profiles=np.array([0, 1, -1]))
    assert np.allclose(both.last_desired_speed, [10.0, 30.0, 20.0])  # -1: v_des = v
    both.step_arrays(ids, x, v, s, nan, nan)  # no versions: everyone holds the newest
    assert np.allclose(both.last_desired_speed, 30.0)


@pytest.mark.parametrize(
    ("override", "message"),
    [
        ("planner.latency_s=5", "planner.latency_s = 5 needs a planner"),
        ('planner.method="fusion"', "planner.method = 'fusion' needs a planner"),
        ("planner.period_s=60.05", "whole number of simulation.step_s"),
        ("planner.probe_share=1.5", "planner.probe_share = 1.5"),
        ('planner.method="kalman"', "planner.method"),
        ("planner.loss=-0.1", "planner.loss"),
    ],
)
def test_bad_planner_settings_get_one_line_errors(override, message):
    with pytest.raises(ScenarioError, match=message) as err:
        load_scenario("i24_moderate.toml", [override])
    assert "\n" not in str(err.value) and "i24_moderate.toml" in str(err.value)


def test_the_planner_needs_the_network():
    with pytest.raises(ScenarioError, match='needs simulation.kind = "network"'):
        load_scenario("paper_platoon.toml", ["planner.period_s=60"])


def test_the_default_planner_keeps_every_scenario_hash():
    base = load_scenario("i24_moderate.toml", ['av.aeb="off"'])
    assert base.hash == "4b426bee7fa8ac53"  # the hash before the planner (and the AEB) existed
    assert load_scenario("i24_moderate.toml", ["planner.period_s=60"]).hash != base.hash


# ---- SUMO runs (each simulation in its own process) ---------------------------------------------

SHORT = ["simulation.horizon_s=300", "simulation.warmup_s=0", "outputs.fcd_period_s=1"]


def _run(root, name: str, extra: list[str], record: bool = False):
    scenario = load_scenario("i24_moderate.toml", [*SHORT, *extra])
    opts = PairOptions(jobs=1, kinds=("controlled",), record_commands=record)
    return run_pair(scenario, root / name, opts) / "controlled"


@pytest.mark.sumo
def test_the_degenerate_planner_is_the_loop_without_a_planner(tmp_path):
    three_updates = ["simulation.horizon_s=180"]
    direct = _run(tmp_path, "direct", three_updates)
    planned = _run(tmp_path, "planned", [*three_updates, "planner.period_s=60"])
    for name in (AV_STEPS, FCD):
        a, b = pd.read_parquet(direct / name), pd.read_parquet(planned / name)
        pd.testing.assert_frame_equal(a, b)
    assert not (direct / PLANNER).exists() and (planned / PLANNER).exists()
    updates = pd.read_parquet(planned / PLANNER)
    assert list(updates.columns) == list(PLANNER_COLUMNS)
    assert sorted(updates["time"].unique()) == [60.0, 120.0, 180.0]
    # method none publishes the snapshot itself: on the grid, its interpolation
    assert np.allclose(updates["published"], updates["raw"], equal_nan=True)


@pytest.mark.sumo
def test_a_planner_run_with_fusion_latency_and_loss(tmp_path):
    extra = ["planner.period_s=60", 'planner.method="both"', "planner.probe_share=0.05",
             "planner.latency_s=2", "planner.loss=0.3", "tse.delay_s=120"]  # fmt: skip
    run = _run(tmp_path, "both", extra, record=True)
    summary = json.loads((run / SUMMARY).read_text())
    assert summary["collisions"] == 0
    assert 0.2 < summary["profiles_lost"] / summary["profiles_sent"] < 0.4
    assert summary["probes_connected_humans"] > 10
    pings = pd.read_parquet(run / PINGS)
    assert set(pings["av"]) == {True, False}
    assert np.allclose(np.diff(np.sort(pings["time"].unique())), 1.0)
    updates = pd.read_parquet(run / PLANNER)
    made = updates.drop_duplicates("time").set_index("version")["time"]
    commands = pd.read_parquet(run / COMMANDS)
    held = commands[commands["profile"] >= 0]
    assert len(held) and held["profile"].nunique() > 1
    # no AV acts on profile k before it was made plus the latency (command times are the
    # observed state's, one step before the loop's time)
    assert np.all(
        held["time"].to_numpy() + 0.1 >= made.loc[held["profile"]].to_numpy() + 2.0 - 1e-6
    )
    # the first profile is made at 60 s (no TSE until 120 + 60 s: pings only, then fused)
    assert updates["version"].min() == 0
    metrics = planner_metrics(run, 0.0)
    assert metrics["cells"] > 0 and metrics["rmse_published_ms"] is not None
    assert plot_update(run, tmp_path / "profile.png").stat().st_size > 10_000
    # replaying the recorded snapshots and pings gives the run's own estimates back (the
    # pings are stored in float32), and a changed factor changes them
    again = replay_errors(run, {}, 0.0)
    assert again["rmse_raw_ms"] == metrics["rmse_raw_ms"]
    assert again["rmse_predicted_ms"] == metrics["rmse_predicted_ms"]
    assert again["rmse_fused_ms"] == pytest.approx(metrics["rmse_fused_ms"], abs=0.05)
    sharper = replay_errors(run, {"sigma_m": 300.0}, 0.0)
    assert sharper["rmse_fused_ms"] != again["rmse_fused_ms"]
    assert sharper["rmse_raw_ms"] == metrics["rmse_raw_ms"]


def test_true_field_and_errors_on_a_planted_frame():
    x = np.array([50.0, 150.0])
    times = np.array([60.0, 120.0])
    frame = pd.DataFrame({"time": [40.0, 50.0, 70.0, 100.0, 110.0],
                          "x": [10.0, 60.0, 120.0, 20.0, 180.0],
                          "speed": [10.0, 20.0, 30.0, 5.0, 7.0]})  # fmt: skip
    truth = true_field(frame, x, times, 60.0)
    assert np.allclose(truth, [[15.0, 30.0], [5.0, 7.0]])
    updates = pd.DataFrame({"time": [60.0, 60.0, 120.0, 120.0], "x": np.tile(x, 2),
                            "raw": [15.0, 30.0, 6.0, 7.0], "predicted": 10.0,
                            "fused": np.nan, "fused_predicted": 10.0,
                            "published": [15.0, 30.0, 6.0, 7.0]})  # fmt: skip
    err = estimator_errors(updates, truth, 0.0, 16.0)
    assert err["rmse_raw_ms"] == pytest.approx(0.5)
    assert err["rmse_fused_ms"] is None
    assert err["rmse_raw_congested_ms"] == pytest.approx(np.sqrt(1 / 3), abs=1e-3)  # 15, 5, 7 < 16
    assert err["cells"] == 4 and err["congested_cells"] == 3
