"""What a built network contains: sections, interchanges, segments, lon/lat geometry."""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import cache
from pathlib import Path

import numpy as np
import pandas as pd
import sumolib

from .coordinate import ROLE_KEY, MainlineCoordinate, default_coordinate, default_net_path
from .facts import RampPlace
from .segments import segment_table


@dataclass(frozen=True)
class NetworkSummary:
    """Summary of one built network.

    Attributes:
        net_path: the network file.
        length: mainline length [m].
        sections: one row per mainline edge (edge, x_start, x_end, mm_start, mm_end, lanes,
            section).
        ramps: the ramps in driving order.
        segments: the TSE segment table.
        location: the net's projection and offset.
    """

    net_path: Path
    length: float
    sections: pd.DataFrame
    ramps: tuple[RampInfo, ...]
    segments: pd.DataFrame
    location: dict[str, str]


@dataclass(frozen=True)
class RampInfo(RampPlace):
    """An interchange ramp as built: its :class:`~.facts.RampPlace`, length and speed limit.

    ``mm`` is NaN when the network has no mile-marker scale.

    Attributes:
        length: ramp edge length [m].
        speed: ramp speed limit [m/s].
    """

    length: float
    speed: float


def summarize(coord: MainlineCoordinate | None = None) -> NetworkSummary:
    """Summarise a network (default: the committed I-24 network)."""
    coord = coord or default_coordinate()
    net = read_net(coord.net_path)
    has_mm = coord.scale is not None
    rows = []
    for k, edge_id in enumerate(coord.edges):
        xs, xe = coord.edge_start[k], coord.edge_start[k] + coord.edge_length[k]
        rows.append(
            {
                "edge": edge_id,
                "x_start": round(float(xs), 1),
                "x_end": round(float(xe), 1),
                "mm_start": round(float(coord.mm_of_x(xs)), 2) if has_mm else np.nan,
                "mm_end": round(float(coord.mm_of_x(xe)), 2) if has_mm else np.nan,
                "lanes": int(coord.edge_lanes[k]),
                "section": net.getEdge(edge_id).getParam("i24sim.section") or "",
            }
        )
    ramps = []
    ids, starts = beyond_edges(coord)
    where = {**{e: coord.offsets[e] for e in coord.edges}, **dict(zip(ids, starts, strict=True))}
    for edge in net.getEdges():
        if edge.getParam(ROLE_KEY) != "ramp":
            continue
        kind = edge.getParam("i24sim.kind")
        if kind == "off":
            up = next(e for e in edge.getFromNode().getIncoming() if e.getID() in where)
            x = where[up.getID()] + up.getLength()
        else:
            down = next(e for e in edge.getToNode().getOutgoing() if e.getID() in where)
            x = where[down.getID()]
        if x > coord.length:  # beyond the stretch: the source's mile marker
            mm = float(edge.getParam("i24sim.mm") or "nan")
        else:
            mm = float(coord.mm_of_x(x)) if has_mm else float("nan")
        ramps.append(
            RampInfo(
                id=edge.getID(),
                exit=edge.getParam("i24sim.exit") or "",
                road=edge.getParam("i24sim.road") or "",
                kind=kind,
                x=float(x),
                mm=mm,
                length=float(edge.getLength()),
                speed=float(edge.getSpeed()),
            )
        )
    ramps.sort(key=lambda r: r.x)
    return NetworkSummary(
        net_path=coord.net_path,
        length=coord.length,
        sections=pd.DataFrame(rows),
        ramps=tuple(ramps),
        segments=segment_table(coord),
        location=read_location(coord.net_path),
    )


def read_location(net_path: Path) -> dict[str, str]:
    """Attributes of the net's ``<location>`` element (netOffset, projParameter, ...)."""
    with Path(net_path).open() as fh:
        head = fh.read(20000)
    match = re.search(r"<location\s([^>]*)/>", head)
    return dict(re.findall(r'(\w+)="([^"]*)"', match.group(1))) if match else {}


def lonlat_shapes(net_path: Path | None = None) -> list[tuple[str, str, np.ndarray]]:
    """Lon/lat polylines of every lane: ``(lane id, role, (n, 2) lon/lat [deg])``."""
    net = read_net(Path(net_path or default_net_path()))
    out = []
    for edge in net.getEdges():
        role = edge.getParam("i24sim.role") or "edge"
        for lane in edge.getLanes():
            lonlat = np.array([net.convertXY2LonLat(x, y) for x, y in lane.getShape()])
            out.append((lane.getID(), role, lonlat))
    return out


def lonlat_of_x(coord: MainlineCoordinate, x: float) -> tuple[float, float]:
    """Lon/lat [deg] of the mainline at ``x`` [m] (centre of the through lanes)."""
    net = read_net(coord.net_path)
    edge_id, pos = coord.locate(x)
    edge = net.getEdge(edge_id)
    lanes = edge.getLanes()
    lane = lanes[len(lanes) // 2]
    px, py = sumolib.geomhelper.positionAtShapeOffset(
        lane.getShape(), pos * lane.getLength() / max(edge.getLength(), 1e-9)
    )
    lon, lat = net.convertXY2LonLat(px, py)
    return float(lon), float(lat)


#: Roles of the edges after the mainline's downstream end: the 1-km boundary edge, or the
#: corridor of the bottleneck network (:mod:`.downstream`).
BEYOND_ROLES = ("boundary", "downstream")


def beyond_edges(coord: MainlineCoordinate) -> tuple[tuple[str, ...], tuple[float, ...]]:
    """Edges after the mainline's downstream end, in driving order, and each one's start x [m].

    ``x`` continues the mainline coordinate beyond ``coord.length`` (junctions not counted:
    it orders ramps and routes; the coordinate itself ends with the stretch).
    """
    net = read_net(coord.net_path)
    ids: list[str] = []
    starts: list[float] = []
    edge, x = net.getEdge(coord.edges[-1]), coord.length
    while True:
        nxt = [e for e in edge.getOutgoing() if e.getParam(ROLE_KEY) in BEYOND_ROLES]
        if not nxt:
            return tuple(ids), tuple(starts)
        edge = nxt[0]
        ids.append(edge.getID())
        starts.append(x)
        x += edge.getLength()


def beyond_table(coord: MainlineCoordinate) -> list[dict]:
    """:func:`beyond_edges` with each edge's length [m], lanes and source mile marker [mi].

    One dict per edge (``edge``, ``x_start``, ``length_m``, ``lanes``, ``mm``: None where the
    edge has none, as the boundary edge): what a run folder's ``mainline.json`` lists as
    ``beyond``.
    """
    net = read_net(coord.net_path)
    out = []
    for edge_id, x in zip(*beyond_edges(coord), strict=True):
        edge = net.getEdge(edge_id)
        mm = edge.getParam("i24sim.mm_from")
        out.append({"edge": edge_id, "x_start": x, "length_m": edge.getLength(),
                    "lanes": edge.getLaneNumber(), "mm": float(mm) if mm else None})  # fmt: skip
    return out


@cache
def read_net(net_path: Path) -> sumolib.net.Net:
    """The sumolib network of a file (cached per path)."""
    return sumolib.net.readNet(str(net_path))
