"""Per-vehicle 15-mph wave statistics: the event finder, the run frame, the real events."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from i24sim.tools.analysis.wave_events import (
    FRONT_MS,
    MOTION_MM,
    MOTION_SUMMARY,
    MOTION_X,
    MPH,
    crossing_events,
    distribution,
    load_motion_waves,
    wave_events,
    wave_statistics,
)

LOW, MID, HIGH = 5.0, 7.5, 20.0  # [m/s] below 15 mph, between 15 and 20 mph, above 20 mph


def _events(speeds: list[float], tail_ms: float = FRONT_MS) -> tuple[list[int], list[int]]:
    fronts, tails = crossing_events(np.zeros(len(speeds), int), np.array(speeds), tail_ms=tail_ms)
    return fronts.tolist(), tails.tolist()


def test_a_front_is_a_fall_below_15_mph_and_its_tail_the_rise_above():
    assert FRONT_MS == pytest.approx(6.7056)
    assert _events([HIGH, HIGH, LOW, LOW, HIGH, LOW, HIGH]) == ([2, 5], [4, 6])
    # exactly 15 mph is not below it; a trajectory ending in the wave has no tail
    assert _events([HIGH, FRONT_MS, LOW, LOW]) == ([2], [-1])
    assert _events([HIGH] * 5) == ([], [])


def test_a_trajectory_starting_in_a_wave_has_no_front_until_it_left_it():
    assert _events([LOW, LOW, HIGH, LOW, HIGH]) == ([3], [4])


def test_the_hysteresis_merges_dips_until_the_speed_passes_the_tail_threshold():
    speeds = [HIGH, LOW, MID, LOW, MID, HIGH, LOW, HIGH]
    assert _events(speeds) == ([1, 3, 6], [2, 4, 7])
    assert _events(speeds, tail_ms=20 * MPH) == ([1, 6], [5, 7])
    with pytest.raises(ValueError, match="below the front threshold"):
        _events(speeds, tail_ms=FRONT_MS - 1)


def test_vehicles_are_kept_apart():
    # vehicle 0 ends inside a wave, vehicle 1 starts inside one and later meets a front
    vehicle = np.array([0, 0, 0, 1, 1, 1, 1])
    speed = np.array([HIGH, HIGH, LOW, LOW, HIGH, LOW, HIGH])
    fronts, tails = crossing_events(vehicle, speed)
    assert fronts.tolist() == [2, 5] and tails.tolist() == [-1, 6]


def _frame() -> pd.DataFrame:
    """Two vehicles at 1 Hz: A meets three waves 60 s apart, B none; x from 0 to ~12 km."""
    rows = []
    for vid, wavy in (("A", True), ("B", False)):
        t = np.arange(0.0, 600.0)
        v = np.full(t.size, 20.0)
        if wavy:
            for start in (100, 160, 220):  # 20 s below 15 mph each
                v[start : start + 20] = 4.0
        x = np.concatenate([[0.0], np.cumsum(v[:-1])])
        rows.append(pd.DataFrame({"time": t, "id": vid, "speed": v, "x": x}))
    return pd.concat(rows, ignore_index=True)


def test_events_and_statistics_of_a_run_frame():
    events = wave_events(_frame(), window_x=None)
    assert events.vehicles == 2
    assert events.table["vehicle"].tolist() == ["A"] * 3
    assert events.table["time_front"].tolist() == [100.0, 160.0, 220.0]
    assert events.table["time_tail"].tolist() == [120.0, 180.0, 240.0]
    stats = wave_statistics(events)
    assert stats.between_fronts_s.tolist() == [60.0, 60.0]
    assert stats.below_s.tolist() == [20.0, 20.0, 20.0]
    assert stats.fronts_per_vehicle.tolist() == [3.0]
    assert stats.fronts_per_km == pytest.approx(3 / events.distance_km)
    summary = stats.summary()
    assert summary["between_fronts_s"]["median"] == 60.0 and summary["vehicles_with_fronts"] == 1


def test_the_window_and_the_warmup_select_samples():
    frame = _frame()
    late = wave_statistics(wave_events(frame, window_x=None, warmup_s=150.0))
    assert late.fronts == 2 and late.between_fronts_s.tolist() == [60.0]
    a = frame[frame["id"] == "A"]
    x_lo = float(a.loc[a["time"] == 150.0, "x"].iloc[0])
    windowed = wave_events(frame, window_x=(x_lo, 1e9))
    assert windowed.table["time_front"].tolist() == [160.0, 220.0]
    assert windowed.distance_km < wave_events(frame, window_x=None).distance_km
    only_b = wave_statistics(wave_events(frame, window_x=None, ids=["B"]))
    assert only_b.fronts == 0 and math.isnan(only_b.median_between_fronts_s)
    assert distribution(only_b.between_fronts_s) == {
        "n": 0, "median": None, "q25": None, "q75": None, "p10": None, "p90": None
    }  # fmt: skip


def test_the_motion_loader_names_a_missing_file_or_column(tmp_path):
    with pytest.raises(ValueError, match="lane_1.csv: missing"):
        load_motion_waves(tmp_path)
    for k in range(1, 5):
        (tmp_path / f"lane_{k}.csv").write_text("time_front,v_id_front,time_tail\n1,7,3\n4,7,\n")
    events = load_motion_waves(tmp_path)
    assert len(events.table) == 8 and events.table["vehicle"].iloc[0] == "lane_1:7"
    stats = wave_statistics(events)
    assert stats.between_fronts_s.tolist() == [3.0] * 4 and stats.below_s.tolist() == [2.0] * 4
    (tmp_path / "lane_3.csv").write_text("time_front,time_tail\n1,2\n")
    with pytest.raises(ValueError, match="lane_3.csv: missing column.*v_id_front"):
        load_motion_waves(tmp_path)


@pytest.mark.shared_data
def test_the_real_events_give_their_readme_summary(shared_motion_waves):
    stats = wave_statistics(load_motion_waves(shared_motion_waves))
    summary = stats.summary()
    for what, expected in MOTION_SUMMARY.items():
        for key, value in expected.items():
            assert summary[what][key] == value, (what, key)
    # the per-lane medians of the README
    table = load_motion_waves(shared_motion_waves).table
    lane = table["vehicle"].str.split(":").str[0]
    medians = [
        float(table[lane == f"lane_{k}"].groupby("vehicle")["time_front"].diff().median())
        for k in range(1, 5)
    ]
    assert medians == [78.0, 80.0, 93.0, 93.0]


def test_the_motion_window_on_the_committed_network():
    from i24sim.sumo_net.coordinate import default_coordinate

    x = default_coordinate().x_of_mm(np.array(MOTION_MM))
    assert x == pytest.approx(MOTION_X, abs=0.5)
