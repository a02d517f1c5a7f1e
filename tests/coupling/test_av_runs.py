"""AV actuation and sensing in real SUMO platoon runs (each simulation in its own process)."""

from __future__ import annotations

import hashlib
import json

import numpy as np
import pandas as pd
import pytest

from i24sim.coupling.execution.run_folder import AV_STEPS as AV_STEPS_FILE
from i24sim.coupling.runner import PairOptions, run_pair
from i24sim.coupling.sumo.platoon_layout import follower_id
from i24sim.scenarios.schema import load_scenario

pytestmark = pytest.mark.sumo

DT = 0.1
SHORT = ["simulation.horizon_s=60", "platoon.followers=60", 'platoon.severity="heavy"',
         "platoon.leader_seed=3"]  # fmt: skip
LEGACY = ['av.actuation="instant"', 'av.leader_accel="instant"', 'platoon.initial_gap="time_gap"',
          'av.aeb="off"']  # fmt: skip
#: Fingerprints of the SHORT platoon made by commit 896e1e2 (before the actuation and sensing
#: models existed): scenario hash, then per run the FCD rows and a SHA-256 of its time, speed,
#: position and id columns (sorted by time and id).
BEFORE = {
    "hash": "2c01247c867b1e0f",
    "baseline": (36600, "dd05bb6610953a01"),
    "controlled": (36600, "c46fcb23129a3acd"),
}


def _fingerprint(fcd: pd.DataFrame) -> tuple[int, str]:
    f = fcd.sort_values(["timestep_time", "vehicle_id"])
    h = hashlib.sha256()
    for col in ("timestep_time", "vehicle_speed", "vehicle_pos"):
        h.update(np.ascontiguousarray(f[col].to_numpy()).tobytes())
    h.update("|".join(f.vehicle_id.astype(str)).encode())
    return len(f), h.hexdigest()[:16]


def test_legacy_settings_reproduce_the_runs_from_before_the_models_bit_for_bit(tmp_path):
    scenario = load_scenario("paper_platoon.toml", [*SHORT, *LEGACY])
    assert scenario.hash == BEFORE["hash"]
    out = run_pair(scenario, tmp_path / "pair", PairOptions(jobs=2))
    for kind in ("baseline", "controlled"):
        assert _fingerprint(pd.read_parquet(out / kind / "fcd.parquet")) == BEFORE[kind], kind


def _av_accel(run) -> tuple[np.ndarray, np.ndarray]:
    """Consecutive AV acceleration pairs (a_k, a_k+1) [m/s^2] from av_steps.parquet."""
    steps = pd.read_parquet(run / AV_STEPS_FILE).sort_values(["id", "time"])
    v = steps.v.to_numpy()
    same = steps.id.to_numpy()[1:] == steps.id.to_numpy()[:-1]
    a = np.where(same, np.diff(v) / DT, np.nan)
    ok = np.isfinite(a[:-1]) & np.isfinite(a[1:])
    return a[:-1][ok], a[1:][ok]


@pytest.fixture(scope="module")
def heavy(tmp_path_factory):
    """Mixed-autonomy runs behind a heavy synthetic leader: the old models, the defaults, and the
    defaults without the AEB."""
    base = ["simulation.horizon_s=240", "platoon.followers=100", 'platoon.severity="heavy"',
            "platoon.leader_seed=3"]  # fmt: skip
    root = tmp_path_factory.mktemp("av_models")
    opts = PairOptions(jobs=1, kinds=("controlled",))
    runs = {}
    for name, extra in (("instant", LEGACY[:2]), ("defaults", []), ("no_aeb", LEGACY[3:])):
        scenario = load_scenario("paper_platoon.toml", [*base, *extra])
        runs[name] = run_pair(scenario, root / name, opts) / "controlled"
    return runs


def test_an_aeb_that_never_engages_changes_nothing(heavy):
    summary = json.loads((heavy["defaults"] / "summary.json").read_text())
    assert summary["aeb_activations"] == 0 and summary["aeb_time_s"] == 0.0
    assert "aeb_activations" not in json.loads((heavy["no_aeb"] / "summary.json").read_text())
    # speed mode 26 with the actuation's own bound at av.decel: the same simulation, bit for bit
    on, off = (pd.read_parquet(heavy[k] / "fcd.parquet") for k in ("defaults", "no_aeb"))
    assert _fingerprint(on) == _fingerprint(off)


def test_default_actuation_and_sensing_remove_the_av_zig_zag(heavy):
    stats = {}
    for name, run in (("instant", heavy["instant"]), ("defaults", heavy["defaults"])):
        a0, a1 = _av_accel(run)
        stats[name] = (np.corrcoef(a0, a1)[0, 1], np.mean(np.sign(a0) != np.sign(a1)))
    # the old model: the command alternates step to step (lag-1 autocorrelation < 0)
    assert stats["instant"][0] < 0.0 and stats["instant"][1] > 0.4
    # the defaults: no zig-zag
    assert stats["defaults"][0] > 0.5
    assert stats["defaults"][1] < 0.15
    for run in heavy.values():
        summary = json.loads((run / "summary.json").read_text())
        assert summary["collisions"] == 0 and summary["emergency_braking"] == 0


def test_av_steps_holds_every_av_at_every_step(heavy):
    steps = pd.read_parquet(heavy["defaults"] / AV_STEPS_FILE)
    assert set(steps.columns) == {"time", "id", "x", "v", "command"}
    assert sorted(steps.id.unique()) == [follower_id(k) for k in range(25, 101, 25)]
    assert len(steps) == 4 * 2400
    fcd = pd.read_parquet(heavy["defaults"] / "fcd.parquet")
    fcd = fcd[fcd.vehicle_type == "av"][["timestep_time", "vehicle_id", "vehicle_speed"]]
    merged = steps.merge(
        fcd, left_on=["time", "id"], right_on=["timestep_time", "vehicle_id"], how="inner"
    )
    assert len(merged) > 0.99 * len(steps)
    np.testing.assert_allclose(merged.v, merged.vehicle_speed, atol=2e-5)  # FCD is float32


def test_first_av_directly_behind_the_leader(tmp_path):
    scenario = load_scenario("paper_platoon.toml", [*SHORT[:1], "av.first_index=1"])
    out = run_pair(scenario, tmp_path / "pair", PairOptions(kinds=("controlled",)))
    vehicles = pd.read_parquet(out / "controlled" / "vehicles.parquet")
    avs = vehicles.loc[vehicles.av, "id"].tolist()
    assert avs == [follower_id(k) for k in range(1, 201, 25)]  # f001, f026, ..., f176
