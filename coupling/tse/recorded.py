"""A TSE feed that replays a finished run's recorded estimates (``tse.feed = "run"``: open loop).

The AVs of an open-loop run get the TSE another run published (typically the human-driven
baseline of the same traffic), not the one their own traffic produces: ``tse.run`` names that
run's folder and the feed reads its ``tse.parquet``
(:data:`~i24sim.coupling.execution.run_folder.TSE`). Each recorded snapshot is published at its
recorded ``time_published`` with its recorded speeds (missing stays missing), exactly as the
recording run published it to its own AVs: that run's delay, bias, noise and dropout are in the
record already, so none is applied again (the scenario's ``tse.delay_s``, ``bias_ms``,
``noise_std_ms`` and ``dropout`` must be 0, :mod:`i24sim.scenarios.checks`), and the feed reads
no detector. The record must describe this run's segments (same network and
``tse.segment_length_m``) and be measured every ``tse.period_s`` (the planner dates a snapshot's
interval by it). After the last recorded snapshot the AVs keep the last one. ``{seed}`` in
``tse.run`` is replaced by the scenario's seed, so a sweep over seeds replays each seed's own
run. The run's own ``tse.parquet`` is the replayed snapshots (equal to the record up to its
horizon).
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from i24sim.coupling.execution import run_folder
from i24sim.coupling.execution.paths import resolve_path
from i24sim.coupling.tse.feed import TSE_COLUMNS, Snapshot, SnapshotRecorder
from i24sim.scenarios.schema import Scenario, ScenarioError

#: [m] recorded segment bounds must equal this run's to this
SEGMENT_MATCH_M = 1e-6
#: [s] the record's measurement interval must equal ``tse.period_s`` to this
PERIOD_MATCH_S = 1e-6


@dataclass(frozen=True)
class RecordedTSE:
    """The snapshots of one run's ``tse.parquet``, in publication order.

    Attributes:
        published: publication times [s].
        measured: ends of the measured intervals [s].
        speeds: speeds [m/s], shape ``(len(published), len(x_start))``, NaN = missing.
        x_start: segment starts [m].
        x_end: segment ends [m].
    """

    published: np.ndarray
    measured: np.ndarray
    speeds: np.ndarray
    x_start: np.ndarray
    x_end: np.ndarray


def recorded_tse_file(scenario: Scenario) -> Path:
    """The ``tse.parquet`` that ``tse.run`` names (relative to the scenario file, ``{seed}``).

    Raises:
        ScenarioError: no such folder, or no ``tse.parquet`` in it (one line naming the key).
    """
    value = scenario.tse.run
    folder = resolve_path(scenario, value.replace("{seed}", str(scenario.seed)))
    where = f"{scenario.source or 'scenario'}: tse.run = {value}"
    if not folder.is_dir():
        raise ScenarioError(f"{where}: folder not found ({folder})")
    path = run_folder.RunFolder(folder).file(run_folder.TSE)
    if not path.exists():
        pair = [k for k in run_folder.RUN_KINDS if (folder / k / run_folder.TSE).exists()]
        hint = f"; a pair folder: name its run, e.g. {folder / pair[0]}" if pair else ""
        raise ScenarioError(f"{where}: no {run_folder.TSE} in {folder} (a finished run{hint})")
    return path


def _snapshots(frame: pd.DataFrame, where: str) -> RecordedTSE:
    """The record's rows as one array per quantity (every snapshot covers every segment)."""
    frame = frame.sort_values(["time_published", "time_measured", "segment"], kind="stable")
    n_seg = int(frame["segment"].max()) + 1
    n_snap = len(frame) // n_seg
    times = frame[["time_published", "time_measured"]].to_numpy(float)
    segment = frame["segment"].to_numpy()
    whole = len(frame) == n_snap * n_seg and (segment == np.tile(np.arange(n_seg), n_snap)).all()
    if not whole or not (times.reshape(n_snap, n_seg, 2) == times[::n_seg, None, :]).all():
        raise ScenarioError(f"{where}: a snapshot does not cover segments 0-{n_seg - 1} once each")
    first = frame.iloc[:n_seg]
    return RecordedTSE(
        times[::n_seg, 0],
        times[::n_seg, 1],
        frame["speed"].to_numpy(float).reshape(n_snap, n_seg),
        first["x_start"].to_numpy(float),
        first["x_end"].to_numpy(float),
    )


def load_recorded_tse(
    scenario: Scenario, segments: tuple[np.ndarray, np.ndarray] | None
) -> RecordedTSE:
    """The snapshots ``tse.run`` recorded, checked against this run's TSE.

    Args:
        scenario: the open-loop scenario.
        segments: this run's TSE segments ``(x_start, x_end)`` [m]; ``None``: not checked.

    Raises:
        ScenarioError: a missing folder or file, a table that is not a TSE record, other
            segments, another measurement interval (one line naming the key).
    """
    path = recorded_tse_file(scenario)
    where = f"{scenario.source or 'scenario'}: tse.run = {scenario.tse.run}"
    try:
        frame = pd.read_parquet(path)
    except (OSError, ValueError) as exc:
        raise ScenarioError(f"{where}: {path} is not readable ({exc.__class__.__name__})") from None
    missing = [c for c in TSE_COLUMNS if c not in frame.columns]
    if missing or frame.empty:
        what = f"no column {missing[0]}" if missing else "no snapshot"
        raise ScenarioError(f"{where}: {path} is not a TSE record ({what})")
    rec = _snapshots(frame, where)
    if segments is not None:
        x_start, x_end = (np.asarray(a, float) for a in segments)
        same = rec.x_start.shape == x_start.shape and np.allclose(
            np.r_[rec.x_start, rec.x_end], np.r_[x_start, x_end], rtol=0, atol=SEGMENT_MATCH_M
        )
        if not same:
            raise ScenarioError(
                f"{where}: its {len(rec.x_start)} segments (x = {rec.x_start[0]:.0f}-"
                f"{rec.x_end[-1]:.0f} m) are not this run's {len(x_start)} (x = "
                f"{x_start[0]:.0f}-{x_end[-1]:.0f} m; the record must come from the same network"
                " and tse.segment_length_m)"
            )
    steps = np.unique(np.diff(np.unique(rec.measured)))
    period = scenario.tse.period_s
    if steps.size and np.abs(steps - period).max() > PERIOD_MATCH_S:
        raise ScenarioError(
            f"{scenario.source or 'scenario'}: tse.period_s = {period:g} (the record tse.run ="
            f" {scenario.tse.run} was measured every {steps[0]:g} s; they must agree)"
        )
    return rec


class RecordedTSEFeed(SnapshotRecorder):
    """A :class:`~.feed.TSESource` publishing a :class:`RecordedTSE` at its recorded times.

    Like :class:`~.feed.TSEFeed`, every snapshot due by ``t`` is recorded and the newest is
    returned; no detector is read and no realism knob is applied.
    """

    def __init__(self, record: RecordedTSE) -> None:
        super().__init__(record.x_start, record.x_end)
        self.x_center = 0.5 * (record.x_start + record.x_end)
        self._pending = deque(
            Snapshot(float(p), float(m), row.copy())
            for p, m, row in zip(record.published, record.measured, record.speeds, strict=True)
        )

    def due(self, t: float) -> bool:
        """Never: the feed reads no detector."""
        return False

    def measure(self, t: float, det_speed: np.ndarray, det_occupancy: np.ndarray) -> None:
        """Not used (the speeds come from the record)."""
