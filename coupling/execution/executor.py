"""The one way simulations are run: each in its own process, into a folder that appears whole.

libsumo allows one simulation per process and a crash must stay contained, so every simulation
is a child process running ``python -m i24sim.coupling.worker JOB.json`` (forked from a fork
server that imported its modules once, :mod:`~i24sim.coupling.execution.processes`). The executor

- writes each job into a hidden partial folder beside its destination and moves the folder
  into place only when the job (or every job of a group) completed, so an interrupted or failed
  run never leaves a half-written output;
- reads the child's last ``error:`` line from its log into a one-line :class:`RunError`;
- resumes: a destination that is already complete is skipped (unless forced);
- shows live progress (:class:`ProgressView`, the one display: a scheduler's counts and the
  simulated time, real-time factor and ETA of each simulation from the ``progress.json`` the
  children write), redrawn in place on a terminal, plain lines otherwise.

``i24sim run`` (:func:`i24sim.coupling.runner.run_pair`) runs its pair through :func:`run_group`;
``i24sim batch``, ``i24sim paper-table`` and the platoon ablation run each simulation through
:func:`run_job`, scheduled by :mod:`i24sim.tools.batch.scheduler`.
"""

from __future__ import annotations

import contextlib
import math
import os
import shutil
import subprocess
import sys
import threading
import time
import uuid
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import IO, Any

from i24sim.coupling.execution import run_folder
from i24sim.coupling.execution.errors import RunError
from i24sim.coupling.execution.processes import start_worker
from i24sim.scenarios.schema import Scenario, scenario_from_dict

POLL_S = 0.5  # [s] how often the parent polls its children and redraws the progress
PLAIN_PROGRESS_PERIOD_S = 30.0  # [s] not on a terminal: a line per simulation at most this often
KILL_WAIT_S = 5.0  # [s] how long a killed child may take to be reaped through Popen


@dataclass(frozen=True)
class Job:
    """One simulation for a worker process.

    Attributes:
        scenario: the resolved scenario.
        controlled: mixed-autonomy run (AVs at the scenario's penetration) or baseline.
        gui: watch in sumo-gui.
        record_commands: write ``commands.parquet``.
        command_line: the user's command line, for the metadata.
        then: ``"package.module:function"`` the worker calls with the finished run folder
            (in the child, e.g. the batch's scoring), or empty.
        label: a short name for progress lines and errors (e.g. ``baseline``).
    """

    scenario: Scenario
    controlled: bool
    gui: bool = False
    record_commands: bool = False
    command_line: str = ""
    then: str = ""
    label: str = ""

    def to_dict(self, folder: Path) -> dict[str, Any]:
        """The job file's content for a run into ``folder``."""
        return {
            "scenario": self.scenario.to_dict(),
            "folder": str(folder),
            "controlled": self.controlled,
            "gui": self.gui,
            "record_commands": self.record_commands,
            "command_line": self.command_line,
            "then": self.then,
        }


def partial_folder(dest: Path) -> Path:
    """A fresh hidden folder beside ``dest`` for writing it (same filesystem: atomic move)."""
    dest = Path(dest)
    return dest.parent / f".{dest.name}.partial-{uuid.uuid4().hex[:8]}"


def last_error(log: Path) -> str:
    """The child's last ``error:`` line (else its last line) from its log."""
    text = log.read_text(errors="replace") if log.exists() else ""
    lines = [line for line in text.splitlines() if line.strip()]
    errors = [line for line in lines if line.startswith("error:")]
    return (errors or lines or ["(no output)"])[-1].removeprefix("error: ")


#: Worker processes of this process that are still running (for :func:`kill_children`).
_LIVE: set[_Child] = set()


def kill_children() -> None:
    """Kill every worker process this process started that still runs.

    For a driver whose waiting threads cannot see a Ctrl-C or SIGTERM (a batch's thread pool):
    each thread then finds its child dead, removes its partial folder and returns.
    """
    for child in list(_LIVE):
        child.proc.kill()


class _Child:
    """One worker process writing one run folder."""

    def __init__(self, job: Job, folder: Path) -> None:
        self.job = job
        self.folder = folder
        folder.mkdir(parents=True)
        job_file = folder / run_folder.JOB
        run_folder.write_json(job_file, job.to_dict(folder))
        self.log = folder / run_folder.LOG
        self.proc = start_worker([str(job_file)], self.log)
        _LIVE.add(self)

    def failed(self) -> RunError | None:
        """The child's error once it ended with a non-zero status (``None`` otherwise)."""
        if self.proc.returncode is not None:
            _LIVE.discard(self)
        if self.proc.returncode in (None, 0):
            return None
        label = f"{self.job.label} run" if self.job.label else "run"
        return RunError(f"{label} failed: {last_error(self.log)} (log: {self.log.name})")

    def kill(self) -> None:
        """Stop the child if it still runs, and reap it.

        Never blocks on ``Popen``'s internal wait lock: a Ctrl-C that lands inside a ``poll()``
        of the waiting loop can leave that lock taken, and a plain ``wait()`` would then hang.
        """
        self.proc.kill()  # a no-op once the child was reaped
        try:
            self.proc.wait(timeout=KILL_WAIT_S)
        except subprocess.TimeoutExpired:
            with contextlib.suppress(ChildProcessError):
                os.waitpid(self.proc.pid, 0)
        _LIVE.discard(self)


