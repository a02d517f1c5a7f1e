"""At a lane fork, an AV sees past a leader that takes the other branch (the n05 cut-out case)."""

from __future__ import annotations

import pytest

from i24sim.coupling.av.fleet import AVFleet
from i24sim.coupling.sumo.demand import Topology
from i24sim.sumo_net.coordinate import default_coordinate
from i24sim.sumo_net.info import summarize

libsumo = pytest.importorskip("libsumo")

ROUTES = """<routes>
<vType id="h" accel="1.3" decel="2.0" emergencyDecel="9" tau="1.0" minGap="2.0" length="5"
       speedFactor="1" laneChangeModel="LC2013"/>
<route id="through" edges="ml05 ml06 ml07"/>
<route id="exit" edges="ml05 ml06 x62_off"/>
</routes>
"""


def _fleet(forks) -> AVFleet:
    fleet = AVFleet(libsumo, {}, 1, "h", 31, 0, 2.0, {}, forks=forks)
    fleet.ids, fleet.slots, fleet.all_ids = ["av"], [0], ["av"]
    fleet._lanes_of["av"], fleet._lane_info["av"] = {}, {}
    return fleet


def test_av_sees_the_slow_vehicle_on_its_branch_behind_an_exiting_leader(tmp_path):
    """n05: lane ml05_0 splits into ml06_0 (Exit 62) and ml06_1 (through).

    An exit-bound car 25 m ahead of a through AV hides a through car crawling at 1 m/s on
    ml06_1. SUMO's getLeader reports the exit-bound car until it is ~5 m into its internal lane;
    the fleet reports the crawling car as soon as its stopping point is the nearer one.
    """
    coord = default_coordinate()
    forks = Topology(coord, summarize(coord).ramps).forks()
    assert forks["ml05_0"][1] == (":n05_0_0", ":n05_0_1")
    length = forks["ml05_0"][0]
    (tmp_path / "r.rou.xml").write_text(ROUTES)
    libsumo.start(["sumo", "-n", str(coord.net_path), "-r", str(tmp_path / "r.rou.xml"),
                   "--step-length", "0.1", "--no-step-log", "--no-warnings"])  # fmt: skip
    try:
        veh = libsumo.vehicle
        veh.add(
            "slow", "through", typeID="h", departLane="1", departPos=str(length), departSpeed="1"
        )
        veh.add("exiting", "exit", typeID="h", departLane="0", departPos="1600", departSpeed="16")
        veh.add("av", "through", typeID="h", departLane="0", departPos="1575", departSpeed="16")
        veh.moveTo("slow", "ml06_1", 10.0)
        for vid in ("slow", "exiting", "av"):
            veh.setLaneChangeMode(vid, 0)
        veh.setSpeedMode("slow", 0)
        fleet = _fleet(forks)
        seen = []
        for _ in range(100):
            libsumo.simulationStep()
            veh.setSpeed("slow", 1.0)
            state = fleet.observe(libsumo.simulation.getTime())
            sumo_leader = (veh.getLeader("av", 250.0) or ("", 0.0))[0]
            seen.append((state.leaders[0], sumo_leader, veh.getLaneID("exiting"), state.s[0]))
    finally:
        libsumo.close()
    first = next(k for k, row in enumerate(seen) if row[0] == "slow")
    assert seen[first][2] == "ml05_0"  # while the exit-bound car is still in the AV's lane
    assert seen[first][1] == "exiting"  # ... and SUMO's getLeader still reports it
    assert all(row[0] == "slow" for row in seen[first:])
    sumo_first = next(k for k, row in enumerate(seen) if row[1] == "slow")
    assert sumo_first - first >= 10  # at least 1 s before getLeader
    assert seen[first][3] > seen[sumo_first][3] + 10.0  # [m]
    assert seen[0][0] == "exiting"  # far from the fork the exit-bound car constrains more


def test_av_inside_the_junction_sees_a_car_stopped_just_past_the_other_branch(tmp_path):
    """n05 again, the junction collision of a bottleneck run (seed 1, t = 3790 s).

    A through car stopped on ml06_1 with its rear still over the junction (on ``:n05_0_1``,
    which overlaps ``:n05_0_0``); an exit-bound AV drives into the junction on ``:n05_0_0``.
    SUMO's getLeader lists neither the car (its front is past the junction, on the other
    branch) nor anyone else from inside the junction; the fleet reports the car, from the fork's
    lane to inside the junction, its gap shrinking as the AV approaches.
    """
    coord = default_coordinate()
    forks = Topology(coord, summarize(coord).ramps).forks()
    length = forks["ml05_0"][0]
    (tmp_path / "r.rou.xml").write_text(ROUTES)
    libsumo.start(["sumo", "-n", str(coord.net_path), "-r", str(tmp_path / "r.rou.xml"),
                   "--step-length", "0.1", "--no-step-log", "--no-warnings",
                   "--collision.action", "none"])  # fmt: skip
    try:
        veh = libsumo.vehicle
        veh.add("stopped", "through", typeID="h", departLane="1", departPos=str(length),
                departSpeed="0")  # fmt: skip
        veh.add("av", "exit", typeID="h", departLane="0", departPos=str(length - 30),
                departSpeed="4")  # fmt: skip
        libsumo.simulationStep()
        veh.moveTo("stopped", "ml06_1", 2.0)  # rear 3 m back over the junction
        for vid in ("stopped", "av"):
            veh.setLaneChangeMode(vid, 0)
            veh.setSpeedMode(vid, 0)
        fleet = _fleet(forks)
        seen = []
        for _ in range(90):
            veh.setSpeed("stopped", 0.0)
            veh.setSpeed("av", 4.0)
            libsumo.simulationStep()
            state = fleet.observe(libsumo.simulation.getTime())
            sumo_leader = (veh.getLeader("av", 250.0) or ("", 0.0))[0]
            seen.append((veh.getLaneID("av"), state.leaders[0], state.s[0], sumo_leader,
                         veh.getLanePosition("av")))  # fmt: skip
    finally:
        libsumo.close()
    inside = [row for row in seen if row[0] == ":n05_0_0" and row[4] < 5.0]
    assert inside and all(row[1] == "stopped" for row in inside)
    assert any(row[3] != "stopped" for row in inside)  # SUMO's getLeader misses it there
    approach = [row for row in seen if row[0] == "ml05_0"]
    assert approach and all(row[1] == "stopped" for row in approach)
    # bumper to bumper: junction length 8.21 m + 2 m on ml06_1 - 5 m of car = 5.21 m past the
    # fork lane's end, minus what the AV has left of its lane / has driven into the junction
    for lane, _, gap, _, pos in seen:
        expected = (length - pos if lane == "ml05_0" else -pos) + 8.21 + 2.0 - 5.0
        if lane in ("ml05_0", ":n05_0_0") and expected > 0:
            assert gap == pytest.approx(expected, abs=0.05), (lane, pos)
