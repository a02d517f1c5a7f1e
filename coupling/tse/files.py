"""A TSE feed read from files instead of detectors (``tse.feed = "files"``).

For users with real traffic state estimates, such as the CIRCLES datasets that synchronise
INRIX segment speeds with a leader trajectory (the paper's section III-B). Two files:

* ``tse.segments_file``: the segment positions [m], strictly increasing: a JSON list of
  numbers, or a CSV with a column ``x`` (or ``x_m``). With ``tse.segment_positions =
  "points"`` (default) they are the points ``x_i`` of the controller's speed profile; with
  ``"starts"`` (INRIX) they are segment starts: segment ``i`` spans ``[s_i, s_{i+1}]``, the
  last one (which has no end in the data) is as long as the one before it, and the controller
  gets the centres;
* ``tse.speeds_file``: a CSV whose first column is the time [s] the row becomes valid and
  whose other columns are the speeds of the segments, in the order of the positions
  (``tse.speed_unit``: m/s, km/h or mph; empty or negative = missing, any other text is an
  error; spaces after the commas are allowed). Times are seconds from the start of the run
  (which is the leader's first sample), negative = valid from the start; epoch times (above
  1e8 s) are shifted so the first row is at 0. A row holds until the next one.

Optional ``tse.confidence_file`` / ``tse.cvalue_file``: INRIX's quality scores in the layout
of the speeds file (same header, same times). Speeds whose confidence is below
``tse.min_confidence`` (default 0: keep every value) are missing; so are speeds without a
confidence value when the threshold is above 0.

With ``tse.x_origin = "leader"`` the positions are measured from the platoon leader's start
(as in the CIRCLES data) and shifted onto the road; with ``"road"`` they are the road's (or
the network's mainline) coordinate. A row is published at its time plus ``tse.delay_s``, and
the feed applies ``tse.bias_ms``, ``tse.noise_std_ms`` and ``tse.dropout`` like the detector
feed. ``tse.parquet`` gets each segment's ``x_start`` / ``x_end`` (equal, the point, with
``"points"``) and, when given, its ``confidence`` and ``cvalue``.

A drive folder in the CIRCLES layout holds ``trajectory.csv`` and, for drives with INRIX data,
``segments.json`` (starts), ``speed.csv`` (m/s), ``confidence.csv`` and ``cvalue.csv``;
:func:`inrix_overrides` turns it into the scenario keys of this feed.
"""

from __future__ import annotations

import json
from collections import deque
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from i24sim.coupling.execution.paths import resolve_path
from i24sim.coupling.sumo.run_files import RunFiles
from i24sim.coupling.tse.feed import Snapshot, SnapshotRecorder, TSEFeed, TSESource, apply_realism
from i24sim.coupling.tse.recorded import RecordedTSEFeed, load_recorded_tse
from i24sim.scenarios.schema import TSE, Scenario, ScenarioError

#: Factors to m/s of the accepted speed units.
SPEED_UNITS = {"m/s": 1.0, "km/h": 1.0 / 3.6, "mph": 0.44704}
EPOCH_THRESHOLD_S = 1e8  # [s] times above this are epoch seconds (1973 onwards)
"""Time values above this are taken as Unix epoch seconds and made relative."""
TIME_MATCH_S = 1e-6  # [s] quality files' times must equal the speeds' times to this
"""Tolerance on the row times of a confidence / cvalue file against the speeds file."""

#: File names of a CIRCLES drive folder with INRIX data.
INRIX_SEGMENTS = "segments.json"
INRIX_SPEEDS = "speed.csv"
INRIX_CONFIDENCE = "confidence.csv"
INRIX_CVALUE = "cvalue.csv"
#: The leader trajectory of a drive folder.
DRIVE_TRAJECTORY = "trajectory.csv"
#: The files :func:`write_tse_files` writes (segment positions, speeds per row in m/s).
WRITTEN_SEGMENTS = "segments.json"
WRITTEN_SPEEDS = "speeds.csv"


