"""A short real network pair: the report's traffic, attribution and validation sections, and
``i24sim validate`` on the folder (each SUMO simulation runs in its own process)."""

from __future__ import annotations

import json

import pytest

from i24sim.coupling.runner import PairOptions, run_pair
from i24sim.scenarios.schema import SCENARIO_DIR, load_scenario
from i24sim.tools.analysis.validation import ANCHORS
from i24sim.tools.cli import main
from i24sim.tools.report.pair_report import write_report
from i24sim.tools.report.validation_report import VALIDATION_JSON


@pytest.fixture(scope="module")
def pair(tmp_path_factory):
    scenario = load_scenario(
        SCENARIO_DIR / "i24_moderate.toml",
        ["simulation.horizon_s=300", "simulation.warmup_s=60", "av.penetration=0.1"],
    )
    out = run_pair(scenario, tmp_path_factory.mktemp("val") / "run", PairOptions())
    write_report(out)
    return out


@pytest.mark.sumo
def test_the_moderate_pair_runs_without_collisions_or_teleports(pair):
    """The shipped main job's scenario (5 min, 10 % AVs, every default AV model) in SUMO."""
    base = json.loads((pair / "baseline" / "summary.json").read_text())
    ctrl = json.loads((pair / "controlled" / "summary.json").read_text())
    assert ctrl["avs"] > 40 and base["avs"] == 0
    for summary in (base, ctrl):
        assert summary["collisions"] == 0 and summary["teleports"] == 0


@pytest.mark.sumo
def test_report_has_traffic_attribution_and_validation(pair):
    report = (pair / "report.md").read_text()
    for heading in ("## Traffic: travel time, delay, throughput, queue",
                    "## Where the fuel saving comes from",
                    "## Validation against the real I-24 corridor"):  # fmt: skip
        assert heading in report
    assert (pair / "figures" / "traffic.png").stat().st_size > 10_000
    scores = json.loads((pair / "scores.json").read_text())
    base, ctrl = scores["traffic"]["baseline"], scores["traffic"]["controlled"]
    assert base["vht_h"] > 0 and ctrl["vkt_km"] > 0
    # the human-driven run is measured around the AVs' ids: same vehicles, driven by humans
    assert base["neighbour_samples"] > 0 and ctrl["neighbour_samples"] > 0
    validation = json.loads((pair / VALIDATION_JSON).read_text())
    for kind in ("baseline", "controlled"):
        rows = validation[kind]["rows"]
        assert [r["key"] for r in rows] == [a.key for a in ANCHORS]
        assert {r["verdict"] for r in rows} <= {"pass", "FAIL", "info", "n/a"}


@pytest.mark.sumo
def test_validate_command_prints_the_table(pair, capsys):
    assert main(["validate", str(pair)]) == 0
    out = capsys.readouterr().out
    assert "| wave (front) speed, upstream | km/h | 14.0-24.0 |" in out
    assert "row(s) out of band; wrote" in out


def test_validate_on_a_folder_that_is_no_run_is_one_line(tmp_path, capsys):
    assert main(["validate", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("i24sim: error: ") and "\n" not in err
