"""The main job's whole wall time against the two ``sumo`` binaries side by side.

``i24sim bench main`` runs the README's main job (``i24sim run SCENARIO``: start-up, the
human-driven and the controlled simulation side by side, scoring, validation and the report) as
a user would, in a child process, then the ``sumo`` binary on both runs' exported
configurations (same inputs and outputs), also side by side. The ratio of the two wall times is
what the loop, the analysis and the report cost on top of simulating the same traffic.
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
import threading
import time
from dataclasses import dataclass
from pathlib import Path

from i24sim.coupling.execution.run_folder import SUMMARY, PairFolder
from i24sim.tools.bench.loop import plain_sumo


@dataclass(frozen=True)
class MainJobTiming:
    """Wall times of the main job and of the binaries [s].

    Attributes:
        total_s: the whole ``i24sim run`` command, process start to exit [s].
        simulations_s: from the start until the later of the two simulations finished [s].
        run_wall_s: each run's own loop wall time from its summary (kind -> [s]).
        binaries_s: both exported configurations run by ``sumo`` at the same time, until the
            later finished [s].
        binary_s: each binary's wall time (kind -> [s]).
    """

    total_s: float
    simulations_s: float
    run_wall_s: dict[str, float]
    binaries_s: float
    binary_s: dict[str, float]

    @property
    def ratio(self) -> float:
        """The main job's wall time over the two binaries'."""
        return self.total_s / self.binaries_s

    def as_dict(self) -> dict:
        """JSON-able dict."""
        return {
            "total_s": round(self.total_s, 1),
            "simulations_s": round(self.simulations_s, 1),
            "after_simulations_s": round(self.total_s - self.simulations_s, 1),
            "run_wall_s": {k: round(v, 1) for k, v in self.run_wall_s.items()},
            "binaries_s": round(self.binaries_s, 1),
            "binary_s": {k: round(v, 1) for k, v in self.binary_s.items()},
            "ratio": round(self.ratio, 3),
        }


def time_main_job(
    scenario: Path, overrides: list[str], work_dir: Path | None = None
) -> MainJobTiming:
    """Time ``i24sim run SCENARIO`` and the two binaries on its runs' configurations."""
    with tempfile.TemporaryDirectory(prefix="i24sim-bench-", dir=work_dir) as tmp:
        out = Path(tmp) / "run"
        sets = [a for o in overrides for a in ("--set", o)]
        cmd = [sys.executable, "-m", "i24sim.tools.cli", "run", str(scenario), "--out", str(out)]
        t0 = time.time()
        subprocess.run([*cmd, *sets], check=True, capture_output=True)
        total = time.time() - t0
        pair = PairFolder(out)
        runs = {kind: pair.run(kind) for kind in pair.kinds()}
        simulations = max(r.file(SUMMARY).stat().st_mtime for r in runs.values()) - t0
        run_wall = {kind: float(r.summary()["wall_s"]) for kind, r in runs.items()}
        ends: dict[str, float] = {}
        threads = [
            threading.Thread(target=lambda k=kind, r=run: ends.update({k: plain_sumo(r.path)[0]}))
            for kind, run in runs.items()
        ]
        started = time.perf_counter()
        for thread in threads:
            thread.start()
        for thread in threads:
            thread.join()
        both = time.perf_counter() - started
        if failed := sorted(set(runs) - set(ends)):
            raise RuntimeError(f"sumo failed on the {', '.join(failed)} configuration of {out}")
        return MainJobTiming(total, simulations, run_wall, both, ends)
