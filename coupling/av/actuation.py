"""How an AV executes the law's speed command (``av.actuation``): the vehicle's own dynamics.

The paper's lower layer is a "vehicle controller" that executes target speeds: in the field,
the stock adaptive cruise control (ACC) of the car. A real vehicle never reaches a commanded
speed in one 0.1-s step; the CACC/ACC literature models its low-level speed tracking as a
first-order lag (Rajamani 2012, *Vehicle Dynamics and Control*, 2nd ed., ch. 5: lower-level
controller lag, tau ~ 0.5 s). :class:`Actuator` applies, per AV and step:

* ``"instant"``: the command is the next speed (``setSpeed(v_c)``; what the loop did before
  this model existed);
* ``"first_order"``: ``tau dv/dt = v_c - v``, discretised exactly over the step (zero-order
  hold): ``v_next = v + alpha (v_c - v)``, ``alpha = 1 - exp(-dt / tau)``; with
  ``av.jerk_limit = J > 0`` the step's acceleration may change by at most ``J dt`` from the
  AV's last realised acceleration.

**Safety is never lagged.** The lag shapes comfort tracking only: the speed sent to SUMO is
``min(v_track, max(0, v_fs))`` with ``v_fs`` the safety filter of eq. (4) as the law evaluated
it. Wherever the safety filter sets the command (``v_c = v_fs``), the lagged model sends at
most the ``instant`` model's speed, so braking demanded by eq. (4) is never slower. AVs handed
back to SUMO's own model (command ``-1``: off the mainline, or on a lane that does not lead on)
brake with SUMO's safe speed exactly as before.
"""

from __future__ import annotations

import math

import numpy as np

from i24sim.coupling.av.slots import SlotArrays
from i24sim.coupling.sumo.vehicle_types import brakes_itself
from i24sim.scenarios.schema import AV


class Actuator:
    """Speed commands as the vehicle executes them (see the module doc).

    Args:
        mode: ``"instant"`` or ``"first_order"``.
        lag_s: time constant ``tau`` [s] of ``first_order``.
        jerk_limit: bound on the change of acceleration [m/s^3] (0 = none).
        dt: simulation step [s].
        braking: ``(decel, safety_decel)`` [m/s^2] when the AV bounds its braking itself
            (:func:`~i24sim.coupling.sumo.vehicle_types.brakes_itself`: an AEB, or
            ``av.safety_braking = "emergency"``): comfort tracking at ``decel``, the safety
            filter's braking down to ``safety_decel`` (``emergency_decel`` with
            ``"emergency"``, else ``decel``; the AEB brakes beyond it after this model);
            ``None``: SUMO bounds every command at the AV type's ``decel`` (speed mode 30).
    """

    def __init__(
        self,
        mode: str,
        lag_s: float,
        jerk_limit: float,
        dt: float,
        braking: tuple[float, float] | None = None,
    ) -> None:
        if mode not in ("instant", "first_order"):
            raise ValueError(f"actuation = {mode!r} (must be instant or first_order)")
        self.mode = mode
        self.braking = braking
        self.dt = dt
        self.alpha = 1.0 - math.exp(-dt / lag_s)
        self.jerk_limit = jerk_limit
        # per AV slot: the speed one step earlier [m/s] and the step of that speed
        self._memory = SlotArrays({"v_prev": ((), float, np.nan), "step_prev": ((), np.int64, -2)})
        self._step = 0

    @classmethod
    def from_scenario(cls, av: AV, dt: float) -> Actuator:
        """The actuator of a scenario's ``[av]`` table."""
        braking = None
        if brakes_itself(av):
            safety = av.emergency_decel if av.safety_braking == "emergency" else av.decel
            braking = (av.decel, safety)
        return cls(av.actuation, av.actuation_lag_s, av.jerk_limit, dt, braking)

    @property
    def needs_safety_speed(self) -> bool:
        """Whether :meth:`apply` uses the safety speed (the plain instant model does not)."""
        return self.mode != "instant" or self.braking is not None

    def apply(
        self, slots: np.ndarray, v: np.ndarray, v_c: np.ndarray, v_fs: np.ndarray | None
    ) -> np.ndarray:
        """The speed [m/s] to send to SUMO for the next step, per AV.

        Args:
            slots: permanent AV slots (``FleetState.slots``).
            v: current speeds [m/s].
            v_c: the law's commands [m/s].
            v_fs: the law's safety speeds of eq. (4) [m/s] (``inf`` without leader).
        """
        if self.mode == "instant" and self.braking is None:
            return v_c
        self._step += 1
        track = v_c if self.mode == "instant" else v + self.alpha * (v_c - v)
        if self.jerk_limit and len(slots):
            self._memory.fit(slots)
            v_prev, step_prev = self._memory.arrays["v_prev"], self._memory.arrays["step_prev"]
            fresh = step_prev[slots] == self._step - 1
            a_prev = np.where(fresh, (v - v_prev[slots]) / self.dt, np.nan)
            a = (track - v) / self.dt
            band = self.jerk_limit * self.dt
            limited = np.clip(a, a_prev - band, a_prev + band)
            track = np.where(fresh, v + limited * self.dt, track)
            v_prev[slots] = v
            step_prev[slots] = self._step
        safe = np.inf if v_fs is None else np.maximum(v_fs, 0.0)
        if self.braking is None:
            return np.maximum(np.minimum(track, safe), 0.0)
        decel, emergency = self.braking
        track = np.maximum(track, v - decel * self.dt)  # comfort braking bound
        return np.maximum(np.minimum(track, safe), np.maximum(v - emergency * self.dt, 0.0))
