"""Per-vehicle stop-and-go statistics, computed one way for simulated and real trajectories.

A vehicle *meets a wave front* when its 1-Hz speed falls below 15 mph (6.71 m/s) and leaves
the wave (its *tail*) when the speed rises back above the tail threshold: 15 mph too by
default, as the I-24 MOTION wave-analysis tool does (Ji et al. 2024, arXiv:2409.00326), or
higher for a hysteresis (e.g. 20 mph), whose effect docs/validation.md reports. Per vehicle:
its fronts, the times between successive fronts, the time from each front to its tail, and
fronts per km driven. :func:`wave_events` finds the events in a run's normalised FCD frame
(:func:`~.traffic.traffic_frame`) inside a window of the mainline, by default the I-24 MOTION
testbed section the real events come from (:data:`MOTION_X`); :func:`load_motion_waves` reads
the real events (``../shared/reference/i24_motion_waves``, one file per lane); both give a
:class:`WaveEvents`, and :func:`wave_statistics` turns either into the same
:class:`WaveStatistics` (distributions, not only medians). The data are never copied into the
repository: the loader takes the folder's path.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from .results import json_number

MPH = 0.44704  # [m/s] per mph (international mile, 3,600 s)
FRONT_MS = 15 * MPH  # [m/s] 15 mph: the wave-analysis tool's threshold (Ji et al. 2024)
"""A wave front: the speed falls below this [m/s]."""
TAIL_HYSTERESIS_MPH = (0.0, 5.0)  # [mph] tails at 15 mph (the default) and at 20 mph
"""Tail thresholds above :data:`FRONT_MS` whose statistics are reported [mph]."""
MOTION_MM = (62.6, 58.75)  # [mi] I-24 MOTION events: WB MM 58.75-62.6 (the events' README)
"""Mile markers of the window the real events were measured in (upstream, downstream) [mi]."""
#: :data:`MOTION_MM` on the committed network's mainline coordinate [m] (``x_of_mm`` of
#: :func:`~i24sim.sumo_net.coordinate.default_coordinate`; a test checks it).
MOTION_X = (5620.9, 11763.7)
#: The real events' summary (the README of ``i24_motion_waves``, recomputed by a test from
#: the events): medians and quartiles [s] over the four lanes.
MOTION_SUMMARY = {
    "between_fronts_s": {"median": 86.0, "q25": 45.0, "q75": 151.0, "p10": 26.0, "p90": 220.0},
    "below_s": {"median": 30.0, "q25": 14.0, "q75": 61.0},
    "fronts_per_vehicle": {"median": 4.0},
}
MOTION_LANE_FILES = tuple(f"lane_{k}.csv" for k in range(1, 5))
"""The real events' files, one per lane (a lane change splits a trajectory between them)."""
_MOTION_COLUMNS = ("time_front", "v_id_front", "time_tail")


@dataclass(frozen=True)
class WaveEvents:
    """The wave encounters of a set of trajectories.

    Attributes:
        table: one row per front: ``vehicle`` (str), ``time_front`` [s], ``time_tail`` [s]
            (NaN: the trajectory ends before the speed recovers), rows by vehicle then time.
        vehicles: trajectories looked at (with or without a front); 0 when unknown (real).
        distance_km: their distance driven inside the window [km] (NaN when unknown).
        tail_ms: the tail threshold the events were found with [m/s].
    """

    table: pd.DataFrame
    vehicles: int
    distance_km: float
    tail_ms: float = FRONT_MS