@dataclass(frozen=True)
class TSETable:
    """Segment speeds over time read from files.

    Attributes:
        x: positions given to the controller [m] (segment centres with ``"starts"``),
            strictly increasing.
        times: time each row becomes valid [s] from the start of the run, increasing.
        speeds: speeds [m/s], shape ``(len(times), len(x))``, NaN = missing.
        x_start: segment starts [m] (``None``: the points ``x``).
        x_end: segment ends [m] (``None``: the points ``x``).
        confidence: confidence per row and segment (``None``: no file; NaN = empty cell).
        cvalue: INRIX cvalue per row and segment (``None``: no file).
    """

    x: np.ndarray
    times: np.ndarray
    speeds: np.ndarray
    x_start: np.ndarray | None = None
    x_end: np.ndarray | None = None
    confidence: np.ndarray | None = None
    cvalue: np.ndarray | None = None


@dataclass(frozen=True)
class _Rows:
    """A CSV of rows: raw times [s], values per segment, header names (stripped)."""

    times: np.ndarray
    values: np.ndarray
    header: tuple[str, ...]


def read_segments(path: Path) -> np.ndarray:
    """Segment positions [m] from a JSON list or a CSV column ``x`` / ``x_m``."""
    if not path.exists():
        raise ScenarioError(f"{path}: TSE segments file not found")
    if path.suffix.lower() == ".json":
        try:
            values = json.loads(path.read_text())
        except json.JSONDecodeError as exc:
            raise ScenarioError(f"{path}: invalid JSON ({exc.msg})") from None
        except UnicodeDecodeError:
            raise ScenarioError(f"{path}: not a text file (expected a JSON list)") from None
        if isinstance(values, dict):
            values = values.get("segments", values.get("x"))
        if not isinstance(values, list) or not all(
            isinstance(v, int | float) and not isinstance(v, bool) for v in values
        ):
            raise ScenarioError(f"{path}: must be a JSON list of segment positions [m]")
        x = np.array(values, float)
    else:
        try:
            frame = pd.read_csv(path, skipinitialspace=True)
        except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError):
            raise ScenarioError(f"{path}: not a readable CSV of segment positions") from None
        column = next((c for c in ("x", "x_m") if c in frame.columns), None)
        if column is None:
            raise ScenarioError(
                f"{path}: missing column x (segment positions [m]; found: "
                f"{', '.join(map(str, frame.columns[:8]))})"
            )
        x = pd.to_numeric(frame[column], errors="coerce").to_numpy(float)
    if x.size == 0 or not np.all(np.isfinite(x)):
        raise ScenarioError(f"{path}: segment positions must be finite numbers (found none or NaN)")
    if np.any(np.diff(x) <= 0):
        i = int(np.flatnonzero(np.diff(x) <= 0)[0]) + 1
        raise ScenarioError(f"{path}: segment positions must increase (position {i}: {x[i]:g})")
    return x


def segments_from_starts(starts: np.ndarray, where: Path | str) -> tuple[np.ndarray, np.ndarray]:
    """``(x_start, x_end)`` [m] of segments given by their starts (increasing).

    Segment ``i`` ends where ``i + 1`` starts; the last one, whose end the data do not give,
    is as long as the one before it.

    Raises:
        ScenarioError: fewer than two starts (the length of a single segment is unknown).
    """
    starts = np.asarray(starts, float)
    if starts.size < 2:
        raise ScenarioError(
            f"{where}: {starts.size} segment start(s) (tse.segment_positions = starts needs at "
            "least 2: a segment ends where the next one starts)"
        )
    ends = np.append(starts[1:], starts[-1] + (starts[-1] - starts[-2]))
    return starts, ends


