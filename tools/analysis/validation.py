"""Validation of a network run against the real I-24 westbound corridor: the measured values.

Each row of the table is one published or measured fact of I-24 westbound in the AM peak (an
:class:`Anchor`: the accepted band, the congestion levels it applies to, the source), the
simulated value computed from the run's files, and a verdict: ``pass``, ``FAIL``, ``info`` (no
band, or a band for another congestion level) or ``n/a`` (not measurable in this run). The
per-vehicle rows compare simulated probe drives (human through-vehicles sampled like the real
drives, :func:`.drives.probe_drives`) with the 50 real westbound drives of the same car on the
same stretch, computed the same way (:mod:`.drives`). :mod:`i24sim.tools.report.validation_report`
renders the tables. Sources and definitions: ``docs/validation.md``.
"""

from __future__ import annotations

import functools
import math
import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from i24sim.coupling.execution.run_folder import (
    FCD,
    JOB,
    MAINLINE,
    RUN_KINDS,
    SCENARIO,
    SUMMARY,
    VEHICLES,
    PairFolder,
    RunFolder,
)
from i24sim.scenarios.schema import Scenario

from .corridor import corridor_speeds
from .drives import (
    Drive,
    DriveComparison,
    compare_drives,
    drive_stats,
    ks_distance,
    load_real_drives,
    probe_drives,
)
from .results import json_number
from .runs import ReportError, scenario_of
from .stats import cell_columns, mean_ci
from .traffic import BREAKDOWN_SPEED_MS, WINDOW_S, TrafficMetrics, traffic_frame, traffic_metrics
from .wave_events import (
    FRONT_MS,
    MOTION_SUMMARY,
    MPH,
    TAIL_HYSTERESIS_MPH,
    WaveStatistics,
    load_motion_waves,
    wave_events,
    wave_statistics,
)
from .waves import fcd_wave_metrics

#: Where the real westbound drives are looked for when no folder is given: ``$I24SIM_SHARED``
#: or ``../shared`` next to the repository (a development checkout; users pass ``--real``).
REAL_DRIVES_SUBDIR = Path("data") / "i24_westbound"
#: Where the real I-24 MOTION wave events are looked for (same root as the drives).
MOTION_WAVES_SUBDIR = Path("reference") / "i24_motion_waves"
#: Simulated probe drives per run, as many as there are real drives (50).
PROBES = 50
#: Congestion levels of the scenarios (``demand.level``) that are congested AM peaks.
CONGESTED = ("moderate", "heavy")
#: 5-min entry windows with fewer through-vehicles, or with one still on the stretch at the
#: end of the run, are left out of the worst window's mean.
MIN_WINDOW_VEHICLES = 10


@dataclass(frozen=True)
class Anchor:
    """A fact of the real corridor to compare a run with.

    Attributes:
        key: the metric's key in :func:`measure`'s values.
        label: what the row says.
        unit: the value's unit.
        band: accepted ``(low, high)`` (``None``: reported, no verdict).
        levels: the congestion levels the band applies to (others get ``info``).
        source: where the fact comes from (short; full references in docs/validation.md).
        digits: decimals shown.
    """

    key: str
    label: str
    unit: str
    band: tuple[float, float] | None
    levels: tuple[str, ...]
    source: str
    digits: int = 1


def _within(value: float, share: float = 0.25) -> tuple[float, float]:
    """The band ``value`` +- ``share`` (the issue's +-25 % around a real median)."""
    return (round(value * (1 - share), 1), round(value * (1 + share), 1))


