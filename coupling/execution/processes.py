"""Starting a simulation's process: forked from a fork server, or ``python -m`` as a fallback.

Every simulation runs the worker module (``python -m i24sim.coupling.worker JOB.json``) in a
process of its own (libsumo allows one simulation per process; a crash stays contained).
Started as a fresh interpreter, that process spends about a second of CPU importing numpy,
pandas, pyarrow, libsumo and the loop before its first step, more than a short run simulates.
So on POSIX the processes are forked from one fork server per parent process
(``multiprocessing``'s ``forkserver``), which imports those modules once and never starts a
simulation itself: each fork is still a fresh process that starts exactly one simulation, with
the parent's environment, working directory and module search path *at the time of the fork*
(as ``python -m`` would have them), its output going to the run's log, and the parent's main
script never imported in it. The forks run the loop's code as it was when the server started
(the parent's first simulation), as the parent runs its own. Where no fork server can run
(Windows, or inside a daemonic process such as a Dask worker, which may not have children of
its own), or with ``I24SIM_FORK_SERVER=0``, the process is a fresh ``python -m`` interpreter.
Both give the same outputs to the byte (``tests/coupling/test_processes.py``); ``i24sim bench
start`` times the two (docs/performance.md).
"""

from __future__ import annotations

import importlib
import multiprocessing
import os
import subprocess
import sys
import threading
import types
from pathlib import Path
from typing import Protocol

#: The module every simulation's process runs, ``main(argv)`` its entry point.
WORKER_MODULE = "i24sim.coupling.worker"
#: What the fork server imports once for all its forks (import errors are left to the forks).
PRELOAD = (WORKER_MODULE, "libsumo", "pyarrow.parquet")
#: Environment every simulation process gets on top of the parent's.
WORKER_ENV = {"LIBSUMO_AS_TRACI": "quiet"}
#: Set to ``0`` to start every simulation as a fresh interpreter (no fork server).
FORK_SERVER_ENV = "I24SIM_FORK_SERVER"


class WorkerProcess(Protocol):
    """The part of :class:`subprocess.Popen` the executor uses, for either kind of process."""

    pid: int
    returncode: int | None  # the exit status once seen ended (by poll, wait), else None

    def poll(self) -> int | None:
        """The exit status once the process ended (negative: killed by that signal)."""

    def kill(self) -> None:
        """SIGKILL the process (a no-op once it ended)."""

    def wait(self, timeout: float | None = None) -> int:
        """Wait for the end [s]; raises :class:`subprocess.TimeoutExpired` after ``timeout``."""


class _Forked:
    """A process forked from the fork server, with :class:`WorkerProcess`'s methods."""

    def __init__(self, process: multiprocessing.process.BaseProcess) -> None:
        self.process = process
        self.pid = int(process.pid or 0)

    @property
    def returncode(self) -> int | None:
        return self.process.exitcode

    def poll(self) -> int | None:
        return self.process.exitcode

    def kill(self) -> None:
        self.process.kill()

    def wait(self, timeout: float | None = None) -> int:
        self.process.join(timeout)
        if self.process.exitcode is None:
            raise subprocess.TimeoutExpired(WORKER_MODULE, timeout or 0.0)
        return self.process.exitcode


def _forked_main(args: list[str], log: str, env: dict[str, str]) -> None:
    """The forked process: the parent's environment, output into the log, the worker's main.

    (``multiprocessing`` gives it the parent's working directory and ``sys.path`` already.)
    """
    os.environ.clear()
    os.environ.update(env)
    fd = os.open(log, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
    os.dup2(fd, 1)
    os.dup2(fd, 2)
    os.close(fd)
    sys.exit(importlib.import_module(WORKER_MODULE).main(args))


_CONTEXT: multiprocessing.context.BaseContext | None = None
#: Held while a fork is being requested (:func:`start_worker` hides ``__main__`` meanwhile).
_STARTING = threading.Lock()


def _fork_server() -> multiprocessing.context.BaseContext | None:
    """The fork server's context (started with the first fork), or ``None`` where none can run."""
    global _CONTEXT
    if os.environ.get(FORK_SERVER_ENV, "1") == "0" or multiprocessing.current_process().daemon:
        return None
    if _CONTEXT is None:
        if "forkserver" not in multiprocessing.get_all_start_methods():
            return None
        _CONTEXT = multiprocessing.get_context("forkserver")
        _CONTEXT.set_forkserver_preload(list(PRELOAD))
    return _CONTEXT


def start_worker(args: list[str], log: Path) -> WorkerProcess:
    """Start the worker module with ``args``, stdout and stderr into ``log`` (truncated)."""
    env = {**os.environ, **WORKER_ENV}
    context = _fork_server()
    if context is not None:
        process = context.Process(
            target=_forked_main, args=(args, str(log), env), name=f"{WORKER_MODULE} {args}"
        )
        # multiprocessing would make the fork import the parent's main script again (as for
        # ``spawn``), and a user's script without a ``__main__`` guard would then run itself
        # in every simulation's process: the fork is asked for with an empty ``__main__``, as
        # from an interactive session, and the worker never needs the parent's script.
        with _STARTING:
            main = sys.modules["__main__"]
            sys.modules["__main__"] = types.ModuleType("__main__")
            try:
                process.start()
            finally:
                sys.modules["__main__"] = main
        return _Forked(process)
    with Path(log).open("w") as fh:
        return subprocess.Popen(
            [sys.executable, "-m", WORKER_MODULE, *args],
            stdout=fh,
            stderr=subprocess.STDOUT,
            env={**env, "PYTHONPATH": _python_path()},
        )


def _python_path() -> str:
    """The parent's module search path for a fresh interpreter: what imports here imports there.

    A user's controller module, a notebook's ``sys.path`` additions; the interpreter's own
    folders are left to the child.
    """
    own = {os.path.realpath(p) for p in (sys.prefix, sys.base_prefix, sys.exec_prefix)}
    extra = [
        p
        for p in sys.path
        if p
        and os.path.exists(p)
        and not any(os.path.realpath(p).startswith(prefix + os.sep) for prefix in own)
    ]
    inherited = os.environ.get("PYTHONPATH", "")
    return os.pathsep.join([*extra, *([inherited] if inherited else [])])
