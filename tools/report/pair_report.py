"""``report.md`` and its figures for a paired network run (reads run outputs only, never SUMO).

A paired run folder (:class:`i24sim.coupling.execution.run_folder.PairFolder`) holds
``baseline/`` and ``controlled/``, each with ``fcd.parquet``, ``tse.parquet``, ``vehicles.parquet``,
``mainline.json`` and ``summary.json``, and the resolved ``scenario.json``. The scores are
computed from those files by :func:`i24sim.tools.analysis.pair_scores.score_pair` (so a report
can be rebuilt on any machine from a copied run folder); this module renders them: each report
section its markdown lines, each figure drawn by the function that writes it.
"""

from __future__ import annotations

import functools
import json
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from i24sim.controller import WINDOW_LENGTH, desired_speed, speed_profile
from i24sim.coupling.execution.run_folder import (
    AV_STEPS,
    MAINLINE,
    REPORT,
    RUN_KINDS,
    SCORES,
    VEHICLES,
    PairFolder,
    RunFolder,
)
from i24sim.scenarios.schema import controller_params
from i24sim.tools.analysis.attribution import CONGESTED_MS, Attribution
from i24sim.tools.analysis.collisions import collision_evidence
from i24sim.tools.analysis.pair_scores import (
    PairScores,
    PairSmoothness,
    mainline_sample,
    score_pair,
    widest_tse_snapshot,
)
from i24sim.tools.analysis.run_scores import RunScores
from i24sim.tools.analysis.runs import MIN_DISTANCE_KM, load_json
from i24sim.tools.analysis.smoothness import FuelSamplingCheck, Smoothness, verdict
from i24sim.tools.analysis.waves import fcd_grid

from .collisions import collision_lines, write_collision_figures
from .common import FIGURES_DIR, LABELS, SPEED_RANGE, number, pct_text, signed
from .time_split import N_CURVES_CAPTION, N_CURVES_PNG, plot_n_curves, time_split_lines
from .traffic_table import TRAFFIC_CAPTION, TRAFFIC_PNG, plot_traffic, traffic_lines
from .validation_report import (
    DRIVES_PNG,
    WAVES_PNG,
    validation_lines,
    write_drives_figure,
    write_validation_json,
    write_waves_figure,
)

#: At most this many AV trajectories are drawn on a time-space diagram.
MAX_AV_TRACES = 60
#: The report's figures (in :data:`~.common.FIGURES_DIR` of the pair folder).
TIMESPACE_PNG = "timespace.png"
GAPS_PNG = "gaps.png"
DESIRED_SPEED_PNG = "desired_speed.png"
MPG_BY_ORDER_PNG = "mpg_by_order.png"
#: The caption of each figure.
FIGURES = {
    TIMESPACE_PNG: "Mainline speed, human-driven (left) and mixed autonomy (right), same"
    " colour scale; AV trajectories in black (the paper's Fig. 4-5).",
    GAPS_PNG: "Accepted space gap and time gap, AVs vs humans, both runs (Fig. 6).",
    DESIRED_SPEED_PNG: "One TSE snapshot: segment speeds, interpolated profile and the"
    " uniform-kernel desired speed (Fig. 3).",
    MPG_BY_ORDER_PNG: "MPG of each vehicle by insertion order, both runs.",
    TRAFFIC_PNG: TRAFFIC_CAPTION,
    N_CURVES_PNG: N_CURVES_CAPTION,
    DRIVES_PNG: "Probe drives of the human-driven run vs the real westbound drives: speed"
    " traces over distance, speed and acceleration distributions (validation).",
    WAVES_PNG: "15-mph wave encounters of every vehicle in MM 58.75-62.6, both runs vs the"
    " I-24 MOTION events: time between successive fronts, time below 15 mph (validation).",
}
_fmt = functools.partial(number, grouping=True)  # the report groups thousands: 3,821.91


