"""Braking and safety counts of a run, per AV-hour: collisions, AEB activations, hard brakings.

From a finished run folder: ``summary.json`` (SUMO's collisions and emergency brakings, the
AEB's activations and braking time) and ``av_steps.parquet`` (every AV's speed at every step),
which gives the AV-hours driven and the AVs' **hard brakings**: maximal runs of consecutive
steps in which an AV slowed faster than its comfort bound ``av.decel`` (by more than
:data:`HARD_BRAKING_TOLERANCE`), one event per run of steps; those that began on a step SUMO's
own model drove the AV (command -1: on a ramp, or on a lane that does not lead on) are also
counted apart. ``i24sim study safety-stress``
tabulates them for a batch (:mod:`i24sim.tools.report.safety_stress`).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from i24sim.coupling.execution.run_folder import AV_STEPS, RunFolder
from i24sim.tools.analysis.runs import scenario_of

#: Deceleration above ``av.decel`` [m/s^2] that counts as harder (rounding of the speed steps).
HARD_BRAKING_TOLERANCE = 0.01


@dataclass(frozen=True)
class BrakingCounts:
    """One run's counts.

    Attributes:
        av_hours: time the AVs drove [h].
        collisions: SUMO's collisions.
        aeb_activations: times an AV's AEB engaged.
        aeb_time_s: AV time braked by the AEB [s].
        hard_brakings: AV braking events harder than ``av.decel``.
        hard_brakings_sumo: those of them that began while SUMO's model drove the AV.
        emergency_braking: SUMO's count of brakings beyond a vehicle type's ``decel`` (all
            vehicles, humans included).
    """

    av_hours: float
    collisions: int
    aeb_activations: int
    aeb_time_s: float
    hard_brakings: int
    hard_brakings_sumo: int
    emergency_braking: int

    def per_av_hour(self, count: float) -> float:
        """``count`` per AV-hour (NaN without AV time)."""
        return count / self.av_hours if self.av_hours > 0 else float("nan")

    def to_dict(self) -> dict:
        """The counts and the rates per AV-hour (``*_per_av_h``)."""
        rates = {f"{k}_per_av_h": self.per_av_hour(getattr(self, k))
                 for k in ("collisions", "aeb_activations", "hard_brakings")}  # fmt: skip
        return {**asdict(self), **rates}


def hard_brakings(
    time: np.ndarray,
    ids: np.ndarray,
    v: np.ndarray,
    decel: float,
    dt: float,
    sumo_driven: np.ndarray | None = None,
) -> tuple[int, int]:
    """Braking events harder than ``decel`` [m/s^2] in per-step AV speeds (see the module doc).

    Returns ``(events, of them begun on a SUMO-driven step)``.

    Args:
        time: observed time of each row [s].
        ids: AV id of each row.
        v: speed [m/s].
        decel: the comfort bound [m/s^2].
        dt: step [s].
        sumo_driven: per row, whether SUMO's model drove the AV that step (None: never).
    """
    order = np.lexsort((time, ids))
    time, ids, v = time[order], ids[order], v[order]
    same = (ids[1:] == ids[:-1]) & np.isclose(time[1:] - time[:-1], dt)
    hard = same & ((v[:-1] - v[1:]) / dt > decel + HARD_BRAKING_TOLERANCE)
    onsets = hard & ~np.concatenate([[False], hard[:-1]])
    by_sumo = 0 if sumo_driven is None else int((onsets & sumo_driven[order][:-1]).sum())
    return int(onsets.sum()), by_sumo


def braking_counts(folder: Path | RunFolder) -> BrakingCounts:
    """The counts of one finished run folder (a run without AVs has no AV time)."""
    run = folder if isinstance(folder, RunFolder) else RunFolder(Path(folder))
    summary = run.summary()
    scenario = scenario_of(run)
    dt = scenario.simulation.step_s
    hours, hard, by_sumo = 0.0, 0, 0
    if run.has(AV_STEPS):
        steps = run.table(AV_STEPS)
        hours = len(steps) * dt / 3600.0
        ids = steps["id"].astype(str).to_numpy()
        hard, by_sumo = hard_brakings(
            steps["time"].to_numpy(float), ids, steps["v"].to_numpy(float), scenario.av.decel,
            dt, steps["command"].to_numpy(float) < 0.0,
        )  # fmt: skip
    return BrakingCounts(
        av_hours=hours,
        collisions=int(summary.get("collisions", 0)),
        aeb_activations=int(summary.get("aeb_activations", 0)),
        aeb_time_s=float(summary.get("aeb_time_s", 0.0)),
        hard_brakings=hard,
        hard_brakings_sumo=by_sumo,
        emergency_braking=int(summary.get("emergency_braking", 0)),
    )