@dataclass(frozen=True)
class WaveStatistics:
    """Per-vehicle wave statistics of one :class:`WaveEvents`.

    Attributes:
        between_fronts_s: every interval between successive fronts of one vehicle [s].
        below_s: every encounter's time from front to tail (encounters with a tail) [s].
        fronts_per_vehicle: fronts of each vehicle that met at least one.
        fronts: fronts in all.
        vehicles: trajectories looked at (0: unknown).
        fronts_per_km: fronts per km driven in the window, all trajectories (NaN: unknown).
    """

    between_fronts_s: np.ndarray
    below_s: np.ndarray
    fronts_per_vehicle: np.ndarray
    fronts: int
    vehicles: int
    fronts_per_km: float

    @property
    def median_between_fronts_s(self) -> float:
        """Median time between successive fronts of one vehicle [s] (NaN: none)."""
        return _quantile(self.between_fronts_s, 0.5)

    @property
    def median_below_s(self) -> float:
        """Median time below 15 mph per encounter [s] (NaN: none)."""
        return _quantile(self.below_s, 0.5)

    def summary(self) -> dict:
        """JSON-able: quantiles of each distribution, counts and the rate per km."""
        return {
            "between_fronts_s": distribution(self.between_fronts_s),
            "below_s": distribution(self.below_s),
            "fronts_per_vehicle": distribution(self.fronts_per_vehicle),
            "fronts": self.fronts,
            "vehicles": self.vehicles,
            "vehicles_with_fronts": int(self.fronts_per_vehicle.size),
            "fronts_per_km": json_number(self.fronts_per_km),
        }


def _quantile(values: np.ndarray, q: float) -> float:
    return float(np.quantile(values, q)) if values.size else math.nan


def distribution(values: np.ndarray) -> dict:
    """``n``, median, quartiles and 10th / 90th percentiles of ``values`` (None: empty)."""
    qs = {"median": 0.5, "q25": 0.25, "q75": 0.75, "p10": 0.1, "p90": 0.9}
    return {"n": int(values.size)} | {k: json_number(_quantile(values, q)) for k, q in qs.items()}


def crossing_events(
    vehicle: np.ndarray, speed: np.ndarray, front_ms: float = FRONT_MS, tail_ms: float = FRONT_MS
) -> tuple[np.ndarray, np.ndarray]:
    """Row indices of the fronts and of their tails in speed samples grouped by vehicle.

    A front is a sample below ``front_ms`` [m/s] whose predecessor (same vehicle) is not; the
    encounter's tail is the first later sample above ``tail_ms`` [m/s] (``tail_ms >=
    front_ms``) whose predecessor is not. Between a front and its tail, further dips below
    ``front_ms`` belong to the same encounter (the hysteresis). A trajectory that starts below
    ``front_ms`` starts inside an encounter without a front (its first tail ends it).

    Args:
        vehicle: integer vehicle code of each sample; each vehicle's samples contiguous and
            in time order.
        speed: speed of each sample [m/s].
        front_ms: front threshold [m/s].
        tail_ms: tail threshold [m/s].

    Returns:
        ``(fronts, tails)``: row indices; ``tails[k]`` is ``-1`` when front ``k``'s
        trajectory ends before the speed recovers.
    """
    if tail_ms < front_ms:
        raise ValueError(f"tail threshold {tail_ms} m/s is below the front threshold {front_ms}")
    n = len(speed)
    if n == 0:
        return np.empty(0, int), np.empty(0, int)
    first = np.ones(n, bool)
    first[1:] = vehicle[1:] != vehicle[:-1]
    below = speed < front_ms
    above = speed > tail_ms
    prev_below = np.concatenate(([False], below[:-1]))
    prev_above = np.concatenate(([True], above[:-1]))
    # Candidate events; a trajectory's first sample is a virtual event giving its start state.
    down = below & ~prev_below & ~first
    up = above & ~prev_above & ~first
    at = np.flatnonzero(down | up | first)
    kind = np.where(first[at], np.where(below[at], 1, 0), np.where(down[at], 1, 0))  # 1: inside
    # Keep the first of each run of equal kinds within a vehicle: the state machine's changes.
    same = np.zeros(len(at), bool)
    same[1:] = (kind[1:] == kind[:-1]) & ~first[at[1:]]
    keep = ~same & ~first[at]
    events, kinds = at[keep], kind[keep]
    fronts = events[kinds == 1]
    # A front's tail: the next kept event if it is a tail of the same vehicle.
    tails = np.full(len(fronts), -1)
    pos = np.flatnonzero(kinds == 1)
    nxt = pos + 1
    ok = nxt < len(events)
    cand = np.full(len(pos), -1)
    cand[ok] = events[nxt[ok]]
    same_vehicle = ok.copy()
    same_vehicle[ok] = vehicle[cand[ok]] == vehicle[fronts[ok]]
    tails[same_vehicle] = cand[same_vehicle]
    return fronts, tails