class ProgressView:
    """The one live progress display: a scheduler's counts and each running simulation.

    On a terminal, the counts line (when a scheduler gives counts, :meth:`counts`) and one line
    per running simulation (from its ``progress.json``), redrawn in place under the lines of the
    simulations that ended; otherwise a plain counts line when the counts change, a plain line
    per simulation at most every :data:`PLAIN_PROGRESS_PERIOD_S` and one when it ends. One
    view may serve several simulations waited on in threads (a scheduler's local pool).
    """

    def __init__(self, stream: IO[str] | None = None) -> None:
        self.stream = sys.stderr if stream is None else stream
        self.tty = hasattr(self.stream, "isatty") and self.stream.isatty()
        self._lock = threading.Lock()
        self._active: dict[Path, str] = {}
        self._drawn = 0
        self._last_plain: dict[Path, float] = {}
        self._status = ""
        self._counts: tuple[int, ...] = ()
        self._t0 = time.perf_counter()
        self._last_counts = -math.inf

    @staticmethod
    def line(label: str, progress: Mapping[str, float] | None) -> str:
        """``label: 600/3600 s simulated, 12.3x real time, ETA 0:04:04``."""
        if not progress:
            return f"{label}: starting"
        sim, horizon, wall = progress["simulated_s"], progress["horizon_s"], progress["wall_s"]
        rtf = sim / wall if wall > 0 else 0.0
        eta = (horizon - sim) / rtf if rtf > 0 else float("nan")
        done = ", done" if sim >= horizon else f", ETA {hms(eta)}"
        return f"{label}: {sim:.0f}/{horizon:.0f} s simulated, {rtf:.1f}x real time{done}"

    @staticmethod
    def counts_line(total: int, done: int, skipped: int, failed: int, running: int,
                    elapsed_s: float) -> str:  # fmt: skip
        """``[3/10] done 2, skipped 1, failed 0, in flight 2, elapsed 0:01:00, ETA 0:03:30``.

        The ETA is the throughput so far [s per simulation] over the simulations still to come.
        """
        left = total - done - failed - skipped
        eta = f", ETA {hms(elapsed_s / done * left)}" if done and left else ""
        return (
            f"[{done + failed + skipped}/{total}] done {done}, skipped {skipped}, failed "
            f"{failed}, in flight {running}, elapsed {hms(elapsed_s)}{eta}"
        )

    def counts(self, total: int, done: int, skipped: int, failed: int, running: int) -> None:
        """Show a scheduler's counts (at most twice a second on a terminal, unless changed)."""
        with self._lock:
            now = time.perf_counter()
            state = (total, done, skipped, failed, running)
            changed = state != self._counts
            if not changed and (not self.tty or now - self._last_counts < 0.5):
                return
            self._counts, self._last_counts = state, now
            self._status = self.counts_line(*state, now - self._t0)
            if self.tty:
                self._redraw([])
            else:
                self.stream.write(self._status + "\n")
            self.stream.flush()

    def update(self, children: list[_Child], final: bool = False) -> None:
        """Show these children's progress (``final``: they ended, print their last line)."""
        with self._lock:
            ended = []
            for child in children:
                text = self.line(child.job.label or child.folder.name, _read_progress(child.folder))
                if final:
                    self._active.pop(child.folder, None)
                    ended.append(text if child.proc.returncode == 0 else f"{text} (failed)")
                else:
                    self._active[child.folder] = text
            if self.tty:
                self._redraw(ended)
            else:
                self._plain(ended)
            self.stream.flush()

    def _redraw(self, ended: list[str]) -> None:
        if self._drawn:
            self.stream.write(f"\x1b[{self._drawn}F\x1b[J")  # up to the block, clear below
        block = [*([self._status] if self._status else []), *self._active.values()]
        for text in [*ended, *block]:
            self.stream.write(text + "\n")
        self._drawn = len(block)

    def _plain(self, ended: list[str]) -> None:
        for text in ended:
            self.stream.write(text + "\n")
        now = time.monotonic()
        for key, text in self._active.items():
            if now - self._last_plain.get(key, -math.inf) >= PLAIN_PROGRESS_PERIOD_S:
                self._last_plain[key] = now
                self.stream.write(text + "\n")


def write_progress(folder: Path, simulated_s: float, horizon_s: float, wall_s: float) -> None:
    """The child's side: replace ``progress.json`` atomically ([s] of simulated and wall time)."""
    path = Path(folder) / run_folder.PROGRESS
    tmp = path.with_suffix(".tmp")
    run_folder.write_json(
        tmp, {"simulated_s": simulated_s, "horizon_s": horizon_s, "wall_s": wall_s}, indent=None
    )
    os.replace(tmp, path)


