"""The validation tables and the drives figure of a network run (``i24sim validate``).

The values and verdicts are measured by :mod:`i24sim.tools.analysis.validation`; this module
writes them as markdown, ``validation.json``, ``figures/drives.png`` (:func:`write_drives_figure`)
and ``figures/wave_encounters.png`` (:func:`write_waves_figure`), each called by whichever
report shows it.

Each row of the table is one published or measured fact of I-24 westbound in the AM peak (an
:class:`Anchor`: the accepted band, the congestion levels it applies to, the source), the
simulated value computed from the run's files, and a verdict: ``pass``, ``FAIL``, ``info`` (no
band, or a band for another congestion level) or ``n/a`` (not measurable in this run). The
per-vehicle rows compare simulated probe drives (human through-vehicles sampled like the real
drives, :func:`i24sim.tools.analysis.drives.probe_drives`) with the 50 real westbound drives of
the same car on the same stretch, computed the same way (:mod:`i24sim.tools.analysis.drives`).
Sources and definitions: ``docs/validation.md``.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd

from i24sim.coupling.execution.run_folder import RUN_KINDS
from i24sim.tools.analysis.drives import Drive, pooled
from i24sim.tools.analysis.stats import cell_columns, load_results, output_dir
from i24sim.tools.analysis.traffic import QUEUE_SPEED_MS
from i24sim.tools.analysis.validation import (
    ANCHORS,
    Anchor,
    FolderValidation,
    Validation,
    summarize_batch,
    validate_folder,
)

from .common import FIGURES_DIR, number

#: The validation's own files in a pair folder.
VALIDATION_JSON = "validation.json"
DRIVES_PNG = "drives.png"
WAVES_PNG = "wave_encounters.png"


def _band(anchor: Anchor) -> str:
    if anchor.band is None:
        return ""
    low, high = anchor.band
    d = anchor.digits
    return f"{number(low, d, True)}-{number(high, d, True)}"


def table_lines(results: dict[str, Validation]) -> list[str]:
    """A markdown table: one row per anchor, one value + verdict column per run."""
    kinds = list(results)
    head = " | ".join(f"{k} | verdict" for k in kinds)
    lines = [
        f"| fact | unit | band | {head} | real | source |",
        "|---|---|---|" + "---:|:---:|" * len(kinds) + "---:|---|",
    ]
    first = results[kinds[0]]
    for i, row in enumerate(first.rows):
        a = row.anchor
        cells = []
        for k in kinds:
            r = results[k].rows[i]
            note = f" ({r.note})" if r.note else ""
            cells.append(f"{number(r.value, a.digits, True)}{note} | {r.verdict}")
        real = number(row.real, a.digits, True) if np.isfinite(row.real) else ""
        lines.append(
            f"| {a.label} | {a.unit} | {_band(a)} | {' | '.join(cells)} | {real} | {a.source} |"
        )
    return lines


def validation_lines(checked: FolderValidation) -> list[str]:
    """The report's validation section (markdown lines): the table of every run."""
    labels = {"baseline": "human-driven", "controlled": "mixed autonomy"}
    named = {labels.get(k, k): v for k, v in checked.results.items()}
    level = checked.scenario.demand.level
    lines = [
        "## Validation against the real I-24 corridor",
        "",
        f"Congestion level `{level}`. Each row: a fact of I-24 westbound in the AM peak, its"
        " accepted band, the simulated value and verdict (`info`: no band, or a band for another"
        " level; `n/a`: not measurable here), the real value where the row has one (the 50 real"
        " westbound drives' for the probe rows, the I-24 MOTION events' median for the 15-mph"
        " rows) and the source (docs/validation.md). Probe drives: human through-vehicles on the"
        " real drives' stretch, entry times spread over the run. The 15-mph rows: every vehicle"
        " in the I-24 MOTION section MM 58.75-62.6 after the warm-up.",
        "",
        *table_lines(named),
    ]
    if checked.real is None:
        lines += ["", "No real drives found (`i24sim validate RUN_DIR --real DIR` or"
                  " `$I24SIM_SHARED` with the CIRCLES westbound drives): the probe-vs-real rows"
                  " are `n/a`."]  # fmt: skip
    return lines


def write_validation_json(checked: FolderValidation, run_dir: Path) -> Path:
    """Write ``validation.json`` into the validated folder."""
    path = Path(run_dir) / VALIDATION_JSON
    path.write_text(json.dumps(checked.to_dict(), indent=1) + "\n")
    return path


