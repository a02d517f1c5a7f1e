"""Speed work must not change a number: short runs against stored digests of their outputs.

Each case is a short paired run (baseline and controlled, every simulation its own process);
every parquet table of both runs and every summary number but the wall times and paths are
reduced to a digest (per column: dtype and SHA-256 of the values) and compared with
``identity_digests.json``, written by the code before the loop's speed work (issue 24). A change
meant to change numbers (a model, a network, a default) regenerates the file after checking
that the change is wanted:

    python tests/coupling/test_identity.py --write

The digests are exact bit patterns, so they are tied to the SUMO version they were written
with; under another version the test is skipped.
"""

from __future__ import annotations

import hashlib
import json
import sys
import tempfile
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from i24sim.coupling.runner import PairOptions, run_pair
from i24sim.scenarios.schema import load_scenario
from i24sim.sumo_net.binaries import version as sumo_version

pytestmark = pytest.mark.sumo

DIGESTS = Path(__file__).with_name("identity_digests.json")

#: The I-24 stretch with ramps (forks, must-change lanes, merges), every AV model on.
I24 = """
name = "identity"
seed = 7
[simulation]
horizon_s = 150
warmup_s = 30
[demand]
level = "custom"
upstream_vph = 5600
on_ramp_vph = { x64_on = 600, x62_on = 700, x60_on = 500, x59_on = 400 }
[demand.off_ramp_share]
x64_off = 0.06
x62_off = 0.08
x60_off = 0.07
x59_off = 0.06
x57_off = 0.06
[av]
penetration = 0.1
leader_accel = "authors"
actuation = "first_order"
aeb = "on"
[outputs]
fcd_period_s = 1.0
report = false
"""

#: The paper's platoon: leader replay, cut-ins and the drivers' noise as step hooks.
PLATOON = [
    "simulation.horizon_s=90",
    "platoon.leader_seed=4",
    'av.leader_accel="authors"',
    'av.aeb="on"',
]

#: summary.json keys that differ between identical runs (times, paths, the machine).
VOLATILE = {"wall_s", "sumo_wall_s", "real_time_factor", "command_line", "sumo_command",
            "scenario_file", "python", "sumo_version"}  # fmt: skip


def _scenario(case: str, tmp: Path):
    if case == "i24":
        path = tmp / "identity.toml"
        path.write_text(I24)
        return load_scenario(path, [])
    return load_scenario("paper_platoon.toml", PLATOON)


def _column_digest(series: pd.Series) -> str:
    values = series.to_numpy()
    if values.dtype.kind in "biuf":  # numbers: their bits (one NaN pattern)
        if values.dtype.kind == "f":
            values = np.where(np.isnan(values), np.nan, values)
        data = np.ascontiguousarray(values).tobytes()
    else:  # strings, categories, nullable integers: their text
        data = "\x1f".join("<NA>" if pd.isna(v) else str(v) for v in values).encode()
    return f"{series.dtype}:{hashlib.sha256(data).hexdigest()[:20]}"


def digest_run(run: Path) -> dict:
    """Per parquet table of ``run``: rows and per-column digests; the summary's numbers."""
    out: dict = {}
    for table in sorted(run.glob("*.parquet")):
        frame = pd.read_parquet(table)
        out[table.name] = {"rows": len(frame),
                           **{c: _column_digest(frame[c]) for c in frame.columns}}  # fmt: skip
    summary = json.loads((run / "summary.json").read_text())
    out["summary.json"] = {k: v for k, v in summary.items() if k not in VOLATILE}
    return out


def run_case(case: str, tmp: Path) -> dict:
    """Digests of both runs of one case (``record_commands`` on)."""
    out = run_pair(_scenario(case, tmp), tmp / case, PairOptions(jobs=1, record_commands=True))
    return {kind: digest_run(out / kind) for kind in ("baseline", "controlled")}


@pytest.mark.parametrize("case", ["i24", "platoon"])
def test_outputs_match_the_stored_digests(case, tmp_path):
    stored = json.loads(DIGESTS.read_text())
    if stored["sumo_version"] != sumo_version("sumo"):
        pytest.skip(f"digests written with SUMO {stored['sumo_version']}")
    got = run_case(case, tmp_path)
    want = stored["cases"][case]
    for kind in ("baseline", "controlled"):
        assert sorted(got[kind]) == sorted(want[kind]), kind
        for name, digest in want[kind].items():
            assert got[kind][name] == digest, f"{case}/{kind}/{name} changed"


def main(argv: list[str]) -> int:
    """``--write``: run every case and store its digests."""
    if argv != ["--write"]:
        print("usage: python tests/coupling/test_identity.py --write", file=sys.stderr)
        return 2
    with tempfile.TemporaryDirectory() as tmp:
        cases = {case: run_case(case, Path(tmp)) for case in ("i24", "platoon")}
    DIGESTS.write_text(json.dumps({"sumo_version": sumo_version("sumo"), "cases": cases},
                                  indent=1) + "\n")  # fmt: skip
    print(f"wrote {DIGESTS}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
