"""The standard test scenarios in real SUMO: one short case per driver (each in its own process).

The short case (Euro NCAP CCRb, a target 12 m ahead braking at 6 m/s^2) with the human
reference, every shipped controller and each baseline with the eq. (4) safety layer, all with
the shipped AV (AEB on): no collision, and every deceleration within its bound.
"""

from __future__ import annotations

import json
import math

import pandas as pd
import pytest

from i24sim.coupling.safety.cases import SHORT_CASE
from i24sim.coupling.safety.harness import HUMAN, default_drivers, run_cases
from i24sim.scenarios.schema import AV, Drivers
from i24sim.tools.report.safety import write_safety

pytestmark = pytest.mark.sumo

DRIVERS = tuple(default_drivers())


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    """The short case with every driver of the study's default."""
    out = tmp_path_factory.mktemp("safety")
    folders = run_cases([SHORT_CASE], DRIVERS, out / "runs", jobs=2)
    return out, folders


def test_every_driver_gets_finite_metrics(study):
    out, folders = study
    md, csv = write_safety(folders, out)
    table = pd.read_csv(csv)
    assert list(table.driver) == list(DRIVERS)
    assert (table.case == SHORT_CASE).all()
    for row in table.itertuples(index=False):
        assert math.isfinite(row.min_gap) and row.min_gap >= 0
        assert math.isfinite(row.min_ttc) and row.min_ttc >= 0  # the target brakes: it closes in
        assert math.isfinite(row.peak_decel) and row.peak_decel > 0
        assert bool(row.collision) == (row.sumo_collisions > 0)
        assert math.isfinite(row.impact_speed) == bool(row.collision)
    assert SHORT_CASE in md.read_text()


def test_the_av_is_the_test_vehicle_and_keeps_its_lane(study):
    _, folders = study
    for folder in folders:
        summary = json.loads((folder / "summary.json").read_text())
        assert summary["avs"] == (0 if folder.name == HUMAN else 1)
        trace = pd.read_parquet(folder / "safety_trace.parquet")
        assert set(trace[trace.id == "vut"].lane) == {0}


def test_no_driver_collides_and_decelerations_stay_within_their_bounds(study):
    out, folders = study
    _, csv = write_safety(folders, out)
    table = pd.read_csv(csv).set_index("driver")
    assert not table.collision.any() and (table.sumo_collisions == 0).all()
    assert table.loc[HUMAN, "peak_decel"] <= Drivers().emergency_decel + 1e-6
    controlled = table.drop(index=HUMAN)
    assert (controlled.peak_decel <= AV().emergency_decel + 1e-6).all()
    # the paper's controller needs only its comfort braking here: the AEB stays off
    assert table.loc["two_layer", "peak_decel"] <= AV().decel + 1e-6
    assert table.loc["two_layer", "aeb_activations"] == 0
    # without a safety filter FollowerStopper cannot follow the target at 3 m/s^2: the AEB acts
    assert table.loc["follower_stopper", "aeb_activations"] >= 1
