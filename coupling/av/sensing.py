"""How the leader's gap, speed and acceleration reach the control law (``[av]`` sensing keys).

SUMO knows every vehicle's exact state; a real AV measures its leader with a radar: the gap and
the relative speed directly, with noise and some latency, and the leader's acceleration not at
all (an ACC estimates it from the relative-speed history). :class:`LeaderSensor` turns the
fleet's exact observation into what the law sees:

1. **Radar noise** (``av.radar_gap_std_m``, ``av.radar_speed_std_ms``): white Gaussian noise on
   the gap and on the relative speed (so on the leader speed: the ego speed is the AV's own
   wheel speed), drawn per AV and step; the sensed gap stays >= 0.
2. **Sensing delay** (``av.sensing_delay_s``, rounded to whole steps): the law sees the
   measurement (gap, leader speed, SUMO's leader acceleration, leader id) of ``d`` steps ago;
   an AV seen for fewer steps gets its oldest measurement.
3. **Leader acceleration** (``av.leader_accel``), from the sensed leader-speed history over
   ``W = av.leader_accel_window_s``, restarted when the (sensed) leader changes or is lost:

   * ``"instant"``: SUMO's own value (exact, including the human noise of the last step);
   * ``"difference"``: ``(v_l(t) - v_l(t - W)) / W`` (over the samples there are after a
     restart; 0 with one sample);
   * ``"authors"``: ``min(0, slope)``, the least-squares slope of the sensed leader speed over
     the newest ``round(W / dt) + 1`` samples, as the authors' code (which fits it to its
     filtered leader speed inside the controller; see ``controller.deviations``).

With ``instant`` and no noise or delay the observation passes through unchanged (bit for bit).
"""

from __future__ import annotations

import numpy as np

from i24sim.controller import slope_weights
from i24sim.coupling.av.fleet import FleetState
from i24sim.coupling.av.slots import SlotArrays
from i24sim.scenarios.schema import AV

#: Offset of the radar-noise random stream from the scenario seed.
SENSING_SEED_OFFSET = 104729


