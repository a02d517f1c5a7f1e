"""The standard test scenarios' table: ``safety.md`` and ``safety.csv`` (``i24sim study safety``).

One row per case and driver (the human IDM reference and each controller): collision and
impact speed, minimum gap and time to collision, peak deceleration
(:mod:`i24sim.tools.analysis.safety`).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import pandas as pd

from i24sim.coupling.safety.harness import HUMAN
from i24sim.tools.analysis.safety import run_metrics
from i24sim.tools.report.common import number

SAFETY_MD = "safety.md"
SAFETY_CSV = "safety.csv"


def safety_table(folders: Sequence[Path]) -> pd.DataFrame:
    """The metrics of every run folder, one row each (in the given order)."""
    return pd.DataFrame([run_metrics(f) for f in folders])


def safety_lines(table: pd.DataFrame) -> list[str]:
    """The Markdown table: one row per case and driver."""
    lines = [
        "| case | scenario | driver | collision | impact speed [m/s] | min gap [m] | min TTC [s] "
        "| peak decel [m/s^2] | AEB [s] |",
        "|---|---|---|---|---:|---:|---:|---:|---:|",
    ]
    for r in table.itertuples(index=False):
        lines.append(
            f"| {r.case} | {r.what} | {r.driver} "
            f"| {'**yes**' if r.collision else 'no'} | {number(r.impact_speed)} "
            f"| {number(r.min_gap)} | {number(r.min_ttc)} | {number(r.peak_decel)} "
            f"| {number(r.aeb_time_s, 1) if r.driver != HUMAN else ''} |"
        )
    return lines


def write_safety(folders: Sequence[Path], out: Path) -> tuple[Path, Path]:
    """Write ``safety.md`` and ``safety.csv`` for these run folders into ``out``."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    table = safety_table(folders)
    collided = table[table.collision]
    sources = "; ".join(
        f"{p} ({', '.join(sorted(set(table.case[table.protocol == p])))})"
        for p in dict.fromkeys(table.protocol)
    )
    lines = [
        "# Standard test scenarios",
        "",
        f"{table.case.nunique()} cases x {table.driver.nunique()} drivers, {len(table)} runs; "
        f"{len(collided)} with a collision. Gaps bumper to bumper; TTC = gap / closing speed "
        f"while closing in; every metric up to the first contact. Sources: {sources} "
        "(docs/safety.md).",
        "",
        *safety_lines(table),
        "",
    ]
    md, csv = out / SAFETY_MD, out / SAFETY_CSV
    md.write_text("\n".join(lines))
    table.to_csv(csv, index=False)
    return md, csv
