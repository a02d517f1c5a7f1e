"""The control law of section II: eqs. (1), (4), (5) and the gap-regulation term.

Every function is elementwise over numpy arrays (one entry per AV, shape ``(n_av,)``), accepts
scalars too, and never loops over vehicles in Python.
"""

from __future__ import annotations

import numpy as np

from .kernels import SpeedProfile
from .params import ControllerParams

_DEFAULT_PARAMS = ControllerParams()


def time_gap(s: np.ndarray, v: np.ndarray, h_max: float) -> np.ndarray:
    """Time gap ``h_alpha = s / v`` [s] fed to eqs. (1) and (5), with the implicit guards.

    ``h = clip(s / v, 0, h_max)``, and ``h = h_max`` where ``v <= 0`` (a stopped AV is treated
    as having a large gap; the safety filter of eq. (4) still limits it). ``s = inf`` (no
    leader) gives ``h_max``.

    Args:
        s: bumper-to-bumper space gap ``s_alpha`` [m] (``inf`` if there is no leader).
        v: ego speed ``v_alpha`` [m/s].
        h_max: clip of the time gap [s].
    """
    s = np.asarray(s, dtype=float)
    v = np.asarray(v, dtype=float)
    shape = s.shape if s.shape == v.shape else np.broadcast_shapes(s.shape, v.shape)
    h = np.full(shape, h_max)
    with np.errstate(over="ignore"):  # s / v overflows to inf for subnormal v; clipped below
        np.divide(s, v, out=h, where=v > 0.0)
    return np.minimum(np.maximum(h, 0.0, out=h), h_max, out=h)


def target_speed(h: np.ndarray, v: np.ndarray, v_des: np.ndarray) -> np.ndarray:
    """Upper-layer target speed ``v_target,alpha`` of eq. (1), the actuation function of ``h``.

    ``v`` for ``h < 1 s``; ``(2 - h) v + (h - 1) v_des`` for ``1 s <= h <= 2 s``; ``v_des`` for
    ``h > 2 s``. Continuous at ``h = 1`` and ``h = 2``. (Negative ``h`` is treated as ``h < 1``.)

    Args:
        h: time gap ``h_alpha`` [s].
        v: ego speed ``v_alpha`` [m/s] (the authors' variant passes the previous command here).
        v_des: desired speed ``v_des,alpha`` [m/s] of eq. (2)/(3).

    Returns:
        ``v_target`` [m/s].
    """
    h = np.asarray(h, dtype=float)
    weight_des = np.minimum(np.maximum(h - 1.0, 0.0), 1.0)  # (h - 1) on [1, 2], else 0 or 1
    weight_own = 1.0 - weight_des  # (2 - h) on [1, 2], bit for bit: h - 1 and 2 - h are exact
    return weight_own * np.asarray(v, dtype=float) + weight_des * np.asarray(v_des, dtype=float)


def gap_regulation(
    h: np.ndarray, v: np.ndarray, v_l: np.ndarray, params: ControllerParams | None = None
) -> np.ndarray:
    """Lower-layer gap regulation ``k_p (h_alpha - h_des) + k_d (v_l - v_alpha)`` [m/s] (eq. 5).

    Args:
        h: time gap ``h_alpha`` [s].
        v: ego speed ``v_alpha`` [m/s].
        v_l: leader speed ``v_l`` [m/s].
        params: gains ``k_p`` [m/s^2], ``k_d`` [-] and ``h_des`` [s]; Table III if omitted.
    """
    p = _DEFAULT_PARAMS if params is None else params
    h = np.asarray(h, dtype=float)
    return p.kp * (h - p.h_des) + p.kd * (np.asarray(v_l, dtype=float) - np.asarray(v, dtype=float))


def safety_speed(
    s: np.ndarray,
    v: np.ndarray,
    v_l: np.ndarray,
    a_l: np.ndarray,
    params: ControllerParams | None = None,
) -> np.ndarray:
    """Safe speed ``v_fs`` of eq. (4).

    ``v_fs = (s - s_min + v_l tau_s + a_l tau_s^2 / 2 - v tau_s / 2) / (h_min + tau_s / 2)``.

    Args:
        s: bumper-to-bumper gap ``s_alpha`` to the leader [m].
        v: ego speed ``v_alpha`` [m/s].
        v_l: leader speed ``v_l`` [m/s].
        a_l: leader acceleration ``a_l`` [m/s^2].
        params: ``s_min`` [m], ``h_min`` [s], ``tau_s`` [s]; Table III if omitted.

    Returns:
        ``v_fs`` [m/s] (may be negative when the gap is too small; eq. 5 then commands 0).
    """
    p = _DEFAULT_PARAMS if params is None else params
    tau = p.tau_s
    numerator = (
        np.asarray(s, dtype=float)
        - p.s_min
        + tau * np.asarray(v_l, dtype=float)
        + (0.5 * tau * tau) * np.asarray(a_l, dtype=float)
        - (0.5 * tau) * np.asarray(v, dtype=float)
    )
    return numerator / (p.h_min + 0.5 * tau)


