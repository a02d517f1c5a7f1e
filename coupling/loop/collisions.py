"""Evidence of collisions: the last 10 s of every vehicle involved (``run_folder.COLLISIONS``).

SUMO reports each step's collisions (``simulation.getCollisions``: collider, victim, their
types and speeds, lane); with ``collision.action = "warn"`` the vehicles drive on, so a contact
that lasts several steps is one collision here (the same pair within :data:`WINDOW_S` of its
last contact). What is known of the last :data:`WINDOW_S` before a collision:

* an **AV**, every step (0.1 s): a ring buffer of the loop's own step records (no SUMO call)
  holds its mainline ``x``, speed, gap and leader, the law's and the applied command, and the
  safety speed of eq. (4) where the actuation model asks the controller for it (NaN otherwise);
  the buffer is read only when a collision happens;
* a **human**, at the FCD period (``outputs.fcd_period_s``; absent without FCD or outside
  ``outputs.fcd_share``): speed, acceleration, lane and position from ``fcd.parquet``, read
  after the run. SUMO's FCD has no leader of a human, so its ``gap`` is unknown; the gap that
  matters, the collider's to the victim, is ``gap_to_victim`` (positions of both, the victim's
  length) wherever both are on the mainline at the same time.

Per step this costs one ``getCollisions`` call and one ring-buffer append; nothing is written
for a run without a collision.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

#: The evidence window before a collision [s].
WINDOW_S = 10.0
#: At most this many collisions get evidence per run (later ones only count in the summary).
MAX_COLLISIONS = 20
#: Who set an AV's applied command (``mode`` column): SUMO's own model (command -1), the AV's
#: emergency brake (``av.aeb``), the safety speed of eq. (4), or the law's command as the
#: actuation model tracks it.
MODES = ("sumo", "aeb", "safety", "track")

COLUMNS = [
    "collision", "collision_time", "collision_lane", "collision_kind", "impact_speed", "role",
    "time", "id", "type", "source", "lane", "x", "speed", "acceleration", "leader", "gap",
    "gap_to_victim", "v_law", "command", "safety_speed", "mode",
]  # fmt: skip


@dataclass(frozen=True)
class Contact:
    """Who hit whom, when and how fast: what every record of a collision starts with.

    Attributes:
        index: 0-based number of the collision in the run.
        time: the contact's time as FCD and ``av_steps`` label it [s].
        collider: id of the vehicle that ran into the other.
        victim: id of the vehicle it hit.
        collider_type, victim_type: their vehicle types.
        collider_speed, victim_speed: their speeds at contact [m/s].
        lane: lane of the collision.
    """

    index: int
    time: float
    collider: str
    victim: str
    collider_type: str
    victim_type: str
    collider_speed: float
    victim_speed: float
    lane: str


@dataclass(frozen=True)
class Collision(Contact):
    """One collision as SUMO reported it at its first step of contact (a :class:`Contact`).

    Attributes:
        kind: SUMO's collision type (``collision``, ``frontal``...).
        victim_length: the victim's length [m] (for ``gap_to_victim``).
    """

    kind: str
    victim_length: float


class CollisionRecorder:
    """Keeps the AVs' last steps and, at a collision, their rows of the evidence window.

    Args:
        api: ``libsumo`` (or ``traci``).
        dt: simulation step [s].
    """

    def __init__(self, api, dt: float) -> None:
        self.api = api
        self.dt = dt
        self._steps: deque = deque(maxlen=int(round(WINDOW_S / dt)))
        raw = getattr(api, "_libsumo", None)
        self._get = getattr(raw, "simulation_getCollisions", None) or api.simulation.getCollisions
        self.collisions: list[Collision] = []
        self._av_rows: list[pd.DataFrame] = []
        self._last_contact: dict[frozenset[str], float] = {}

    def add_step(self, t: float, state, v_law, command, v_fs, aeb=None) -> None:
        """Keep one step of the AVs (``state`` a ``FleetState``; arrays per AV) [s, m/s].

        ``aeb``: per AV, whether its emergency brake acted this step (None: no AEB).
        """
        self._steps.append((t, state, v_law, command, v_fs, aeb))

    def check(self, t: float) -> None:
        """Record the collisions of the last SUMO step (``t``: its state's label time [s])."""
        contacts = self._get()
        if not contacts:
            return
        for c in contacts:
            pair = frozenset((c.collider, c.victim))
            last = self._last_contact.get(pair)
            self._last_contact[pair] = t
            if last is not None and t - last <= WINDOW_S:
                continue  # the same contact, still going on
            if len(self.collisions) >= MAX_COLLISIONS:
                continue
            self._add(t, c)

    def _add(self, t: float, c) -> None:
        """One new collision: its facts and the buffered AV rows of both vehicles."""
        try:
            length = float(self.api.vehicle.getLength(c.victim))
        except Exception:  # the victim already left (collision.action remove/teleport)
            length = np.nan
        event = Collision(len(self.collisions), round(t, 6), c.collider, c.victim,
                          c.colliderType, c.victimType, float(c.colliderSpeed),
                          float(c.victimSpeed), c.lane, c.type, length)  # fmt: skip
        self.collisions.append(event)
        for role, vid, vtype in (("collider", c.collider, c.colliderType),
                                 ("victim", c.victim, c.victimType)):  # fmt: skip
            rows = self._av_history(vid)
            if rows is not None:
                rows.insert(0, "collision", event.index)
                rows.insert(1, "role", role)
                rows["type"] = vtype
                self._av_rows.append(rows)

    def _av_history(self, vid: str) -> pd.DataFrame | None:
        """The buffered steps of AV ``vid`` (None when it is no AV of the buffer)."""
        rows = []
        for t, state, v_law, command, v_fs, aeb in self._steps:
            try:
                i = state.ids.index(vid)
            except ValueError:
                continue
            fs = float(v_fs[i]) if v_fs is not None and len(v_fs) > i else np.nan
            cmd = float(command[i])
            rows.append((round(t, 6), vid, float(state.x[i]), float(state.v[i]),
                         state.leaders[i], float(state.s[i]), float(v_law[i]), cmd, fs,
                         _mode(cmd, fs, aeb is not None and bool(aeb[i]))))  # fmt: skip
        if not rows:
            return None
        cols = ["time", "id", "x", "speed", "leader", "gap", "v_law", "command",
                "safety_speed", "mode"]  # fmt: skip
        table = pd.DataFrame(rows, columns=cols)
        table["acceleration"] = table.speed.diff() / self.dt
        table["source"] = "step"
        return table

    def table(self, fcd: Path | None, offsets: dict[str, float]) -> pd.DataFrame | None:
        """The evidence of every recorded collision (None without collisions).

        Args:
            fcd: the run's ``fcd.parquet`` (None or missing: no human rows).
            offsets: mainline ``x`` offset per edge id [m].
        """
        if not self.collisions:
            return None
        parts = list(self._av_rows)
        have = {(int(p.collision.iloc[0]), p.id.iloc[0]) for p in parts}
        wanted = [(e, role, vid, vtype) for e in self.collisions
                  for role, vid, vtype in (("collider", e.collider, e.collider_type),
                                           ("victim", e.victim, e.victim_type))
                  if (e.index, vid) not in have]  # fmt: skip
        frame = None
        if fcd is not None and fcd.exists():
            ids = sorted(
                {e.collider for e in self.collisions} | {e.victim for e in self.collisions}
            )
            frame = pd.read_parquet(fcd, filters=[("vehicle_id", "in", ids)])
            frame = frame.rename(
                columns=lambda c: c.removeprefix("vehicle_").removeprefix("timestep_")
            )
            frame["id"] = frame["id"].astype(str)
            parts += _fcd_rows(frame, offsets, wanted)
        table = pd.concat(parts, ignore_index=True) if parts else pd.DataFrame(columns=COLUMNS)
        table = table.reindex(columns=COLUMNS)
        if frame is not None and "lane" in frame:
            _step_lanes(table, frame)
        events = {e.index: e for e in self.collisions}
        of = table.collision.map(events)
        table["collision_time"] = [e.time for e in of]
        table["collision_lane"] = [e.lane for e in of]
        table["collision_kind"] = [e.kind for e in of]
        table["impact_speed"] = [e.collider_speed if r == "collider" else e.victim_speed
                                 for e, r in zip(of, table.role, strict=True)]  # fmt: skip
        _gap_to_victim(table, self.collisions)
        table = table.sort_values(["collision", "role", "time"], kind="stable")
        return table.reset_index(drop=True)


def _mode(command: float, v_fs: float, aeb: bool = False) -> str:
    """Who set an applied command (see :data:`MODES`)."""
    if command < 0:
        return "sumo"
    if aeb:
        return "aeb"
    if np.isfinite(v_fs) and abs(command - max(0.0, v_fs)) < 1e-6:
        return "safety"
    return "track"


def _step_lanes(table: pd.DataFrame, frame: pd.DataFrame) -> None:
    """The lane of the AVs' step rows: the lane of their last FCD row at or before the step."""
    step = table.source == "step"
    if not step.any():
        return
    rows = table.loc[step, ["time", "id"]].astype({"time": float}).reset_index()
    lanes = frame[["time", "id", "lane"]].astype({"time": float, "lane": str})
    merged = pd.merge_asof(rows.sort_values("time"), lanes.sort_values("time"), on="time",
                           by="id", tolerance=WINDOW_S, direction="backward")  # fmt: skip
    table.loc[merged["index"], "lane"] = merged["lane"].to_numpy()


def _fcd_rows(frame: pd.DataFrame, offsets: dict[str, float], wanted: list) -> list[pd.DataFrame]:
    """FCD rows (``frame``: FCD with SUMO's prefixes dropped) of the wanted vehicles."""
    parts = []
    for event, role, vid, vtype in wanted:
        rows = frame[(frame.id == vid) & (frame.time > event.time - WINDOW_S + 1e-6)
                     & (frame.time <= event.time + 1e-6)].copy()  # fmt: skip
        if rows.empty:
            continue
        lane = rows["lane"].astype(str) if "lane" in rows else pd.Series("", index=rows.index)
        edge = lane.str.rsplit("_", n=1).str[0]
        pos = rows["pos"] if "pos" in rows else np.nan
        rows["x"] = edge.map(offsets).astype(float) + pos
        if "acceleration" not in rows:
            rows["acceleration"] = rows.speed.diff() / rows.time.diff()
        rows = rows.assign(collision=event.index, role=role, type=vtype, lane=lane,
                           source="fcd", leader="", gap=np.nan)  # fmt: skip
        parts.append(rows.reindex(columns=COLUMNS))
    return parts


def _gap_to_victim(table: pd.DataFrame, events: list[Collision]) -> None:
    """Fill ``gap_to_victim`` [m] on the colliders' rows where the victim's ``x`` is known."""
    table["gap_to_victim"] = np.nan
    for e in events:
        mine = table.collision == e.index
        victim = table[mine & (table.role == "victim")].drop_duplicates("time")
        x_victim = victim.set_index(np.round(victim.time, 6)).x
        collider = mine & (table.role == "collider")
        times = np.round(table.loc[collider, "time"].astype(float), 6)
        x_v = times.map(x_victim).astype(float)
        table.loc[collider, "gap_to_victim"] = x_v - e.victim_length - table.loc[collider, "x"]
