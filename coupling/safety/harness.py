"""The standard test scenarios in SUMO: a straight two-lane road, the VUT, scripted targets.

A self-contained harness on the loop's own pieces (not a ``simulation.kind``): the road is the
platoon's :func:`~i24sim.coupling.sumo.platoon.build_road` with two lanes, the run is
:func:`~i24sim.coupling.loop.simulation.run_simulation` with the scenario's AV fleet, sensing,
controller, actuation and safety filter, and :class:`TargetScript` is the step hook that drives
the targets and records every vehicle's state (``safety_trace.parquet``).

The vehicle under test (``vut``) is the only vehicle of the human type: with ``controlled`` the
fleet makes it the AV (``av.penetration = 1``, ``av.first_index = 1``) under
``controller.kind``; without, it is SUMO's IDM (``[drivers]``), the human reference. It keeps
its lane (lane-change mode 0: the protocols test braking, not evasion); its desired speed is
the road's speed limit, the case's test speed. Targets are set every step with speed mode 0
(their speed is the script's, exactly) and change lanes by ``moveTo`` (instantaneous).

Each case runs in its own process (libsumo: one simulation per process):
``python -m i24sim.coupling.safety.harness JOB.json`` (see :func:`run_case_process`).
"""

from __future__ import annotations

import json
import subprocess
import sys
from collections.abc import Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import fields
from pathlib import Path
from xml.sax.saxutils import quoteattr

import pandas as pd

from i24sim.controller.registry import BUILTIN
from i24sim.coupling.execution import run_folder
from i24sim.coupling.loop.simulation import RunOptions, run_simulation
from i24sim.coupling.loop.step_hook import StepHook
from i24sim.coupling.safety.cases import SafetyCase, case
from i24sim.coupling.sumo.demand import Topology
from i24sim.coupling.sumo.detectors import SegmentLayout
from i24sim.coupling.sumo.platoon import (
    LEADER_ACCEL_LIMIT,
    LEADER_MAX_SPEED,
    LEADER_SPEED_MODE,
    ROAD_EDGE,
    ROUTE_ID,
    build_road,
)
from i24sim.coupling.sumo.run_files import RunFiles, timing_options
from i24sim.coupling.sumo.vehicle_types import AV_TYPE, HUMAN_TYPE, vtype_xml
from i24sim.scenarios.schema import Scenario, load_scenario
from i24sim.sumo_net.coordinate import MainlineCoordinate

VUT_ID = "vut"
"""Vehicle id of the vehicle under test."""
TARGET_TYPE = "target"
"""Vehicle type of the scripted targets (never counted by the AV fleet)."""
HUMAN = "human"
"""The reference driver's name (SUMO's IDM) among the controllers of the study."""
TRACE = "safety_trace.parquet"
"""Per step and vehicle: ``time`` [s] (the loop's time after the step, one step after FCD's
label of the same state), ``id``, ``lane``, ``pos`` (front, lane position [m]), ``speed`` [m/s]."""
CASE_FILE = "safety_case.json"
"""The case and driver of a run folder."""
LANES = 2
START_M = 50.0  # [m] the VUT's starting position (its front)
ROAD_MARGIN_M = 200.0  # [m] road beyond the farthest any vehicle can get
BASE_SCENARIO = "paper_platoon.toml"
"""The scenario the harness starts from: Table I humans and the shipped AV settings."""


#: Suffix of a driver with the eq. (4) safety layer (``controller.params.safety = "eq4"``).
EQ4_SUFFIX = "+eq4"


def _runs_by_default(cls: type) -> bool:
    """Whether a controller runs with its default ``Params`` (``circles_rl`` needs a file)."""
    try:
        cls.Params()
    except ValueError:
        return False
    return True


def default_drivers() -> list[str]:
    """The human reference, every shipped controller needing no parameter, each also layered.

    ``circles_rl`` needs its checkpoint: name it with ``--controllers`` and ``--set``.
    """
    kinds = {k: cls for k, cls in BUILTIN.items() if _runs_by_default(cls)}
    layered = [k + EQ4_SUFFIX for k, cls in kinds.items()
               if "safety" in {f.name for f in fields(cls.Params)}]  # fmt: skip
    return [HUMAN, *kinds, *layered]


def case_scenario(c: SafetyCase, driver: str, overrides: dict | None = None) -> Scenario:
    """The scenario of one case and driver (``HUMAN``, a ``controller.kind``, or ``KIND+eq4``).

    Noise-free humans, every counted vehicle an AV (the VUT is the only one), no FCD; then
    ``overrides`` (dotted keys, e.g. ``{"av.aeb": "off"}``).
    """
    kind = "two_layer" if driver == HUMAN else driver.removesuffix(EQ4_SUFFIX)
    layer = {"controller.params.safety": "eq4"} if driver.endswith(EQ4_SUFFIX) else {}
    return load_scenario(
        BASE_SCENARIO,
        {"simulation.horizon_s": c.horizon_s, "drivers.noise": "none", "drivers.noise_params": {},
         "av.penetration": 1.0, "av.first_index": 1, "av.lane_change": "strategic",
         "controller.kind": kind, "outputs.fcd": False, **layer, **(overrides or {})},
    )  # fmt: skip


