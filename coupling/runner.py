"""Paired runs: the human baseline and the mixed-autonomy run of one scenario and seed.

Both runs get the same SUMO inputs (same demand, same seed); only the control loop differs
(no AVs vs. every n-th vehicle an AV). Each runs in its own process through
:mod:`~i24sim.coupling.execution.executor` (libsumo is one simulation per process), side by side
when two cores are available; the pair's folder appears only when both runs completed, so an
interrupted or failed run leaves no output folder behind.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from i24sim.coupling.execution import run_folder
from i24sim.coupling.execution.errors import OutputExistsError
from i24sim.coupling.execution.executor import Job, ProgressView, run_group
from i24sim.coupling.execution.paths import resolve_path
from i24sim.coupling.execution.run_folder import RUN_KINDS
from i24sim.coupling.loop.controllers import check_controller_files
from i24sim.coupling.sumo.demand import Topology, check_demand
from i24sim.coupling.sumo.network_files import network_for
from i24sim.coupling.sumo.platoon import layout_for
from i24sim.coupling.tse.files import load_tse_files
from i24sim.coupling.tse.recorded import load_recorded_tse
from i24sim.scenarios.schema import Scenario, ScenarioError
from i24sim.sumo_net.info import summarize
from i24sim.sumo_net.segments import segment_bounds


def validate_platoon(scenario: Scenario) -> None:
    """Checks before any SUMO process starts: the leader series and the TSE files load."""
    layout = layout_for(scenario)
    if layout.horizon_s <= scenario.simulation.warmup_s:
        raise ScenarioError(
            f"{scenario.source or 'scenario'}: simulation.warmup_s = "
            f"{scenario.simulation.warmup_s:g} (must be < the run's {layout.horizon_s:g} s: the"
            " leader series is that long)"
        )
    if scenario.tse.feed == "files":
        load_tse_files(scenario, x_offset=0.0)
    if scenario.tse.feed == "run":
        load_recorded_tse(scenario, segments=None)


@dataclass(frozen=True)
class PairOptions:
    """Options of a paired run.

    Attributes:
        jobs: simulations run at the same time (1 or 2).
        gui: watch the runs in sumo-gui (forces ``jobs = 1``).
        record_commands: write ``commands.parquet`` in the controlled run.
        force: replace an existing output folder.
        kinds: which of the two runs to make.
        command_line: the user's command line, for the metadata.
        progress: live progress of the simulations (``None``: none).
        label: prefix of the runs' names in progress lines and errors (e.g. a drive's name).
    """

    jobs: int = 2
    gui: bool = False
    record_commands: bool = False
    force: bool = False
    kinds: tuple[str, ...] = RUN_KINDS
    command_line: str = ""
    progress: ProgressView | None = None
    label: str = ""


def validate_for_network(scenario: Scenario) -> None:
    """Checks that need the network (ramp ids) or files, done before any SUMO process starts."""
    check_controller_files(scenario)
    if scenario.simulation.kind == "platoon":
        validate_platoon(scenario)
        return
    coord, _ = network_for(scenario)
    check_demand(
        Topology(coord, summarize(coord).ramps), scenario.demand, scenario.source or "scenario"
    )
    if scenario.tse.feed == "run":
        bounds = segment_bounds(coord.length, scenario.tse.segment_length_m)
        load_recorded_tse(scenario, (bounds[:-1], bounds[1:]))
    if scenario.boundary.kind == "speed_series" and scenario.boundary.series != "synthetic":
        series = resolve_path(scenario, scenario.boundary.series)
        if not series.exists():
            raise ScenarioError(
                f"{scenario.source}: boundary.series = {scenario.boundary.series}: file not found"
            )


def pair_jobs(scenario: Scenario, opts: PairOptions) -> dict[str, Job]:
    """The jobs of a pair: one per run kind of ``opts.kinds``."""
    return {
        kind: Job(
            scenario=scenario,
            controlled=kind == "controlled",
            gui=opts.gui,
            record_commands=opts.record_commands and kind == "controlled",
            command_line=opts.command_line,
            label=f"{opts.label} {kind}".strip(),
        )
        for kind in opts.kinds
    }


def run_pair(scenario: Scenario, out: Path, opts: PairOptions | None = None) -> Path:
    """Run the baseline and the mixed-autonomy run into ``out/baseline`` and ``out/controlled``.

    Raises:
        ScenarioError: bad scenario for this network (before SUMO starts).
        OutputExistsError: ``out`` exists and ``opts.force`` is false.
        RunError: a simulation failed; nothing is left at ``out``.
    """
    opts = opts or PairOptions()
    out = Path(out)
    if out.exists() and not opts.force:
        raise OutputExistsError(out)
    validate_for_network(scenario)
    return run_group(
        pair_jobs(scenario, opts),
        out,
        workers=opts.jobs,
        files={run_folder.SCENARIO: scenario.to_dict()},
        progress=opts.progress,
    )
