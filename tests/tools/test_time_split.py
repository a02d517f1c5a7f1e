"""Where the travel time goes, on planted frames with known answers (and one short SUMO run)."""

from __future__ import annotations

import json
import math
import shutil
import xml.etree.ElementTree as ET

import numpy as np
import pandas as pd
import pytest

from i24sim.tools.analysis.time_split import REGIONS, SLOWED_MS
from i24sim.tools.analysis.traffic import (
    FREE_SPEED_MS,
    QUEUE_SPEED_MS,
    traffic_frame,
    traffic_metrics,
)
from i24sim.tools.report.time_split import N_CURVES_PNG, plot_n_curves, time_split_lines

COLUMNS = ["time", "id", "type", "speed", "acceleration", "lane", "x"]
VF = FREE_SPEED_MS


def _frame(parts):
    frame = pd.concat(parts, ignore_index=True)
    for col in ("id", "type", "lane"):
        frame[col] = frame[col].astype("category")
    return frame.sort_values(["id", "time"]).reset_index(drop=True)[COLUMNS]


def _rows(vid, t, x, v, *, kind="human", lane="e_0"):
    n = len(t)
    return pd.DataFrame({"time": np.asarray(t, float), "id": vid, "type": kind,
                         "speed": np.broadcast_to(np.asarray(v, float), (n,)),
                         "acceleration": 0.0, "lane": lane, "x": np.asarray(x, float)})  # fmt: skip


# ---- regions and the delay split on a planted speed field ----------------------------------
LENGTH, HORIZON = 5000.0, 600.0


def _speed(t, x):
    """The planted field [m/s]: a queue at x >= 4 km until t = 300 s, a slow spot at
    x = 1.0-1.2 km all the time (3 km upstream of the queue), slowed flow at 2-3 km."""
    queue = (x >= 4000.0) & (t < 300.0)
    spot = (x >= 1000.0) & (x < 1200.0)
    slowed = (x >= 2000.0) & (x < 3000.0)
    return np.select([queue | spot, slowed], [3.0, 20.0], default=30.0)


def _field():
    """A probe every 10 m (standing at its x: only its speed matters here), rows every 1 s."""
    t = np.arange(0.0, HORIZON)
    xs = np.arange(5.0, LENGTH, 10.0)
    tt, xx = np.meshgrid(t, xs, indexing="ij")
    return pd.DataFrame({"time": tt.ravel(), "id": [f"p{int(x):05d}" for x in xx.ravel()],
                         "type": "human", "speed": _speed(tt, xx).ravel(), "acceleration": 0.0,
                         "lane": "e_0", "x": xx.ravel()})  # fmt: skip


def _planted():
    return traffic_metrics(_frame([_field()]), length_m=LENGTH, warmup_s=0.0,
                           horizon_s=HORIZON, x_range=(0.0, 4900.0))  # fmt: skip


def test_regions_hold_the_planted_vehicle_hours_and_delays():
    m = _planted()
    regions = m.time_split.regions
    assert list(regions.index) == list(REGIONS)
    assert 3.0 < QUEUE_SPEED_MS < 20.0 < SLOWED_MS < 30.0
    # probe-seconds: queue 100 probes x 300 s; spot 20 x 600; slowed 100 x 600; the rest free
    counts = {"queue": 100 * 300, "congested": 20 * 600, "slowed": 100 * 600}
    counts["free"] = 500 * 600 - sum(counts.values())
    speeds = {"queue": 3.0, "congested": 3.0, "slowed": 20.0, "free": 30.0}
    for region, n in counts.items():
        assert regions.loc[region, "vht_h"] == pytest.approx(n / 3600.0)
        delay = n * (1.0 - speeds[region] / VF) / 3600.0
        assert regions.loc[region, "delay_h"] == pytest.approx(delay)
    d = m.to_dict()
    assert d["vht_queue_h"] == pytest.approx(30000 / 3600.0)
    assert d["delay_queue_h"] == pytest.approx(30000 * (1 - 3 / VF) / 3600.0)
    assert d["delay_queue_h"] + d["delay_upstream_h"] == pytest.approx(d["delay_h"])
    assert sum(d[f"vht_{r}_h"] for r in REGIONS) == pytest.approx(d["vht_h"])
    # the queue as the traffic metrics see it: 1 km, five minutes
    assert m.queue_minutes == 5 and m.queue_max_extent_m == 1000.0


