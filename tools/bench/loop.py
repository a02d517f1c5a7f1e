"""Benchmark of the control loop against plain ``sumo`` on the same exported configuration.

The controlled run writes its SUMO inputs (``run.sumocfg``, routes, detectors, boundary) into
its folder. The reference replays exactly that configuration with the ``sumo`` binary, with the
same outputs (FCD, detectors, statistics, lane changes), in a copy of the folder, so the ratio
measures what the libsumo loop adds: stepping from Python, AV observation and actuation, the
controller and the TSE. A third timing, libsumo stepping the same configuration with nothing
else in the loop (``python -m i24sim.tools.bench.loop CONFIG N_STEPS``), separates the library's
own cost from the loop's; a fourth, libsumo stepping while reading the AVs' state the way the
fleet does and nothing else (``... CONFIG N_STEPS EVERY``), is the floor of any Python loop
that observes every ``EVERY``-th vehicle each step; a fifth, libsumo stepping it while
replaying a controlled run's recorded AV commands and nothing else (``... CONFIG N_STEPS 0
COMMANDS SPEED_MODE LANE_CHANGE_MODE``), is SUMO's own cost of the controlled traffic (the
same trajectories as the loop's, checked on the FCD) without any of the loop's Python work
between the steps. The human-driven run is timed the same
way against the binary on its own exported configuration: its loop has no AVs, no controller
and no planner, so its ratio is what the loop costs a run that only steps, feeds the TSE and
records.
"""

from __future__ import annotations

import functools
import math
import shutil
import subprocess
import sys
import tempfile
import threading
import time
import xml.etree.ElementTree as ET
from collections import defaultdict
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TypeVar

import numpy as np
import pandas as pd

from i24sim.coupling.av.fleet import AVFleet
from i24sim.coupling.execution import run_folder
from i24sim.coupling.execution.run_folder import COMMANDS, FCD, STATISTICS, PairFolder, RunFolder
from i24sim.coupling.runner import PairOptions, run_pair
from i24sim.coupling.sumo.network_files import write_run_files
from i24sim.coupling.sumo.vehicle_types import (
    AV_LANE_CHANGE_MODES,
    AV_TYPE,
    HUMAN_TYPE,
    av_speed_mode,
)
from i24sim.scenarios.schema import Scenario
from i24sim.sumo_net.binaries import binary

#: A run's SUMO inputs, the configuration first.
_INPUTS = (run_folder.SUMO_CONFIG, run_folder.ROUTES, run_folder.DETECTORS, run_folder.BOUNDARY)
T = TypeVar("T")
#: This module: the child process of :func:`libsumo_stepping` (``python -m CHILD ...``).
CHILD = "i24sim.tools.bench.loop"


