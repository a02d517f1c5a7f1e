"""The control loop: one SUMO simulation, stepped by libsumo (TraCI only with ``--gui``).

Each step, in this order: ``simulationStep``; admit newly inserted vehicles (every n-th becomes
an AV) and forget arrived ones; run the hooks; when a TSE interval closes, read the detectors
and queue the snapshot; observe all AVs; with a planner, record the probes' pings and run a due
planner update; hand newly arrived profiles to the controller (without a planner a published
snapshot is the profile, delivered at once: :mod:`~i24sim.coupling.tse.planner`); sense the
AVs' leaders, compute all commands in one vectorised call of the controller
(:mod:`i24sim.controller.protocol`), pass them through the actuation model and apply them.
Everything that can be computed once (edge offsets, detector ids, segment centres) is computed
before the loop.

libsumo allows one simulation per process: :func:`run_simulation` is meant to run in a fresh
process (see :mod:`i24sim.coupling.execution.executor`).
"""

from __future__ import annotations

import json
import math
import sys
import time
import xml.etree.ElementTree as ET
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from i24sim.controller import DESIRED_SPEED, SAFETY_SPEED, Observation
from i24sim.coupling.av.actuation import Actuator
from i24sim.coupling.av.aeb import EmergencyBrake
from i24sim.coupling.av.fleet import AVFleet
from i24sim.coupling.av.sensing import LeaderSensor
from i24sim.coupling.execution import run_folder
from i24sim.coupling.execution.errors import RunError
from i24sim.coupling.loop.collisions import CollisionRecorder
from i24sim.coupling.loop.controllers import make_controller
from i24sim.coupling.loop.step_hook import StepHook
from i24sim.coupling.sumo.run_files import RunFiles
from i24sim.coupling.sumo.vehicle_types import (
    AV_LANE_CHANGE_MODES,
    AV_TYPE,
    HUMAN_TYPE,
    av_drivers,
    av_speed_mode,
)
from i24sim.coupling.tse.files import make_tse_feed
from i24sim.coupling.tse.planner import Delivery, Pings, Profile, SpeedPlanner, planner_rngs
from i24sim.scenarios.schema import Scenario
from i24sim.sumo_net.binaries import version as sumo_version
from i24sim.sumo_net.info import beyond_table

__all__ = ["AVTrace", "RunError", "RunOptions", "StepHook", "av_interval", "run_simulation"]

#: How often the loop reports its progress [s of wall time].
PROGRESS_PERIOD_S = 1.0

#: ``progress(simulated_s, horizon_s, wall_s)``: called about every :data:`PROGRESS_PERIOD_S`.
Progress = Callable[[float, float, float], None]


@dataclass(frozen=True)
class RunOptions:
    """How to run one simulation.

    Attributes:
        controlled: mixed-autonomy run (AVs at the scenario's penetration) or baseline (none).
        gui: watch in sumo-gui over TraCI.
        record_commands: also write ``commands.parquet`` (every AV command, for analysis).
        command_line: the user's command line, for the metadata.
    """

    controlled: bool
    gui: bool = False
    record_commands: bool = False
    command_line: str = ""


def av_interval(penetration: float) -> int:
    """Every how many inserted vehicles one is an AV: ``round(1 / p)``, 0 for ``p = 0``."""
    return 0 if penetration <= 0 else max(1, round(1.0 / penetration))


def _api(gui: bool):
    """libsumo, or traci for sumo-gui (imported here: only the chosen one is loaded).

    ``traci.main`` is the TraCI client itself: plain ``traci`` is libsumo when
    ``LIBSUMO_AS_TRACI`` is set (the executor sets it for every worker), and libsumo's own
    in-process GUI can hang in ``close()``.
    """
    if gui:
        import traci.main

        return traci.main
    import libsumo

    return libsumo