def plot_timespace(runs: dict[str, RunScores], horizon: float, out: Path) -> Path:
    """Time-space diagrams of mainline speed, side by side, same colour scale, AVs marked."""
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(13, 5), sharey=True, constrained_layout=True)
    dx, dt = 100.0, 10.0  # [m], [s] cells of the diagram
    image = None
    for ax, kind in zip(axes, RUN_KINDS, strict=True):
        folder = runs[kind].folder
        frame = mainline_sample(folder)
        length = float(load_json(RunFolder(folder), MAINLINE)["length_m"])
        _, _, grid = fcd_grid(frame, length, horizon, dx, dt)
        image = ax.imshow(
            grid.T,
            origin="lower",
            aspect="auto",
            cmap="RdYlGn",
            vmin=SPEED_RANGE[0],
            vmax=SPEED_RANGE[1],
            extent=(0, grid.shape[0] * dt / 60, 0, grid.shape[1] * dx / 1000),
            interpolation="nearest",
        )
        avs = frame[frame["vehicle_type"] == "av"]
        ids = avs["vehicle_id"].unique()
        shown = set(ids[:: max(1, len(ids) // MAX_AV_TRACES)])  # thin out: the field stays visible
        for vid, traj in avs.groupby("vehicle_id", observed=True):
            if vid in shown:
                ax.plot(traj["timestep_time"] / 60, traj["x"] / 1000, color="k", lw=0.4, alpha=0.5)
        title = LABELS[kind]
        if len(ids):
            title += f" ({len(ids)} AVs; {len(shown)} trajectories in black)"
        ax.set_title(title)
        ax.set_xlabel("time [min]")
    axes[0].set_ylabel("x along I-24 westbound [km] (upstream end = 0)")
    fig.colorbar(image, ax=axes, label="mean speed [m/s] (100 m x 10 s cells)")
    path = out / TIMESPACE_PNG
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_gaps(runs: dict[str, RunScores], out: Path) -> Path:
    """Accepted space gap and time gap, AVs vs humans, both runs (the paper's Fig. 6)."""
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(12, 4.2), constrained_layout=True)
    styles = {
        ("baseline", "human"): ("tab:blue", "-"),
        ("controlled", "human"): ("tab:blue", "--"),
        ("controlled", "av"): ("tab:red", "-"),
    }
    for ax, name, unit, hi in (
        (axes[0], "space_gap_m", "space gap [m]", 150.0),
        (axes[1], "time_gap_s", "time gap [s]", 6.0),
    ):
        bins = np.linspace(0.0, hi, 61)
        for (kind, cls), (colour, ls) in styles.items():
            samples = runs[kind].energy.gap_samples.get(cls, {}).get(name)
            if samples is None or len(samples) == 0:
                continue
            dens, edges = np.histogram(samples, bins=bins, density=True)
            ax.step(
                edges[:-1],
                dens,
                where="post",
                color=colour,
                ls=ls,
                label=f"{LABELS[kind]}: {'AVs' if cls == 'av' else 'humans'} "
                f"(median {np.median(samples):.1f})",
            )
        ax.set_xlabel(unit)
        ax.set_ylabel("density")
        ax.legend(fontsize=8)
    axes[0].set_title("Accepted space gap (bumper to bumper)")
    axes[1].set_title("Accepted time gap (space gap / speed, speed >= 1 m/s)")
    path = out / GAPS_PNG
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_desired_speed(run: RunScores, w: float, out: Path) -> Path:
    """One TSE snapshot: segment speeds, the interpolated profile, the desired speed (Fig. 3)."""
    import matplotlib.pyplot as plt

    t_pub, seg_x, seg_v = widest_tse_snapshot(run.folder)
    x = np.linspace(0.0, float(load_json(RunFolder(run.folder), MAINLINE)["length_m"]), 600)
    fig, ax = plt.subplots(figsize=(10, 4), constrained_layout=True)
    ax.plot(seg_x / 1000, seg_v, "o", color="tab:orange", label="segment space-mean speeds (TSE)")
    ax.plot(
        x / 1000,
        speed_profile(seg_x, seg_v, x),
        "--",
        color="tab:orange",
        label="interpolated profile v(x)",
    )
    ax.plot(
        x / 1000,
        desired_speed(x, seg_x, seg_v, w),
        color="tab:green",
        lw=2,
        label=f"desired speed, uniform kernel w = {w:g} m (eq. 3)",
    )
    ax.set_xlabel("x along I-24 westbound [km]")
    ax.set_ylabel("speed [m/s]")
    ax.set_title(f"TSE snapshot published at t = {t_pub / 60:.0f} min ({run.summary['run']})")
    ax.grid(alpha=0.3)
    ax.legend()
    path = out / DESIRED_SPEED_PNG
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_mpg_by_order(runs: dict[str, RunScores], out: Path) -> Path:
    """Per-vehicle MPG against insertion order, both runs."""
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(11, 4), constrained_layout=True)
    top = 0.0
    for kind, colour in (("baseline", "tab:blue"), ("controlled", "tab:green")):
        run = runs[kind]
        order = RunFolder(run.folder).table(VEHICLES)[["id", "order"]]
        veh = run.energy.vehicles.merge(order, on="id")
        veh = veh[veh["scored"]]
        top = max(top, float(np.nanpercentile(veh["mpg"], 99.5)) if len(veh) else 0.0)
        hum = veh[veh["class"] != "av"]
        ax.scatter(
            hum["order"], hum["mpg"], s=2, color=colour, alpha=0.4, label=f"{LABELS[kind]}: humans"
        )
        av = veh[veh["class"] == "av"]
        if len(av):
            ax.scatter(av["order"], av["mpg"], s=14, color="tab:red", marker="^", label="AVs")
    ax.set_xlabel("insertion order")
    ax.set_ylabel(f"MPG (mainline, after warm-up, >= {MIN_DISTANCE_KM:g} km)")
    ax.set_ylim(0, 1.1 * top if top > 0 else None)  # the top 0.5 % would squash the rest
    ax.grid(alpha=0.3)
    ax.legend(markerscale=3)
    path = out / MPG_BY_ORDER_PNG
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _smooth_row(who: str, run: str, data: str, m: Smoothness) -> str:
    return (
        f"| {who} | {run} | {data} | {_fmt(m.dt_s, 1)} | {m.vehicles:,} | {m.accelerations:,} | "
        f"{_fmt(m.sign_change_pct, 1)} | {signed(m.lag1_autocorr)} | {_fmt(m.rms_jerk, 3)} | "
        f"{_fmt(m.mean_abs_accel, 3)} |"
    )


def _steps_lines(ctrl: RunScores, steps: Smoothness | None) -> list[str]:
    """The smoothness section's verdict on the AVs at the simulation step (or why none)."""
    if steps is not None:
        return [
            f"**AVs at the simulation step ({_fmt(steps.dt_s, 1)} s): {verdict(steps)}** --"
            f" acceleration sign changes in {_fmt(steps.sign_change_pct, 1)} % of consecutive"
            f" steps, lag-1 autocorrelation {signed(steps.lag1_autocorr)}, RMS jerk"
            f" {_fmt(steps.rms_jerk, 2)} m/s³, mean abs(a) {_fmt(steps.mean_abs_accel, 3)} m/s²"
            f" ({steps.vehicles:,} AVs).",
            "",
        ]
    if ctrl.summary.get("avs"):
        return [
            f"No `{AV_STEPS}` in `{ctrl.folder.name}/` (a run made before it"
            " existed): the AVs' smoothness at the simulation step is unknown.",
            "",
        ]
    return []


def _smoothness_table(ctrl: RunScores, smooth: PairSmoothness) -> list[str]:
    """The smoothness table: AVs at every step, then AVs and humans of both runs from the FCD."""
    fcd, steps = smooth.fcd, smooth.steps
    lines = [
        "| class | run | data | sample step [s] | vehicles | accelerations | sign changes"
        " [%] | lag-1 autocorr. | RMS jerk [m/s³] | mean abs(a) [m/s²] |",
        "|---|---|---|---:|---:|---:|---:|---:|---:|---:|",
    ]
    if steps is not None:
        lines.append(_smooth_row("AVs", "mixed autonomy", f"`{AV_STEPS}`", steps))
    lines += [
        _smooth_row("AVs", "mixed autonomy", "FCD", fcd["controlled"]["av"]),
        _smooth_row("humans", "mixed autonomy", "FCD", fcd["controlled"]["human"]),
        _smooth_row("humans", "human-driven", "FCD", fcd["baseline"]["human"]),
        "",
        "Acceleration `a = Δv/Δt` from contiguous samples of each vehicle, jerk `Δa/Δt`; sign"
        " changes: share of consecutive accelerations with opposite signs (|a| < 0.001 m/s² has"
        " no sign); lag-1 autocorrelation pooled over vehicles, each vehicle's mean removed"
        " (-1: a step-to-step zig-zag, near +1: smooth); mainline after the warm-up"
        " (`docs/scoring.md`).",
    ]
    step_s = float(ctrl.summary.get("step_s", np.nan))
    period = ctrl.energy.fcd_period_s
    if np.isfinite(step_s) and period > 1.5 * step_s:
        lines[-1] += (
            f" The FCD holds every {round(period / step_s)}th {step_s:g}-s step: a step-to-step"
            " zig-zag (period two steps) aliases to a constant there (every sample sees the same"
            " phase), so only the every-step line can show one; the FCD lines compare AVs and"
            " humans at the same sampling."
        )
    return [*lines, ""]


def _sampling_check_lines(ctrl: RunScores, check: FuelSamplingCheck) -> list[str]:
    """The 1 Hz scoring bias check: the AVs' fuel and MPG from every step vs from the FCD."""
    period = ctrl.energy.fcd_period_s
    how = (
        "SUMO's acceleration of the last step, held for the whole period"
        if ctrl.energy.acceleration_source == "fcd"
        else "the speed difference over the period"
    )
    return [
        f"### {1.0 / period:g} Hz scoring bias check (AVs)",
        "",
        f"The scores above integrate the FCD every {period:g} s (acceleration: {how})."
        f" The same {check.vehicles} AVs over the same time range, scored from every"
        f" {_fmt(check.fine_dt_s, 1)}-s step of `{AV_STEPS}` with the same fuel model"
        f" ({check.fuel_model}):",
        "",
        f"| AVs | every step ({_fmt(check.fine_dt_s, 1)} s) | FCD ({period:g} s) | FCD vs"
        " every step |",
        "|---|---:|---:|---:|",
        f"| fuel [gal] | {_fmt(check.fuel_gal_fine, 3)} | {_fmt(check.fuel_gal_coarse, 3)} |"
        f" {signed(check.fuel_diff_pct)} % |",
        f"| distance [km] | {_fmt(check.distance_km_fine, 1)} |"
        f" {_fmt(check.distance_km_coarse, 1)} | {signed(check.distance_diff_pct)} % |",
        f"| MPG (AVs), mean per vehicle | {_fmt(check.mpg_mean_fine)} |"
        f" {_fmt(check.mpg_mean_coarse)} | {signed(check.mpg_mean_diff_pct)} % |",
        f"| fleet MPG of the AVs | {_fmt(check.mpg_fleet_fine)} |"
        f" {_fmt(check.mpg_fleet_coarse)} | {signed(check.mpg_fleet_diff_pct)} % |",
        "",
    ]


def smoothness_lines(ctrl: RunScores, smooth: PairSmoothness) -> list[str]:
    """The report's "Driving smoothness" section (markdown lines).

    AVs at the simulation step from ``av_steps.parquet``; AVs and humans of both runs from the
    FCD (its own period); then the 1 Hz scoring bias check
    (:func:`i24sim.tools.analysis.smoothness.fuel_sampling_check`). Runs made before
    ``av_steps.parquet`` existed get the FCD lines only.
    """
    lines = ["## Driving smoothness", "", *_steps_lines(ctrl, smooth.steps)]
    lines += _smoothness_table(ctrl, smooth)
    if smooth.check is not None:
        lines += _sampling_check_lines(ctrl, smooth.check)
    return lines


def attribution_lines(a: Attribution) -> list[str]:
    """The report's section on where the fuel saving comes from (markdown lines)."""
    lines = [
        "## Where the fuel saving comes from",
        "",
        f"Mixed autonomy uses {a.fuel_saving_pct:.2f} % less fuel on the mainline after the"
        f" warm-up, with {a.distance_change_pct:+.2f} % vehicle-km and {a.vht_change_pct:+.2f} %"
        f" vehicle-hours. Of that saving, the speed mix alone accounts for"
        f" **{a.speed_mix_pct:+.2f} points** (the mixed-autonomy traffic's distance in each"
        " 1-m/s speed bin, burned at the human-driven fuel per km of that bin; negative: its"
        " speeds would cost more fuel if driven like the humans drive them) and driving"
        f" differently at the same speeds, i.e. with less acceleration, for"
        f" **{a.smoothness_pct:+.2f} points**. Regions: 1 km x 5 min cells, congested below"
        f" {CONGESTED_MS:g} m/s in the human-driven and the mixed-autonomy run.",
        "",
        "| region | share of the saving | g/km human-driven | g/km mixed | veh-h human-driven |"
        " veh-h mixed |",
        "|---|---:|---:|---:|---:|---:|",
    ]
    for name, r in a.regions.iterrows():
        lines.append(
            f"| {name} | {100 * r.share_of_saving:+.1f} % | {r.g_per_km_b:.1f} |"
            f" {r.g_per_km_c:.1f} | {r.hours_b:,.0f} | {r.hours_c:,.0f} |"
        )
    lines += [
        "",
        "| speed [m/s] | "
        + " | ".join(f"{int(s)}-{int(s) + 5}" for s in a.speed_time_share.index)
        + " |",
        "|---|" + "---:|" * len(a.speed_time_share),
    ]
    for col in a.speed_time_share.columns:
        cells = " | ".join(f"{100 * v:.1f} %" for v in a.speed_time_share[col])
        lines.append(f"| {col}: share of vehicle-time | {cells} |")
    return lines


def table_two_lines(scores: PairScores) -> list[str]:
    """The report's Table II section (markdown lines)."""
    lines = [
        "## Human-driven vs mixed autonomy (Table II of the paper)",
        "",
        "Scored on the mainline (ramps excluded) after the warm-up, with the paper's RAV4 fuel"
        f" model ({scores.fuel}). MPG (AVs) and MPG (total) follow the paper: the mean of"
        " per-vehicle MPG; the fleet MPG is total miles over total gallons. Vehicles with less"
        f" than {MIN_DISTANCE_KM:g} km on the mainline in the window are left out. In the"
        " human-driven column, 'MPG (AVs)' is the same vehicles (same ids) driven by humans.",
        "",
        "| metric | human-driven | mixed autonomy | change |",
        "|---|---:|---:|---:|",
    ]
    for metric, human, mixed in scores.table_two():
        digits = 0 if "Vehicles" in metric else 2
        lines.append(f"| {metric} | {_fmt(human, digits)} | {_fmt(mixed, digits)} |"
                     f" {pct_text(mixed, human)} |")  # fmt: skip
    return lines


#: The rows of the report's "Runs" table: ``summary.json`` key -> label.
RUN_ROWS = {
    "inserted": "inserted",
    "arrived": "arrived",
    "avs": "AVs",
    "collisions": "collisions",
    "teleports": "teleports",
    "emergency_braking": "emergency braking",
    "aeb_activations": "AEB activations",
    "aeb_time_s": "AEB braking [AV-s]",
    "lane_changes": "lane changes",
    "cut_ins": "cut-ins into AV gaps",
    "wall_s": "wall time [s]",
}


def runs_lines(scores: PairScores) -> list[str]:
    """The report's "Runs" table and "Metadata" list (markdown lines)."""
    base, ctrl = scores.base.summary, scores.ctrl.summary
    lines = ["## Runs", "", "| | human-driven | mixed autonomy |", "|---|---:|---:|"]
    for key, label in RUN_ROWS.items():
        lines.append(f"| {label} | {base.get(key, '')} | {ctrl.get(key, '')} |")
    sim, energy = scores.scenario.simulation, scores.ctrl.energy
    return [
        *lines,
        "",
        "## Metadata",
        "",
        f"- scenario: `{ctrl['scenario']}` (`{ctrl['scenario_file']}`),"
        f" hash `{ctrl['scenario_hash']}`",
        f"- seed: {ctrl['seed']}; SUMO {ctrl['sumo_version']}; Python {ctrl['python']}",
        f"- horizon {sim.horizon_s:g} s, warm-up {sim.warmup_s:g} s, step {ctrl['step_s']} s;"
        f" AV penetration {ctrl['penetration']:g} (every {ctrl['av_every']}th inserted vehicle)",
        f"- command: `{ctrl['command_line']}`",
        f"- scoring: acceleration from {energy.acceleration_source}, distance from"
        f" {energy.distance_source}, gaps {energy.gap_source}, FCD period"
        f" {energy.fcd_period_s:g} s",
    ]


def write_figures(scores: PairScores, figures: Path) -> list[Path]:
    """Draw the report's figures into ``figures`` (created); their paths, in report order."""
    figures.mkdir(exist_ok=True)
    runs = dict(scores.runs)
    w = float(getattr(controller_params(scores.scenario), "w", WINDOW_LENGTH))
    paths = [
        plot_timespace(runs, scores.scenario.simulation.horizon_s, figures),
        plot_gaps(runs, figures),
        plot_desired_speed(scores.ctrl, w, figures),
        plot_mpg_by_order(runs, figures),
        plot_traffic({kind: runs[kind].traffic for kind in RUN_KINDS}, figures),
        plot_n_curves({kind: runs[kind].traffic for kind in RUN_KINDS}, figures),
    ]
    extra = (write_drives_figure(scores.validation, figures),
             write_waves_figure(scores.validation, figures))  # fmt: skip
    return [*paths, *(p for p in extra if p is not None)]


def report_lines(
    scores: PairScores, figures: list[Path], collisions: Sequence[str] = ()
) -> list[str]:
    """The whole ``report.md`` (markdown lines), its ``figures`` listed at the end.

    ``collisions``: the "Collisions" section's lines (:func:`.collisions.collision_lines`;
    none without a collision), after the runs' table.
    """
    scenario, base, ctrl = scores.scenario, scores.base, scores.ctrl
    lines = [
        f"# i24sim report: {scenario.name}",
        "",
        scenario.description.strip(),
        "",
        *table_two_lines(scores),
        "",
        *smoothness_lines(ctrl, scores.smoothness),
        "",
        *traffic_lines(base.traffic, ctrl.traffic),
        "",
        *time_split_lines(base.traffic, ctrl.traffic),
        "",
        *attribution_lines(scores.attribution),
        "",
        *validation_lines(scores.validation),
        "",
        *runs_lines(scores),
        "",
        *collisions,
        "## Figures",
        "",
    ]
    for path in figures:
        lines += [f"![{path.stem}]({FIGURES_DIR}/{path.name})", "", FIGURES[path.name], ""]
    return lines


def write_report(run_dir: Path, fuel: str = "paper") -> Path:
    """Score a paired run folder and write ``report.md``, its figures and the scores' JSON.

    The scores: :func:`~i24sim.tools.analysis.pair_scores.score_pair`; the JSON:
    ``scores.json`` and ``validation.json``.
    """
    import matplotlib

    matplotlib.use("Agg")
    pair = PairFolder(run_dir)
    scores = score_pair(pair.path, fuel)
    figures = write_figures(scores, pair.file(FIGURES_DIR))
    evidence = {kind: collision_evidence(pair.run(kind)) for kind in RUN_KINDS}
    write_collision_figures(evidence, pair.file(FIGURES_DIR))
    write_validation_json(scores.validation, pair.path)
    report = pair.file(REPORT)
    lines = report_lines(scores, figures, collision_lines(evidence))
    report.write_text("\n".join(lines) + "\n")
    pair.file(SCORES).write_text(json.dumps(scores.to_dict(), indent=1) + "\n")
    return report