@dataclass(frozen=True)
class BenchResult:
    """Timings of one benchmark (medians over the repetitions).

    Attributes:
        simulated_s: simulated time [s].
        loop_wall_s: wall time of the controlled libsumo run [s].
        loop_in_sumo_s: of that, the time inside libsumo's start, simulationStep and close
            [s]; the rest is the loop's own work (observation, controller, TSE, bookkeeping).
        sumo_wall_s: wall time of plain ``sumo`` on the same configuration [s].
        vehicle_steps: vehicle updates plain ``sumo`` performed.
        avs: AVs in the controlled run.
        loop_vehicle_steps: vehicle updates of the controlled run (its AVs drive differently,
            so its traffic, and the work per step, differs slightly from the reference's).
        stepping_wall_s: libsumo stepping the same configuration with nothing else in the
            loop [s] (the library's own cost against the binary).
        observing_wall_s: libsumo stepping it while observing every ``av_every``-th vehicle
            with the fleet's getters, no controller, no commands [s] (the floor of the loop).
        observed_avs: vehicles the observation-only timing observed (its traffic is the
            reference's, so about ``avs``).
        replaying_wall_s: libsumo stepping it while replaying a controlled run's recorded AV
            commands, nothing else in the loop [s] (SUMO's cost of the controlled traffic).
        replay_identical: whether the replay's FCD equals the recorded run's (the replayed
            traffic is the controlled run's).
        human_wall_s: wall time of the human-driven libsumo run [s].
        human_in_sumo_s: of that, the time inside libsumo [s].
        human_sumo_wall_s: plain ``sumo`` on the human-driven run's exported configuration [s].
        repeat: how many rounds of the timings were run, alternately.
        ratios: loop / sumo of each round.
        human_ratios: human-driven loop / sumo of each round.
        stepping_ratios: libsumo stepping alone / sumo of each round (side by side only).
        observing_ratios: stepping + observing / sumo of each round (side by side only).
        replaying_ratios: replaying the commands / sumo of each round (side by side only).
        side_by_side: each timing ran at the same time as the binary on the other core.
    """

    simulated_s: float
    loop_wall_s: float
    loop_in_sumo_s: float
    sumo_wall_s: float
    vehicle_steps: int
    avs: int
    loop_vehicle_steps: int
    stepping_wall_s: float = math.nan
    observing_wall_s: float = math.nan
    observed_avs: int = 0
    replaying_wall_s: float = math.nan
    replay_identical: bool = False
    human_wall_s: float = math.nan
    human_in_sumo_s: float = math.nan
    human_sumo_wall_s: float = math.nan
    repeat: int = 1
    ratios: tuple[float, ...] = ()
    human_ratios: tuple[float, ...] = ()
    stepping_ratios: tuple[float, ...] = ()
    observing_ratios: tuple[float, ...] = ()
    replaying_ratios: tuple[float, ...] = ()
    side_by_side: bool = False

    @property
    def ratio(self) -> float:
        """Controlled-run time over plain-sumo time (median of the pairs)."""
        return float(np.median(self.ratios)) if self.ratios else self.loop_wall_s / self.sumo_wall_s

    @property
    def human_ratio(self) -> float:
        """Human-driven run time over plain-sumo time on its configuration (median)."""
        return float(np.median(self.human_ratios)) if self.human_ratios else math.nan

    def _vs_sumo(self, wall: float, ratios: tuple[float, ...]) -> float:
        """A timing over the binary's: the median of paired ratios when there are any."""
        return float(np.median(ratios)) if ratios else wall / self.sumo_wall_s

    def as_dict(self) -> dict:
        """JSON-able dict with derived rates."""
        return {
            "simulated_s": self.simulated_s,
            "repeat": self.repeat,
            "side_by_side": self.side_by_side,
            "loop_wall_s": round(self.loop_wall_s, 2),
            "loop_in_sumo_s": round(self.loop_in_sumo_s, 2),
            "loop_own_share": round(1.0 - self.loop_in_sumo_s / self.loop_wall_s, 4),
            "sumo_wall_s": round(self.sumo_wall_s, 2),
            "ratio": round(self.ratio, 3),
            "ratios": [round(r, 3) for r in self.ratios],
            "libsumo_vs_sumo": round(self.loop_in_sumo_s / self.sumo_wall_s, 3),
            "stepping_wall_s": round(self.stepping_wall_s, 2),
            "stepping_vs_sumo": round(self._vs_sumo(self.stepping_wall_s, self.stepping_ratios), 3),
            "observing_wall_s": round(self.observing_wall_s, 2),
            "observing_vs_sumo": round(
                self._vs_sumo(self.observing_wall_s, self.observing_ratios), 3
            ),
            "replaying_wall_s": round(self.replaying_wall_s, 2),
            "replaying_vs_sumo": round(
                self._vs_sumo(self.replaying_wall_s, self.replaying_ratios), 3
            ),
            "replay_identical": self.replay_identical,
            "real_time_factor_loop": round(self.simulated_s / self.loop_wall_s, 2),
            "real_time_factor_sumo": round(self.simulated_s / self.sumo_wall_s, 2),
            "vehicle_steps": self.vehicle_steps,
            "vehicle_steps_loop": self.loop_vehicle_steps,
            "vehicle_steps_per_s_loop": round(self.loop_vehicle_steps / self.loop_wall_s),
            "vehicle_steps_per_s_sumo": round(self.vehicle_steps / self.sumo_wall_s),
            "avs": self.avs,
            "observed_avs": self.observed_avs,
            "human_wall_s": round(self.human_wall_s, 2),
            "human_sumo_wall_s": round(self.human_sumo_wall_s, 2),
            "human_ratio": round(self.human_ratio, 3),
            "human_ratios": [round(r, 3) for r in self.human_ratios],
            "human_own_share": round(1.0 - self.human_in_sumo_s / self.human_wall_s, 4),
        }


