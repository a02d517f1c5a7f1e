"""Where the travel time goes: N-curves, the delay split, vehicle-hours by region, exit gaps.

Pure computation on a network run's mainline rows after the warm-up (the rows
:func:`.traffic.traffic_metrics` measures, which builds the :class:`Rows` and :class:`Exits`
from its own queue grid and crossings and stores the :class:`TimeSplit` in its
:class:`~.traffic.TrafficMetrics`). Definitions (also ``docs/congestion.md``):

* **N-curves** of the mainline ``[0, length]``: a vehicle *enters* at its first mainline row
  and *leaves* one FCD period after its last one. It entered at the upstream end (x = 0) when
  that row is within :data:`END_REACH_MS` x dt + :data:`END_MARGIN_M` of x = 0, otherwise
  from an on-ramp; it left at the downstream end when its last row is that close to
  ``length``, otherwise by an off-ramp (a vehicle with a row in the last FCD period is still
  on the mainline at the horizon). The
  entry curve counts both kinds of entries, the exit curve both kinds of exits, each kind also
  on its own; the exit curve is 0 at the warm-up and the entry curve starts at the vehicles on
  the mainline then, so the vertical distance between them is the number of vehicles on the
  mainline at every FCD time and the area between them is the vehicle-hours travelled
  (exactly, without holes in a vehicle's rows).
* **Delay** of a row: ``dt max(0, 1 - v / v_free)`` (the time it took minus the time at the
  free-flow speed over the same distance, ``v dt``, never negative; ``v_free`` the speed
  limit, as the traffic metrics' ``delay_h``), so a vehicle's delay is the sum over its rows
  and the parts below add up to ``delay_h``.
* **Regions** of the traffic metrics' 100 m x 1 min queue grid: ``queue`` (the downstream
  queue: from its head to the downstream end in that minute, the faster cells between its
  waves included, as its extent), ``congested`` (other slow cells: below 15 mph, at least 3
  rows), ``slowed`` (cell mean speed below :data:`SLOWED_MS`) and ``free``. Delay in the
  queue is time queued behind the downstream discharge; the rest is time lost upstream of it.
* **Exit headways**: at the downstream end of the traffic metrics' stretch (where throughput
  and discharge are measured), a vehicle's crossing time minus that of the previous vehicle
  crossing in the same lane (lanes counted from the left), by class (AVs, humans), over all
  exits after the warm-up and over the discharge windows (the 5-min windows of the queue
  discharge flow).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from .results import json_number

__all__ = [
    "END_MARGIN_M",
    "END_REACH_MS",
    "REGIONS",
    "SLOWED_MS",
    "Exits",
    "Rows",
    "TimeSplit",
    "time_split",
]

#: Upper bound of any vehicle's speed [m/s]: a first (last) mainline row within this speed x
#: one FCD period, plus :data:`END_MARGIN_M`, of the mainline's end has just passed it (the
#: fastest driver, 1.25 x 31.29 m/s = 39 m/s; the nearest ramp is 2.2 km from either end).
END_REACH_MS = 50.0
#: ... plus a car's length [m]: SUMO inserts a vehicle with its rear at the lane's start and
#: reports its front.
END_MARGIN_M = 10.0
#: Upper bound of "slowed" traffic [m/s]: about the HCM speed at capacity of a 70-mph basic
#: freeway segment, 2,400 pc/h/ln at 45 pc/mi/ln = 53.3 mph = 23.8 m/s (HCM 6th ed., Exhibit
#: 12-6), rounded to the 5-m/s bins of the fuel attribution: faster cells are free flow.
SLOWED_MS = 25.0
#: The space-time regions, in table order.
REGIONS = ("queue", "congested", "slowed", "free")
#: Classes of the exit headways.
CLASSES = ("av", "human")


@dataclass(frozen=True)
class Rows:
    """A run's mainline rows, sorted by vehicle then time, with their queue-grid cell.

    Attributes:
        vehicle: vehicle code of every row.
        time: FCD time [s].
        x: mainline coordinate [m].
        speed: speed [m/s].
        queue: the row's cell is in the downstream queue.
        slow: the row's cell is slow (below 15 mph, enough rows) but not in that queue.
        cell_speed: mean speed of the row's cell [m/s].
        dt: FCD period [s].
    """

    vehicle: np.ndarray
    time: np.ndarray
    x: np.ndarray
    speed: np.ndarray
    queue: np.ndarray
    slow: np.ndarray
    cell_speed: np.ndarray
    dt: float


@dataclass(frozen=True)
class Exits:
    """Crossings of the stretch's downstream end: time [s], lane from the left, AV, window.

    ``discharge``: the crossing is in a discharge window.
    """

    time: np.ndarray
    lane: np.ndarray
    av: np.ndarray
    discharge: np.ndarray


@dataclass(frozen=True)
class TimeSplit:
    """Where one run's travel time goes (see the module docstring for the definitions).

    Attributes:
        n_curves: per FCD time after the warm-up: ``time_s`` [s], ``entered`` and ``left``
            (the N-curves), ``entered_end`` / ``entered_ramp`` (entries since the warm-up at
            x = 0 / from on-ramps), ``left_end`` / ``left_ramp``, ``on_mainline``.
        vehicles: per vehicle with rows after the warm-up: ``vehicle`` (code), ``entry``
            (``end``, ``ramp``, ``before``: on the mainline at the warm-up), ``exit`` (``end``,
            ``ramp``, ``on``: at the horizon), ``time_s``, ``distance_m``,
            ``delay_queue_s``, ``delay_upstream_s`` [s].
        regions: per region (:data:`REGIONS`): ``vht_h`` and ``delay_h`` [h].
        headways: per exit crossing with a leader in its lane: ``time_s``, ``lane``, ``av``,
            ``discharge``, ``headway_s`` [s].
    """

    n_curves: pd.DataFrame = field(repr=False)
    vehicles: pd.DataFrame = field(repr=False)
    regions: pd.DataFrame
    headways: pd.DataFrame = field(repr=False)

    @property
    def delay_queue_h(self) -> float:
        """Delay inside the downstream queue [h]."""
        return float(self.regions.loc["queue", "delay_h"])

    @property
    def delay_upstream_h(self) -> float:
        """Delay upstream of / outside the downstream queue [h]."""
        return float(self.regions["delay_h"].drop("queue").sum())

    def headway_stats(self, discharge: bool = False) -> dict[str, dict[str, float]]:
        """Per class: ``exits``, ``median_s``, ``p25_s``, ``p75_s`` (discharge windows only)."""
        h = self.headways
        if discharge:
            h = h[h["discharge"]]
        out = {}
        for cls in CLASSES:
            s = h.loc[h["av"] == (cls == "av"), "headway_s"].to_numpy(float)
            q = np.percentile(s, [25, 50, 75]) if s.size else np.full(3, math.nan)
            out[cls] = {"exits": s.size, "median_s": q[1], "p25_s": q[0], "p75_s": q[2]}
        return out

    def av_headway_excess_pct(self) -> float:
        """The AVs' headway beyond the humans' mean, % of all headway time (discharge).

        Over the exits of the discharge windows: ``100 sum_AV (h - mean_human) / sum h``, the
        share of the discharge time the AVs' longer gaps take, about the discharge flow they
        cost (0 for AVs that keep the humans' headways; NaN: no AV or no human exit).
        """
        h = self.headways[self.headways["discharge"]]
        av, human = h.loc[h["av"], "headway_s"], h.loc[~h["av"], "headway_s"]
        if not (len(av) and len(human)):
            return math.nan
        return float(100.0 * (av - human.mean()).sum() / h["headway_s"].sum())

    def to_dict(self) -> dict:
        """The scalars of the metric registry (NaN: None)."""
        out = {"delay_queue_h": self.delay_queue_h, "delay_upstream_h": self.delay_upstream_h}
        out |= {f"vht_{r}_h": float(self.regions.loc[r, "vht_h"]) for r in REGIONS}
        stats = self.headway_stats(discharge=True)
        out |= {f"exit_headway_{c}_s": stats[c]["median_s"] for c in CLASSES}
        return {k: json_number(v) for k, v in out.items()}


def time_split(
    rows: Rows,
    exits: Exits,
    *,
    length_m: float,
    warmup_s: float,
    horizon_s: float,
    free_speed_ms: float,
) -> TimeSplit:
    """N-curves, per-vehicle delay split, regions and exit headways of one run's rows."""
    measured = (rows.time >= warmup_s) & (rows.time < horizon_s)
    return TimeSplit(
        n_curves=n_curves(rows, length_m, warmup_s, horizon_s),
        vehicles=_vehicle_delays(rows, measured, length_m, warmup_s, horizon_s, free_speed_ms),
        regions=_regions(rows, measured, free_speed_ms),
        headways=_headways(exits, warmup_s, horizon_s),
    )


def _ends(rows: Rows, length_m: float, horizon_s: float) -> pd.DataFrame:
    """Per vehicle: first / last row index, entry and exit kind, entry and exit time [s]."""
    v = rows.vehicle
    first = np.flatnonzero(np.r_[True, v[1:] != v[:-1]]) if v.size else np.zeros(0, int)
    last = np.r_[first[1:] - 1, v.size - 1] if v.size else np.zeros(0, int)
    reach = END_REACH_MS * rows.dt + END_MARGIN_M
    on = rows.time[last] >= horizon_s - 1.5 * rows.dt
    down = rows.x[last] > length_m - reach
    return pd.DataFrame(
        {
            "first": first,
            "last": last,
            "entry": np.where(rows.x[first] < reach, "end", "ramp"),
            "exit": np.where(on, "on", np.where(down, "end", "ramp")),
            "t_in": rows.time[first],
            "t_out": rows.time[last] + rows.dt,
        }
    )


def n_curves(rows: Rows, length_m: float, warmup_s: float, horizon_s: float) -> pd.DataFrame:
    """The N-curves of the mainline at every FCD time in ``[warmup_s, horizon_s)``."""
    ends = _ends(rows, length_m, horizon_s)
    grid = np.unique(rows.time[(rows.time >= warmup_s) & (rows.time < horizon_s)])
    eps = 1e-6 * rows.dt

    def count(times: np.ndarray, since: float = -math.inf) -> np.ndarray:
        """Events at or before each grid time (and at or after ``since``)."""
        times = np.sort(times[times >= since - eps])
        return np.searchsorted(times, grid + eps, side="right")

    gone = ends[ends["exit"] != "on"]
    t0 = grid[0] if grid.size else warmup_s
    left0 = count(gone["t_out"].to_numpy())[0] if grid.size else 0
    out = {"time_s": grid, "entered": count(ends["t_in"].to_numpy()) - left0,
           "left": count(gone["t_out"].to_numpy()) - left0}  # fmt: skip
    for kind in ("end", "ramp"):
        out[f"entered_{kind}"] = count(ends.loc[ends["entry"] == kind, "t_in"].to_numpy(), t0)
        out[f"left_{kind}"] = count(gone.loc[gone["exit"] == kind, "t_out"].to_numpy(), t0)
    measured = (rows.time >= warmup_s) & (rows.time < horizon_s)
    out["on_mainline"] = np.bincount(np.searchsorted(grid, rows.time[measured]),
                                     minlength=grid.size)  # fmt: skip
    return pd.DataFrame(out)


def _row_delay(rows: Rows, free_speed_ms: float) -> np.ndarray:
    """Every row's delay [s]: ``dt max(0, 1 - v / v_free)``."""
    return rows.dt * np.maximum(0.0, 1.0 - rows.speed / free_speed_ms)


def _vehicle_delays(
    rows: Rows,
    measured: np.ndarray,
    length_m: float,
    warmup_s: float,
    horizon_s: float,
    free_speed_ms: float,
) -> pd.DataFrame:
    """Per vehicle with measured rows: entry, exit, time, distance, delay in / outside the queue."""
    ends = _ends(rows, length_m, horizon_s)
    codes = rows.vehicle[ends["first"].to_numpy()]  # one per vehicle, in row order
    _, index = np.unique(rows.vehicle, return_inverse=True)  # vehicle -> 0..n-1 (sorted codes)
    n = codes.size
    delay = _row_delay(rows, free_speed_ms)
    i, queue = index[measured], rows.queue[measured]

    def total(weights: np.ndarray | None) -> np.ndarray:
        return np.bincount(i, weights, minlength=n)

    per = pd.DataFrame(
        {
            "vehicle": codes,
            "entry": np.where(ends["t_in"].to_numpy() < warmup_s, "before", ends["entry"]),
            "exit": ends["exit"].to_numpy(),
            "time_s": total(None) * rows.dt,
            "distance_m": total(rows.speed[measured]) * rows.dt,
            "delay_queue_s": total(np.where(queue, delay[measured], 0.0)),
            "delay_upstream_s": total(np.where(queue, 0.0, delay[measured])),
        }
    )
    return per[total(None) > 0].reset_index(drop=True)


def _regions(rows: Rows, measured: np.ndarray, free_speed_ms: float) -> pd.DataFrame:
    """Vehicle-hours and delay [h] per region of the measured rows."""
    with np.errstate(invalid="ignore"):
        slowed = rows.cell_speed < SLOWED_MS
    region = np.select([rows.queue, rows.slow, slowed], [0, 1, 2], default=3)[measured]
    hours = np.bincount(region, minlength=len(REGIONS)) * rows.dt / 3600.0
    delay = np.bincount(region, _row_delay(rows, free_speed_ms)[measured],
                        minlength=len(REGIONS)) / 3600.0  # fmt: skip
    return pd.DataFrame({"vht_h": hours, "delay_h": delay}, index=pd.Index(REGIONS, name="region"))


def _headways(exits: Exits, warmup_s: float, horizon_s: float) -> pd.DataFrame:
    """Each exit's time headway to the previous exit in its lane [s] (exits after warm-up)."""
    frame = pd.DataFrame(
        {"time_s": exits.time, "lane": exits.lane, "av": exits.av.astype(bool),
         "discharge": exits.discharge.astype(bool)}
    ).sort_values(["lane", "time_s"], kind="stable")  # fmt: skip
    frame["headway_s"] = frame.groupby("lane")["time_s"].diff()
    t = frame["time_s"]
    keep = (t >= warmup_s) & (t < horizon_s) & frame["headway_s"].notna() & (frame["lane"] >= 0)
    return frame[keep].reset_index(drop=True)
