"""The platoon experiment in real SUMO (short horizons; every simulation in its own process)."""

from __future__ import annotations

import json
import math

import numpy as np
import pandas as pd
import pytest

from i24sim.coupling.runner import PairOptions, run_pair
from i24sim.coupling.sumo.platoon_layout import follower_id
from i24sim.coupling.sumo.vehicle_types import LEADER_ID
from i24sim.scenarios.schema import load_scenario

pytestmark = pytest.mark.sumo

DT = 0.1
SIGMA = 0.3  # eps ~ N(0, 0.3), Table I
IDM = {"a": 1.3, "b": 2.0, "T": 1.0, "s0": 2.0, "delta": 4.0, "v0": 45.0, "length": 5.0}


@pytest.fixture(scope="module")
def paired(tmp_path_factory):
    """Baseline and mixed autonomy behind a synthetic moderate leader, 90 s, noise recorded.

    The followers start at the footnote's 2-s gaps (``platoon.initial_gap = "time_gap"``).
    """
    scenario = load_scenario(
        "paper_platoon.toml",
        ["simulation.horizon_s=90", "drivers.noise_params={sigma=0.3, record=true}",
         "platoon.leader_seed=4", 'platoon.initial_gap="time_gap"'],
    )  # fmt: skip
    return run_pair(scenario, tmp_path_factory.mktemp("platoon") / "run", PairOptions(jobs=2))


def _summary(run):
    return json.loads((run / "summary.json").read_text())


def _wide(run):
    """Speed and position per step (rows) and vehicle (columns, platoon order)."""
    fcd = pd.read_parquet(run / "fcd.parquet")
    fcd["step"] = np.round(fcd.timestep_time / DT).astype(int)
    ids = json.loads((run / "platoon.json").read_text())["ids"]
    speed = fcd.pivot(index="step", columns="vehicle_id", values="vehicle_speed")[ids]
    pos = fcd.pivot(index="step", columns="vehicle_id", values="vehicle_pos")[ids]
    types = fcd.groupby("vehicle_id").vehicle_type.agg(lambda s: "av" if (s == "av").any()
                                                       else s.iloc[-1])  # fmt: skip
    return ids, speed.to_numpy(float), pos.to_numpy(float), types


def test_leader_follows_its_series_to_the_step(paired):
    for kind in ("baseline", "controlled"):
        run = paired / kind
        series = pd.read_csv(run / "leader.csv")
        fcd = pd.read_parquet(run / "fcd.parquet")
        lead = fcd[fcd.vehicle_id == LEADER_ID].sort_values("timestep_time")
        n = len(lead)
        assert n == 900
        np.testing.assert_allclose(lead.timestep_time, series.t[:n], atol=1e-9)
        # FCD stores float32: equal to the series within its resolution at every step
        np.testing.assert_allclose(lead.vehicle_speed, series.v[:n], atol=2e-5)
        start = json.loads((run / "platoon.json").read_text())["leader_start_m"]
        expected = start + np.concatenate([[0.0], np.cumsum(series.v[1:n] * DT)])
        np.testing.assert_allclose(lead.vehicle_pos, expected, atol=0.02)
        assert _summary(run)["leader_max_speed_error_ms"] < 1e-5


def test_two_hundred_followers_start_at_two_second_gaps_and_every_25th_is_an_av(paired):
    ctrl = paired / "controlled"
    vehicles = pd.read_parquet(ctrl / "vehicles.parquet")
    expected = [LEADER_ID, *(follower_id(k) for k in range(1, 201))]
    assert vehicles.id.tolist() == expected  # insertion order = platoon order
    assert (vehicles.depart == vehicles.depart.iloc[0]).all()  # everyone at t = 0
    avs = vehicles.loc[vehicles.av, "id"].tolist()
    assert avs == [follower_id(k) for k in range(25, 201, 25)]  # f025, f050, ..., f200
    assert _summary(ctrl)["avs"] == 8 and _summary(paired / "baseline")["avs"] == 0
    ids, speed, pos, _ = _wide(ctrl)
    gaps = pos[0, :-1] - IDM["length"] - pos[0, 1:]
    np.testing.assert_allclose(gaps, 2.0 * speed[0, 0], atol=2e-3)  # 2 s at v_leader(0)
    np.testing.assert_allclose(speed[0], speed[0, 0], atol=1e-5)
    fcd = pd.read_parquet(ctrl / "fcd.parquet")
    assert set(fcd.loc[fcd.vehicle_type == "av", "vehicle_id"]) == set(avs)
    for kind in ("baseline", "controlled"):
        s = _summary(paired / kind)
        assert s["collisions"] == 0 and s["teleports"] == 0 and s["inserted"] == 201
        assert s["tse_snapshots"] == 1  # one per minute


