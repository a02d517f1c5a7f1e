"""``i24sim bench run | profile | main | ...``: performance benchmarks (never timed tests)."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from .args import add_group, add_overrides

# The handlers import the benchmarks (coupling, SUMO, scoring): ``i24sim --help`` stays light.


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``bench`` command group."""
    cmds = add_group(sub, "bench", "performance benchmarks", "bench_command", "WHAT")

    _register_run(cmds)
    _register_profile_main(cmds)

    ctrl = cmds.add_parser("controller", help="command_speed / TwoLayerController.step rates")
    ctrl.add_argument("--n-av", type=int, default=100)
    ctrl.add_argument("--n-seg", type=int, default=20)
    ctrl.add_argument("--seconds", type=float, default=4.0)
    ctrl.set_defaults(func=_bench_controller)

    plan = cmds.add_parser(
        "planner",
        help="one speed-planner update (all four estimates) and its per-step cost",
        description="Times one speed-planner update on the 14.4-km grid with the pings of the "
        "last 3 tau (N_AV AVs + N_PROBES connected humans at 1 Hz), and one step of the profile "
        "delivery and the two-layer controller with per-AV profiles (docs/performance.md).",
    )
    plan.add_argument("--n-av", type=int, default=60)
    plan.add_argument("--n-probes", type=int, default=140)
    plan.add_argument("--json", action="store_true")
    plan.set_defaults(func=_bench_planner)

    cong = cmds.add_parser(
        "congestion",
        help="baseline stop-and-go diagnostics of the calibrated levels",
        description="Runs the human baseline of each level and prints the wave speed, the "
        "share of congested cells and the upstream free-flow speed (docs/congestion.md).",
    )
    cong.add_argument(
        "--levels",
        nargs="+",
        default=["light", "moderate", "heavy"],
        choices=["light", "moderate", "heavy"],
    )
    cong.add_argument("--seed", type=int, default=1)
    add_overrides(cong, "scenario override for every level (e.g. drivers.noise=acceleration)")
    cong.add_argument("--out", type=Path, help="keep the runs here (default: a temp folder)")
    cong.add_argument("--json", action="store_true")
    cong.set_defaults(func=_bench_congestion)

    batch = cmds.add_parser(
        "batch",
        help="parallel efficiency of `i24sim batch`: the same runs on 1 and on N workers",
    )
    batch.add_argument(
        "scenario", type=Path, nargs="?", default=Path("scenarios/i24_moderate.toml")
    )
    batch.add_argument("--runs", type=int, default=4, help="simulations (seeds) per batch")
    batch.add_argument("--horizon", type=float, default=300.0, help="simulated time per run [s]")
    batch.add_argument("--workers", type=int, default=2)
    batch.set_defaults(func=_bench_batch)

    start = cmds.add_parser(
        "start",
        help="a simulation's process forked from the fork server vs a fresh interpreter",
        description="Runs the same short controlled run of SCENARIO (default 10 s) alternately "
        "forked from the fork server and as a fresh interpreter (I24SIM_FORK_SERVER=0) and "
        "prints the wall times' medians and what the fork server saves per simulation.",
    )
    _scenario_args(start)
    start.add_argument("--repeat", type=int, default=5, help="runs of each kind")
    start.add_argument("--json", action="store_true", help="print one JSON object")
    start.set_defaults(func=_bench_start)

    score = cmds.add_parser("score", help="FCD scoring throughput (rows per second, one core)")
    score.add_argument("--rows", type=int, default=5_000_000)
    score.set_defaults(func=_bench_score)


def _scenario_args(parser: argparse.ArgumentParser) -> None:
    """SCENARIO (default: the main job's), ``--horizon`` and ``--set`` of a timed run."""
    parser.add_argument(
        "scenario", type=Path, nargs="?", default=Path("scenarios/i24_moderate.toml")
    )
    parser.add_argument("--horizon", type=float, help="override simulation.horizon_s [s]")
    add_overrides(parser)


def _scenario(args: argparse.Namespace, *extra: str):
    """The scenario of :func:`_scenario_args`' arguments, with ``extra`` overrides."""
    from i24sim.scenarios.schema import load_scenario

    overrides = list(args.overrides)
    if args.horizon:
        overrides.append(f"simulation.horizon_s={args.horizon}")
    return load_scenario(args.scenario, [*overrides, *extra])


def _register_run(cmds: argparse._SubParsersAction) -> None:
    """``bench run``."""
    run = cmds.add_parser(
        "run",
        help="controlled and human-driven runs vs plain sumo on the same exported configurations",
        description="Runs the controlled (mixed-autonomy) simulation of SCENARIO through the "
        "libsumo loop, then, on the same inputs with the same outputs, libsumo stepping alone, "
        "libsumo stepping while only observing the AVs, libsumo replaying the controlled run's "
        "recorded commands, and plain `sumo -c run.sumocfg`; then "
        "the human-driven run against plain sumo on its own configuration; prints the ratios, "
        "real-time factors and vehicle-steps per second.",
    )
    _scenario_args(run)
    run.add_argument(
        "--repeat", type=int, default=3, help="rounds of the timings; medians are reported"
    )
    run.add_argument(
        "--side-by-side",
        action="store_true",
        help="time each run while the binary runs beside it on the other core (pairs share the "
        "machine's speed drift; for hosts where single timings vary by more than 10 %%)",
    )
    run.add_argument("--json", action="store_true", help="print one JSON object")
    run.set_defaults(func=_bench_run)


