"""The run-folder contract: every file a run writes or reads, named once, with its loaders.

A **run** is one simulation's folder (``summary.json``, ``fcd.parquet``, ...); a **pair** is the
folder :func:`i24sim.coupling.runner.run_pair` makes: ``scenario.json`` and one run per kind
(:data:`RUN_KINDS`), plus what the report adds. Writers (the loop, the SUMO input files, the
hooks, the executor) and readers (report, paper table, batch, study, scoring) use these names
and nothing else, so a file is renamed in one place. A leaf module of the standard library
(pandas is imported when a table is read: the CLI's parser uses these names and stays light).
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    import pandas as pd

#: The two runs of a pair: the human-driven baseline and the mixed-autonomy run, same seed.
RUN_KINDS = ("baseline", "controlled")

# ---- one simulation's folder -------------------------------------------------------------------
SUMMARY = "summary.json"  #: counts, timings and metadata of the run (SUMO version, seed, hash)
FCD = "fcd.parquet"  #: SUMO's floating-car data, 1 row per vehicle and FCD period
TSE = "tse.parquet"  #: every TSE snapshot the run measured and published
PLANNER = "planner.parquet"  #: every planner update: each estimate and the published profile
PINGS = "pings.parquet"  #: every probe ping the planner received (AVs, connected humans)
MAINLINE = "mainline.json"  #: mainline coordinate and TSE segments (analysis without the net)
VEHICLES = "vehicles.parquet"  #: inserted vehicles in insertion order, AV flag
LANECHANGES = "lanechanges.parquet"  #: SUMO's lane-change output as a table
CUT_INS = "cut_ins.parquet"  #: cut-ins in front of AVs
COMMANDS = "commands.parquet"  #: every AV command (``--record-commands``)
AV_STEPS = "av_steps.parquet"  #: every AV's state and applied command at every step
COLLISIONS = "collisions.parquet"  #: the last 10 s of both vehicles of each collision (if any)
AEB = "aeb.parquet"  #: every activation of the AVs' emergency braking (with ``av.aeb = "on"``)
NOISE = "noise.parquet"  #: the drivers' injected acceleration noise (when recorded)
LANE_CHANGE_EVENTS = "lane_change_events.parquet"  #: the platoon lane-change model's events
PLATOON = "platoon.json"  #: platoon layout (leader, followers, road) of a platoon run
LEADER = "leader.csv"  #: the replayed leader speed series of a platoon run
JOB = "job.json"  #: what the worker process was asked to run
LOG = "worker.log"  #: the worker process's output (last error line read from here)
PROGRESS = "progress.json"  #: live progress of a running simulation (simulated time, wall time)
SCORE = "score.json"  #: batch scoring of the run (fleet numbers)
SCORE_VEHICLES = "score_vehicles.parquet"  #: batch scoring per vehicle
STATISTICS = "statistics.xml"  #: SUMO's statistic output (input to the summary)
LANECHANGES_XML = "lanechanges.xml"  #: SUMO's raw lane-change output

# ---- SUMO's inputs, written by coupling/sumo/network_files.py or coupling/sumo/platoon.py
SUMO_CONFIG = "run.sumocfg"  #: the configuration: ``sumo -c run.sumocfg`` replays the run
ROUTES = "routes.rou.xml"  #: vehicle types, routes, flows or vehicles
DETECTORS = "detectors.add.xml"  #: the TSE's lane-area detectors
BOUNDARY = "boundary.add.xml"  #: the downstream boundary (variable speed signs)

# ---- a pair's folder ---------------------------------------------------------------------------
SCENARIO = "scenario.json"  #: the resolved scenario both runs used
REPORT = "report.md"  #: the pair's report
SCORES = "scores.json"  #: the report's scores of both runs


def read_json(path: Path) -> Any:
    """A JSON file's content."""
    return json.loads(Path(path).read_text())


def write_json(path: Path, content: Any, indent: int = 2) -> None:
    """Write ``content`` as JSON with a final newline."""
    Path(path).write_text(json.dumps(content, indent=indent) + "\n")


@dataclass(frozen=True)
class _Folder:
    """A folder of the contract: its path and the paths of its files."""

    path: Path

    def __post_init__(self) -> None:
        object.__setattr__(self, "path", Path(self.path))

    def file(self, name: str) -> Path:
        """The path of one of the module's file names in this folder."""
        return self.path / name

    def has(self, name: str) -> bool:
        """Whether the file exists."""
        return (self.path / name).exists()

    def json(self, name: str) -> Any:
        """One of the folder's JSON files."""
        return read_json(self.path / name)


class RunFolder(_Folder):
    """One simulation's folder."""

    def summary(self) -> dict:
        """The run's ``summary.json``."""
        return self.json(SUMMARY)

    def table(self, name: str, columns: list[str] | None = None) -> pd.DataFrame:
        """One of the run's parquet tables (optionally only some columns)."""
        import pandas as pd  # here, not at the top: start-up cost of the CLI's parser

        return pd.read_parquet(self.path / name, columns=columns)

    @property
    def complete(self) -> bool:
        """A run is complete once its summary is written (the loop writes it last)."""
        return self.has(SUMMARY)


class PairFolder(_Folder):
    """A paired run's folder: ``scenario.json`` and one :class:`RunFolder` per run kind."""

    def run(self, kind: str) -> RunFolder:
        """The folder of one run kind (``baseline`` or ``controlled``)."""
        if kind not in RUN_KINDS:
            raise ValueError(f"run kind {kind!r} (allowed: {', '.join(RUN_KINDS)})")
        return RunFolder(self.path / kind)

    def kinds(self) -> list[str]:
        """The run kinds present in the folder, in :data:`RUN_KINDS` order."""
        return [k for k in RUN_KINDS if self.run(k).complete]

    def scenario(self) -> dict:
        """The resolved scenario of the pair."""
        return self.json(SCENARIO)
