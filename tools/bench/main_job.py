"""The main job's whole wall time against the two ``sumo`` binaries side by side.

``i24sim bench main`` runs the README's main job (``i24sim run SCENARIO``: start-up, the
human-driven and the controlled simulation side by side, scoring, validation and the report) as
a user would, in a child process, and the ``sumo`` binary on both runs' exported configurations
(same inputs and outputs), also side by side. The ratio of the two wall times is what the loop,
the analysis and the report cost on top of simulating the same traffic.

On a shared host whose speed drifts by up to 1.8x within minutes, one job and then one binary
pair, 12 min apart, measure the drift as much as the loop. With ``repeat = 2`` (the default) the
phases run in the order job, binaries, binaries, job (an ABBA block): both phases then have the
same mean time, so a drift linear in time cancels from the ratio of their sums; each further
pair of repeats adds one more block. The binaries run the first job's exported configurations
(every job of the same scenario exports the same ones).
"""

from __future__ import annotations

import shutil
import statistics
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
class JobTiming:
    """One timing of ``i24sim run SCENARIO``.

    Attributes:
        total_s: the whole command, process start to exit [s].
        simulations_s: from the start until the later of the two simulations finished [s].
        run_wall_s: each run's own loop wall time from its summary (kind -> [s]).
    """

    total_s: float
    simulations_s: float
    run_wall_s: dict[str, float]

    def as_dict(self) -> dict:
        """JSON-able dict."""
        return {
            "total_s": round(self.total_s, 1),
            "simulations_s": round(self.simulations_s, 1),
            "after_simulations_s": round(self.total_s - self.simulations_s, 1),
            "run_wall_s": {k: round(v, 1) for k, v in self.run_wall_s.items()},
        }


@dataclass(frozen=True)
class BinaryTiming:
    """One timing of both exported configurations run by ``sumo`` at the same time.

    Attributes:
        both_s: until the later of the two binaries finished [s].
        binary_s: each binary's wall time (kind -> [s]).
    """

    both_s: float
    binary_s: dict[str, float]

    def as_dict(self) -> dict:
        """JSON-able dict."""
        return {
            "both_s": round(self.both_s, 1),
            "binary_s": {k: round(v, 1) for k, v in self.binary_s.items()},
        }


@dataclass(frozen=True)
class MainJobTiming:
    """The main job's and the binaries' timings, in the order they ran.

    Attributes:
        order: ``"job"`` or ``"binaries"`` per phase, in the order they ran.
        jobs: the job's timings, in order.
        binaries: the binary pairs' timings, in order.
    """

    order: tuple[str, ...]
    jobs: tuple[JobTiming, ...]
    binaries: tuple[BinaryTiming, ...]

    @property
    def ratio(self) -> float:
        """The jobs' summed wall time over the binary pairs' (drift-cancelling in ABBA order)."""
        return sum(j.total_s for j in self.jobs) / sum(b.both_s for b in self.binaries)

    @property
    def drift(self) -> float:
        """The slowest over the fastest binary pair (1.0: a steady machine, or one pair)."""
        both = [b.both_s for b in self.binaries]
        return max(both) / min(both)

    def as_dict(self) -> dict:
        """JSON-able dict (medians of each phase, every timing, the ratio)."""
        return {
            "order": list(self.order),
            "total_s": round(statistics.median(j.total_s for j in self.jobs), 1),
            "binaries_s": round(statistics.median(b.both_s for b in self.binaries), 1),
            "jobs": [j.as_dict() for j in self.jobs],
            "binaries": [b.as_dict() for b in self.binaries],
            "ratio": round(self.ratio, 3),
            "binary_drift": round(self.drift, 3),
        }


def phase_order(repeat: int) -> tuple[str, ...]:
    """``repeat`` jobs and as many binary pairs in ABBA blocks, starting with a job.

    The first phase must be a job: its runs export the configurations the binaries run. An odd
    ``repeat`` ends with one unbalanced job-binaries pair, so only an even one cancels a drift.
    """
    if repeat < 1:
        raise ValueError(f"bench main: --repeat must be >= 1, got {repeat}")
    order = ("job", "binaries", "binaries", "job") * (repeat // 2)
    return order + ("job", "binaries") * (repeat % 2)


def _job(scenario: Path, overrides: list[str], out: Path) -> JobTiming:
    """Time one ``i24sim run SCENARIO --out OUT``."""
    sets = [a for o in overrides for a in ("--set", o)]
    cmd = [sys.executable, "-m", "i24sim.tools.cli", "run", str(scenario), "--out", str(out)]
    t0 = time.time()
    subprocess.run([*cmd, *sets], check=True, capture_output=True)
    total = time.time() - t0
    pair = PairFolder(out)
    runs = {kind: pair.run(kind) for kind in pair.kinds()}
    simulations = max(r.file(SUMMARY).stat().st_mtime for r in runs.values()) - t0
    return JobTiming(total, simulations, {k: float(r.summary()["wall_s"]) for k, r in runs.items()})


def _binaries(pair: Path) -> BinaryTiming:
    """Time ``sumo`` on both runs' exported configurations of ``pair``, side by side."""
    folder = PairFolder(pair)
    runs = {kind: folder.run(kind) for kind in folder.kinds()}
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
        raise RuntimeError(f"sumo failed on the {', '.join(failed)} configuration of {pair}")
    return BinaryTiming(both, ends)


def time_main_job(
    scenario: Path, overrides: list[str], work_dir: Path | None = None, repeat: int = 2
) -> MainJobTiming:
    """Time ``i24sim run SCENARIO`` ``repeat`` times and the two binaries as often (ABBA order)."""
    order = phase_order(repeat)
    jobs: list[JobTiming] = []
    binaries: list[BinaryTiming] = []
    with tempfile.TemporaryDirectory(prefix="i24sim-bench-", dir=work_dir) as tmp:
        first = Path(tmp) / "run"
        for phase in order:
            if phase == "binaries":
                binaries.append(_binaries(first))
                continue
            out = first if not jobs else Path(tmp) / "again"
            jobs.append(_job(scenario, overrides, out))
            if out != first:
                shutil.rmtree(out)
    return MainJobTiming(order, tuple(jobs), tuple(binaries))