def _copy_inputs(run_dir: Path, tmp: str) -> Path:
    """Copy a run's SUMO inputs into ``tmp``; the path of the copied configuration."""
    run = RunFolder(run_dir)
    for name in _INPUTS:
        if run.has(name):
            shutil.copy(run.file(name), tmp)
    return Path(tmp) / _INPUTS[0]


@dataclass(frozen=True)
class Replay:
    """A controlled run's recorded AV commands, to replay through libsumo with nothing else.

    Attributes:
        commands: the run's ``commands.parquet`` (``--record-commands``).
        speed_mode: the AVs' SUMO speed mode (as the fleet sets it on admission).
        lane_change_mode: the AVs' SUMO lane-change mode.
    """

    commands: Path
    speed_mode: int
    lane_change_mode: int

    @classmethod
    def of(cls, run_dir: Path, scenario: Scenario) -> Replay:
        """The replay of a run recorded with ``--record-commands`` from ``scenario``."""
        return cls(
            RunFolder(run_dir).file(COMMANDS),
            av_speed_mode(scenario.av),
            AV_LANE_CHANGE_MODES[scenario.av.lane_change],
        )

    def args(self) -> list[str]:
        """The child's arguments after ``CONFIG N_STEPS 0``."""
        return [str(self.commands), str(self.speed_mode), str(self.lane_change_mode)]


def _child(
    run_dir: Path, args: list[str], fcd: bool = False
) -> tuple[list[str], pd.DataFrame | None]:
    """Run this module's child on a copy of a run's inputs; (its output words, its FCD table).

    The FCD (``fcd=True``) is read after the child exited, before the copy is removed; None
    when the configuration writes no parquet FCD.
    """
    with tempfile.TemporaryDirectory(prefix="i24sim-bench-") as tmp:
        config = _copy_inputs(run_dir, tmp)
        done = subprocess.run(
            [sys.executable, "-m", CHILD, str(config), *args],
            check=True,
            capture_output=True,
            text=True,
        )
        table = RunFolder(tmp).file(FCD)
        return done.stdout.split(), pd.read_parquet(table) if fcd and table.exists() else None


def libsumo_stepping(run_dir: Path, n_steps: int, observe_every: int = 0) -> tuple[float, int]:
    """Wall time [s] of libsumo stepping a run's configuration ``n_steps`` times.

    Nothing else in the loop, or, with ``observe_every > 0``, observing every
    ``observe_every``-th inserted vehicle each step exactly as the fleet does. Runs in its
    own process (libsumo is one simulation per process) on a copy of the inputs. Returns
    (wall [s], vehicles observed).
    """
    words, _ = _child(run_dir, [str(n_steps), str(observe_every)])
    return float(words[-2]), int(words[-1])


def libsumo_replaying(recorded: Path, n_steps: int, replay: Replay) -> tuple[float, bool]:
    """Wall time [s] of libsumo stepping a recorded run's configuration, replaying its commands.

    Each step only applies the recorded run's AV commands of that step (and, at an AV's first
    command, its type and modes, as the fleet's admission does): SUMO computes the controlled
    run's traffic with none of the loop's Python work between the steps. Returns (wall [s],
    whether the replay's FCD equals ``recorded``'s, i.e. the traffic was the controlled run's).
    """
    words, fcd = _child(recorded, [str(n_steps), "0", *replay.args()], fcd=True)
    own = RunFolder(recorded).file(FCD)
    same = fcd is not None and own.exists() and fcd.equals(pd.read_parquet(own))
    return float(words[-2]), same