#: The corridor's facts (I-24 westbound, AM peak). Bands are the issue's accepted ranges around
#: the published values; see docs/validation.md for each source and definition.
ANCHORS: tuple[Anchor, ...] = (
    Anchor("wave_speed_kmh", "wave (front) speed, upstream", "km/h", (14.0, 24.0), CONGESTED,
           "I-24 MOTION: 18-21 km/h (Ji et al. 2024); textbook ~15 km/h"),
    Anchor("front_interval_s", "median time between 15-mph fronts, per vehicle (MM 58.75-62.6)",
           "s", _within(MOTION_SUMMARY["between_fronts_s"]["median"]), CONGESTED,
           "I-24 MOTION 2022-11-22, lanes 1-4: 86 s (IQR 45-151) (Ji et al. 2024)"),
    Anchor("below_15mph_s", "median time below 15 mph per encounter (MM 58.75-62.6)", "s",
           _within(MOTION_SUMMARY["below_s"]["median"]), CONGESTED,
           "I-24 MOTION 2022-11-22, lanes 1-4: 30 s (IQR 14-61) (Ji et al. 2024)"),
    Anchor("slow_waves_per_4mi", "sub-15-mph waves per vehicle per 4 mi (vehicles in the queue)",
           "1", (2.0, 7.0), CONGESTED, "I-24 MOTION trajectories: about 4"),
    Anchor("slow_minimum_kmh", "speed minima in waves (median)", "km/h", (0.0, 10.0),
           ("heavy",), "I-24 MOTION, heavy days: below 10 km/h"),
    Anchor("peak_between_kmh", "speed peaks between waves (median)", "km/h", (25.0, 50.0),
           ("heavy",), "I-24 MOTION, heavy days: 25-50 km/h"),
    Anchor("bottleneck_km", "congestion first appears this far upstream of the end", "km",
           (0.0, 1.0), CONGESTED, "TDOT radar: bottleneck downstream of the stretch (MM 55.6)"),
    Anchor("corridor_queue_kmh", "bottleneck corridor: queue speed at MM 56.0-56.8", "km/h",
           (32.2, 48.3), CONGESTED,
           "TDOT radar: 20-30 mph at MM 56.0-56.7, ~06:00-09:00 (bottleneck runs only)"),
    Anchor("congested_end_min", "congested period at the downstream end", "min", (150.0, 180.0),
           (), "TDOT radar: 20-30 mph at MM 56.0-56.7, ~06:00-09:00 (a 1-h run cannot show it)",
           0),
    Anchor("travel_time_free_min", "travel time, fastest 10 % (free flow: light)", "min",
           (6.0, 8.0), ("light",), "~7 min over ~13 km ending near MM 57 (INRIX, I-24 MOTION)"),
    Anchor("travel_time_congested_min", "travel time, worst 5-min entry window (mean)", "min",
           (10.0, 27.0), CONGESTED, "10-27 min congested over the same ~13 km"),
    Anchor("pre_breakdown_vphpl", "pre-breakdown flow at the downstream end", "veh/h/lane",
           (1400.0, 1800.0), CONGESTED, "I-24 detectors: about 1,600 veh/h/lane", 0),
    Anchor("discharge_vphpl", "queue discharge flow at the downstream end", "veh/h/lane",
           (1500.0, 1730.0), CONGESTED, "I-24 detectors: 1,500-1,730 veh/h/lane", 0),
    Anchor("probe_travel_time_min", "probe drives: median travel time (real drives: see cell)",
           "min", None, (), "50 real westbound drives (same car, same stretch)", 2),
    Anchor("ks_speed", "probe drives vs real: KS distance of 1-Hz speeds", "1", None, (),
           "50 real westbound drives; the real drives' own halves in the cell", 3),
    Anchor("ks_accel", "probe drives vs real: KS distance of 1-Hz accelerations", "1", None, (),
           "50 real westbound drives; the real drives' own halves in the cell", 3),
    Anchor("spectral_peak_s", "probe drives: spectral peak of speed (median)", "s", None, (),
           "50 real westbound drives", 0),
)  # fmt: skip


@dataclass
class Row:
    """One row of a validation table: an anchor, the simulated value, its verdict."""

    anchor: Anchor
    value: float
    verdict: str
    real: float = math.nan  # the real drives' value of a per-vehicle row (NaN: none)
    note: str = ""

    def as_dict(self) -> dict:
        """JSON-able."""
        a = self.anchor
        return {
            "key": a.key,
            "label": a.label,
            "unit": a.unit,
            "band": list(a.band) if a.band else None,
            "value": json_number(self.value),
            "real": json_number(self.real),
            "verdict": self.verdict,
            "source": a.source,
            "note": self.note,
        }