class _Clock:
    """Wall time of the run and the part of it spent inside SUMO [s]."""

    def __init__(self) -> None:
        self.now = time.perf_counter
        self.start = self.now()
        self.sumo = 0.0

    def in_sumo(self, call: Callable[[], object]) -> None:
        """Run one SUMO call and add its wall time to :attr:`sumo`."""
        t0 = self.now()
        call()
        self.sumo += self.now() - t0

    @property
    def wall(self) -> float:
        """Wall time since the start [s]."""
        return self.now() - self.start


class _Run:
    """The parts of one simulation (TSE feed, AV fleet, controller, sensing, actuation)."""

    def __init__(self, scenario: Scenario, files: RunFiles, options: RunOptions, api) -> None:
        self.api = api
        self.options = options
        self.dt = dt = scenario.simulation.step_s
        self.n_steps = int(round((files.horizon_s or scenario.simulation.horizon_s) / dt))
        self.det_ids = [d.id for d in files.layout.detectors]
        self.tse = make_tse_feed(scenario, files)
        self.every = av_interval(scenario.av.penetration) if options.controlled else 0
        topo = files.topology
        eligible = None
        if scenario.av.lane_change == "none":
            eligible = frozenset({f"{topo.upstream}__{topo.downstream}"})
        self.fleet = AVFleet(
            api=api,
            offsets=topo.coord.offsets,
            every=self.every,
            av_type=AV_TYPE,
            speed_mode=av_speed_mode(scenario.av),
            lane_change_mode=AV_LANE_CHANGE_MODES[scenario.av.lane_change],
            min_gap=av_drivers(scenario).min_gap,
            route_lanes={rid: topo.lanes_along(edges) for rid, edges in files.routes.items()},
            eligible_routes=eligible,
            counted_type=HUMAN_TYPE,
            first_index=scenario.av.first_index,
            dt=dt,
            forks=topo.forks(),
            decel=scenario.av.decel,
        )
        self.controller = make_controller(scenario, dt)
        knobs = scenario.planner
        ping_rng, loss_rng = planner_rngs(scenario.seed)
        self.delivery = Delivery(knobs.latency_s, knobs.loss, knobs.max_age_s, loss_rng)
        self.direct_profiles = 0  # snapshots sent as profiles without a planner
        self.planner: SpeedPlanner | None = None
        self.pings: Pings | None = None
        if knobs.period_s and self.every:
            self.planner = SpeedPlanner(knobs, topo.coord.length, scenario.tse.period_s,
                                   scenario.tse.segment_length_m)  # fmt: skip
            self.pings = Pings(knobs, ping_rng)
        self.sensor = LeaderSensor.from_scenario(scenario.av, dt, scenario.seed)
        self.actuator = Actuator.from_scenario(scenario.av, dt)
        self.aeb = EmergencyBrake.from_scenario(scenario.av, dt) if self.every else None
        self.trace = AVTrace()
        self.collisions = CollisionRecorder(api, dt)
        self.commands: list[pd.DataFrame] = []
        self.departures: list[tuple[float, tuple[str, ...]]] = []
        # libsumo's simulationStep wrapper also runs TraCI step listeners, which i24sim never
        # adds: the compiled step itself saves a Python call per step
        raw = getattr(api, "_libsumo", None)
        self.sumo_step = getattr(raw, "simulation_step", None) or api.simulationStep

    def step(self, k: int, hooks: Sequence[StepHook], clock: _Clock) -> None:
        """Step ``k`` (1-based): SUMO's step, then the AVs' bookkeeping, hooks, TSE, control.

        A human-driven run (no AVs) skips the fleet, the profile delivery and the control: it
        only records departures, runs the hooks, feeds the TSE and checks for collisions.
        """
        api, dt = self.api, self.dt
        t0 = clock.now()
        self.sumo_step()
        clock.sumo += clock.now() - t0
        t = k * dt
        departed = api.simulation.getDepartedIDList()
        if departed:
            self.departures.append((t, departed))
        fleet, pings = self.fleet, self.pings
        if self.every:
            known = len(fleet.all_ids)
            fleet.admit(departed)
            arrived = api.simulation.getArrivedIDList()
            fleet.drop(arrived)
            if pings is not None:
                new_avs = set(fleet.all_ids[known:])
                pings.admit([v for v in departed if v not in new_avs])
                pings.drop(set(arrived))
        for hook in hooks:
            hook.on_step(api, t)
        tse = self.tse
        if tse.due(t):
            area = api.lanearea
            speeds = np.array([area.getLastIntervalMeanSpeed(d) for d in self.det_ids])
            occupancy = np.array([area.getLastIntervalOccupancy(d) for d in self.det_ids])
            tse.measure(t, speeds, occupancy)
        snap = tse.publish_due(t)
        if not self.every:  # no AV, no profile receiver: nothing else to do
            self.collisions.check(t - dt)
            return
        state = fleet.observe(t) if fleet.ids else None
        # the observed state's time is t - dt, as FCD labels it
        if pings is not None and pings.due(t - dt):
            self._ping(t - dt, state)
        self._plan(t, snap, state)
        if state is not None:
            self._control(k, t, state)
        self.collisions.check(t - dt)

    def _ping(self, t: float, state) -> None:
        """One round of probe pings at the observed time ``t`` [s]: the AVs, connected humans."""
        pings = self.pings
        if state is not None:
            pings.add(t, state.ids, state.x, state.v, av=True)
        if pings.probes:
            veh, offsets = self.api.vehicle, self.fleet.offsets
            x = [offsets.get(veh.getRoadID(v), np.nan) + veh.getLanePosition(v)
                 for v in pings.probes]  # fmt: skip
            speed = [veh.getSpeed(v) for v in pings.probes]
            pings.add(t, pings.probes, np.array(x), np.array(speed), av=False)
        pings.advance()

    def _plan(self, t: float, snap, state) -> None:
        """Publish a profile (the snapshot itself, or the planner's) and deliver arrivals."""
        planner = self.planner
        if planner is None:
            if snap is not None:
                self.delivery.publish(Profile(self.direct_profiles, t, self.tse.x_center,
                                              snap.speed))  # fmt: skip
                self.direct_profiles += 1
        else:
            if snap is not None:
                planner.take(self.tse.x_center, snap)
            if planner.due(t):
                profile = planner.update(t, self.pings.recent(t, planner.asm.history_s))
                if profile is not None:
                    self.delivery.publish(profile)
        slots = state.slots if state is not None else np.empty(0, dtype=np.int64)
        for profile in self.delivery.arrivals(t, slots):
            self.controller.set_tse(profile.x, profile.speed)

    def _control(self, k: int, t: float, state) -> None:
        """Sense, command and actuate every AV of ``state`` (one vectorised call each)."""
        sensed = self.sensor.sense(state)  # (s, v_l, a_l, leaders) as the sensors see them
        s_l, v_l, a_l, _ = sensed
        held = self.delivery.held(t, state.slots)
        obs = Observation(t - self.dt, self.dt, state.ids, state.slots, state.x, state.v, *sensed,
                          profile=held)  # fmt: skip
        controller = self.controller
        v_law = np.asarray(controller.step(obs), dtype=float)
        needs_safety = self.actuator.needs_safety_speed
        wanted = needs_safety or self.options.record_commands
        diagnostics = getattr(controller, "diagnostics", dict)() if wanted else {}
        v_fs = diagnostics.get(SAFETY_SPEED) if needs_safety else None
        v_cmd = self.actuator.apply(state.slots, state.v, v_law, v_fs)
        sumo_driven = np.isnan(state.x) | state.must_change
        if self.aeb is not None:
            v_cmd = self.aeb.apply(obs.t, state, sensed, v_cmd, sumo_driven)
        v_cmd = np.where(sumo_driven, -1.0, v_cmd)
        self.fleet.actuate(state.ids, v_cmd)
        self.trace.add(k - 1, state, v_cmd)
        aeb = self.aeb.last_active if self.aeb is not None else None
        self.collisions.add_step(obs.t, state, v_law.copy(), v_cmd, v_fs, aeb)
        if self.options.record_commands:
            v_des = diagnostics.get(DESIRED_SPEED, np.full(len(v_cmd), np.nan))
            self.commands.append(
                pd.DataFrame(
                    {
                        "time": obs.t,
                        "id": state.ids,
                        "x": state.x,
                        "v": state.v,
                        "s": state.s,
                        "leader": state.leaders,
                        "v_l": state.v_l,
                        "a_l": state.a_l,
                        "s_sensed": s_l,
                        "v_l_sensed": v_l,
                        "a_l_sensed": a_l,
                        "profile": held,
                        "v_des": v_des,
                        "v_law": v_law,
                        "v_cmd": v_cmd,
                        "must_change": state.must_change,
                    }
                )
            )