def test_the_queue_region_includes_the_faster_cells_between_its_waves():
    """Stop-and-go inside the queue: 100 m slow every 400 m; the gaps are queue time too."""

    def speed(t, x):
        return np.where((x >= 3000.0) & ((x % 400.0) < 100.0), 3.0, 30.0)

    t = np.arange(0.0, 120.0)
    xs = np.arange(5.0, LENGTH, 10.0)
    tt, xx = np.meshgrid(t, xs, indexing="ij")
    field = pd.DataFrame({"time": tt.ravel(), "id": [f"p{int(x):05d}" for x in xx.ravel()],
                          "type": "human", "speed": speed(tt, xx).ravel(), "acceleration": 0.0,
                          "lane": "e_0", "x": xx.ravel()})  # fmt: skip
    m = traffic_metrics(_frame([field]), length_m=LENGTH, warmup_s=0.0, horizon_s=120.0,
                        x_range=(0.0, 4900.0))  # fmt: skip
    head = m.queue["head_x_m"].iloc[0]
    assert head == 3200.0  # the first slow band at or above 3 km
    regions = m.time_split.regions
    assert regions.loc["queue", "vht_h"] == pytest.approx((LENGTH - head) / 10 * 120 / 3600.0)
    assert regions.loc["congested", "vht_h"] == 0.0


# ---- vehicles with known delays, and the N-curves ------------------------------------------
def _drive(vid, t0, x0, pieces, *, kind="human", lane="e_0", horizon=HORIZON):
    """Rows every 1 s from ``(t0, x0)`` driving ``[(until_x, speed), ...]`` (stops at the
    last ``until_x`` or the horizon)."""
    t, x, v = [], [], []
    now, pos = float(t0), float(x0)
    for until, speed in pieces:
        while pos < until and now < horizon:
            t.append(now)
            x.append(pos)
            v.append(speed)
            now, pos = now + 1.0, pos + speed
    return _rows(vid, t, x, v, kind=kind, lane=lane)


def test_a_vehicle_through_the_queue_splits_its_delay():
    """A probe field makes the queue; vehicle ``z`` drives 30 m/s to 4 km, then 3 m/s in it
    (until t = 259 s, before the queue dissolves at 300 s)."""
    z = _drive("z", 0.0, 5.0, [(4005.0, 30.0), (4400.0, 3.0)])
    frame = _frame([_field(), z])
    m = traffic_metrics(frame, length_m=LENGTH, warmup_s=0.0, horizon_s=HORIZON,
                        x_range=(0.0, 4900.0))  # fmt: skip
    veh = m.time_split.vehicles
    row = veh.loc[veh["vehicle"] == pd.Categorical(frame["id"]).categories.get_loc("z")].iloc[0]
    free_rows = 134  # rows at 30 m/s: x = 5 ... 3995 m, upstream of the queue's head (4 km)
    slow_rows = 125  # rows at 3 m/s: x = 4025 ... 4397 m, t = 134 ... 258 s, in the queue
    assert z["time"].max() == 258.0 and len(z) == free_rows + slow_rows
    assert row["time_s"] == free_rows + slow_rows
    assert row["delay_upstream_s"] == pytest.approx(free_rows * (1 - 30 / VF))
    assert row["delay_queue_s"] == pytest.approx(slow_rows * (1 - 3 / VF))
    assert row["entry"] == "end" and row["exit"] == "ramp"  # left at 4.4 km: "off-ramp"