@dataclass
class Validation:
    """A run's validation table and the comparison of its probe drives with the real ones."""

    level: str
    rows: list[Row]
    traffic: TrafficMetrics
    comparison: DriveComparison | None = None
    probes: list[Drive] = field(default_factory=list)
    waves: dict[float, WaveStatistics] = field(default_factory=dict)  # by tail threshold [mph]
    waves_real: WaveStatistics | None = None

    @property
    def failed(self) -> list[Row]:
        """Rows out of their band."""
        return [r for r in self.rows if r.verdict == "FAIL"]

    def values(self) -> dict[str, float | None]:
        """The simulated value of every anchor by key, and the real drives' as ``real_<key>``."""
        out = {r.anchor.key: json_number(r.value) for r in self.rows}
        out.update({f"real_{r.anchor.key}": json_number(r.real) for r in self.rows
                    if np.isfinite(r.real)})  # fmt: skip
        return out

    def as_dict(self) -> dict:
        """JSON-able."""
        return {
            "level": self.level,
            "rows": [r.as_dict() for r in self.rows],
            "passed": sum(r.verdict == "pass" for r in self.rows),
            "failed": len(self.failed),
            "drives": self.comparison.to_dict() if self.comparison is not None else None,
            "waves": {f"tail_{mph:g}mph": w.summary() for mph, w in self.waves.items()},
            "waves_real": self.waves_real.summary() if self.waves_real is not None else None,
        }


def shared_folder(subdir: Path) -> Path | None:
    """``subdir`` of ``$I24SIM_SHARED`` or of ``../shared`` next to the repository, if present."""
    shared = os.environ.get("I24SIM_SHARED")
    root = Path(shared) if shared else Path(__file__).resolve().parents[2].parent / "shared"
    folder = root / subdir
    return folder if folder.is_dir() else None


def default_real_drives() -> Path | None:
    """The shared real westbound drives of a development checkout, if present."""
    return shared_folder(REAL_DRIVES_SUBDIR)


@functools.lru_cache(maxsize=2)
def cached_real_drives(folder: Path) -> list[Drive]:
    """:func:`load_real_drives`, read once per process (a batch worker validates many runs)."""
    return load_real_drives(folder)


@functools.lru_cache(maxsize=2)
def motion_wave_statistics(folder: Path | None = None) -> WaveStatistics | None:
    """The real I-24 MOTION events' :func:`wave_statistics` (read once per process).

    ``folder``: the events' folder (default the shared one; ``None`` when there is none).
    """
    folder = folder or shared_folder(MOTION_WAVES_SUBDIR)
    return wave_statistics(load_motion_waves(folder)) if folder is not None else None


def verdict(anchor: Anchor, value: float, level: str) -> str:
    """``pass`` / ``FAIL`` inside / outside the band, ``info`` or ``n/a``."""
    if anchor.band is None or level not in anchor.levels:
        return "info" if np.isfinite(value) else "n/a"
    if not np.isfinite(value):
        return "n/a"
    low, high = anchor.band
    return "pass" if low <= value <= high else "FAIL"


