"""Where the loop's own work goes: a per-component profile of one simulation.

``i24sim bench profile SCENARIO`` runs the human-driven and the controlled simulation of a
scenario one after the other, each in its own process (libsumo: one simulation per process),
with a wall-clock accumulator wrapped around each component of the loop (the fleet's
observation and actuation, the sensing and actuation models, the AEB, the controller, the
planner and profile bookkeeping, the collision recorder, the ``av_steps`` trace, the progress
file, the detectors and TSE, departures and arrivals, the step hooks). Time spent in a nested
component is subtracted from its parent, so the shares add up to the loop's own work: its wall
time minus the time inside libsumo's start, steps and close.

The wrappers cost about a microsecond per call, so the profiled run is a little slower than an
unprofiled one; use ``bench run`` for ratios to the binary and this for shares.
"""

from __future__ import annotations

import functools
import importlib
import json
import subprocess
import sys
import tempfile
import time
from collections import defaultdict
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from i24sim.coupling import worker
from i24sim.coupling.execution.executor import Job
from i24sim.coupling.execution.run_folder import RUN_KINDS
from i24sim.coupling.loop import simulation as sim
from i24sim.scenarios.schema import Scenario

#: This module: the child process of :func:`profile_run` (``python -m CHILD JOB.json``).
CHILD = "i24sim.tools.bench.profile"
#: The label of libsumo's own time (not part of the loop's own work).
SUMO = "libsumo (start, steps, close)"

#: (component, module, class or ``""`` for a module function, attribute) of every wrapped call.
COMPONENTS: tuple[tuple[str, str, str, str], ...] = (
    ("observation (AVFleet.observe)", "i24sim.coupling.av.fleet", "AVFleet", "observe"),
    ("departures / arrivals", "i24sim.coupling.av.fleet", "AVFleet", "admit"),
    ("departures / arrivals", "i24sim.coupling.av.fleet", "AVFleet", "drop"),
    ("actuation: setSpeed (AVFleet.actuate)", "i24sim.coupling.av.fleet", "AVFleet", "actuate"),
    ("sensing model (LeaderSensor.sense)", "i24sim.coupling.av.sensing", "LeaderSensor", "sense"),
    ("actuation model (Actuator.apply)", "i24sim.coupling.av.actuation", "Actuator", "apply"),
    ("AEB (EmergencyBrake.apply)", "i24sim.coupling.av.aeb", "EmergencyBrake", "apply"),
    ("av_steps recording (AVTrace.add)", "i24sim.coupling.loop.simulation", "AVTrace", "add"),
    ("collision recorder", "i24sim.coupling.loop.collisions", "CollisionRecorder", "add_step"),
    ("collision recorder", "i24sim.coupling.loop.collisions", "CollisionRecorder", "check"),
    ("planner / profile bookkeeping", "i24sim.coupling.loop.simulation", "_Run", "_plan"),
    ("planner / profile bookkeeping", "i24sim.coupling.tse.planner", "Delivery", "held"),
    ("planner pings", "i24sim.coupling.loop.simulation", "_Run", "_ping"),
    ("the rest of the control step", "i24sim.coupling.loop.simulation", "_Run", "_control"),
    ("the step's own body", "i24sim.coupling.loop.simulation", "_Run", "step"),
    ("progress file", "i24sim.coupling.worker", "", "write_progress"),
)
#: Components wrapped on the run's own objects once they exist (their classes vary by
#: scenario): (component, attribute of ``_Run``, methods).
PER_RUN: tuple[tuple[str, str, tuple[str, ...]], ...] = (
    ("controller (step, diagnostics)", "controller", ("step", "diagnostics")),
    ("detectors / TSE", "tse", ("due", "measure", "publish_due")),
)


@dataclass
class _Timers:
    """Accumulated exclusive wall time [s] and call counts per component."""

    wall: dict[str, float] = field(default_factory=lambda: defaultdict(float))
    calls: dict[str, int] = field(default_factory=lambda: defaultdict(int))
    stack: list[float] = field(default_factory=list)

    def wrap(self, name: str, f: Callable) -> Callable:
        """``f`` with its exclusive wall time added to ``name`` (nested time subtracted)."""
        now, stack = time.perf_counter, self.stack

        @functools.wraps(f)
        def timed(*args, **kwargs):
            t0 = now()
            stack.append(0.0)
            try:
                return f(*args, **kwargs)
            finally:
                dt = now() - t0
                self.wall[name] += dt - stack.pop()
                self.calls[name] += 1
                if stack:
                    stack[-1] += dt

        return timed


