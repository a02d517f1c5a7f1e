"""Two reference controllers of Stern et al. (2018): FollowerStopper and PI with saturation.

R. E. Stern et al., "Dissipation of stop-and-go waves via control of autonomous vehicles: Field
experiments", Transportation Research Part C 89 (2018) 205-221 (arXiv:1705.01693). In the
paper's ring-road experiments one AV drove with one of these two laws and damped the waves. Both
laws output a speed command; here they follow :mod:`i24sim.controller.protocol` and work on all
AVs of a step at once (numpy arrays of shape ``(n_av,)``, no loop over vehicles).

Notation: ``s`` is the gap to the leader (the paper's ``dx``) [m], ``v`` the AV's speed [m/s],
``v_l`` the leader's speed [m/s], ``dv = v_l - v`` the relative speed [m/s].

FollowerStopper (:class:`FollowerStopper`, :func:`follower_stopper_speed`): three gap
thresholds that grow with the closing speed,
``dx_k = dx0_k + dv_-^2 / (2 d_k)`` (``k = 1, 2, 3``; ``dv_- = min(dv, 0)``), divide the gap
axis into four regions. With ``v_ref = min(max(v_l, 0), U)`` the command is
``0`` for ``s <= dx_1``; ``v_ref (s - dx_1) / (dx_2 - dx_1)`` for ``dx_1 < s <= dx_2``;
``v_ref + (U - v_ref) (s - dx_2) / (dx_3 - dx_2)`` for ``dx_2 < s <= dx_3``; ``U`` beyond.
It is continuous in ``s`` (``0``, ``v_ref`` and ``U`` at the three thresholds).

PI with saturation (:class:`PISaturation`): ``U`` is the mean of the AV's own speed over the
last 38 s;
``v_target = U + v_catch clip((s - g_l) / (g_u - g_l), 0, 1)``,
``dx_s = max(T_s dv, dx_min)`` with ``T_s = 2 s``, ``dx_min = 4 m``,
``alpha = clip((s - dx_s) / gamma, 0, 1)``,
``beta = 1 - alpha / 2``, and the command is the recursion
``v_cmd <- beta (alpha v_target + (1 - alpha) v_l) + (1 - beta) v_cmd``.

Safety layer (not in the paper): ``safety = "eq4"`` caps either command with the seed paper's
safety filter, eq. (4) with Table III's ``s_min``, ``h_min``, ``tau_s`` (:mod:`.safety`), the
filter the two-layer controller has inside eq. (5); the default ``"none"`` is the law as
published.

Where the values come from: the paper's sections on the two controllers. The constants were
checked against two public implementations of the paper: Flow's ``FollowerStopper`` and
``PISaturation`` (flow-project/flow, ``flow/controllers/velocity_controllers.py``) and the
FollowerStopper MATLAB code of the experiment's group (FangChiehChou/safe_FollowerStopper,
``follower_stopper.m``). Where those differ from the paper's equations, or the paper is silent,
the class docstrings say what is done here and why.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from .declare import check_fields, param
from .kernels import ProfileVersions
from .params import SPEED_CAP, WINDOW_LENGTH
from .protocol import DESIRED_SPEED, BaseController, Observation
from .safety import SafetyLayer, safety_param

# ---- FollowerStopper constants ------------------------------------------------------------------

FS_DX0_1 = 4.5  # [m] dx_1^0, Stern et al. 2018, FollowerStopper (gap curves dx_k)
"""Gap of the stop threshold ``dx_1`` at zero closing speed."""
FS_DX0_2 = 5.25  # [m] dx_2^0, Stern et al. 2018, FollowerStopper (gap curves dx_k)
"""Gap of the threshold ``dx_2`` (where the command reaches ``v_ref``) at zero closing speed."""
FS_DX0_3 = 6.0  # [m] dx_3^0, Stern et al. 2018, FollowerStopper (gap curves dx_k)
"""Gap of the threshold ``dx_3`` (where the command reaches ``U``) at zero closing speed."""
FS_D_1 = 1.5  # [m/s^2] d_1, Stern et al. 2018, FollowerStopper (gap curves dx_k)
"""Deceleration of the parabola of ``dx_1``."""
FS_D_2 = 1.0  # [m/s^2] d_2, Stern et al. 2018, FollowerStopper (gap curves dx_k)
"""Deceleration of the parabola of ``dx_2``."""
FS_D_3 = 0.5  # [m/s^2] d_3, Stern et al. 2018, FollowerStopper (gap curves dx_k)
"""Deceleration of the parabola of ``dx_3``."""
FS_FIXED_SPEED = 30.0  # [m/s] not in the paper: a freeway-range default for u_source = "fixed"
"""Desired speed ``U`` with ``u_source = "fixed"`` unless a scenario sets it."""
U_SOURCES: tuple[str, ...] = ("tse", "fixed")
"""Where :class:`FollowerStopper` takes its desired speed ``U`` from."""

# ---- PI with saturation constants ---------------------------------------------------------------

PI_WINDOW = 38.0  # [s] Stern et al. 2018, PI with saturation: U = mean own speed over 38 s
"""Length of the own-speed history whose mean is ``U``."""
PI_GAP_LOW = 7.0  # [m] g_l, Stern et al. 2018, PI with saturation (v_target)
"""Gap below which ``v_target = U`` (no catch-up)."""
PI_GAP_HIGH = 30.0  # [m] g_u, Stern et al. 2018, PI with saturation (v_target)
"""Gap above which ``v_target = U + v_catch`` (full catch-up)."""
PI_CATCH_SPEED = 1.0  # [m/s] v_catch, Stern et al. 2018, PI with saturation (v_target)
"""Speed added to ``U`` at large gaps, to close them."""
PI_GAMMA = 2.0  # [m] gamma, Stern et al. 2018, PI with saturation (alpha)
"""Width of the gap band over which ``alpha`` goes from 0 to 1."""
PI_SAFE_TIME = 2.0  # [s] the factor 2 of dx_s = max(2 dv, 4), Stern et al. 2018, PI w. sat.
"""Time factor on the relative speed in the safety distance ``dx_s``."""
PI_SAFE_GAP = 4.0  # [m] the floor 4 of dx_s = max(2 dv, 4), Stern et al. 2018, PI with sat.
"""Smallest safety distance ``dx_s``."""


# ---- parameters: the fields of the paper's constants ---------------------------------------------


_FS = "FollowerStopper"
"""The paper's section on FollowerStopper, as the ``doc`` of its parameters cites it."""
_PI = "PI with saturation"
"""The paper's section on PI with saturation, as the ``doc`` of its parameters cites it."""