def measure(
    frame: pd.DataFrame,
    traffic: TrafficMetrics,
    length_m: float,
    horizon_s: float,
    warmup_s: float,
) -> dict[str, float]:
    """The simulated values of the anchors that need only the run itself (no real drives).

    Args:
        frame: the run's normalised mainline FCD (:func:`traffic_frame`).
        traffic: its traffic metrics.
        length_m: mainline length [m].
        horizon_s: simulated time [s].
        warmup_s: end of the warm-up [s].
    """
    waves = fcd_wave_metrics(frame, length_m, horizon_s, warmup_s)
    windows = traffic.travel_times
    whole = (windows["vehicles"] >= MIN_WINDOW_VEHICLES) & (windows["censored"] == 0)
    busy = windows.loc[whole, "mean_s"]
    end = traffic.throughput
    window_min = WINDOW_S / 60.0
    return {
        "wave_speed_kmh": -waves.wave_speed_kmh,
        "bottleneck_km": traffic.first_slow_km,
        "congested_end_min": float((end["mean_speed_ms"] < BREAKDOWN_SPEED_MS).sum()) * window_min,
        "travel_time_free_min": traffic.travel_time_p10_s / 60.0,
        "travel_time_congested_min": float(busy.max()) / 60.0 if len(busy) else math.nan,
        "pre_breakdown_vphpl": traffic.pre_breakdown_vphpl,
        "discharge_vphpl": traffic.discharge_vphpl,
    }


def _wave_values(
    waves: dict[float, WaveStatistics],
    motion: WaveStatistics | None,
    real_values: dict[str, float],
    notes: dict[str, str],
) -> dict[str, float]:
    """The per-vehicle wave rows' values (tails at 15 mph), the real medians and the notes.

    Each row's note has the quartiles, the median with a hysteresis (tails at 20 mph) and,
    with the real events, the KS distance of the two distributions.
    """
    plain = waves[0.0]
    for key, what in (("front_interval_s", "between_fronts_s"), ("below_15mph_s", "below_s")):
        real_values[key] = MOTION_SUMMARY[what]["median"]
        sample = getattr(plain, what)
        if not sample.size:
            notes[key] = "no fronts"
            continue
        q25, q75 = np.quantile(sample, (0.25, 0.75))
        parts = [f"IQR {q25:.0f}-{q75:.0f}"]
        parts += [f"tails at {15 + mph:g} mph: {np.median(getattr(w, what)):.0f}"
                  for mph, w in waves.items() if mph and getattr(w, what).size]  # fmt: skip
        if motion is not None and getattr(motion, what).size:
            parts.append(f"KS {ks_distance(sample, getattr(motion, what)):.2f}")
        notes[key] = "; ".join(parts)
    return {
        "front_interval_s": plain.median_between_fronts_s,
        "below_15mph_s": plain.median_below_s,
    }


def _probe_values(probes: list[Drive]) -> dict[str, float]:
    """Per-vehicle anchors over the probes that met the queue (a speed below 15 mph)."""
    stats = [drive_stats(d) for d in probes]
    queued = [s for s in stats if s.slow_waves > 0]
    minima = [m for s in queued for m in s.minima_ms]
    peaks = [p for s in queued for p in s.peaks_ms]
    return {
        "slow_waves_per_4mi": float(np.mean([s.slow_waves_per_4mi for s in queued]))
        if queued
        else math.nan,
        "slow_minimum_kmh": float(np.median(minima)) * 3.6 if minima else math.nan,
        "peak_between_kmh": float(np.median(peaks)) * 3.6 if peaks else math.nan,
        "queued_probes": float(len(queued)),
    }