def _register_profile_main(cmds: argparse._SubParsersAction) -> None:
    """``bench profile`` and ``bench main``."""
    prof = cmds.add_parser(
        "profile",
        help="the loop's own work per component (human-driven and controlled run)",
        description="Runs each simulation of SCENARIO in its own process with a timer around "
        "every component of the loop and prints each component's share of the loop's own work "
        "(docs/performance.md).",
    )
    _scenario_args(prof)
    prof.add_argument("--json", action="store_true", help="print one JSON object")
    prof.set_defaults(func=_bench_profile)

    main = cmds.add_parser(
        "main",
        help="the main job's whole wall time vs the two sumo binaries side by side",
        description="Runs `i24sim run SCENARIO` as a user would (both simulations, scoring, "
        "validation, report) and plain sumo on both runs' exported configurations side by "
        "side, in the order job, binaries, binaries, job (so a drift of the machine's speed "
        "cancels), and prints the ratio (docs/performance.md).",
    )
    main.add_argument("scenario", type=Path, nargs="?", default=Path("scenarios/i24_moderate.toml"))
    main.add_argument(
        "--repeat",
        type=int,
        default=2,
        help="timings of each phase (default 2: one job-binaries-binaries-job block; an even "
        "number cancels a drift linear in time, 1 is one job then one binary pair)",
    )
    add_overrides(main)
    main.add_argument("--json", action="store_true", help="print one JSON object")
    main.set_defaults(func=_bench_main)


def _bench_run(args: argparse.Namespace) -> int:
    from i24sim.tools.bench.loop import benchmark, benchmark_side_by_side

    scenario = _scenario(args, "outputs.report=false")
    timing = benchmark_side_by_side if args.side_by_side else benchmark
    result = timing(scenario, repeat=args.repeat).as_dict()
    if args.json:
        print(json.dumps(result, indent=2))
        return 0
    print(
        f"{scenario.name}: {result['simulated_s']:g} s simulated, {result['avs']} AVs, "
        f"medians of {result['repeat']} "
        + ("side-by-side pairs" if result["side_by_side"] else "alternating timings")
    )
    print(
        f"  libsumo loop (controller + TSE + FCD): {result['loop_wall_s']:8.1f} s wall, "
        f"x{result['real_time_factor_loop']:.1f} real time, "
        f"{result['vehicle_steps_per_s_loop']:,} vehicle-steps/s"
    )
    print(
        f"  plain sumo, same config and outputs:   {result['sumo_wall_s']:8.1f} s wall, "
        f"x{result['real_time_factor_sumo']:.1f} real time, "
        f"{result['vehicle_steps_per_s_sumo']:,} vehicle-steps/s"
    )
    print(
        f"  libsumo stepping only, same config:    {result['stepping_wall_s']:8.1f} s wall "
        f"({result['stepping_vs_sumo']:.3f} x sumo: the library's own cost)"
    )
    print(
        f"  libsumo stepping + AV observation only: {result['observing_wall_s']:7.1f} s wall "
        f"({result['observing_vs_sumo']:.3f} x sumo: the floor of a Python loop)"
    )
    same = "the same traffic" if result["replay_identical"] else "NOT the same traffic: FCD differ"
    print(
        f"  libsumo replaying the controlled run's commands: {result['replaying_wall_s']:.1f} s "
        f"wall ({result['replaying_vs_sumo']:.3f} x sumo: SUMO's cost of the controlled "
        f"traffic; {same})"
    )
    print(
        f"  ratio loop / sumo: {result['ratio']:.3f} (pairs: "
        f"{', '.join(f'{r:.3f}' for r in result['ratios'])}; {result['vehicle_steps']:,} "
        "vehicle-steps)"
    )
    print(
        f"  of the loop's wall time, {100 * result['loop_own_share']:.1f} % is the loop's own "
        f"work (observation, controller, TSE); libsumo's own time / plain sumo: "
        f"{result['libsumo_vs_sumo']:.3f}"
    )
    pairs = ", ".join(f"{r:.3f}" for r in result["human_ratios"])
    print(
        f"  human-driven run: {result['human_wall_s']:.1f} s wall against plain sumo's "
        f"{result['human_sumo_wall_s']:.1f} s on its configuration: ratio "
        f"{result['human_ratio']:.3f} (pairs: {pairs}; the loop's own work "
        f"{100 * result['human_own_share']:.1f} %)"
    )
    extra = result["vehicle_steps_loop"] / result["vehicle_steps"] - 1.0
    print(
        f"  the controlled traffic itself: {100 * extra:+.1f} % vehicle-steps against the "
        "reference's human traffic"
    )
    return 0