def run_simulation(
    scenario: Scenario,
    files: RunFiles,
    options: RunOptions,
    hooks: Sequence[StepHook] = (),
    progress: Progress | None = None,
) -> dict:
    """Run one simulation to the horizon and write its outputs into ``files.folder``.

    1. Build the run's parts: TSE feed, AV fleet, controller, sensing and actuation models.
    2. Start SUMO (libsumo, or sumo-gui over TraCI) and the hooks.
    3. Step to the horizon (each step as in the module doc), reporting ``progress``.
    4. Close SUMO, also when a step failed.
    5. Write the outputs and ``summary.json`` (last: a run with a summary is complete).

    Returns the summary.
    """
    api = _api(options.gui)
    run = _Run(scenario, files, options, api)
    clock = _Clock()
    clock.in_sumo(lambda: api.start(files.sumo_command(options.gui)))
    horizon = run.n_steps * run.dt
    try:
        for hook in hooks:
            hook.on_start(api, files)
        last_report = -math.inf
        for k in range(1, run.n_steps + 1):
            run.step(k, hooks, clock)
            if progress is not None and clock.wall - last_report >= PROGRESS_PERIOD_S:
                last_report = clock.wall
                progress(k * run.dt, horizon, last_report)
    finally:
        clock.in_sumo(api.close)
    wall = clock.wall
    if progress is not None:
        progress(horizon, horizon, wall)
    return _write_outputs(scenario, files, options, hooks, run, wall, clock.sumo)