def validate_run(
    folder: Path,
    warmup_s: float,
    level: str,
    real: list[Drive] | None = None,
    probes: int = PROBES,
    av_ids: list[str] | None = None,
    frame: pd.DataFrame | None = None,
    motion: WaveStatistics | None = None,
) -> Validation:
    """The validation table of one run folder (a human-driven baseline, usually).

    Args:
        folder: the run folder.
        warmup_s: the scenario's warm-up [s]; vehicles entering before it are left out.
        level: the scenario's ``demand.level`` (selects which bands apply).
        real: the real drives (``None``: the per-vehicle comparison rows are ``n/a``).
        probes: simulated probe drives sampled.
        av_ids: the AVs of the neighbour metric (default: the run's own; for a human-driven
            run, pass the mixed-autonomy run's, so the same vehicles are measured).
        frame: the run's :func:`traffic_frame`, when the caller has read it already.
        motion: the real I-24 MOTION events' statistics (``None``: no KS distances).
    """
    run = RunFolder(folder)
    frame = traffic_frame(run.path) if frame is None else frame
    length = float(run.json(MAINLINE)["length_m"])
    horizon = float(run.summary()["simulated_s"])
    if av_ids is None:
        av_ids = frame.loc[(frame["type"] == "av").to_numpy(), "id"].unique().tolist()
    traffic = traffic_metrics(
        frame, length_m=length, warmup_s=warmup_s, horizon_s=horizon, av_ids=av_ids
    )
    values = measure(frame, traffic, length, horizon, warmup_s)
    sims = probe_drives(frame, warmup_s=warmup_s, count=probes)
    values.update(_probe_values(sims))
    comparison = compare_drives(sims, real) if real and sims else None
    real_values: dict[str, float] = {}
    notes: dict[str, str] = {}
    waves = {mph: wave_statistics(wave_events(frame, warmup_s=warmup_s,
                                              tail_ms=FRONT_MS + mph * MPH))
             for mph in TAIL_HYSTERESIS_MPH}  # fmt: skip
    values.update(_wave_values(waves, motion, real_values, notes))
    corridor = corridor_speeds(run.path, warmup_s)
    values["corridor_queue_kmh"] = corridor.radar_speed_ms * 3.6
    if corridor.first_breakdown is not None:
        edge, start = corridor.first_breakdown
        notes["corridor_queue_kmh"] = f"first breakdown: {edge} at {start / 60:.0f} min"
    if comparison is not None:
        s, r = comparison.sim, comparison.real
        values["probe_travel_time_min"] = _nan(s.get("median_travel_time_s")) / 60.0
        real_values["probe_travel_time_min"] = _nan(r.get("median_travel_time_s")) / 60.0
        values["ks_speed"] = comparison.ks_speed
        real_values["ks_speed"] = comparison.ks_speed_real_halves
        values["ks_accel"] = comparison.ks_accel
        real_values["ks_accel"] = comparison.ks_accel_real_halves
        values["spectral_peak_s"] = _nan(s.get("spectral_peak_s_median"))
        real_values["spectral_peak_s"] = _nan(r.get("spectral_peak_s_median"))
        real_values["slow_waves_per_4mi"] = _nan(r.get("slow_waves_per_4mi"))
    notes["slow_waves_per_4mi"] = f"{int(values['queued_probes'])} of {len(sims)} probes queued"
    rows = []
    for anchor in ANCHORS:
        value = float(values.get(anchor.key, math.nan))
        rows.append(
            Row(
                anchor,
                value,
                verdict(anchor, value, level),
                real_values.get(anchor.key, math.nan),
                notes.get(anchor.key, ""),
            )  # fmt: skip
        )
    return Validation(level, rows, traffic, comparison, sims, waves, motion)


@dataclass(frozen=True)
class FolderValidation:
    """The validation of the runs of a pair folder (or of one run folder).

    Attributes:
        scenario: the runs' scenario.
        results: each run's validation, by run kind (a single run: by its folder's name).
        real: the real drives compared with (None: none found).
    """

    scenario: Scenario
    results: Mapping[str, Validation]
    real: list[Drive] | None

    @property
    def reference(self) -> Validation:
        """The run whose probe drives are shown against the real ones (the human-driven one)."""
        return self.results.get("baseline") or next(iter(self.results.values()))

    def to_dict(self) -> dict:
        """``validation.json``: each run's :meth:`Validation.as_dict`."""
        return {k: v.as_dict() for k, v in self.results.items()}


