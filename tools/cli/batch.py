"""``i24sim batch SWEEP.toml``: run a sweep headless, locally or on a Dask cluster."""

from __future__ import annotations

import argparse
from pathlib import Path

# The handler imports the batch engine and the sweep: ``i24sim --help`` stays light.


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``batch`` command."""
    p = sub.add_parser(
        "batch",
        help="run every scenario x seed of a sweep (resumable, fault-tolerant)",
        description="""Each simulation runs in its own process; finished runs (scenario hash +
        seed) are skipped on a re-run; failures are recorded and do not stop the others.""",
    )
    p.add_argument("sweep", type=Path, help="sweep TOML (see scenarios/sweeps/)")
    p.add_argument("--out", type=Path, help="batch folder (default: runs/batch-NAME)")
    p.add_argument("--workers", type=int, default=2, help="local simulations at once")
    p.add_argument("--dask", metavar="ADDRESS", help="submit to a Dask scheduler instead")
    p.add_argument("--retry-failed", action="store_true", help="run failed simulations again")
    p.add_argument(
        "--rescore",
        action="store_true",
        help="first score every simulated run (again) with this version's analysis: after an "
        "analysis change, e.g. a new validation row, or for i24sim run folders linked into the "
        "batch; no run that has its summary is simulated again",
    )
    p.add_argument("--dry-run", action="store_true", help="list the runs and exit")
    p.set_defaults(func=_batch)


def _batch(args: argparse.Namespace) -> int:
    from i24sim.scenarios.sweep import load_sweep
    from i24sim.tools.batch.engine import RESULTS_CSV, RESULTS_TABLE, plan, run_batch

    sweep = load_sweep(args.sweep)
    p = plan(sweep)
    if args.dry_run:
        print(
            f"{sweep.name}: {len(p.runs)} runs ({len(sweep.seeds)} seeds), "
            f"{len(p.jobs)} simulations with baselines; base {sweep.base}"
        )
        for spec, own, base in zip(p.runs, p.controlled, p.baseline, strict=True):
            cell = ", ".join(f"{k}={v}" for k, v in spec.cell.items()) or "(base)"
            print(f"  {cell:<60} seed {spec.seed:<4} run {own}  baseline {base}")
        return 0
    out = args.out or Path("runs") / f"batch-{sweep.name}"
    table = run_batch(
        sweep,
        out,
        workers=args.workers,
        dask=args.dask,
        retry_failed=args.retry_failed,
        rescore_done=args.rescore,
    )
    failed = int((table.status == "failed").sum())
    print(f"results: {out / RESULTS_TABLE} and {RESULTS_CSV} ({len(table)} runs, {failed} failed)")
    return 1 if failed else 0
