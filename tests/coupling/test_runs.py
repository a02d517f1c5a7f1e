"""Paired runs in real SUMO (short horizons; every simulation is its own process)."""

from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest
from wait_helpers import wait_for_exit, wait_for_files, workers

from i24sim.coupling.runner import PairOptions, run_pair
from i24sim.scenarios.schema import load_scenario
from i24sim.sumo_net.coordinate import default_coordinate
from i24sim.tools.cli import main

pytestmark = pytest.mark.sumo

SHORT = """
name = "short"
seed = 11
[simulation]
horizon_s = {horizon}
warmup_s = 30
[demand]
level = "custom"
upstream_vph = 5200
on_ramp_vph = {{ x64_on = 500, x62_on = 600, x60_on = 500, x59_on = 400 }}
[demand.off_ramp_share]
x64_off = 0.06
x62_off = 0.08
x60_off = 0.07
x59_off = 0.06
x57_off = 0.06
[outputs]
fcd_period_s = 0.1
report = false
"""


def _scenario(tmp_path, horizon=240, overrides=()):
    path = tmp_path / "short.toml"
    path.write_text(SHORT.format(horizon=horizon))
    return load_scenario(path, list(overrides))


@pytest.fixture(scope="module")
def paired(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("paired")
    out = run_pair(_scenario(tmp), tmp / "run", PairOptions(record_commands=True))
    return out


def _summary(run):
    return json.loads((run / "summary.json").read_text())


def test_every_25th_vehicle_is_an_av(paired):
    vehicles = pd.read_parquet(paired / "controlled" / "vehicles.parquet")
    summary = _summary(paired / "controlled")
    assert summary["av_every"] == 25 and summary["avs"] == len(vehicles) // 25
    assert vehicles.loc[vehicles.av, "order"].tolist() == list(range(25, len(vehicles) + 1, 25))
    fcd = pd.read_parquet(paired / "controlled" / "fcd.parquet")
    av_ids = set(vehicles.loc[vehicles.av, "id"])
    typed_av = set(fcd.loc[fcd.vehicle_type == "av", "vehicle_id"])
    assert typed_av == av_ids & set(fcd.vehicle_id)
    baseline = pd.read_parquet(paired / "baseline" / "fcd.parquet")
    assert (baseline.vehicle_type == "human").all() and _summary(paired / "baseline")["avs"] == 0


def test_only_avs_are_overridden_and_follow_the_command(paired):
    cmd = pd.read_parquet(paired / "controlled" / "commands.parquet")
    vehicles = pd.read_parquet(paired / "controlled" / "vehicles.parquet")
    assert set(cmd.id) <= set(vehicles.loc[vehicles.av, "id"])
    active = cmd[cmd.v_cmd >= 0]
    assert len(active) > 1000
    fcd = pd.read_parquet(paired / "controlled" / "fcd.parquet")
    fcd["time"] = (fcd.timestep_time * 10).round().astype(int)
    nxt = active.assign(time=((active.time + 0.1) * 10).round().astype(int))
    joined = nxt.merge(
        fcd[["time", "vehicle_id", "vehicle_speed"]],
        left_on=["time", "id"],
        right_on=["time", "vehicle_id"],
    )
    scenario = _scenario(paired.parent)
    dt = 0.1
    expected = np.clip(
        joined.v_cmd, joined.v - scenario.av.decel * dt, joined.v + scenario.av.accel * dt
    )
    err = np.abs(joined.vehicle_speed - expected)
    assert len(joined) > 0.95 * len(active)
    assert (err < 1e-3).mean() > 0.999, err.describe()


def test_observed_leader_state_is_sumos(paired):
    """Gap, leader speed and leader acceleration (from the speed history) match SUMO's FCD."""
    cmd = pd.read_parquet(paired / "controlled" / "commands.parquet")
    led = cmd[cmd.leader != ""]
    assert len(led) > 1000
    fcd = pd.read_parquet(paired / "controlled" / "fcd.parquet")
    fcd["time"] = (fcd.timestep_time * 10).round().astype(int)
    joined = led.assign(time=(led.time * 10).round().astype(int)).merge(
        fcd[["time", "vehicle_id", "vehicle_speed", "vehicle_acceleration"]],
        left_on=["time", "leader"],
        right_on=["time", "vehicle_id"],
    )
    assert len(joined) > 0.99 * len(led)
    np.testing.assert_allclose(joined.v_l, joined.vehicle_speed, atol=1e-9)
    np.testing.assert_allclose(joined.a_l, joined.vehicle_acceleration, atol=1e-6)


def test_published_tse_matches_fcd(paired):
    tse = pd.read_parquet(paired / "baseline" / "tse.parquet")
    fcd = pd.read_parquet(paired / "baseline" / "fcd.parquet")
    coord = default_coordinate()
    fcd["x"] = coord.x_of(fcd.vehicle_lane.to_numpy(), fcd.vehicle_pos.to_numpy())
    fcd = fcd[~fcd.x.isna()]
    checked = 0
    for row in tse[~tse.missing].itertuples():
        mask = (
            # The interval ending at t covers the steps executed at [t - 60, t).
            (fcd.timestep_time > row.time_measured - 60 - 1e-6)
            & (fcd.timestep_time < row.time_measured - 1e-6)
            & (fcd.x >= row.x_start)
            & (fcd.x < row.x_end)
        )
        if mask.sum() < 200:  # a handful of vehicles: both estimates are noisy
            continue
        assert row.speed == pytest.approx(fcd.vehicle_speed[mask].mean(), rel=0.02), row
        checked += 1
    assert checked >= 10


def test_same_seed_same_results(paired, tmp_path):
    again = run_pair(
        _scenario(paired.parent), tmp_path / "again", PairOptions(kinds=("controlled",))
    )
    keys = ["inserted", "arrived", "avs", "collisions", "teleports", "lane_changes", "cut_ins"]
    a, b = _summary(paired / "controlled"), _summary(again / "controlled")
    assert {k: a[k] for k in keys} == {k: b[k] for k in keys}
    fa = pd.read_parquet(paired / "controlled" / "fcd.parquet")
    fb = pd.read_parquet(again / "controlled" / "fcd.parquet")
    pd.testing.assert_frame_equal(fa, fb)


def test_tse_delay_noise_dropout_in_sumo(tmp_path):
    """Baseline traffic does not depend on the TSE, so two runs differ only by the knobs."""
    hz = ["outputs.fcd_period_s=1"]  # the TSE comes from the detectors, not from the FCD
    clean = run_pair(
        _scenario(tmp_path, horizon=300, overrides=hz),
        tmp_path / "clean",
        PairOptions(kinds=("baseline",)),
    )
    knobs = ["tse.delay_s=60", "tse.noise_std_ms=2.0", "tse.bias_ms=1.0", "tse.dropout=0.2"]
    noisy = run_pair(
        _scenario(tmp_path, horizon=300, overrides=[*hz, *knobs]),
        tmp_path / "noisy",
        PairOptions(kinds=("baseline",)),
    )
    a = pd.read_parquet(clean / "baseline" / "tse.parquet")
    b = pd.read_parquet(noisy / "baseline" / "tse.parquet")
    assert (b.time_published - b.time_measured == 60).all()
    assert b.time_published.min() == 120.0
    m = a.merge(b, on=["time_measured", "segment"], suffixes=("_a", "_b"))
    both = m[~m.missing_a & ~m.missing_b]
    err = both.speed_b - both.speed_a
    assert err.mean() == pytest.approx(1.0, abs=0.5)
    assert err.std() == pytest.approx(2.0, rel=0.3)
    extra_missing = (m.missing_b & ~m.missing_a).sum() / (~m.missing_a).sum()
    assert extra_missing == pytest.approx(0.2, abs=0.1)


@pytest.mark.parametrize(
    ("override", "field"),
    [
        ("av.penetration=1.5", "av.penetration"),
        ("tse.delay_s=-5", "tse.delay_s"),
        ("tse.delai_s=5", "tse.delai_s"),
    ],
)
def test_bad_scenario_fails_before_sumo(tmp_path, capsys, override, field):
    path = tmp_path / "short.toml"
    path.write_text(SHORT.format(horizon=60))
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out), "--set", override]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and str(path) in err[0] and field in err[0]
    assert not out.exists() and not list(tmp_path.glob(".out*"))