def test_n_curves_count_ends_ramps_and_the_vehicles_on_the_mainline():
    length, horizon, warmup = 3000.0, 400.0, 50.0
    parts = [
        _drive("a", 100.0, 5.0, [(3000.0, 20.0)], horizon=horizon),  # x = 0 -> end
        _drive("b", 120.0, 1000.0, [(2000.0, 25.0)], horizon=horizon),  # on-ramp -> off-ramp
        _drive("c", 300.0, 5.0, [(3000.0, 10.0)], horizon=horizon),  # still on at the horizon
        _drive("d", 0.0, 5.0, [(3000.0, 30.0)], horizon=horizon),  # on at the warm-up
        _drive("e", 0.0, 5.0, [(600.0, 30.0)], horizon=horizon),  # gone before the warm-up
    ]
    frame = _frame(parts)
    m = traffic_metrics(frame, length_m=length, warmup_s=warmup, horizon_s=horizon,
                        x_range=(0.0, 2900.0))  # fmt: skip
    n = m.time_split.n_curves
    assert n["time_s"].iloc[0] == warmup and n["time_s"].iloc[-1] == horizon - 1
    assert n["entered"].iloc[0] == 1 and n["left"].iloc[0] == 0  # "d"
    assert (n["entered"] - n["left"] == n["on_mainline"]).all()
    on = frame[(frame["time"] >= warmup)].groupby("time").size()
    assert n.set_index("time_s")["on_mainline"].reindex(on.index).tolist() == on.tolist()
    assert n["on_mainline"].sum() / 3600.0 == pytest.approx(m.vht_h)
    end = n.iloc[-1]
    assert (end.entered_end, end.entered_ramp, end.left_end, end.left_ramp) == (2, 1, 2, 1)
    assert end.entered == 4 and end.left == 3  # "c" is still on
    t_b = n.loc[n["left_ramp"] == 1, "time_s"].iloc[0]
    assert t_b == 120.0 + 40.0  # b's last row at 159 s (x = 1975 m), gone one period later
    veh = m.time_split.vehicles.set_index("vehicle")
    codes = pd.Categorical(frame["id"]).categories
    kinds = {name: tuple(veh.loc[codes.get_loc(name), ["entry", "exit"]]) for name in "abcd"}
    assert kinds == {"a": ("end", "end"), "b": ("ramp", "ramp"), "c": ("end", "on"),
                     "d": ("before", "end")}  # fmt: skip
    assert codes.get_loc("e") not in veh.index


# ---- exit headways -------------------------------------------------------------------------
def _crossing(vid, t_cross, speed, *, at=2500.0, lane="e_0", kind="human", horizon=1000.0):
    t = np.arange(0.0, horizon)
    x = at + speed * (t - t_cross)
    keep = (x >= 0) & (x <= 3000.0)
    return _rows(vid, t[keep], x[keep], speed, kind=kind, lane=lane)


def test_exit_headways_by_lane_class_and_discharge_window():
    """Lane 0: humans 2 s apart; lane 1: humans 2 s apart, one AV 4 s behind a human. The
    second 5-min window crosses at 10 m/s (a discharge window), the first at 25 m/s."""
    parts = []
    for k in range(100):  # humans, both lanes, 2 s apart, offset 1 s between lanes
        for lane, off in (("e_0", 0.0), ("e_1", 1.0)):
            t = 20.0 + 2.0 * k + off + (200.0 if k >= 50 else 0.0)
            speed = 10.0 if t >= 300.0 else 25.0
            parts.append(_crossing(f"h{lane}{k:03d}", t, speed, lane=lane))
    parts.append(_crossing("av1", 20.0 + 2.0 * 99 + 1.0 + 200 + 4.0, 10.0, lane="e_1",
                           kind="av"))  # fmt: skip
    frame = _frame(parts)
    m = traffic_metrics(frame, length_m=3000.0, warmup_s=0.0, horizon_s=600.0,
                        x_range=(0.0, 2500.0), av_ids=["av1"])  # fmt: skip
    split = m.time_split
    assert m.discharge_vphpl == pytest.approx(101 * 12.0 / 2)  # window 2: 101 exits, 2 lanes
    stats = split.headway_stats(discharge=True)
    assert stats["av"] == {"exits": 1, "median_s": pytest.approx(4.0),
                           "p25_s": pytest.approx(4.0), "p75_s": pytest.approx(4.0)}  # fmt: skip
    assert stats["human"]["median_s"] == pytest.approx(2.0)
    assert stats["human"]["exits"] == 100  # the first of each lane follows window 1's last
    everyone = split.headway_stats()
    assert everyone["human"]["exits"] == 2 * 100 - 2  # the first in each lane has no leader
    d = m.to_dict()
    assert d["exit_headway_av_s"] == pytest.approx(4.0)
    assert d["exit_headway_human_s"] == pytest.approx(2.0)
    h = split.headways[split.headways["discharge"]]
    excess = 100.0 * (4.0 - h.loc[~h["av"], "headway_s"].mean()) / h["headway_s"].sum()
    assert split.av_headway_excess_pct() == pytest.approx(excess)
    # without AVs: NaN
    m0 = traffic_metrics(frame, length_m=3000.0, warmup_s=0.0, horizon_s=600.0,
                         x_range=(0.0, 2500.0))  # fmt: skip
    assert math.isnan(m0.to_dict()["exit_headway_av_s"] or math.nan)
    assert math.isnan(m0.time_split.av_headway_excess_pct())


