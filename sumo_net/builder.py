"""Build the SUMO network from the facts table: layout -> plain XML -> netconvert.

The mainline is a chain of edges split wherever the lane count changes. Lanes spread to the
right of each edge's shape (SUMO's default ``spreadType="right"``), and the shape is the
median-side border of the through lanes (the reference centreline moved half the through lanes
to the left), so an added lane appears on the right as on the real road and the through lanes
stay aligned across lane-count changes. Ramps are single-lane edges leaving the right-most lane
of a deceleration/auxiliary section, or feeding the right-most lane of an acceleration/added/
auxiliary section. An acceleration lane ends as a dead-end lane, SUMO's preferred layout for
motorway on-ramps (it makes merging drivers change lanes at the first opportunity).
"""

from __future__ import annotations

import os
import shutil
import subprocess
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from xml.sax.saxutils import quoteattr

import numpy as np

from .binaries import binary
from .coordinate import MainlineCoordinate
from .downstream import Corridor, CorridorRamp, load_corridor
from .errors import NetSourceError
from .facts import NetworkFacts, Ramp, load_facts
from .geometry import UTM_PROJ
from .paths import (
    BOTTLENECK_NET,
    DEFAULT_NET,
    DEFAULT_PLAIN_DIR,
    DEFAULT_SEGMENTS,
    NET_NAME,
    PACKAGE_DIR,
)
from .segments import segment_table, write_segment_table

#: Lateral distance a ramp's far end lies from the mainline's right edge [m] (geometry only).
RAMP_LATERAL_M = 60.0
#: Edge beyond the downstream end where scenarios impose the downstream queue.
BOUNDARY_EDGE = "boundary"
#: Role of the corridor's edges beyond the stretch (:mod:`.downstream`).
DOWNSTREAM_ROLE = "downstream"
#: Edge priorities (SUMO right-of-way at junctions): the mainline ranks above ramps.
PRIORITY_MAINLINE = 13
PRIORITY_RAMP = 12

NETCONVERT_OPTIONS: tuple[str, ...] = (
    "--offset.disable-normalization",
    "true",
    "--no-turnarounds",
    "true",
    "--xml-validation",
    "never",
    "--output.street-names",
    "true",
)


@dataclass(frozen=True)
class NodeSpec:
    """A node of the plain XML network (``xy`` in net coordinates [m])."""

    id: str
    xy: tuple[float, float]


@dataclass(frozen=True)
class EdgeSpec:
    """An edge of the plain XML network.

    Attributes:
        id: edge id.
        from_node: upstream node id.
        to_node: downstream node id.
        lanes: number of lanes.
        speed: speed limit [m/s].
        shape: polyline in net coordinates [m] (median-side border), node positions included.
        name: street name shown in sumo-gui.
        priority: SUMO edge priority.
        params: ``<param>`` entries kept in the net (role, index, section, ramp facts).
    """

    id: str
    from_node: str
    to_node: str
    lanes: int
    speed: float
    shape: np.ndarray
    name: str
    priority: int
    params: dict[str, str] = field(default_factory=dict)


@dataclass(frozen=True)
class Layout:
    """Nodes, edges and lane connections of the network, before netconvert.

    Attributes:
        nodes: nodes.
        edges: mainline edges in driving order, then ramps.
        connections: ``(from_edge, from_lane, to_edge, to_lane)``.
        net_offset: SUMO ``netOffset``: net = UTM + offset [m].
        facts: the facts the layout was made from.
    """

    nodes: tuple[NodeSpec, ...]
    edges: tuple[EdgeSpec, ...]
    connections: tuple[tuple[str, int, str, int], ...]
    net_offset: tuple[float, float]
    facts: NetworkFacts

    @property
    def mainline(self) -> tuple[EdgeSpec, ...]:
        """Mainline edges in driving order."""
        return tuple(e for e in self.edges if e.params.get("i24sim.role") == "mainline")


def _left_border(facts: NetworkFacts) -> tuple[np.ndarray, np.ndarray]:
    """Median-side border vertices (UTM [m]) and the centreline arc length of each vertex."""
    line = facts.centerline.utm
    half = facts.through_lanes * facts.lane_width_m / 2.0
    return line.offset(half).points, line.cumulative


