"""The CIRCLES consortium's RL cruise controller (PPO, 3 inputs) as a plug-in controller.

M. Lichtle et al., "Deploying Traffic Smoothing Cruise Controllers Learned from Trajectory
Data", ICRA 2022: a policy trained with PPO (stable-baselines3) on I-24 trajectories replayed
in a one-lane simulator (nathanlct/trajectory-training-icra), published as a checkpoint in
clear-reasoning/CLEAR. The project does not ship the checkpoint: ``controller.params.checkpoint``
names one (an SB3 zip, read without PyTorch by :mod:`.sb3`).

Per AV and step, with the sensed values of the :class:`~.protocol.Observation`:

1. observation ``[v / 40, v_l / 40, s / 100]`` (speeds [m/s], bumper-to-bumper gap [m]: the
   training's normalisation, ``TrajectoryEnv.get_base_state``);
2. the policy's deterministic action, the mean of its Gaussian, clipped to the action space
   ``[a_min, a_max] = [-3, 1.5]`` m/s^2;
3. with ``failsafe = "on"``, the training's failsafe (``RLVehicle.set_accel``,
   :func:`failsafe_speed`): where ``v + a dt > v_safe``, ``a = clip((v_safe - v) / dt, -b,
   a_max)``, with ``v_safe`` the largest speed from which braking at ``b`` in steps of ``dt``
   stops within ``s + D(v_l) - 2.5 m``;
4. the command speed ``v_c = clip(v + a dt, 0, v_max)``: the speed the training's vehicle
   update (``v = max(v + a dt, 0)``) reaches after the step. With ``av.actuation = "instant"``
   the coupling executes exactly that; with ``"first_order"`` the vehicle's speed lag applies
   to it as to every other controller's command (the failsafe's braking excepted: it is the
   :data:`~.protocol.SAFETY_SPEED` diagnostic, never lagged). ``v + a dt`` is also how the
   training code turns the policy's acceleration into a speed set-point (its ``rl_fs`` mode);
5. optionally eq. (4)'s safety filter of the seed paper on top (``safety = "eq4"``,
   :mod:`.safety`), off by default: the policy has its own failsafe.

**No leader in range** (``s = inf``): in training there always was one. The policy then sees a
virtual leader at ``free_gap`` = 120 m (the training's ``max_headway``, the largest gap it was
trained to hold: larger gaps were penalised) driving at the AV's own speed (relative speed 0:
nothing is known of it). The observation stays inside what the policy was trained on, and its
answer is its own gap closing: about +1.2 m/s^2 below 20 m/s, +0.7 at 30 m/s, +0.1 at 40 m/s
(this checkpoint), up to ``v_max``. The failsafe has nothing to act on there.

Pure numpy, no SUMO. The checkpoint is read once, when the controller is built; a relative
path is resolved against the scenario file by the coupling (``declare.param(path=True)``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from .declare import check_fields, param
from .params import SPEED_CAP
from .protocol import SAFETY_SPEED, BaseController, Observation
from .safety import SafetyLayer, safety_param
from .sb3 import MLPPolicy, load_policy

SPEED_SCALE = 40.0  # [m/s] normalisation of v and v_l, trajectory-training-icra get_base_state
"""The policy's inputs ``v / 40`` and ``v_l / 40``."""
GAP_SCALE = 100.0  # [m] normalisation of the gap, trajectory-training-icra get_base_state
"""The policy's input ``s / 100``."""
N_INPUTS = 3
"""Observation size of the policy: speed, leader speed, gap."""
N_HIDDEN = 4
"""Hidden layers of the policy (configs.json ``net_arch`` pi = [64, 64, 64, 64])."""
ACCEL_MIN = -3.0  # [m/s^2] action space low, trajectory-training-icra TrajectoryEnv
"""Lower bound of the policy's acceleration (and the vehicle's braking limit in training)."""
ACCEL_MAX = 1.5  # [m/s^2] action space high, trajectory-training-icra TrajectoryEnv
"""Upper bound of the policy's acceleration."""
FAILSAFE_DECEL = 3.0  # [m/s^2] b of the failsafe (the vehicle's max_decel), RLVehicle
"""Braking of the failsafe's stopping-distance computation."""
FAILSAFE_MARGIN = 2.5  # [m] min_gap of safe_velocity, trajectory-training-icra failsafes.py
"""Gap the failsafe keeps when both vehicles have stopped."""
FREE_GAP = 120.0  # [m] max_headway of the training env_config (configs.json)
"""Gap of the virtual leader an AV without leader sees."""
FAILSAFE_MODES: tuple[str, ...] = ("on", "off")
"""Whether the training's failsafe acts on the policy's acceleration."""

_TRAINING = "trajectory-training-icra (CIRCLES training code)"


