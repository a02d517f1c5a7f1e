"""The corridor beyond the stretch (``sources/i24_downstream.toml``): the real AM bottleneck.

A chain of edges in driving order, each with its lane count and length, some with an on-ramp
feeding an extra (acceleration) lane on their right or an off-ramp leaving their right lane at
their end. The builder lays them along the direction of the stretch's last 100 m, in place of
the 1-km boundary edge, into ``i24_westbound_bottleneck.net.xml``. Their x beyond the stretch
(``x > length``) is not part of the mainline coordinate, the TSE segments or the scores: the
corridor is the stretch's downstream boundary condition, produced by traffic instead of a
replayed speed. Anything inconsistent raises :class:`NetSourceError` (one line naming the
entry).
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from i24sim.controller.declare import Param, ParamError

from .errors import NetSourceError
from .reference import SOURCES_DIR

DEFAULT_CORRIDOR = SOURCES_DIR / "i24_downstream.toml"

_NUMBERS = {
    "lanes": Param(lo=1, hi=8, doc="lanes of a corridor edge"),
    "length_m": Param(lo=20.0, hi=10000.0, unit="m", doc="edge or ramp length"),
    "mm": Param(lo=0.0, hi=200.0, lo_open=True, unit="mi", doc="mile marker of the edge's start"),
    "speed_limit_ms": Param(lo=5.0, hi=50.0, unit="m/s", doc="corridor speed limit"),
    "ramp_speed_ms": Param(lo=5.0, hi=50.0, unit="m/s", doc="ramp speed limit"),
}
_EDGE_KEYS = {"id", "lanes", "length_m", "mm", "on_ramp", "off_ramp"}
_RAMP_KEYS = {"id", "exit", "road", "length_m"}


@dataclass(frozen=True)
class CorridorRamp:
    """A ramp of the corridor.

    Attributes:
        id: edge id of the ramp.
        exit: exit number.
        road: crossing road.
        kind: ``"on"`` (feeds its edge's right-most lane) or ``"off"`` (leaves at its end).
        length_m: ramp length [m].
    """

    id: str
    exit: str
    road: str
    kind: str
    length_m: float


@dataclass(frozen=True)
class CorridorEdge:
    """One edge of the corridor.

    Attributes:
        id: edge id.
        lanes: lane count (an on-ramp's acceleration lane included).
        length_m: length [m].
        mm: mile marker of its upstream end [mi] (the source's approximate position).
        on_ramp: the on-ramp feeding its right-most lane, which ends with the edge.
        off_ramp: the off-ramp leaving its right-most lane at its downstream end.
    """

    id: str
    lanes: int
    length_m: float
    mm: float
    on_ramp: CorridorRamp | None = None
    off_ramp: CorridorRamp | None = None


@dataclass(frozen=True)
class Corridor:
    """The corridor: its edges in driving order and the speed limits.

    Attributes:
        name: what it is.
        edges: edges in driving order.
        speed_limit_ms: mainline speed limit [m/s].
        ramp_speed_ms: ramp speed limit [m/s].
    """

    name: str
    edges: tuple[CorridorEdge, ...]
    speed_limit_ms: float
    ramp_speed_ms: float

    @property
    def ramps(self) -> tuple[CorridorRamp, ...]:
        """Every ramp in driving order."""
        return tuple(r for e in self.edges for r in (e.on_ramp, e.off_ramp) if r is not None)

    @property
    def length_m(self) -> float:
        """Length of the corridor's edges [m] (junctions not included)."""
        return sum(e.length_m for e in self.edges)


def _number(path: Path, what: str, table: dict[str, Any], key: str) -> float:
    spec = _NUMBERS[key]
    if key not in table:
        rule = spec.rule().removeprefix("must be ")
        raise NetSourceError(f"{path}: {what}: missing '{key}' (a number {rule})")
    try:
        return spec.number(table[key], key)
    except ParamError as exc:
        raise NetSourceError(f"{path}: {what}: {exc}") from None


def _keys(path: Path, what: str, table: Any, allowed: set[str]) -> None:
    if not isinstance(table, dict):
        raise NetSourceError(f"{path}: {what}: must be a table")
    unknown = sorted(set(table) - allowed)
    if unknown:
        allowed_text = ", ".join(sorted(allowed))
        raise NetSourceError(
            f"{path}: {what}: unknown key(s) {', '.join(unknown)} (allowed: {allowed_text})"
        )


def _ramp(path: Path, what: str, raw: Any, kind: str) -> CorridorRamp:
    _keys(path, what, raw, _RAMP_KEYS)
    for key in ("id", "exit", "road"):
        if not isinstance(raw.get(key), str) or not raw[key]:
            raise NetSourceError(f"{path}: {what}.{key}: must be a non-empty string")
    return CorridorRamp(raw["id"], raw["exit"], raw["road"], kind,
                        _number(path, what, raw, "length_m"))  # fmt: skip


def load_corridor(path: Path | str | None = None) -> Corridor:
    """Read and check the corridor table (default :data:`DEFAULT_CORRIDOR`).

    Raises:
        NetSourceError: a missing or bad entry, duplicate ids, an on-ramp edge that does not
            drop its acceleration lane (the next edge must have one lane less), or an off-ramp
            edge that does not lose a lane (one line naming the file and the entry).
    """
    path = Path(path) if path else DEFAULT_CORRIDOR
    try:
        raw = tomllib.loads(path.read_text())
    except (OSError, tomllib.TOMLDecodeError) as exc:
        raise NetSourceError(f"{path}: {exc}") from None
    _keys(path, "top level", raw, {"corridor", "edge"})
    head = raw.get("corridor", {})
    _keys(path, "corridor", head, {"name", "speed_limit_ms", "ramp_speed_ms"})
    edges = []
    for k, e in enumerate(raw.get("edge", [])):
        what = f"edge[{k}]"
        _keys(path, what, e, _EDGE_KEYS)
        if not isinstance(e.get("id"), str) or not e["id"]:
            raise NetSourceError(f"{path}: {what}.id: must be a non-empty string")
        edges.append(CorridorEdge(
            id=e["id"],
            lanes=int(_number(path, what, e, "lanes")),
            length_m=_number(path, what, e, "length_m"),
            mm=_number(path, what, e, "mm"),
            on_ramp=_ramp(path, f"{what}.on_ramp", e["on_ramp"], "on") if "on_ramp" in e else None,
            off_ramp=(_ramp(path, f"{what}.off_ramp", e["off_ramp"], "off")
                      if "off_ramp" in e else None),
        ))  # fmt: skip
    if not edges:
        raise NetSourceError(f"{path}: no [[edge]]")
    corridor = Corridor(
        name=str(head.get("name", "")),
        edges=tuple(edges),
        speed_limit_ms=_number(path, "corridor", head, "speed_limit_ms"),
        ramp_speed_ms=_number(path, "corridor", head, "ramp_speed_ms"),
    )
    _check_chain(path, corridor)
    return corridor


def _check_chain(path: Path, corridor: Corridor) -> None:
    """Ids unique; every ramp edge followed by an edge with one lane less."""
    ids = [e.id for e in corridor.edges] + [r.id for r in corridor.ramps]
    dup = sorted({i for i in ids if ids.count(i) > 1})
    if dup:
        raise NetSourceError(f"{path}: duplicate id(s) {', '.join(dup)}")
    for k, e in enumerate(corridor.edges):
        if e.on_ramp and e.off_ramp:
            raise NetSourceError(f"{path}: edge {e.id}: an on-ramp and an off-ramp on one edge")
        if not (e.on_ramp or e.off_ramp):
            continue
        nxt = corridor.edges[k + 1] if k + 1 < len(corridor.edges) else None
        if nxt is None or nxt.lanes != e.lanes - 1:
            raise NetSourceError(
                f"{path}: edge {e.id}: the edge after a ramp edge must have one lane less"
                f" ({e.lanes - 1})"
            )
