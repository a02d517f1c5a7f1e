"""Demand: AM-peak flows from every entry to every exit downstream, as SUMO routes and flows.

Traffic enters at the upstream end and on every on-ramp. At each off-ramp a share of the
mainline traffic passing it leaves (``demand.off_ramp_share``); what is left at the end leaves
at the downstream end. So a vehicle entering at ``x_in`` takes exit ``k`` with probability
``share_k * prod_{j < k} (1 - share_j)`` over the off-ramps downstream of it. Peak flows are
multiplied by a piecewise-linear time profile (ramp-up, peak, ramp-down) and written as flows
that are constant over ``demand.profile_step_s``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from i24sim.scenarios.schema import Demand, ScenarioError
from i24sim.sumo_net.coordinate import MainlineCoordinate
from i24sim.sumo_net.info import RampInfo, beyond_table, read_net


@dataclass(frozen=True)
class Topology:
    """Entries, exits and routes of a freeway network.

    Attributes:
        coord: the mainline coordinate.
        ramps: the ramps in driving order.
    """

    coord: MainlineCoordinate
    ramps: tuple[RampInfo, ...]

    @property
    def upstream(self) -> str:
        """Edge where mainline traffic enters."""
        return self.coord.edges[0]

    @property
    def downstream(self) -> str:
        """Last mainline edge (where through traffic leaves)."""
        return self.coord.edges[-1]

    @property
    def on_ramps(self) -> tuple[RampInfo, ...]:
        """On-ramps in driving order."""
        return tuple(r for r in self.ramps if r.kind == "on")

    @property
    def off_ramps(self) -> tuple[RampInfo, ...]:
        """Off-ramps in driving order."""
        return tuple(r for r in self.ramps if r.kind == "off")

    def lanes_along(self, edges: tuple[str, ...]) -> dict[str, frozenset[str]]:
        """For each edge of a route, the lanes that connect to the route's next edge.

        A vehicle on any other lane of the edge must change lanes to follow its route (an
        acceleration lane that ends, a through lane when the route takes an off-ramp).
        """
        net = read_net(self.coord.net_path)
        good: dict[str, frozenset[str]] = {}
        for here, nxt in zip(edges, edges[1:], strict=False):
            edge = net.getEdge(here)
            good[here] = frozenset(
                lane.getID()
                for lane in edge.getLanes()
                if any(c.getTo().getID() == nxt for c in lane.getOutgoing())
            )
        return good

    def forks(self) -> dict[str, tuple[float, tuple[str, ...]]]:
        """Mainline lanes that split into two lanes inside the next junction.

        Lane id -> (lane length [m], ids of its internal lanes). These are where a 5th lane
        starts: the two internal lanes leave from the same lane and overlap for a few metres.
        """
        net = read_net(self.coord.net_path)
        out: dict[str, tuple[float, tuple[str, ...]]] = {}
        for edge in self.coord.edges:
            for lane in net.getEdge(edge).getLanes():
                vias = tuple(sorted({c.getViaLaneID() for c in lane.getOutgoing()} - {""}))
                if len(vias) > 1:
                    out[lane.getID()] = (lane.getLength(), vias)
        return out

    def route(self, entry: str, exit_: str) -> tuple[str, ...]:
        """Edges from an entry (upstream edge or on-ramp) to an exit (off-ramp or the end).

        The mainline and the edges beyond it (the boundary edge, or the bottleneck network's
        corridor with its own ramps) are one chain; leaving at the end drives all of it.
        """
        ramps = {r.id: r for r in self.ramps}
        beyond = beyond_table(self.coord)
        edges = (*self.coord.edges, *(b["edge"] for b in beyond))
        starts = np.concatenate([self.coord.edge_start, [b["x_start"] for b in beyond]])
        lengths = np.concatenate([self.coord.edge_length, [b["length_m"] for b in beyond]])
        x_in = ramps[entry].x if entry in ramps else 0.0
        x_out = ramps[exit_].x if exit_ in ramps else np.inf
        chain = [e for e, a, n in zip(edges, starts, lengths, strict=True)
                 if a >= x_in - 1.0 and a + n <= x_out + 1.0]  # fmt: skip
        return ((entry,) if entry in ramps else ()) + tuple(chain) + ((exit_,) if exit_ in ramps
                                                                       else ())  # fmt: skip


@dataclass(frozen=True)
class Flow:
    """One SUMO flow: constant rate on one route over ``[begin, end)``.

    Attributes:
        id: flow id.
        route: route id.
        begin: start time [s].
        end: end time [s].
        vph: rate [veh/h].
    """

    id: str
    route: str
    begin: float
    end: float
    vph: float


def profile_factor(profile: list, t: np.ndarray | float) -> np.ndarray:
    """Demand multiplier at time ``t`` [s] (piecewise linear, constant beyond the ends)."""
    times = np.array([p[0] for p in profile], float)
    factors = np.array([p[1] for p in profile], float)
    return np.interp(t, times, factors)


def exit_probabilities(topo: Topology, demand: Demand, x_in: float) -> dict[str, float]:
    """Probability of each exit downstream of ``x_in`` [m] for a vehicle entering there."""
    probs: dict[str, float] = {}
    staying = 1.0
    for ramp in topo.off_ramps:
        if ramp.x <= x_in:
            continue
        share = demand.off_ramp_share.get(ramp.id, 0.0)
        probs[ramp.id] = staying * share
        staying *= 1.0 - share
    probs[topo.downstream] = staying
    return probs


def check_demand(topo: Topology, demand: Demand, where: str) -> None:
    """Reject ramp ids the network does not have (one line naming the key)."""
    for table, ramps in (("on_ramp_vph", topo.on_ramps), ("off_ramp_share", topo.off_ramps)):
        known = {r.id for r in ramps}
        for key in getattr(demand, table):
            if key not in known:
                raise ScenarioError(
                    f"{where}: demand.{table}.{key}: no such ramp in the network "
                    f"(allowed: {', '.join(sorted(known))})"
                )


def build_flows(
    topo: Topology, demand: Demand, horizon_s: float
) -> tuple[dict[str, tuple[str, ...]], list[Flow]]:
    """Routes (id -> edges) and flows for the whole horizon [s]."""
    entries = [(topo.upstream, 0.0, demand.upstream_vph)] + [
        (r.id, r.x, demand.on_ramp_vph.get(r.id, 0.0)) for r in topo.on_ramps
    ]
    routes: dict[str, tuple[str, ...]] = {}
    flows: list[Flow] = []
    step = demand.profile_step_s
    begins = np.arange(0.0, horizon_s, step)
    for entry, x_in, peak in entries:
        if peak <= 0:
            continue
        for exit_, prob in exit_probabilities(topo, demand, x_in).items():
            if prob <= 0:
                continue
            rid = f"{entry}__{exit_}"
            routes[rid] = topo.route(entry, exit_)
            for k, begin in enumerate(begins):
                end = min(begin + step, horizon_s)
                vph = peak * prob * float(profile_factor(demand.profile, (begin + end) / 2))
                if vph > 0:
                    flows.append(Flow(f"{rid}.{k:03d}", rid, float(begin), float(end), vph))
    return routes, flows
