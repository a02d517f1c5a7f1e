"""The AV fleet: choosing AVs at insertion, observing them, applying commands.

Every ``n = round(1 / p)``-th vehicle inserted, in insertion order over all entries (1-based:
the n-th, 2n-th, ... vehicle SUMO reports as departed), becomes an AV: it gets the AV vehicle
type (its own id and colour), SUMO's speed mode :data:`~.vehicle_types.AV_SPEED_MODE` and the
lane-change mode of the scenario's AV policy. With the policy ``none`` an AV could not leave an
acceleration lane or reach an off-ramp, so only mainline-through vehicles (upstream end to
downstream end) are counted and chosen.

Each step the fleet reads, for all AVs at once, the mainline position ``x``, the speed, the
leader and the bumper-to-bumper gap (``getLeader`` measures from the follower's front + minGap,
so the gap is ``distance + minGap``), and the leader's speed and acceleration. AVs off the
mainline (on a ramp), and AVs on a lane that does not lead along their route (an acceleration
lane that ends, a through lane when the route takes the next off-ramp), are handed back to
SUMO's own driver model (command ``-1``) until they are back on a lane that leads on: the
controller is longitudinal only, and SUMO's lane-change model adapts the speed to find a gap.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

#: How far ahead an AV looks for its leader [m]; beyond it the AV has no leader (s = inf).
LEADER_LOOKAHEAD_M = 250.0


@dataclass
class FleetState:
    """The true state of every AV and its leader in one step (arrays of shape ``(n_av,)``).

    What the AVs' sensors measure of it is the controller's
    :class:`~i24sim.controller.protocol.Observation` (see ``coupling/av/sensing.py``).

    Attributes:
        ids: AV ids.
        x: mainline position [m] (NaN off the mainline).
        v: speed [m/s].
        s: bumper-to-bumper gap to the leader [m] (inf without leader).
        v_l: leader speed [m/s] (NaN without leader).
        a_l: leader acceleration [m/s^2] (NaN without leader).
        leaders: leader ids ("" without leader).
        must_change: the AV's lane does not lead along its route.
        slots: each AV's permanent slot, its index in ``AVFleet.all_ids`` (for per-AV memory
            of the sensing and actuation models).
    """

    ids: list[str]
    x: np.ndarray
    v: np.ndarray
    s: np.ndarray
    v_l: np.ndarray
    a_l: np.ndarray
    leaders: list[str]
    must_change: np.ndarray
    slots: np.ndarray


@dataclass
class AVFleet:
    """AVs of one run.

    Attributes:
        api: ``libsumo`` or ``traci`` module.
        offsets: mainline ``x`` offset per edge id (``MainlineCoordinate.offsets``).
        every: make every ``every``-th inserted vehicle an AV (0: no AVs).
        av_type: AV vehicle type id.
        speed_mode: SUMO speed mode for AVs.
        lane_change_mode: SUMO lane-change mode for AVs.
        min_gap: AV minGap [m] (added to SUMO's leader distance).
        route_lanes: per route id, per edge, the lanes that lead along the route.
        eligible_routes: route ids that may become AVs (None: all).
        counted_type: only vehicles inserted with this type are counted and may become AVs
            (a platoon's leader, for example, has its own type and is never an AV).
        first_index: counted vehicle that becomes the first AV (1-based; 0 = ``every``, so
            the AVs are the ``every``-th, ``2 every``-th, ...; 1 = the first counted vehicle,
            e.g. directly behind a platoon's leader, then every ``every``-th after it).
        dt: simulation step [s] (for the leader acceleration).
        forks: lanes that split into two inside the next junction: lane id -> (lane length
            [m], its internal lanes), see :meth:`i24sim.coupling.sumo.demand.Topology.forks`.
        decel: the AVs' commanded braking bound ``av.decel`` [m/s^2]: the deceleration at
            which stopping points are compared when a diverging leader hides the vehicle on
            the AV's own branch of a fork.
    """

    api: Any
    offsets: dict[str, float]
    every: int
    av_type: str
    speed_mode: int
    lane_change_mode: int
    min_gap: float
    route_lanes: dict[str, dict[str, frozenset[str]]]
    eligible_routes: frozenset[str] | None = None
    counted_type: str = "human"
    first_index: int = 0
    ids: list[str] = field(default_factory=list)
    slots: list[int] = field(default_factory=list)
    all_ids: list[str] = field(default_factory=list)
    _lanes_of: dict[str, dict[str, frozenset[str]]] = field(default_factory=dict)
    counted: int = 0
    chosen: int = 0
    leader_changes: list[tuple[float, str, str, str, float, float]] = field(default_factory=list)
    dt: float = 0.1
    forks: dict[str, tuple[float, tuple[str, ...]]] = field(default_factory=dict)
    decel: float = 3.0
    _last_leader: dict[str, tuple[str, float, float]] = field(default_factory=dict)
    _vias: dict[str, tuple[float, str, str]] = field(default_factory=dict)
    _lane_info: dict[str, dict[str, tuple[float, bool]]] = field(default_factory=dict)
    _bound: tuple | None = None

    def admit(self, departed: list[str] | tuple[str, ...]) -> None:
        """Count newly inserted vehicles and turn every ``every``-th into an AV."""
        if not self.every:
            return
        veh = self.api.vehicle
        for vid in departed:
            if veh.getTypeID(vid) != self.counted_type:
                continue
            route = veh.getRouteID(vid)
            if self.eligible_routes is not None and route not in self.eligible_routes:
                continue
            self.counted += 1
            first = self.first_index or self.every
            if self.counted < first or (self.counted - first) % self.every:
                continue
            self.take_over(vid)
            self.ids.append(vid)
            self.slots.append(len(self.all_ids))
            self.all_ids.append(vid)
            self._lanes_of[vid] = self.route_lanes.get(route, {})
            self._lane_info[vid] = {}
            self.chosen += 1

    def take_over(self, vid: str) -> None:
        """Make vehicle ``vid`` an AV in SUMO: its type, speed mode and lane-change mode."""
        veh = self.api.vehicle
        veh.setType(vid, self.av_type)
        veh.setSpeedMode(vid, self.speed_mode)
        veh.setLaneChangeMode(vid, self.lane_change_mode)

    def drop(self, arrived: list[str] | tuple[str, ...]) -> None:
        """Forget AVs that left the network."""
        if arrived and self.ids:
            gone = set(arrived)
            if gone.isdisjoint(self.ids):
                return
            kept = [(v, k) for v, k in zip(self.ids, self.slots, strict=True) if v not in gone]
            self.ids = [v for v, _ in kept]
            self.slots = [k for _, k in kept]
            for v in gone:
                self._last_leader.pop(v, None)
                self._lanes_of.pop(v, None)
                self._lane_info.pop(v, None)

    def observe(self, t: float) -> FleetState:
        """State of every AV (one batch of getters) and leader-change bookkeeping.

        Five libsumo calls per AV: lane, lane position, speed, leader, leader speed. The
        leader's acceleration is its speed change over the last step, ``(v_l(t) - v_l(t -
        dt)) / dt``, when the AV had the same leader one step earlier (what SUMO's
        ``getAcceleration`` returns, without the call, and including any change a step hook
        made to the leader's speed); only for a new leader is ``getAcceleration`` asked.
        """
        get_lane, get_pos, get_speed, get_leader, get_accel = self._getters()
        # per-AV values in Python lists, one array each at the end (cheaper than item writes)
        x: list[float] = []
        v: list[float] = []
        s: list[float] = []
        v_l: list[float] = []
        a_l: list[float] = []
        leaders: list[str] = []
        must_change: list[bool] = []
        last = self._last_leader
        lane_info = self._lane_info
        inv_dt = 1.0 / self.dt if self.dt > 0 else 0.0
        min_gap = self.min_gap
        forks = self.forks
        inf, nan = np.inf, np.nan
        for vid in self.ids:
            lane = get_lane(vid)
            info = lane_info[vid].get(lane)
            if info is None:
                info = self._describe_lane(vid, lane)
            pos = get_pos(vid)
            x.append(info[0] + pos)
            must_change.append(info[1])
            v.append(get_speed(vid))
            lid, dist = get_leader(vid, LEADER_LOOKAHEAD_M) or ("", 0.0)
            gap = dist + min_gap if lid else inf
            if lane in forks:
                lid, gap = self._fork_leader(vid, lane, pos, lid, gap)
            elif lane[:1] == ":" and lane in self._fork_of_via():
                # inside the fork's junction: its start is ``pos`` behind the AV's front
                vias = forks[self._vias[lane][2]][1]
                lid, gap = self._in_junction(vid, vias, -pos, lid, gap)
            prev = last.get(vid)
            leaders.append(lid)
            if lid:
                s.append(gap)
                speed = get_speed(lid)
                v_l.append(speed)
                if prev is not None and prev[0] == lid and inv_dt:
                    a_l.append((speed - prev[2]) * inv_dt)
                else:
                    a_l.append(get_accel(lid))
            else:
                speed = inf
                s.append(inf)
                v_l.append(nan)
                a_l.append(nan)
            last[vid] = (lid, gap, speed)
            if prev is not None and prev[0] != lid:
                self.leader_changes.append((t, vid, prev[0], lid, prev[1], gap))
        slots = np.array(self.slots, dtype=np.int64)
        floats = (np.array(values, dtype=float) for values in (x, v, s, v_l, a_l))
        return FleetState(list(self.ids), *floats, leaders, np.array(must_change, bool), slots)

    def _getters(self) -> tuple:
        """The five per-AV getters, bound once (libsumo's compiled functions when available).

        libsumo's public ``vehicle.getX`` are Python wrappers around ``_libsumo.vehicle_getX``;
        calling the compiled function directly halves the cost of a getter. Over TraCI
        (``--gui``) the public functions are used.
        """
        if self._bound is None:
            veh = self.api.vehicle
            raw = getattr(self.api, "_libsumo", None)

            def pick(name: str):
                return getattr(raw, f"vehicle_{name}", None) or getattr(veh, name)

            self._bound = tuple(
                pick(name) for name in ("getLaneID", "getLanePosition", "getSpeed", "getLeader")
            ) + (veh.getAcceleration,)
        return self._bound

    def _fork_leader(
        self, vid: str, lane: str, pos: float, lid: str, gap: float
    ) -> tuple[str, float]:
        """The nearer of ``getLeader``'s leader and any vehicle inside the fork's junction.

        Where one lane splits into two (the start of a 5th lane), SUMO's ``getLeader`` stops
        reporting a vehicle on the sibling internal lane a few metres into the junction, but
        the two internal lanes still overlap there: an AV whose leader stopped on the other
        branch drove into it (a junction collision in the lane-change study). So ahead of a
        fork every vehicle inside its junction counts as a leader candidate
        (:meth:`_in_junction`); ``gap`` [m] is bumper to bumper, like ``getLeader``'s distance
        plus minGap.
        """
        length, vias = self.forks[lane]
        remaining = length - pos
        if remaining > LEADER_LOOKAHEAD_M:
            return lid, gap
        lid, gap = self._in_junction(vid, vias, remaining, lid, gap)
        if lid:
            lid, gap = self._past_diverging(vid, lane, pos, lid, gap)
        return lid, gap

    def _fork_of_via(self) -> dict[str, tuple[float, str, str]]:
        """Each fork's internal lane -> (its length [m], the lane after it, the fork's lane)."""
        if not self._vias and self.forks:
            lane_api = self.api.lane
            for fork, (_, vias) in self.forks.items():
                for via in vias:
                    after = lane_api.getLinks(via)[0][0]
                    self._vias[via] = (lane_api.getLength(via), after, fork)
        return self._vias

    def _fork_lanes(self, lane: str) -> set[str]:
        """The fork's internal lanes and the lanes after them (where a rear can still be inside)."""
        geometry = self._fork_of_via()
        vias = self.forks[lane][1]
        return {*vias, *(geometry[via][1] for via in vias)}

    def _in_junction(
        self, vid: str, vias: tuple[str, ...], remaining: float, lid: str, gap: float
    ) -> tuple[str, float]:
        """The nearer of ``(lid, gap)`` and every vehicle ahead with its rear inside the junction.

        Inside the junction: on one of the fork's internal lanes ``vias``, or already on the
        lane after one with its rear still on it (SUMO lists a vehicle on the lane of its
        front only; a car stopped just past the fork on the other branch overlaps the AV's
        internal lane: the junction collision of a bottleneck run). ``remaining`` [m]: from
        the AV's front to the junction's start (negative inside it). Vehicles whose front is
        not ahead of the AV's are its followers, not leaders.
        """
        veh = self.api.vehicle
        on_lane = self.api.lane.getLastStepVehicleIDs
        geometry = self._fork_of_via()
        for via in vias:
            via_length, after = geometry[via][0], geometry[via][1]
            for on, offset in ((via, remaining), (after, remaining + via_length)):
                for other in on_lane(on):
                    if other == vid or other == lid:
                        continue
                    front = offset + veh.getLanePosition(other)
                    rear = front - veh.getLength(other)
                    if front <= 0.0 or (on == after and rear >= offset):
                        continue  # behind the AV's front, or wholly past the junction
                    if rear < gap:
                        lid, gap = other, max(rear, 0.0)
        return lid, gap

    def _past_diverging(
        self, vid: str, lane: str, pos: float, lid: str, gap: float
    ) -> tuple[str, float]:
        """The vehicle on the AV's own branch when it constrains more than a diverging leader.

        A leader that takes the other branch of the fork (an exit-bound car ahead of a through
        AV) hides the vehicle the AV will follow after the fork; without this the AV finds that
        vehicle only when the diverging leader has left its path (a cut-out). The nearest
        vehicle on the AV's branch (ahead on ``lane`` taking the AV's internal lane, on that
        internal lane, or on the lane after it) replaces the leader when its stopping point
        ``s + v^2 / (2 b)`` (``b`` = :attr:`decel`) is nearer. Returns ``(id, gap
        [m])``.
        """
        veh = self.api.vehicle
        links = veh.getNextLinks(vid)
        if not links:
            return lid, gap
        branch, via, via_len = links[0][0], links[0][4], links[0][7]
        remaining = self.forks[lane][0] - pos
        lead_lane = veh.getLaneID(lid)
        if lead_lane == lane:
            lead_links = veh.getNextLinks(lid)
            if not lead_links or lead_links[0][4] == via:
                return lid, gap
        elif lead_lane in (via, branch) or lead_lane not in self._fork_lanes(lane):
            return lid, gap  # on the AV's branch already (or beyond the junction)
        best, best_gap = "", LEADER_LOOKAHEAD_M
        for other in self.api.lane.getLastStepVehicleIDs(lane):
            ahead = veh.getLanePosition(other) - veh.getLength(other) - pos
            if other in (vid, lid) or ahead < 0 or ahead >= best_gap:
                continue
            nxt = veh.getNextLinks(other)
            if nxt and nxt[0][4] == via:
                best, best_gap = other, ahead
        for on, offset in ((via, remaining), (branch, remaining + via_len)):
            for other in self.api.lane.getLastStepVehicleIDs(on):
                ahead = offset + veh.getLanePosition(other) - veh.getLength(other)
                if other != vid and ahead < best_gap:
                    best, best_gap = other, ahead
        if not best:
            return lid, gap
        b2 = 2.0 * self.decel
        if best_gap + veh.getSpeed(best) ** 2 / b2 < gap + veh.getSpeed(lid) ** 2 / b2:
            return best, max(best_gap, 0.0)
        return lid, gap

    def _describe_lane(self, vid: str, lane: str) -> tuple[float, bool]:
        """Mainline offset [m] of ``lane``'s edge and whether ``lane`` fails ``vid``'s route.

        The offset is NaN off the mainline; the result is cached per AV and lane.
        """
        edge = lane[: lane.rfind("_")]
        good = self._lanes_of[vid].get(edge)
        info = (self.offsets.get(edge, np.nan), good is not None and lane not in good)
        self._lane_info[vid][lane] = info
        return info

    def actuate(self, ids: list[str], command: np.ndarray) -> None:
        """Apply speed commands [m/s]; ``-1`` (or NaN) hands the AV back to SUMO's model."""
        raw = getattr(self.api, "_libsumo", None)
        set_speed = getattr(raw, "vehicle_setSpeed", None) or self.api.vehicle.setSpeed
        for vid, value in zip(ids, command.tolist(), strict=True):
            set_speed(vid, value if value == value and value >= 0 else -1.0)