def _residuals(run):
    """Realised acceleration minus Table I's IDM at the (perturbed) state, humans only."""
    ids, speed, pos, types = _wide(run)
    noise = pd.read_parquet(run / "noise.parquet")
    noise["step"] = np.round(noise.time / DT).astype(int)
    wide = noise.pivot(index="step", columns="id", values="noise_accel")
    injected = wide.reindex(index=range(speed.shape[0]), columns=ids).fillna(0.0).to_numpy()
    v_state = speed + injected * DT  # the speed each step starts from
    v, v_l = v_state[:-1, 1:], v_state[:-1, :-1]
    gap = pos[:-1, :-1] - IDM["length"] - pos[:-1, 1:]
    s_star = IDM["s0"] + np.maximum(0.0, v * IDM["T"] + v * (v - v_l) / (2 * math.sqrt(
        IDM["a"] * IDM["b"])))  # fmt: skip
    a_idm = IDM["a"] * (1 - (v / IDM["v0"]) ** IDM["delta"] - (s_star / gap) ** 2)
    realised = np.diff(speed[:, 1:], axis=0) / DT
    human = np.array([types[i] == "human" for i in ids[1:]])
    return (realised - a_idm)[:, human], injected[:-1, 1:][:, human]


def test_human_acceleration_is_table_one_idm_plus_sqrt_dt_gaussian_noise(paired):
    for kind in ("baseline", "controlled"):
        residual, injected = _residuals(paired / kind)
        # SUMO's IDM is Table I's IDM: what is left is exactly the injected noise
        assert np.abs(residual - injected).max() < 2e-3
        r = residual.ravel()
        expected = math.sqrt(DT) * SIGMA
        assert r.size > 150_000
        assert abs(r.mean()) < 4 * expected / math.sqrt(r.size)
        assert r.std() == pytest.approx(expected, rel=0.01)
        z = r / expected
        assert abs(np.mean(z**3)) < 0.03 and abs(np.mean(z**4) - 3.0) < 0.1
        # independent from step to step
        lag = np.corrcoef(residual[1:].ravel(), residual[:-1].ravel())[0, 1]
        assert abs(lag) < 0.01
        # Kolmogorov-Smirnov distance to N(0, sqrt(dt) sigma)
        zs = np.sort(z)
        normal = 0.5 * (1 + np.array([math.erf(x / math.sqrt(2)) for x in zs[::50]]))
        empirical = (np.arange(zs.size)[::50] + 0.5) / zs.size
        assert np.abs(empirical - normal).max() < 0.005
        s = _summary(paired / kind)
        assert s["noise_accel_std"] == pytest.approx(expected, rel=0.01)


@pytest.fixture(scope="module")
def lane_changes(tmp_path_factory):
    """Mixed autonomy only, 60 followers, lane changes on, TSE read from files."""
    tmp = tmp_path_factory.mktemp("lanechanges")
    (tmp / "segments.json").write_text("[-3000, -1500, 0, 1500, 3000]")
    (tmp / "speeds.csv").write_text("time,a,b,c,d,e\n0,20,21,22,23,24\n30,10,11,12,13,14\n")
    scenario = load_scenario(
        "paper_platoon_lc.toml",
        ["simulation.horizon_s=60", "platoon.followers=60", "tse.feed=files",
         f"tse.segments_file={tmp}/segments.json", f"tse.speeds_file={tmp}/speeds.csv",
         "lane_changes.cut_in_scale=3"],
    )  # fmt: skip
    opts = PairOptions(jobs=1, kinds=("controlled",), record_commands=True)
    return run_pair(scenario, tmp / "run", opts) / "controlled"


