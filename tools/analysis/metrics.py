"""The metric registry: every headline metric of a scored run, declared once.

A :class:`Metric` says what a metric is called, its unit, how it is shown (decimals, scale),
whether its change over the human baseline is a gain (``higher_is_better``) and where its value
sits in a run's serialised scores (``score.json``, see :class:`.run_scores.RunScores`). Every
table iterates :data:`METRICS`: the pair report's traffic table (``report``), the batch results
table's columns (``results``) and ``gain_<key>_pct`` columns (``higher_is_better`` not
``None``), and the effects tables of ``i24sim study effects`` (``effect``).

A traffic metric that is not a field of :class:`.traffic.TrafficMetrics` brings its own
function (``compute``) of the run's rows on the stretch (:class:`Stretch`);
:func:`.traffic.traffic_metrics` evaluates it with the others, so adding a metric is one
:class:`Metric` here plus its function.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

__all__ = [
    "METRICS",
    "MOVING_SPEED_MS",
    "NEIGHBOUR_M",
    "STOP_SPEED_MS",
    "Metric",
    "Stretch",
    "frame_metrics",
    "gain_metrics",
    "results_metrics",
    "stops_per_vehicle",
    "traffic_table_metrics",
]

#: Behind / ahead range of the CIRCLES November 2022 I-24 field test's AV metric [m].
NEIGHBOUR_M = 350.0
#: A vehicle has stopped when its speed falls below this [m/s] (4.5 mph) ...
STOP_SPEED_MS = 2.0
#: ... after having driven faster than this since its previous stop [m/s] (11 mph).
MOVING_SPEED_MS = 5.0

#: Where a metric's value sits: the scores' top level (all vehicles), their ``av`` or
#: ``human`` group, the run's ``summary.json``, or the scores' ``traffic`` object.
SOURCES = ("all", "av", "human", "summary", "traffic")


@dataclass(frozen=True)
class Stretch:
    """A run's mainline rows on the stretch in the measured window, by vehicle then time.

    Attributes:
        vehicle: vehicle code of every row (rows of a vehicle are contiguous, in time order).
        time: FCD time [s].
        x: mainline coordinate [m].
        speed: speed [m/s].
        dt: FCD period [s].
    """

    vehicle: np.ndarray
    time: np.ndarray
    x: np.ndarray
    speed: np.ndarray
    dt: float


@dataclass(frozen=True)
class Metric:
    """One metric of a scored run.

    Attributes:
        key: its results-table column, and its key in its source (``score.json``).
        label: what tables call it (without the unit).
        unit: the unit of the shown value (after ``scale``; empty: a count or a ratio).
        digits: decimals shown.
        scale: shown value = stored value x scale (e.g. s -> min: 1/60).
        higher_is_better: ``True`` / ``False``: the results table gives its change over the
            baseline as ``gain_<key>_pct``; ``None``: no gain column.
        source: one of :data:`SOURCES`.
        report: a row of the pair report's traffic table.
        results: a column of the batch results table (traffic metrics; the other sources'
            columns are there anyway).
        effect: its header in the effects tables (empty: not shown there).
        points: the report shows its change as a difference (percentage points), not in %.
        compute: for a traffic metric that is no :class:`.traffic.TrafficMetrics` field, its
            value from the rows on the stretch.
        field: its key in its source when that is not ``key`` (``av_mpg_mean``: ``mpg_mean``).
    """

    key: str
    label: str
    unit: str = ""
    digits: int = 2
    scale: float = 1.0
    higher_is_better: bool | None = None
    source: str = "traffic"
    report: bool = True
    results: bool = True
    effect: str = ""
    points: bool = False
    compute: Callable[[Stretch], float] | None = None
    field: str = ""

    @property
    def title(self) -> str:
        """The label with the unit: ``Travel time, mean [min]``."""
        return f"{self.label} [{self.unit}]" if self.unit else self.label

    @property
    def gain_column(self) -> str:
        """The results table's column of the change over the baseline [%]."""
        return f"gain_{self.key}_pct"

    def value(self, scores: Mapping[str, Any], summary: Mapping[str, Any] | None = None) -> float:
        """The metric's stored value in serialised scores (``score.json``); NaN when absent."""
        if self.source == "summary":
            where: Mapping[str, Any] = summary or {}
        elif self.source == "all":
            where = scores
        else:
            where = scores.get(self.source) or {}
        value = where.get(self.field or self.key)
        return math.nan if value is None else float(value)


def stops_per_vehicle(s: Stretch) -> float:
    """Mean number of stops per vehicle with rows on the stretch (NaN: no vehicle).

    A stop: the speed falls below :data:`STOP_SPEED_MS` after having been above
    :data:`MOVING_SPEED_MS` since the vehicle's previous stop (or since its first row there),
    so a crawl around one threshold counts once. Vehicles already stopped on their first row
    count a stop only after they have moved.
    """
    if not s.vehicle.size:
        return math.nan
    _, code = np.unique(s.vehicle, return_inverse=True)
    mark = np.where(s.speed > MOVING_SPEED_MS, 1, np.where(s.speed < STOP_SPEED_MS, -1, 0))
    keep = mark != 0
    m, c = mark[keep], code[keep]
    stop = (m[1:] == -1) & (m[:-1] == 1) & (c[1:] == c[:-1])
    stops = np.bincount(c[1:][stop], minlength=int(code.max()) + 1)
    return float(stops.mean())


