"""The corridor beyond the stretch: speeds per edge and 5 min, first breakdown, radar speed."""

from __future__ import annotations

import json
import math

import numpy as np
import pandas as pd

from i24sim.tools.analysis.corridor import corridor_speeds

BEYOND = [
    {"edge": "ds2", "x_start": 100.0, "length_m": 160.0, "lanes": 6, "mm": 56.8},
    {"edge": "ds3", "x_start": 260.0, "length_m": 1300.0, "lanes": 5, "mm": 56.7},
    {"edge": "ds5", "x_start": 1560.0, "length_m": 400.0, "lanes": 5, "mm": 55.6},
]


def _run(tmp_path, beyond, rows) -> str:
    folder = tmp_path / "run"
    folder.mkdir(parents=True)
    (folder / "mainline.json").write_text(json.dumps({"net": "none", "beyond": beyond}))
    frame = pd.DataFrame(rows, columns=["timestep_time", "vehicle_speed", "vehicle_lane"])
    frame.to_parquet(folder / "fcd.parquet", index=False)
    return folder


def _rows(ds2_slow_from: float) -> list[tuple[float, float, str]]:
    """Every 10 s: ds5 (the merge) slow from 10 min, ds3 from 20 min, ds2 from ``ds2_slow_from``."""
    rows = []
    for t in np.arange(0.0, 1800.0, 10.0):
        rows += [(t, 12.0 if t >= ds2_slow_from else 28.0, "ds2_1"),
                 (t, 9.0 if t >= 1200 else 24.0, "ds3_0"),
                 (t, 10.0 if t >= 600 else 25.0, "ds5_2"),
                 (t, 30.0, "ml17_0")]  # fmt: skip
    return rows


def test_speeds_breakdown_and_radar_speed(tmp_path):
    c = corridor_speeds(_run(tmp_path, BEYOND, _rows(math.inf)), warmup_s=300.0)
    assert list(c.speeds.columns) == ["ds2", "ds3", "ds5"]
    assert c.speeds.index[0] == 0.0 and len(c.speeds) == 6  # the warm-up's windows too
    assert c.first_breakdown == ("ds5", 600.0)
    late = corridor_speeds(_run(tmp_path / "late", BEYOND, _rows(math.inf)), warmup_s=900.0)
    assert late.first_breakdown == ("ds5", 600.0)  # formed in the warm-up: still its time
    # ds2 and ds3 start within MM 56.0-56.8; their mean (28 + 9) / 2 is never below 15 m/s
    assert math.isnan(c.radar_speed_ms)
    (tmp_path / "b").mkdir()
    c = corridor_speeds(_run(tmp_path / "b", BEYOND, _rows(1200.0)), warmup_s=300.0)
    assert c.radar_speed_ms == (12.0 + 9.0) / 2


def test_a_run_without_a_corridor_has_an_empty_table(tmp_path):
    beyond = [{"edge": "boundary", "x_start": 0.0, "length_m": 1000.0, "lanes": 4, "mm": None}]
    c = corridor_speeds(_run(tmp_path, beyond, [(0.0, 30.0, "boundary_0")]))
    assert c.speeds.empty and c.first_breakdown is None and math.isnan(c.radar_speed_ms)