def control_law(
    v: np.ndarray,
    s: np.ndarray,
    v_l: np.ndarray,
    a_l: np.ndarray,
    v_des: np.ndarray,
    params: ControllerParams,
    blend_speed: np.ndarray | None = None,
) -> np.ndarray:
    """Eq. (5) given the desired speed: the shared core of ``command_speed`` and the wrapper.

    ``v_c = min(v_max, max(0, min(v_target + k_p (h - h_des) + k_d (v_l - v), v_fs)))`` with
    ``h = clip(s / v, 0, h_max)`` (``h_max`` if ``v <= 0``); where ``s == inf`` (no leader)
    ``v_c = clip(v_des, 0, v_max)``.

    Args:
        v: ego speed ``v_alpha`` [m/s].
        s: gap ``s_alpha`` [m], ``inf`` without a leader.
        v_l: leader speed ``v_l`` [m/s] (ignored, may be NaN, where ``s == inf``).
        a_l: leader acceleration ``a_l`` [m/s^2] (ignored, may be NaN, where ``s == inf``).
        v_des: desired speed ``v_des`` [m/s] (finite).
        params: controller parameters.
        blend_speed: speed [m/s] in the ``(2 - h)`` term of eq. (1); the ego speed ``v`` when
            ``None`` (the paper), the previous command in the authors' variant.

    Returns:
        Command speed ``v_c`` [m/s].
    """
    v = np.asarray(v, dtype=float)
    s = np.asarray(s, dtype=float)
    v_des = np.asarray(v_des, dtype=float)
    h = time_gap(s, v, params.h_max)
    v_target = target_speed(h, v if blend_speed is None else blend_speed, v_des)
    v_lower = v_target + gap_regulation(h, v, v_l, params)
    v_fs = safety_speed(s, v, v_l, a_l, params)
    v_c = np.minimum(np.maximum(0.0, np.minimum(v_lower, v_fs)), params.v_max)
    free = np.minimum(np.maximum(v_des, 0.0), params.v_max)  # no leader: clip(v_des, 0, v_max)
    return np.where(s == np.inf, free, v_c)


def command_speed(
    x: np.ndarray,
    v: np.ndarray,
    s: np.ndarray,
    v_l: np.ndarray,
    a_l: np.ndarray,
    seg_x: np.ndarray,
    seg_v: np.ndarray,
    params: ControllerParams | None = None,
) -> np.ndarray:
    """Command speed ``v_c`` of eq. (5) for every AV, from raw observations and one TSE snapshot.

    ``v_c = max(0, min(v_target + k_p (h - h_des) + k_d (v_l - v), v_fs))``, then capped at
    ``v_max``, with ``v_target`` from eq. (1), ``v_des`` from eq. (2)/(3) and ``v_fs`` from
    eq. (4). Guards the paper leaves implicit:

    - time gap ``h = clip(s / v, 0, h_max)``, and ``h = h_max`` where ``v == 0`` (or ``v < 0``);
    - no leader (``s = inf``): ``v_c = clip(v_des, 0, v_max)`` (free driving at the desired
      speed; ``v_l`` and ``a_l`` are ignored there and may be NaN);
    - no usable TSE (every segment NaN): the upper layer falls back to the AV's own speed,
      ``v_des = v``, so the law degrades to gap regulation plus the safety filter (and to
      holding the current speed without a leader). Missing segments among valid ones are
      bridged by the profile's interpolation and never give NaN;
    - ``params.upper = "none"``: no upper layer, ``v_des = v_max`` (the TSE is not read).

    Args:
        x: AV positions ``x_alpha`` on the mainline coordinate [m], shape ``(n_av,)``.
        v: ego speeds ``v_alpha`` [m/s].
        s: bumper-to-bumper gaps ``s_alpha`` [m], ``inf`` without a leader.
        v_l: leader speeds ``v_l`` [m/s].
        a_l: leader accelerations ``a_l`` [m/s^2].
        seg_x: TSE segment centres ``x_i`` [m], strictly increasing, shape ``(n_seg,)``.
        seg_v: TSE space-mean speeds ``v_i`` [m/s], NaN = missing segment.
        params: controller parameters; Table III if omitted.

    Returns:
        ``v_c`` [m/s], in ``[0, v_max]``, one per AV.
    """
    p = _DEFAULT_PARAMS if params is None else params
    v = np.asarray(v, dtype=float)
    profile = SpeedProfile(seg_x, seg_v)
    if p.upper == "none":  # no upper layer: cruise at the cap
        v_des = np.full(v.shape, p.v_max)
    else:
        v_des = v if profile.empty else profile.desired(x, p.w, p.kernel)
    return control_law(v, s, v_l, a_l, v_des, p)