def plain_sumo(run_dir: Path) -> tuple[float, int]:
    """Run ``sumo -c run.sumocfg`` on a copy of a run's inputs; (wall [s], vehicle updates)."""
    with tempfile.TemporaryDirectory(prefix="i24sim-bench-") as tmp:
        config = _copy_inputs(run_dir, tmp)
        t0 = time.perf_counter()
        subprocess.run(
            [binary("sumo"), "-c", str(config)],
            check=True,
            capture_output=True,
        )
        wall = time.perf_counter() - t0
        return wall, vehicle_updates(RunFolder(tmp).file(STATISTICS))


def vehicle_updates(statistics: Path) -> int:
    """Vehicle updates of a run, from SUMO's statistic output."""
    perf = ET.parse(statistics).getroot().find("performance")
    return round(float(perf.get("vehicleUpdatesPerSecond")) * float(perf.get("clockDuration")))


def _beside_sumo(config_run: Path, timed: Callable[[], T]) -> tuple[T, tuple[float, int]]:
    """Run ``timed()`` while plain ``sumo`` runs ``config_run``'s inputs on the other core.

    Both start together, so a drift of the machine's speed (on a shared host, single
    timings of the same run varied by up to 1.8x) slows both alike. Returns (``timed()``'s
    result, the binary's (wall time [s], vehicle updates)).
    """
    box: list[tuple[float, int]] = []
    thread = threading.Thread(target=lambda: box.append(plain_sumo(config_run)))
    thread.start()
    try:
        result = timed()
    finally:
        thread.join()
    return result, box[0]


class _Rounds:
    """The timings of a benchmark's rounds, per quantity, and the result of their medians."""

    def __init__(self) -> None:
        self.cols: dict[str, list[float]] = defaultdict(list)

    def run(self, prefix: str, summary: dict, ref: float) -> None:
        """One loop run (``prefix`` "" controlled, "human_" human-driven) against ``ref`` [s]."""
        self.cols[f"{prefix}wall"].append(summary["wall_s"])
        self.cols[f"{prefix}in_sumo"].append(summary["sumo_wall_s"])
        self.cols[f"{prefix}ref"].append(ref)
        self.cols[f"{prefix}ratio"].append(summary["wall_s"] / ref)

    def result(
        self,
        controlled: dict,
        updates: tuple[int, int],
        observed: int,
        replay_identical: bool,
        side_by_side: bool,
    ) -> BenchResult:
        """Medians of every quantity; ``updates`` = (binary's, controlled run's) vehicle updates."""
        med = {k: float(np.median(v)) for k, v in self.cols.items()}
        return BenchResult(
            simulated_s=controlled["simulated_s"],
            loop_wall_s=med["wall"],
            loop_in_sumo_s=med["in_sumo"],
            sumo_wall_s=med["ref"],
            vehicle_steps=updates[0],
            avs=controlled["avs"],
            loop_vehicle_steps=updates[1],
            stepping_wall_s=med["stepping"],
            observing_wall_s=med["observing"],
            observed_avs=observed,
            replaying_wall_s=med["replaying"],
            replay_identical=replay_identical,
            human_wall_s=med["human_wall"],
            human_in_sumo_s=med["human_in_sumo"],
            human_sumo_wall_s=med["human_ref"],
            repeat=len(self.cols["ratio"]),
            ratios=tuple(self.cols["ratio"]),
            human_ratios=tuple(self.cols["human_ratio"]),
            stepping_ratios=tuple(self.cols.get("stepping_ratio", ())),
            observing_ratios=tuple(self.cols.get("observing_ratio", ())),
            replaying_ratios=tuple(self.cols.get("replaying_ratio", ())),
            side_by_side=side_by_side,
        )


def _recorded(scenario: Scenario, tmp: str) -> Path:
    """The controlled run with its commands recorded (``--record-commands``; not timed)."""
    opts = PairOptions(jobs=1, kinds=("controlled",), record_commands=True)
    return PairFolder(run_pair(scenario, Path(tmp) / "recorded", opts)).run("controlled").path