def _read_rows(path: Path, n_segments: int, what: str) -> _Rows:
    """Parse a CSV of a time column and ``n_segments`` value columns (one-line errors)."""
    if not path.exists():
        raise ScenarioError(f"{path}: TSE {what} file not found")
    try:
        frame = pd.read_csv(path, skipinitialspace=True, dtype=str)
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError):
        raise ScenarioError(f"{path}: not a readable CSV of segment {what}") from None
    if frame.shape[1] != n_segments + 1 or len(frame) == 0:
        raise ScenarioError(
            f"{path}: {frame.shape[1]} columns x {len(frame)} rows (must be a time column and "
            f"{n_segments} {what} columns, one per segment position, and at least one row)"
        )
    times = pd.to_numeric(frame.iloc[:, 0], errors="coerce").to_numpy(float)
    if not np.all(np.isfinite(times)):
        i = int(np.flatnonzero(~np.isfinite(times))[0])
        raise ScenarioError(f"{path}: time at data row {i + 1} is not a number")
    if np.any(np.diff(times) <= 0):
        i = int(np.flatnonzero(np.diff(times) <= 0)[0]) + 1
        raise ScenarioError(f"{path}: time does not increase at data row {i + 1}")
    cells = frame.iloc[:, 1:]
    values = cells.apply(pd.to_numeric, errors="coerce").to_numpy(float)
    bad = np.argwhere(np.isnan(values) & cells.notna().to_numpy())
    if bad.size:
        i, j = (int(v) for v in bad[0])
        raise ScenarioError(
            f"{path}: {what} at data row {i + 1}, column {str(frame.columns[j + 1]).strip()!r} "
            f"is not a number ({cells.iat[i, j]!r}; leave the cell empty for a missing value)"
        )
    header = tuple(str(c).strip() for c in frame.columns)
    return _Rows(times, values, header)


def _relative(times: np.ndarray) -> np.ndarray:
    """Epoch times (above :data:`EPOCH_THRESHOLD_S`) shifted so the first row is at 0 [s]."""
    return times - times[0] if times[0] > EPOCH_THRESHOLD_S else times


def read_speeds(path: Path, n_segments: int, unit: str) -> tuple[np.ndarray, np.ndarray]:
    """Times [s] and speeds [m/s] of a speeds CSV with ``n_segments`` speed columns."""
    rows = _read_rows(path, n_segments, "speed")
    speeds = np.where(rows.values >= 0, rows.values * SPEED_UNITS[unit], np.nan)
    return _relative(rows.times), speeds


def read_quality(path: Path, speeds_path: Path, n_segments: int, what: str) -> np.ndarray:
    """Values of a confidence / cvalue CSV laid out like the speeds file (same header, times).

    Returns:
        The values, shape ``(rows, n_segments)``, NaN = empty cell.

    Raises:
        ScenarioError: a malformed file, a layout that differs from ``speeds_path``'s, a
            negative value.
    """
    ref = _read_rows(speeds_path, n_segments, "speed")
    rows = _read_rows(path, n_segments, what)
    name = speeds_path.name
    if len(rows.times) != len(ref.times):
        raise ScenarioError(
            f"{path}: {len(rows.times)} rows, {name} has {len(ref.times)} (the layout must be "
            "the same)"
        )
    if rows.header != ref.header:
        j = next(k for k, (a, b) in enumerate(zip(rows.header, ref.header, strict=True)) if a != b)
        raise ScenarioError(
            f"{path}: column {j + 1} is {rows.header[j]!r}, {name} has {ref.header[j]!r} (the "
            "layout must be the same)"
        )
    off = np.flatnonzero(np.abs(rows.times - ref.times) > TIME_MATCH_S)
    if off.size:
        i = int(off[0])
        raise ScenarioError(
            f"{path}: time {rows.times[i]:g} at data row {i + 1}, {name} has {ref.times[i]:g} "
            "(the layout must be the same)"
        )
    negative = np.argwhere(rows.values < 0)
    if negative.size:
        i, j = (int(v) for v in negative[0])
        raise ScenarioError(
            f"{path}: {what} {rows.values[i, j]:g} at data row {i + 1}, column "
            f"{rows.header[j + 1]!r} (must be >= 0)"
        )
    return rows.values