@dataclass(frozen=True)
class _Border:
    """The median-side border of the through lanes, in net coordinates (origin subtracted).

    Attributes:
        facts: the resolved facts.
        points: border vertices, UTM [m].
        s_vertex: centreline arc length of each vertex [m].
        origin: UTM point that becomes the net's ``(0, 0)`` [m].
    """

    facts: NetworkFacts
    points: np.ndarray
    s_vertex: np.ndarray
    origin: np.ndarray

    @classmethod
    def of(cls, facts: NetworkFacts) -> _Border:
        """The border of ``facts``, its origin 500 m below-left of it (on a 100-m grid)."""
        border, s_vertex = _left_border(facts)
        x0 = float(np.floor(border[:, 0].min() / 100.0) * 100.0 - 500.0)
        y0 = float(np.floor(border[:, 1].min() / 100.0) * 100.0 - 500.0)
        return cls(facts, border, s_vertex, np.array([x0, y0]))

    def at(self, x: np.ndarray | float) -> np.ndarray:
        """Border point(s) at mainline position x [m] (linear extrapolation beyond the ends)."""
        border, s_vertex = self.points, self.s_vertex
        s = self.facts.s_start + np.atleast_1d(np.asarray(x, float))
        pts = np.column_stack([np.interp(s, s_vertex, border[:, k]) for k in (0, 1)])
        for end, (i, j) in (("lo", (0, 1)), ("hi", (-2, -1))):
            mask = s < s_vertex[0] if end == "lo" else s > s_vertex[-1]
            if mask.any():
                d = border[j] - border[i]
                d = d / np.hypot(*d)
                ref = s_vertex[0] if end == "lo" else s_vertex[-1]
                base = border[0] if end == "lo" else border[-1]
                pts[mask] = base + (s[mask] - ref)[:, None] * d
        return pts - self.origin

    def right_normal(self, x: np.ndarray) -> np.ndarray:
        """Unit normals to the right of the driving direction at mainline positions x [m]."""
        ahead, behind = self.at(x + 5.0), self.at(x - 5.0)
        d = ahead - behind
        d /= np.hypot(*d.T)[:, None]
        return np.column_stack([d[:, 1], -d[:, 0]])

    def piece(self, xa: float, xb: float) -> np.ndarray:
        """The border from mainline position ``xa`` to ``xb`` [m], with its inner vertices."""
        s_rel = self.s_vertex - self.facts.s_start
        inner = (s_rel > xa + 1.0) & (s_rel < xb - 1.0)
        return np.vstack([self.at(xa), self.points[inner] - self.origin, self.at(xb)])


def compute_layout(facts: NetworkFacts, corridor: Corridor | None = None) -> Layout:
    """Turn resolved facts into nodes, edges and connections.

    With a ``corridor``, the corridor continues the stretch instead of the boundary edge.
    """
    border = _Border.of(facts)
    # Boundaries of mainline edges: both ends and every lane-section end.
    cuts = sorted({0.0, facts.length, *(v for s in facts.sections for v in (s.x_from, s.x_to))})
    node_ids = [f"n{k:02d}" for k in range(len(cuts))]
    nodes = [NodeSpec(nid, tuple(border.at(x)[0])) for nid, x in zip(node_ids, cuts, strict=True)]
    mainline, section_of = _mainline_edges(border, cuts, node_ids)
    edges = list(mainline)
    connections = _mainline_connections(mainline, section_of)
    if corridor is not None:
        more = _corridor_layout(border, mainline[-1], corridor)
        nodes += more[0]
        edges += more[1]
        connections += more[2]
    elif facts.boundary_length_m > 0:
        node, edge = _boundary_edge(border, mainline[-1])
        nodes.append(node)
        edges.append(edge)
        connections += [(mainline[-1].id, i, BOUNDARY_EDGE, i) for i in range(edge.lanes)]
    for ramp in facts.ramps:
        k = cuts.index(
            next(
                s.x_from if ramp.kind == "on" else s.x_to
                for s in facts.sections
                if ramp.id in (s.on_ramp, s.off_ramp)
            )
        )
        node, edge = _ramp_edge(border, ramp, node_ids[k])
        nodes.append(node)
        edges.append(edge)
        if ramp.kind == "off":
            connections.append((mainline[k - 1].id, 0, ramp.id, 0))
        else:
            connections.append((ramp.id, 0, mainline[k].id, 0))
    x0, y0 = border.origin
    return Layout(
        nodes=tuple(nodes),
        edges=tuple(edges),
        connections=tuple(connections),
        net_offset=(-float(x0), -float(y0)),
        facts=facts,
    )