def _write_outputs(
    scenario: Scenario,
    files: RunFiles,
    options: RunOptions,
    hooks: Sequence[StepHook],
    run: _Run,
    wall: float,
    sumo_wall: float,
) -> dict:
    """Every output table of the run, then its ``summary.json``; returns the summary."""
    folder = run_folder.RunFolder(files.folder)
    dt, fleet, tse = run.dt, run.fleet, run.tse
    tse.table().to_parquet(folder.file(run_folder.TSE), index=False)
    if run.planner is not None:
        run.planner.table().to_parquet(folder.file(run_folder.PLANNER), index=False)
        run.pings.table().to_parquet(folder.file(run_folder.PINGS), index=False)
    _write_mainline(folder.file(run_folder.MAINLINE), files)
    if run.every:
        table = run.trace.table(fleet.all_ids, dt)
        table.to_parquet(folder.file(run_folder.AV_STEPS), index=False)
    if options.record_commands:
        table = pd.concat(run.commands, ignore_index=True) if run.commands else pd.DataFrame()
        table.to_parquet(folder.file(run_folder.COMMANDS), index=False)
    changes = pd.DataFrame(
        fleet.leader_changes,
        columns=["time", "av", "old_leader", "new_leader", "gap_before", "gap_after"],
    )
    vehicles = _vehicle_table(run.departures, set(fleet.all_ids))
    vehicles.to_parquet(folder.file(run_folder.VEHICLES), index=False)
    lanechanges = _read_lanechanges(files.lanechanges)
    lanechanges.to_parquet(folder.file(run_folder.LANECHANGES), index=False)
    cut_ins = _cut_ins(changes, lanechanges, dt)
    cut_ins.to_parquet(folder.file(run_folder.CUT_INS), index=False)
    evidence = run.collisions.table(files.fcd, files.topology.coord.offsets)
    if evidence is not None:  # only a run with a collision has the file
        evidence.to_parquet(folder.file(run_folder.COLLISIONS), index=False)
    if run.aeb is not None:
        run.aeb.table().to_parquet(folder.file(run_folder.AEB), index=False)
    simulated = run.n_steps * dt
    summary = {
        "run": "controlled" if options.controlled else "baseline",
        "scenario": scenario.name,
        "scenario_hash": scenario.hash,
        "scenario_file": scenario.source,
        "seed": scenario.seed,
        "sumo_version": sumo_version("sumo"),
        "python": sys.version.split()[0],
        "command_line": options.command_line,
        "sumo_command": " ".join(files.sumo_command(options.gui)),
        "step_s": dt,
        "simulated_s": simulated,
        "wall_s": round(wall, 3),
        "sumo_wall_s": round(sumo_wall, 3),
        "real_time_factor": round(simulated / wall, 3) if wall > 0 else math.inf,
        "penetration": scenario.av.penetration if options.controlled else 0.0,
        "av_every": run.every,
        "avs": fleet.chosen,
        **_read_statistics(files.statistics),
        "lane_changes": int(len(lanechanges)),
        "av_lane_changes": int((lanechanges["type"] == AV_TYPE).sum()) if len(lanechanges) else 0,
        "cut_ins": int(len(cut_ins)),
        "cut_in_gap_before_median_m": _median(cut_ins["gap_before"]),
        "cut_in_gap_after_median_m": _median(cut_ins["gap_after"]),
        "tse_snapshots": len(tse.records),
        "profiles_sent": run.delivery.sent,
        "profiles_lost": run.delivery.lost,
        **(run.aeb.summary() if run.aeb is not None else {}),
    }
    if run.planner is not None:
        summary["planner_updates"] = len(run.planner.rows)
        summary["pings"] = run.pings.count
        summary["probes_connected_humans"] = run.pings.drawn
    for hook in hooks:
        summary.update(hook.on_end(files.folder))
    run_folder.write_json(folder.file(run_folder.SUMMARY), summary)
    return summary


