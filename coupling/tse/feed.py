"""Synthetic, INRIX-like traffic state estimates (TSE) from SUMO lane-area detectors.

Every lane piece of every 0.5-mile segment carries one lane-area (E2) detector whose interval is
the TSE period (60 s, the paper's INRIX granularity). An E2 detector reports, per interval, the
mean speed of the vehicles on it averaged over vehicle-time (``sum v dt / sum dt``), which is
Edie's space-mean speed of that piece, and its mean occupancy, which is proportional to the
vehicle-time spent on it (all vehicles are 5 m long). The segment's space-mean speed is the
occupancy-weighted mean of its pieces::

    v_seg = sum_d (occ_d L_d v_d) / sum_d (occ_d L_d)

i.e. total distance travelled over total time spent in the segment, all lanes together. SUMO
does the per-step bookkeeping in C++; Python reads two numbers per detector once a minute.

The published snapshot then passes through the realism knobs of ``[tse]``: a publication delay,
a bias, Gaussian noise and a per-segment dropout probability. Every published snapshot is
recorded for ``tse.parquet``.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass
from typing import Protocol

import numpy as np
import pandas as pd

from i24sim.coupling.sumo.detectors import SegmentLayout
from i24sim.scenarios.schema import TSE


@dataclass(frozen=True)
class Snapshot:
    """One published TSE snapshot.

    Attributes:
        published_at: simulation time it became available [s].
        measured_at: end of the interval it describes [s].
        speed: segment space-mean speeds [m/s], NaN where missing.
    """

    published_at: float
    measured_at: float
    speed: np.ndarray


TSE_COLUMNS = ("time_published", "time_measured", "segment", "x_start", "x_end", "speed",
               "missing")  # fmt: skip


def apply_realism(speed: np.ndarray, knobs: TSE, rng: np.random.Generator) -> np.ndarray:
    """The ``[tse]`` realism knobs on one snapshot's speeds [m/s]: bias, noise, dropout.

    ``max(0, v + bias + N(0, noise_std))``, then each segment missing (NaN) with probability
    ``dropout``; the random draws happen only for knobs that are on (so runs without them keep
    their random stream).
    """
    if knobs.bias_ms or knobs.noise_std_ms:
        noise = rng.normal(0.0, knobs.noise_std_ms, speed.shape) if knobs.noise_std_ms else 0.0
        speed = np.maximum(speed + knobs.bias_ms + noise, 0.0)
    if knobs.dropout:
        speed = np.where(rng.random(speed.shape) < knobs.dropout, np.nan, speed)
    return speed


class TSESource(Protocol):
    """What the loop needs of a TSE feed (detectors, files, or one of your own).

    Each step the loop calls :meth:`due`; when it is true it reads every detector's last
    interval and calls :meth:`measure`; then :meth:`publish_due` returns a snapshot when a new
    one became available, which the controller receives with :attr:`x_center`. After the run
    :meth:`table` is written as ``tse.parquet`` and ``len(records)`` counts the snapshots.
    """

    x_center: np.ndarray
    records: list[pd.DataFrame]

    def due(self, t: float) -> bool:
        """Whether a detector interval ends at time ``t`` [s]."""

    def measure(self, t: float, det_speed: np.ndarray, det_occupancy: np.ndarray) -> None:
        """Take the detectors' interval ending at ``t`` [s] (speeds [m/s], occupancy [%])."""

    def publish_due(self, t: float) -> Snapshot | None:
        """The newest snapshot that became available by ``t`` [s], if one did."""

    def table(self) -> pd.DataFrame:
        """Every published snapshot, one row per (snapshot, segment)."""


class SnapshotRecorder:
    """The record of published snapshots every feed keeps (``tse.parquet``).

    Args:
        x_start: segment starts [m].
        x_end: segment ends [m].
        extra_columns: per-segment columns beyond :data:`TSE_COLUMNS` the feed records.
    """

    def __init__(
        self, x_start: np.ndarray, x_end: np.ndarray, extra_columns: tuple[str, ...] = ()
    ) -> None:
        self.x_start = x_start
        self.x_end = x_end
        self.extra_columns = extra_columns
        self.records: list[pd.DataFrame] = []
        self.current: Snapshot | None = None
        self._pending: deque[Snapshot] = deque()  # queued, by publication time

    def publish_due(self, t: float) -> Snapshot | None:
        """The newest queued snapshot published by ``t`` [s], if one was (each one recorded)."""
        newest = None
        while self._pending and self._pending[0].published_at <= t + 1e-6:
            newest = self._pending.popleft()
            self.record(newest)
        return newest

    def record(self, snap: Snapshot, **extra: np.ndarray) -> None:
        """Keep one published snapshot (and make it the current one)."""
        self.current = snap
        self.records.append(
            pd.DataFrame(
                {
                    "time_published": snap.published_at,
                    "time_measured": snap.measured_at,
                    "segment": np.arange(len(self.x_start)),
                    "x_start": self.x_start,
                    "x_end": self.x_end,
                    "speed": snap.speed,
                    "missing": np.isnan(snap.speed),
                    **extra,
                }
            )
        )

    def table(self) -> pd.DataFrame:
        """Every published snapshot, one row per (snapshot, segment)."""
        if not self.records:
            return pd.DataFrame(columns=[*TSE_COLUMNS, *self.extra_columns])
        return pd.concat(self.records, ignore_index=True)


class TSEFeed(SnapshotRecorder):
    """Turns interval measurements into published snapshots (delay, bias, noise, dropout)."""

    def __init__(self, layout: SegmentLayout, knobs: TSE, seed: int) -> None:
        super().__init__(layout.x_start, layout.x_end)
        self.layout = layout
        self.knobs = knobs
        self.rng = np.random.default_rng(seed)
        self.next_measure = knobs.period_s

    @property
    def x_center(self) -> np.ndarray:
        """Positions of the published speeds [m] (segment centres)."""
        return self.layout.x_center

    def due(self, t: float) -> bool:
        """Whether an interval ends at time ``t`` [s] (call after each step)."""
        return t >= self.next_measure - 1e-6

    def measure(self, t: float, det_speed: np.ndarray, det_occupancy: np.ndarray) -> None:
        """Take the interval ending at ``t`` [s] and queue it for publication."""
        self.next_measure += self.knobs.period_s
        speed = apply_realism(self.layout.segment_speeds(det_speed, det_occupancy), self.knobs,
                              self.rng)  # fmt: skip
        self._pending.append(Snapshot(t + self.knobs.delay_s, t, speed))
