"""Waiting for events instead of for time: the tests must pass on a slow, loaded machine.

A test that needs a simulation to have reached some state waits for the *event* (a file, a
process) with a generous timeout, and fails with a message naming the event. No test asserts
how long something took.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from pathlib import Path
from typing import TypeVar

import psutil
import pytest

from i24sim.coupling.execution import run_folder

#: Default wait for an event that a simulation produces within seconds on an idle machine [s].
TIMEOUT_S = 300.0
#: How often a condition is checked [s].
POLL_S = 0.2
#: The log every simulation's process writes its output into (it holds it open while it runs).
WORKER_LOG = run_folder.LOG

T = TypeVar("T")


def wait_for(condition: Callable[[], T], what: str, timeout_s: float = TIMEOUT_S) -> T:
    """Poll ``condition`` until it returns something truthy; returns that value.

    Fails the test with ``what`` (the awaited event, e.g. "a partial run folder") when the
    condition is still false after ``timeout_s`` [s].
    """
    end = time.monotonic() + timeout_s
    while True:
        value = condition()
        if value:
            return value
        if time.monotonic() > end:
            pytest.fail(f"waited {timeout_s:g} s for {what}, in vain")
        time.sleep(POLL_S)


def wait_for_files(folder: Path, pattern: str, count: int = 1, **kwargs) -> list[Path]:
    """Wait until ``folder.glob(pattern)`` matches at least ``count`` paths; returns them."""

    def found() -> list[Path]:
        paths = sorted(folder.glob(pattern))
        return paths if len(paths) >= count else []

    return wait_for(found, f"{count} x {folder}/{pattern}", **kwargs)


def wait_for_exit(proc, what: str, timeout_s: float = TIMEOUT_S) -> int:
    """Wait for a ``subprocess.Popen`` to end; returns its exit code (fails on a timeout)."""
    wait_for(lambda: proc.poll() is not None, what, timeout_s)
    return proc.returncode


def workers(under: Path) -> dict[psutil.Process, Path]:
    """The live simulation processes (any parent) writing a run folder under ``under``.

    A simulation's process (forked from the fork server or a fresh interpreter) is found by
    the log it has open; the value is its run folder (where its job file and progress are).
    """
    out = {}
    for proc in psutil.process_iter(["status"]):
        try:
            if proc.info["status"] == psutil.STATUS_ZOMBIE:
                continue
            logs = [Path(f.path) for f in proc.open_files() if Path(f.path).name == WORKER_LOG]
        except (psutil.NoSuchProcess, psutil.AccessDenied):
            continue
        for log in logs:
            if log.is_relative_to(under):
                out[proc] = log.parent
    return out