def write_drives_figure(checked: FolderValidation, figures: Path) -> Path | None:
    """``drives.png`` in ``figures``: the reference run's probes vs the real drives.

    None (and no file, not even another validation's) without real drives or probes.
    """
    path = Path(figures) / DRIVES_PNG
    path.unlink(missing_ok=True)  # never leave another validation's figure
    base = checked.reference
    if not (checked.real and base.probes):
        return None
    title = f"{checked.scenario.name}: probe drives vs {len(checked.real)} real westbound drives"
    return plot_drives(base.probes, checked.real, path, title=title)


def write_waves_figure(checked: FolderValidation, figures: Path) -> Path | None:
    """``wave_encounters.png`` in ``figures``: the 15-mph statistics of each run vs I-24 MOTION.

    None (and no file) when no run has a front.
    """
    path = Path(figures) / WAVES_PNG
    path.unlink(missing_ok=True)
    labels = {"baseline": "human-driven", "controlled": "mixed autonomy"}
    sets = {labels.get(k, k): v.waves[0.0] for k, v in checked.results.items() if v.waves}
    if not any(w.fronts for w in sets.values()):
        return None
    real = next((v.waves_real for v in checked.results.values() if v.waves_real), None)
    if real is not None:
        sets["I-24 MOTION (2022-11-22)"] = real
    return plot_wave_cdfs(sets, path, title=f"{checked.scenario.name}: 15-mph wave encounters")


def _step_cdf(ax, values: np.ndarray, **style) -> None:
    """The empirical CDF of ``values`` on ``ax`` as a step line (``style``: matplotlib's)."""
    values = np.sort(values)
    ax.step(values, np.arange(1, values.size + 1) / values.size, where="post", **style)


def plot_wave_cdfs(sets: dict, out: Path, title: str = "") -> Path:
    """CDFs of the time between fronts and of the time below 15 mph, one curve per set.

    ``sets``: label -> :class:`~i24sim.tools.analysis.wave_events.WaveStatistics`. PNG
    (110 dpi) written to ``out``, whose folder is created.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    panels = (("between_fronts_s", "time between successive fronts of a vehicle [s]"),
              ("below_s", "time below 15 mph per encounter [s]"))  # fmt: skip
    for ax, (what, xlabel) in zip(axes, panels, strict=True):
        for label, stats in sets.items():
            values = getattr(stats, what)
            if values.size:
                _step_cdf(ax, values, label=f"{label} (median {np.median(values):.0f},"
                          f" n = {values.size:,})")  # fmt: skip
        ax.set_xlim(0, 300)
        ax.set_xlabel(xlabel)
        ax.set_ylabel("CDF")
        ax.grid(alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=8, loc="lower right")
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


def validate_pair(
    run_dir: Path,
    real_dir: Path | None = None,
    *,
    kinds: tuple[str, ...] = RUN_KINDS,
) -> tuple[dict[str, Validation], list[str]]:
    """Validate the runs of a pair folder (or one run folder); the markdown section's lines.

    :func:`~i24sim.tools.analysis.validation.validate_folder`, then writes ``validation.json``,
    ``figures/drives.png`` (when real drives are available) and ``figures/wave_encounters.png``
    (when a run has a 15-mph front) into the folder (``i24sim
    validate``). ``real_dir``: the real drives' folder (default: the shared ones, if present).
    """
    checked = validate_folder(run_dir, real_dir, kinds=kinds)
    write_drives_figure(checked, Path(run_dir) / FIGURES_DIR)
    write_waves_figure(checked, Path(run_dir) / FIGURES_DIR)
    write_validation_json(checked, run_dir)
    return dict(checked.results), validation_lines(checked)


def batch_table_lines(summary: pd.DataFrame, cell: dict, run: str = "human-driven") -> list[str]:
    """The markdown validation table of one cell and run kind of :func:`summarize_batch`."""
    sel = summary[(summary["run"] == run)]
    for k, v in cell.items():
        sel = sel[sel[k] == v]
    by_key = sel.set_index("key")
    lines = [
        "| fact | unit | band | mean ± 95 % | seeds in band | verdict | real | source |",
        "|---|---|---|---:|---:|:---:|---:|---|",
    ]
    for a in ANCHORS:
        if a.key not in by_key.index:
            continue
        r = by_key.loc[a.key]
        d = a.digits
        value = number(r["mean"], d, True)
        if np.isfinite(r["ci95"]):
            value += f" ± {number(r['ci95'], d, True)}"
        band = f"{r['seeds_in_band']}/{r['seeds']}" if a.band and a.levels else ""
        real = number(r["real"], d, True) if np.isfinite(r["real"]) else ""
        lines.append(f"| {a.label} | {a.unit} | {_band(a)} | {value} | {band} | {r['verdict']} |"
                     f" {real} | {a.source} |")  # fmt: skip
    return lines


BATCH_VALIDATION_MD = "validation.md"
BATCH_VALIDATION_CSV = "validation.csv"


def write_batch_validation(results: Path, out_dir: Path | None = None) -> Path:
    """``validation.md`` / ``.csv`` of a batch: per cell, both runs' tables over the seeds."""
    table = load_results(results)
    summary = summarize_batch(table)
    cols = cell_columns(table)
    source, out_dir = Path(results), output_dir(results, out_dir)
    lines = [
        "# Validation against the real I-24 corridor, over seeds",
        "",
        f"From `{source}`. Per cell: each fact's mean over seeds ± the 95 % Student-t"
        " half-width, how many seeds fall in the band, the mean's verdict at the cell's"
        " congestion level, the real drives' value (per-vehicle rows) and the source"
        " (docs/validation.md).",
    ]
    cells = summary[cols + ["level"]].drop_duplicates() if cols else summary[["level"]][:1]
    for _, cell in cells.iterrows():
        spec = {c: cell[c] for c in cols}
        label = ", ".join(f"{c.split('.')[-1]}={v}" for c, v in spec.items()) or "all runs"
        for run in ("human-driven", "mixed autonomy"):
            lines += ["", f"## {label} (level `{cell['level']}`): {run}", "",
                      *batch_table_lines(summary, spec, run)]  # fmt: skip
    md = out_dir / BATCH_VALIDATION_MD
    md.write_text("\n".join(lines) + "\n")
    summary.to_csv(out_dir / BATCH_VALIDATION_CSV, index=False)
    return md


