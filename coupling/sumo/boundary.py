"""The downstream boundary that imposes the AM-peak queue (see docs/congestion.md).

The real AM queue on I-24 westbound spills back from downstream (toward Nashville) and its
stop-and-go waves travel upstream through the study stretch. The network ends in a boundary
edge beyond the stretch (``sumo_net``: ``boundary``, 1 km); with ``boundary.kind =
"speed_series"`` its lanes get a variable speed limit that replays a congested speed series —
a real I-24 trace (CIRCLES CSV, the data the paper's leaders come from) or the seeded synthetic
stop-and-go generator — so vehicles leave the stretch at the speed of the queue downstream.
The replay is a plain SUMO ``variableSpeedSign``: it costs nothing per step and runs the same
in ``sumo`` alone. With ``boundary.kind = "bottleneck"`` nothing is imposed: the run's network
continues into the real downstream corridor (``sumo_net/sources/i24_downstream.toml``), whose
merges produce the queue.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from i24sim.coupling.sumo.leader_series import load_circles_csv, synthetic_leader
from i24sim.scenarios.schema import Boundary, Scenario, ScenarioError
from i24sim.sumo_net.coordinate import MainlineCoordinate
from i24sim.sumo_net.info import beyond_edges, read_net, summarize


def boundary_series(
    boundary: Boundary, horizon_s: float, seed: int, source: str = "", limit_ms: float = 31.29
) -> tuple[np.ndarray, np.ndarray]:
    """Times [s] (from the simulation start) and speed limits [m/s] of the replay."""
    duration = max(horizon_s - boundary.start_s, boundary.update_s)
    if boundary.series == "synthetic":
        t, v = synthetic_leader(boundary.severity, duration, seed, dt=boundary.update_s,
                                cruise_ms=boundary.cruise_ms or None,
                                mean_interval_s=boundary.interval_s or None)  # fmt: skip
    else:
        path = Path(boundary.series)
        if not path.is_absolute() and source:
            path = Path(source).parent / path
        t, v = load_circles_csv(path)
        step = np.arange(0.0, min(duration, float(t[-1])) + 1e-9, boundary.update_s)
        t, v = step, np.interp(step, t, v)
    # The replay starts from the road's own limit and never changes faster than drivers can.
    v = np.concatenate([[limit_ms], np.maximum(v, boundary.min_speed_ms)])
    v = drivable(v, boundary.update_s, boundary.max_decel, boundary.max_accel)
    return boundary.start_s + np.arange(len(v)) * boundary.update_s, v


def drivable(v: np.ndarray, dt: float, max_decel: float, max_accel: float) -> np.ndarray:
    """The series with its rate of change limited to ``[-max_decel, max_accel]`` [m/s^2].

    A variable speed limit that drops faster than drivers brake would make every vehicle on
    the boundary edge brake at its emergency deceleration; the queue downstream never does.
    """
    out = np.empty_like(v)
    out[0] = v[0]
    down, up = max_decel * dt, max_accel * dt
    for k in range(1, len(v)):
        out[k] = out[k - 1] + min(max(v[k] - out[k - 1], -down), up)
    return out


def boundary_lanes(coord: MainlineCoordinate) -> list[str]:
    """Lanes of the boundary edge(s) beyond the mainline's downstream end."""
    net = read_net(coord.net_path)
    edges = [e for e in net.getEdges() if e.getParam("i24sim.role") == "boundary"]
    return [lane.getID() for e in edges for lane in e.getLanes()]


def boundary_additional(scenario: Scenario, coord: MainlineCoordinate) -> str | None:
    """SUMO additional-file content of the boundary, or ``None`` without one."""
    b = scenario.boundary
    if b.kind == "bottleneck":  # produced by the corridor's merges: nothing to impose
        if not beyond_edges(coord)[0] or not any(
            r.x > coord.length for r in summarize(coord).ramps
        ):
            raise ScenarioError(
                f"{scenario.source}: boundary.kind = bottleneck: the network has no downstream"
                " corridor (leave simulation.net empty for the committed bottleneck network)"
            )
        return None
    if b.kind == "none":
        return None
    lanes = boundary_lanes(coord)
    if not lanes:
        raise ScenarioError(
            f"{scenario.source}: boundary.kind = {b.kind}: the network has no boundary edge"
        )
    limit = read_net(coord.net_path).getLane(lanes[0]).getSpeed()
    t, v = boundary_series(b, scenario.simulation.horizon_s, scenario.seed, scenario.source, limit)
    keep = np.zeros(len(v), bool)  # write a step only where the limit moved by 0.05 m/s
    last = -1.0
    for k, vk in enumerate(v):
        if abs(vk - last) >= 0.05:
            keep[k], last = True, vk
    t, v = t[keep], v[keep]
    steps = "\n".join(
        f'        <step time="{ti:.1f}" speed="{vi:.2f}"/>' for ti, vi in zip(t, v, strict=True)
    )
    return (
        "<additional>\n"
        f'    <variableSpeedSign id="downstream_queue" lanes="{" ".join(lanes)}">\n'
        f"{steps}\n"
        "    </variableSpeedSign>\n"
        "</additional>\n"
    )