def _road_length(c: SafetyCase) -> float:
    farthest = max(c.v_ego, *(t.speed for t in c.targets)) * c.horizon_s
    return START_M + max(t.gap_m for t in c.targets) + farthest + ROAD_MARGIN_M


def _routes_xml(c: SafetyCase, scenario: Scenario) -> str:
    d = scenario.drivers
    attrs = {"id": TARGET_TYPE, "vClass": "passenger", "carFollowModel": "IDM",
             "accel": LEADER_ACCEL_LIMIT, "decel": LEADER_ACCEL_LIMIT,
             "emergencyDecel": LEADER_ACCEL_LIMIT, "maxSpeed": LEADER_MAX_SPEED,
             "speedFactor": "norm(1,0)", "length": d.length, "minGap": d.min_gap,
             "color": "blue"}  # fmt: skip
    lines = [
        "<routes>",
        "    <vType " + " ".join(f"{k}={quoteattr(str(v))}" for k, v in attrs.items()) + "/>",
        vtype_xml(HUMAN_TYPE, scenario, av=False),
        vtype_xml(AV_TYPE, scenario, av=True),
        f'    <route id="{ROUTE_ID}" edges="{ROAD_EDGE}"/>',
        f'    <vehicle id="{VUT_ID}" type="{HUMAN_TYPE}" route="{ROUTE_ID}" depart="0" '
        f'departLane="0" departPos="{START_M:.4f}" departSpeed="{c.v_ego:.6f}"/>',
    ]
    for t in c.targets:
        pos = START_M + t.gap_m + d.length
        lines.append(
            f'    <vehicle id="{t.id}" type="{TARGET_TYPE}" route="{ROUTE_ID}" depart="0" '
            f'departLane="{t.lane}" departPos="{pos:.4f}" departSpeed="{t.speed:.6f}"/>'
        )
    lines.append("</routes>")
    return "\n".join(lines) + "\n"


def write_case_files(c: SafetyCase, scenario: Scenario, folder: Path) -> RunFiles:
    """Write road, vehicles, detectors and ``run.sumocfg`` of one case into ``folder``."""
    folder.mkdir(parents=True, exist_ok=True)
    net = build_road(folder, _road_length(c), c.v_ego, lanes=LANES)
    coord = MainlineCoordinate.from_net(net)
    (folder / run_folder.ROUTES).write_text(_routes_xml(c, scenario))
    layout = SegmentLayout(coord, scenario.tse.segment_length_m)
    (folder / run_folder.DETECTORS).write_text(layout.additional_xml(scenario.tse.period_s))
    files = RunFiles.in_folder(folder, net=net, layout=layout, topology=Topology(coord, ()),
                               routes={ROUTE_ID: (ROAD_EDGE,)}, with_fcd=False,
                               horizon_s=c.horizon_s)  # fmt: skip
    files.write_config(
        {
            "net-file": net.name,
            "route-files": run_folder.ROUTES,
            "additional-files": run_folder.DETECTORS,
            **timing_options(scenario, c.horizon_s),
            "collision.mingap-factor": "0",  # a collision: bumpers touch
            "collision.action": "warn",
            "insertion-checks": "none",  # the case places every vehicle itself
            **files.output_options(scenario.outputs, ""),
        }
    )
    return files