class LeaderSensor:
    """The leader measurements of every AV as the law sees them (see the module doc).

    Args:
        mode: ``"instant"``, ``"difference"`` or ``"authors"`` (``av.leader_accel``).
        window_s: ``W`` [s] of the acceleration estimate.
        gap_std_m: radar gap noise (standard deviation) [m].
        speed_std_ms: radar relative-speed noise (standard deviation) [m/s].
        delay_s: sensing delay [s] (rounded to whole steps).
        dt: simulation step [s].
        seed: seed of the noise stream.
    """

    def __init__(
        self,
        mode: str,
        window_s: float,
        gap_std_m: float,
        speed_std_ms: float,
        delay_s: float,
        dt: float,
        seed: int,
    ) -> None:
        if mode not in ("instant", "difference", "authors"):
            raise ValueError(f"leader_accel = {mode!r} (must be instant, difference or authors)")
        self.mode = mode
        self.dt = dt
        self.gap_std = gap_std_m
        self.speed_std = speed_std_ms
        self.delay = int(round(delay_s / dt))
        self.window = max(1, int(round(window_s / dt)))  # [steps]
        self.passthrough = mode == "instant" and not (gap_std_m or speed_std_ms or self.delay)
        self.rng = np.random.default_rng(seed)
        self._codes: dict[str, int] = {"": 0}
        self._names: list[str] = [""]
        self._step = -1
        depth = self.delay + 1
        size = self.window + 1
        self._slots = SlotArrays(
            {
                "seen": ((), np.int64, 0),  # measurements since the AV appeared
                "s": ((depth,), float, np.inf),
                "v_l": ((depth,), float, np.nan),
                "a_l": ((depth,), float, np.nan),
                "leader": ((depth,), np.int64, 0),
                "last_leader": ((), np.int64, -1),
                "count": ((), np.int64, 0),  # samples in the leader-speed history
            }
        )
        # leader-speed history, time-major (column = AV slot): every sample is written twice,
        # rows c and c + size, so the newest-first window is one slice (see _window)
        self._hist = np.zeros((2 * size, self._slots.capacity))
        self._weights = slope_weights(size, dt) if mode == "authors" else None

    @classmethod
    def from_scenario(cls, av: AV, dt: float, seed: int) -> LeaderSensor:
        """The sensor of a scenario's ``[av]`` table."""
        return cls(
            av.leader_accel,
            av.leader_accel_window_s,
            av.radar_gap_std_m,
            av.radar_speed_std_ms,
            av.sensing_delay_s,
            dt,
            seed + SENSING_SEED_OFFSET,
        )

    def _code(self, leader: str) -> int:
        code = self._codes.get(leader)
        if code is None:
            code = self._codes[leader] = len(self._names)
            self._names.append(leader)
        return code

    def _window(self, slots: np.ndarray, sample: np.ndarray) -> np.ndarray:
        """Add this step's leader-speed samples [m/s]; the window, shape ``(n, window + 1)``.

        Column ``j`` of the result is the sample ``j`` steps old. The newest sample goes to row
        ``c = -step mod size`` and to row ``c + size``, so rows ``c .. c + size - 1`` are the
        window, newest first. The result is the transpose of a ``(size, n)`` C-ordered take,
        the memory layout the authors' slope (``einsum``) was always given: its sums stay
        bit-identical.
        """
        size = self.window + 1
        if self._hist.shape[1] < self._slots.capacity:  # the slot arrays grew
            grown = np.zeros((2 * size, self._slots.capacity))
            grown[:, : self._hist.shape[1]] = self._hist
            self._hist = grown
        row = -self._step % size
        self._hist[row, slots] = self._hist[row + size, slots] = sample
        return self._hist[row : row + size].take(slots, axis=1).T

    def sense(self, obs: FleetState) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[str]]:
        """Sensed ``(s [m], v_l [m/s], a_l [m/s^2], leader ids)`` of one step's observation."""
        if self.passthrough:
            return obs.s, obs.v_l, obs.a_l, obs.leaders
        self._step += 1
        slots = obs.slots
        if len(slots):
            self._slots.grow(int(slots.max()) + 1)
        arr = self._slots.arrays
        n = len(slots)
        s, v_l = obs.s, obs.v_l
        if self.gap_std:
            s = np.maximum(s + self.rng.normal(0.0, self.gap_std, n), 0.0)
        if self.speed_std:
            v_l = v_l + self.rng.normal(0.0, self.speed_std, n)
        a_l = obs.a_l
        sensed_ids = obs.leaders
        if self.mode == "instant" and not self.delay:
            return s, v_l, a_l, sensed_ids
        codes = self._codes
        leaders = np.fromiter(
            (codes[lid] if lid in codes else self._code(lid) for lid in obs.leaders), np.int64, n
        )
        if self.delay:  # measurement buffers (depth d + 1), one column per step modulo d + 1
            depth = self.delay + 1
            col = self._step % depth
            arr["s"][slots, col] = s
            arr["v_l"][slots, col] = v_l
            arr["a_l"][slots, col] = a_l
            arr["leader"][slots, col] = leaders
            seen = arr["seen"][slots] + 1
            arr["seen"][slots] = seen
            back = (self._step - np.minimum(self.delay, seen - 1)) % depth
            s = arr["s"][slots, back]
            v_l = arr["v_l"][slots, back]
            a_l = arr["a_l"][slots, back]
            leaders = arr["leader"][slots, back]
            names = self._names
            sensed_ids = [names[c] for c in leaders.tolist()]
        if self.mode == "instant":
            return s, v_l, a_l, sensed_ids

        # leader-speed history (window + 1 samples), restarted on a new or lost leader
        has = np.isfinite(v_l) & (s != np.inf)
        size = self.window + 1
        restart = leaders != arr["last_leader"][slots]
        arr["last_leader"][slots] = leaders
        count = np.where(restart, 1, np.minimum(arr["count"][slots] + 1, size))
        count = np.where(has, count, 0)
        arr["count"][slots] = count
        newest_first = self._window(slots, np.where(has, v_l, 0.0))
        if self.mode == "difference":
            age = np.maximum(count - 1, 0)
            oldest = newest_first[np.arange(n), age]
            with np.errstate(invalid="ignore", divide="ignore"):
                est = np.where(age > 0, (newest_first[:, 0] - oldest) / (age * self.dt), 0.0)
        else:
            est = np.minimum(0.0, np.einsum("ij,ij->i", self._weights[count], newest_first))
        return s, v_l, np.where(has, est, np.nan), sensed_ids
