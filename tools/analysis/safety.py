"""Safety metrics of a standard test run: collision, impact speed, minimum gap and TTC, braking.

Input is the harness's trace (:data:`i24sim.coupling.safety.harness.TRACE`, one row per step
and vehicle). Per step, the VUT's leader is the nearest vehicle in its lane whose front is
ahead of the VUT's front; the gap is bumper to bumper (leader front minus its length minus the
VUT's front) [m], so it is negative while the two overlap.

Metrics, over the run up to and including the first step of contact (``gap <= 0``; SUMO lets
the vehicles pass through each other after a collision, which says nothing more):

* ``collision``: a step of contact exists; ``impact_speed``: the VUT's speed minus the
  leader's at that step [m/s] (NaN without a collision);
* ``min_gap``: the smallest gap, not below 0 [m] (inf without a leader);
* ``min_ttc``: the smallest time to collision ``gap / (v - v_l)`` over the steps where the
  VUT closes in (``v > v_l``) with a positive gap [s] (inf if it never closes in);
* ``peak_decel``: the VUT's largest deceleration between two steps, ``-(dv / dt)``
  [m/s^2] (0 if it never slows down).
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pandas as pd

from i24sim.coupling.execution import run_folder
from i24sim.coupling.safety.harness import CASE_FILE, TRACE, VUT_ID

METRICS = ("collision", "impact_speed", "min_gap", "min_ttc", "peak_decel")
"""The metrics of one run, in report order."""


def encounter_metrics(
    t: np.ndarray, gap: np.ndarray, v: np.ndarray, v_l: np.ndarray
) -> dict[str, float | bool]:
    """The metrics (module doc) from per-step arrays.

    Args:
        t: time [s], increasing.
        gap: bumper-to-bumper gap to the leader [m] (NaN without one).
        v: the VUT's speed [m/s].
        v_l: the leader's speed [m/s] (NaN without one).
    """
    t, gap, v, v_l = (np.asarray(a, float) for a in (t, gap, v, v_l))
    contact = np.flatnonzero(gap <= 0.0)
    end = int(contact[0]) + 1 if len(contact) else len(t)
    t, gap, v, v_l = t[:end], gap[:end], v[:end], v_l[:end]
    closing = v - v_l
    with np.errstate(divide="ignore", invalid="ignore"):
        ttc = np.where((closing > 0) & (gap > 0), gap / closing, np.inf)
    seen = gap[np.isfinite(gap)]
    decel = -np.diff(v) / np.diff(t) if len(t) > 1 else np.zeros(0)
    return {
        "collision": bool(len(contact)),
        "impact_speed": float(closing[-1]) if len(contact) else math.nan,
        "min_gap": float(max(0.0, seen.min())) if len(seen) else math.inf,
        "min_ttc": float(ttc.min()) if len(ttc) else math.inf,
        "peak_decel": float(max(0.0, decel.max())) if len(decel) else 0.0,
    }


def leader_view(trace: pd.DataFrame, length: float) -> pd.DataFrame:
    """Per step of the VUT: ``time``, ``v``, ``leader``, ``gap`` [m], ``v_l`` [m/s].

    Args:
        trace: the harness's trace (``time``, ``id``, ``lane``, ``pos``, ``speed``).
        length: vehicle length [m] (every target's).
    """
    ego = trace[trace.id == VUT_ID][["time", "lane", "pos", "speed"]]
    others = trace[trace.id != VUT_ID]
    pair = ego.merge(others, on=["time", "lane"], suffixes=("", "_l"))
    pair = pair[pair.pos_l > pair.pos]
    pair = pair.assign(gap=pair.pos_l - length - pair.pos)
    nearest = pair.sort_values(["time", "gap"]).drop_duplicates("time")
    out = ego.merge(nearest[["time", "id", "gap", "speed_l"]], on="time", how="left")
    out = out.rename(columns={"speed": "v", "id": "leader", "speed_l": "v_l"})
    return out[["time", "v", "leader", "gap", "v_l"]].sort_values("time", ignore_index=True)


def run_metrics(folder: Path, length: float = 5.0) -> dict:
    """One run folder's row: case, protocol, what happens, driver, metrics, AEB, SUMO's collisions.

    ``aeb_activations`` and ``aeb_time_s`` (AV-seconds braked by the AEB) come from the run's
    summary (0 for the human reference, which has none).

    Args:
        folder: a run folder of the harness (with the trace and ``safety_case.json``).
        length: vehicle length [m] (the harness's scenario: ``drivers.length``).
    """
    folder = Path(folder)
    meta = json.loads((folder / CASE_FILE).read_text())
    summary = json.loads((folder / run_folder.SUMMARY).read_text())
    view = leader_view(pd.read_parquet(folder / TRACE), length)
    metrics = encounter_metrics(view.time, view.gap, view.v, view.v_l)
    return {
        "case": meta["case"],
        "protocol": meta["protocol"],
        "what": meta["what"],
        "driver": meta["driver"],
        **metrics,
        "aeb_activations": int(summary.get("aeb_activations", 0)),
        "aeb_time_s": float(summary.get("aeb_time_s", 0.0)),
        "sumo_collisions": int(summary["collisions"]),
    }
