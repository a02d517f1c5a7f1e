"""Automatic emergency braking (AEB, ``av.aeb``): the AV's own last line of defence.

The controller and its safety filter (eq. 4) brake within the comfort bound ``av.decel``, as a
production adaptive cruise control does (ISO 15622 bounds ACC braking at about 3.5 m/s^2). A
separate AEB function takes over only when braking at that bound can no longer avoid the leader.
Its threat measure is the **required deceleration** (the deceleration needed to avoid contact,
Brännström, Coelingh & Sjöberg 2010, "Model-based threat assessment for avoiding arbitrary
vehicle collisions", IEEE T-ITS 11(3); the "deceleration rate to avoid a crash", DRAC, of the
surrogate-safety literature): with the leader braking at its sensed deceleration until it stops,
the least constant deceleration of the AV that keeps at least ``av.aeb_margin_m`` between them
(:func:`required_decel`; kinematic stopping distances of both vehicles).

Per AV and step that the loop drives (not SUMO's own model: AVs off the mainline or on a lane
that does not lead on, which SUMO's car following keeps safe), from the *sensed* gap, leader
speed and leader acceleration (the sensing model's noise, delay and ``a_l`` estimate apply, as
they would to a real AEB's radar):

* **engage** when the required deceleration exceeds ``av.decel`` (what the ACC may use);
* while engaged, brake at ``min(av.emergency_decel, max(av.decel, a_req))``: at least the
  comfort bound, at most the physical limit; the speed sent to SUMO is the lower of this and the
  ACC's command (the AEB never brakes less than the controller asks);
* **release** once the conflict is gone: the AV no longer closes on its leader (``v <= v_l``),
  the leader is gone, or the required deceleration has fallen to zero.

Each engagement is an *activation*, recorded with the state that triggered it
(:data:`EVENT_COLUMNS`, ``run_folder.AEB``); ``summary.json`` counts activations and the time
spent braking (``aeb_activations``, ``aeb_time_s``).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from i24sim.coupling.av.slots import SlotArrays
from i24sim.scenarios.schema import AV

#: Columns of the activation record: time [s] (observed state), the AV and its leader, the sensed
#: gap [m], the AV's speed, the sensed leader speed [m/s] and acceleration [m/s^2], and the
#: required deceleration that triggered it [m/s^2].
EVENT_COLUMNS = ("time", "av", "leader", "gap", "v", "v_l", "a_l", "a_req")
_FMAX = np.finfo(float).max


def required_decel(
    s: np.ndarray, v: np.ndarray, v_l: np.ndarray, a_l: np.ndarray, margin: float
) -> np.ndarray:
    """Least constant deceleration [m/s^2] of the follower that keeps ``margin`` to its leader.

    Both vehicles brake at constant rates until they stop: the follower at the returned ``a``,
    the leader at ``b = max(0, -a_l)`` (a leader that is not braking keeps its speed). With
    ``d = s - margin`` and ``w = v - v_l``:

    * the leader keeps its speed (``b = 0``): ``a = w^2 / (2 d)`` if closing (``w > 0``), else 0;
    * the leader stops first: both stopping distances, ``a = v^2 / (2 (d + v_l^2 / (2 b)))``;
    * the closest approach comes while the leader still moves (at ``t* = 2 d / w <= v_l / b``):
      ``a = b + w^2 / (2 d)``.

    The answer is the largest of the cases that apply. ``d <= 0`` (already inside the margin)
    gives ``inf`` when the follower moves; no leader (``s = inf``) or NaN inputs give 0.

    Args:
        s: bumper-to-bumper gap [m].
        v: follower speed [m/s].
        v_l: leader speed [m/s].
        a_l: leader acceleration [m/s^2] (negative = braking).
        margin: gap to keep [m].
    """
    s, v, v_l, a_l = (np.asarray(x, dtype=float) for x in (s, v, v_l, a_l))
    d = s - margin
    # = max(-nan_to_num(a_l, nan=0), 0) (NaN -> 0, +-inf -> +-max float), without its overhead
    a_l = np.clip(np.where(np.isnan(a_l), 0.0, a_l), -_FMAX, _FMAX)
    b = np.maximum(-a_l, 0.0)
    w = v - v_l
    with np.errstate(divide="ignore", invalid="ignore"):
        moving = np.where(w > 0.0, b + w * w / (2.0 * d), 0.0)  # closest approach, leader moving
        t_star = np.where(w > 0.0, 2.0 * d / w, np.inf)
        moving = np.where((b == 0.0) | (t_star <= v_l / b), moving, 0.0)
        stopped = np.where(b > 0.0, v * v / (2.0 * (d + v_l * v_l / (2.0 * b))), 0.0)
    a = np.maximum(moving, stopped)
    a = np.where(d <= 0.0, np.where(v > 0.0, np.inf, 0.0), a)
    return np.where(np.isfinite(s) & np.isfinite(v_l) & np.isfinite(v), a, 0.0)


class EmergencyBrake:
    """The AEB of every AV (see the module doc): engages, brakes, releases, records.

    Args:
        decel: the comfort bound the controller brakes within [m/s^2] (``av.decel``).
        emergency_decel: the largest deceleration it applies [m/s^2] (``av.emergency_decel``).
        margin: gap to keep to the leader [m] (``av.aeb_margin_m``).
        dt: step [s].
    """

    def __init__(self, decel: float, emergency_decel: float, margin: float, dt: float) -> None:
        self.decel = decel
        self.emergency_decel = emergency_decel
        self.margin = margin
        self.dt = dt
        self._slots = SlotArrays({"active": ((), bool, False)})  # engaged, per AV slot
        self.events: list[tuple] = []
        self.active_steps = 0  # AV-steps braked by the AEB
        self.peak_decel = 0.0  # [m/s^2] largest deceleration the AEB asked for
        self.last_active = np.zeros(0, dtype=bool)  # per AV of the last call: it braked

    @classmethod
    def from_scenario(cls, av: AV, dt: float) -> EmergencyBrake | None:
        """The AEB of a scenario's ``[av]`` table, or None with ``av.aeb = "off"``."""
        if av.aeb == "off":
            return None
        return cls(av.decel, av.emergency_decel, av.aeb_margin_m, dt)

    def apply(
        self,
        t: float,
        state,
        sensed: tuple,
        v_cmd: np.ndarray,
        sumo_driven: np.ndarray | None = None,
    ) -> np.ndarray:
        """The speeds [m/s] to send: ``v_cmd``, lowered where the AEB brakes.

        Args:
            t: time of the observed state [s].
            state: the fleet's observed state (``ids``, ``slots``, ``v``).
            sensed: ``(s, v_l, a_l, leaders)`` as the AVs' sensors measured them.
            v_cmd: the actuated ACC commands [m/s].
            sumo_driven: per AV, whether SUMO's own model drives it this step (off the mainline,
                or on a lane that does not lead on: command -1); the AEB leaves those alone.
        """
        s, v_l, a_l, leaders = sensed
        slots, v = state.slots, state.v
        self._slots.fit(slots)
        engaged = self._slots.arrays["active"]
        was = engaged[slots]
        # a_req <= v^2 / (2 d) (stopping within d never reaches a leader that does not reverse):
        # only AVs that could need more than decel, or are braking already, are evaluated
        d = s - self.margin
        with np.errstate(invalid="ignore"):
            maybe = was | (v * v > 2.0 * self.decel * d)
        a_req = np.zeros(len(v))
        if maybe.any():
            k = np.flatnonzero(maybe)
            a_req[k] = required_decel(s[k], v[k], v_l[k], a_l[k], self.margin)
        conflict = np.isfinite(s) & (v > v_l) & (a_req > 0.0)
        active = (a_req > self.decel) | (was & conflict)
        if sumo_driven is not None:
            active &= ~sumo_driven
        engaged[slots] = active
        self.last_active = active
        if not active.any():
            return v_cmd
        for k in np.flatnonzero(active & ~was):
            self.events.append((t, state.ids[k], leaders[k], float(s[k]), float(v[k]),
                                float(v_l[k]), float(a_l[k]), float(a_req[k])))  # fmt: skip
        brake = np.minimum(self.emergency_decel, np.maximum(self.decel, a_req))
        self.active_steps += int(active.sum())
        self.peak_decel = max(self.peak_decel, float(brake[active].max()))
        return np.where(active, np.minimum(v_cmd, np.maximum(v - brake * self.dt, 0.0)), v_cmd)

    def table(self) -> pd.DataFrame:
        """Every activation (:data:`EVENT_COLUMNS`), in time order."""
        return pd.DataFrame(self.events, columns=list(EVENT_COLUMNS))

    def summary(self) -> dict:
        """``aeb_activations``, ``aeb_time_s`` [s of AV time] and ``aeb_peak_decel`` [m/s^2]."""
        return {
            "aeb_activations": len(self.events),
            "aeb_time_s": round(self.active_steps * self.dt, 3),
            "aeb_peak_decel": round(self.peak_decel, 3),
        }
