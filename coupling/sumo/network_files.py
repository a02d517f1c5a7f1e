"""SUMO input files for one run: vehicle types, routes and flows, detectors, configuration.

Everything a run needs is written into its folder, so ``sumo -c run.sumocfg`` replays the same
traffic without Python (the benchmark compares the two), and a run can be inspected or re-run
by hand. Nothing here is specific to one scenario: every number comes from the ``Scenario``.
"""

from __future__ import annotations

from pathlib import Path

from i24sim.coupling.execution import run_folder
from i24sim.coupling.execution.paths import resolve_path
from i24sim.coupling.sumo.boundary import boundary_additional
from i24sim.coupling.sumo.demand import Topology, build_flows, check_demand
from i24sim.coupling.sumo.detectors import SegmentLayout
from i24sim.coupling.sumo.platoon import write_platoon_files
from i24sim.coupling.sumo.run_files import FCD_ATTRIBUTES, RunFiles, timing_options
from i24sim.coupling.sumo.vehicle_types import AV_TYPE, HUMAN_TYPE, vtype_xml
from i24sim.scenarios.schema import Scenario, ScenarioError
from i24sim.sumo_net.coordinate import MainlineCoordinate, default_coordinate
from i24sim.sumo_net.facts import load_facts
from i24sim.sumo_net.info import summarize
from i24sim.sumo_net.paths import BOTTLENECK_NET


def network_for(scenario: Scenario) -> tuple[MainlineCoordinate, Path]:
    """Mainline coordinate and net path of a scenario.

    Default: the committed I-24 net, or with ``boundary.kind = "bottleneck"`` the committed
    net continued by the downstream corridor (the same stretch, the same coordinate).
    """
    if scenario.simulation.net:
        net = resolve_path(scenario, scenario.simulation.net).resolve()
        if not net.exists():
            raise ScenarioError(f"{scenario.source}: simulation.net = {net}: file not found")
    elif scenario.boundary.kind == "bottleneck":
        net = BOTTLENECK_NET
    else:
        coord = default_coordinate()
        return coord, coord.net_path
    facts = load_facts()
    return MainlineCoordinate.from_net(net, facts.scale, facts.s_start, facts.length), net


def write_run_files(scenario: Scenario, folder: Path) -> RunFiles:
    """Write routes, detectors, boundary and ``run.sumocfg`` for one run into ``folder``.

    The baseline and the mixed-autonomy run get identical files (same demand, same seed): the
    control loop alone decides which inserted vehicles become AVs. A platoon scenario
    (``simulation.kind = "platoon"``) gets its own road and vehicles, see :mod:`.platoon`.
    """
    if scenario.simulation.kind == "platoon":
        return write_platoon_files(scenario, folder)
    folder.mkdir(parents=True, exist_ok=True)
    coord, net = network_for(scenario)
    topo = Topology(coord, summarize(coord).ramps)
    check_demand(topo, scenario.demand, scenario.source or "scenario")
    sim = scenario.simulation
    routes, flows = build_flows(topo, scenario.demand, sim.horizon_s)
    lines = [
        "<routes>",
        vtype_xml(HUMAN_TYPE, scenario, av=False),
        vtype_xml(AV_TYPE, scenario, av=True),
    ]
    lines += [f'    <route id="{rid}" edges="{" ".join(edges)}"/>' for rid, edges in routes.items()]
    dem = scenario.demand
    for f in sorted(flows, key=lambda f: (f.begin, f.id)):
        lines.append(
            f'    <flow id="{f.id}" type="{HUMAN_TYPE}" route="{f.route}" begin="{f.begin:g}" '
            f'end="{f.end:g}" period="exp({f.vph / 3600.0:.6f})" departLane="{dem.depart_lane}" '
            f'departSpeed="{dem.depart_speed}"/>'
        )
    lines.append("</routes>")
    (folder / run_folder.ROUTES).write_text("\n".join(lines) + "\n")

    layout = SegmentLayout(coord, scenario.tse.segment_length_m)
    (folder / run_folder.DETECTORS).write_text(layout.additional_xml(scenario.tse.period_s))
    additional = [run_folder.DETECTORS]
    boundary = boundary_additional(scenario, coord)
    if boundary:
        (folder / run_folder.BOUNDARY).write_text(boundary)
        additional.append(run_folder.BOUNDARY)

    files = RunFiles.in_folder(
        folder, net=net, layout=layout, topology=topo, routes=routes, with_fcd=scenario.outputs.fcd
    )
    files.write_config(
        {
            "net-file": str(net),
            "route-files": run_folder.ROUTES,
            "additional-files": ",".join(additional),
            **timing_options(scenario, sim.horizon_s),
            "collision.action": "warn",
            "collision.check-junctions": "true",
            **files.output_options(scenario.outputs, FCD_ATTRIBUTES),
        }
    )
    return files
