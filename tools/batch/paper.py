"""The paper's Table II from platoon runs: inputs, runs (resumable), scoring, table files.

For each leader trajectory (a CIRCLES CSV, every CSV of a folder, a drive folder in the
CIRCLES layout or every drive folder of a folder, or ``synthetic:SEVERITY`` /
``synthetic:SEVERITY:SEED``) the platoon scenario (default ``scenarios/paper_platoon.toml``)
runs twice, human-driven and mixed autonomy. The simulations go through the batch engine's
scheduler (:func:`.scheduler.schedule`: ``workers`` processes at once, or a Dask cluster),
each kept under its scenario hash and seed in ``OUT/runs/<hash>-s<seed>`` (the human-driven run
in ``--baselines DIR`` when given, where any table or batch with the same baseline finds it); a
finished run is reused, so an interrupted table resumes. ``OUT/pairs/NAME`` links each
trajectory's two runs; the table goes to ``OUT/table2.md`` and ``OUT/table2.csv``, the figures
to ``OUT/figures``, the selection, run folders and timings to ``OUT/paper_table.json``.
``i24sim paper-table`` is the command.

A drive folder holds ``trajectory.csv`` and, for some drives, the INRIX estimate synchronised
with it (``segments.json``, ``speed.csv``, ``confidence.csv``, ``cvalue.csv``); its run name is
the folder's name. ``tse = "auto"`` (default) feeds a drive its own INRIX estimate through the
file feed when it has one, detectors otherwise. See docs/platoon.md.
"""

from __future__ import annotations

import json
import shutil
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from i24sim.coupling.execution.errors import RunError
from i24sim.coupling.execution.run_folder import (
    RUN_KINDS,
    SCENARIO,
    PairFolder,
    RunFolder,
    write_json,
)
from i24sim.coupling.runner import validate_platoon
from i24sim.coupling.sumo.leader_series import Oscillations, oscillations
from i24sim.coupling.sumo.platoon import leader_series
from i24sim.coupling.tse.files import (
    DRIVE_TRAJECTORY,
    INRIX_CONFIDENCE,
    WRITTEN_SPEEDS,
    inrix_overrides,
    leader_tse,
    tse_source,
    write_tse_files,
)
from i24sim.scenarios.errors import parameter
from i24sim.scenarios.schema import (
    SCENARIO_DIR,
    Scenario,
    ScenarioError,
    load_scenario,
    parse_overrides,
)
from i24sim.tools.analysis.batch_folder import FAILURES_DIR, RUNS_DIR
from i24sim.tools.analysis.platoon import (
    TrajectoryResult,
    check_noise_accounting,
    score_platoon_run,
    table_rows,
)
from i24sim.tools.analysis.runs import MIN_DISTANCE_KM
from i24sim.tools.report import paper_table as pt

from .engine import baseline_of
from .paper_options import PaperTableOptions
from .scheduler import make_job, run_key, schedule

SYNTHETIC_PREFIX = "synthetic:"
#: What a table's folder holds.
TABLE_MD = "table2.md"
TABLE_CSV = "table2.csv"
RECORD = "paper_table.json"
PAIRS_DIR = "pairs"
FIGURES_DIR = "figures"
TSE_DIR = "tse"


@dataclass(frozen=True)
class TrajectoryPlan:
    """One trajectory's pair: its name, scenario, oscillations and the TSE it gets."""

    name: str
    scenario: Scenario
    osc: Oscillations
    tse: str


@dataclass(frozen=True)
class PaperTable:
    """A finished table: its rows (:func:`i24sim.tools.analysis.platoon.table_rows`), file, time.

    Attributes:
        table: the rows.
        markdown: the table's ``table2.md``.
        wall_s: wall time of the call [s].
    """

    table: pd.DataFrame
    markdown: Path
    wall_s: float


def _is_drive(path: Path) -> bool:
    """A drive folder in the CIRCLES layout (holds ``trajectory.csv``)."""
    return path.is_dir() and (path / DRIVE_TRAJECTORY).is_file()