class AVTrace:
    """Every AV's state and applied command at every step (``run_folder.AV_STEPS``).

    Columns of the table: ``time`` [s] (the observed state's time, as FCD labels it), ``id``,
    ``x`` (mainline position [m], NaN off the mainline), ``v`` (speed [m/s]) and ``command``
    (the speed sent to SUMO [m/s]; -1 = SUMO's own model drove the AV that step).
    """

    def __init__(self) -> None:
        self._parts: list[tuple[int, np.ndarray, np.ndarray, np.ndarray, np.ndarray]] = []

    def add(self, step: int, obs, command: np.ndarray) -> None:
        """Record one step (``step`` = index of the observed state's time, ``time / dt``)."""
        self._parts.append(
            (step, obs.slots.astype(np.int32), obs.x.astype(np.float32), obs.v.copy(),
             command.astype(np.float32))
        )  # fmt: skip

    def table(self, ids: Sequence[str], dt: float) -> pd.DataFrame:
        """The recorded steps as one table (ids as a categorical)."""
        if not self._parts:
            return pd.DataFrame(
                {"time": pd.Series(dtype=float), "id": pd.Series(dtype="category"),
                 "x": pd.Series(dtype=np.float32), "v": pd.Series(dtype=float),
                 "command": pd.Series(dtype=np.float32)}
            )  # fmt: skip
        steps = np.concatenate([np.full(len(p[1]), p[0], np.int64) for p in self._parts])
        slots = np.concatenate([p[1] for p in self._parts])
        return pd.DataFrame(
            {
                "time": np.round(steps * dt, 6),
                "id": pd.Categorical.from_codes(slots, categories=list(ids)),
                "x": np.concatenate([p[2] for p in self._parts]),
                "v": np.concatenate([p[3] for p in self._parts]),
                "command": np.concatenate([p[4] for p in self._parts]),
            }
        )


def _median(values: pd.Series) -> float | None:
    """Median of finite values (None when there are none, for JSON)."""
    finite = values[np.isfinite(values.to_numpy(float))] if len(values) else values
    return round(float(finite.median()), 3) if len(finite) else None


