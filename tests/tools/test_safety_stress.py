"""Hard brakings, the AEB's counts per AV-hour, and the stress-sweep table of a real batch."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest

from i24sim.scenarios.schema import SCENARIO_DIR
from i24sim.scenarios.sweep import parse_sweep
from i24sim.tools.analysis.braking import braking_counts, hard_brakings
from i24sim.tools.batch.engine import run_batch
from i24sim.tools.cli import main
from i24sim.tools.report.safety_stress import STRESS_CSV, _controller_kind


def test_hard_brakings_count_events_not_steps():
    dt = 0.1
    t = np.arange(8) * dt
    v = np.array([20.0, 19.5, 19.0, 18.5, 18.3, 18.1, 17.6, 17.6])  # 5 m/s^2 x3, 2 x2, 5 x1
    ids = np.array(["a"] * 8)
    assert hard_brakings(t, ids, v, 3.0, dt) == (2, 0)
    sumo = np.zeros(8, bool)
    sumo[5] = True  # the second event begins on a step SUMO drove
    assert hard_brakings(t, ids, v, 3.0, dt, sumo) == (2, 1)
    # the same speeds spread over two AVs: no braking across the boundary between them
    assert hard_brakings(np.r_[t[:4], t[:4]], np.array(["a"] * 4 + ["b"] * 4),
                         np.r_[v[:4], [10.0, 9.8, 9.6, 9.4]], 3.0, dt) == (1, 0)  # fmt: skip
    assert hard_brakings(t, ids, v, 5.0, dt) == (0, 0)  # exactly at the bound is not harder


@pytest.mark.sumo
def test_stress_table_of_a_real_batch(tmp_path, capsys):
    sweep = parse_sweep(
        {
            "base": str(SCENARIO_DIR / "paper_platoon.toml"),
            "mode": "zip",
            "set": {"platoon.followers": 25, "platoon.duration_s": 120},
            "axes": {"controller.kind": ["two_layer", "follower_stopper"],
                     "controller.params": [{}, {"safety": "eq4"}]},
        },
        "sweep.toml",
        tmp_path,
    )  # fmt: skip
    table = run_batch(sweep, tmp_path / "out", workers=2)
    assert (table.status == "done").all()
    assert main(["study", "safety-stress", str(tmp_path / "out")]) == 0
    stress = pd.read_csv(tmp_path / "out" / STRESS_CSV)
    assert list(stress.controller) == ["two_layer", 'follower_stopper {"safety": "eq4"}']
    assert (stress.collisions == 0).all() and (stress.av_hours > 0).all()
    for row, run in zip(stress.itertuples(), table.run, strict=True):
        counts = braking_counts(tmp_path / "out" / "runs" / run)
        steps = pd.read_parquet(tmp_path / "out" / "runs" / run / "av_steps.parquet")
        assert counts.av_hours == pytest.approx(len(steps) * 0.1 / 3600)
        assert row.aeb_activations == counts.aeb_activations
        assert row.hard_brakings_per_av_h == pytest.approx(counts.hard_brakings / counts.av_hours)
    assert "AEB activations" in capsys.readouterr().out


def test_a_kind_that_is_not_swept_comes_from_the_runs_job(tmp_path):
    """A sweep that sets `controller.kind` in `[set]` has no such column: the job file says it."""
    run = tmp_path / "abc-s1"
    run.mkdir()
    (run / "job.json").write_text(json.dumps({"scenario": {"controller": {"kind": "circles_rl"}}}))
    assert _controller_kind(run) == "circles_rl"
    (run / "job.json").write_text(json.dumps({"scenario": {}}))
    assert _controller_kind(run) == "two_layer"
