"""Traffic metrics of a network run from its FCD: travel time, delay, throughput, queue, speed.

One network run (one SUMO simulation) is measured on the freeway mainline from its FCD (one row
per vehicle and FCD period). :func:`traffic_frame` reads a run folder's ``fcd.parquet`` into a
normalised frame of the mainline rows, :func:`traffic_metrics` computes a
:class:`TrafficMetrics` from such a frame and :func:`run_traffic` does both for a run folder.

Conventions:

* **Time window.** Everything is measured over ``[warmup_s, horizon_s)``; a row at time ``t``
  counts when ``warmup_s <= t < horizon_s`` and stands for one FCD period ``dt`` (the median
  step between the FCD's distinct times).
* **Crossings.** A vehicle crosses ``X`` between two consecutive rows of its own with
  ``x_i < X <= x_{i+1}``; the crossing time and speed are interpolated linearly between them.
  Only a vehicle's first crossing of ``X`` counts. A hole in a vehicle's rows (a teleport) is
  interpolated across like any other pair of rows.
* **Through vehicles** cross ``x_range[0]`` at or after warm-up and then ``x_range[1]``.
  Vehicles still on the stretch at the horizon, vehicles joining it from an on-ramp downstream
  of ``x_range[0]`` and vehicles leaving it by an off-ramp are not through vehicles. Entry
  windows closer to the horizon than the travel time therefore hold only the vehicles fast
  enough to leave in time (their ``censored`` count says how many are missing); the scalar
  statistics leave out the entries of the last :data:`TRAVEL_TIME_MARGIN_S`.
* **Queue.** A cell of the 100 m x 1 min grid is slow when its mean speed is below
  :data:`QUEUE_SPEED_MS` (15 mph). The downstream queue is the slow cells reached from the
  downstream end of the mainline going upstream without a gap of more than
  :data:`QUEUE_GAP_M` of other cells (inside stop-and-go the traffic between two waves moves
  faster than 15 mph for a few hundred metres); its head is the most upstream of them, its
  extent measured from there to the downstream end. A slow spot farther upstream (a merge
  breakdown) is not part of it; ``any_head_x_m`` is the most upstream slow cell anywhere.
* **Windows** (5 min by default) start at ``warmup_s``; the last one ends at ``horizon_s`` and
  may be shorter (flows are per hour of its actual length).
* **Lanes.** SUMO lane ids are ``<edge>_<index>``, index 0 the rightmost lane. Internal
  junction lanes (edge ids starting with ``:``) are on the mainline coordinate but have no
  mainline lane index: they are left out of the lane count at the end and of the neighbour
  metric (a vehicle is on one for about one FCD period).

Everything is vectorised (``np.bincount`` reductions over integer codes, one sort with a
packed 64-bit key for the neighbours); a run of ~5 million rows takes a few seconds.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow.parquet as pq

from i24sim.coupling.execution.run_folder import FCD, MAINLINE, RunFolder
from i24sim.sumo_net.coordinate import x_from_offsets

from .energy import FuelModel, fuel_rate, grams_to_gallons, mpg
from .metrics import NEIGHBOUR_M, Stretch, frame_metrics
from .results import json_number
from .time_split import Exits, TimeSplit, time_split
from .time_split import Rows as SplitRows

__all__ = [
    "BREAKDOWN_SPEED_MS",
    "FREE_SPEED_MS",
    "QUEUE_SPEED_MS",
    "STRETCH_X",
    "WINDOW_S",
    "TrafficMetrics",
    "run_traffic",
    "traffic_frame",
    "traffic_metrics",
]

#: The stretch the 50 real westbound drives of ``../shared/data/i24_westbound`` cover, on the
#: mainline coordinate [m]: the medians of their first and last GPS points projected onto the
#: network's centreline and mile-marker scale (spread across drives: a few metres), about
#: MM 65.6 to MM 57.5. Travel times and the simulated probe drives use it.
STRETCH_X = (759.0, 13852.0)
#: Queue threshold of the I-24 literature: 15 mph [m/s].
QUEUE_SPEED_MS = 15 * 0.44704
#: Posted speed limit of I-24 on this stretch, 70 mph [m/s]: the free-flow speed of the delay
#: (HCM: delay = travel time minus travel time at free-flow speed).
FREE_SPEED_MS = 70 * 0.44704
#: Length of the flow and travel-time windows [s]: the 5-min aggregation of HCM / PeMS.
WINDOW_S = 300.0
#: Vehicles entering the stretch in the last 20 min of a run are left out of the travel-time
#: statistics [s]: the corridor's congested trips take up to ~27 min (docs/validation.md).
TRAVEL_TIME_MARGIN_S = 1200.0
#: A 5-min window at the downstream end is broken down below this mean speed [m/s] (the
#: congested threshold of ``tools/analysis/waves.py``, ~34 mph).
BREAKDOWN_SPEED_MS = 15.0

QUEUE_DX_M = 100.0  # [m] queue grid cell length (this module's definition)
QUEUE_DT_S = 60.0  # [s] queue grid cell duration: one queue value per minute
QUEUE_MIN_ROWS = 3  # FCD rows a queue cell needs (this module's definition)
#: Largest gap of faster cells inside the downstream queue [m]: stop-and-go waves 80-95 s apart
#: travelling at 18-21 km/h are 400-550 m apart (docs/validation.md); 1 km keeps a queue whole
#: when one wave's gap is missed at the 1-min resolution (this module's definition).
QUEUE_GAP_M = 1000.0
STD_DX_M = 100.0  # [m] cell length of the space-time speed std (as tools/analysis/waves.py)
STD_DT_S = 10.0  # [s] cell duration of the space-time speed std (as tools/analysis/waves.py)
STD_MIN_VEHICLE_S = 60.0  # [s] rows a vehicle needs on the stretch for its own speed std

#: Columns of the normalised frame, in order.
FRAME_COLUMNS = ("time", "id", "type", "speed", "acceleration", "lane", "x")
#: SUMO's fcd.parquet column of each normalised column (``x`` comes from lane and pos).
_SUMO_COLUMNS = {
    "time": "timestep_time",
    "id": "vehicle_id",
    "type": "vehicle_type",
    "speed": "vehicle_speed",
    "acceleration": "vehicle_acceleration",
    "lane": "vehicle_lane",
    "pos": "vehicle_pos",
}
_STRING_COLUMNS = ("vehicle_id", "vehicle_type", "vehicle_lane")
_NEIGHBOUR_KEYS = ("ahead_mpg", "behind_mpg", "behind_vs_ahead_pct", "samples")


@dataclass(frozen=True)
class TrafficMetrics:
    """Traffic metrics of one network run (see the module docstring for the conventions).

    Attributes:
        through_vehicles: vehicles entering ``x_range`` at or after warm-up and leaving it,
            entering before the last :data:`TRAVEL_TIME_MARGIN_S` of the run (at most half of
            the measured time): the travel-time statistics are over these, so that a vehicle
            entering late counts only when even a congested trip would end before the
            horizon (otherwise only the fast ones would be counted).
        travel_time_mean_s: mean travel time over ``x_range`` of the through vehicles [s].
        travel_time_median_s: median travel time [s].
        travel_time_p95_s: 95th percentile travel time [s].
        travel_time_p10_s: 10th percentile travel time [s].
        travel_time_censored: vehicles of that entry period still on the stretch at the
            horizon (left out of the statistics; should be 0).
        travel_times: per entry window: ``window_start_s`` [s], ``vehicles``, ``mean_s``,
            ``median_s``, ``p95_s`` [s] (NaN for an empty window), ``censored`` (entered in
            the window, still on the stretch at the horizon: the window's statistics are
            biased low when > 0).
        vht_h: vehicle-hours travelled on the mainline [h].
        vkt_km: vehicle-kilometres travelled on the mainline (speed x dt) [km].
        delay_h: sum of ``dt * max(0, 1 - v / free_speed)`` [h].
        delay_per_km_s: ``delay_h * 3600 / vkt_km`` [s/km].
        throughput_vph: vehicles crossing ``x_range[1]`` per hour of ``[warmup, horizon)``
            [veh/h].
        throughput: per window: ``window_start_s`` [s], ``vehicles``, ``vph`` [veh/h],
            ``vphpl`` [veh/h/lane], ``mean_speed_ms`` (interpolated crossing speeds) [m/s].
        through_lanes: lanes of the stretch's narrowest cross-section (the edge with the fewest
            lanes among those with rows on ``x_range``; internal junction lanes left out): the
            per-lane flows divide by it, so an auxiliary or deceleration lane at the measuring
            point, which carries little through traffic, does not dilute them.
        breakdown_s: start of the first window whose crossing vehicles' mean speed is below
            :data:`BREAKDOWN_SPEED_MS` [s] (NaN: none).
        pre_breakdown_vphpl: highest window flow before ``breakdown_s`` (every window without
            a breakdown; NaN if the first window breaks down) [veh/h/lane].
        discharge_vphpl: mean flow of the windows at or after ``breakdown_s`` whose mean speed
            is below :data:`BREAKDOWN_SPEED_MS` (NaN: no breakdown) [veh/h/lane].
        queue: per minute after warm-up: ``time_s`` (minute start) [s], ``head_x_m`` (lower
            edge of the downstream queue's most upstream slow cell: mean speed below
            :data:`QUEUE_SPEED_MS`, at least 3 rows; NaN: no downstream queue) [m],
            ``extent_m`` (``length_m - head_x_m``, 0 without a queue) [m], ``any_head_x_m``
            (the most upstream slow cell anywhere; NaN: none) [m].
        queue_max_extent_m: largest ``extent_m`` [m].
        queue_minutes: minutes with a downstream queue.
        first_slow_km: where congestion first appears: distance upstream of the downstream
            end of the most downstream slow cell in the first minute with one [km] (NaN: none).
        speed_std_spacetime_ms: standard deviation of the 100 m x 10 s cell mean speeds on
            ``x_range`` (cells with data) [m/s].
        speed_std_vehicle_ms: mean over vehicles with at least 60 s of rows on ``x_range`` of
            each one's speed standard deviation [m/s].
        neighbours: the field test's AV metric: ``ahead_mpg`` and ``behind_mpg`` (pooled MPG of
            the non-AV rows within :data:`NEIGHBOUR_M` ahead of / behind an AV sample in its
            lane), ``behind_vs_ahead_pct`` (``100 (behind / ahead - 1)``) and ``samples`` (AV
            rows measured). A vehicle near two AVs counts once per AV sample.
        extra: the values of the metric registry's own functions by key
            (:func:`.metrics.frame_metrics`, e.g. ``stops_per_vehicle``).
        time_split: where the travel time goes (:mod:`.time_split`: N-curves of the
            mainline, the delay in / upstream of the downstream queue, vehicle-hours by
            region, exit headways at ``x_range[1]``).
    """

    through_vehicles: int
    travel_time_mean_s: float
    travel_time_median_s: float
    travel_time_p95_s: float
    travel_time_p10_s: float
    travel_time_censored: int
    travel_times: pd.DataFrame = field(repr=False)
    vht_h: float
    vkt_km: float
    delay_h: float
    delay_per_km_s: float
    throughput_vph: float
    throughput: pd.DataFrame = field(repr=False)
    through_lanes: int
    breakdown_s: float
    pre_breakdown_vphpl: float
    discharge_vphpl: float
    queue: pd.DataFrame = field(repr=False)
    queue_max_extent_m: float
    queue_minutes: int
    first_slow_km: float
    speed_std_spacetime_ms: float
    speed_std_vehicle_ms: float
    neighbours: dict
    extra: dict = field(default_factory=dict)
    time_split: TimeSplit | None = field(default=None, repr=False)

    def to_dict(self) -> dict:
        """JSON-able scalars: fields, ``neighbour_*``, ``extra``, ``time_split`` (NaN: None)."""
        out: dict = {}
        for name, value in self.__dict__.items():
            if isinstance(value, pd.DataFrame):
                continue
            if name == "time_split":
                out.update(value.to_dict() if value is not None else {})
            elif name in ("neighbours", "extra"):
                prefix = "neighbour_" if name == "neighbours" else ""
                for key, item in value.items():
                    out[f"{prefix}{key}"] = json_number(item)
            else:
                out[name] = json_number(value)
        return out

    def tables(self) -> dict[str, pd.DataFrame]:
        """The per-window and per-minute tables: ``travel_times``, ``throughput``, ``queue``."""
        return {
            "travel_times": self.travel_times,
            "throughput": self.throughput,
            "queue": self.queue,
        }


# ---- reading --------------------------------------------------------------------------------
def traffic_frame(folder: Path) -> pd.DataFrame:
    """Read a run folder's fcd.parquet into the normalised frame (mainline rows only).

    Columns: ``time`` [s], ``id``, ``type``, ``speed`` [m/s], ``acceleration`` [m/s^2],
    ``lane`` (SUMO lane id), ``x`` (mainline coordinate) [m]; strings are categorical (``id``
    categories sorted), rows sorted by id then time. Rows without a vehicle (empty timesteps)
    and rows off the mainline (ramps, the boundary edge) are dropped.

    Raises:
        ValueError: the file lacks one of the SUMO columns it needs.
    """
    run = RunFolder(folder)
    mainline = run.json(MAINLINE)
    path = run.file(FCD)
    names = set(pq.read_schema(path).names)
    missing = [c for c in _SUMO_COLUMNS.values() if c not in names]
    if missing:
        raise ValueError(f"{path}: missing column(s) {', '.join(missing)}")
    # Strings read dictionary-encoded: pandas categoricals without 5 million Python strings.
    raw = pq.read_table(
        path, columns=list(_SUMO_COLUMNS.values()), read_dictionary=list(_STRING_COLUMNS)
    ).to_pandas()
    cats = {c: raw[c].astype("category").cat for c in _STRING_COLUMNS}
    lane_names = cats["vehicle_lane"].categories.to_numpy(object)
    # x of every distinct lane's start, then one offset lookup per row (code -1: no lane).
    lane_x = x_from_offsets(mainline["offsets"], lane_names, np.zeros(len(lane_names)))
    x = np.append(lane_x, np.nan)[cats["vehicle_lane"].codes.to_numpy()]
    x += raw["vehicle_pos"].to_numpy(float)
    keep = np.flatnonzero(np.isfinite(x) & (cats["vehicle_id"].codes.to_numpy() >= 0))
    time = raw["timestep_time"].to_numpy(float)[keep]
    # Sorted vehicle categories; rows by id, then time (stable: SUMO writes rows in time order).
    id_names = cats["vehicle_id"].categories
    rank = np.argsort(np.argsort(id_names.to_numpy(object).astype(str)))
    id_codes = rank[cats["vehicle_id"].codes.to_numpy()[keep]]
    if np.all(np.diff(time) >= 0):
        order = np.argsort(id_codes, kind="stable")
    else:
        order = np.lexsort((time, id_codes))
    rows = keep[order]

    def categorical(column: str, codes: np.ndarray | None = None) -> pd.Categorical:
        """One string column of the kept rows, unused categories dropped."""
        c = cats[column]
        if codes is None:
            codes = c.codes.to_numpy()[rows]
            names = c.categories
        else:
            names = pd.Index(np.sort(c.categories.to_numpy(object).astype(str)))
        return pd.Categorical.from_codes(codes, categories=names).remove_unused_categories()

    return pd.DataFrame(
        {
            "time": time[order],
            "id": categorical("vehicle_id", id_codes[order]),
            "type": categorical("vehicle_type"),
            "speed": raw["vehicle_speed"].to_numpy(float)[rows],
            "acceleration": raw["vehicle_acceleration"].to_numpy(float)[rows],
            "lane": categorical("vehicle_lane"),
            "x": x[rows],
        }
    )


def run_traffic(
    folder: Path,
    *,
    warmup_s: float,
    av_ids: Iterable[str] | None = None,
    x_range: tuple[float, float] = STRETCH_X,
) -> TrafficMetrics:
    """:func:`traffic_frame` + :func:`traffic_metrics` of a run folder.

    ``length_m`` comes from mainline.json, ``horizon_s`` from summary.json's ``simulated_s``
    (without it: the FCD's last time plus one FCD period). ``av_ids`` defaults to the ids with
    a row of type ``av``.

    Args:
        folder: the run's folder.
        warmup_s: end of the warm-up [s].
        av_ids: ids of the AVs of the neighbour metric (for a baseline: the mixed-autonomy
            run's AV ids).
        x_range: stretch of travel times, throughput and speed variability [m].
    """
    run = RunFolder(folder)
    frame = traffic_frame(run.path)
    length_m = float(run.json(MAINLINE)["length_m"])
    horizon = None
    if run.complete:
        horizon = run.summary().get("simulated_s")
    if horizon is None:
        if frame.empty:
            raise ValueError(f"{run.path}: the FCD has no mainline rows")
        horizon = float(frame["time"].max()) + _fcd_period(frame["time"].to_numpy(float))
    if av_ids is None:
        types = frame["type"]
        av_ids = frame["id"][(types == "av").to_numpy()].unique().tolist()
    return traffic_metrics(
        frame,
        length_m=length_m,
        warmup_s=warmup_s,
        horizon_s=float(horizon),
        x_range=x_range,
        av_ids=av_ids,
    )


# ---- metrics --------------------------------------------------------------------------------
def traffic_metrics(
    frame: pd.DataFrame,
    *,
    length_m: float,
    warmup_s: float,
    horizon_s: float,
    x_range: tuple[float, float] = STRETCH_X,
    free_speed_ms: float = FREE_SPEED_MS,
    window_s: float = WINDOW_S,
    av_ids: Iterable[str] | None = None,
    fuel: str | FuelModel = "paper",
) -> TrafficMetrics:
    """Traffic metrics of a normalised mainline frame (see :func:`traffic_frame`).

    Args:
        frame: mainline FCD rows with columns ``time`` [s], ``id``, ``speed`` [m/s], ``x``
            [m], and ``lane``, ``acceleration`` [m/s^2] for the lanes and the neighbours.
        length_m: mainline length [m].
        warmup_s: start of the measurement [s].
        horizon_s: end of the measurement (the simulated time) [s].
        x_range: stretch of travel times, throughput and speed variability [m].
        free_speed_ms: free-flow speed of the delay [m/s].
        window_s: window length of the travel-time and flow tables [s].
        av_ids: AV ids of the neighbour metric; ``None`` or none in the frame: NaN and 0.
        fuel: fuel model of the neighbour MPG (``"paper"``, ``"authors"`` or a model).

    Raises:
        ValueError: empty frame, missing column, or an argument out of range.
    """
    _check_arguments(frame, length_m, warmup_s, horizon_s, x_range, free_speed_ms, window_s)
    x0, x1 = (float(v) for v in x_range)
    frame = _sorted(frame)
    t = frame["time"].to_numpy(float)
    v = frame["speed"].to_numpy(float)
    x = frame["x"].to_numpy(float)
    vid = pd.Categorical(frame["id"]).codes.astype(np.int64)
    dt = _fcd_period(t)
    lanes = _Lanes(frame["lane"]) if "lane" in frame.columns else None
    measured = (t >= warmup_s) & (t < horizon_s)

    starts, lengths = _windows(warmup_s, horizon_s, window_s)
    entry = _crossings(vid, t, x, v, x0)
    leave = _crossings(vid, t, x, v, x1)
    last = np.r_[vid[1:] != vid[:-1], True]  # each vehicle's last row (rows by id, time)
    on_at_end = last & (t >= horizon_s - 1.5 * dt) & (x >= x0) & (x <= x1)
    travel = _travel(entry, leave, vid[on_at_end], warmup_s, horizon_s, starts, window_s)
    on_stretch = measured & (x >= x0) & (x <= x1)
    through = lanes.narrowest(on_stretch) if lanes is not None else 0
    flow = _throughput(leave, through, warmup_s, horizon_s, starts, lengths, window_s)
    grid = _queue_grid(t, x, v, length_m, warmup_s, horizon_s)
    is_av = _is_av(frame, av_ids)
    split = time_split(
        _split_rows(grid, vid, t, x, v, dt),
        _exits(leave, lanes, is_av, flow["throughput"], warmup_s, window_s),
        length_m=length_m, warmup_s=warmup_s, horizon_s=horizon_s, free_speed_ms=free_speed_ms,
    )  # fmt: skip

    vm = v[measured]
    vkt_km = float(vm.sum() * dt / 1000.0)
    delay_h = float(np.maximum(0.0, 1.0 - vm / free_speed_ms).sum() * dt / 3600.0)
    return TrafficMetrics(
        **travel,
        vht_h=float(vm.size * dt / 3600.0),
        vkt_km=vkt_km,
        delay_h=delay_h,
        delay_per_km_s=delay_h * 3600.0 / vkt_km if vkt_km > 0 else float("nan"),
        **flow,
        **_queue(grid, length_m),
        speed_std_spacetime_ms=_spacetime_std(
            t[on_stretch], x[on_stretch], v[on_stretch], warmup_s, x0
        ),
        speed_std_vehicle_ms=_vehicle_std(vid[on_stretch], v[on_stretch], dt),
        neighbours=_neighbours(frame, measured, lanes, dt, length_m, av_ids, fuel),
        extra=frame_metrics(
            Stretch(vid[on_stretch], t[on_stretch], x[on_stretch], v[on_stretch], dt)
        ),
        time_split=split,
    )


def _is_av(frame: pd.DataFrame, av_ids: Iterable[str] | None) -> np.ndarray:
    """Per vehicle code of the (sorted) frame: the vehicle is one of ``av_ids``."""
    names = pd.Categorical(frame["id"]).categories.astype(str)
    return np.asarray(names.isin([str(a) for a in av_ids or ()]), dtype=bool)


def _split_rows(
    grid: _QueueGrid, vid: np.ndarray, t: np.ndarray, x: np.ndarray, v: np.ndarray, dt: float
) -> SplitRows:
    """The rows of :func:`.time_split.time_split` with their queue-grid region."""
    queue = grid.in_queue()
    measured = grid.cell >= 0
    slow = np.zeros(t.size, dtype=bool)
    cell_speed = np.full(t.size, np.nan)
    slow[measured] = grid.slow.ravel()[grid.cell[measured]]
    cell_speed[measured] = grid.mean.ravel()[grid.cell[measured]]
    return SplitRows(vid, t, x, v, queue, slow & ~queue, cell_speed, dt)


def _exits(
    leave: _Crossings,
    lanes: _Lanes | None,
    is_av: np.ndarray,
    throughput: pd.DataFrame,
    warmup: float,
    width: float,
) -> Exits:
    """The crossings of the downstream end with their lane, class and discharge window.

    The lane (from the left) is the row's after the crossing, or before it when that one is
    on an internal junction lane.
    """
    if lanes is None:
        lane = np.zeros(leave.row.size, dtype=np.int64)
    else:
        left = lanes.left()
        lane = np.where(left[leave.row + 1] >= 0, left[leave.row + 1], left[leave.row])
    n = len(throughput)
    window = np.clip(_window_index(leave.time, warmup, width, n), 0, n - 1)
    discharge = _discharge_windows(throughput)[window] & (leave.time >= warmup)
    return Exits(leave.time, lane, is_av[leave.vehicle], discharge)


def _check_arguments(
    frame: pd.DataFrame,
    length_m: float,
    warmup_s: float,
    horizon_s: float,
    x_range: tuple[float, float],
    free_speed_ms: float,
    window_s: float,
) -> None:
    """Raise ValueError for an empty frame, a missing column or an argument out of range."""
    if len(frame) == 0:
        raise ValueError("traffic_metrics: the FCD frame has no rows (no vehicle on the mainline)")
    missing = [c for c in ("time", "id", "speed", "x") if c not in frame.columns]
    if missing:
        raise ValueError(f"traffic_metrics: frame lacks column(s) {', '.join(missing)}")
    x0, x1 = (float(v) for v in x_range)
    if not (length_m > 0 and 0.0 <= x0 < x1 <= length_m):
        raise ValueError(
            f"x_range = ({x0:g}, {x1:g}) m (allowed: 0 <= x_range[0] < "
            f"x_range[1] <= length_m = {length_m:g} m)"
        )
    if not horizon_s > warmup_s:
        raise ValueError(f"horizon_s = {horizon_s:g} s (allowed: > warmup_s = {warmup_s:g} s)")
    if not window_s > 0:
        raise ValueError(f"window_s = {window_s:g} s (allowed: > 0)")
    if not free_speed_ms > 0:
        raise ValueError(f"free_speed_ms = {free_speed_ms:g} m/s (allowed: > 0)")


def _sorted(frame: pd.DataFrame) -> pd.DataFrame:
    """The frame sorted by id then time (unchanged when it already is)."""
    codes = pd.Categorical(frame["id"]).codes.astype(np.int64)
    t = frame["time"].to_numpy(float)
    dc, dtime = np.diff(codes), np.diff(t)
    if np.all((dc > 0) | ((dc == 0) & (dtime > 0))):
        return frame
    return frame.iloc[np.lexsort((t, codes))].reset_index(drop=True)


def _fcd_period(t: np.ndarray) -> float:
    """FCD period [s]: median step between the distinct times (1 s for a single time)."""
    times = np.sort(pd.unique(t))
    return float(np.median(np.diff(times))) if times.size > 1 else 1.0


def _windows(start: float, end: float, width: float) -> tuple[np.ndarray, np.ndarray]:
    """Starts and lengths [s] of the windows tiling ``[start, end)``; the last may be short."""
    n = max(1, math.ceil((end - start) / width - 1e-9))
    starts = start + width * np.arange(n)
    return starts, np.minimum(width, end - starts)


def _window_index(t: np.ndarray, start: float, width: float, n: int) -> np.ndarray:
    """Window of each time [s] in ``[start, start + n width)`` (clipped to the last)."""
    return np.minimum(((t - start) // width).astype(np.int64), n - 1)


@dataclass(frozen=True)
class _Crossings:
    """First crossing of a location per vehicle: vehicle codes, row before, time, speed."""

    vehicle: np.ndarray
    row: np.ndarray  # row just before the crossing (the row after is row + 1)
    time: np.ndarray  # [s]
    speed: np.ndarray  # [m/s]


def _crossings(
    vid: np.ndarray, t: np.ndarray, x: np.ndarray, v: np.ndarray, at: float
) -> _Crossings:
    """Each vehicle's first crossing of ``at`` [m] (``x_i < at <= x_{i+1}``), interpolated."""
    hit = (vid[1:] == vid[:-1]) & (x[:-1] < at) & (x[1:] >= at)
    rows = np.flatnonzero(hit)
    vehicle, first = np.unique(vid[rows], return_index=True)
    rows = rows[first]
    share = (at - x[rows]) / (x[rows + 1] - x[rows])
    time = t[rows] + share * (t[rows + 1] - t[rows])
    speed = v[rows] + share * (v[rows + 1] - v[rows])
    return _Crossings(vehicle, rows, time, speed)


def _travel(
    entry: _Crossings,
    leave: _Crossings,
    still: np.ndarray,
    warmup: float,
    horizon: float,
    starts: np.ndarray,
    width: float,
) -> dict:
    """Travel-time fields of :class:`TrafficMetrics` from the crossings of both ends.

    ``still``: codes of the vehicles on the stretch at the horizon (censored travel times).
    """
    common, i_in, i_out = np.intersect1d(entry.vehicle, leave.vehicle, return_indices=True)
    t_in, t_out = entry.time[i_in], leave.time[i_out]
    ok = (t_in >= warmup) & (t_in < horizon) & (t_out > t_in)
    t_in, tt = t_in[ok], (t_out - t_in)[ok]
    cut = horizon - min(TRAVEL_TIME_MARGIN_S, 0.5 * (horizon - warmup))
    open_in = entry.time[np.isin(entry.vehicle, still) & ~np.isin(entry.vehicle, leave.vehicle)]
    open_in = open_in[(open_in >= warmup) & (open_in < horizon)]
    early = tt[t_in < cut]
    nan = float("nan")
    if early.size:
        mean, median = float(early.mean()), float(np.median(early))
        p95, p10 = (float(p) for p in np.percentile(early, [95, 10]))
    else:
        mean = median = p95 = p10 = nan
    table = pd.DataFrame({"window": _window_index(t_in, warmup, width, len(starts)), "tt": tt})
    stats = table.groupby("window")["tt"].agg(
        vehicles="size", mean_s="mean", median_s="median", p95_s=lambda s: s.quantile(0.95)
    )
    stats = stats.reindex(np.arange(len(starts)))
    censored = np.bincount(_window_index(open_in, warmup, width, len(starts)),
                           minlength=len(starts))  # fmt: skip
    per_window = pd.DataFrame(
        {
            "window_start_s": starts,
            "vehicles": stats["vehicles"].fillna(0).to_numpy(np.int64),
            "mean_s": stats["mean_s"].to_numpy(float),
            "median_s": stats["median_s"].to_numpy(float),
            "p95_s": stats["p95_s"].to_numpy(float),
            "censored": censored.astype(np.int64),
        }
    )
    return {
        "through_vehicles": int(early.size),
        "travel_time_mean_s": mean,
        "travel_time_median_s": median,
        "travel_time_p95_s": p95,
        "travel_time_p10_s": p10,
        "travel_time_censored": int((open_in < cut).sum()),
        "travel_times": per_window,
    }


def _throughput(
    leave: _Crossings,
    n_lanes: int,
    warmup: float,
    horizon: float,
    starts: np.ndarray,
    lengths: np.ndarray,
    width: float,
) -> dict:
    """Throughput and breakdown fields of :class:`TrafficMetrics` at the downstream end."""
    ok = (leave.time >= warmup) & (leave.time < horizon)
    t_out, v_out = leave.time[ok], leave.speed[ok]
    k = _window_index(t_out, warmup, width, len(starts))
    count = np.bincount(k, minlength=len(starts))
    with np.errstate(invalid="ignore", divide="ignore"):
        speed = np.bincount(k, v_out, minlength=len(starts)) / count
    vph = count * 3600.0 / lengths
    vphpl = vph / n_lanes if n_lanes else np.full(len(starts), np.nan)
    table = pd.DataFrame(
        {
            "window_start_s": starts,
            "vehicles": count.astype(np.int64),
            "vph": vph,
            "vphpl": vphpl,
            "mean_speed_ms": speed,
        }
    )
    slow = np.flatnonzero(_discharge_windows(table))
    nan = float("nan")
    if slow.size:
        breakdown = float(starts[slow[0]])
        before = vphpl[: slow[0]]
        pre = float(before.max()) if before.size else nan
        discharge = float(vphpl[slow].mean())
    else:
        breakdown, discharge = nan, nan
        pre = float(np.nanmax(vphpl)) if np.isfinite(vphpl).any() else nan
    return {
        "throughput_vph": float(t_out.size * 3600.0 / (horizon - warmup)),
        "throughput": table,
        "through_lanes": n_lanes,
        "breakdown_s": breakdown,
        "pre_breakdown_vphpl": pre,
        "discharge_vphpl": discharge,
    }


@dataclass(frozen=True)
class _QueueGrid:
    """The 100 m x 1 min grid of the queue after warm-up.

    ``slow``: slow cells (mean speed below :data:`QUEUE_SPEED_MS`, at least
    :data:`QUEUE_MIN_ROWS` rows), ``mean``: cell mean speeds [m/s] (NaN: no row), ``head``:
    the downstream queue's head cell per minute (NaN: none), ``cell``: flat cell index of every
    row (-1: outside ``[warmup, horizon)``).
    """

    minutes: np.ndarray  # [s] minute starts
    slow: np.ndarray  # (minutes, cells) bool
    mean: np.ndarray  # (minutes, cells) [m/s]
    head: np.ndarray  # (minutes,) cell index, NaN: no downstream queue
    cell: np.ndarray  # (rows,) flat index minute * cells + cell, -1: not measured

    def in_queue(self) -> np.ndarray:
        """Every row is in the downstream queue (its cell at or downstream of the head)."""
        nx = self.slow.shape[1]
        ok = self.cell >= 0
        head = np.append(self.head, np.nan)[np.where(ok, self.cell // nx, -1)]
        with np.errstate(invalid="ignore"):
            return ok & (self.cell % nx >= head)


def _discharge_windows(throughput: pd.DataFrame) -> np.ndarray:
    """Windows of the queue discharge: vehicles left, mean speed below the breakdown's."""
    with np.errstate(invalid="ignore"):
        speed = throughput["mean_speed_ms"].to_numpy(float)
        return (throughput["vehicles"].to_numpy() > 0) & (speed < BREAKDOWN_SPEED_MS)


def _queue_grid(
    t: np.ndarray, x: np.ndarray, v: np.ndarray, length: float, warmup: float, horizon: float
) -> _QueueGrid:
    """The queue grid of the rows (see :class:`_QueueGrid`)."""
    minutes, _ = _windows(warmup, horizon, QUEUE_DT_S)
    nx, nt = max(1, math.ceil(length / QUEUE_DX_M)), len(minutes)
    m = (t >= warmup) & (t < horizon)
    ix = np.clip((x[m] // QUEUE_DX_M).astype(np.int64), 0, nx - 1)
    flat = _window_index(t[m], warmup, QUEUE_DT_S, nt) * nx + ix
    rows = np.bincount(flat, minlength=nx * nt).reshape(nt, nx)
    total = np.bincount(flat, v[m], minlength=nx * nt).reshape(nt, nx)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = total / rows
        slow = (rows >= QUEUE_MIN_ROWS) & (mean < QUEUE_SPEED_MS)
    head = np.array([_downstream_head(row) for row in slow])
    cell = np.full(t.size, -1, dtype=np.int64)
    cell[m] = flat
    return _QueueGrid(minutes, slow, mean, head, cell)


def _queue(grid: _QueueGrid, length: float) -> dict:
    """Queue fields of :class:`TrafficMetrics` from the per-minute 100 m x 60 s speed grid."""
    queued, minutes = grid.slow, grid.minutes
    has = queued.any(axis=1)
    any_head = np.where(has, np.argmax(queued, axis=1) * QUEUE_DX_M, np.nan)
    head = grid.head * QUEUE_DX_M
    extent = np.where(np.isfinite(head), length - head, 0.0)
    first = np.flatnonzero(has)
    first_slow = (
        (length - (np.flatnonzero(queued[first[0]])[-1] + 1) * QUEUE_DX_M) / 1000.0
        if first.size
        else float("nan")
    )
    table = pd.DataFrame(
        {"time_s": minutes, "head_x_m": head, "extent_m": extent, "any_head_x_m": any_head}
    )
    return {
        "queue": table,
        "queue_max_extent_m": float(extent.max()) if extent.size else 0.0,
        "queue_minutes": int(np.isfinite(head).sum()),
        "first_slow_km": max(0.0, float(first_slow)) if first.size else float("nan"),
    }


def _downstream_head(slow: np.ndarray) -> float:
    """Cell index of the downstream queue's head in one minute's row of slow cells (NaN: none).

    The queue starts within :data:`QUEUE_GAP_M` of the downstream end and continues upstream
    while the next slow cell is at most :data:`QUEUE_GAP_M` away.
    """
    cells = np.flatnonzero(slow)
    gap = int(round(QUEUE_GAP_M / QUEUE_DX_M))
    if not cells.size or len(slow) - 1 - cells[-1] > gap:
        return float("nan")
    breaks = np.flatnonzero(np.diff(cells) > gap + 1)
    return float(cells[breaks[-1] + 1] if breaks.size else cells[0])


def _spacetime_std(t: np.ndarray, x: np.ndarray, v: np.ndarray, warmup: float, x0: float) -> float:
    """Standard deviation of the 100 m x 10 s cell mean speeds (cells with rows) [m/s]."""
    if not t.size:
        return float("nan")
    ix = ((x - x0) // STD_DX_M).astype(np.int64)
    it = ((t - warmup) // STD_DT_S).astype(np.int64)
    _, cell = np.unique(it * (ix.max() + 1) + ix, return_inverse=True)
    means = np.bincount(cell, v) / np.bincount(cell)
    return float(means.std())


def _vehicle_std(vid: np.ndarray, v: np.ndarray, dt: float) -> float:
    """Mean of the vehicles' own speed standard deviations (>= 60 s of rows) [m/s]."""
    if not vid.size:
        return float("nan")
    _, code = np.unique(vid, return_inverse=True)
    n = np.bincount(code)
    mean = np.bincount(code, v) / n
    var = np.bincount(code, (v - mean[code]) ** 2) / n
    long = n * dt >= STD_MIN_VEHICLE_S - 1e-9
    return float(np.sqrt(var[long]).mean()) if long.any() else float("nan")


class _Lanes:
    """SUMO lane ids of the rows split into edge and index, and the index counted from the left.

    ``n_lanes(edge)`` is 1 + the largest index observed on the edge, so the from-left index
    ``n_lanes - 1 - index`` matches lanes across edges with auxiliary lanes added on the right.
    Internal junction lanes (``:...``) get index -1.
    """

    def __init__(self, lane: pd.Series) -> None:
        cat = pd.Categorical(lane)
        self.codes = cat.codes.astype(np.int64)
        names = np.asarray(cat.categories, dtype=object).astype(str)
        parts = [name.rsplit("_", 1) for name in names]
        edges = np.array([p[0] for p in parts], dtype=object)
        index = np.array(
            [int(p[1]) if len(p) == 2 and p[1].isdigit() else -1 for p in parts], dtype=np.int64
        )
        internal = np.array([name.startswith(":") for name in names], dtype=bool)
        index[internal] = -1
        used = np.bincount(self.codes[self.codes >= 0], minlength=len(names)) > 0
        top = pd.Series(np.where(used, index, -1)).groupby(edges).transform("max").to_numpy()
        self.width_by_code = np.where(index >= 0, top + 1, 0)  # lanes of each lane's edge
        self.index_by_code = np.append(index, -1)  # code -1 (no lane) -> -1
        self.left_by_code = np.append(np.where(index >= 0, top - index, -1), -1)

    def narrowest(self, rows: np.ndarray) -> int:
        """Lanes of the narrowest edge among the rows selected by the mask ``rows`` (0: none)."""
        codes = np.unique(self.codes[rows])
        widths = self.width_by_code[codes[codes >= 0]]
        widths = widths[widths > 0]
        return int(widths.min()) if widths.size else 0

    def left(self) -> np.ndarray:
        """Lane index counted from the left of every row (-1: internal lane or none)."""
        return self.left_by_code[self.codes]


def _neighbours(
    frame: pd.DataFrame,
    measured: np.ndarray,
    lanes: _Lanes | None,
    dt: float,
    length: float,
    av_ids: Iterable[str] | None,
    fuel: str | FuelModel,
) -> dict:
    """Pooled MPG of the non-AV rows behind / ahead of every AV sample in its lane.

    The rows are keyed by ``(FCD time, lane from the left)`` and x in millimetres packed into
    one int64; the non-AV keys are sorted once and every AV sample finds the bounds of its
    behind (``x_av - 350 <= x < x_av``) and ahead (``x_av < x <= x_av + 350``) ranges with
    ``np.searchsorted``; distance and fuel come from prefix sums over the sorted rows.
    """
    nan = float("nan")
    empty = {"ahead_mpg": nan, "behind_mpg": nan, "behind_vs_ahead_pct": nan, "samples": 0}
    ids = set() if av_ids is None else {str(a) for a in av_ids}
    if not ids or lanes is None:
        return empty
    cat = pd.Categorical(frame["id"])
    is_av = np.asarray(cat.categories.astype(str).isin(list(ids)), dtype=bool)[cat.codes]
    left = lanes.left()
    use = measured & (left >= 0)
    av = use & is_av
    if not av.any():
        return empty
    other = use & ~is_av
    step = pd.factorize(frame["time"].to_numpy(float), sort=True)[0].astype(np.int64)
    n_left = int(left.max()) + 1
    reach = int(round(NEIGHBOUR_M * 1000))  # [mm]
    span = int(math.ceil(length * 1000)) + 2 * reach + 1  # [mm] key room of one (step, lane)
    x = np.clip(frame["x"].to_numpy(float), 0.0, length)
    xmm = np.rint(x * 1000).astype(np.int64) + reach
    key = (step * n_left + left) * span + xmm

    o = np.flatnonzero(other)
    order = np.argsort(key[o], kind="stable")
    o = o[order]
    k_other = key[o]
    speed = frame["speed"].to_numpy(float)[o]
    accel = frame["acceleration"].to_numpy(float)[o]
    dist = np.concatenate([[0.0], np.cumsum(speed * dt)])  # [m]
    grams = np.concatenate([[0.0], np.cumsum(fuel_rate(speed, accel, fuel) * dt)])  # [g]

    k_av = key[av]
    b_lo = np.searchsorted(k_other, k_av - reach, side="left")
    b_hi = np.searchsorted(k_other, k_av, side="left")
    a_lo = np.searchsorted(k_other, k_av, side="right")
    a_hi = np.searchsorted(k_other, k_av + reach, side="right")
    behind = float(
        mpg((dist[b_hi] - dist[b_lo]).sum(), grams_to_gallons((grams[b_hi] - grams[b_lo]).sum()))
    )
    ahead = float(
        mpg((dist[a_hi] - dist[a_lo]).sum(), grams_to_gallons((grams[a_hi] - grams[a_lo]).sum()))
    )
    return {
        "ahead_mpg": ahead,
        "behind_mpg": behind,
        "behind_vs_ahead_pct": 100.0 * (behind / ahead - 1.0) if ahead > 0 else nan,
        "samples": int(k_av.size),
    }