def _mainline_edges(
    border: _Border, cuts: list[float], node_ids: list[str]
) -> tuple[list[EdgeSpec], dict[int, object]]:
    """The mainline edges between consecutive cuts [m], and the lane section of each (or None)."""
    facts = border.facts
    edges: list[EdgeSpec] = []
    section_of: dict[int, object] = {}
    for k in range(len(cuts) - 1):
        xa, xb = cuts[k], cuts[k + 1]
        sec = next((s for s in facts.sections if s.x_from <= xa and xb <= s.x_to), None)
        section_of[k] = sec
        mm_a, mm_b = facts.mm_of_x(xa), facts.mm_of_x(xb)
        label = f"{sec.kind} lane {sec.id}" if sec else "through"
        params = {
            "i24sim.role": "mainline",
            "i24sim.index": str(k),
            "i24sim.mm_from": f"{mm_a:.3f}",
            "i24sim.mm_to": f"{mm_b:.3f}",
        }
        if sec:
            params["i24sim.section"] = sec.id
        edges.append(
            EdgeSpec(
                id=f"ml{k + 1:02d}",
                from_node=node_ids[k],
                to_node=node_ids[k + 1],
                lanes=sec.lanes if sec else facts.through_lanes,
                speed=facts.speed_limit_ms,
                shape=border.piece(xa, xb),
                name=f"I-24 WB MM {mm_a:.2f}-{mm_b:.2f} ({label})",
                priority=PRIORITY_MAINLINE,
                params=params,
            )
        )
    return edges, section_of


def _mainline_connections(
    mainline: list[EdgeSpec], section_of: dict[int, object]
) -> list[tuple[str, int, str, int]]:
    """Lane-to-lane connections between consecutive mainline edges."""
    connections: list[tuple[str, int, str, int]] = []
    for k in range(len(mainline) - 1):
        e_in, e_out = mainline[k], mainline[k + 1]
        if e_out.lanes > e_in.lanes:  # a lane section starts at node k+1
            sec = section_of[k + 1]
            for i in range(e_in.lanes):
                connections.append((e_in.id, i, e_out.id, i + 1))
            if sec.on_ramp is None:  # a deceleration lane opens from the right lane
                connections.append((e_in.id, 0, e_out.id, 0))
        elif e_out.lanes < e_in.lanes:  # a lane section ends at node k+1
            for i in range(e_out.lanes):
                connections.append((e_in.id, i + 1, e_out.id, i))
        else:
            for i in range(e_in.lanes):
                connections.append((e_in.id, i, e_out.id, i))
    return connections


def _boundary_edge(border: _Border, last: EdgeSpec) -> tuple[NodeSpec, EdgeSpec]:
    """The far node and the edge beyond the stretch (the downstream boundary)."""
    facts = border.facts
    end = border.at(facts.length)[0]
    tail = end - border.at(facts.length - 100.0)[0]
    far = end + tail / np.hypot(*tail) * facts.boundary_length_m
    edge = EdgeSpec(
        id=BOUNDARY_EDGE,
        from_node=last.to_node,
        to_node="boundary_end",
        lanes=last.lanes,
        speed=facts.speed_limit_ms,
        shape=np.vstack([end, far]),
        name="I-24 WB beyond the stretch (downstream boundary)",
        priority=PRIORITY_MAINLINE,
        params={"i24sim.role": "boundary"},
    )
    return NodeSpec("boundary_end", tuple(far)), edge


def _lane_map(lanes_in: int, lanes_out: int, opening: bool) -> list[tuple[int, int]]:
    """Lane connections where the lane count changes on the right (lane 0 is the right-most).

    More lanes: the lanes shift left; with ``opening`` the right lane also feeds the new one
    (a lane opening from the right, not one fed by an on-ramp). Fewer: the right-most lanes
    end (an acceleration lane's dead end; an off-ramp's lane turns into the ramp).
    """
    if lanes_out > lanes_in:
        shift = lanes_out - lanes_in
        return [(i, i + shift) for i in range(lanes_in)] + ([(0, 0)] if opening else [])
    shift = lanes_in - lanes_out
    return [(i + shift, i) for i in range(lanes_out)]