# ---- the report's section and figure -------------------------------------------------------
def test_the_report_renders_the_section_and_the_n_curves(tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    m = _planted()
    lines = time_split_lines(m, m)
    assert lines[0] == "## Where the travel time goes"
    row = next(line for line in lines if line.startswith("| Delay inside the downstream queue"))
    assert row.split("|")[2].strip() == f"{30000 * (1 - 3 / VF) / 3600.0:,.1f}"
    assert row.split("|")[4].strip() == "+0.0"
    assert any(line.startswith("| Vehicles entered at x = 0") for line in lines)
    path = plot_n_curves({"baseline": m, "controlled": m}, tmp_path)
    assert path.name == N_CURVES_PNG and path.stat().st_size > 0


# ---- one short real SUMO run (the tools tests' FCD fixture) --------------------------------
def test_a_sumo_run_keeps_the_n_curve_and_delay_identities(sumo_fcd, tmp_path):
    """2 lanes, 800 m, 30 s: every vehicle enters at x = 0; the curves count the FCD rows."""
    lengths = {}
    for edge in ET.parse(sumo_fcd.net).getroot().iter("edge"):
        lanes = edge.findall("lane")
        lengths[edge.get("id")] = float(lanes[0].get("length"))
    internal = next(e for e in lengths if e.startswith(":"))
    offsets = {"e1": 0.0, internal: lengths["e1"], "e2": lengths["e1"] + lengths[internal]}
    run = tmp_path / "run"
    run.mkdir()
    shutil.copy(sumo_fcd.parquet, run / "fcd.parquet")
    length = offsets["e2"] + lengths["e2"]
    (run / "mainline.json").write_text(json.dumps({"length_m": length, "offsets": offsets}))
    frame = traffic_frame(run)
    m = traffic_metrics(frame, length_m=length, warmup_s=0.0, horizon_s=30.0,
                        x_range=(0.0, 0.9 * length))  # fmt: skip
    split = m.time_split
    n = split.n_curves
    assert (n["entered"] - n["left"] == n["on_mainline"]).all()
    dt = float(np.median(np.diff(np.unique(frame["time"]))))
    assert n["on_mainline"].sum() * dt / 3600.0 == pytest.approx(m.vht_h)
    assert n["entered_ramp"].iloc[-1] == 0 and n["left_ramp"].iloc[-1] == 0
    assert n["entered"].iloc[-1] == frame["id"].nunique()
    assert n["left_end"].iloc[-1] > 0
    d = m.to_dict()
    assert d["delay_queue_h"] + d["delay_upstream_h"] == pytest.approx(d["delay_h"])
    assert sum(d[f"vht_{r}_h"] for r in REGIONS) == pytest.approx(d["vht_h"])