def _write_mainline(path: Path, files: RunFiles) -> None:
    """The mainline coordinate and TSE segments, so outputs can be analysed without the net."""
    coord = files.topology.coord
    lay = files.layout
    path.write_text(
        json.dumps(
            {
                "net": str(files.net),
                "length_m": coord.length,
                "edges": list(coord.edges),
                "offsets": coord.offsets,
                "segments": {
                    "x_start": lay.x_start.tolist(),
                    "x_end": lay.x_end.tolist(),
                    "x_center": lay.x_center.tolist(),
                },
                "ramps": [r.__dict__ for r in files.topology.ramps],
                "beyond": beyond_table(coord),
            },
            indent=1,
        )
        + "\n"
    )


def _vehicle_table(departures: list[tuple[float, tuple[str, ...]]], avs: set[str]) -> pd.DataFrame:
    """Inserted vehicles in insertion order: ``order`` (1-based), ``id``, ``depart``, ``av``."""
    ids = [vid for _, batch in departures for vid in batch]
    times = [t for t, batch in departures for _ in batch]
    return pd.DataFrame(
        {
            "order": np.arange(1, len(ids) + 1),
            "id": ids,
            "depart": times,
            "av": [vid in avs for vid in ids],
        }
    )


def _read_statistics(path: Path) -> dict:
    """Counts from SUMO's statistic output."""
    root = ET.parse(path).getroot()
    veh = root.find("vehicles")
    tel = root.find("teleports")
    safety = root.find("safety")
    inserted = int(veh.get("inserted"))
    running = int(veh.get("running"))
    return {
        "loaded": int(veh.get("loaded")),
        "inserted": inserted,
        "arrived": inserted - running,
        "running_at_end": running,
        "waiting_at_end": int(veh.get("waiting")),
        "teleports": int(tel.get("total")),
        "collisions": int(safety.get("collisions")),
        "emergency_stops": int(safety.get("emergencyStops")),
        "emergency_braking": int(safety.get("emergencyBraking", 0)),
    }


_LC_COLUMNS = [
    "time",
    "id",
    "type",
    "from",
    "to",
    "dir",
    "speed",
    "pos",
    "reason",
    "leaderGap",
    "followerGap",
]


def _read_lanechanges(path: Path) -> pd.DataFrame:
    """SUMO's lane-change output as a table (one row per change)."""
    rows = []
    if path.exists():
        for _, elem in ET.iterparse(path):
            if elem.tag == "change":
                rows.append([elem.get(c) for c in _LC_COLUMNS])
                elem.clear()
    table = pd.DataFrame(rows, columns=_LC_COLUMNS)
    for col in ("time", "speed", "pos", "leaderGap", "followerGap"):
        table[col] = pd.to_numeric(table[col], errors="coerce")
    table["dir"] = pd.to_numeric(table["dir"], errors="coerce").astype("Int64")
    return table


def _cut_ins(changes: pd.DataFrame, lanechanges: pd.DataFrame, dt: float) -> pd.DataFrame:
    """Cut-ins: an AV's new leader just changed lanes into the gap ahead of the AV.

    ``gap_before`` is the AV's gap to its previous leader (inf without one within the
    lookahead), ``gap_after`` the gap to the vehicle that cut in [m].
    """
    cols = ["time", "av", "cutter", "gap_before", "gap_after"]
    if changes.empty or lanechanges.empty:
        return pd.DataFrame(columns=cols)
    new = changes[changes.new_leader != ""]
    lc = lanechanges[["time", "id"]].rename(columns={"id": "new_leader", "time": "lc_time"})
    merged = new.merge(lc, on="new_leader")
    # The new leader changed lanes just now and slotted in between the AV and its old leader.
    hit = merged[
        (merged.time - merged.lc_time).between(-1e-6, 2 * dt + 1e-6)
        & (merged.gap_after < merged.gap_before)
    ]
    hit = hit.drop_duplicates(["time", "av"])
    return hit.rename(columns={"new_leader": "cutter"})[cols].reset_index(drop=True)
