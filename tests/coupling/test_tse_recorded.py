"""``tse.feed = "run"``: the AVs replay a finished run's recorded TSE (open loop)."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest

from i24sim.coupling.execution import run_folder
from i24sim.coupling.runner import PairOptions, run_pair
from i24sim.coupling.sumo.detectors import SegmentLayout
from i24sim.coupling.tse.feed import TSEFeed
from i24sim.coupling.tse.recorded import RecordedTSEFeed, load_recorded_tse
from i24sim.scenarios.schema import TSE, ScenarioError, load_scenario
from i24sim.sumo_net.coordinate import default_coordinate

DT = 0.5  # [s] step of the planted loop
OPEN_LOOP = '[tse]\nfeed = "run"\nrun = "{run}"\n{extra}'


@pytest.fixture(scope="module")
def layout():
    return SegmentLayout(default_coordinate(), 804.67)


def _write(folder, name, text):
    path = folder / name
    path.write_text(text)
    return path


def _error(path) -> str:
    """The one-line message of loading a bad scenario (it names the file)."""
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    msg = str(info.value)
    assert "\n" not in msg and str(path) in msg
    return msg


def _loop(feed, steps: int, n_det: int = 0) -> list[tuple[float, object]]:
    """Step a feed like the loop does; every (time, snapshot) it published."""
    rng = np.random.default_rng(5)
    out = []
    for k in range(1, steps + 1):
        t = k * DT
        if feed.due(t):
            feed.measure(t, rng.uniform(5, 30, n_det), rng.uniform(1, 20, n_det))
        snap = feed.publish_due(t)
        if snap is not None:
            out.append((t, snap))
    return out


@pytest.fixture(scope="module")
def recorded(layout, tmp_path_factory):
    """A planted run folder: a detector feed with delay, bias, noise and dropout, 20 min."""
    folder = tmp_path_factory.mktemp("rec") / "pair" / "baseline"
    folder.mkdir(parents=True)
    knobs = TSE(delay_s=90.0, bias_ms=1.0, noise_std_ms=2.0, dropout=0.2)
    feed = TSEFeed(layout, knobs, seed=1)
    published = _loop(feed, int(1200 / DT), len(layout.detectors))
    feed.table().to_parquet(folder / run_folder.TSE, index=False)
    return folder, published


def _scenario(tmp_path, run, extra="", overrides=None):
    path = _write(tmp_path, "open.toml", OPEN_LOOP.format(run=run, extra=extra))
    return load_scenario(path, overrides)


def test_replay_publishes_the_recorded_snapshots_at_their_times(recorded, layout, tmp_path):
    folder, published = recorded
    scenario = _scenario(folder.parent.parent, "pair/baseline")  # relative to the file
    record = load_recorded_tse(scenario, (layout.x_start, layout.x_end))
    replay = RecordedTSEFeed(record)
    again = _loop(replay, int(1500 / DT))  # longer than the record: the last one holds
    assert [t for t, _ in again] == [t for t, _ in published]  # the same steps
    for (_, a), (_, b) in zip(again, published, strict=True):
        assert (a.published_at, a.measured_at) == (b.published_at, b.measured_at)
        np.testing.assert_array_equal(a.speed, b.speed)  # NaN where the record misses
    assert (record.published - record.measured == 90.0).all()  # not delayed a second time
    assert np.isnan(record.speeds).any()
    np.testing.assert_array_equal(replay.x_center, layout.x_center)
    pd.testing.assert_frame_equal(replay.table(), pd.read_parquet(folder / run_folder.TSE))


def test_seed_placeholder(recorded, tmp_path):
    folder, published = recorded
    (folder.parent.parent / "seed7").mkdir(exist_ok=True)
    (folder.parent.parent / "seed7" / run_folder.TSE).write_bytes(
        (folder / run_folder.TSE).read_bytes()
    )
    scenario = _scenario(folder.parent.parent, "seed{seed}", overrides=["seed=7"])
    assert len(load_recorded_tse(scenario, None).published) == len(published) == 18
    with pytest.raises(ScenarioError, match=r"tse.run = seed\{seed\}: folder not found"):
        load_recorded_tse(scenario.with_overrides({"seed": 8}), None)


@pytest.mark.parametrize(
    ("extra", "expected"),
    [
        ("", "tse.run is empty"),
        ("delay_s = 90", "tse.delay_s = 90 with tse.feed = run"),
        ("dropout = 0.2", "tse.dropout = 0.2 with tse.feed = run"),
    ],
)
def test_bad_keys_are_one_line_errors(tmp_path, extra, expected):
    text = f'[tse]\nfeed = "run"\n{extra}\n' + ('run = "x"\n' if extra else "")
    assert expected in _error(_write(tmp_path, "s.toml", text))


def _load_error(scenario, segments=None) -> str:
    with pytest.raises(ScenarioError) as info:
        load_recorded_tse(scenario, segments)
    msg = str(info.value)
    assert "\n" not in msg and scenario.source in msg and "tse." in msg
    return msg


def test_missing_folder_file_and_bad_record(recorded, layout, tmp_path):
    folder, _ = recorded
    assert "tse.run = nowhere: folder not found" in _load_error(_scenario(tmp_path, "nowhere"))
    pair = _scenario(folder.parent.parent, "pair")
    msg = _load_error(pair)
    assert f"no {run_folder.TSE} in" in msg and "name its run" in msg and "baseline" in msg
    bad = tmp_path / "bad"
    bad.mkdir()
    pd.DataFrame({"time_published": [60.0]}).to_parquet(bad / run_folder.TSE)
    assert "not a TSE record (no column time_measured)" in _load_error(_scenario(tmp_path, "bad"))
    (bad / run_folder.TSE).write_text("not parquet")
    assert "is not readable" in _load_error(_scenario(tmp_path, "bad"))


def test_record_must_match_segments_and_period(recorded, layout):
    folder, _ = recorded
    base = folder.parent.parent
    other = SegmentLayout(default_coordinate(), 1000.0)
    msg = _load_error(_scenario(base, "pair/baseline"), (other.x_start, other.x_end))
    assert "segments" in msg and "tse.segment_length_m" in msg
    msg = _load_error(_scenario(base, "pair/baseline", "period_s = 30"))
    assert "tse.period_s = 30" in msg and "every 60 s" in msg


# ---- in SUMO: a calibrated-driver baseline, and an open-loop run replaying its TSE ------------

SHORT = """
name = "short"
seed = 3
[simulation]
horizon_s = 240
warmup_s = 30
[demand]
level = "custom"
upstream_vph = 5200
[drivers]
model = "{model}"
[outputs]
fcd_period_s = 1.0
report = false
[tse]
feed = "{feed}"
run = "{run}"
"""


@pytest.mark.sumo
def test_open_loop_run_replays_a_real_record(tmp_path):
    """The baseline with the calibrated humans; then AVs fed its TSE: the same snapshots."""
    path = _write(tmp_path, "b.toml", SHORT.format(model="i24_calibrated", feed="detectors",
                                                    run=""))  # fmt: skip
    base = run_pair(load_scenario(path), tmp_path / "base", PairOptions(kinds=("baseline",)))
    human = (base / "baseline" / run_folder.ROUTES).read_text()
    assert 'tau="1.6604"' in human and 'maxSpeed="35.4663"' in human
    fcd = pd.read_parquet(base / "baseline" / run_folder.FCD)
    assert len(fcd) and fcd.vehicle_speed.max() <= 35.4663 + 1e-6
    record = pd.read_parquet(base / "baseline" / run_folder.TSE)
    assert record.time_published.nunique() == 4 and not record.missing.all()

    path = _write(tmp_path, "o.toml", SHORT.format(model="table1", feed="run",
                                                    run="base/baseline"))  # fmt: skip
    opts = PairOptions(kinds=("controlled",), record_commands=True)
    out = run_pair(load_scenario(path), tmp_path / "open", opts)
    summary = json.loads((out / "controlled" / run_folder.SUMMARY).read_text())
    assert summary["avs"] > 0 and summary["tse_snapshots"] == 4 and summary["collisions"] == 0
    pd.testing.assert_frame_equal(pd.read_parquet(out / "controlled" / run_folder.TSE), record)
    commands = pd.read_parquet(out / "controlled" / run_folder.COMMANDS)
    assert commands.profile.max() == 3  # the four replayed snapshots reached the AVs