def _corridor_layout(
    border: _Border, last: EdgeSpec, corridor: Corridor
) -> tuple[list[NodeSpec], list[EdgeSpec], list[tuple[str, int, str, int]]]:
    """Nodes, edges and connections of the corridor, straight along the stretch's last 100 m."""
    facts = border.facts
    end = border.at(facts.length)[0]
    tail = end - border.at(facts.length - 100.0)[0]
    u = tail / np.hypot(*tail)
    right = np.array([u[1], -u[0]])
    nodes: list[NodeSpec] = []
    edges: list[EdgeSpec] = []
    connections: list[tuple[str, int, str, int]] = []
    prev, prev_node, d = last, last.to_node, 0.0
    for k, spec in enumerate(corridor.edges):
        node = f"dn{k + 1:02d}"
        a, b = end + u * d, end + u * (d + spec.length_m)
        nodes.append(NodeSpec(node, tuple(b)))
        edge = EdgeSpec(
            id=spec.id,
            from_node=prev_node,
            to_node=node,
            lanes=spec.lanes,
            speed=corridor.speed_limit_ms,
            shape=np.vstack([a, b]),
            name=f"I-24 WB from MM {spec.mm:.2f} (downstream corridor)",
            priority=PRIORITY_MAINLINE,
            params={"i24sim.role": DOWNSTREAM_ROLE, "i24sim.mm_from": f"{spec.mm:.3f}"},
        )
        edges.append(edge)
        connections += [
            (prev.id, i, spec.id, j)
            for i, j in _lane_map(prev.lanes, spec.lanes, spec.on_ramp is None)
        ]
        if spec.on_ramp is not None:  # feeds the edge's right-most (acceleration) lane
            ramp_node, ramp = _corridor_ramp(spec.on_ramp, a, u, right, prev.lanes, facts,
                                             corridor, prev_node, spec.mm)  # fmt: skip
            nodes.append(ramp_node)
            edges.append(ramp)
            connections.append((ramp.id, 0, spec.id, 0))
        if spec.off_ramp is not None:  # leaves the edge's right-most lane at its end
            mm = corridor.edges[k + 1].mm  # the diverge: where the next edge starts
            ramp_node, ramp = _corridor_ramp(spec.off_ramp, b, u, right, spec.lanes - 1, facts,
                                             corridor, node, mm)  # fmt: skip
            nodes.append(ramp_node)
            edges.append(ramp)
            connections.append((spec.id, 0, ramp.id, 0))
        prev, prev_node, d = edge, node, d + spec.length_m
    return nodes, edges, connections


def _corridor_ramp(
    ramp: CorridorRamp,
    gore_xy: np.ndarray,
    u: np.ndarray,
    right: np.ndarray,
    lanes: int,
    facts: NetworkFacts,
    corridor: Corridor,
    gore: str,
    mm: float,
) -> tuple[NodeSpec, EdgeSpec]:
    """A corridor ramp curving away to the right of the gore node ``gore`` at ``gore_xy``.

    ``lanes``: the through lanes it clears on the right; ``mm``: the gore's mile marker [mi].
    """
    d = np.linspace(0.0, ramp.length_m, 9)
    frac = d / ramp.length_m
    along = d if ramp.kind == "off" else d - ramp.length_m
    lateral = lanes * facts.lane_width_m + RAMP_LATERAL_M * (frac if ramp.kind == "off"
                                                             else frac[::-1]) ** 1.5  # fmt: skip
    shape = gore_xy + np.outer(along, u) + np.outer(lateral, right)
    return _ramp_spec(ramp, mm, corridor.ramp_speed_ms, shape, gore_xy, gore)


def _ramp_edge(border: _Border, ramp: Ramp, gore: str) -> tuple[NodeSpec, EdgeSpec]:
    """A ramp's far node and its edge, curving away to the right of the gore node ``gore``."""
    d = np.linspace(0.0, ramp.length_m, 9)
    xs = ramp.x + d if ramp.kind == "off" else ramp.x - ramp.length_m + d
    frac = d / ramp.length_m if ramp.kind == "off" else 1.0 - d / ramp.length_m
    lateral = border.facts.through_lanes * border.facts.lane_width_m + RAMP_LATERAL_M * frac**1.5
    shape = border.at(xs) + border.right_normal(xs) * lateral[:, None]
    return _ramp_spec(ramp, ramp.mm, ramp.speed_ms, shape, border.at(ramp.x), gore)


