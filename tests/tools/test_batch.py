"""Batches in real SUMO: local pool, Dask LocalCluster, failures, resume, killed workers."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import threading

import pandas as pd
import pytest
from wait_helpers import wait_for, wait_for_exit, wait_for_files, workers

from i24sim.scenarios.schema import SCENARIO_DIR
from i24sim.scenarios.sweep import parse_sweep
from i24sim.tools.batch import scheduler
from i24sim.tools.batch.engine import plan, run_batch
from i24sim.tools.cli import main

pytestmark = pytest.mark.sumo

BASE = """
name = "tiny"
[simulation]
horizon_s = {horizon}
warmup_s = 10
[demand]
level = "custom"
upstream_vph = 4000
on_ramp_vph = {{ x64_on = 400 }}
[outputs]
fcd_period_s = 1.0
report = false
"""


def _sweep(tmp_path, horizon=60, **raw):
    (tmp_path / "base.toml").write_text(BASE.format(horizon=horizon))
    return parse_sweep({"base": "base.toml", **raw}, "sweep.toml", tmp_path)


def _scores(text: str) -> str:
    """A score.json's numbers, without the FCD paths it names (the first scoring, in the child,
    read the run's temporary folder)."""

    def strip(d):
        if isinstance(d, dict):
            return {k: strip(v) for k, v in d.items() if k != "source"}
        return [strip(v) for v in d] if isinstance(d, list) else d

    return json.dumps(strip(json.loads(text)), sort_keys=True)


def test_local_batch_resumes_and_contains_failures(tmp_path, capsys, monkeypatch):
    (tmp_path / "broken.net.xml").write_text("<net><edge id='a'")  # a run that raises inside
    sweep = _sweep(
        tmp_path,
        seeds=[1, 2],
        axes={"av.penetration": [0.04], "simulation.net": ["", "broken.net.xml"]},
    )
    table = run_batch(sweep, tmp_path / "out", workers=2)
    assert len(table) == 4
    ok = table[table["simulation.net"] == ""]
    bad = table[table["simulation.net"] != ""]
    assert (ok.status == "done").all() and (bad.status == "failed").all()
    assert bad.error.str.contains("broken.net.xml").all()
    assert (ok.avs > 0).all() and ok.mpg_mean.notna().all() and ok.baseline_mpg_mean.notna().all()
    assert ok.baseline_run.nunique() == 2  # one baseline per seed
    assert pd.read_parquet(tmp_path / "out" / "results.parquet").shape == table.shape
    # Rerun: nothing to simulate; the failure is kept unless retried.
    runs_before = {p.name: p.stat().st_mtime for p in (tmp_path / "out" / "runs").iterdir()}
    simulated = []
    with monkeypatch.context() as patch:
        patch.setattr(scheduler, "run_job", lambda job, folder, **kw: simulated.append(folder))
        again = run_batch(sweep, tmp_path / "out", workers=2)
    assert simulated == []  # the rerun started no simulation
    assert {p.name: p.stat().st_mtime for p in (tmp_path / "out" / "runs").iterdir()} == runs_before
    assert (again.status == table.status).all()
    failures = list((tmp_path / "out" / "failures").glob("*.json"))
    assert failures and json.loads(failures[0].read_text())["error"]
    retried = run_batch(sweep, tmp_path / "out", workers=2, retry_failed=True)
    assert (retried[retried["simulation.net"] != ""].status == "failed").all()
    # Rescored: every simulated run's FCD scored again (a score made by an older analysis
    # replaced), a run without a score scored instead of simulated again.
    score, other = sorted((tmp_path / "out" / "runs").glob("*/score.json"))[:2]
    good = score.read_text()
    score.write_text("{}")
    other.unlink()
    with monkeypatch.context() as patch:
        patch.setattr(scheduler, "run_job", lambda job, folder, **kw: simulated.append(folder))
        rescored = run_batch(sweep, tmp_path / "out", workers=2, rescore_done=True)
    assert simulated == [] and _scores(score.read_text()) == _scores(good) and other.exists()
    assert not list((tmp_path / "out" / "runs").glob("*/.*.tmp"))
    assert rescored.mpg_mean.equals(table.mpg_mean)