def load_tse_files(scenario: Scenario, x_offset: float) -> TSETable:
    """The TSE table of a scenario's ``tse.segments_file`` / ``tse.speeds_file`` (and quality).

    Args:
        scenario: the scenario (paths relative to its file).
        x_offset: added to the positions [m] (the leader's start for ``x_origin = leader``).

    Raises:
        ScenarioError: a missing, malformed or inconsistent file (one line naming it).
    """
    k = scenario.tse
    seg_path = resolve_path(scenario, k.segments_file)
    x = read_segments(seg_path)
    if k.segment_positions == "starts":
        x_start, x_end = segments_from_starts(x, seg_path)
        points = 0.5 * (x_start + x_end)
    else:
        x_start = x_end = points = x
    speeds_path = resolve_path(scenario, k.speeds_file)
    times, speeds = read_speeds(speeds_path, len(x), k.speed_unit)
    quality = {}
    for key, what in (("confidence_file", "confidence"), ("cvalue_file", "cvalue")):
        if getattr(k, key):
            quality[what] = read_quality(resolve_path(scenario, getattr(k, key)), speeds_path,
                                         len(x), what)  # fmt: skip
    confidence = quality.get("confidence")
    if k.min_confidence > 0:
        if confidence is None:
            raise ScenarioError(
                f"{scenario.source or 'scenario'}: tse.min_confidence = {k.min_confidence:g} "
                "needs tse.confidence_file"
            )
        with np.errstate(invalid="ignore"):
            speeds = np.where(confidence >= k.min_confidence, speeds, np.nan)
    return TSETable(
        points + x_offset,
        times,
        speeds,
        x_start + x_offset,
        x_end + x_offset,
        confidence,
        quality.get("cvalue"),
    )


def inrix_overrides(folder: Path) -> dict[str, str] | None:
    """Scenario keys that feed a drive folder's own INRIX TSE, or ``None`` if it has none.

    A drive has INRIX data when it holds ``segments.json`` (segment starts [m] from the drive's
    first position) and ``speed.csv`` (m/s); ``confidence.csv`` and ``cvalue.csv`` are used
    when present. The files' contents are checked when the scenario is validated.

    Raises:
        ScenarioError: one of the two files without the other, or quality files without both.
    """
    folder = Path(folder)
    seg, spd = folder / INRIX_SEGMENTS, folder / INRIX_SPEEDS
    conf, cval = folder / INRIX_CONFIDENCE, folder / INRIX_CVALUE
    if not seg.exists() and not spd.exists():
        extra = [p for p in (conf, cval) if p.exists()]
        if extra:
            raise ScenarioError(
                f"{extra[0]}: INRIX quality file without {INRIX_SEGMENTS} and {INRIX_SPEEDS}"
            )
        return None
    for have, lack in ((seg, spd), (spd, seg)):
        if not lack.exists():
            raise ScenarioError(f"{folder}: {have.name} without {lack.name} (INRIX needs both)")
    return {
        "tse.feed": "files",
        "tse.segments_file": str(seg.resolve()),
        "tse.speeds_file": str(spd.resolve()),
        "tse.x_origin": "leader",
        "tse.segment_positions": "starts",
        "tse.speed_unit": "m/s",
        "tse.confidence_file": str(conf.resolve()) if conf.exists() else "",
        "tse.cvalue_file": str(cval.resolve()) if cval.exists() else "",
    }


def tse_source(scenario: Scenario, leader_speeds: Path | None = None) -> str:
    """What a scenario's TSE really is: ``detectors``, ``inrix``, ``leader``, ``files``, ``run``.

    ``inrix``: the file feed on a drive folder's ``segments.json`` (as starts) and
    ``speed.csv``; ``leader``: the file feed on ``leader_speeds`` (the static leader TSE that
    ``paper-table --tse leader`` writes); ``files``: any other file feed.
    """
    k = scenario.tse
    if k.feed == "run":
        return "run"
    if k.feed != "files":
        return "detectors"
    seg, spd = resolve_path(scenario, k.segments_file), resolve_path(scenario, k.speeds_file)
    if leader_speeds is not None and spd.resolve() == Path(leader_speeds).resolve():
        return "leader"
    inrix = (seg.name, spd.name) == (INRIX_SEGMENTS, INRIX_SPEEDS) and seg.parent == spd.parent
    return "inrix" if inrix and k.segment_positions == "starts" else "files"


