"""The downstream corridor: its facts table, and the bottleneck network built from it."""

from __future__ import annotations

import numpy as np
import pytest

from i24sim.sumo_net.coordinate import MainlineCoordinate, default_coordinate
from i24sim.sumo_net.downstream import DEFAULT_CORRIDOR, load_corridor
from i24sim.sumo_net.errors import NetSourceError
from i24sim.sumo_net.facts import load_facts
from i24sim.sumo_net.info import beyond_edges, read_net, summarize
from i24sim.sumo_net.paths import BOTTLENECK_NET
from i24sim.tools.cli import main


def test_the_corridor_table_has_the_sources_edges_and_ramps():
    c = load_corridor()
    assert [e.lanes for e in c.edges] == [4, 5, 6, 5, 4, 5, 4]
    # the source's lengths downstream of the stitch (E0's remaining 491 m split 100 + 391)
    assert [e.length_m for e in c.edges] == [100.0, 391.0, 164.2, 1332.2, 504.8, 410.2, 2317.4]
    assert [(r.id, r.kind, r.length_m) for r in c.ramps] == [
        ("x57_on", "on", 348.5), ("x56_off", "off", 235.1), ("x56_on", "on", 349.0)
    ]  # fmt: skip
    assert c.speed_limit_ms == 31.29
    mms = [e.mm for e in c.edges]
    assert mms == sorted(mms, reverse=True)  # westbound: mile markers decrease


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (lambda t: t.replace("lanes = 6", "lanes = 9"), r"edge\[2\]: lanes = 9"),
        (lambda t: t.replace("length_m = 164.2", "lenght_m = 164.2"), "unknown key.*lenght_m"),
        (lambda t: t.replace('id = "ds3"', 'id = "ds2"'), "duplicate id.*ds2"),
        (lambda t: t.replace("lanes = 4                    # [S] E5", "lanes = 5"),
         "edge ds3: the edge after a ramp edge must have one lane less"),
        (lambda t: t.replace("speed_limit_ms = 31.29", ""), "corridor: missing 'speed_limit_ms'"),
    ],
)  # fmt: skip
def test_bad_corridor_tables_are_one_line_errors(tmp_path, edit, message):
    path = tmp_path / "corridor.toml"
    path.write_text(edit(DEFAULT_CORRIDOR.read_text()))
    with pytest.raises(NetSourceError, match=message) as err:
        load_corridor(path)
    assert str(path) in str(err.value) and "\\n" not in str(err.value)


def _bottleneck_coordinate() -> MainlineCoordinate:
    facts = load_facts()
    return MainlineCoordinate.from_net(BOTTLENECK_NET, facts.scale, facts.s_start, facts.length)


def test_the_bottleneck_net_keeps_the_stretch_and_continues_it():
    coord, plain = _bottleneck_coordinate(), default_coordinate()
    assert coord.edges == plain.edges and coord.offsets == plain.offsets
    assert coord.length == plain.length
    ids, starts = beyond_edges(coord)
    assert ids == tuple(e.id for e in load_corridor().edges)
    assert starts[0] == coord.length and np.all(np.diff(starts) > 0)
    assert beyond_edges(plain)[0] == ("boundary",)
    net = read_net(BOTTLENECK_NET)
    lanes = {e: net.getEdge(e).getLaneNumber() for e in ids}
    assert lanes == {"ds0": 4, "ds1": 5, "ds2": 6, "ds3": 5, "ds4": 4, "ds5": 5, "ds6": 4}
    # the acceleration lanes dead-end; the off-ramp leaves the right lane
    assert not net.getEdge("ds2").getLanes()[0].getOutgoing()
    assert not net.getEdge("ds5").getLanes()[0].getOutgoing()
    right = net.getEdge("ds3").getLanes()[0].getOutgoing()
    assert [c.getTo().getID() for c in right] == ["x56_off"]


def test_the_corridor_ramps_lie_beyond_the_stretch_in_driving_order():
    coord = _bottleneck_coordinate()
    ramps = summarize(coord).ramps
    beyond = [r for r in ramps if r.x > coord.length]
    assert [(r.id, r.kind, r.mm) for r in beyond] == [
        ("x57_on", "on", 56.8), ("x56_off", "off", 55.9), ("x56_on", "on", 55.6)
    ]  # fmt: skip
    inside = [r.id for r in ramps if r.x <= coord.length]
    assert inside == [r.id for r in summarize(default_coordinate()).ramps]


def test_net_info_and_plot_know_the_corridor(tmp_path, capsys):
    assert main(["net", "info", "--net", str(BOTTLENECK_NET)]) == 0
    assert "x56_on" in capsys.readouterr().out
    out = tmp_path / "net.png"
    assert main(["net", "plot", "--net", str(BOTTLENECK_NET), "--out", str(out)]) == 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