def _read_progress(folder: Path) -> dict[str, float] | None:
    try:
        return run_folder.read_json(folder / run_folder.PROGRESS)
    except (OSError, ValueError):
        return None


def hms(seconds: float) -> str:
    """``H:MM:SS`` of a duration [s] (``?`` when unknown: NaN or infinite)."""
    if not math.isfinite(seconds):
        return "?"
    seconds = int(seconds)
    return f"{seconds // 3600:d}:{seconds // 60 % 60:02d}:{seconds % 60:02d}"


def is_done(dest: Path, scenario_hash: str, names: Sequence[str] = ()) -> bool:
    """Whether ``dest`` already holds this work, so a resumed command can skip it.

    A run (``names`` empty) is done when its summary exists (the loop writes it last and the
    folder appears only complete) and names the same scenario hash; a group when its
    ``scenario.json`` has the same hash and every run ``names`` lists is done. A stale or
    unreadable folder is not done (it is run again).
    """
    dest = Path(dest)
    try:
        if not names:
            return run_folder.RunFolder(dest).summary()["scenario_hash"] == scenario_hash
        pair = run_folder.PairFolder(dest)
        same = scenario_from_dict(pair.scenario()).hash == scenario_hash
    except (OSError, ValueError, KeyError):
        return False
    return same and all(run_folder.RunFolder(dest / name).complete for name in names)


def _move_into_place(tmp: Path, dest: Path) -> None:
    if dest.exists() or dest.is_symlink():
        if dest.is_symlink() or dest.is_file():
            dest.unlink()
        else:
            shutil.rmtree(dest)
    os.replace(tmp, dest)


def run_group(
    jobs: Mapping[str, Job],
    dest: Path,
    *,
    workers: int = 2,
    files: Mapping[str, Any] | None = None,
    progress: ProgressView | None = None,
    resume: bool = False,
) -> Path:
    """Run several jobs into ``dest/<name>`` (e.g. a pair's baseline and controlled run).

    All or nothing: the group is written into a partial folder beside ``dest`` and moved into
    place when every job completed; the first failure stops the others and raises. With
    ``resume``, a ``dest`` that :func:`is_done` for the jobs' scenario is kept as it is.

    Args:
        jobs: sub-folder name -> job.
        dest: the group's folder (replaced if it exists: the caller decides about resuming).
        workers: jobs at the same time (1 with a gui job).
        files: extra JSON files of the group (name -> content), e.g. ``scenario.json`` (which
            :func:`is_done` reads: a resumable group must have it).
        progress: where live progress goes (``None``: no progress).
        resume: skip a group that is done already.

    Raises:
        RunError: a job failed; nothing is left at ``dest``'s partial folder.
    """
    dest = Path(dest)
    first = next(iter(jobs.values()), None)
    if resume and first is not None and is_done(dest, first.scenario.hash, list(jobs)):
        return dest
    dest.parent.mkdir(parents=True, exist_ok=True)
    tmp = partial_folder(dest)
    tmp.mkdir()
    pending = list(jobs.items())
    if any(job.gui for job in jobs.values()):
        workers = 1
    workers = max(1, min(workers, len(pending) or 1))
    running: list[_Child] = []
    try:
        for name, content in (files or {}).items():
            run_folder.write_json(tmp / name, content)
        while pending or running:
            while pending and len(running) < workers:
                name, job = pending.pop(0)
                running.append(_Child(job, tmp / name))
            time.sleep(POLL_S if progress is not None else 0.05)
            for child in [c for c in running if c.proc.poll() is not None]:
                running.remove(child)
                if progress is not None:
                    progress.update([child], final=True)
                error = child.failed()
                if error is not None:
                    raise error
            if progress is not None and running:
                progress.update(running)
        _move_into_place(tmp, dest)
    except BaseException:
        for child in running:
            child.kill()
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return dest


def run_job(
    job: Job, dest: Path, *, progress: ProgressView | None = None, resume: bool = False
) -> Path:
    """Run one job into ``dest`` (partial folder, moved into place when complete).

    With ``resume``, a ``dest`` that :func:`is_done` for the job's scenario is kept as it is.

    Raises:
        RunError: the simulation failed (its last error line); ``dest`` is left untouched.
    """
    dest = Path(dest)
    if resume and is_done(dest, job.scenario.hash):
        return dest
    dest.parent.mkdir(parents=True, exist_ok=True)
    tmp = partial_folder(dest)
    child = None
    try:
        child = _Child(job, tmp)
        while child.proc.poll() is None:
            time.sleep(POLL_S if progress is not None else 0.05)
            if progress is not None:
                progress.update([child])
        if progress is not None:
            progress.update([child], final=True)
        error = child.failed()
        if error is not None:
            raise error
        _move_into_place(tmp, dest)
    except BaseException:
        if child is not None:
            child.kill()
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return dest
