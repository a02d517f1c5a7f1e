"""An independent one-lane platoon in numpy: the paper's human-driven experiment without SUMO.

It exists to find where two simulators of the same experiment differ. The platoon is the SUMO
platoon of a scenario (``paper_platoon.toml``: IDM followers of Table I with
``sqrt(dt) N(0, sigma)`` acceleration noise), started from the same layout (leader series,
initial gaps and speed), the leader replaying its series by Euler steps as the SUMO replay
does, and three things can be switched one at a time:

* ``update``: ``"euler"`` (``v' = v + a dt``, ``x += v' dt``: SUMO's default) or
  ``"ballistic"`` (``x += v dt + a dt^2 / 2``: the CIRCLES one-lane simulator's humans);
* ``failsafe``: the CIRCLES simulator's humans also pass their noisy IDM acceleration through
  its failsafe (the largest speed from which braking at 3 m/s^2 stops 2.5 m behind a leader
  that brakes as hard, :func:`controller.circles_rl.failsafe_speed`) and clip it to
  [-3, 1.5] m/s^2 (the facts of ``nathanlct/trajectory-training-icra``, ``trajectory/env``;
  the code here is our own).

All followers are updated from the previous step's state (synchronous, as SUMO and that
simulator, which steps the platoon back to front). Scores use the project's scorer
(:func:`.score.score_fcd`), so the one-lane numbers compare with Table II's.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from i24sim.controller.circles_rl import (
    ACCEL_MAX,
    ACCEL_MIN,
    FAILSAFE_DECEL,
    FAILSAFE_MARGIN,
    apply_failsafe,
    failsafe_speed,
)
from i24sim.coupling.sumo.platoon import layout_for
from i24sim.scenarios.schema import Scenario

from .runs import ReportError, scenario_of
from .score import score_fcd

__all__ = ["VARIANTS", "OneLane", "cross_check", "simulate"]

@dataclass(frozen=True)
class OneLane:
    """One variant of the one-lane platoon.

    Attributes:
        update: ``"euler"`` or ``"ballistic"`` position update.
        failsafe: the CIRCLES failsafe and acceleration clip on every human.
    """

    update: str = "euler"
    failsafe: bool = False

    def __post_init__(self) -> None:
        if self.update not in ("euler", "ballistic"):
            raise ValueError(f"one-lane update = {self.update!r} (must be euler or ballistic)")


#: The variants of the cross-check, SUMO's model first, one factor at a time, then both.
VARIANTS: dict[str, OneLane] = {
    "euler (SUMO's)": OneLane(),
    "ballistic": OneLane(update="ballistic"),
    "euler + failsafe": OneLane(failsafe=True),
    "ballistic + failsafe (CIRCLES)": OneLane(update="ballistic", failsafe=True),
}


def simulate(scenario: Scenario, variant: OneLane, seed: int | None = None) -> np.ndarray:
    """Speeds [m/s] of the followers of a platoon scenario, one row per step.

    The start is the SUMO platoon's own (:func:`coupling.sumo.platoon.layout_for`: the
    scenario's leader series, initial gaps and speeds), the drivers are its ``[drivers]``.

    Args:
        scenario: a platoon scenario (e.g. the one a ``paper-table`` run ran).
        variant: the update and failsafe to use.
        seed: noise seed (default: the scenario's).

    Returns:
        ``(steps, followers)`` speeds [m/s], front to back; row 0 is the start.
    """
    layout = layout_for(scenario)
    d, dt, v0 = scenario.drivers, layout.dt, scenario.platoon.speed_limit_ms
    v_leader = layout.leader_v[: int(round(layout.horizon_s / dt)) + 1]
    sigma = float(dict(d.noise_params).get("sigma", 0.0)) if d.noise == "acceleration" else 0.0
    rng = np.random.default_rng(scenario.seed if seed is None else seed)
    root_ab = 2.0 * np.sqrt(d.accel * d.decel)

    def idm(v: np.ndarray, v_l: np.ndarray, s: np.ndarray) -> np.ndarray:
        s_star = d.min_gap + np.maximum(0.0, v * d.tau + v * (v - v_l) / root_ab)
        return d.accel * (1.0 - (v / v0) ** d.delta - (s_star / np.maximum(s, 1e-3)) ** 2)

    x_l = float(layout.depart_pos[0])  # fronts [m]
    x = np.asarray(layout.depart_pos[1:], dtype=float).copy()
    v = np.full(len(x), float(layout.depart_speed))
    speeds = np.empty((len(v_leader), len(x)))
    speeds[0] = v
    for k in range(1, len(v_leader)):
        lead_x = np.concatenate(([x_l], x[:-1]))
        lead_v = np.concatenate(([v_leader[k - 1]], v[:-1]))
        s = lead_x - x - d.length
        a = idm(v, lead_v, s) + np.sqrt(dt) * rng.normal(0.0, sigma, len(x))
        if variant.failsafe:
            # the CIRCLES vehicles' failsafe and clip, the same for humans as for the RL AV
            v_safe = failsafe_speed(s, lead_v, dt, FAILSAFE_DECEL, FAILSAFE_MARGIN)
            a, _ = apply_failsafe(a, v, v_safe, dt, ACCEL_MIN, ACCEL_MAX)
            a = np.clip(a, ACCEL_MIN, ACCEL_MAX)
        v_new = np.maximum(v + a * dt, 0.0)
        if variant.update == "ballistic":
            x = x + np.maximum(0.5 * (v + v_new) * dt, 0.0)
        else:
            x = x + v_new * dt
        x_l += float(v_leader[k]) * dt
        v = v_new
        speeds[k] = v
    return speeds


def _fcd(speeds: np.ndarray, dt: float) -> pd.DataFrame:
    """The speeds as an FCD frame the scorer reads (type ``human``, odometer by Euler)."""
    steps, n = speeds.shape
    odometer = np.cumsum(np.vstack([np.zeros((1, n)), speeds[1:] * dt]), axis=0)
    return pd.DataFrame({
        "time": np.repeat(np.arange(steps) * dt, n),
        "id": np.tile([f"f{i + 1:03d}" for i in range(n)], steps),
        "type": "human",
        "speed": speeds.ravel(),
        "odometer": odometer.ravel(),
    })  # fmt: skip


def _mpg(fcd: str | Path | pd.DataFrame, fuel: str) -> float:
    """Mean per-vehicle MPG of the humans (Table II's "MPG (total)" of a human-driven run)."""
    return float(score_fcd(fcd, fuel=fuel, types="human", gaps=False).groups["all"].mpg_mean)


def cross_check(
    paper_table: Path, variants: dict[str, OneLane] | None = None, fuel: str = "paper"
) -> pd.DataFrame:
    """The one-lane platoon behind every drive of a ``paper-table`` folder, beside SUMO's.

    Args:
        paper_table: a folder written by ``i24sim paper-table`` (its ``paper_table.json``
            names the drives, the scenario and each human-driven run).
        variants: name -> variant (default :data:`VARIANTS`).
        fuel: fuel model name.

    Raises:
        ReportError: the folder has no ``paper_table.json``.

    Returns:
        One row per drive: ``drive``, ``congestion``, ``sumo`` (MPG of the SUMO human-driven
        run's humans) and per variant its MPG and ``<name> [%]`` against SUMO.
    """
    path = Path(paper_table) / "paper_table.json"
    if not path.is_file():
        raise ReportError(f"{path}: not found (give a folder written by i24sim paper-table)")
    rows = []
    for drive in json.loads(path.read_text())["trajectories"]:
        run = Path(drive["baseline_run"])
        scenario = scenario_of(run)  # what SUMO ran, overrides included
        sumo = _mpg(run / "fcd.parquet", fuel)
        row: dict[str, object] = {"drive": drive["name"], "congestion": drive["congestion"],
                                  "sumo": sumo}  # fmt: skip
        for name, variant in (variants or VARIANTS).items():
            speeds = simulate(scenario, variant)
            mpg = _mpg(_fcd(speeds, scenario.simulation.step_s), fuel)
            row[name] = mpg
            row[f"{name} [%]"] = 100.0 * (mpg / sumo - 1.0)
        rows.append(row)
    return pd.DataFrame(rows)