def wave_events(
    frame: pd.DataFrame,
    window_x: tuple[float, float] | None = MOTION_X,
    warmup_s: float = 0.0,
    tail_ms: float = FRONT_MS,
    ids: list[str] | None = None,
) -> WaveEvents:
    """The wave encounters of the vehicles of a run's normalised FCD frame.

    Args:
        frame: :func:`~.traffic.traffic_frame` (rows by id then time, 1-Hz FCD).
        window_x: mainline window ``(x_lo, x_hi)`` [m] whose samples count (``None``: all);
            default the I-24 MOTION events' section.
        warmup_s: samples before this time are left out [s].
        tail_ms: tail threshold [m/s] (default :data:`FRONT_MS`: no hysteresis).
        ids: only these vehicles (default all).
    """
    keep = frame["time"].to_numpy(float) >= warmup_s
    x = frame["x"].to_numpy(float)
    if window_x is not None:
        keep &= (x >= window_x[0]) & (x <= window_x[1])
    if ids is not None:
        keep &= frame["id"].isin(ids).to_numpy()
    rows = frame.loc[keep, ["id", "time", "speed", "x"]]
    codes = pd.factorize(rows["id"], sort=False)[0] if len(rows) else np.empty(0, int)
    time = rows["time"].to_numpy(float)
    fronts, tails = crossing_events(codes, rows["speed"].to_numpy(float), FRONT_MS, tail_ms)
    tail_time = np.where(tails >= 0, time[np.maximum(tails, 0)], np.nan)
    table = pd.DataFrame({
        "vehicle": rows["id"].astype(str).to_numpy()[fronts],
        "time_front": time[fronts],
        "time_tail": tail_time,
    })  # fmt: skip
    # Distance in the window: each vehicle's x range there (the mainline is one way).
    xs = pd.Series(rows["x"].to_numpy(float)).groupby(codes)
    distance_km = float((xs.max() - xs.min()).sum()) / 1000.0 if len(rows) else 0.0
    return WaveEvents(table, int(codes.max()) + 1 if len(rows) else 0, distance_km, tail_ms)


def load_motion_waves(folder: Path) -> WaveEvents:
    """The real I-24 MOTION events: every lane file of ``folder``, vehicles named per lane.

    Rows of the files without a tail have an empty tail (NaN here); a vehicle is
    ``lane_N:v_id`` (the files number vehicles per lane).

    Raises:
        ValueError: a lane file is missing or lacks a column (one line, naming the file).
    """
    parts = []
    for name in MOTION_LANE_FILES:
        path = Path(folder) / name
        if not path.is_file():
            raise ValueError(f"{path}: missing (the I-24 MOTION wave events, one file per lane)")
        raw = pd.read_csv(path)
        missing = [c for c in _MOTION_COLUMNS if c not in raw]
        if missing:
            raise ValueError(f"{path}: missing column(s) {', '.join(missing)}")
        lane = name.removesuffix(".csv")
        parts.append(pd.DataFrame({
            "vehicle": lane + ":" + raw["v_id_front"].astype(int).astype(str),
            "time_front": raw["time_front"].astype(float),
            "time_tail": raw["time_tail"].astype(float),
        }))  # fmt: skip
    table = pd.concat(parts, ignore_index=True).sort_values(["vehicle", "time_front"])
    return WaveEvents(table.reset_index(drop=True), 0, math.nan)


def wave_statistics(events: WaveEvents) -> WaveStatistics:
    """Per-vehicle distributions of one set of events (simulated or real, the same way).

    Times between fronts are successive differences of one vehicle's front times; the time
    below 15 mph counts encounters with a tail.
    """
    t = events.table
    by = t.groupby("vehicle", sort=False)["time_front"]
    between = by.diff().dropna().to_numpy(float)
    below = (t["time_tail"] - t["time_front"]).dropna().to_numpy(float)
    per_vehicle = by.size().to_numpy(float)
    km = events.distance_km
    rate = len(t) / km if np.isfinite(km) and km > 0 else math.nan
    return WaveStatistics(between, below, per_vehicle, len(t), events.vehicles, rate)