def _ramp_spec(
    ramp: Ramp | CorridorRamp,
    mm: float,
    speed: float,
    shape: np.ndarray,
    gore_xy: np.ndarray,
    gore: str,
) -> tuple[NodeSpec, EdgeSpec]:
    """A ramp's far node and edge from its shape, its mile marker ``mm`` [mi] and ``speed`` [m/s].

    ``shape`` runs from the gore to the far end (off-ramp) or from the far end to the gore
    (on-ramp), without the gore point ``gore_xy``.
    """
    far = f"{ramp.id}_end" if ramp.kind == "off" else f"{ramp.id}_start"
    node = NodeSpec(far, tuple(shape[-1] if ramp.kind == "off" else shape[0]))
    gore_xy = np.reshape(gore_xy, (1, 2))
    shape = np.vstack([gore_xy, shape]) if ramp.kind == "off" else np.vstack([shape, gore_xy])
    edge = EdgeSpec(
        id=ramp.id,
        from_node=gore if ramp.kind == "off" else far,
        to_node=far if ramp.kind == "off" else gore,
        lanes=1,
        speed=speed,
        shape=shape,
        name=f"Exit {ramp.exit} {ramp.road} ({ramp.kind}-ramp)",
        priority=PRIORITY_RAMP,
        params={
            "i24sim.role": "ramp",
            "i24sim.kind": ramp.kind,
            "i24sim.exit": ramp.exit,
            "i24sim.road": ramp.road,
            "i24sim.mm": f"{mm:.3f}",
        },
    )
    return node, edge


def _fmt_shape(shape: np.ndarray) -> str:
    return " ".join(f"{x:.2f},{y:.2f}" for x, y in shape)


def write_plain_xml(layout: Layout, out_dir: Path) -> dict[str, Path]:
    """Write the plain XML files netconvert consumes; returns their paths by kind."""
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = {k: out_dir / f"{NET_NAME}.{k}.xml" for k in ("nod", "edg", "con")}
    header = (
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        "<!-- Generated by `i24sim net build` from sumo_net/sources; do not edit by hand. -->\n"
    )
    ox, oy = layout.net_offset
    xs = np.concatenate([e.shape[:, 0] for e in layout.edges])
    ys = np.concatenate([e.shape[:, 1] for e in layout.edges])
    conv = f"{xs.min():.2f},{ys.min():.2f},{xs.max():.2f},{ys.max():.2f}"
    orig = f"{xs.min() - ox:.2f},{ys.min() - oy:.2f},{xs.max() - ox:.2f},{ys.max() - oy:.2f}"
    lines = [
        header + "<nodes>",
        f'    <location netOffset="{ox:.2f},{oy:.2f}" convBoundary="{conv}" '
        f'origBoundary="{orig}" projParameter="{UTM_PROJ}"/>',
    ]
    lines += [
        f'    <node id="{n.id}" x="{n.xy[0]:.2f}" y="{n.xy[1]:.2f}" type="priority"/>'
        for n in layout.nodes
    ]
    paths["nod"].write_text("\n".join(lines + ["</nodes>", ""]))

    lines = [header + "<edges>"]
    for e in layout.edges:
        lines.append(
            f'    <edge id="{e.id}" from="{e.from_node}" to="{e.to_node}" numLanes="{e.lanes}" '
            f'speed="{e.speed:.2f}" width="{layout.facts.lane_width_m:.2f}" '
            f'priority="{e.priority}" spreadType="right" name={quoteattr(e.name)} '
            f'shape="{_fmt_shape(e.shape)}">'
        )
        lines += [
            f"        <param key={quoteattr(k)} value={quoteattr(v)}/>" for k, v in e.params.items()
        ]
        lines.append("    </edge>")
    paths["edg"].write_text("\n".join(lines + ["</edges>", ""]))

    lines = [header + "<connections>"]
    lines += [
        f'    <connection from="{a}" to="{b}" fromLane="{i}" toLane="{j}"/>'
        for a, i, b, j in layout.connections
    ]
    paths["con"].write_text("\n".join(lines + ["</connections>", ""]))
    return paths