def test_unknown_ramp_fails_before_sumo(tmp_path, capsys):
    path = tmp_path / "short.toml"
    path.write_text(SHORT.format(horizon=60).replace("x59_on = 400", "x58_on = 400"))
    assert main(["run", str(path), "--out", str(tmp_path / "out")]) == 2
    assert "demand.on_ramp_vph.x58_on" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


def test_interrupted_run_leaves_no_output(tmp_path):
    path = tmp_path / "short.toml"
    path.write_text(SHORT.format(horizon=3600))
    out = tmp_path / "out"
    proc = subprocess.Popen(
        [sys.executable, "-m", "i24sim.tools.cli", "run", str(path), "--out", str(out)],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )
    # both simulations are stepping (each reports its progress)
    wait_for_files(tmp_path, ".out.partial-*/*/progress.json", count=2)
    os.killpg(proc.pid, signal.SIGINT)
    assert wait_for_exit(proc, "i24sim run to stop after Ctrl-C") != 0
    assert not workers(tmp_path), "a simulation process outlived its run"
    assert not out.exists()
    assert not list(tmp_path.glob(".out*"))


def test_benchmark_plumbing(tmp_path):
    """`bench run` times alternating pairs; this checks its bookkeeping, never a timing."""
    from i24sim.tools.bench.loop import benchmark

    result = benchmark(_scenario(tmp_path, horizon=60), repeat=2, work_dir=tmp_path)
    d = result.as_dict()
    assert d["repeat"] == 2 and len(d["ratios"]) == 2
    assert 0 < result.loop_in_sumo_s < result.loop_wall_s
    assert 0 < d["loop_own_share"] < 1
    assert 0 < result.stepping_wall_s < math.inf
    assert 0 < result.observing_wall_s < math.inf
    assert result.observed_avs > 0  # the observation-only floor really observed vehicles
    assert 0 < result.replaying_wall_s < math.inf
    assert d["replay_identical"]  # replaying the commands gives the controlled run's traffic
    assert len(d["human_ratios"]) == 2 and 0 < d["human_own_share"] < 1
    assert 0 < result.human_sumo_wall_s < math.inf
    assert result.vehicle_steps > 0 and result.loop_vehicle_steps > 0
    assert result.avs > 0
    assert list(tmp_path.glob("i24sim-bench-*")) == []  # temporary folders are removed