@dataclass(frozen=True)
class CirclesRLParams:
    """Parameters of :class:`CirclesRL` (the module doc says what each does).

    Attributes:
        checkpoint: the SB3 checkpoint zip (relative paths: to the scenario file). Required.
        failsafe: ``"on"`` (the training's failsafe) or ``"off"``.
        failsafe_decel: ``b`` of the failsafe [m/s^2] (training: 3).
        failsafe_margin: gap kept at standstill by the failsafe [m] (training: 2.5).
        a_min: lower bound of the acceleration [m/s^2] (training action space: -3).
        a_max: upper bound of the acceleration [m/s^2] (training action space: 1.5).
        free_gap: gap of the virtual leader without a leader in range [m] (training
            ``max_headway``: 120).
        v_max: cap of the command [m/s] (not in the training; 40 as the other controllers).
        safety: eq. (4)'s safety layer on the command: ``"none"`` (default) or ``"eq4"``.

    Raises:
        ValueError: for a value out of its range, an empty ``checkpoint``, or
            ``a_min >= a_max``.
    """

    checkpoint: str = param(
        "",
        path=True,
        doc="stable-baselines3 checkpoint zip of the policy (relative: to the scenario file)",
        source="e.g. clear-reasoning/CLEAR checkpoints/2021_08_vandertest_controller",
    )
    failsafe: str = param(
        "on", choices=FAILSAFE_MODES, doc="the training's failsafe on the acceleration",
        source=_TRAINING,
    )  # fmt: skip
    failsafe_decel: float = param(
        FAILSAFE_DECEL, lo=0.0, hi=20.0, lo_open=True, unit="m/s^2", doc="b of the failsafe",
        source=_TRAINING,
    )  # fmt: skip
    failsafe_margin: float = param(
        FAILSAFE_MARGIN, lo=0.0, hi=50.0, unit="m", doc="failsafe gap at standstill",
        source=_TRAINING,
    )  # fmt: skip
    a_min: float = param(
        ACCEL_MIN, lo=-20.0, hi=0.0, unit="m/s^2", doc="lower bound of the acceleration",
        source=_TRAINING,
    )  # fmt: skip
    a_max: float = param(
        ACCEL_MAX, lo=0.0, hi=10.0, unit="m/s^2", doc="upper bound of the acceleration",
        source=_TRAINING,
    )  # fmt: skip
    free_gap: float = param(
        FREE_GAP, lo=0.0, hi=1000.0, lo_open=True, unit="m",
        doc="gap of the virtual leader (at the AV's speed) without a leader in range",
        source="max_headway of the training configuration",
    )  # fmt: skip
    v_max: float = param(
        SPEED_CAP, lo=0.0, hi=100.0, lo_open=True, unit="m/s", doc="cap of the command"
    )
    safety: str = safety_param()

    def __post_init__(self) -> None:
        check_fields(self)
        if not self.checkpoint:
            raise ValueError(
                "CirclesRLParams.checkpoint = '' (must name a stable-baselines3 checkpoint zip)"
            )
        if self.a_min >= self.a_max:
            raise ValueError(
                f"CirclesRLParams.a_min = {self.a_min!r} (must be < a_max = {self.a_max!r})"
            )


def policy_input(v: np.ndarray, v_l: np.ndarray, s: np.ndarray) -> np.ndarray:
    """The policy's observations ``[v / 40, v_l / 40, s / 100]``, shape ``(n, 3)``.

    Args:
        v: own speed [m/s].
        v_l: leader speed [m/s].
        s: bumper-to-bumper gap [m].
    """
    v, v_l, s = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in (v, v_l, s)))
    return np.stack([v / SPEED_SCALE, v_l / SPEED_SCALE, s / GAP_SCALE], axis=-1).reshape(-1, 3)


def stopping_distance(u: np.ndarray, decel: float, dt: float) -> np.ndarray:
    """``D(u)`` [m]: distance to stop from ``u`` [m/s] braking ``decel`` [m/s^2] per step ``dt``.

    ``D(u) = dt (n u - b dt n (n + 1) / 2) + u dt``, ``n = floor(u / (b dt))``: the training
    failsafe's discrete stopping distance of the leader (one step of delay included).
    """
    u = np.asarray(u, dtype=float)
    r = decel * dt  # [m/s] speed lost per step
    n = np.floor(u / r)
    return dt * (n * u - r * n * (n + 1.0) / 2.0) + u * dt


