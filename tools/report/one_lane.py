"""``i24sim study one-lane``'s tables: SUMO's human-driven platoons beside the one-lane model.

Renders :func:`i24sim.tools.analysis.one_lane.cross_check` into ``one_lane.md`` and
``one_lane.csv``: per drive of a ``paper-table`` folder, the MPG of
SUMO's human-driven platoon and of :mod:`i24sim.tools.analysis.one_lane`'s variants (SUMO's
Euler update, ballistic, the CIRCLES failsafe, both), with the change against SUMO, and the
mean per congestion class (docs/platoon.md).
"""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from i24sim.tools.analysis.one_lane import VARIANTS
from i24sim.tools.report.common import number, signed

ONE_LANE_MD = "one_lane.md"
ONE_LANE_CSV = "one_lane.csv"


def write_one_lane(table: pd.DataFrame, folder: Path, source: Path, fuel: str) -> Path:
    """Write the cross-check ``table`` of the ``paper-table`` folder ``source``; returns the .md."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    table.to_csv(folder / ONE_LANE_CSV, index=False)
    head = "| drive | congestion | SUMO | " + " | ".join(VARIANTS) + " |"
    lines = [
        f"# The human-driven platoon: SUMO and the one-lane model ({source})",
        "",
        f"MPG (total) of the humans (fuel model {fuel}); in brackets the change against SUMO.",
        "",
        head,
        "|---|---|" + "---:|" * (len(VARIANTS) + 1),
    ]
    for _, r in table.iterrows():
        cells = [f"{number(r[n])} ({signed(r[f'{n} [%]'])} %)" for n in VARIANTS]
        lines.append(f"| {r['drive']} | {r['congestion']} | {number(r['sumo'])} | "
                     + " | ".join(cells) + " |")  # fmt: skip
    for label, group in table.groupby("congestion", sort=False):
        cells = [f"{signed(group[f'{n} [%]'].mean())} %" for n in VARIANTS]
        lines.append(f"| **mean, {label}** ({len(group)}) | | | " + " | ".join(cells) + " |")
    md = folder / ONE_LANE_MD
    md.write_text("\n".join(lines) + "\n")
    return md
