import math

import pytest

from i24sim.tools.bench import controller as bench_controller
from i24sim.tools.bench import planner as bench_planner

CASES = ("command_speed", "step_paper", "step_authors", "set_tse")


def test_run_reports_every_case():
    # a smoke test of the benchmark's plumbing; it asserts no timing
    result = bench_controller.run(n_av=7, n_seg=3, seconds=0.02)
    assert (result["n_av"], result["n_seg"]) == (7, 3)
    for case in CASES:
        calls = result[f"{case}_calls_per_s"]
        assert calls > 0 and math.isfinite(calls)
        assert result[f"{case}_us_per_call"] == pytest.approx(1e6 / calls)
    for case in CASES[:3]:
        assert result[f"{case}_av_evals_per_s"] == pytest.approx(7 * result[f"{case}_calls_per_s"])
    assert "set_tse_av_evals_per_s" not in result


def test_main_prints_a_table(capsys):
    assert bench_controller.main(["--n-av", "3", "--n-seg", "2", "--seconds", "0.02"]) == 0
    out = capsys.readouterr().out
    assert "3 AVs, 2 segments" in out
    for case in CASES:
        assert case in out


def test_run_rejects_bad_sizes():
    with pytest.raises(ValueError, match="n_seg >= 1"):
        bench_controller.run(n_seg=0)


def test_the_planner_benchmark_reports_its_numbers():
    result = bench_planner.run(n_av=4, n_probes=3, repeat=1)
    assert result["pings"] == 7 * 198  # 3 tau = 198 s of 1 Hz pings from 7 vehicles
    assert all(result[k] > 0 for k in ("update_ms", "step_us", "step_without_versions_us"))
