"""The independent one-lane platoon against SUMO's (real SUMO, each run in its own process)."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest

from i24sim.coupling.runner import PairOptions, run_pair
from i24sim.coupling.sumo.leader_series import write_circles_csv
from i24sim.scenarios.schema import load_scenario
from i24sim.tools.analysis.one_lane import OneLane, cross_check, simulate
from i24sim.tools.analysis.runs import ReportError

pytestmark = pytest.mark.sumo


def _sumo(tmp_path, *overrides: str):
    """A 240-s human-driven platoon of 40 behind the synthetic heavy leader: scenario, run."""
    scenario = load_scenario("paper_platoon.toml", [
        "simulation.horizon_s=240", "platoon.followers=40", 'platoon.severity="heavy"',
        "platoon.duration_s=240", "platoon.leader_seed=3", *overrides])  # fmt: skip
    run = run_pair(scenario, tmp_path / "run", PairOptions(jobs=1, kinds=("baseline",)))
    return scenario, run / "baseline"


def _speeds(run) -> np.ndarray:
    """The followers' speeds from a SUMO run (rows: steps)."""
    fcd = pd.read_parquet(run / "fcd.parquet")
    ids = json.loads((run / "platoon.json").read_text())["ids"]
    wide = fcd.pivot(index="timestep_time", columns="vehicle_id", values="vehicle_speed")[ids]
    return wide.to_numpy(float)[:, 1:]


def test_without_noise_the_euler_model_is_sumos_platoon(tmp_path):
    scenario, run = _sumo(tmp_path, 'drivers.noise="none"')
    sumo = _speeds(run)
    ours = simulate(scenario, OneLane())
    assert sumo.min() < 5.0  # the heavy leader stops the platoon: the test covers the stops
    # the same IDM, the same update: the two simulators agree to float32 output resolution
    assert np.abs(ours[: len(sumo)] - sumo).max() < 1e-3
    other = simulate(scenario, OneLane(update="ballistic"))
    assert np.abs(other[: len(sumo)] - sumo).max() > 0.05  # the update matters


def test_the_failsafe_bounds_the_humans_acceleration(tmp_path):
    """Behind a leader braking at 6 m/s^2 from 30 m/s: IDM brakes harder, the failsafe not."""
    leader = tmp_path / "brake.csv"
    v = np.concatenate([np.full(100, 30.0), np.maximum(30.0 - 0.6 * np.arange(1, 200), 0.0)])
    write_circles_csv(leader, np.arange(v.size) * 0.1, v)
    scenario = load_scenario("paper_platoon.toml", ["platoon.followers=40",
                             f'platoon.leader="{leader}"'])  # fmt: skip
    free = np.diff(simulate(scenario, OneLane()), axis=0) / 0.1
    safe = np.diff(simulate(scenario, OneLane(failsafe=True)), axis=0) / 0.1
    assert free.min() < -3.5  # Table I's IDM brakes harder than 3 m/s^2 behind this leader
    assert safe.min() >= -3.0 - 1e-9 and safe.max() <= 1.5 + 1e-9


def test_a_bad_variant_or_folder_is_a_one_line_error(tmp_path):
    with pytest.raises(ValueError, match="one-lane update = 'rk4'"):
        OneLane(update="rk4")
    with pytest.raises(ReportError, match="paper_table.json: not found"):
        cross_check(tmp_path)


def test_the_table_renders_each_drive_and_the_class_means(tmp_path):
    from i24sim.tools.analysis.one_lane import VARIANTS
    from i24sim.tools.report.one_lane import write_one_lane

    rows = []
    for name, cls, sumo in (("a", "heavy", 30.0), ("b", "heavy", 40.0), ("c", "light", 50.0)):
        row = {"drive": name, "congestion": cls, "sumo": sumo}
        for k, variant in enumerate(VARIANTS):
            row[variant] = sumo * (1 + k / 100)
            row[f"{variant} [%]"] = float(k)
        rows.append(row)
    md = write_one_lane(pd.DataFrame(rows), tmp_path, tmp_path / "pt", "paper")
    text = md.read_text()
    assert "| a | heavy | 30.00 | 30.00 (+0.00 %) | 30.30 (+1.00 %)" in text
    assert "| **mean, heavy** (2) | | | +0.00 % | +1.00 % | +2.00 % | +3.00 % |" in text
    assert (tmp_path / "one_lane.csv").is_file()