# ---- the drives figure ---------------------------------------------------------------------


def _spread(drives: list[Drive], count: int) -> list[Drive]:
    """Up to ``count`` drives at evenly spread ranks of ``drives``."""
    if len(drives) <= count:
        return list(drives)
    ranks = np.floor((np.arange(count) + 0.5) * len(drives) / count).astype(int)
    return [drives[i] for i in ranks]


#: Largest number of drives of each set drawn as speed traces by :func:`plot_drives`.
PLOT_DRIVES = 8


def plot_drives(sim: list[Drive], real: list[Drive], out: Path, title: str = "") -> Path:
    """Figure of both sets: speed traces and speed and acceleration distributions.

    Left column: speed [m/s] over distance [km] of up to :data:`PLOT_DRIVES` real drives (top)
    and simulated probes (bottom), evenly spread over each set, on the same axes. Right column:
    the empirical CDFs of the pooled 1-Hz speeds (top) and accelerations (bottom) of both sets.
    Written as PNG (110 dpi) to ``out``, whose folder is created.

    Returns:
        ``out``.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    colours = {"Real drives": "tab:blue", "Simulated probes": "tab:orange"}
    sets = {"Real drives": real, "Simulated probes": sim}
    fig, axes = plt.subplots(2, 2, figsize=(12, 7), gridspec_kw={"width_ratios": [1.6, 1]})
    axes[0, 0].sharex(axes[1, 0])
    axes[0, 0].sharey(axes[1, 0])
    for ax, (label, drives) in zip(axes[:, 0], sets.items(), strict=True):
        shown = _spread(drives, PLOT_DRIVES)
        for d in shown:
            km = np.concatenate([[0.0], np.cumsum((d.v[1:] + d.v[:-1]) * 0.5 * d.dt)]) / 1000
            ax.plot(km, d.v, lw=0.8, color=colours[label], alpha=0.7)
        if not shown:
            ax.text(0.5, 0.5, "no drives", transform=ax.transAxes, ha="center", va="center")
        ax.axhline(QUEUE_SPEED_MS, color="0.5", lw=0.8, ls="--")
        ax.set_title(f"{label}: {len(shown)} of {len(drives)}", fontsize=10)
        ax.set_ylabel("speed [m/s]")
        ax.grid(alpha=0.3)
    axes[1, 0].set_xlabel("distance [km]")
    for ax, what, unit in ((axes[0, 1], "v", "speed [m/s]"), (axes[1, 1], "a", "acc. [m/s^2]")):
        for label, drives in sets.items():
            values = pooled(drives, what)
            if values.size:
                _step_cdf(ax, values, color=colours[label], label=f"{label} (n = {values.size})")
        ax.set_xlabel(unit)
        ax.set_ylabel("CDF")
        ax.grid(alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=8, loc="best")
    axes[1, 1].set_xlim(-3, 3)  # [m/s^2] beyond it lie a few hard-braking seconds only
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out
