"""A safety layer for any controller: the seed paper's safety filter, eq. (4), on its command.

The two-layer controller caps its command with eq. (4) inside eq. (5)
(:func:`~.law.control_law`). This module puts the same filter on the command of any other
controller, so that controllers can be compared with the same safety layer::

    v_fs = (s - s_min + v_l tau_s + a_l tau_s^2 / 2 - v tau_s / 2) / (h_min + tau_s / 2)
    v_c <- min(v_c, max(0, v_fs))            where the AV has a leader

with the sensed ``s`` [m], ``v`` [m/s], ``v_l`` [m/s] and ``a_l`` [m/s^2] of the
:class:`~.protocol.Observation`, and ``s_min``, ``h_min``, ``tau_s`` of
:class:`~.params.ControllerParams` (Table III unless given). ``v_fs`` itself is
:func:`~.law.safety_speed`, the two-layer controller's function. A controller using the layer
reports ``v_fs`` as its :data:`~.protocol.SAFETY_SPEED` diagnostic (``inf`` without a
leader), so the actuation model never lags the filter's braking, as for the two-layer
controller. The baselines of :mod:`.baselines` take it with ``safety = "eq4"``.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .declare import param
from .law import safety_speed
from .params import ControllerParams
from .protocol import SAFETY_SPEED, Observation

SAFETY_LAYERS: tuple[str, ...] = ("none", "eq4")
"""The safety layers a controller's ``safety`` parameter chooses: none, or eq. (4)'s filter."""


def safety_param() -> Any:
    """The ``safety`` field of a controller's ``Params``: ``"none"`` (default) or ``"eq4"``."""
    return param(
        "none",
        choices=SAFETY_LAYERS,
        doc="safety layer on the command: none (as published) or eq4 (v_c <- min(v_c, max(0,"
        " v_fs)) with the safety speed v_fs of eq. (4))",
        source="seed paper eq. (4), Table III (s_min, h_min, tau_s)",
    )


def eq4_speed(
    s: np.ndarray,
    v: np.ndarray,
    v_l: np.ndarray,
    a_l: np.ndarray,
    params: ControllerParams | None = None,
) -> np.ndarray:
    """Safety speed ``v_fs`` [m/s] of eq. (4) per AV, ``inf`` where the AV has no leader.

    A leader is a finite ``s`` and ``v_l``. A leader whose acceleration is not known (``a_l``
    NaN) counts as not accelerating (``a_l = 0``).

    Args:
        s: sensed gap to the leader [m] (``inf`` without a leader).
        v: AV speed [m/s].
        v_l: sensed leader speed [m/s] (NaN without a leader).
        a_l: estimated leader acceleration [m/s^2] (NaN without a leader).
        params: ``s_min`` [m], ``h_min`` [s], ``tau_s`` [s]; Table III when omitted.

    Returns:
        ``v_fs`` [m/s], negative where the gap is too small (the filter then commands 0).
    """
    s, v, v_l, a_l = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in (s, v, v_l, a_l)))
    leader = np.isfinite(s) & np.isfinite(v_l)
    a_l = np.where(np.isfinite(a_l), a_l, 0.0)
    v_fs = safety_speed(np.where(leader, s, 0.0), v, np.where(leader, v_l, 0.0), a_l, params)
    return np.where(leader, v_fs, np.inf)


def eq4_filter(v_c: np.ndarray, v_fs: np.ndarray) -> np.ndarray:
    """The filtered command ``min(v_c, max(0, v_fs))`` [m/s] (``v_c`` where ``v_fs = inf``).

    Args:
        v_c: the controller's command [m/s].
        v_fs: safety speed of eq. (4) [m/s] (:func:`eq4_speed`).
    """
    return np.minimum(np.asarray(v_c, dtype=float), np.maximum(v_fs, 0.0))


class SafetyLayer:
    """The safety layer a controller applies to its commands: none, or eq. (4)'s filter.

    A controller holds one, passes each step's commands through :meth:`apply`, and merges
    :meth:`diagnostics` into its own.

    Args:
        kind: one of :data:`SAFETY_LAYERS`.
        params: ``s_min``, ``h_min``, ``tau_s`` of eq. (4) (Table III when omitted).

    Raises:
        ValueError: for an unknown ``kind``.
    """

    def __init__(self, kind: str = "none", params: ControllerParams | None = None) -> None:
        if kind not in SAFETY_LAYERS:
            raise ValueError(f"safety = {kind!r} (must be one of {', '.join(SAFETY_LAYERS)})")
        self.kind = kind
        self.params = params
        self._v_fs = np.empty(0)  # [m/s] v_fs of the last step, one per AV

    @property
    def active(self) -> bool:
        """Whether the layer filters the commands (``kind`` is not ``"none"``)."""
        return self.kind != "none"

    @property
    def last_safety_speed(self) -> np.ndarray:
        """``v_fs`` [m/s] of the last :meth:`apply`, per AV (``inf`` without a leader)."""
        return self._v_fs

    def apply(self, obs: Observation, v_c: np.ndarray) -> np.ndarray:
        """The commands [m/s] the AVs of ``obs`` apply: ``v_c`` filtered by the layer.

        Args:
            obs: the step's observation (its sensed ``s``, ``v``, ``v_l``, ``a_l``).
            v_c: the controller's commands [m/s], one per AV of ``obs``.
        """
        if not self.active:
            return v_c
        self._v_fs = eq4_speed(obs.s, obs.v, obs.v_l, obs.a_l, self.params)
        return eq4_filter(v_c, self._v_fs)

    def diagnostics(self) -> dict[str, np.ndarray]:
        """``{SAFETY_SPEED: v_fs}`` of the last step when active, else nothing."""
        return {SAFETY_SPEED: self._v_fs} if self.active else {}