def benchmark_side_by_side(
    scenario: Scenario, repeat: int = 3, work_dir: Path | None = None
) -> BenchResult:
    """As :func:`benchmark`, but every timing runs at the same time as the binary.

    Each round pairs the binary (on the exported configuration, written once) with, in turn,
    the controlled run, the human-driven run, libsumo stepping alone, stepping while
    observing and stepping while replaying the controlled run's commands; each ratio is of
    one pair, and the medians are over the rounds.
    """
    rounds = _Rounds()
    with tempfile.TemporaryDirectory(prefix="i24sim-bench-", dir=work_dir) as tmp:
        prep = Path(tmp) / "inputs"
        write_run_files(scenario, prep)
        n_steps = round(scenario.simulation.horizon_s / scenario.simulation.step_s)
        recorded = _recorded(scenario, tmp)
        replay = Replay.of(recorded, scenario)
        for r in range(max(1, repeat)):
            for kind, prefix in (("controlled", ""), ("baseline", "human_")):
                opts = PairOptions(jobs=1, kinds=(kind,))
                timed = functools.partial(run_pair, scenario, Path(tmp) / f"{kind}-{r}", opts)
                folder, (ref, updates) = _beside_sumo(prep, timed)
                summary = PairFolder(folder).run(kind).summary()
                rounds.run(prefix, summary, ref)
                if kind == "controlled":
                    run, controlled = PairFolder(folder).run(kind), summary
            for key, every in (("stepping", 0), ("observing", controlled["av_every"])):
                timed = functools.partial(libsumo_stepping, run.path, n_steps, every)
                (wall, observed), (ref, _) = _beside_sumo(prep, timed)
                rounds.cols[key].append(wall)
                rounds.cols[f"{key}_ratio"].append(wall / ref)
            timed = functools.partial(libsumo_replaying, recorded, n_steps, replay)
            (wall, identical), (ref, _) = _beside_sumo(prep, timed)
            rounds.cols["replaying"].append(wall)
            rounds.cols["replaying_ratio"].append(wall / ref)
        loop_updates = vehicle_updates(run.file(STATISTICS))
    return rounds.result(controlled, (updates, loop_updates), observed, identical, True)


def benchmark(scenario: Scenario, repeat: int = 3, work_dir: Path | None = None) -> BenchResult:
    """Time the controlled and human-driven runs and plain ``sumo`` on their configurations.

    Seven timings, alternately ``repeat`` times, medians reported (single timings of the
    same run vary by 10-20 % on a shared machine): the controlled run, libsumo stepping its
    exported configuration with nothing else in the loop, libsumo stepping it while only
    observing the AVs, libsumo stepping it while replaying the controlled run's commands
    (recorded once, before the rounds), the ``sumo`` binary on it, then the human-driven run
    and the binary on its exported configuration. One simulation at a time.
    """
    rounds = _Rounds()
    with tempfile.TemporaryDirectory(prefix="i24sim-bench-", dir=work_dir) as keep:
        recorded = _recorded(scenario, keep)
        replay = Replay.of(recorded, scenario)
        for _ in range(max(1, repeat)):
            with tempfile.TemporaryDirectory(prefix="i24sim-bench-", dir=work_dir) as tmp:
                pair = PairFolder(run_pair(scenario, Path(tmp) / "run", PairOptions(jobs=1)))
                base = pair.run("baseline")
                rounds.run("human_", base.summary(), plain_sumo(base.path)[0])
                run = pair.run("controlled")
                summary = run.summary()
                n_steps = round(summary["simulated_s"] / summary["step_s"])
                rounds.cols["stepping"].append(libsumo_stepping(run.path, n_steps)[0])
                wall, observed = libsumo_stepping(run.path, n_steps, summary["av_every"])
                rounds.cols["observing"].append(wall)
                wall, identical = libsumo_replaying(recorded, n_steps, replay)
                rounds.cols["replaying"].append(wall)
                sumo_wall, updates = plain_sumo(run.path)
                rounds.run("", summary, sumo_wall)
                loop_updates = vehicle_updates(run.file(STATISTICS))
    return rounds.result(summary, (updates, loop_updates), observed, identical, False)


