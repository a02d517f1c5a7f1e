"""The pair report's "Where the travel time goes": its table and the N-curve figure.

Renders the :class:`i24sim.tools.analysis.time_split.TimeSplit` of both runs of a pair (each
run's :class:`~i24sim.tools.analysis.traffic.TrafficMetrics` carries its own): the delay split
into the downstream queue and upstream of it, vehicle-hours by space-time region, the queue
discharge flow, the exit headways of AVs and humans, and the N-curves of the mainline.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from i24sim.tools.analysis import metrics
from i24sim.tools.analysis.time_split import SLOWED_MS, TimeSplit
from i24sim.tools.analysis.traffic import FREE_SPEED_MS, QUEUE_SPEED_MS, TrafficMetrics

from .common import LABELS, number

N_CURVES_PNG = "n_curves.png"
N_CURVES_CAPTION = (
    "N-curves of the mainline (x = 0 to its downstream end), both runs: vehicles entered (at"
    " x = 0 and from the on-ramps, solid) and left (at the end and by the off-ramps, dashed)"
    " since the warm-up, minus the human-driven run's mean exit flow times the elapsed time"
    " (oblique curves: their slope is the flow's excess over that mean); below, their vertical"
    " distance: the vehicles on the mainline."
)
#: The registry's rows of the section's table, in order (values: each run's traffic scores).
ROWS = (
    "delay_queue_h",
    "delay_upstream_h",
    "delay_h",
    "vht_queue_h",
    "vht_congested_h",
    "vht_slowed_h",
    "vht_free_h",
    "vht_h",
    "discharge_vphpl",
    "throughput_vph",
)


def _metric_rows(base: TrafficMetrics, ctrl: TrafficMetrics) -> list[str]:
    """One row per registry metric of :data:`ROWS`: both runs and their difference."""
    by_key = {m.key: m for m in metrics.METRICS}
    b, c = base.to_dict(), ctrl.to_dict()
    lines = []
    for key in ROWS:
        m = by_key[key]
        vb = (np.nan if b.get(key) is None else b[key]) * m.scale
        vc = (np.nan if c.get(key) is None else c[key]) * m.scale
        lines.append(
            f"| {m.title} | {number(vb, m.digits, True)} | {number(vc, m.digits, True)} |"
            f" {'' if not np.isfinite(vc - vb) else f'{vc - vb:+,.{m.digits}f}'} |"
        )
    return lines


def _headway_cell(split: TimeSplit, cls: str, discharge: bool) -> str:
    """``median (p25-p75), n`` of one class's exit headways [s]."""
    s = split.headway_stats(discharge)[cls]
    if not s["exits"]:
        return "--"
    return f"{s['median_s']:.2f} ({s['p25_s']:.2f}-{s['p75_s']:.2f}), {s['exits']:,}"


def _headway_rows(base: TimeSplit, ctrl: TimeSplit) -> list[str]:
    """Exit headway rows: AVs and humans, discharge windows and all exits."""
    lines = []
    for discharge, when in ((True, "discharge windows"), (False, "all exits")):
        for cls, who in (("av", "AVs"), ("human", "humans")):
            lines.append(
                f"| Exit headway, {who}, {when}: median (IQR), exits [s] |"
                f" {_headway_cell(base, cls, discharge)} | {_headway_cell(ctrl, cls, discharge)}"
                " | |"
            )
    lines.append(
        "| AVs' headway beyond the humans' mean, discharge windows [% of the headway time] |"
        f" {number(base.av_headway_excess_pct(), 2)} | {number(ctrl.av_headway_excess_pct(), 2)}"
        " | |"
    )
    return lines


def _count_row(base: TimeSplit, ctrl: TimeSplit) -> str:
    """The N-curves' vehicles: entered at x = 0 / on-ramps, left at the end / off-ramps."""

    def cell(split: TimeSplit) -> str:
        if not len(split.n_curves):
            return "--"
        end = split.n_curves.iloc[-1]
        keys = ("entered_end", "entered_ramp", "left_end", "left_ramp")
        return " / ".join(f"{int(end[k]):,}" for k in keys)

    return (
        "| Vehicles entered at x = 0 / from on-ramps / left at the end / by off-ramps |"
        f" {cell(base)} | {cell(ctrl)} | |"
    )


def time_split_lines(base: TrafficMetrics, ctrl: TrafficMetrics) -> list[str]:
    """The report's "Where the travel time goes" section (markdown lines)."""
    if base.time_split is None or ctrl.time_split is None:
        return []
    lines = [
        "## Where the travel time goes",
        "",
        "On the whole mainline after the warm-up. Delay: each FCD row's time beyond the time at"
        f" the speed limit ({FREE_SPEED_MS:.2f} m/s, 70 mph) over the distance it drove, never"
        " negative, summed (vehicle-hours). Regions of the 100 m x 1 min queue grid: the"
        " downstream queue (from its head to the downstream end, the faster cells between its"
        f" waves included), other congested cells (below {QUEUE_SPEED_MS:.1f} m/s, 15 mph),"
        f" slowed flow (cell mean below {SLOWED_MS:g} m/s, about the speed at capacity), free"
        " flow. Discharge: the mean flow of the 5-min windows at the stretch's downstream end"
        " below 15 m/s; exit headway: the time since the previous vehicle crossed that end in"
        " the same lane (in the human-driven column the AVs are the same vehicles, driven by"
        " humans). Definitions: docs/congestion.md.",
        "",
        f"| | {LABELS['baseline']} | {LABELS['controlled']} | mixed - human-driven |",
        "|---|---:|---:|---:|",
        *_metric_rows(base, ctrl),
        *_headway_rows(base.time_split, ctrl.time_split),
        _count_row(base.time_split, ctrl.time_split),
    ]
    return lines


def plot_n_curves(runs: dict[str, TrafficMetrics], out: Path) -> Path:
    """Oblique N-curves of the mainline (entered, left) and the vehicles on it, both runs."""
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 1, figsize=(11, 7), sharex=True, constrained_layout=True)
    curves = {k: m.time_split.n_curves for k, m in runs.items() if m.time_split is not None}
    ref = curves.get("baseline", next(iter(curves.values()), None))
    rate = 0.0
    if ref is not None and len(ref) > 1:
        rate = float(ref["left"].iloc[-1]) / float(ref["time_s"].iloc[-1] - ref["time_s"].iloc[0])
    for (kind, n), colour in zip(curves.items(), ("tab:blue", "tab:orange"), strict=False):
        label = LABELS.get(kind, kind)
        t = n["time_s"].to_numpy(float)
        drift = rate * (t - t[0])
        axes[0].plot(t / 60, n["entered"] - drift, color=colour, label=f"{label}: entered")
        axes[0].plot(t / 60, n["left"] - drift, color=colour, ls="--", label=f"{label}: left")
        axes[1].plot(t / 60, n["entered"] - n["left"], color=colour, label=label)
    axes[0].set(ylabel=f"vehicles - {rate * 3600:,.0f} veh/h x time",
                title="N-curves of the mainline (oblique)")  # fmt: skip
    axes[1].set(xlabel="time [min]", ylabel="vehicles on the mainline",
                title="Entered minus left")  # fmt: skip
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    path = out / N_CURVES_PNG
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
