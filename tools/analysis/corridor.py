"""The edges beyond the stretch: where and when the downstream bottleneck breaks down, how deep.

With ``boundary.kind = "bottleneck"`` the network continues into the real downstream corridor
(``sumo_net/sources/i24_downstream.toml``), whose merges produce the queue. Its edges are not
on the mainline coordinate, so the traffic metrics never see them; this module reads their FCD
rows (the edges a run folder's ``mainline.json`` lists under ``beyond``) into a 5-min x edge
table of mean speeds, finds the first breakdown (the first window and edge below
:data:`~.traffic.BREAKDOWN_SPEED_MS`) and measures the queue's speed where TDOT's radar reports
20-30 mph in the AM peak (MM 56.0-56.7, :data:`RADAR_MM`). Runs without a corridor (the
boundary edge only) give an empty table.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow.compute as pc
import pyarrow.parquet as pq

from i24sim.coupling.execution.run_folder import FCD, MAINLINE, RunFolder
from i24sim.sumo_net.coordinate import MainlineCoordinate
from i24sim.sumo_net.info import beyond_table

from .traffic import BREAKDOWN_SPEED_MS, WINDOW_S

#: Mile markers of the TDOT RDS stations that report 20-30 mph from about 06:00 to 09:00
#: (docs/validation.md, "where congestion first appears"): the queue's speed is measured on the
#: corridor edges that start between them [mi].
RADAR_MM = (56.0, 56.8)


@dataclass(frozen=True)
class CorridorSpeeds:
    """Mean speeds on the edges beyond the stretch.

    Attributes:
        speeds: 5-min windows (index: window start [s]) x edges in driving order [m/s].
        mm: each edge's source mile marker [mi] (NaN: none).
        first_breakdown: ``(edge, window start [s])`` of the first 5-min mean below
            :data:`~.traffic.BREAKDOWN_SPEED_MS`, warm-up included (the queue forms in it;
            None: none).
        radar_speed_ms: median over the congested windows after the warm-up of the mean
            speed on the edges in :data:`RADAR_MM` [m/s] (NaN: no corridor or no congested
            window).
    """

    speeds: pd.DataFrame
    mm: dict[str, float]
    first_breakdown: tuple[str, float] | None
    radar_speed_ms: float


def _beyond_of_net(net: Path) -> list[dict]:
    """``mainline.json``'s ``beyond`` for a run folder written before it had one."""
    return beyond_table(MainlineCoordinate.from_net(net)) if net.is_file() else []


def corridor_speeds(folder: Path, warmup_s: float = 0.0) -> CorridorSpeeds:
    """The corridor table of one run folder (``warmup_s`` [s]: where the radar speed starts)."""
    run = RunFolder(folder)
    mainline = run.json(MAINLINE)
    beyond = mainline["beyond"] if "beyond" in mainline else _beyond_of_net(Path(mainline["net"]))
    edges = [b["edge"] for b in beyond]
    mm = {b["edge"]: (math.nan if b.get("mm") is None else float(b["mm"])) for b in beyond}
    empty = CorridorSpeeds(pd.DataFrame(columns=edges, dtype=float), mm, None, math.nan)
    if not any(np.isfinite(list(mm.values()))):
        return empty  # the boundary edge: no corridor
    table = pq.read_table(run.file(FCD), columns=["timestep_time", "vehicle_speed",
                                                  "vehicle_lane"])  # fmt: skip
    lanes = table.column("vehicle_lane").dictionary_encode().combine_chunks()
    names = pd.Series(lanes.dictionary.to_pylist(), dtype=object)
    edge_of = names.str.rsplit("_", n=1).str[0].to_numpy(object)
    codes = pc.fill_null(lanes.indices, -1).to_numpy(zero_copy_only=False)
    on = np.isin(np.append(edge_of, None)[codes], edges)
    time = table.column("timestep_time").to_numpy()[on]
    frame = pd.DataFrame({
        "window": np.floor(time / WINDOW_S) * WINDOW_S,
        "edge": np.append(edge_of, None)[codes][on],
        "speed": table.column("vehicle_speed").to_numpy()[on],
    })  # fmt: skip
    if frame.empty:
        return empty
    speeds = frame.groupby(["window", "edge"])["speed"].mean().unstack().reindex(columns=edges)
    first = None
    slow = speeds < BREAKDOWN_SPEED_MS
    if slow.to_numpy().any():
        row = int(np.flatnonzero(slow.any(axis=1).to_numpy())[0])
        # the most downstream slow edge of that window: where the queue starts
        edge = [e for e in edges if slow.iloc[row][e]][-1]
        first = (edge, float(speeds.index[row]))
    radar = [e for e in edges if RADAR_MM[0] <= mm[e] <= RADAR_MM[1]]
    at_radar = speeds[radar].mean(axis=1) if radar else pd.Series(dtype=float)
    congested = at_radar[(at_radar < BREAKDOWN_SPEED_MS) & (at_radar.index >= warmup_s)]
    return CorridorSpeeds(speeds, mm, first,
                          float(congested.median()) if len(congested) else math.nan)  # fmt: skip
