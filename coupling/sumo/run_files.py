"""The SUMO input files of one run and how they are written (a leaf module of the coupling).

:class:`RunFiles` is what the writers (:mod:`.network_files` for the I-24 network,
:mod:`.platoon` for the platoon) hand the loop and the hooks. The parts both writers share are
here too: :meth:`RunFiles.in_folder` (the paths of a run folder's files), :func:`timing_options`,
:meth:`RunFiles.output_options` (with :func:`fcd_options`) and :meth:`RunFiles.write_config`.
"""

from __future__ import annotations

import os
import shlex
from dataclasses import dataclass
from pathlib import Path
from xml.sax.saxutils import quoteattr

from i24sim.coupling.execution import run_folder
from i24sim.coupling.sumo.demand import Topology
from i24sim.coupling.sumo.detectors import SegmentLayout
from i24sim.coupling.sumo.platoon_layout import PlatoonLayout
from i24sim.scenarios.schema import Outputs, Scenario
from i24sim.sumo_net.binaries import binary

#: Environment variable with extra sumo-gui options for ``--gui`` runs (shell syntax).
GUI_OPTIONS_ENV = "I24SIM_GUI_OPTIONS"


@dataclass(frozen=True)
class RunFiles:
    """Paths of one run's SUMO inputs and outputs (all inside ``folder``).

    Attributes:
        folder: the run folder.
        config: ``run.sumocfg``.
        net: network file.
        layout: TSE segment layout with its detectors.
        topology: entries, exits and routes.
        routes: route id -> edges.
        fcd: SUMO FCD output (``None`` when disabled).
        statistics: SUMO statistic output.
        lanechanges: SUMO lane-change output.
        horizon_s: simulated time when it differs from the scenario's [s] (the platoon's run
            ends with its leader series); ``None`` = ``simulation.horizon_s``.
        platoon: the :class:`~.platoon_layout.PlatoonLayout` of a platoon run (``None``
            otherwise).
    """

    folder: Path
    config: Path
    net: Path
    layout: SegmentLayout
    topology: Topology
    routes: dict[str, tuple[str, ...]]
    fcd: Path | None
    statistics: Path
    lanechanges: Path
    horizon_s: float | None = None
    platoon: PlatoonLayout | None = None

    @classmethod
    def in_folder(
        cls,
        folder: Path,
        *,
        net: Path,
        layout: SegmentLayout,
        topology: Topology,
        routes: dict[str, tuple[str, ...]],
        with_fcd: bool,
        horizon_s: float | None = None,
        platoon: PlatoonLayout | None = None,
    ) -> RunFiles:
        """The files of a run in ``folder``, named by :mod:`~i24sim.coupling.execution.run_folder`.

        Args:
            folder: the run folder.
            net: network file (inside or outside the folder).
            layout: TSE segment layout with its detectors.
            topology: entries, exits and routes.
            routes: route id -> edges.
            with_fcd: whether SUMO writes FCD (``outputs.fcd``).
            horizon_s: simulated time when it differs from the scenario's [s].
            platoon: the layout of a platoon run.
        """
        return cls(
            folder=folder,
            config=folder / run_folder.SUMO_CONFIG,
            net=net,
            layout=layout,
            topology=topology,
            routes=routes,
            fcd=folder / run_folder.FCD if with_fcd else None,
            statistics=folder / run_folder.STATISTICS,
            lanechanges=folder / run_folder.LANECHANGES_XML,
            horizon_s=horizon_s,
            platoon=platoon,
        )

    def output_options(self, out: Outputs, fcd_attributes: str) -> dict[str, str]:
        """SUMO options that write this run's statistics, lane changes and (when on) FCD.

        Args:
            out: the scenario's ``[outputs]`` (FCD period and vehicle share).
            fcd_attributes: the FCD attributes, comma-separated (see :func:`fcd_options`).
        """
        options = {
            "statistic-output": self.statistics.name,
            "lanechange-output": self.lanechanges.name,
            "no-step-log": "true",
            "no-warnings": "false",
        }
        if self.fcd is not None:
            options.update(fcd_options(out, self.fcd.name, fcd_attributes))
        return options

    def write_config(self, options: dict[str, str]) -> None:
        """Write :attr:`config` with these SUMO options, in their order."""
        cfg = ["<configuration>"]
        cfg += [f"    <{k} value={quoteattr(v)}/>" for k, v in options.items()]
        cfg.append("</configuration>")
        self.config.write_text("\n".join(cfg) + "\n")

    def sumo_command(self, gui: bool = False) -> list[str]:
        """Command line that runs this configuration.

        sumo-gui gets ``--start`` (as a TraCI server it steps only once started) and
        ``--quit-on-end`` (else its window, and the run, stays open after ``close()``), then
        the options in ``$I24SIM_GUI_OPTIONS``, e.g. ``-g view.xml --window-size 1000,700``
        (a gui-settings file sets the view and takes ``<snapshot>`` screenshots).
        """
        if not gui:
            return [binary("sumo"), "-c", str(self.config)]
        extra = shlex.split(os.environ.get(GUI_OPTIONS_ENV, ""))
        return [binary("sumo-gui"), "-c", str(self.config), "--start", "--quit-on-end", *extra]


#: FCD attributes of network runs (the acceleration is SUMO's own).
FCD_ATTRIBUTES = "id,type,speed,acceleration,lane,pos,x,y,odometer"


def timing_options(scenario: Scenario, end_s: float) -> dict[str, str]:
    """SUMO options of a run's time, position update and randomness: 0 to ``end_s`` [s].

    Args:
        scenario: the scenario (step length, teleport time and seed).
        end_s: the simulated time [s] (``simulation.horizon_s``, or the platoon leader's series).
    """
    sim = scenario.simulation
    return {
        "begin": "0",
        "end": f"{end_s:g}",
        "step-length": f"{sim.step_s:g}",
        "seed": str(scenario.seed),
        "time-to-teleport": f"{sim.time_to_teleport_s:g}",
        **({"step-method.ballistic": "true"} if sim.position_update == "ballistic" else {}),
    }


def fcd_options(out: Outputs, file_name: str, attributes: str) -> dict[str, str]:
    """SUMO options of the FCD output of a run (period and vehicle share from ``[outputs]``).

    SUMO writes the ``acceleration`` attribute only with ``fcd-output.acceleration``, so that
    is switched on when ``attributes`` names it.

    Args:
        out: the scenario's ``[outputs]``.
        file_name: the FCD file, relative to the run folder.
        attributes: the FCD attributes, comma-separated.
    """
    options = {
        "fcd-output": file_name,
        "fcd-output.skip-empty": "true",
        "fcd-output.attributes": attributes,
    }
    if out.fcd_period_s > 0:
        options["device.fcd.period"] = f"{out.fcd_period_s:g}"
    if out.fcd_share < 1.0:
        options["device.fcd.probability"] = f"{out.fcd_share:g}"
        options["device.fcd.deterministic"] = "true"
    if "acceleration" in attributes.split(","):
        options["fcd-output.acceleration"] = "true"
    return options