def test_side_by_side_benchmark_pairs_every_timing_with_the_binary(tmp_path):
    """`bench run --side-by-side`: one paired ratio per timing and round, never a timing."""
    from i24sim.tools.bench.loop import benchmark_side_by_side

    result = benchmark_side_by_side(_scenario(tmp_path, horizon=60), repeat=1, work_dir=tmp_path)
    d = result.as_dict()
    assert d["side_by_side"] and d["repeat"] == 1
    for ratios in (result.ratios, result.human_ratios, result.stepping_ratios,
                   result.observing_ratios, result.replaying_ratios):  # fmt: skip
        assert len(ratios) == 1 and 0 < ratios[0] < math.inf
    assert d["stepping_vs_sumo"] == round(result.stepping_ratios[0], 3)
    assert result.observed_avs > 0 and result.avs > 0 and result.vehicle_steps > 0
    assert result.replay_identical
    assert 0 < result.loop_in_sumo_s < result.loop_wall_s
    assert list(tmp_path.glob("i24sim-bench-*")) == []


def test_profile_accounts_for_the_loops_own_work(tmp_path):
    """`bench profile`: every component's exclusive time adds up to the loop's own work."""
    from i24sim.tools.bench.profile import profile

    baseline, controlled = profile(_scenario(tmp_path, horizon=90))
    assert (baseline.kind, controlled.kind) == ("baseline", "controlled")
    for p in (baseline, controlled):
        assert 0 < p.own_s < p.loop_wall_s and 0 < p.sumo_wall_s < p.loop_wall_s
        assert sum(wall for _, wall, _ in p.components) == pytest.approx(p.own_s)
    names = {name: calls for name, _, calls in controlled.components}
    n_steps = 900  # 90 s at 0.1 s
    assert names["the step's own body"] == n_steps
    assert 0 < names["observation (AVFleet.observe)"] <= n_steps
    assert names["controller (step, diagnostics)"] >= names["observation (AVFleet.observe)"]
    assert names["detectors / TSE"] > 0
    human = {name for name, _, _ in baseline.components}
    assert "observation (AVFleet.observe)" not in human and baseline.avs == 0
    assert "controller (step, diagnostics)" not in human