def _t(key: str, label: str, unit: str = "", digits: int = 2, scale: float = 1.0,
       better: bool | None = None, **kw: Any) -> Metric:  # fmt: skip
    return Metric(key, label, unit, digits, scale, better, "traffic", **kw)


#: The registry, in the order of every table (the traffic table, results columns, gains).
METRICS: tuple[Metric, ...] = (
    Metric("mpg_mean", "MPG (total)", "mi/gal", 2, 1.0, True, "all", False, False, "MPG (total)"),
    Metric("mpg_fleet", "Fleet MPG", "mi/gal", 2, 1.0, True, "all", False, False, "fleet MPG"),
    Metric("av_mpg_mean", "MPG (AVs)", "mi/gal", 2, 1.0, True, "av", False, False, "MPG (AVs)",
           field="mpg_mean"),
    Metric("distance_km_mean", "Distance per vehicle", "km", 2, 1.0, True, "all", False, False),
    Metric("arrived", "Vehicles arrived", "", 0, 1.0, True, "summary", False, False,
           "vehicles arrived"),
    _t("through_vehicles", "Through-vehicles on the stretch", digits=0),
    _t("travel_time_mean_s", "Travel time, mean", "min", 2, 1 / 60, False,
       effect="travel time (mean)"),
    _t("travel_time_median_s", "Travel time, median", "min", 2, 1 / 60),
    _t("travel_time_p95_s", "Travel time, 95th percentile", "min", 2, 1 / 60, False,
       effect="travel time (p95)"),
    _t("vht_h", "Vehicle-hours travelled", "h", 1, better=False),
    _t("vkt_km", "Vehicle-km travelled", "km", 0),
    _t("delay_h", "Delay against 70 mph", "h", 1, better=False, effect="delay"),
    _t("delay_per_km_s", "Delay per vehicle-km", "s/km", 2),
    _t("throughput_vph", "Throughput at the downstream end", "veh/h", 0, better=True,
       effect="throughput"),
    _t("pre_breakdown_vphpl", "Pre-breakdown flow", "veh/h/lane", 0),
    _t("discharge_vphpl", "Queue discharge flow", "veh/h/lane", 0),
    _t("queue_max_extent_m", "Longest queue", "km", 2, 1e-3, False, effect="longest queue"),
    _t("queue_minutes", "Minutes with a queue", digits=0),
    _t("speed_std_spacetime_ms", "Speed std, space-time", "m/s", 2, better=False,
       effect="speed std (space-time)"),
    _t("speed_std_vehicle_ms", "Speed std, per vehicle (mean)", "m/s", 2, better=False,
       effect="speed std (per vehicle)"),
    _t("stops_per_vehicle", "Stops per vehicle on the stretch", digits=2, better=False,
       effect="stops per vehicle", compute=stops_per_vehicle),
    # where the travel time goes (tools/analysis/time_split.py; the pair report's own section)
    _t("delay_queue_h", "Delay inside the downstream queue", "h", 1, better=False,
       report=False, effect="delay in the queue"),
    _t("delay_upstream_h", "Delay upstream of the queue", "h", 1, better=False, report=False,
       effect="delay upstream"),
    _t("vht_queue_h", "Vehicle-hours in the downstream queue", "h", 1, report=False),
    _t("vht_congested_h", "Vehicle-hours in other congested cells", "h", 1, report=False),
    _t("vht_slowed_h", "Vehicle-hours in slowed flow", "h", 1, report=False),
    _t("vht_free_h", "Vehicle-hours in free flow", "h", 1, report=False),
    _t("exit_headway_av_s", "AVs' exit headway in the discharge, median", "s", 2,
       report=False),
    _t("exit_headway_human_s", "Humans' exit headway in the discharge, median", "s", 2,
       report=False),
    _t("neighbour_ahead_mpg", f"MPG of the traffic {NEIGHBOUR_M:g} m ahead of the AVs",
       results=False),
    _t("neighbour_behind_mpg", f"MPG of the traffic {NEIGHBOUR_M:g} m behind the AVs",
       results=False),
    _t("neighbour_behind_vs_ahead_pct", "Behind vs ahead", "%", 2, points=True),
)  # fmt: skip


def traffic_table_metrics() -> tuple[Metric, ...]:
    """The rows of the pair report's traffic table."""
    return tuple(m for m in METRICS if m.source == "traffic" and m.report)


def results_metrics() -> tuple[Metric, ...]:
    """The traffic metrics the batch results table has a column of."""
    return tuple(m for m in METRICS if m.source == "traffic" and m.results)


def gain_metrics() -> tuple[Metric, ...]:
    """The metrics with a ``gain_<key>_pct`` column in the batch results table."""
    return tuple(m for m in METRICS if m.higher_is_better is not None)


def effect_metrics() -> tuple[Metric, ...]:
    """The columns of the effects tables."""
    return tuple(m for m in METRICS if m.effect)


def frame_metrics(stretch: Stretch) -> dict[str, float]:
    """The values of the registry's traffic metrics that bring their own function."""
    return {m.key: float(m.compute(stretch)) for m in METRICS if m.compute is not None}
