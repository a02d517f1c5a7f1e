"""``i24sim validate RUN_DIR``: the run's traffic against the real I-24 corridor."""

from __future__ import annotations

import argparse
from pathlib import Path

# The handler imports the validation (numpy, pandas, matplotlib): ``i24sim --help`` stays light.


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``validate`` command."""
    p = sub.add_parser(
        "validate",
        help="compare a run's traffic with I-24 facts and the real westbound drives",
        description="""Prints the validation table of a paired run folder (both runs) or of
        one batch run folder: each fact of I-24 westbound in the AM peak with its accepted
        band, the simulated value, pass/FAIL, and its source (docs/validation.md); writes
        validation.json, figures/drives.png and figures/wave_encounters.png into the
        folder. Exit status 0 even when a
        row fails (--strict: 1).""",
    )
    p.add_argument("run_dir", type=Path, help="folder written by `i24sim run` (or a batch run)")
    p.add_argument("--real", type=Path, metavar="DIR",
                   help="folder of real westbound CIRCLES drives (default: ../shared/data/"
                   "i24_westbound of a development checkout, when present)")  # fmt: skip
    p.add_argument("--strict", action="store_true", help="exit 1 when a row fails its band")
    p.set_defaults(func=_validate)


def _validate(args: argparse.Namespace) -> int:
    from i24sim.tools.report.common import FIGURES_DIR
    from i24sim.tools.report.validation_report import (
        DRIVES_PNG,
        VALIDATION_JSON,
        WAVES_PNG,
        validate_pair,
    )

    results, lines = validate_pair(args.run_dir, args.real)
    print("\n".join(lines))
    failed = sum(len(v.failed) for v in results.values())
    figures = args.run_dir / FIGURES_DIR
    wrote = [args.run_dir / VALIDATION_JSON, figures / DRIVES_PNG, figures / WAVES_PNG]
    print(f"\n{failed} row(s) out of band; wrote " + ", ".join(str(p) for p in wrote if p.exists()))
    return 1 if args.strict and failed else 0
