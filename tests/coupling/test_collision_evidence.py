"""A collision leaves evidence: a broken AV controller hits its leader in real SUMO (platoon,
one process per simulation), the run writes ``collisions.parquet`` and the report shows it."""

from __future__ import annotations

import textwrap

import numpy as np
import pytest

from i24sim.coupling.execution.run_folder import AEB, COLLISIONS, PairFolder
from i24sim.coupling.runner import PairOptions, run_pair
from i24sim.scenarios.schema import load_scenario
from i24sim.tools.analysis.collisions import collision_evidence
from i24sim.tools.report.collisions import collision_lines, write_collision_figures

pytestmark = pytest.mark.sumo

#: A broken controller: full speed whatever is ahead (with the AEB off nothing saves it: SUMO's
#: safe-speed check is off for AVs).
BROKEN = """
import numpy as np

from i24sim.controller import BaseController


class FullSpeed(BaseController):
    def step(self, obs):
        return np.full(len(obs.ids), 40.0)
"""


def _broken_run(tmp_path_factory, extra: list[str]) -> PairFolder:
    tmp = tmp_path_factory.mktemp("collision")
    (tmp / "broken_ctrl.py").write_text(textwrap.dedent(BROKEN))
    with pytest.MonkeyPatch.context() as mp:
        mp.syspath_prepend(str(tmp))
        scenario = load_scenario(
            "paper_platoon.toml",
            ["simulation.horizon_s=30", "simulation.warmup_s=5", "platoon.followers=30",
             'platoon.initial_gap="time_gap"', 'controller.kind="broken_ctrl:FullSpeed"',
             *extra],
        )  # fmt: skip
        out = run_pair(scenario, tmp / "pair", PairOptions())
    return PairFolder(out)


@pytest.fixture(scope="module")
def crashed(tmp_path_factory):
    return _broken_run(tmp_path_factory, ['av.aeb="off"'])


def test_the_aeb_saves_the_broken_controller(tmp_path_factory):
    run = _broken_run(tmp_path_factory, []).run("controlled")  # the AEB on: the default
    summary = run.summary()
    assert summary["collisions"] == 0 and not run.has(COLLISIONS)
    events = run.table(AEB)
    assert summary["aeb_activations"] == len(events) >= 1
    assert summary["aeb_time_s"] > 0 and 3.0 < summary["aeb_peak_decel"] <= 9.0
    assert events.av.unique().tolist() == ["f025"] and (events.leader == "f024").all()
    assert (events.a_req > 3.0).all()  # it engages only beyond the comfort bound


def test_the_collision_run_writes_the_last_ten_seconds_of_both_vehicles(crashed):
    assert not crashed.run("baseline").has(COLLISIONS)  # no collision, no file
    run = crashed.run("controlled")
    assert run.summary()["collisions"] >= 1
    rows = run.table(COLLISIONS)
    assert set(rows.collision) == {0}  # one contact, however many steps it lasts
    t = float(rows.collision_time.iloc[0])
    assert t > 10.0
    collider, victim = rows[rows.role == "collider"], rows[rows.role == "victim"]
    assert collider.id.unique().tolist() == ["f025"] and set(collider.type) == {"av"}
    assert victim.id.unique().tolist() == ["f024"] and set(victim.type) == {"human"}
    for part in (collider, victim):  # 0.1 s steps over (t - 10, t]
        times = part.time.to_numpy(float)
        assert len(times) == 100 and np.all(np.diff(times) > 0)
        assert times[-1] == pytest.approx(t) and times[0] == pytest.approx(t - 9.9)
    assert set(collider.source) == {"step"} and set(victim.source) == {"fcd"}
    assert (collider.v_law == 40.0).all() and (collider["mode"] == "track").all()
    assert (collider.leader == "f024").all()
    # the gap the AV measured is the gap from both positions, and it closes to contact
    np.testing.assert_allclose(collider.gap, collider.gap_to_victim, atol=1e-3)
    assert collider.gap_to_victim.iloc[0] > 20.0 and collider.gap_to_victim.iloc[-1] <= 0.0


def test_the_report_lists_the_collision_with_a_figure(crashed, tmp_path):
    evidence = {kind: collision_evidence(crashed.run(kind)) for kind in ("baseline", "controlled")}
    assert evidence["baseline"] == []
    (ev,) = evidence["controlled"]
    assert (ev.collider, ev.victim, ev.av, ev.av_mode) == ("f025", "f024", "f025", "track")
    assert ev.gap_start > 20.0 and ev.gap_min <= 0.0 and ev.collider_speed > ev.victim_speed
    lines = collision_lines(evidence)
    assert lines[0] == "## Collisions"
    assert any("f025 (av) -> f024 (human)" in line for line in lines)
    (png,) = write_collision_figures(evidence, tmp_path / "figures")
    assert png.name == "collision_controlled_0.png" and png.stat().st_size > 10_000
    assert f"figures/{png.name}" in "\n".join(lines)
    assert collision_lines({"baseline": [], "controlled": []}) == []