def expand_inputs(items: list[str]) -> list[str]:
    """Inputs in order, deduplicated: files, folders expanded, ``synthetic:`` tokens.

    A drive folder (with ``trajectory.csv``) stays one input; a folder with ``*.csv`` files
    gives those (sorted), as before; a folder without gives its drive folders (sorted). A file
    named ``trajectory.csv`` stands for its drive folder.
    """
    out: list[str] = []
    for item in items:
        if item.startswith(SYNTHETIC_PREFIX):
            out.append(item)
            continue
        path = Path(item).expanduser()
        if _is_drive(path):
            out.append(str(path.resolve()))
        elif path.is_dir():
            found = sorted(str(p.resolve()) for p in path.glob("*.csv"))
            if not found:
                found = sorted(str(p.resolve()) for p in path.iterdir() if _is_drive(p))
            if not found:
                raise ScenarioError(
                    f"{path}: no *.csv trajectory files and no drive folders (with "
                    f"{DRIVE_TRAJECTORY}) in this folder"
                )
            out += found
        elif path.name == DRIVE_TRAJECTORY and path.is_file():
            out.append(str(path.parent.resolve()))
        elif path.exists():
            out.append(str(path.resolve()))
        else:
            raise ScenarioError(f"{path}: trajectory file or folder not found")
    return list(dict.fromkeys(out))


def leader_overrides(item: str) -> tuple[str, dict[str, object]]:
    """Run name and scenario overrides (``{key: value}``) for one input."""
    if item.startswith(SYNTHETIC_PREFIX):
        parts = item[len(SYNTHETIC_PREFIX) :].split(":")
        severity = parts[0]
        if severity not in ("light", "moderate", "heavy") or len(parts) > 2:
            raise ScenarioError(f"{item}: expected synthetic:light|moderate|heavy[:SEED]")
        seed = parts[1] if len(parts) == 2 else "1"
        if not seed.isdigit():
            raise ScenarioError(f"{item}: the seed must be a non-negative integer")
        return (f"synthetic-{severity}-{seed}",
                {"platoon.leader": "synthetic", "platoon.severity": severity,
                 "platoon.leader_seed": int(seed)})  # fmt: skip
    path = Path(item)
    if _is_drive(path):
        return path.name, {"platoon.leader": str(path / DRIVE_TRAJECTORY)}
    return path.stem, {"platoon.leader": item}


def tse_overrides(
    mode: str, item: str, name: str, scenario: Scenario, series: tuple[np.ndarray, np.ndarray],
    out: Path,
) -> dict[str, object]:
    """Scenario keys for the TSE of one input under ``--tse mode`` (``{}``: as the scenario).

    ``auto`` gives a drive folder's own INRIX estimate unless the scenario already reads files
    or a recorded run (``tse.feed = "files"`` or ``"run"``, kept as it is); ``inrix`` requires
    one; ``leader`` writes the static leader TSE to ``OUT/tse/NAME/``; ``detectors`` keeps the
    scenario's TSE.

    Raises:
        ScenarioError: ``inrix`` without INRIX files, INRIX files that come without their
            partner, ``tse.min_confidence`` without ``confidence.csv`` (one line, naming the
            drive).
    """
    if mode == "leader":
        x, speed = leader_tse(*series, scenario.tse.segment_length_m)
        seg, spd = write_tse_files(leader_tse_dir(out, name), x, np.zeros(1), speed[None, :])
        return {"tse.feed": "files", "tse.segments_file": str(seg.resolve()),
                "tse.speeds_file": str(spd.resolve()), "tse.x_origin": "leader"}  # fmt: skip
    if mode == "detectors" or (mode == "auto" and scenario.tse.feed in ("files", "run")):
        return {}
    drive = Path(item) if not item.startswith(SYNTHETIC_PREFIX) and _is_drive(Path(item)) else None
    inrix = inrix_overrides(drive) if drive is not None else None
    if inrix is None:
        if mode == "inrix":
            where = drive if drive is not None else item
            raise ScenarioError(
                f"{where}: no INRIX TSE ({parameter('tse', 'inrix')} needs a drive folder with "
                "segments.json and speed.csv)"
            )
        return {}
    if scenario.tse.min_confidence > 0 and not inrix["tse.confidence_file"]:
        raise ScenarioError(
            f"{drive}: no {INRIX_CONFIDENCE} (needed by tse.min_confidence = "
            f"{scenario.tse.min_confidence:g})"
        )
    return inrix