def failsafe_speed(
    s: np.ndarray, v_l: np.ndarray, dt: float, decel: float = FAILSAFE_DECEL,
    margin: float = FAILSAFE_MARGIN,
) -> np.ndarray:  # fmt: skip
    """``v_safe`` [m/s]: the largest speed from which braking stops within the leader's room.

    The room is ``d = s + D(v_l) - margin`` (:func:`stopping_distance`); with ``r = b dt``,
    ``n = floor(1/2 - (dt - sqrt(dt^2 + 4 (dt (2 d / r - dt) + dt^2)) / 2) / dt)`` whole
    braking steps fit, covering ``h = n (n - 1) r dt / 2 + n r dt``, and
    ``v_safe = n r + (d - h) / (n dt + dt)``; 0 where ``d <= 0``.

    Args:
        s: gap to the leader [m].
        v_l: leader speed [m/s].
        dt: step [s].
        decel: ``b`` [m/s^2].
        margin: gap kept at standstill [m].
    """
    s, v_l = np.broadcast_arrays(np.asarray(s, dtype=float), np.asarray(v_l, dtype=float))
    d = s + stopping_distance(v_l, decel, dt) - margin  # [m]
    r = decel * dt
    room = np.maximum(d, 0.0)
    root = np.sqrt(dt * dt + 4.0 * (dt * (2.0 * room / r - dt) + dt * dt))
    n = np.floor(0.5 - (dt - root / 2.0) / dt)
    h = 0.5 * n * (n - 1.0) * r * dt + n * r * dt  # [m]
    v_safe = n * r + (room - h) / (n * dt + dt)
    return np.where(d > 0.0, v_safe, 0.0)


def apply_failsafe(
    a: np.ndarray, v: np.ndarray, v_safe: np.ndarray, dt: float, a_min: float, a_max: float
) -> tuple[np.ndarray, np.ndarray]:
    """The training failsafe on the accelerations ``a`` [m/s^2].

    Where ``v + a dt > v_safe``: ``a = clip((v_safe - v) / dt, a_min, a_max)``.

    Returns:
        ``(a, active)``: the accelerations [m/s^2] and where the failsafe changed them.
    """
    active = v + a * dt > v_safe
    safe = np.clip((v_safe - v) / dt, a_min, a_max)
    return np.where(active, safe, a), active


class CirclesRL(BaseController):
    """The CIRCLES RL cruise controller on every AV (see the module doc).

    :meth:`diagnostics` reports ``v_safety``: where the failsafe acts, its command (the
    actuation model never lags it), and with ``safety = "eq4"`` at most eq. (4)'s ``v_fs``;
    ``inf`` elsewhere. ``last_accel`` holds the accelerations [m/s^2] the commands stand for
    (before eq. (4)).

    Args:
        params: a :class:`CirclesRLParams` (its ``checkpoint`` is required).
        dt: control step [s], > 0 (the failsafe's and the command's ``dt``).

    Raises:
        ValueError: a bad ``params`` or ``dt``; :class:`~.sb3.CheckpointError` (one line naming
            the file) for a checkpoint that does not read as a 3-input, 4 x 64 MLP policy.
    """

    Params = CirclesRLParams
    params: CirclesRLParams

    def __init__(self, params: CirclesRLParams | None = None, *, dt: float = 0.1) -> None:
        super().__init__(params, dt=dt)
        self.policy: MLPPolicy = load_policy(self.params.checkpoint, N_INPUTS, N_HIDDEN)
        """The policy's actor network."""
        self.safety = SafetyLayer(self.params.safety)
        """Eq. (4)'s safety layer on the commands (``params.safety``)."""
        self.last_accel = np.empty(0)  # [m/s^2] per AV, of the last step
        self._v_safety = np.empty(0)  # [m/s] per AV, of the last step

    def acceleration(self, v: np.ndarray, v_l: np.ndarray, s: np.ndarray) -> np.ndarray:
        """The policy's mean action [m/s^2] per AV, before clipping and failsafe."""
        return self.policy(policy_input(v, v_l, s))[:, 0]

    def step(self, obs: Observation) -> np.ndarray:
        """Command speeds [m/s] for the AVs of ``obs``, in ``[0, v_max]``."""
        p, dt = self.params, self.dt
        v = np.asarray(obs.v, dtype=float)
        s, v_l = np.asarray(obs.s, dtype=float), np.asarray(obs.v_l, dtype=float)
        leader = np.isfinite(s) & np.isfinite(v_l)
        gap = np.where(leader, s, p.free_gap)
        lead = np.where(leader, v_l, v)
        a = np.clip(self.acceleration(v, lead, gap), p.a_min, p.a_max)
        guarded = np.zeros(v.shape, dtype=bool)
        if p.failsafe == "on":  # only behind a real leader (the virtual one needs none)
            v_safe = failsafe_speed(gap, lead, dt, p.failsafe_decel, p.failsafe_margin)
            safe, guarded = apply_failsafe(a, v, v_safe, dt, p.a_min, p.a_max)
            guarded &= leader
            a = np.where(guarded, safe, a)
        cmd = np.clip(v + a * dt, 0.0, p.v_max)
        self.last_accel = (cmd - v) / dt
        v_safety = np.where(guarded, cmd, np.inf)
        cmd = self.safety.apply(obs, cmd)
        if self.safety.active:
            v_safety = np.minimum(v_safety, self.safety.last_safety_speed)
        self._v_safety = v_safety
        return cmd

    def diagnostics(self) -> dict[str, Any]:
        """``v_safety`` [m/s] per AV of the last step (see the class doc)."""
        return {SAFETY_SPEED: self._v_safety}