def run_netconvert(plain: dict[str, Path], net_path: Path) -> None:
    """Run the pinned netconvert on plain XML; raise NetSourceError on failure."""
    cmd = [
        binary("netconvert"),
        "--node-files",
        str(plain["nod"]),
        "--edge-files",
        str(plain["edg"]),
        "--connection-files",
        str(plain["con"]),
        "--output-file",
        str(net_path),
        *NETCONVERT_OPTIONS,
    ]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        errors = [line for line in proc.stderr.splitlines() if line.startswith("Error")]
        msg = " ".join(errors) or proc.stderr
        raise NetSourceError(f"netconvert failed on {plain['edg']}: {msg.strip()}")


def strip_generated_header(text: str) -> str:
    """Drop netconvert's leading comment (date, absolute paths) so nets compare by content."""
    start = text.find("<!--")
    end = text.find("-->", start)
    if start == -1 or end == -1:
        return text
    return text[:start] + text[end + 3 :]


@dataclass(frozen=True)
class BuildResult:
    """Paths written by :func:`build_network`."""

    net: Path
    plain: dict[str, Path]
    segments: Path
    bottleneck: Path


def _netconvert_layout(layout: Layout, folder: Path, net_name: str) -> tuple[Path, dict]:
    """Plain XML of ``layout`` in ``folder/plain``, netconvert into ``folder/net_name``.

    Paths in netconvert's header comment would differ between machines: they are made relative
    to ``folder``, so a committed net is reproducible byte for byte apart from the date.
    """
    plain = write_plain_xml(layout, folder / DEFAULT_PLAIN_DIR.name)
    net = folder / net_name
    run_netconvert(plain, net)
    net.write_text(net.read_text().replace(str(folder) + os.sep, ""))
    return net, plain


def build_network(
    facts_path: Path | str | None = None,
    out_dir: Path | str | None = None,
    corridor_path: Path | str | None = None,
) -> BuildResult:
    """Build the network, and the same stretch continued by the corridor, atomically.

    Args:
        facts_path: facts table (default: ``sumo_net/sources/i24_westbound.toml``).
        out_dir: folder for ``i24_westbound.net.xml``, ``plain/``, the segment table and
            ``i24_westbound_bottleneck.net.xml`` (default: the ``sumo_net`` package folder,
            i.e. the committed networks).
        corridor_path: the corridor beyond the stretch (default
            ``sumo_net/sources/i24_downstream.toml``).
    """
    facts = load_facts(facts_path)
    corridor = load_corridor(corridor_path)
    out = Path(out_dir) if out_dir else PACKAGE_DIR
    layout = compute_layout(facts)
    out.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(dir=out, prefix=".build-") as tmp:
        tmp_dir = Path(tmp)
        net, plain = _netconvert_layout(layout, tmp_dir, DEFAULT_NET.name)
        coord = MainlineCoordinate.from_net(
            net, scale=facts.scale, s_start=facts.s_start, s_length=facts.length
        )
        seg_path = tmp_dir / DEFAULT_SEGMENTS.name
        write_segment_table(segment_table(coord), seg_path)
        # The bottleneck net: its plain XML stays in the temporary folder (built, not kept).
        other = tmp_dir / "bottleneck"
        other.mkdir()
        bottleneck, _ = _netconvert_layout(compute_layout(facts, corridor), other,
                                           BOTTLENECK_NET.name)  # fmt: skip
        final_plain = out / DEFAULT_PLAIN_DIR.name
        if final_plain.exists():
            shutil.rmtree(final_plain)
        shutil.move(str(tmp_dir / DEFAULT_PLAIN_DIR.name), final_plain)
        os.replace(net, out / net.name)
        os.replace(seg_path, out / seg_path.name)
        os.replace(bottleneck, out / bottleneck.name)
    return BuildResult(
        net=out / DEFAULT_NET.name,
        plain={k: final_plain / p.name for k, p in plain.items()},
        segments=out / DEFAULT_SEGMENTS.name,
        bottleneck=out / BOTTLENECK_NET.name,
    )