def leader_tse_dir(out: Path, name: str) -> Path:
    """Folder of the static leader TSE files of ``--tse leader``."""
    return out / TSE_DIR / name


def base_scenario_path(opts: PaperTableOptions) -> Path:
    """The platoon scenario the table starts from."""
    return opts.scenario or SCENARIO_DIR / "paper_platoon.toml"


def plan_trajectories(opts: PaperTableOptions) -> list[TrajectoryPlan]:
    """Every trajectory's scenario, selected and with its TSE, checked before any run.

    Raises:
        ScenarioError: a bad option, input, scenario or TSE, or two inputs of the same name.
    """
    if opts.workers < 1:
        raise ScenarioError(f"{parameter('workers', opts.workers)} (must be >= 1)")
    if opts.select is not None and opts.select < 1:
        raise ScenarioError(f"{parameter('select', opts.select)} (must be >= 1)")
    items = expand_inputs(opts.trajectories)
    base_path = base_scenario_path(opts)
    overrides = parse_overrides(opts.overrides)
    if opts.lane_changes:
        overrides["lane_changes.enabled"] = True
    candidates = []
    for item in items:
        name, extra = leader_overrides(item)
        scenario = load_scenario(base_path, {**overrides, **extra})
        if scenario.simulation.kind != "platoon":
            raise ScenarioError(f'{base_path}: simulation.kind must be "platoon"')
        series = leader_series(scenario)
        candidates.append((name, item, extra, scenario, series, oscillations(*series)))
    if opts.select is not None:  # from the leader's speed alone, before any TSE is read
        # sharpest first (Oscillations.rank_key, as select_oscillating), ties by name
        candidates.sort(key=lambda c: (*(-k for k in c[5].rank_key), c[0]))
        candidates = candidates[: opts.select]
    plans = []
    for name, item, extra, scenario, series, osc in candidates:
        tse = tse_overrides(opts.tse, item, name, scenario, series, opts.out)
        if tse:
            scenario = load_scenario(base_path, {**overrides, **extra, **tse})
        validate_platoon(scenario)
        check_noise_accounting(scenario, opts.noise_accounting)
        speeds = leader_tse_dir(opts.out, name) / WRITTEN_SPEEDS
        plans.append(TrajectoryPlan(name, scenario, osc, tse_source(scenario, speeds)))
    names = [plan.name for plan in plans]
    if len(set(names)) != len(names):
        raise ScenarioError("two trajectories have the same file name: " + ", ".join(names))
    return plans


@dataclass(frozen=True)
class PairRuns:
    """The run folders of one trajectory's pair (``<hash>-s<seed>``, see :func:`pair_runs`)."""

    baseline: Path
    controlled: Path


def pair_runs(plan: TrajectoryPlan, opts: PaperTableOptions) -> PairRuns:
    """Where a trajectory's two runs are kept, by scenario hash and seed.

    The mixed-autonomy run goes to ``OUT/runs``; the human-driven run, which does not depend on
    the AV, controller or TSE settings, is the baseline of the scenario
    (:func:`.engine.baseline_of`) and goes to ``opts.baselines`` (shared between tables, e.g. a
    batch's ``runs`` folder) or, without it, to ``OUT/runs`` too.
    """
    runs = opts.out / RUNS_DIR
    baseline = (opts.baselines or runs) / run_key(baseline_of(plan.scenario))
    if plan.scenario.av.penetration <= 0:  # no AVs: the mixed-autonomy run is the baseline
        return PairRuns(baseline, baseline)
    return PairRuns(baseline, runs / run_key(plan.scenario))


def table_jobs(
    plans: list[TrajectoryPlan], opts: PaperTableOptions, prefix: str = ""
) -> list[dict]:
    """The scheduler's jobs of one table, a pair after the other (:func:`.scheduler.make_job`).

    ``prefix`` starts the runs' labels (progress lines, errors), e.g. an ablation row's folder.
    """
    jobs = []
    for plan in plans:
        runs = pair_runs(plan, opts)
        kinds = [("baseline", baseline_of(plan.scenario), runs.baseline)]
        if runs.controlled != runs.baseline:
            kinds.append(("controlled", plan.scenario, runs.controlled))
        jobs += [
            make_job(scenario, folder, command_line=opts.command_line,
                     label=f"{prefix}{plan.name} {kind}")  # fmt: skip
            for kind, scenario, folder in kinds
        ]  # fmt: skip
    return jobs