def test_main_job_bench_times_the_command_and_both_binaries(tmp_path):
    """`bench main`: the README command and both exported configurations through `sumo`, ABBA."""
    from i24sim.tools.bench.main_job import phase_order, time_main_job

    assert phase_order(1) == ("job", "binaries")
    assert phase_order(4) == ("job", "binaries", "binaries", "job") * 2
    with pytest.raises(ValueError, match="--repeat must be >= 1"):
        phase_order(0)
    path = tmp_path / "short.toml"
    path.write_text(SHORT.format(horizon=60))
    t = time_main_job(path, [], work_dir=tmp_path, repeat=2)
    assert t.order == ("job", "binaries", "binaries", "job")
    assert len(t.jobs) == len(t.binaries) == 2
    for job, pair in zip(t.jobs, t.binaries, strict=True):
        assert set(job.run_wall_s) == set(pair.binary_s) == {"baseline", "controlled"}
        assert 0 < job.simulations_s < job.total_s
        assert pair.both_s >= max(pair.binary_s.values())
    total = sum(j.total_s for j in t.jobs) / sum(b.both_s for b in t.binaries)
    assert t.as_dict()["ratio"] == round(total, 3) and t.drift >= 1.0
    assert list(tmp_path.glob("i24sim-bench-*")) == []


def test_fork_internal_lanes_count_as_leaders(paired):
    """Ahead of a lane fork, vehicles on both internal lanes are leader candidates.

    SUMO's getLeader drops a vehicle on the sibling branch a few metres into the junction,
    where the two internal lanes still overlap; the fleet adds those vehicles itself. Checked
    against FCD geometry: gap = (lane length - AV pos) + leader pos - leader length.
    """
    from i24sim.coupling.sumo.demand import Topology
    from i24sim.sumo_net.info import summarize

    coord = default_coordinate()
    forks = Topology(coord, summarize(coord).ramps).forks()
    assert len(forks) == 4  # the four places where lane 0 splits (a 5th lane starts)
    via_of = {via: lane for lane, (_, vias) in forks.items() for via in vias}
    cmd = pd.read_parquet(paired / "controlled" / "commands.parquet")
    fcd = pd.read_parquet(paired / "controlled" / "fcd.parquet")
    fcd["t"] = (fcd.timestep_time * 10).round().astype(int)
    state = fcd[["t", "vehicle_id", "vehicle_lane", "vehicle_pos"]]
    rows = (
        cmd[cmd.leader != ""]
        .assign(t=(cmd.time * 10).round().astype(int))
        .merge(state, left_on=["t", "id"], right_on=["t", "vehicle_id"])
        .merge(state, left_on=["t", "leader"], right_on=["t", "vehicle_id"], suffixes=("", "_l"))
    )
    at_fork = rows[rows.vehicle_lane.isin(forks) & rows.vehicle_lane_l.isin(via_of)]
    at_fork = at_fork[at_fork.vehicle_lane_l.map(via_of) == at_fork.vehicle_lane]
    assert len(at_fork) >= 5
    length = at_fork.vehicle_lane.map(lambda lane: forks[lane][0])
    expected = length - at_fork.vehicle_pos + at_fork.vehicle_pos_l - 5.0
    np.testing.assert_allclose(at_fork.s, np.maximum(expected, 0.0), atol=0.05)
    # Some of these leaders were on the branch the AV did not take (SUMO's getLeader would
    # not have reported them): the AV's next internal lane differs from the leader's.
    took = state[state.vehicle_lane.isin(via_of)].groupby("vehicle_id").vehicle_lane.first()
    other_branch = at_fork.vehicle_lane_l != at_fork.id.map(took)
    assert other_branch.any()
