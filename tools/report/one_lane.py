"""``i24sim study one-lane``: SUMO's human-driven platoons beside the independent one-lane model.

Writes ``one_lane.md`` and ``one_lane.csv``: per drive of a ``paper-table`` folder, the MPG of
SUMO's human-driven platoon and of :mod:`i24sim.tools.analysis.one_lane`'s variants (SUMO's
Euler update, ballistic, the CIRCLES failsafe, both), with the change against SUMO, and the
mean per congestion class (docs/platoon.md).
"""

from __future__ import annotations

from pathlib import Path

from i24sim.tools.analysis.one_lane import VARIANTS, cross_check
from i24sim.tools.report.common import number, signed

ONE_LANE_MD = "one_lane.md"
ONE_LANE_CSV = "one_lane.csv"


def write_one_lane(paper_table: Path, out: Path | None = None, fuel: str = "paper") -> Path:
    """Run the cross-check on a ``paper-table`` folder and write its tables; returns the .md."""
    table = cross_check(paper_table, fuel=fuel)
    folder = Path(out) if out else Path(paper_table)
    folder.mkdir(parents=True, exist_ok=True)
    table.to_csv(folder / ONE_LANE_CSV, index=False)
    head = "| drive | congestion | SUMO | " + " | ".join(VARIANTS) + " |"
    lines = [
        f"# The human-driven platoon: SUMO and the one-lane model ({paper_table})",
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