def _forget_own_runs(plans: list[TrajectoryPlan], opts: PaperTableOptions) -> None:
    """``--force``: remove the table's own runs (never those of a shared ``--baselines``)."""
    own = opts.out / RUNS_DIR
    for plan in plans:
        runs = pair_runs(plan, opts)
        for folder in {runs.baseline, runs.controlled}:
            if folder.parent == own and folder.exists():
                shutil.rmtree(folder)


def link_pair(plan: TrajectoryPlan, runs: PairRuns, out: Path) -> PairFolder:
    """The pair folder ``OUT/pairs/NAME``: ``scenario.json`` and links to the two runs."""
    pair = PairFolder(out / PAIRS_DIR / plan.name)
    pair.path.mkdir(parents=True, exist_ok=True)
    write_json(pair.path / SCENARIO, plan.scenario.to_dict())
    for kind, folder in (("baseline", runs.baseline), ("controlled", runs.controlled)):
        link = pair.run(kind).path
        if link.is_symlink() or link.exists():
            link.unlink()
        link.symlink_to(folder.resolve(), target_is_directory=True)
    return pair


def run_tables(
    planned: list[tuple[PaperTableOptions, list[TrajectoryPlan]]], fail_dir: Path
) -> tuple[list[dict[str, float]], float]:
    """Run (or reuse) the simulations of several tables in one call of the scheduler.

    Workers and Dask address come from the first table's options. Returns, per table, the wall
    time [s] of the pairs simulated by this call (their runs' ``wall_s``), and the call's wall
    time [s].

    Raises:
        RunError: a simulation failed (its error, after every other one ran).
    """
    t0 = time.perf_counter()
    jobs = []
    for opts, plans in planned:
        if opts.force:
            _forget_own_runs(plans, opts)
        jobs += table_jobs(plans, opts, f"{opts.out.name}/" if len(planned) > 1 else "")
    first = planned[0][0]
    where = f"Dask {first.dask}" if first.dask else f"{first.workers} worker(s)"
    print(f"{len(planned)} table(s), {len({j['folder'] for j in jobs})} simulations, {where}")
    outcome = schedule(jobs, fail_dir, workers=first.workers, dask=first.dask, retry_failed=True)
    if outcome.errors:
        folder, error = next(iter(outcome.errors.items()))
        raise RunError(f"{len(outcome.errors)} simulation(s) failed, e.g. {folder.name}: {error}")
    timings = []
    for opts, plans in planned:
        walls = {}
        for plan in plans:
            runs = pair_runs(plan, opts)
            link_pair(plan, runs, opts.out)
            ran = [f for f in {runs.baseline, runs.controlled} if outcome.status[f] == "done"]
            if ran:
                walls[plan.name] = sum(float(RunFolder(f).summary()["wall_s"]) for f in ran)
                print(f"  {plan.name}: simulated in {walls[plan.name]:.0f} s")
            else:
                print(f"  {plan.name}: reusing {runs.controlled.parent}")
        timings.append(walls)
    return timings, time.perf_counter() - t0


def score_pairs(plans: list[TrajectoryPlan], opts: PaperTableOptions) -> list[TrajectoryResult]:
    """Score both runs of every pair (and draw its figure unless ``opts.figures`` is off)."""
    results = []
    for plan in plans:
        pair = PairFolder(opts.out / PAIRS_DIR / plan.name)
        min_km = opts.min_distance_km
        if min_km is None:
            min_km = MIN_DISTANCE_KM if plan.scenario.lane_changes.enabled else 0.0
        warmup = plan.scenario.simulation.warmup_s
        scores = {k: score_platoon_run(pair.run(k).path, warmup, opts.fuel_model, min_km,
                                          opts.noise_accounting) for k in RUN_KINDS}  # fmt: skip
        results.append(TrajectoryResult(plan.name, plan.osc.congestion, scores["baseline"],
                                           scores["controlled"], plan.tse))  # fmt: skip
        if opts.figures:
            figure = opts.out / FIGURES_DIR / f"{plan.name}.png"
            pt.plot_platoon(pair.path, figure, title=plan.name)
    return results