class TargetScript(StepHook):
    """Drives the targets of a case and records every vehicle's state each step.

    Each step (SUMO time ``t``): record the state, then for each target trigger its lane change
    when its TTC condition holds (:class:`~i24sim.coupling.safety.cases.Target`) and command
    the speed of the next step: its cruising speed, or after ``brake_at_s`` that speed minus
    ``decel (t - brake_at_s)``, not below 0.
    """

    def __init__(self, c: SafetyCase, dt: float, length: float) -> None:
        self.case = c
        self.dt = dt
        self.length = length
        self.moved: set[str] = set()
        self.rows: list[tuple[float, str, int, float, float]] = []

    def on_step(self, api, t: float) -> None:
        """Record, trigger lane changes, command the targets' speeds."""
        veh = api.vehicle
        present = set(veh.getIDList())
        if not present:
            return
        state = {}
        for vid in sorted(present):
            state[vid] = (veh.getLaneIndex(vid), veh.getLanePosition(vid), veh.getSpeed(vid))
            self.rows.append((round(t, 6), vid, *state[vid]))
        departed = set(api.simulation.getDepartedIDList())
        if VUT_ID in departed:
            veh.setLaneChangeMode(VUT_ID, 0)
        for target in self.case.targets:
            if target.id not in present:
                continue
            if target.id in departed:
                veh.setSpeedMode(target.id, LEADER_SPEED_MODE)
                veh.setLaneChangeMode(target.id, 0)
            if target.move_to is not None and target.id not in self.moved:
                self._maybe_move(veh, target, state)
            veh.setSpeed(target.id, self._speed(target, t + self.dt))

    def _speed(self, target, t: float) -> float:
        if t <= target.brake_at_s:
            return target.speed
        return max(0.0, target.speed - target.decel * (t - target.brake_at_s))

    def _maybe_move(self, veh, target, state: dict) -> None:
        """``moveTo`` the target's new lane once the TTC of its trigger pair is low enough."""
        follower, leader = (target.id, target.move_leader) if target.move_leader else (
            VUT_ID, target.id)  # fmt: skip
        if follower not in state or leader not in state:
            return
        (_, x_f, v_f), (_, x_l, v_l) = state[follower], state[leader]
        gap = x_l - self.length - x_f
        closing = v_f - v_l
        if closing <= 0 or gap / closing > target.move_ttc_s:
            return
        veh.moveTo(target.id, f"{ROAD_EDGE}_{target.move_to}", state[target.id][1])
        self.moved.add(target.id)

    def on_end(self, folder: Path) -> dict:
        """Write the trace; report the lane changes made."""
        table = pd.DataFrame(self.rows, columns=["time", "id", "lane", "pos", "speed"])
        table.to_parquet(folder / TRACE, index=False)
        return {"safety_case": self.case.name, "target_lane_changes": sorted(self.moved)}


def run_case(name: str, driver: str, folder: Path, overrides: dict | None = None) -> dict:
    """Run one case with one driver into ``folder`` (in this process); returns the summary.

    ``overrides`` (dotted keys) apply to the drivers with a controller (not the human).
    """
    c = case(name)
    scenario = case_scenario(c, driver, overrides if driver != HUMAN else None)
    files = write_case_files(c, scenario, folder)
    run_folder.write_json(folder / CASE_FILE, {"case": name, "driver": driver,
                                               "protocol": c.protocol, "what": c.what})  # fmt: skip
    hook = TargetScript(c, scenario.simulation.step_s, scenario.drivers.length)
    return run_simulation(scenario, files, RunOptions(controlled=driver != HUMAN), [hook])


def run_case_process(name: str, driver: str, folder: Path, overrides: dict | None = None) -> None:
    """Run one case in a fresh process (its log: ``folder/run.log``).

    Raises:
        RuntimeError: the process failed (one line, the log's last line).
    """
    folder.mkdir(parents=True, exist_ok=True)
    job = folder / "safety_job.json"
    job.write_text(json.dumps({"case": name, "driver": driver, "folder": str(folder),
                               "overrides": overrides or {}}))  # fmt: skip
    log = folder / run_folder.LOG
    with log.open("w") as fh:
        proc = subprocess.run([sys.executable, "-m", "i24sim.coupling.safety.harness", str(job)],
                              stdout=fh, stderr=subprocess.STDOUT)  # fmt: skip
    if proc.returncode != 0:
        lines = [line for line in log.read_text().splitlines() if line.strip()] or ["no output"]
        raise RuntimeError(f"safety case {name} ({driver}) failed: {lines[-1]}")


def run_cases(
    names: Sequence[str],
    drivers: Sequence[str],
    out: Path,
    jobs: int = 2,
    overrides: dict | None = None,
) -> list[Path]:
    """Run every case with every driver, ``jobs`` processes at a time, into ``out/CASE/DRIVER``.

    ``overrides`` (dotted keys, e.g. ``{"av.aeb": "off"}``) apply to every controlled driver.

    Returns the run folders in case order, then driver order.

    Raises:
        RuntimeError: a run failed (the first failure; the other runs still finish).
    """
    pairs = [(name, driver) for name in names for driver in drivers]
    folders = [Path(out) / name / driver for name, driver in pairs]
    with ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
        futures = [pool.submit(run_case_process, n, d, Path(out) / n / d, overrides)
                   for n, d in pairs]  # fmt: skip
        for future in futures:
            future.result()
    return folders


def main(argv: list[str] | None = None) -> int:
    """``python -m i24sim.coupling.safety.harness JOB.json``: run the job's case."""
    args = sys.argv[1:] if argv is None else argv
    if len(args) != 1:
        print("usage: python -m i24sim.coupling.safety.harness JOB.json", file=sys.stderr)
        return 2
    job = json.loads(Path(args[0]).read_text())
    run_case(job["case"], job["driver"], Path(job["folder"]), job.get("overrides"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
