"""Headless batches: every run of a sweep in its own process, locally or on a Dask cluster.

A sweep expands into runs (scenario + seed). Each mixed-autonomy run is scored against the
human baseline of the same traffic: the same scenario with no AVs and the same seed. The
baseline does not depend on the AV, controller or TSE settings (humans never see them), so
runs that differ only there share one baseline simulation.

Every simulation is one job of the scheduler (:func:`.scheduler.schedule`, shared with
``i24sim paper-table`` and the platoon ablation): a fresh ``python -m i24sim.coupling.worker``
process runs the simulation and then :func:`score_in_place` on its folder, locally or on a Dask
worker. A run is identified by its scenario hash and seed: finished runs are skipped when a
batch is re-run, failures are recorded with their error and never stop the others, and
``--retry-failed`` runs them again.
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
import sys
from concurrent.futures import ProcessPoolExecutor
from multiprocessing import get_context
from pathlib import Path
from typing import Any

import pandas as pd

from i24sim.coupling.execution.run_folder import SCORE, SCORE_VEHICLES, RunFolder
from i24sim.scenarios.schema import AV, TSE, Control, Planner, Scenario
from i24sim.scenarios.sweep import RunSpec, Sweep, expand
from i24sim.tools.analysis.batch_folder import (
    FAILURES_DIR,
    PLANNER_PREFIX,
    RESULTS_CSV,
    RESULTS_TABLE,
    RUNS_DIR,
    SWEEP_RECORD,
    VALIDATION_PREFIX,
)
from i24sim.tools.analysis.metrics import gain_metrics, results_metrics
from i24sim.tools.analysis.results import pct_change
from i24sim.tools.analysis.run_scores import score_run_folder
from i24sim.tools.analysis.runs import mpg_by_id, same_vehicles_mpg, scenario_of
from i24sim.tools.analysis.validation import cached_real_drives, default_real_drives

from .scheduler import is_complete, make_job, run_key, schedule

#: What the worker calls on a finished run (in the child process, see :func:`.scheduler.make_job`).
SCORE_IN_PLACE = "i24sim.tools.batch.engine:score_in_place"

#: The energy scores kept in the results table, for all vehicles, the AVs and the humans
#: (``<group>_<key>``); the traffic metrics' columns come from the registry
#: (:func:`~i24sim.tools.analysis.metrics.results_metrics`).
ENERGY_COLUMNS = (
    "mpg_mean",
    "mpg_fleet",
    "distance_km_total",
    "distance_km_mean",
    "vehicles",
    "time_s_total",
)
SUMMARY_KEYS = (
    "inserted",
    "arrived",
    "avs",
    "collisions",
    "teleports",
    "emergency_braking",
    "aeb_activations",
    "aeb_time_s",
    "lane_changes",
    "av_lane_changes",
    "cut_ins",
    "cut_in_gap_before_median_m",
    "wall_s",
)


def baseline_of(scenario: Scenario) -> Scenario:
    """The human baseline of a scenario: no AVs, default AV/controller/TSE/planner settings.

    Without AVs there is no AEB either: ``av.aeb = "off"`` keeps the baselines' hashes (and so
    their runs) from before the AEB existed.
    """
    return dataclasses.replace(
        scenario, av=AV(penetration=0.0, aeb="off"), controller=Control(), tse=TSE(),
        planner=Planner(),
    )  # fmt: skip


def score_in_place(folder: Path) -> None:
    """Score a finished run's FCD into ``score.json`` and ``score_vehicles.parquet``.

    Called in the child, after the simulation: ``score.json`` is the run's
    :class:`~i24sim.tools.analysis.run_scores.RunScores`
    (:func:`~i24sim.tools.analysis.run_scores.score_run_folder`, with the real drives when a
    development checkout has them).
    """
    run = RunFolder(folder)
    scenario = scenario_of(run)
    real_dir = default_real_drives()
    real = cached_real_drives(real_dir) if real_dir is not None else None
    scores = score_run_folder(run.path, scenario, real=real)
    # Each file replaced whole, so a run scored again (``rescore``) is never left half-written.
    for name, write in (
        (SCORE, lambda tmp: tmp.write_text(json.dumps(scores.to_dict(), indent=1))),
        (SCORE_VEHICLES, lambda tmp: scores.energy.vehicles.to_parquet(tmp, index=False)),
    ):
        tmp = run.file(name).with_name(f".{name}.tmp")
        write(tmp)
        os.replace(tmp, run.file(name))


def rescore(folders: list[Path], workers: int = 2) -> int:
    """Score the simulated runs among ``folders`` (again) with this version's analysis.

    For a batch made before an analysis change (a new validation row, a new metric), or runs
    another driver simulated without a score (``i24sim run`` folders linked into a batch): no
    simulation is rerun, each run's FCD is read again. Returns how many runs were scored.
    """
    done = [f for f in folders if is_complete(f, scored=False)]
    with ProcessPoolExecutor(max(1, workers), mp_context=get_context("spawn")) as pool:
        list(pool.map(score_in_place, done))
    return len(done)


def _read_result(folder: Path) -> dict[str, Any]:
    run = RunFolder(folder)
    return {"summary": run.summary(), "score": run.json(SCORE)}


@dataclasses.dataclass
class Plan:
    """The simulations a sweep needs, deduplicated, and how runs map onto them.

    Attributes:
        runs: the sweep's runs in order.
        jobs: run key -> scenario of every distinct simulation (baselines included).
        controlled: for each run, its own simulation key.
        baseline: for each run, the key of its baseline simulation.
    """

    runs: list[RunSpec]
    jobs: dict[str, Scenario]
    controlled: list[str]
    baseline: list[str]


def plan(sweep: Sweep) -> Plan:
    """Expand a sweep and add the baselines its runs are scored against."""
    runs = expand(sweep)
    jobs: dict[str, Scenario] = {}
    own, base = [], []
    for spec in runs:
        b = baseline_of(spec.scenario)
        jobs.setdefault(run_key(b), b)
        base.append(run_key(b))
        if spec.scenario.av.penetration > 0:
            jobs.setdefault(run_key(spec.scenario), spec.scenario)
            own.append(run_key(spec.scenario))
        else:
            own.append(run_key(b))
    return Plan(runs, jobs, own, base)


def run_batch(
    sweep: Sweep,
    out: Path,
    *,
    workers: int = 2,
    dask: Any = None,
    retry_failed: bool = False,
    rescore_done: bool = False,
    progress_stream=sys.stderr,
) -> pd.DataFrame:
    """Run (or resume) a sweep into ``out``; returns the results table (also written).

    Args:
        sweep: the sweep.
        out: batch folder: ``runs/<hash>-s<seed>/`` per simulation, ``failures/`` and the
            results table :data:`RESULTS_TABLE` / :data:`RESULTS_CSV`.
        workers: simulations at a time on this machine (ignored with ``dask``).
        dask: a scheduler address (``tcp://host:8786``) or a ``distributed.Client``.
        retry_failed: run simulations that failed in an earlier attempt again.
        rescore_done: score every simulated run (again, :func:`rescore`) before scheduling,
            so that only runs without a summary are simulated.
        progress_stream: where the progress line goes.
    """
    out = Path(out)
    p = plan(sweep)
    runs_dir = out / RUNS_DIR
    fail_dir = out / FAILURES_DIR
    runs_dir.mkdir(parents=True, exist_ok=True)
    fail_dir.mkdir(exist_ok=True)
    (out / SWEEP_RECORD).write_text(json.dumps(_sweep_dict(sweep), indent=1, default=str))
    jobs = [
        make_job(scenario, runs_dir / key, then=SCORE_IN_PLACE, command_line="i24sim batch")
        for key, scenario in p.jobs.items()
    ]
    if rescore_done:  # before scheduling: a simulated run without a score is scored, not rerun
        rescore([runs_dir / key for key in p.jobs], workers)
    schedule(jobs, fail_dir, workers=workers, dask=dask, retry_failed=retry_failed,
             progress_stream=progress_stream)  # fmt: skip
    table = results_table(p, runs_dir, fail_dir)
    _write_table(table, out)
    return table


def _sweep_dict(sweep: Sweep) -> dict[str, Any]:
    d = dataclasses.asdict(sweep)
    d["base"] = str(sweep.base)
    return d


def _metrics(prefix: str, result: dict[str, Any] | None) -> dict[str, Any]:
    row: dict[str, Any] = {}
    score = (result or {}).get("score", {})
    for group in ("", "av", "human"):
        source = score.get(group, {}) if group else score
        for m in ENERGY_COLUMNS:
            name = f"{prefix}{group + '_' if group else ''}{m}"
            value = source.get(m) if source else None
            row[name] = math.nan if value is None else value
    traffic = score.get("traffic") or {}
    for m in results_metrics():
        value = traffic.get(m.key)
        row[f"{prefix}{m.key}"] = math.nan if value is None else value
    for k, value in (score.get("validation") or {}).items():
        row[f"{prefix}{VALIDATION_PREFIX}{k}"] = math.nan if value is None else value
    for k, value in (score.get("planner") or {}).items():
        row[f"{prefix}{PLANNER_PREFIX}{k}"] = math.nan if value is None else value
    summary = (result or {}).get("summary", {})
    for k in SUMMARY_KEYS:
        row[f"{prefix}{k}"] = summary.get(k, math.nan)
    return row


def _same_vehicles_mpg(own: Path, base: Path) -> float:
    """Mean MPG, in the baseline, of the vehicles that are AVs in the mixed-autonomy run.

    Only vehicles in the aggregates of their run (``scored``) count, on both sides.
    """
    mine = RunFolder(own).table(SCORE_VEHICLES)
    theirs = RunFolder(base).table(SCORE_VEHICLES)
    avs = mine.loc[(mine["class"] == "av") & mine["scored"], "id"]
    return same_vehicles_mpg(avs, mpg_by_id(theirs[theirs["scored"]]))


def results_table(p: Plan, runs_dir: Path, fail_dir: Path) -> pd.DataFrame:
    """One row per run of the sweep: swept values, seed, metrics, baseline, gains, status."""

    def load(key: str) -> dict[str, Any] | None:
        folder = runs_dir / key
        return _read_result(folder) if is_complete(folder) else None

    rows = []
    for spec, own, base in zip(p.runs, p.controlled, p.baseline, strict=True):
        r_own, r_base = load(own), load(base)
        failed = [k for k in {own, base} if (fail_dir / f"{k}.json").exists()]
        # Table-valued cells (e.g. a set of lc* parameters) become JSON text columns.
        row: dict[str, Any] = {
            k: json.dumps(v, sort_keys=True) if isinstance(v, dict | list) else v
            for k, v in spec.cell.items()
        }
        row.update(
            {
                "seed": spec.seed,
                "level": spec.scenario.demand.level,
                "scenario_hash": spec.scenario.hash,
                "run": own,
                "baseline_run": base,
                "status": "failed" if failed else ("done" if r_own and r_base else "missing"),
                "error": json.loads((fail_dir / f"{failed[0]}.json").read_text())["error"]
                if failed
                else "",
            }
        )
        row.update(_metrics("", r_own))
        row.update(_metrics("baseline_", r_base))
        if r_own and r_base and own != base:
            row["baseline_av_mpg_mean"] = _same_vehicles_mpg(runs_dir / own, runs_dir / base)
        for m in gain_metrics():
            own_value, base_value = row.get(m.key, math.nan), row.get(f"baseline_{m.key}", math.nan)
            row[m.gain_column] = pct_change(own_value, base_value)
        rows.append(row)
    return pd.DataFrame(rows)


def _write_table(table: pd.DataFrame, out: Path) -> None:
    for name, writer in (
        (RESULTS_TABLE, lambda t, p: t.to_parquet(p, index=False)),
        (RESULTS_CSV, lambda t, p: t.to_csv(p, index=False)),
    ):
        tmp = out / f".{name}.tmp"
        writer(table, tmp)
        os.replace(tmp, out / name)