def _folders_to_validate(run_dir: Path, kinds: tuple[str, ...]) -> dict[str, Path]:
    """The complete runs of a pair folder by kind, or a single run folder by its name."""
    pair = PairFolder(run_dir)
    if pair.has(SCENARIO):
        folders = {k: pair.run(k).path for k in kinds if pair.run(k).has(SUMMARY)}
    elif RunFolder(run_dir).has(SUMMARY):
        if not RunFolder(run_dir).has(JOB):
            raise ReportError(f"{run_dir}: a single run needs its job.json (or pass a pair folder)")
        folders = {run_dir.name: run_dir}
    else:
        raise ReportError(f"{run_dir}: not a run folder of `i24sim run` (no {SCENARIO})")
    if not folders:
        raise ReportError(f"{run_dir}: no complete run to validate")
    for path in folders.values():
        if not RunFolder(path).has(FCD):
            raise ReportError(f"{path}: no {FCD} (outputs.fcd = false?): nothing to validate")
    return folders


def validate_folder(
    run_dir: Path,
    real_dir: Path | None = None,
    *,
    kinds: tuple[str, ...] = RUN_KINDS,
    frames: Mapping[str, pd.DataFrame] | None = None,
) -> FolderValidation:
    """Validate the runs of a pair folder (or one run folder) (:func:`validate_run` each).

    The human-driven run's neighbour metric measures the mixed-autonomy run's AVs (the same
    vehicles); the wave rows' KS distances use the shared I-24 MOTION events when present
    (:func:`motion_wave_statistics`). ``real_dir``: the real drives' folder (default
    :func:`default_real_drives`);
    ``frames``: the runs' :func:`~.traffic.traffic_frame` by kind, when the caller has read them.

    Raises:
        ReportError: not a run folder, no complete run, or a run without FCD (one line).
    """
    run_dir = Path(run_dir)
    folders = _folders_to_validate(run_dir, kinds)
    scenario = scenario_of(run_dir)
    warmup, level = scenario.simulation.warmup_s, scenario.demand.level
    real_dir = real_dir or default_real_drives()
    real = load_real_drives(real_dir) if real_dir is not None else None
    av_ids = None
    if "controlled" in folders:
        vehicles = RunFolder(folders["controlled"]).table(VEHICLES, ["id", "av"])
        av_ids = vehicles.loc[vehicles["av"], "id"].tolist()
    frames = frames or {}
    motion = motion_wave_statistics()
    results = {k: validate_run(p, warmup, level, real, av_ids=av_ids, frame=frames.get(k),
                               motion=motion)
               for k, p in folders.items()}  # fmt: skip
    return FolderValidation(scenario, results, real)


def _nan(value: float | None) -> float:
    return math.nan if value is None else float(value)


# ---- a batch: the validation values over seeds --------------------------------------------------
def summarize_batch(table: pd.DataFrame) -> pd.DataFrame:
    """Per cell of a batch and run kind: every anchor's mean, 95 % half-width, seeds in band.

    ``table``: a batch's results table (``validation_<key>`` columns, written by the batch's
    scoring). The verdict is the mean's, at the cell's congestion level (``level`` column).
    """
    cols = cell_columns(table)
    groups = table.groupby(cols, sort=False, dropna=False) if cols else [((), table)]
    rows = []
    for key, group in groups:
        key = key if isinstance(key, tuple) else (key,)
        done = group[group["status"] == "done"]
        level = str(done["level"].iloc[0]) if "level" in done and len(done) else ""
        for kind, prefix in (("human-driven", "baseline_"), ("mixed autonomy", "")):
            for a in ANCHORS:
                col = f"{prefix}validation_{a.key}"
                values = done[col].to_numpy(float) if col in done else np.array([])
                mean, half, n = mean_ci(values)
                finite = values[np.isfinite(values)]
                inside = int(((finite >= a.band[0]) & (finite <= a.band[1])).sum()) if a.band else 0
                real_col = f"{prefix}validation_real_{a.key}"
                real = float(done[real_col].mean()) if real_col in done and len(done) else np.nan
                rows.append({**dict(zip(cols, key, strict=True)), "level": level, "run": kind,
                             "key": a.key, "mean": mean, "ci95": half, "seeds": n,
                             "seeds_in_band": inside, "verdict": verdict(a, mean, level),
                             "real": real})  # fmt: skip
    return pd.DataFrame(rows)