def _install(timers: _Timers) -> None:
    """Wrap every component of :data:`COMPONENTS`, libsumo's calls and the per-run objects."""
    import libsumo  # only the child process loads SUMO

    for name, module, cls, attr in COMPONENTS:
        owner = importlib.import_module(module)
        owner = getattr(owner, cls) if cls else owner
        setattr(owner, attr, timers.wrap(name, getattr(owner, attr)))
    for attr in ("getDepartedIDList", "getArrivedIDList"):
        raw = getattr(libsumo.simulation, attr)
        setattr(libsumo.simulation, attr, timers.wrap("departures / arrivals", raw))
    make_hooks = worker.make_hooks

    def hooks(*args, **kwargs) -> list:
        made = make_hooks(*args, **kwargs)
        for hook in made:
            hook.on_step = timers.wrap("step hooks", hook.on_step)
        return made

    worker.make_hooks = hooks
    init = sim._Run.__init__
    in_sumo = sim._Clock.in_sumo

    def run_init(run, *args, **kwargs) -> None:
        init(run, *args, **kwargs)
        run.sumo_step = timers.wrap(SUMO, run.sumo_step)
        for name, attr, methods in PER_RUN:
            obj = getattr(run, attr)
            for method in methods:
                if hasattr(obj, method):
                    setattr(obj, method, timers.wrap(name, getattr(obj, method)))

    sim._Run.__init__ = run_init
    sim._Clock.in_sumo = lambda clock, call: in_sumo(clock, timers.wrap(SUMO, call))


def _profile_job(job_path: Path) -> dict:
    """Run one job file with the timers installed; the profile as a JSON-able dict."""
    timers = _Timers()
    _install(timers)
    t0 = time.perf_counter()
    summary = worker.run_job_file(job_path)
    total = time.perf_counter() - t0
    sumo = timers.wall.pop(SUMO, 0.0)
    timers.calls.pop(SUMO, None)
    own = sum(timers.wall.values())
    return {
        "job_wall_s": total,
        "loop_wall_s": summary["wall_s"],
        "sumo_wall_s": sumo,
        "own_s": own,
        "avs": summary.get("avs", 0),
        "components": {k: [timers.wall[k], timers.calls[k]] for k in timers.wall},
    }


@dataclass(frozen=True)
class LoopProfile:
    """The loop's own work of one simulation, per component.

    Attributes:
        kind: run kind (``baseline`` or ``controlled``).
        loop_wall_s: the loop's wall time as the run's summary reports it [s].
        sumo_wall_s: of that, inside libsumo [s].
        own_s: the wrapped components' exclusive time, the loop's own work [s].
        avs: AVs in the run.
        components: component -> (exclusive wall time [s], calls), largest first.
    """

    kind: str
    loop_wall_s: float
    sumo_wall_s: float
    own_s: float
    avs: int
    components: tuple[tuple[str, float, int], ...]

    @property
    def own_share(self) -> float:
        """The loop's own work as a share of its wall time."""
        return self.own_s / self.loop_wall_s


def profile_run(scenario: Scenario, kind: str) -> LoopProfile:
    """Profile the ``kind`` simulation of ``scenario`` in a child process."""
    with tempfile.TemporaryDirectory(prefix="i24sim-profile-") as tmp:
        job = Job(scenario=scenario, controlled=kind == "controlled")
        job_path = Path(tmp) / "job.json"
        job_path.write_text(json.dumps(job.to_dict(Path(tmp) / "run")))
        done = subprocess.run(
            [sys.executable, "-m", CHILD, str(job_path)], check=True, capture_output=True, text=True
        )
    d = json.loads(done.stdout.strip().splitlines()[-1])
    rows = sorted(((k, w, c) for k, (w, c) in d["components"].items()), key=lambda r: -r[1])
    return LoopProfile(kind, d["loop_wall_s"], d["sumo_wall_s"], d["own_s"], d["avs"], tuple(rows))


def profile(scenario: Scenario, kinds: tuple[str, ...] = RUN_KINDS) -> list[LoopProfile]:
    """Profile each run kind of ``scenario``, one simulation at a time."""
    return [profile_run(scenario, kind) for kind in kinds]


if __name__ == "__main__":  # python -m i24sim.tools.bench.profile JOB.json
    print(json.dumps(_profile_job(Path(sys.argv[1]))))