def test_dask_local_cluster_two_runs(tmp_path):
    distributed = pytest.importorskip("distributed")
    sweep = _sweep(tmp_path, seeds=[5], axes={"av.penetration": [0.04]})
    assert len(plan(sweep).jobs) == 2  # the mixed-autonomy run and its baseline
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster:
        with distributed.Client(cluster) as client:
            table = run_batch(sweep, tmp_path / "out", dask=client)
    assert table.status.tolist() == ["done"]
    assert table.avs.iloc[0] > 0 and table.baseline_avs.iloc[0] == 0


def test_killing_a_simulation_loses_only_that_run(tmp_path):
    sweep = _sweep(tmp_path, horizon=200, seeds=[1, 2, 3], axes={"av.penetration": [0.0]})
    result = {}
    thread = threading.Thread(
        target=lambda: result.update(table=run_batch(sweep, tmp_path / "out", workers=2))
    )
    thread.start()
    victim, folder = next(iter(wait_for(lambda: workers(tmp_path), "a batch's simulation").items()))
    wait_for_files(folder, "progress.json")  # it is simulating once it reports progress
    victim.kill()
    wait_for(lambda: not thread.is_alive(), "the batch to finish after the kill")
    table = result["table"]
    assert (table.status == "failed").sum() == 1
    assert (table.status == "done").sum() == 2
    assert not list((tmp_path / "out" / "runs").glob(".*partial*"))


def test_dry_run_lists_the_runs(tmp_path, capsys):
    _sweep(tmp_path)
    (tmp_path / "s.toml").write_text(
        'base = "base.toml"\nseeds = [1, 2]\n[axes]\n"av.penetration" = [0.0, 0.04]\n'
    )
    assert main(["batch", str(tmp_path / "s.toml"), "--dry-run"]) == 0
    out = capsys.readouterr().out
    assert "4 runs (2 seeds), 4 simulations" in out
    assert len([line for line in out.splitlines() if line.startswith("  ")]) == 4


def test_sigterm_stops_a_batch_at_once_and_leaves_no_partial_folder(tmp_path):
    """SIGTERM kills the running simulation, runs none of the queued ones, leaves nothing."""
    sweep = tmp_path / "long.toml"
    sweep.write_text(
        f'name = "long"\nbase = "{SCENARIO_DIR / "paper_platoon.toml"}"\nseeds = [1, 2, 3]\n'
        '[set]\n"simulation.horizon_s" = 3000\n"platoon.duration_s" = 3000\n'
    )
    out = tmp_path / "batch"
    log = tmp_path / "batch.log"
    with log.open("wb") as fh:
        proc = subprocess.Popen(
            [sys.executable, "-m", "i24sim.tools.cli", "batch", str(sweep), "--out", str(out),
             "--workers", "1"],
            stdout=fh, stderr=subprocess.STDOUT, start_new_session=True,
        )  # fmt: skip
    wait_for_files(out, "runs/.*partial*/progress.json")  # the first simulation is stepping
    assert len(workers(out)) == 1  # --workers 1: the others are queued
    os.kill(proc.pid, signal.SIGTERM)  # the driver only: its pool must stop its children
    assert wait_for_exit(proc, "the batch driver to stop after SIGTERM") != 0
    assert "interrupted" in log.read_text()
    # had it finished the running simulation or started a queued one, runs/ would hold it
    assert not list(out.glob("runs/.*partial*")) and not list(out.glob("runs/*"))
    assert not workers(out), "a simulation process outlived its batch"


def test_a_batch_of_platoon_runs_is_scored(tmp_path):
    # A platoon run has a mainline.json too, but no network traffic to validate: its score.json
    # has the energy and no traffic section, and its runs are found again by a paper table.
    sweep = parse_sweep(
        {
            "base": str(SCENARIO_DIR / "paper_platoon.toml"),
            "set": {"platoon.followers": 25, "platoon.duration_s": 120},
            "axes": {"av.penetration": [0.04]},
        },
        "sweep.toml",
        tmp_path,
    )
    table = run_batch(sweep, tmp_path / "out", workers=2)
    assert (table.status == "done").all()
    assert table.mpg_mean.notna().all() and table.baseline_mpg_mean.notna().all()
    score = json.loads(next((tmp_path / "out" / "runs").glob("*/score.json")).read_text())
    assert "mpg_mean" in score and "traffic" not in score