def test_lane_change_model_inserts_into_gaps_and_keeps_the_count(lane_changes):
    events = pd.read_parquet(lane_changes / "lane_change_events.parquet")
    s = _summary(lane_changes)
    cut_ins, cut_outs = events[events.event == "cut_in"], events[events.event == "cut_out"]
    assert len(cut_ins) == s["lc_cut_ins"] > 5 and len(cut_outs) == s["lc_cut_outs"] > 5
    assert s["lc_vehicles_initial"] == 61
    assert 0.85 * 61 <= s["lc_vehicles_min"] and s["lc_vehicles_max"] <= 1.15 * 61
    assert s["collisions"] == 0
    fcd = pd.read_parquet(lane_changes / "fcd.parquet")
    types = fcd.groupby("vehicle_id").vehicle_type.first()
    assert (types[cut_ins.vehicle] == "human_lc").all()
    assert not set(cut_outs.vehicle) & {LEADER_ID, *(f"f{k:03d}" for k in (25, 50))}
    for ev in cut_ins.head(5).itertuples():  # each appears where the model put it
        row = fcd[(fcd.vehicle_id == ev.vehicle)].sort_values("timestep_time").iloc[0]
        assert row.timestep_time == pytest.approx(ev.time + DT)
        assert row.vehicle_pos == pytest.approx(ev.x_m + ev.speed_ms * DT, abs=0.05)
        follower = fcd[(fcd.vehicle_id == ev.follower)
                       & (np.abs(fcd.timestep_time - ev.time) < 1e-6)].iloc[0]  # fmt: skip
        assert ev.x_m - 5.0 - follower.vehicle_pos == pytest.approx(ev.new_gap_m, abs=0.05)
    gone = fcd[fcd.vehicle_id.isin(cut_outs.vehicle)].groupby("vehicle_id").timestep_time.max()
    last = cut_outs.set_index("vehicle").time
    assert (gone[last.index] <= last + 1e-6).all()  # removed right away


def test_file_tse_feed_reaches_the_controller(lane_changes):
    tse = pd.read_parquet(lane_changes / "tse.parquet")
    start = json.loads((lane_changes / "platoon.json").read_text())["leader_start_m"]
    assert sorted(tse.time_published.unique()) == [0.0, 30.0]
    first = tse[tse.time_published < 1].sort_values("segment")
    np.testing.assert_allclose(first.x_start, np.array([-3000, -1500, 0, 1500, 3000]) + start)
    np.testing.assert_allclose(first.speed, [20, 21, 22, 23, 24])
    commands = pd.read_parquet(lane_changes / "commands.parquet")
    late = commands[commands.time > 45]
    assert late.v_des.max() <= 14.0 + 1e-6  # the second row (10-14 m/s) is what AVs aim for


def test_vehicles_that_cut_in_and_out_within_a_step_are_handled(tmp_path):
    """Certain cut-ins and cut-outs every step: a vehicle may leave the step it arrives."""
    scenario = load_scenario(
        "paper_platoon_lc.toml",
        [
            "simulation.horizon_s=8",
            "platoon.followers=12",
            "lane_changes.cut_in_slow=[100,0,0]",
            "lane_changes.cut_in_fast=[100,0,0]",
            "lane_changes.cut_out=[100,0,0]",
            "lane_changes.balance_gain=0",
            'platoon.initial_gap="time_gap"',
        ],
    )  # fmt: skip  (2-s gaps leave room for a cut-in at the start; equilibrium gaps do not)
    run = run_pair(scenario, tmp_path / "run", PairOptions(jobs=1, kinds=("baseline",)))
    events = pd.read_parquet(run / "baseline" / "lane_change_events.parquet")
    inserted = set(events.loc[events.event == "cut_in", "vehicle"])
    removed = set(events.loc[events.event == "cut_out", "vehicle"])
    assert inserted & removed  # some vehicles cut in and were removed again
    assert _summary(run / "baseline")["noise_samples"] > 0


@pytest.mark.parametrize("update", ["euler", "ballistic"])
def test_position_update_is_the_one_the_scenario_names(tmp_path, update):
    """``simulation.position_update``: Euler ``x += v' dt``, ballistic ``x += (v + v') dt / 2``."""
    scenario = load_scenario(
        "paper_platoon.toml",
        ["simulation.horizon_s=40", 'drivers.noise="none"', "platoon.followers=20",
         "platoon.leader_seed=4", 'platoon.initial_gap="time_gap"',
         f'simulation.position_update="{update}"'],
    )  # fmt: skip  (2-s gaps: the followers close up at about 1 m/s^2)
    run = run_pair(scenario, tmp_path / "run", PairOptions(jobs=1, kinds=("baseline",)))
    ids, speed, pos, _ = _wide(run / "baseline")
    moved = np.diff(pos[:, 1:], axis=0)  # followers, per step [m]
    euler = speed[1:, 1:] * DT
    ballistic = 0.5 * (speed[:-1, 1:] + speed[1:, 1:]) * DT
    expected, other = (euler, ballistic) if update == "euler" else (ballistic, euler)
    assert np.abs(moved - expected).max() < 5e-4  # float32 FCD positions
    assert np.abs(moved - other).max() > 3e-3  # dt^2 a / 2 apart where they accelerate
    assert _summary(run / "baseline")["collisions"] == 0
