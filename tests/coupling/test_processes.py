"""Simulation processes forked from the fork server: the same outputs as fresh interpreters,
the parent's context at the time of the fork, and a user's unguarded script run only once."""

from __future__ import annotations

import json
import multiprocessing
import os
import subprocess
import sys
from pathlib import Path

import pytest
from test_identity import digest_run

from i24sim.coupling.execution import processes, run_folder
from i24sim.coupling.execution.executor import Job, run_job
from i24sim.scenarios.schema import SCENARIO_DIR, load_scenario
from i24sim.tools.bench.start import start_cost

pytestmark = pytest.mark.sumo

MARK = "I24SIM_TEST_FORK_MARK"  # an environment variable the parent sets after the first fork
CONTEXT = "context.json"


def record_context(folder: Path) -> None:
    """A job's ``then``: what the simulation's process saw (environment, folder, path)."""
    seen = {"mark": os.environ.get(MARK), "cwd": os.getcwd(), "path": sys.path,
            "forked": multiprocessing.parent_process() is not None}  # fmt: skip
    (Path(folder) / CONTEXT).write_text(json.dumps(seen))


def test_forked_and_fresh_processes_give_the_same_run(tmp_path, monkeypatch):
    scenario = load_scenario(
        SCENARIO_DIR / "i24_moderate.toml", ["simulation.horizon_s=60", "simulation.warmup_s=0"]
    )
    first = run_job(Job(scenario, controlled=True), tmp_path / "first")  # starts the server
    monkeypatch.setenv(MARK, "set after the server started")
    monkeypatch.chdir(tmp_path)
    then = f"{__name__}:{record_context.__name__}"
    forked = run_job(Job(scenario, controlled=True, then=then), Path("relative"))
    seen = json.loads((tmp_path / "relative" / CONTEXT).read_text())
    assert seen == {"mark": "set after the server started", "cwd": str(tmp_path),
                    "path": sys.path, "forked": True}  # fmt: skip
    monkeypatch.setenv(processes.FORK_SERVER_ENV, "0")
    fresh = run_job(Job(scenario, controlled=True, then=then), tmp_path / "fresh")
    assert not json.loads((fresh / CONTEXT).read_text())["forked"]
    reference = digest_run(first)  # every table's per-column digests, the summary's numbers
    assert reference["summary.json"]["avs"] > 0 and len(reference) >= 6
    for other in (tmp_path / forked, fresh):
        assert digest_run(other) == reference


def test_the_start_bench_times_both_kinds_and_restores_the_environment(tmp_path, monkeypatch):
    """`bench start`: its bookkeeping, never a timing."""
    monkeypatch.delenv(processes.FORK_SERVER_ENV, raising=False)
    scenario = load_scenario(
        SCENARIO_DIR / "i24_moderate.toml", ["simulation.horizon_s=5", "simulation.warmup_s=0"]
    )
    result = start_cost(scenario, repeat=2, work_dir=tmp_path)
    assert len(result.forked_s) == len(result.fresh_s) == 2 and result.first_s > 0
    assert min(result.forked_s + result.fresh_s) > 0 and result.to_dict()["horizon_s"] == 5.0
    assert processes.FORK_SERVER_ENV not in os.environ
    assert list(tmp_path.iterdir()) == []


def test_a_script_without_a_main_guard_runs_once(tmp_path):
    """multiprocessing would import the parent's script in each fork: it must not here."""
    script = tmp_path / "experiment.py"
    script.write_text(
        "from pathlib import Path\n"
        "from i24sim.tools import api\n"
        f"with Path({str(tmp_path / 'ran')!r}).open('a') as fh:\n"
        "    fh.write('x')\n"
        "scenario = api.load_scenario('i24_moderate.toml', {'simulation.horizon_s': 10,\n"
        "    'simulation.warmup_s': 0, 'outputs.report': False})\n"
        f"api.run_pair(scenario, {str(tmp_path / 'pair')!r})\n"
    )
    done = subprocess.run([sys.executable, str(script)], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr[-2000:]
    assert (tmp_path / "ran").read_text() == "x"
    for kind in ("baseline", "controlled"):
        assert run_folder.RunFolder(tmp_path / "pair" / kind).complete
