"""The committed I-24 westbound network: extent, lanes, georeference, coordinate, segments."""

from __future__ import annotations

import csv

import numpy as np
import pytest
import sumolib

from i24sim.sumo_net.builder import build_network, strip_generated_header
from i24sim.sumo_net.coordinate import default_coordinate, default_net_path
from i24sim.sumo_net.facts import load_facts
from i24sim.sumo_net.geometry import Polyline, lonlat_to_utm
from i24sim.sumo_net.info import summarize
from i24sim.sumo_net.paths import BOTTLENECK_NET
from i24sim.sumo_net.segments import SEGMENT_LENGTH_M, segment_table


@pytest.fixture(scope="module")
def net():
    return sumolib.net.readNet(str(default_net_path()), withInternal=True)


@pytest.fixture(scope="module")
def coord():
    return default_coordinate()


def test_mainline_length_within_bounds(coord):
    assert 14_200 <= coord.length <= 14_800  # 14.5 km +/- 0.3 km


def test_mainline_length_matches_geodesic_centreline(coord):
    facts = load_facts()
    geodesic = facts.centerline.geodesic_length_between(facts.s_start, facts.s_start + facts.length)
    assert coord.length == pytest.approx(geodesic, rel=0.01)


def test_lane_counts_per_section_as_listed(net, coord):
    facts = load_facts()
    expected_extra = {s.id: (s.x_from, s.x_to) for s in facts.sections}
    summary = summarize(coord)
    for row in summary.sections.itertuples():
        mid = (row.x_start + row.x_end) / 2
        in_section = [sid for sid, (a, b) in expected_extra.items() if a <= mid <= b]
        assert row.lanes == (5 if in_section else 4), row
        assert row.section == (in_section[0] if in_section else "")
    # Every listed section is present, with its length within the junction slack.
    built = summary.sections.set_index("section")
    for sid, (a, b) in expected_extra.items():
        assert built.loc[sid, "x_end"] - built.loc[sid, "x_start"] == pytest.approx(b - a, abs=25)
    # Lane width 12 ft and the 70 mph limit on the mainline; single-lane ramps.
    for edge in net.getEdges(withInternal=False):
        for lane in edge.getLanes():
            assert lane.getWidth() == pytest.approx(3.66)
        if edge.getParam("i24sim.role") in ("mainline", "boundary"):
            assert edge.getSpeed() == pytest.approx(31.29)
        else:
            assert edge.getLaneNumber() == 1 and 15 < edge.getSpeed() < 25


def test_interchanges_in_westbound_order(coord):
    ramps = summarize(coord).ramps
    assert [(r.exit, r.kind) for r in ramps] == [
        ("64", "off"),
        ("64", "on"),
        ("62", "off"),
        ("62", "on"),
        ("60", "off"),
        ("60", "on"),
        ("59", "off"),
        ("59", "on"),
        ("57", "off"),
    ]
    mm = {r.id: r.mm for r in ramps}
    # Inside the MOTION testbed the positions are exact (MOTION ramp table).
    for rid, value in {
        "x62_off": 62.75,
        "x62_on": 62.29,
        "x60_off": 60.21,
        "x60_on": 59.89,
        "x59_off": 59.54,
        "x59_on": 59.28,
    }.items():
        assert mm[rid] == pytest.approx(value, abs=0.02), rid


def _mainline_lonlat(net, coord, step=50.0):
    xs = np.arange(0.0, coord.length, step)
    pts = []
    for x in xs:
        edge_id, pos = coord.locate(float(x))
        edge = net.getEdge(edge_id)
        for lane in edge.getLanes():
            px, py = sumolib.geomhelper.positionAtShapeOffset(
                lane.getShape(), pos * lane.getLength() / edge.getLength()
            )
            pts.append(net.convertXY2LonLat(px, py))
    return np.array(pts)


def _distance_to_polyline(lonlat, lon_ref, lat_ref):
    line = Polyline(lonlat_to_utm(lon_ref, lat_ref))
    _, dist = line.project(lonlat_to_utm(lonlat[:, 0], lonlat[:, 1]))
    return dist


def test_every_mainline_lane_within_30m_of_centreline(net, coord):
    facts = load_facts()
    lonlat = _mainline_lonlat(net, coord)
    dist = _distance_to_polyline(lonlat, facts.centerline.lon, facts.centerline.lat)
    assert dist.max() < 30.0


def test_within_30m_of_shared_reference(net, coord, shared_reference):
    with (shared_reference / "westbound_centerline_100m.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    lon = np.array([float(r["lon"]) for r in rows])
    lat = np.array([float(r["lat"]) for r in rows])
    dist = _distance_to_polyline(_mainline_lonlat(net, coord), lon, lat)
    assert dist.max() < 30.0


def test_net_location_is_utm16n(net):
    assert "+zone=16" in net._location["projParameter"]
    lon, lat = net.convertXY2LonLat(*net.getNode("n00").getCoord())
    assert lon == pytest.approx(-86.5747, abs=0.001) and lat == pytest.approx(35.979, abs=0.001)


def test_coordinate_round_trip(coord):
    for x in np.linspace(0.0, coord.length, 97):
        edge, pos = coord.locate(float(x))
        assert coord.x_of_edge(np.array([edge]), np.array([pos]))[0] == pytest.approx(
            x,
            abs=9.0,  # inside a junction, x maps to the start of the next edge
        )
    lanes = np.array(["ml01_0", "ml02_4", "ml17_3", "x64_off_0", ":n01_0_0"])
    x = coord.x_of(lanes, np.array([10.0, 5.0, 1.0, 3.0, 2.0]))
    assert x[0] == pytest.approx(10.0)
    assert x[1] == pytest.approx(coord.edge_start[1] + 5.0)
    assert np.isnan(x[3])
    assert coord.edge_start[0] + coord.edge_length[0] < x[4] < coord.edge_start[1]
    mm = coord.mm_of_x(np.array([0.0, coord.length]))
    assert mm[0] == pytest.approx(66.07, abs=0.05) and mm[1] == pytest.approx(57.10, abs=0.01)
    assert coord.x_of_mm(coord.mm_of_x(5000.0)) == pytest.approx(5000.0)


def test_segment_table(coord):
    table = segment_table(coord)
    assert table.x_start.iloc[0] == 0.0
    assert table.x_end.iloc[-1] == pytest.approx(coord.length, abs=0.01)
    assert np.allclose(table.length.iloc[:-1], SEGMENT_LENGTH_M)
    assert 0 < table.length.iloc[-1] <= SEGMENT_LENGTH_M + 200
    assert (np.diff(table.mm_start) < 0).all()
    # Every mainline lane appears in some segment.
    covered = {lane for lanes in table.lanes for lane in lanes.split()}
    all_lanes = {
        f"{e}_{i}" for e, n in zip(coord.edges, coord.edge_lanes, strict=True) for i in range(n)
    }
    assert covered == all_lanes


def test_committed_net_is_what_the_sources_build(tmp_path):
    result = build_network(out_dir=tmp_path)
    committed = default_net_path()
    assert strip_generated_header(result.net.read_text()) == strip_generated_header(
        committed.read_text()
    )
    for kind, path in result.plain.items():
        assert path.read_text() == (committed.parent / "plain" / path.name).read_text(), kind
    assert result.segments.read_text() == (committed.parent / result.segments.name).read_text()
    assert strip_generated_header(result.bottleneck.read_text()) == strip_generated_header(
        BOTTLENECK_NET.read_text()
    )