def _step_only(config: str, n_steps: int, observe_every: int = 0) -> tuple[float, int]:
    """libsumo: start ``config``, step ``n_steps`` times, close; (wall [s], vehicles observed).

    With ``observe_every > 0`` every ``observe_every``-th inserted human is observed each step
    through :meth:`AVFleet.observe` (five getters per vehicle), but keeps the human type and
    SUMO's default speed and lane-change modes and is never commanded, so the traffic is the
    reference's. Not observed: the lane-fork leader check (it needs the network).
    """
    import libsumo  # only the child process steps libsumo

    fleet = AVFleet(
        api=libsumo,
        offsets={},
        every=observe_every,
        av_type=HUMAN_TYPE,
        speed_mode=31,  # SUMO's default speed mode
        lane_change_mode=1621,  # SUMO's default lane-change mode
        min_gap=0.0,
        route_lanes={},
        counted_type=HUMAN_TYPE,
    )
    t0 = time.perf_counter()
    libsumo.start(["sumo", "-c", config])
    for k in range(1, n_steps + 1):
        libsumo.simulationStep()
        if observe_every:
            fleet.admit(libsumo.simulation.getDepartedIDList())
            fleet.drop(libsumo.simulation.getArrivedIDList())
            if fleet.ids:
                fleet.observe(k * fleet.dt)
    libsumo.close()
    return time.perf_counter() - t0, fleet.chosen


def _replay_only(config: str, n_steps: int, replay: Replay) -> float:
    """libsumo: start ``config``, step it replaying ``replay``'s commands, close; wall [s].

    A command recorded at the observed time ``t`` was sent after step ``k = t / dt + 1`` (the
    loop observes the state of ``t = (k - 1) dt`` after step ``k``); an AV's first command is
    in its departure step, where the fleet admits it, so its type and modes are set then.
    """
    import libsumo  # only the child process steps libsumo

    table = pd.read_parquet(replay.commands, columns=["time", "id", "v_cmd"])
    dt = float(ET.parse(config).getroot().find(".//step-length").get("value"))
    step = np.rint(table["time"].to_numpy() / dt).astype(np.int64) + 1
    ids, values = table["id"].tolist(), table["v_cmd"].to_numpy()
    bounds = np.flatnonzero(np.diff(step)) + 1
    by_step = {
        int(step[a]): (ids[a:b], values[a:b])
        for a, b in zip(np.r_[0, bounds], np.r_[bounds, len(ids)], strict=True)
    }
    fleet = AVFleet(  # the fleet's own admission and actuation calls, nothing else
        api=libsumo,
        offsets={},
        every=1,
        av_type=AV_TYPE,
        speed_mode=replay.speed_mode,
        lane_change_mode=replay.lane_change_mode,
        min_gap=0.0,
        route_lanes={},
        counted_type=HUMAN_TYPE,
    )
    admitted: set[str] = set()
    t0 = time.perf_counter()  # as _step_only: start, steps and close
    libsumo.start(["sumo", "-c", config])
    for k in range(1, n_steps + 1):
        libsumo.simulationStep()
        now = by_step.get(k)
        if now is None:
            continue
        for vid in now[0]:
            if vid not in admitted:
                fleet.take_over(vid)
                admitted.add(vid)
        fleet.actuate(*now)
    libsumo.close()
    return time.perf_counter() - t0


if __name__ == "__main__":  # python -m i24sim.tools.bench.loop CONFIG N_STEPS [EVERY [REPLAY...]]
    if len(sys.argv) > 4:
        replay = Replay(Path(sys.argv[4]), int(sys.argv[5]), int(sys.argv[6]))
        print(f"{_replay_only(sys.argv[1], int(sys.argv[2]), replay):.6f} 0")
    else:
        every = int(sys.argv[3]) if len(sys.argv) > 3 else 0
        wall, observed = _step_only(sys.argv[1], int(sys.argv[2]), every)
        print(f"{wall:.6f} {observed}")
