"""Real SUMO runs on the committed network (each `sumo` run is its own process)."""

from __future__ import annotations

import subprocess
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from i24sim.sumo_net.binaries import binary
from i24sim.sumo_net.coordinate import default_coordinate, default_net_path
from i24sim.sumo_net.info import summarize

pytestmark = pytest.mark.sumo

# Table I of the paper (IDM); the network test only needs plausible drivers.
VTYPE = (
    '<vType id="human" carFollowModel="IDM" accel="1.3" decel="2.0" tau="1.0" minGap="2.0" '
    'delta="4" length="5.0" speedFactor="normc(1.0,0.1,0.8,1.2)"/>'
)


def _entries_and_exits():
    coord = default_coordinate()
    ramps = summarize(coord).ramps
    entries = [(coord.edges[0], 0.0)] + [(r.id, r.x) for r in ramps if r.kind == "on"]
    exits = [(r.id, r.x) for r in ramps if r.kind == "off"] + [(coord.edges[-1], coord.length)]
    return entries, exits


def _run_sumo(tmp: Path, routes: str, end: float, extra: tuple[str, ...] = ()) -> dict:
    (tmp / "routes.rou.xml").write_text(f"<routes>\n{VTYPE}\n{routes}\n</routes>\n")
    cmd = [
        binary("sumo"),
        "--net-file",
        str(default_net_path()),
        "--route-files",
        str(tmp / "routes.rou.xml"),
        "--step-length",
        "0.1",
        "--end",
        str(end),
        "--seed",
        "1",
        "--collision.action",
        "warn",
        "--collision.check-junctions",
        "true",
        "--statistic-output",
        str(tmp / "stats.xml"),
        "--tripinfo-output",
        str(tmp / "tripinfo.xml"),
        "--no-step-log",
        "true",
        "--ignore-route-errors",
        "false",
        *extra,
    ]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr[-2000:]
    stats = ET.parse(tmp / "stats.xml").getroot()
    return {
        "stderr": proc.stderr,
        "teleports": int(stats.find("teleports").get("total")),
        "collisions": int(stats.find("safety").get("collisions")),
        "inserted": int(stats.find("vehicles").get("inserted")),
        "loaded": int(stats.find("vehicles").get("loaded")),
        "running": int(stats.find("vehicles").get("running")),
        "trips": {
            t.get("id"): t.get("arrivalLane") for t in ET.parse(tmp / "tripinfo.xml").getroot()
        },
    }


def test_every_entry_reaches_every_exit_downstream(tmp_path):
    entries, exits = _entries_and_exits()
    trips, expected = [], {}
    depart = 0.0
    for entry, x_in in entries:
        for exit_, x_out in exits:
            if x_out <= x_in:
                continue
            vid = f"{entry}__{exit_}"
            trips.append(
                f'<trip id="{vid}" type="human" depart="{depart:.1f}" from="{entry}" '
                f'to="{exit_}" departLane="best" departSpeed="max"/>'
            )
            expected[vid] = exit_
            depart += 2.0
    assert len(trips) == 20  # 5 entries x the exits downstream of each
    result = _run_sumo(tmp_path, "\n".join(trips), end=depart + 900)
    assert result["inserted"] == len(trips) == result["loaded"]
    assert set(result["trips"]) == set(expected)
    for vid, lane in result["trips"].items():
        assert lane.rsplit("_", 1)[0] == expected[vid], vid
    assert result["teleports"] == 0 and result["collisions"] == 0


def test_moderate_demand_10_min_no_teleports_no_collisions(tmp_path):
    """10 minutes at a moderate (below-capacity) AM demand, every entry and exit in use."""
    entries, exits = _entries_and_exits()
    flows = []
    for entry, x_in in entries:
        total = 5600.0 if entry == entries[0][0] else 600.0  # veh/h upstream / per on-ramp
        downstream = [(e, x) for e, x in exits if x > x_in]
        # 8 % of the passing traffic leaves at each off-ramp; the rest goes to the end.
        share = {e: 0.08 for e, _ in downstream[:-1]}
        share[downstream[-1][0]] = 1.0 - sum(share.values())
        for exit_, frac in share.items():
            flows.append(
                f'<flow id="{entry}__{exit_}" type="human" begin="0" end="600" '
                f'vehsPerHour="{total * frac:.1f}" from="{entry}" to="{exit_}" '
                'departLane="best" departSpeed="max"/>'
            )
    result = _run_sumo(
        tmp_path,
        "\n".join(flows),
        end=600,
        extra=("--fcd-output", str(tmp_path / "fcd.parquet"), "--device.fcd.period", "1",
               "--fcd-output.attributes", "id,lane,pos,speed"),  # fmt: skip
    )
    assert result["inserted"] > 1000
    assert result["teleports"] == 0, result["stderr"][-2000:]
    assert result["collisions"] == 0, result["stderr"][-2000:]
    _check_mainline_coordinate_along_trajectories(tmp_path / "fcd.parquet")


def _check_mainline_coordinate_along_trajectories(fcd: Path) -> None:
    """x(lane, pos) advances by ~v dt along every trajectory, junctions included."""
    coord = default_coordinate()
    table = pd.read_parquet(fcd)
    ids, lanes = (table[c].to_numpy(dtype=str) for c in ("vehicle_id", "vehicle_lane"))
    time, pos, speed = (
        table[c].to_numpy(dtype=float) for c in ("timestep_time", "vehicle_pos", "vehicle_speed")
    )
    x = coord.x_of(lanes, pos)
    on_mainline = ~np.isnan(x)
    assert on_mainline.mean() > 0.8
    order = np.lexsort((time, ids))
    ids, time, x, speed = ids[order], time[order], x[order], speed[order]
    same = (ids[1:] == ids[:-1]) & ~np.isnan(x[1:]) & ~np.isnan(x[:-1])
    dx = np.diff(x)[same]
    expected = (0.5 * (speed[1:] + speed[:-1]) * np.diff(time))[same]
    assert dx.min() > -0.01
    assert np.abs(dx - expected).max() < 1.5  # SUMO's positions vs speeds over a 1 s period