class FileTSEFeed(SnapshotRecorder):
    """A :class:`~.tse.TSESource` serving the rows of a :class:`TSETable` (no detectors)."""

    def __init__(self, table: TSETable, knobs: TSE, seed: int) -> None:
        extra = tuple(c for c in ("confidence", "cvalue") if getattr(table, c) is not None)
        super().__init__(
            table.x if table.x_start is None else table.x_start,
            table.x if table.x_end is None else table.x_end,
            extra,
        )
        self.data = table
        self.knobs = knobs
        self.rng = np.random.default_rng(seed)
        self.x_center = table.x
        self._pending = deque(
            (Snapshot(float(t) + knobs.delay_s, float(t), row), i)
            for i, (t, row) in enumerate(zip(table.times, table.speeds, strict=True))
        )

    def due(self, t: float) -> bool:
        """Never: there are no detectors to read."""
        return False

    def measure(self, t: float, det_speed: np.ndarray, det_occupancy: np.ndarray) -> None:
        """Not used (the speeds come from the file)."""

    def publish_due(self, t: float) -> Snapshot | None:
        """The newest row that became valid by ``t`` [s], with bias, noise and dropout."""
        newest = None
        while self._pending and self._pending[0][0].published_at <= t + 1e-6:
            newest = self._pending.popleft()
        if newest is None:
            return None
        newest, row = newest
        speed = apply_realism(newest.speed.copy(), self.knobs, self.rng)
        snap = Snapshot(newest.published_at, newest.measured_at, speed)
        self.record(snap, **{name: getattr(self.data, name)[row] for name in self.extra_columns})
        return snap


#: Offset of the TSE feed's random stream from the scenario seed.
TSE_SEED_OFFSET = 7919


def make_tse_feed(scenario: Scenario, files: RunFiles) -> TSESource:
    """The TSE feed of a run: detectors (``tse.feed = detectors``), files, or a recorded run."""
    seed = scenario.seed + TSE_SEED_OFFSET
    if scenario.tse.feed == "run":
        segments = (files.layout.x_start, files.layout.x_end)
        return RecordedTSEFeed(load_recorded_tse(scenario, segments))
    if scenario.tse.feed == "files":
        layout = files.platoon
        leader_relative = layout is not None and scenario.tse.x_origin == "leader"
        offset = layout.leader_start if leader_relative else 0.0
        return FileTSEFeed(load_tse_files(scenario, offset), scenario.tse, seed)
    return TSEFeed(files.layout, scenario.tse, seed)


# ---- a TSE built from the leader's own trajectory ------------------------------------------------


def leader_tse(
    t: np.ndarray, v: np.ndarray, segment_length_m: float
) -> tuple[np.ndarray, np.ndarray]:
    """Segment centres [m] from the leader's start, and the leader's mean speed on each [m/s].

    The road the leader drives is cut into segments of ``segment_length_m`` from its start;
    each gets the leader's space-mean speed there (segment length over the time the leader
    took to cross it). A static stand-in for INRIX speeds synchronised with the leader (the
    paper's TSE): it tells the AVs where the leader met congestion, not when.

    Args:
        t: leader time [s].
        v: leader speed [m/s].
        segment_length_m: segment length [m].
    """
    x = np.concatenate([[0.0], np.cumsum(v[1:] * np.diff(t))])  # SUMO's Euler positions
    n = int(np.floor(x[-1] / segment_length_m))
    if n < 1:
        raise ValueError(f"the leader drives {x[-1]:.0f} m, less than one segment")
    bounds = np.arange(n + 1) * segment_length_m
    moving = np.concatenate([[True], np.diff(x) > 0])  # x must increase for interpolation
    crossing = np.interp(bounds, x[moving], t[moving])
    return 0.5 * (bounds[:-1] + bounds[1:]), segment_length_m / np.diff(crossing)


def write_tse_files(folder: Path, x: np.ndarray, times: np.ndarray, speeds: np.ndarray):
    """Write ``segments.json`` and ``speeds.csv`` (m/s) in the format :func:`load_tse_files` reads.

    Args:
        folder: output folder.
        x: segment positions [m].
        times: row times [s].
        speeds: speeds [m/s], shape ``(len(times), len(x))``.

    Returns:
        ``(segments_path, speeds_path)``.
    """
    folder.mkdir(parents=True, exist_ok=True)
    segments = folder / WRITTEN_SEGMENTS
    segments.write_text(json.dumps([round(float(v), 3) for v in x]) + "\n")
    table = pd.DataFrame(np.asarray(speeds, float), columns=[f"seg{i}" for i in range(len(x))])
    table.insert(0, "time", np.asarray(times, float))
    path = folder / WRITTEN_SPEEDS
    table.to_csv(path, index=False, float_format="%.4f")
    return segments, path
