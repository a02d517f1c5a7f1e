"""The stress sweep's table: collisions, AEB activations and hard brakings per AV-hour per cell.

``i24sim study safety-stress BATCH`` (``scenarios/sweeps/safety_stress.toml``, or any batch):
per cell (the swept keys that differ from their most common value, so the stressor reads
plainly) and controller (its kind, with its ``params`` when any are set), summed over seeds:
AV-hours, collisions, AEB activations and braking time, AV hard brakings
(:mod:`i24sim.tools.analysis.braking`), each also per AV-hour, and SUMO's emergency brakings
of all vehicles. Writes ``safety_stress.md`` and ``safety_stress.csv``.
"""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd

from i24sim.coupling.execution.run_folder import JOB, RunFolder
from i24sim.tools.analysis.batch_folder import RUNS_DIR
from i24sim.tools.analysis.braking import braking_counts
from i24sim.tools.analysis.stats import cell_columns, load_results, output_dir
from i24sim.tools.report.common import number

STRESS_MD = "safety_stress.md"
STRESS_CSV = "safety_stress.csv"
_SUMMED = ("av_hours", "collisions", "aeb_activations", "aeb_time_s", "hard_brakings",
           "hard_brakings_sumo", "emergency_braking")  # fmt: skip


def _labels(table: pd.DataFrame, cols: list[str]) -> pd.Series:
    """Per row, the swept values that differ from their column's most common one."""
    usual = {c: table[c].astype(str).mode().iloc[0] for c in cols}
    return table.apply(
        lambda r: "; ".join(f"{c}={r[c]}" for c in cols if str(r[c]) != usual[c]) or "(base)",
        axis=1,
    )


def _controller_kind(run: Path) -> str:
    """The controller kind a batch run's worker was given (its job file's scenario)."""
    job = json.loads(RunFolder(run).file(JOB).read_text())
    return str(job["scenario"].get("controller", {}).get("kind", "two_layer"))


def stress_table(batch: Path) -> pd.DataFrame:
    """One row per cell: the counts summed over its finished seeds, and the rates per AV-hour."""
    table = load_results(batch)
    folder = Path(batch) if Path(batch).is_dir() else Path(batch).parent
    done = table[table["status"] == "done"].copy()
    rows = [braking_counts(folder / RUNS_DIR / run).to_dict() for run in done["run"]]
    counts = pd.DataFrame(rows, index=done.index)
    done = done.drop(columns=[c for c in counts if c in done]).join(counts)
    ctrl = ("controller.kind", "controller.params")
    cols = [c for c in cell_columns(table) if c not in ctrl]
    done["cell"] = _labels(done, cols) if cols else "(base)"
    kind = (
        done["controller.kind"]
        if "controller.kind" in done
        else pd.Series(
            [_controller_kind(folder / RUNS_DIR / run) for run in done["run"]], index=done.index
        )
    )  # not swept: the kind each run was given (a sweep's [set], or its base scenario)
    params = done.get("controller.params", pd.Series("{}", index=done.index)).astype(str)
    done["controller"] = kind.where(params.isin(("{}", "")), kind + " " + params)
    grouped = done.groupby(["cell", "controller"], sort=False)
    out = grouped[list(_SUMMED)].sum()
    out.insert(0, "seeds", grouped.size())
    for k in ("collisions", "aeb_activations", "hard_brakings"):
        out[f"{k}_per_av_h"] = out[k] / out["av_hours"]
    return out.reset_index()


def stress_lines(table: pd.DataFrame) -> list[str]:
    """The Markdown table of :func:`stress_table`."""
    lines = [
        "| cell | controller | seeds | AV-hours | collisions | AEB activations (per AV-h) "
        "| AEB braking [s] | AV hard brakings (per AV-h) | of them SUMO-driven "
        "| SUMO emergency brakings |",
        "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for r in table.itertuples(index=False):
        lines.append(
            f"| {r.cell} | {r.controller} | {r.seeds} | {number(r.av_hours, 1)} "
            f"| {r.collisions} | {r.aeb_activations} ({number(r.aeb_activations_per_av_h)}) "
            f"| {number(r.aeb_time_s, 1)} | {r.hard_brakings} ({number(r.hard_brakings_per_av_h)}) "
            f"| {r.hard_brakings_sumo} | {r.emergency_braking} |"
        )
    return lines


def write_stress(batch: Path, out: Path | None = None) -> Path:
    """Write ``safety_stress.md`` and ``.csv`` for a batch (next to it, or into ``out``)."""
    table = stress_table(batch)
    target = output_dir(batch, out)
    total = table[list(_SUMMED)].sum()
    lines = [
        "# Stress sweep: collisions, AEB and hard brakings",
        "",
        f"{len(table)} cells, {number(total.av_hours, 1)} AV-hours: {int(total.collisions)} "
        f"collisions, {int(total.aeb_activations)} AEB activations, "
        f"{int(total.hard_brakings)} AV brakings harder than av.decel. Counts over the whole "
        "run (warm-up included), summed over seeds (docs/safety.md).",
        "",
        *stress_lines(table),
        "",
    ]
    md = target / STRESS_MD
    md.write_text("\n".join(lines))
    table.to_csv(target / STRESS_CSV, index=False)
    return md
