"""Start-up of a simulation's process: forked from the fork server or a fresh interpreter.

The same short controlled run (its own process, :func:`~i24sim.coupling.execution.executor.run_job`)
alternately forked from the fork server and started as a fresh ``python -m`` interpreter
(``I24SIM_FORK_SERVER=0``, :mod:`~i24sim.coupling.execution.processes`); the wall time of each,
from the job's start to its folder in place. The first fork, which starts the server, is timed
on its own.
"""

from __future__ import annotations

import os
import statistics
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

from i24sim.coupling.execution.executor import Job, run_job
from i24sim.coupling.execution.processes import FORK_SERVER_ENV
from i24sim.scenarios.schema import Scenario


@dataclass(frozen=True)
class StartCost:
    """Wall times [s] of the same run started both ways.

    Attributes:
        horizon_s: simulated time of the run [s].
        first_s: the first run of this process, whose fork starts the fork server [s].
        forked_s: each forked run [s].
        fresh_s: each run as a fresh interpreter [s].
    """

    horizon_s: float
    first_s: float
    forked_s: list[float]
    fresh_s: list[float]

    @property
    def saved_s(self) -> float:
        """Median fresh minus median forked wall time: what the fork server saves a run [s]."""
        return statistics.median(self.fresh_s) - statistics.median(self.forked_s)

    def to_dict(self) -> dict[str, object]:
        """The timings and their medians, for ``--json``."""
        return {
            "horizon_s": self.horizon_s,
            "first_s": self.first_s,
            "forked_s": self.forked_s,
            "fresh_s": self.fresh_s,
            "forked_median_s": statistics.median(self.forked_s),
            "fresh_median_s": statistics.median(self.fresh_s),
            "saved_s": self.saved_s,
        }


def start_cost(scenario: Scenario, repeat: int = 5, work_dir: Path | None = None) -> StartCost:
    """Time ``scenario``'s controlled run forked and fresh, alternately ``repeat`` times."""
    job = Job(scenario, controlled=True)
    walls: dict[str, list[float]] = {"1": [], "0": []}
    before = os.environ.get(FORK_SERVER_ENV)
    with tempfile.TemporaryDirectory(prefix="i24sim-bench-", dir=work_dir) as tmp:
        try:
            os.environ[FORK_SERVER_ENV] = "1"
            first = _timed(job, Path(tmp) / "first")
            for r in range(max(1, repeat)):
                for fork in walls:
                    os.environ[FORK_SERVER_ENV] = fork
                    walls[fork].append(_timed(job, Path(tmp) / f"{fork}-{r}"))
        finally:
            if before is None:
                os.environ.pop(FORK_SERVER_ENV, None)
            else:
                os.environ[FORK_SERVER_ENV] = before
    return StartCost(scenario.simulation.horizon_s, first, walls["1"], walls["0"])


def _timed(job: Job, dest: Path) -> float:
    t0 = time.perf_counter()
    run_job(job, dest)
    return time.perf_counter() - t0