def _bench_profile(args: argparse.Namespace) -> int:
    from i24sim.tools.bench.profile import profile

    profiles = profile(_scenario(args))
    if args.json:
        print(json.dumps([p.__dict__ | {"own_share": p.own_share} for p in profiles], indent=2))
        return 0
    for p in profiles:
        print(
            f"{p.kind}: loop {p.loop_wall_s:.1f} s wall, {p.sumo_wall_s:.1f} s inside libsumo, "
            f"own work {p.own_s:.2f} s ({100 * p.own_share:.1f} % of the loop), {p.avs} AVs"
        )
        for name, wall, calls in p.components:
            print(f"  {name:<40} {100 * wall / p.own_s:5.1f} %  {wall:7.3f} s  {calls:>8,} calls")
    return 0


def _bench_main(args: argparse.Namespace) -> int:
    from i24sim.tools.bench.main_job import time_main_job

    try:
        r = time_main_job(args.scenario, list(args.overrides), repeat=args.repeat).as_dict()
    except ValueError as err:
        raise SystemExit(str(err)) from None
    if args.json:
        print(json.dumps(r, indent=2))
        return 0
    jobs, binaries = iter(r["jobs"]), iter(r["binaries"])
    for phase in r["order"]:
        if phase == "job":
            j = next(jobs)
            print(
                f"main job ({args.scenario}): {j['total_s']:.1f} s wall (simulations done after "
                f"{j['simulations_s']:.1f} s; scoring, validation and the report "
                f"{j['after_simulations_s']:.1f} s); runs' loops "
                + ", ".join(f"{k} {v:.1f} s" for k, v in j["run_wall_s"].items())
            )
        else:
            b = next(binaries)
            print(
                f"two sumo binaries side by side: {b['both_s']:.1f} s ("
                + ", ".join(f"{k} {v:.1f} s" for k, v in b["binary_s"].items())
                + ")"
            )
    print(
        f"ratio (the jobs' summed wall time over the binaries'): {r['ratio']:.3f}; the binary "
        f"pairs' slowest / fastest: {r['binary_drift']:.3f}"
    )
    return 0


def _bench_congestion(args: argparse.Namespace) -> int:
    from i24sim.tools.bench.congestion import congestion_levels

    results = {}
    for level, r in congestion_levels(args.levels, args.seed, args.overrides, args.out):
        results[level] = r
        if not args.json:
            print(
                f"{level:<9} wave {r['wave_speed_kmh']:6.1f} km/h (FCD 100 m x 10 s, "
                f"{r['wave_pairs']} pairs; TSE segments {r['tse_wave_speed_kmh']:6.1f}), "
                f"congested {100 * r['congested_share']:4.1f} % of segment-minutes, "
                f"upstream min {r['upstream_min_ms']:.1f} m/s, "
                f"wall {r['wall_s']:.0f} s"
            )
    if args.json:
        print(json.dumps(results, indent=2))
    return 0


def _bench_batch(args: argparse.Namespace) -> int:
    from i24sim.tools.bench.batch import parallel_efficiency

    r = parallel_efficiency(args.scenario, args.runs, args.horizon, args.workers)
    print(
        f"{r.runs} runs of {r.horizon_s:g} s: 1 worker {r.walls_s[1]:.1f} s, "
        f"{r.workers} workers {r.walls_s[r.workers]:.1f} s, "
        f"speed-up {r.speed_up:.2f}, parallel efficiency {100 * r.efficiency:.0f} %"
    )
    return 0


def _bench_start(args: argparse.Namespace) -> int:
    from i24sim.tools.bench.start import start_cost

    given = args.horizon or any(o.startswith("simulation.horizon_s") for o in args.overrides)
    extra = [] if given else ["simulation.horizon_s=10"]
    r = start_cost(_scenario(args, "simulation.warmup_s=0", *extra), args.repeat)
    if args.json:
        print(json.dumps(r.to_dict()))
        return 0
    d = r.to_dict()
    print(f"a {r.horizon_s:g}-s controlled run, medians of {len(r.forked_s)}: forked "
          f"{d['forked_median_s']:.2f} s, fresh interpreter {d['fresh_median_s']:.2f} s "
          f"(saved {r.saved_s:.2f} s per simulation); the first fork, starting the server, "
          f"{r.first_s:.2f} s")  # fmt: skip
    return 0


def _bench_planner(args: argparse.Namespace) -> int:
    from i24sim.tools.bench.planner import run

    result = run(args.n_av, args.n_probes)
    if args.json:
        print(json.dumps(result))
    else:
        print(f"one update ({result['pings']:.0f} pings): {result['update_ms']:.1f} ms; per step:"
              f" {result['step_us']:.0f} us with profile versions,"
              f" {result['step_without_versions_us']:.0f} us without")  # fmt: skip
    return 0


def _bench_controller(args: argparse.Namespace) -> int:
    from i24sim.tools.bench.controller import main

    return main(
        ["--n-av", str(args.n_av), "--n-seg", str(args.n_seg), "--seconds", str(args.seconds)]
    )


def _bench_score(args: argparse.Namespace) -> int:
    from i24sim.tools.bench.score import main

    return main(["--rows", str(args.rows)])