def _paper_param(
    default: float, what: str, law: str, *, hi: float, unit: str, lo_open: bool = False
) -> Any:
    """A :func:`param` in ``[0, hi]`` whose value comes from a section of Stern et al. 2018.

    Args:
        default: the paper's value [``unit``].
        what: the quantity as the paper names it (e.g. ``"dx_1^0"``).
        law: the paper's section, :data:`_FS` or :data:`_PI`.
        hi: upper end of the range [``unit``].
        unit: the unit of the value.
        lo_open: whether 0 itself is out of range.

    Returns:
        The dataclass field; its doc is ``what``, its source ``"Stern et al. 2018 (<law>)"``.
    """
    source = f"Stern et al. 2018 ({law})"
    return param(default, lo=0.0, hi=hi, lo_open=lo_open, unit=unit, doc=what, source=source)


# ---- the laws' shared inputs --------------------------------------------------------------------


def _float_arrays(*arrays: np.ndarray) -> tuple[np.ndarray, ...]:
    """The inputs of a law as float arrays broadcast to one shape."""
    return np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in arrays))


def _leader_view(s: np.ndarray, v_l: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Where the AV has a leader, and finite stand-ins for the gap and leader speed elsewhere.

    Args:
        s: gap to the leader [m] (``inf`` without a leader).
        v_l: leader speed [m/s] (NaN without a leader).

    Returns:
        ``(leader, gap, lead)``: True where ``s`` and ``v_l`` are finite; ``s`` [m] and ``v_l``
        [m/s] there, 0 elsewhere.
    """
    leader = np.isfinite(s) & np.isfinite(v_l)
    return leader, np.where(leader, s, 0.0), np.where(leader, v_l, 0.0)


# ---- what both controllers share ----------------------------------------------------------------


class _SternController(BaseController):
    """A controller of Stern et al. 2018: typed ``params``, ``v_des`` to report, a safety layer.

    Subclasses set ``Params`` (with a ``safety`` field) and, in :meth:`step`, ``_v_des`` (what
    :meth:`diagnostics` reports), and pass their commands through :meth:`_safe`: the
    :class:`~.safety.SafetyLayer` ``params.safety`` names (``"eq4"``: eq. (4)'s filter, whose
    safety speed :meth:`diagnostics` then reports as well).

    Args:
        params: an instance of ``Params`` (the paper's values when omitted).
        dt: control step [s], > 0.

    Raises:
        ValueError: for a ``params`` of another type or a bad ``dt``.
    """

    def __init__(self, params: Any = None, *, dt: float = 0.1) -> None:
        super().__init__(params, dt=dt)
        self._v_des = np.empty(0)  # [m/s] v_des of the last step, one per AV
        self.safety = SafetyLayer(self.params.safety)
        """The safety layer on the commands (eq. (4)'s filter or none, ``params.safety``)."""

    def _safe(self, obs: Observation, cmd: np.ndarray) -> np.ndarray:
        """The commands [m/s] after the safety layer (``cmd`` itself with ``safety = "none"``)."""
        return self.safety.apply(obs, cmd)

    def diagnostics(self) -> dict[str, np.ndarray]:
        """``v_des`` [m/s] of the last step per AV, and ``v_safety`` with ``safety = "eq4"``.

        ``v_des`` is the subclass's desired speed; ``v_safety`` the safety speed ``v_fs`` of
        eq. (4) [m/s] (``inf`` without leader).
        """
        return {DESIRED_SPEED: self._v_des, **self.safety.diagnostics()}


# ---- FollowerStopper ----------------------------------------------------------------------------


@dataclass(frozen=True)
class FollowerStopperParams:
    """Parameters of :class:`FollowerStopper` (Stern et al. 2018, FollowerStopper).

    Attributes:
        dx0_1: ``dx_1^0`` [m], gap of the stop threshold at ``dv_- = 0`` (paper: 4.5).
        dx0_2: ``dx_2^0`` [m] (paper: 5.25).
        dx0_3: ``dx_3^0`` [m] (paper: 6.0).
        d_1: ``d_1`` [m/s^2], deceleration of the ``dx_1`` parabola (paper: 1.5).
        d_2: ``d_2`` [m/s^2] (paper: 1.0).
        d_3: ``d_3`` [m/s^2] (paper: 0.5).
        u_source: ``"tse"`` (``U`` = the seed paper's upper-layer desired speed from the TSE)
            or ``"fixed"`` (``U = u``); not in the paper, see :class:`FollowerStopper`.
        u: desired speed ``U`` [m/s] with ``u_source = "fixed"`` (not in the paper).
        w: window of the TSE desired speed [m], downstream of the AV (seed paper Table III:
            3000).
        v_max: cap of ``U`` and of the command [m/s] (not in the paper; 40 as the two-layer
            controller).
        safety: safety layer on the command (not in the paper): ``"none"`` (default, the law
            as published) or ``"eq4"`` (the seed paper's eq. (4) filter, :mod:`.safety`).

    Raises:
        ValueError: for a value out of its range, or thresholds that could cross:
            ``dx0_1 < dx0_2 < dx0_3`` and ``d_1 >= d_2 >= d_3`` are required so that
            ``dx_1 < dx_2 < dx_3`` at every closing speed.
    """

    dx0_1: float = _paper_param(FS_DX0_1, "dx_1^0", _FS, hi=100.0, unit="m")
    dx0_2: float = _paper_param(FS_DX0_2, "dx_2^0", _FS, hi=100.0, unit="m")
    dx0_3: float = _paper_param(FS_DX0_3, "dx_3^0", _FS, hi=100.0, unit="m")
    d_1: float = _paper_param(FS_D_1, "d_1", _FS, hi=20.0, unit="m/s^2", lo_open=True)
    d_2: float = _paper_param(FS_D_2, "d_2", _FS, hi=20.0, unit="m/s^2", lo_open=True)
    d_3: float = _paper_param(FS_D_3, "d_3", _FS, hi=20.0, unit="m/s^2", lo_open=True)
    u_source: str = param(
        "tse",
        choices=U_SOURCES,
        doc="desired speed U: the TSE's downstream mean (seed paper eq. 3) or the fixed u",
    )
    u: float = param(
        FS_FIXED_SPEED,
        lo=0.0,
        hi=100.0,
        unit="m/s",
        doc='desired speed U with u_source = "fixed" (set by hand in Stern et al. 2018)',
    )
    w: float = param(
        WINDOW_LENGTH,
        lo=0.0,
        hi=20000.0,
        lo_open=True,
        unit="m",
        doc="downstream window of the TSE desired speed (seed paper Table III)",
    )
    v_max: float = param(
        SPEED_CAP, lo=0.0, hi=100.0, lo_open=True, unit="m/s", doc="cap of U and the command"
    )
    safety: str = safety_param()

    def __post_init__(self) -> None:
        check_fields(self)
        if not self.dx0_1 < self.dx0_2 < self.dx0_3:
            raise ValueError(
                f"FollowerStopperParams.dx0_2 = {self.dx0_2!r} (must have dx0_1 < dx0_2 < dx0_3;"
                f" got {self.dx0_1!r}, {self.dx0_2!r}, {self.dx0_3!r})"
            )
        if not self.d_1 >= self.d_2 >= self.d_3:
            raise ValueError(
                f"FollowerStopperParams.d_2 = {self.d_2!r} (must have d_1 >= d_2 >= d_3;"
                f" got {self.d_1!r}, {self.d_2!r}, {self.d_3!r})"
            )


def follower_stopper_speed(
    s: np.ndarray,
    v: np.ndarray,
    v_l: np.ndarray,
    u: np.ndarray,
    params: FollowerStopperParams | None = None,
) -> np.ndarray:
    """FollowerStopper command [m/s] of Stern et al. 2018, elementwise.

    ``dx_k = dx0_k + dv_-^2 / (2 d_k)`` with ``dv_- = min(v_l - v, 0)``;
    ``v_ref = min(max(v_l, 0), U)``; the command is ``0`` for ``s <= dx_1``,
    ``v_ref (s - dx_1) / (dx_2 - dx_1)`` up to ``dx_2``,
    ``v_ref + (U - v_ref) (s - dx_2) / (dx_3 - dx_2)`` up to ``dx_3`` and ``U`` beyond. Where
    the AV has no leader (``s`` or ``v_l`` not finite, e.g. ``s = inf``, ``v_l = NaN``) the road
    is free and the command is ``U``. ``U`` is clipped to ``[0, v_max]`` first, so the command is
    in ``[0, v_max]``.

    Args:
        s: gap to the leader ``dx`` [m] (``inf`` without a leader).
        v: AV speed [m/s].
        v_l: leader speed [m/s] (NaN without a leader).
        u: desired speed ``U`` [m/s].
        params: the thresholds (the paper's values when omitted).

    Returns:
        The speed command [m/s], shaped like the broadcast inputs.
    """
    p = FollowerStopperParams() if params is None else params
    s, v, v_l, u = _float_arrays(s, v, v_l, u)
    u = np.clip(u, 0.0, p.v_max)
    leader, gap, lead = _leader_view(s, v_l)  # gap [m], lead [m/s]
    closing = np.minimum(lead - v, 0.0)  # [m/s] dv_-
    half_sq = 0.5 * closing * closing  # [m^2/s^2]
    dx1 = p.dx0_1 + half_sq / p.d_1
    dx2 = p.dx0_2 + half_sq / p.d_2
    dx3 = p.dx0_3 + half_sq / p.d_3
    v_ref = np.minimum(np.maximum(lead, 0.0), u)
    cmd = np.select(
        [gap <= dx1, gap <= dx2, gap <= dx3],
        [
            np.zeros_like(gap),
            v_ref * (gap - dx1) / (dx2 - dx1),
            v_ref + (u - v_ref) * (gap - dx2) / (dx3 - dx2),
        ],
        default=u,
    )
    cmd = np.where(leader, cmd, u)
    return np.clip(cmd, 0.0, p.v_max)


class FollowerStopper(_SternController):
    """FollowerStopper of Stern et al. 2018 on every AV, with ``U`` from the TSE or fixed.

    The law is :func:`follower_stopper_speed`; it has no memory across steps.

    What the paper says and what is chosen here:

    - The three curves ``dx_k`` and the four regions, with the paper's ``dx0_k`` and ``d_k``.
      In the third region the paper (and the MATLAB code of the experiment's group) blends
      ``v_ref + (U - v_ref) (...)`` with ``v_ref = min(max(v_l, 0), U)``, which is continuous;
      Flow writes ``U - v`` with the AV's own speed there, which jumps at ``dx_3``. The paper's
      form is used.
    - ``U``: in the ring experiment the desired speed was a constant the experimenters set by
      hand, near the ring's mean speed. A freeway has no single such speed, so by default
      (``u_source = "tse"``) ``U`` is the seed paper's upper-layer desired speed, the mean of
      the current TSE speed profile over the ``w`` = 3000 m downstream of the AV (uniform
      kernel, eq. 3 of the seed paper, :meth:`SpeedProfile.window_mean`): the systematic
      analogue of "the mean speed of the traffic the AV is in". ``u_source = "fixed"`` uses the
      constant ``u`` as in the experiment. Where there is no usable snapshot (none yet, all
      segments NaN) or the AV is off the mainline (``x`` NaN), ``U`` is the AV's own speed, as
      in the two-layer controller. ``U`` is clipped to ``[0, v_max]``.
    - No leader (``s = inf``, ``v_l`` NaN): the command is ``U`` (the limit ``s -> inf``).
    - The command is capped at ``v_max`` (not in the paper) and is never negative.
    - ``safety = "eq4"`` (not in the paper): the command is then capped by the safety filter of
      the seed paper's eq. (4), ``min(v_c, max(0, v_fs))`` (:mod:`.safety`).

    :meth:`diagnostics` reports ``U`` per AV as ``v_des``, and with ``safety = "eq4"`` eq. (4)'s
    ``v_fs`` as ``v_safety`` (none without the filter).

    Args:
        params: a :class:`FollowerStopperParams` (the paper's values when omitted).
        dt: control step [s], > 0 (unused by the law, which is memoryless).

    Raises:
        ValueError: for a ``params`` of another type or a bad ``dt``.
    """

    Params = FollowerStopperParams
    params: FollowerStopperParams

    _profiles: ProfileVersions | None = None  # every TSE snapshot (None until the first)

    def set_tse(self, x: np.ndarray, speed: np.ndarray) -> None:
        """Keep a TSE snapshot: segment centres [m] and speeds [m/s] (NaN = missing).

        Raises:
            ValueError: for malformed segment arrays (the previous snapshot is kept).
        """
        if self._profiles is None:
            self._profiles = ProfileVersions(self.params.w)
        self._profiles.add(x, speed)
        super().set_tse(x, speed)

    def desired_speed(
        self, x: np.ndarray, v: np.ndarray, profiles: np.ndarray | None = None
    ) -> np.ndarray:
        """``U`` [m/s] per AV: from the TSE or fixed (see the class doc), in ``[0, v_max]``.

        Args:
            x: AV positions on the mainline [m] (NaN off the mainline).
            v: AV speeds [m/s] (the fallback).
            profiles: the profile version each AV holds (``Observation.profile``; None: the
                newest).
        """
        p = self.params
        x = np.asarray(x, dtype=float)
        v = np.asarray(v, dtype=float)
        if p.u_source == "fixed":
            u = np.full(v.shape, p.u)
        else:
            u = v.copy()
            on_line = np.isfinite(x)
            if self._profiles is not None and on_line.any():
                held = None if profiles is None else np.asarray(profiles)[on_line]
                mean = self._profiles.evaluate(
                    held, x[on_line], v[on_line], lambda prof, at: prof.window_mean(at, p.w)
                )
                u[on_line] = np.where(np.isfinite(mean), mean, v[on_line])
        return np.clip(u, 0.0, p.v_max)

    def step(self, obs: Observation) -> np.ndarray:
        """FollowerStopper commands [m/s] for the AVs of ``obs``, in ``[0, v_max]``."""
        u = self.desired_speed(obs.x, obs.v, obs.profile)
        self._v_des = u
        return self._safe(obs, follower_stopper_speed(obs.s, obs.v, obs.v_l, u, self.params))


# ---- PI with saturation -------------------------------------------------------------------------


@dataclass(frozen=True)
class PISaturationParams:
    """Parameters of :class:`PISaturation` (Stern et al. 2018, PI with saturation).

    Attributes:
        window: length of the own-speed history averaged into ``U`` [s] (paper: 38).
        g_l: gap ``g_l`` below which there is no catch-up [m] (paper: 7).
        g_u: gap ``g_u`` above which the catch-up is full [m] (paper: 30).
        v_catch: catch-up speed ``v_catch`` [m/s] (paper: 1).
        gamma: width ``gamma`` of the ``alpha`` ramp [m] (paper: 2).
        safe_time: factor on ``dv = v_l - v`` in ``dx_s = max(safe_time dv, safe_gap)`` [s]
            (paper: 2).
        safe_gap: floor of ``dx_s`` [m] (paper: 4).
        v_max: cap of the command [m/s] (not in the paper; 40 as the two-layer controller).
        safety: safety layer on the command (not in the paper): ``"none"`` (default, the law
            as published) or ``"eq4"`` (the seed paper's eq. (4) filter, :mod:`.safety`).

    Raises:
        ValueError: for a value out of its range, or ``g_l >= g_u``.
    """

    window: float = _paper_param(
        PI_WINDOW, "own-speed averaging window of U", _PI, hi=3600.0, unit="s", lo_open=True
    )
    g_l: float = _paper_param(PI_GAP_LOW, "g_l", _PI, hi=500.0, unit="m")
    g_u: float = _paper_param(PI_GAP_HIGH, "g_u", _PI, hi=500.0, unit="m")
    v_catch: float = _paper_param(PI_CATCH_SPEED, "v_catch", _PI, hi=10.0, unit="m/s")
    gamma: float = _paper_param(PI_GAMMA, "gamma", _PI, hi=100.0, unit="m", lo_open=True)
    safe_time: float = _paper_param(
        PI_SAFE_TIME, "factor 2 of dx_s = max(2 dv, 4)", _PI, hi=20.0, unit="s"
    )
    safe_gap: float = _paper_param(
        PI_SAFE_GAP, "floor 4 of dx_s = max(2 dv, 4)", _PI, hi=100.0, unit="m"
    )
    v_max: float = param(
        SPEED_CAP, lo=0.0, hi=100.0, lo_open=True, unit="m/s", doc="cap of the command"
    )
    safety: str = safety_param()

    def __post_init__(self) -> None:
        check_fields(self)
        if not self.g_l < self.g_u:
            raise ValueError(
                f"PISaturationParams.g_u = {self.g_u!r} (must be > g_l = {self.g_l!r})"
            )


def pi_saturation_blend(
    s: np.ndarray,
    v: np.ndarray,
    v_l: np.ndarray,
    u: np.ndarray,
    prev_cmd: np.ndarray,
    params: PISaturationParams | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """One update of the PI-with-saturation command, elementwise: ``(v_cmd, v_target)`` [m/s].

    ``v_target = U + v_catch clip((s - g_l) / (g_u - g_l), 0, 1)``,
    ``dx_s = max(safe_time (v_l - v), safe_gap)``, ``alpha = clip((s - dx_s) / gamma, 0, 1)``,
    ``beta = 1 - alpha / 2``,
    ``v_cmd = beta (alpha v_target + (1 - alpha) v_l) + (1 - beta) prev_cmd``, then clipped to
    ``[0, v_max]``. Without a leader (``s`` or ``v_l`` not finite) the limit ``s -> inf`` is
    used: ``v_target = U + v_catch``, ``alpha = 1``, ``beta = 1/2``.

    Args:
        s: gap to the leader ``dx`` [m] (``inf`` without a leader).
        v: AV speed [m/s].
        v_l: leader speed [m/s] (NaN without a leader).
        u: ``U`` [m/s], the mean own speed over the window.
        prev_cmd: the previous command ``v_cmd`` [m/s].
        params: the constants (the paper's values when omitted).
    """
    p = PISaturationParams() if params is None else params
    s, v, v_l, u, prev_cmd = _float_arrays(s, v, v_l, u, prev_cmd)
    leader, gap, lead = _leader_view(s, v_l)  # gap [m], lead [m/s]
    catch = np.clip((gap - p.g_l) / (p.g_u - p.g_l), 0.0, 1.0)  # [-]
    v_target = u + p.v_catch * np.where(leader, catch, 1.0)
    safe = np.maximum(p.safe_time * (lead - v), p.safe_gap)  # [m] dx_s
    alpha = np.where(leader, np.clip((gap - safe) / p.gamma, 0.0, 1.0), 1.0)  # [-]
    beta = 1.0 - 0.5 * alpha  # [-]
    cmd = beta * (alpha * v_target + (1.0 - alpha) * lead) + (1.0 - beta) * prev_cmd
    return np.clip(cmd, 0.0, p.v_max), v_target


class PISaturation(_SternController):
    """PI controller with saturation of Stern et al. 2018 on every AV.

    Per AV it keeps, in arrays indexed by ``obs.slots`` (grown when a larger slot appears), a
    ring buffer of its own speeds over the last ``window`` (38 s: ``round(window / dt)``
    samples, the newest being the current speed) and its previous command. ``U`` is the mean
    of the stored samples (of all of them while fewer than the window have been seen). The
    update is :func:`pi_saturation_blend`.

    What the paper says and what is chosen here:

    - ``U``, ``v_target``, ``alpha``, ``beta``, ``dx_s`` and the recursion as in the paper,
      with its constants. ``dv`` in ``dx_s = max(2 dv, 4)`` is the relative speed
      ``v_l - v`` of the FollowerStopper section, as Flow's ``PISaturation`` implements it.
      (So ``dx_s`` grows when the leader pulls away, not when the AV closes in; it is
      implemented as written.)
    - The recursion is indexed by control update ``j``; the paper gives no dependence on the
      step length. It is applied once per coupling step ``dt`` as written (as in Flow), so its
      smoothing acts over a few steps (with ``alpha = 1``, half of the previous command is kept
      each step).
    - First appearance of an AV (paper silent; Flow starts from 0 m/s): its history starts
      empty and its "previous command" is its own speed, so it does not brake towards 0.
      Slots are never reused, so an AV that leaves and comes back keeps its memory; the
      window counts the AV's own observed steps.
    - No leader (``s = inf``, ``v_l`` NaN): the free-road limit ``s -> inf``
      (``v_target = U + v_catch``, ``alpha = 1``).
    - The stored previous command is the clipped one (in ``[0, v_max]``; the cap is not in the
      paper). ``x`` is not used (the law needs no TSE).
    - ``safety = "eq4"`` (not in the paper): the command is capped by the safety filter of the
      seed paper's eq. (4), ``min(v_cmd, max(0, v_fs))`` (:mod:`.safety`), and the *filtered*
      command is the one stored as the previous command: the recursion's ``v_cmd`` is the
      command the AV applies. (Keeping the unfiltered one would let the memory stay at speed
      while the filter brakes, and the command jump back up when the filter lets go.)

    :meth:`diagnostics` reports ``v_target`` per AV as ``v_des``, and with ``safety = "eq4"``
    eq. (4)'s ``v_fs`` as ``v_safety`` (none without the filter).

    Args:
        params: a :class:`PISaturationParams` (the paper's values when omitted).
        dt: control step [s], > 0; sets the history length ``round(window / dt)`` (at least 1).

    Raises:
        ValueError: for a ``params`` of another type or a bad ``dt``.
    """

    Params = PISaturationParams
    params: PISaturationParams

    def __init__(self, params: PISaturationParams | None = None, *, dt: float = 0.1) -> None:
        super().__init__(params, dt=dt)
        self.history_len = max(1, int(round(self.params.window / self.dt)))
        """Samples of own speed averaged into ``U``."""
        self._seen = np.zeros(0, dtype=bool)  # slot has appeared
        self._hist = np.zeros((0, self.history_len))  # [m/s] own speeds, ring buffer per slot
        self._head = np.zeros(0, dtype=np.intp)  # next column to write per slot
        self._count = np.zeros(0, dtype=np.intp)  # valid samples per slot
        self._sum = np.zeros(0)  # [m/s] running sum of the stored samples per slot
        self._prev = np.zeros(0)  # [m/s] previous command per slot

    def _grow(self, size: int) -> None:
        """Make room for slots ``0 .. size - 1`` (new slots have no memory)."""
        old = self._seen.size
        if size <= old:
            return
        new = max(size, 2 * old)
        self._seen = np.concatenate((self._seen, np.zeros(new - old, dtype=bool)))
        self._hist = np.concatenate((self._hist, np.zeros((new - old, self.history_len))))
        self._head = np.concatenate((self._head, np.zeros(new - old, dtype=np.intp)))
        self._count = np.concatenate((self._count, np.zeros(new - old, dtype=np.intp)))
        self._sum = np.concatenate((self._sum, np.zeros(new - old)))
        self._prev = np.concatenate((self._prev, np.zeros(new - old)))

    def mean_speed(self, slots: np.ndarray) -> np.ndarray:
        """``U`` [m/s]: mean of the stored own speeds of ``slots`` (NaN for a slot never seen)."""
        slots = np.asarray(slots, dtype=np.intp)
        out = np.full(slots.shape, np.nan)
        known = slots < self._seen.size
        idx = slots[known]
        count = self._count[idx]
        with np.errstate(invalid="ignore", divide="ignore"):
            out[known] = np.where(count > 0, self._sum[idx] / count, np.nan)
        return out

    def step(self, obs: Observation) -> np.ndarray:
        """PI-with-saturation commands [m/s] for the AVs of ``obs``, in ``[0, v_max]``.

        Raises:
            ValueError: if ``obs.slots`` is not one unique non-negative integer per AV.
        """
        v = np.asarray(obs.v, dtype=float)
        n = v.shape[0]
        slots = np.asarray(obs.slots)
        if slots.shape != (n,) or (n and not np.issubdtype(slots.dtype, np.integer)):
            raise ValueError(f"slots has shape {slots.shape} (must be ({n},) integers)")
        slots = slots.astype(np.intp, copy=False)
        if n == 0:
            self._v_des = np.empty(0)
            return self._safe(obs, np.empty(0))
        if slots.min() < 0 or np.unique(slots).size != n:
            raise ValueError("slots must be unique non-negative integers (one per AV)")
        self._grow(int(slots.max()) + 1)

        first = ~self._seen[slots]  # AVs of this step seen for the first time
        if first.any():
            fresh = slots[first]
            self._hist[fresh] = 0.0
            self._head[fresh] = 0
            self._count[fresh] = 0
            self._sum[fresh] = 0.0
            self._prev[fresh] = v[first]
            self._seen[fresh] = True

        # ring buffer: overwrite the oldest sample (0 while not full), keep a running sum
        head = self._head[slots]
        self._sum[slots] += v - self._hist[slots, head]
        self._hist[slots, head] = v
        head = (head + 1) % self.history_len
        self._head[slots] = head
        self._count[slots] = np.minimum(self._count[slots] + 1, self.history_len)
        wrapped = slots[head == 0]  # once per window: an exact sum bounds rounding drift
        if wrapped.size:
            self._sum[wrapped] = self._hist[wrapped].sum(axis=1)
        u = self._sum[slots] / self._count[slots]

        cmd, v_target = pi_saturation_blend(obs.s, v, obs.v_l, u, self._prev[slots], self.params)
        cmd = self._safe(obs, cmd)  # the command the AV applies, also the recursion's memory
        self._prev[slots] = cmd
        self._v_des = v_target
        return cmd
