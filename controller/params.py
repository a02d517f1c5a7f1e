"""The two-layer controller's parameters: Table III of the paper, the guards it leaves implicit."""

from __future__ import annotations

from dataclasses import dataclass

from .declare import ParamError, check_fields, param
from .kernels import KERNELS

PROPORTIONAL_GAIN = 2.0  # [m/s^2] k_p, Table III
"""Gain ``k_p`` on the time-gap error ``h - h_des``; the term ``k_p (h - h_des)`` is in [m/s],
so ``k_p`` has units [m/s^2] (m/s of command per second of gap error)."""
DIFFERENTIAL_GAIN = 0.5  # [-] k_d, Table III
"""Gain ``k_d`` on the speed difference ``v_l - v`` (dimensionless)."""
TIME_GAP_DESIRED = 2.0  # [s] h_des, Table III
"""Time gap the lower layer regulates to."""
WINDOW_LENGTH = 3000.0  # [m] w, Table III
"""Length of the downstream window of the desired speed, eqs. (2)-(3)."""
MIN_SPACE_GAP = 5.0  # [m] s_min, Table III
"""Minimum safe space gap of the safety filter, eq. (4)."""
MIN_TIME_GAP = 0.5  # [s] h_min, Table III
"""Minimum safe time gap of the safety filter, eq. (4)."""
SAFETY_HORIZON = 5.0  # [s] tau_s, Table III
"""Decision-making horizon of the safety filter, eq. (4)."""
TIME_GAP_CLIP = 40.0  # [s] h_max, not in the paper: the authors' code clips the time gap here
"""Upper clip of the time gap ``h = s / v`` fed to eqs. (1) and (5)."""
SPEED_CAP = 40.0  # [m/s] v_max, not in the paper: the authors' code caps the command here
"""Upper cap of the command speed ``v_c`` of eq. (5)."""


VARIANTS: tuple[str, ...] = ("paper", "authors")
"""Behaviours of the two-layer controller: the paper's equations, or the authors' code."""
DEVIATIONS: tuple[str, ...] = ("leader_filter", "vdes_rate_limit", "accel_slope", "prev_command")
"""The four elements of the authors' code, each selectable on its own (``deviations``):
1 exponential leader-speed filter, 2 ``v_des`` rate limit, 3 ``a_l = min(0, slope)``,
4 previous command in the ``(2 - h)`` term of eq. (1). ``variant="authors"`` is all four."""

_T3 = "Table III"
"""The seed paper's table of controller parameters, as the ``source`` of its values."""
_AUTHORS = "authors' code"
"""The authors' public code, as the ``source`` of the guards the paper leaves implicit."""


#: The upper layer's choices (:attr:`ControllerParams.upper`).
UPPER_LAYERS = ("tse", "none")


@dataclass(frozen=True, slots=True)
class ControllerParams:
    """Parameters of the two-layer controller (Table III), its implicit guards and its variant.

    The one declaration of these keys: a scenario's ``[controller.params]`` (or, as before, the
    ``[controller]`` table's own keys) is checked against it, and so is every instance built in
    Python (the same one-line errors).

    Attributes:
        kp: proportional gain ``k_p`` on ``h - h_des`` [m/s^2], in [0, 100] (Table III: 2.0).
        kd: differential gain ``k_d`` on ``v_l - v`` [-], in [0, 100] (Table III: 0.5).
        h_des: desired time gap ``h_des`` [s], in (0, 10] (Table III: 2.0).
        w: desired-speed window ``w`` [m], in (0, 20000] (Table III: 3000).
        s_min: minimum space gap ``s_min`` [m], in [0, 100] (Table III: 5.0).
        h_min: minimum time gap ``h_min`` [s], in [0, 10] (Table III: 0.5).
        tau_s: safety horizon ``tau_s`` [s], in (0, 60] (Table III: 5.0); with ``h_min >= 0``
            the denominator ``h_min + tau_s / 2`` of eq. (4) is > 0.
        h_max: clip of the time gap ``h = s / v`` [s], in (0, 1000] (authors' code: 40).
        v_max: cap of the command speed [m/s], in (0, 100] (authors' code: 40).
        kernel: kernel of eq. (2): ``"uniform"`` (eq. 3, the paper's choice), ``"gaussian"``,
            ``"triangular"`` or ``"quartic"``.
        variant: ``"paper"`` (the paper's equations) or ``"authors"`` (the authors' code,
            all of :data:`DEVIATIONS`).
        upper: the upper layer: ``"tse"`` (the paper's: ``v_des`` from the TSE, eqs. 2-3) or
            ``"none"`` (``v_des = v_max``, the road's limit: gap regulation and the safety
            filter only, an ACC at ``h_des``; a component study's ablation).
        deviations: with ``variant = "paper"``, any of :data:`DEVIATIONS`, to switch on one
            element of the authors' code at a time (ablations).

    Raises:
        ParamError: naming the field, for a value outside its declaration, or deviations with
            ``variant = "authors"``.
    """

    kp: float = param(PROPORTIONAL_GAIN, lo=0.0, hi=100.0, doc="k_p", source=_T3)
    kd: float = param(DIFFERENTIAL_GAIN, lo=0.0, hi=100.0, doc="k_d", source=_T3)
    h_des: float = param(
        TIME_GAP_DESIRED, lo=0.0, hi=10.0, lo_open=True, unit="s", doc="h_des", source=_T3
    )
    w: float = param(WINDOW_LENGTH, lo=0.0, hi=20000.0, lo_open=True, unit="m", doc="w", source=_T3)
    s_min: float = param(MIN_SPACE_GAP, lo=0.0, hi=100.0, unit="m", doc="s_min", source=_T3)
    h_min: float = param(MIN_TIME_GAP, lo=0.0, hi=10.0, unit="s", doc="h_min", source=_T3)
    tau_s: float = param(
        SAFETY_HORIZON, lo=0.0, hi=60.0, lo_open=True, unit="s", doc="tau_s", source=_T3
    )
    h_max: float = param(
        TIME_GAP_CLIP, lo=0.0, hi=1000.0, lo_open=True, unit="s", doc="time-gap clip",
        source=_AUTHORS,
    )  # fmt: skip
    v_max: float = param(
        SPEED_CAP, lo=0.0, hi=100.0, lo_open=True, unit="m/s", doc="command cap",
        source=_AUTHORS,
    )  # fmt: skip
    kernel: str = param("uniform", choices=KERNELS, doc="desired-speed kernel, eq. (2)")
    variant: str = param("paper", choices=VARIANTS, doc="control-law variant")
    upper: str = param(
        "tse", choices=UPPER_LAYERS, doc="upper layer: tse (eqs. 2-3) or none (v_des = v_max)"
    )
    deviations: tuple[str, ...] = param(
        (),
        choices=DEVIATIONS,
        doc="variant paper: elements of the authors' code to switch on one by one (leader_filter,"
        " vdes_rate_limit, accel_slope, prev_command)",
    )

    def __post_init__(self) -> None:
        check_fields(self)
        if self.deviations and self.variant != "paper":
            raise ParamError(
                "ControllerParams.deviations needs variant = paper (authors has all four)"
            )