def write_table(
    plans: list[TrajectoryPlan],
    results: list[TrajectoryResult],
    opts: PaperTableOptions,
    timings: dict[str, float],
    wall: float,
) -> PaperTable:
    """Write ``table2.csv``, ``table2.md`` and ``paper_table.json`` into ``opts.out``."""
    out = opts.out
    table = table_rows(results)
    table.to_csv(out / TABLE_CSV, index=False, float_format="%.4f")
    title = "with the lane-change model" if opts.lane_changes else "without lane changes"
    reused = len(plans) - len(timings)
    lines = [
        f"# Table II in i24sim ({title})",
        "",
        f"{len(results)} leader trajectories; scenario `{base_scenario_path(opts)}`; "
        + pt.tse_summary([r.tse for r in results])
        + f" (--tse {opts.tse})"
        + (f" with `{' '.join(opts.overrides)}`" if opts.overrides else "")
        + f"; fuel model {opts.fuel_model}.",
        "",
        pt.markdown(table),
        f"This call ran {len(timings)} of the {len(plans)} pairs"
        + (f" ({reused} reused from an earlier call)" if reused else "")
        + f" in {wall:.0f} s of wall time on {opts.workers} worker(s).",
    ]
    (out / TABLE_MD).write_text("\n".join(lines) + "\n")
    (out / RECORD).write_text(json.dumps(_record(plans, opts, timings, wall), indent=1) + "\n")
    return PaperTable(table, out / TABLE_MD, wall)


def _record(
    plans: list[TrajectoryPlan], opts: PaperTableOptions, timings: dict[str, float], wall: float
) -> dict[str, object]:
    """``paper_table.json``: the command, the selection, the TSE of each run, the timings."""
    return {
        "command_line": opts.command_line,
        "scenario": str(base_scenario_path(opts)),
        "lane_changes": opts.lane_changes,
        "tse": opts.tse,
        "workers": opts.workers,
        "wall_s": round(wall, 1),
        "pair_wall_s": {k: round(v, 1) for k, v in timings.items()},
        "trajectories": [
            {"name": p.name, "leader": p.scenario.platoon.leader, **p.osc.__dict__,
             **_tse_record(p.scenario, p.tse), **_runs_record(pair_runs(p, opts))}
            for p in plans
        ],
    }  # fmt: skip


def _runs_record(runs: PairRuns) -> dict[str, str]:
    """The run folders of a trajectory's pair, for ``paper_table.json``."""
    return {"baseline_run": str(runs.baseline), "controlled_run": str(runs.controlled)}


def _tse_record(scenario: Scenario, source: str) -> dict[str, object]:
    """The TSE a trajectory's runs used, for ``paper_table.json``."""
    k = scenario.tse
    record: dict[str, object] = {"tse": source, "tse_feed": k.feed}
    if k.feed == "files":
        record.update(tse_segments_file=k.segments_file, tse_speeds_file=k.speeds_file,
                      tse_segment_positions=k.segment_positions,
                      tse_confidence_file=k.confidence_file,
                      tse_min_confidence=k.min_confidence)  # fmt: skip
    if k.feed == "run":
        record["tse_run"] = k.run
    return record


def make_paper_tables(
    planned: list[tuple[PaperTableOptions, list[TrajectoryPlan]]], fail_dir: Path
) -> list[PaperTable]:
    """Run the simulations of planned tables together (:func:`run_tables`), then write each."""
    timings, wall = run_tables(planned, fail_dir)
    return [write_table(plans, score_pairs(plans, opts), opts, walls, wall)
            for (opts, plans), walls in zip(planned, timings, strict=True)]  # fmt: skip


def make_paper_table(opts: PaperTableOptions) -> PaperTable:
    """Plan, run (or reuse), score and write one table (see the module doc)."""
    plans = plan_trajectories(opts)
    return make_paper_tables([(opts, plans)], opts.out / FAILURES_DIR)[0]
