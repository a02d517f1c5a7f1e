"""The shipped I-24 scenarios and sweeps load and plan (a moderate pair in SUMO without collisions:
tests/tools/test_validate_run.py)."""

from __future__ import annotations

import pytest

from i24sim.scenarios.drivers import I24_CALIBRATED
from i24sim.scenarios.schema import SCENARIO_DIR, controller_params, load_scenario
from i24sim.scenarios.sweep import load_sweep
from i24sim.tools.batch.engine import plan


@pytest.mark.parametrize("level", ["light", "moderate", "heavy"])
def test_levels_load_and_order_by_demand(level):
    s = load_scenario(SCENARIO_DIR / f"i24_{level}.toml")
    assert s.demand.level == level and s.boundary.kind == "speed_series"
    assert s.av.penetration == 0.04 and controller_params(s).kp == 2.0


def test_demand_grows_with_level():
    ups = [load_scenario(SCENARIO_DIR / f"i24_{lv}.toml").demand.upstream_vph
           for lv in ("light", "moderate", "heavy")]  # fmt: skip
    assert ups == sorted(ups) and len(set(ups)) == 3


@pytest.mark.parametrize(
    ("name", "runs", "seeds"),
    [("penetration", 30, 5), ("tse_quality", 180, 5), ("lane_change", 90, 5),
     ("lane_change_quick", 30, 5), ("headline", 5, 5), ("levels", 15, 5), ("heavy", 5, 5),
     ("tse_planner", 120, 5), ("tse_planner_heavy", 120, 5), ("tse_planner_quick", 20, 5),
     ("tse_planner_quick_d300", 2, 1), ("tse_planner_heavy_quick", 6, 2),
     ("tse_planner_quick_probes", 3, 3), ("controllers_safety", 6, 3), ("components", 18, 3),
     ("components_open_loop", 3, 3), ("components_passing", 6, 3), ("bottleneck", 5, 5),
     ("bottleneck_heavy", 5, 5)],
)  # fmt: skip
def test_shipped_sweeps_validate(name, runs, seeds):
    p = plan(load_sweep(SCENARIO_DIR / "sweeps" / f"{name}.toml"))
    assert len(p.runs) == runs
    assert len({r.seed for r in p.runs}) == seeds


def test_the_passing_cell_sets_the_calibrated_drivers_lane_changing():
    """components_passing.toml writes out I24_CALIBRATED's LC2013 values: they must not drift."""
    p = plan(load_sweep(SCENARIO_DIR / "sweeps" / "components_passing.toml"))
    for run in p.runs:
        assert run.scenario.drivers.model == "table1"
        assert run.scenario.drivers.lc == I24_CALIBRATED["lc"]


def test_the_open_loop_cell_replays_the_components_batchs_own_baselines():
    """tse.run names the folders the components batch writes its human-driven runs to."""
    components = plan(load_sweep(SCENARIO_DIR / "sweeps" / "components.toml"))
    table1 = {k for k, r in zip(components.baseline, components.runs, strict=True)
              if r.scenario.drivers.model == "table1"}  # fmt: skip
    open_loop = plan(load_sweep(SCENARIO_DIR / "sweeps" / "components_open_loop.toml"))
    for run in open_loop.runs:
        folder = run.scenario.tse.run.replace("{seed}", str(run.seed))
        assert folder.startswith("../runs/batch-components/runs/")
        assert folder.rsplit("/", 1)[1] in table1


def test_the_levels_sweep_is_the_three_shipped_levels():
    p = plan(load_sweep(SCENARIO_DIR / "sweeps" / "levels.toml"))
    hashes = {r.scenario.hash for r in p.runs}
    shipped = {load_scenario(SCENARIO_DIR / f"i24_{lv}.toml").hash
               for lv in ("light", "moderate", "heavy")}  # fmt: skip
    assert hashes == shipped


def test_the_planner_sweeps_list_each_distinct_cell_once():
    for name in ("tse_planner", "tse_planner_heavy", "tse_planner_quick",
                 "tse_planner_quick_d300", "tse_planner_heavy_quick",
                 "tse_planner_quick_probes"):
        p = plan(load_sweep(SCENARIO_DIR / "sweeps" / f"{name}.toml"))
        assert len(set(p.controlled)) == len(p.runs), name  # no two cells are one simulation
        assert all(r.scenario.planner.period_s == 60 for r in p.runs)
    full = plan(load_sweep(SCENARIO_DIR / "sweeps" / "tse_planner.toml"))
    cells = {(r.scenario.tse.delay_s, r.scenario.planner.method, r.scenario.planner.probe_share)
             for r in full.runs}  # fmt: skip
    assert len(cells) == 24  # 4 delays x (none, prediction, fusion x 2, both x 2)
