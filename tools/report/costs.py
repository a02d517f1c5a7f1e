"""The report's traffic section: what mixed autonomy costs in time, throughput and queue.

Numbers from :class:`i24sim.tools.scoring.traffic.TrafficMetrics` of both runs of a pair, the
human-driven one measured around the same vehicle ids that are AVs in the mixed-autonomy run
(so the field test's behind/ahead metric shows what is structural), and a figure of travel
time per entry window, throughput per 5 min and queue extent per minute.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from i24sim.tools.scoring.results import pct_change
from i24sim.tools.scoring.traffic import NEIGHBOUR_M, QUEUE_SPEED_MS, TrafficMetrics

from .common import LABELS, number

TRAFFIC_PNG = "traffic.png"
TRAFFIC_CAPTION = (
    "Travel time over the real drives' stretch by 5-min entry window (mean), throughput at its"
    " downstream end per 5 min, and the queue's extent upstream of the downstream end per"
    " minute (most upstream 100 m x 1 min cell below 15 mph), both runs."
)

#: Rows of the traffic table: (label, attribute or neighbours key, decimals, scale).
_ROWS: tuple[tuple[str, str, int, float], ...] = (
    ("Through-vehicles on the stretch", "through_vehicles", 0, 1.0),
    ("Travel time, mean [min]", "travel_time_mean_s", 2, 1 / 60),
    ("Travel time, median [min]", "travel_time_median_s", 2, 1 / 60),
    ("Travel time, 95th percentile [min]", "travel_time_p95_s", 2, 1 / 60),
    ("Vehicle-hours travelled [h]", "vht_h", 1, 1.0),
    ("Vehicle-km travelled [km]", "vkt_km", 0, 1.0),
    ("Delay against 70 mph [h]", "delay_h", 1, 1.0),
    ("Delay per vehicle-km [s/km]", "delay_per_km_s", 2, 1.0),
    ("Throughput at the downstream end [veh/h]", "throughput_vph", 0, 1.0),
    ("Pre-breakdown flow [veh/h/lane]", "pre_breakdown_vphpl", 0, 1.0),
    ("Queue discharge flow [veh/h/lane]", "discharge_vphpl", 0, 1.0),
    ("Longest queue [km]", "queue_max_extent_m", 2, 1e-3),
    ("Minutes with a queue", "queue_minutes", 0, 1.0),
    ("Speed std, space-time [m/s]", "speed_std_spacetime_ms", 2, 1.0),
    ("Speed std, per vehicle (mean) [m/s]", "speed_std_vehicle_ms", 2, 1.0),
    (f"MPG of the traffic {NEIGHBOUR_M:g} m ahead of the AVs", "ahead_mpg", 2, 1.0),
    (f"MPG of the traffic {NEIGHBOUR_M:g} m behind the AVs", "behind_mpg", 2, 1.0),
    ("Behind vs ahead [%]", "behind_vs_ahead_pct", 2, 1.0),
)


def _value(m: TrafficMetrics, key: str) -> float:
    value = m.neighbours[key] if key in m.neighbours else getattr(m, key)
    return float(value) if value is not None else float("nan")


def traffic_lines(base: TrafficMetrics, ctrl: TrafficMetrics) -> list[str]:
    """The report's traffic table: human-driven, mixed autonomy, change."""
    lines = [
        "## Traffic: travel time, delay, throughput, queue",
        "",
        "Over the stretch the real westbound drives cover (x = 0.76-13.85 km) after the warm-up."
        " Travel time: vehicles that drive all of it, by the time they enter; delay: time lost"
        " against driving at 70 mph; throughput: vehicles leaving it; per lane: its narrowest"
        f" cross-section; queue: the most upstream point below {QUEUE_SPEED_MS:.1f} m/s"
        f" (15 mph). Behind/ahead: fuel economy of the other vehicles within {NEIGHBOUR_M:g} m"
        " behind vs ahead of each AV in its lane (the field test's metric); in the human-driven"
        " column around the same vehicles, driven by humans.",
        "",
        f"| metric | {LABELS['baseline']} | {LABELS['controlled']} | change |",
        "|---|---:|---:|---:|",
    ]
    for label, key, digits, scale in _ROWS:
        b, c = _value(base, key) * scale, _value(ctrl, key) * scale
        change = pct_change(c, b) if key != "behind_vs_ahead_pct" else c - b
        unit = " points" if key == "behind_vs_ahead_pct" else " %"
        text = f"{change:+.2f}{unit}" if np.isfinite(change) else ""
        lines.append(
            f"| {label} | {number(b, digits, True)} | {number(c, digits, True)} | {text} |"
        )
    return lines


def plot_traffic(runs: dict[str, TrafficMetrics], out: Path) -> Path:
    """Travel time per entry window, throughput per 5 min, queue extent per minute."""
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(15, 4.2), constrained_layout=True)
    for (kind, m), colour in zip(runs.items(), ("tab:blue", "tab:orange"), strict=False):
        label = LABELS.get(kind, kind)
        tt = m.travel_times
        axes[0].step(tt["window_start_s"] / 60, tt["mean_s"] / 60, where="post", color=colour,
                     label=label)  # fmt: skip
        q = m.throughput
        axes[1].step(q["window_start_s"] / 60, q["vph"], where="post", color=colour, label=label)
        queue = m.queue
        axes[2].plot(queue["time_s"] / 60, queue["extent_m"] / 1000, color=colour, label=label)
    axes[0].set(xlabel="entry time [min]", ylabel="mean travel time [min]",
                title="Travel time by 5-min entry window")  # fmt: skip
    axes[1].set(xlabel="time [min]", ylabel="vehicles per hour",
                title="Throughput at the downstream end")  # fmt: skip
    axes[2].set(xlabel="time [min]", ylabel="queue extent [km upstream of the end]",
                title="Queue (below 15 mph)")  # fmt: skip
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    path = out / TRAFFIC_PNG
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
