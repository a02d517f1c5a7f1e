"""The two-layer controller the coupling calls every step: TSE snapshot plus per-AV memory.

:class:`TwoLayerController` is a :class:`~.protocol.BaseController` like any plug-in: its
``Params`` is :class:`~.params.ControllerParams` (Table III, the guards, the variant and the
deviations), built from the scenario's ``[controller.params]``.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from .kernels import ProfileVersions
from .law import control_law, safety_speed
from .params import DEVIATIONS, ControllerParams
from .protocol import DESIRED_SPEED, SAFETY_SPEED, BaseController, Observation

LEADER_FILTER_KEEP = 0.9  # [-] authors' code: v_l,f <- 0.9 v_l,f + 0.1 v_l each step
"""Weight of the previous filtered leader speed in the authors' exponential filter."""
DESIRED_DECEL_LIMIT = 3.0  # [m/s^2] authors' code: v_des >= v - 3 dt
"""How far below the ego speed ``v_des`` may be, per second of step, in the authors' code."""
DESIRED_ACCEL_LIMIT = 1.5  # [m/s^2] authors' code: v_des <= v + 1.5 dt
"""How far above the ego speed ``v_des`` may be, per second of step, in the authors' code."""
LEADER_ACCEL_WINDOW = 5.0  # [s] authors' code: a_l = min(0, slope of v_l over the last 5 s)
"""Span of filtered leader speeds the authors' code fits the leader acceleration to."""


def slope_weights(n_max: int, dt: float) -> np.ndarray:
    """Least-squares slope weights, row ``n`` for the newest ``n`` of ``n_max`` samples.

    For samples ``y_k`` at times ``k dt`` (``k = 0`` oldest, ``n - 1`` newest) the fitted slope
    is ``sum_k (k - (n-1)/2) y_k / (dt n (n^2 - 1) / 12)``. Column ``j`` is the sample ``j`` steps
    old, so row ``n`` holds ``((n-1)/2 - j) / (dt n (n^2 - 1) / 12)`` for ``j < n`` and 0
    elsewhere; rows 0 and 1 are all zero (no slope from fewer than two samples).
    """
    n = np.arange(n_max + 1, dtype=float)[:, None]
    age = np.arange(n_max, dtype=float)[None, :]
    denom = dt * n * (n * n - 1.0) / 12.0
    with np.errstate(divide="ignore", invalid="ignore"):
        weights = ((n - 1.0) / 2.0 - age) / denom
    weights[(age >= n) | (n < 2.0)] = 0.0
    return weights


class TwoLayerController(BaseController):
    """Two-layer speed-harmonization controller of section II, stepped by the coupling.

    Holds the parameters, the current TSE snapshot (as a precomputed
    :class:`~.kernels.SpeedProfile`) and, for the authors' variant, per-AV memory in numpy arrays
    with one slot per vehicle id. Slots follow the order of ``ids`` in the last call; an id
    missing from a call is forgotten.

    Variants:
        ``"paper"`` (default): exactly eq. (5) via ``command_speed``'s law with the given
        ``a_l``; stateless across steps.

        ``"authors"``: the deviations of the authors' public code, for comparison studies:

        1. leader speed smoothed by an exponential filter,
           ``v_l,f <- 0.9 v_l,f + 0.1 v_l`` (started at the first observed ``v_l``), used in the
           gap regulation and the safety filter;
        2. ``v_des`` limited to ``[v - 3 dt, v + 1.5 dt]`` around the ego speed;
        3. ``a_l`` in eq. (4) not taken from the caller but estimated as
           ``min(0, slope)``, the least-squares slope of the filtered leader speed over the last
           5 s (the newest ``round(5 / dt) + 1`` samples; fewer after a reset, 0 with one sample);
        4. the ``(2 - h)`` ("1 - alpha") term of eq. (1) blends the previous command instead of
           the ego speed (the ego speed on an AV's first step).

        The filter and the history restart when the AV has no leader (``s = inf``), when its
        id is new, and, if ``leader_ids`` is given, when its leader id changes.

    Without a TSE snapshot (before :meth:`set_tse`, or when every segment is NaN) the upper
    layer uses ``v_des = v`` as in ``command_speed``.

    Args:
        params: controller parameters (with ``variant`` and ``deviations``); Table III and the
            paper's variant if omitted.
        dt: control step [s], > 0 (the coupling's 0.1 s).

    Raises:
        ValueError: for a ``params`` that is not a :class:`ControllerParams`, or a bad ``dt``.
    """

    Params = ControllerParams

    def __init__(self, params: ControllerParams | None = None, *, dt: float = 0.1) -> None:
        super().__init__(params, dt=dt)
        p = self.params
        self._deviations = frozenset(DEVIATIONS if p.variant == "authors" else p.deviations)
        self._history_len = int(round(LEADER_ACCEL_WINDOW / self.dt)) + 1
        self._weights = slope_weights(self._history_len, self.dt)
        self.reset()

    # ------------------------------------------------------------------ public interface

    @property
    def variant(self) -> str:
        """``"paper"`` or ``"authors"``."""
        return self.params.variant

    @property
    def deviations(self) -> frozenset[str]:
        """The authors' elements in use (all four for ``variant="authors"``, none for the paper)."""
        return self._deviations

    @property
    def has_tse(self) -> bool:
        """True when the current snapshot has at least one valid segment."""
        profile = self._profiles.current
        return profile is not None and not profile.empty

    @property
    def tracked_ids(self) -> tuple[str, ...]:
        """Ids of the last step, in slot order (the AVs with memory)."""
        return self._ids

    @property
    def last_desired_speed(self) -> np.ndarray:
        """``v_des`` [m/s] used in the last :meth:`step`, one per AV (after rate limiting)."""
        return self._last_v_des

    @property
    def last_safety_speed(self) -> np.ndarray:
        """``v_fs`` of eq. (4) [m/s] in the last :meth:`step`, one per AV (``inf`` without leader).

        Computed on demand from the inputs the law used (the filtered leader speed and the
        estimated ``a_l`` where those elements are on), for an actuation model that must never
        brake more slowly than the safety filter asks.
        """
        if self._last_law_inputs is None:
            return np.empty(0)
        v, s, v_l, a_l = self._last_law_inputs
        with np.errstate(invalid="ignore"):
            v_fs = safety_speed(s, v, v_l, a_l, self.params)
        return np.where(s == np.inf, np.inf, v_fs)

    def reset(self) -> None:
        """Forget the TSE snapshot and all per-AV memory (as freshly constructed)."""
        uniform = self.params.w if self.params.kernel == "uniform" else None
        self._profiles = ProfileVersions(uniform)  # every TSE snapshot / planner profile
        self._ids: tuple[str, ...] = ()
        self._leader_ids: tuple[object, ...] | None = None
        self._last_v_des = np.empty(0)
        self._last_law_inputs: tuple[np.ndarray, ...] | None = None
        self._head = 0  # ring-buffer column of the newest leader-speed sample
        self._alloc(0)

    def set_tse(self, seg_x: np.ndarray, seg_v: np.ndarray) -> None:
        """Store the current TSE snapshot and precompute its speed profile.

        Args:
            seg_x: segment centres ``x_i`` [m], strictly increasing, shape ``(n_seg,)``.
            seg_v: space-mean speeds ``v_i`` [m/s], NaN = missing segment.

        Raises:
            ValueError: for malformed segment arrays (the previous snapshot is kept).
        """
        self._profiles.add(seg_x, seg_v)

    def step(self, obs: Observation) -> np.ndarray:
        """Command speeds ``v_c`` [m/s] of eq. (5) for the AVs of one observation (the protocol)."""
        return self.step_arrays(
            obs.ids, obs.x, obs.v, obs.s, obs.v_l, obs.a_l, obs.leaders, obs.profile
        )

    def diagnostics(self) -> dict[str, np.ndarray]:
        """``v_des`` (eqs. 2-3, after rate limiting) and ``v_fs`` (eq. 4) of the last step [m/s]."""
        return {DESIRED_SPEED: self.last_desired_speed, SAFETY_SPEED: self.last_safety_speed}

    def step_arrays(
        self,
        ids: Sequence[str],
        x: np.ndarray,
        v: np.ndarray,
        s: np.ndarray,
        v_l: np.ndarray,
        a_l: np.ndarray,
        leader_ids: Sequence[object] | None = None,
        profiles: np.ndarray | None = None,
    ) -> np.ndarray:
        """Command speeds for all AVs of one step.

        Args:
            ids: vehicle ids of the AVs, unique, length ``n_av``.
            x: positions ``x_alpha`` on the mainline coordinate [m], shape ``(n_av,)``.
            v: ego speeds ``v_alpha`` [m/s].
            s: bumper-to-bumper gaps ``s_alpha`` [m], ``inf`` where there is no leader.
            v_l: leader speeds ``v_l`` [m/s] (may be NaN where ``s = inf``, must be finite
                elsewhere).
            a_l: leader accelerations ``a_l`` [m/s^2] (may be NaN where ``s = inf``; unused by
                the authors' variant, which estimates it).
            leader_ids: optional leader id per AV (any hashable, e.g. ``""`` for none); the
                authors' variant restarts its leader filter when it changes.
            profiles: optional version of the speed profile each AV holds (the k-th
                :meth:`set_tse` is version k, -1 = none: ``v_des = v``); None: the newest.

        Returns:
            ``v_c`` [m/s] of eq. (5), shape ``(n_av,)``, in ``[0, v_max]``.

        Raises:
            ValueError: if the arrays do not all have length ``len(ids)`` or ids repeat.
        """
        ids = tuple(ids)
        n = len(ids)
        x = np.asarray(x, dtype=float)
        v = np.asarray(v, dtype=float)
        s = np.asarray(s, dtype=float)
        v_l = np.asarray(v_l, dtype=float)
        a_l = np.asarray(a_l, dtype=float)
        for name, arr in (("x", x), ("v", v), ("s", s), ("v_l", v_l), ("a_l", a_l)):
            if arr.shape != (n,):
                raise ValueError(f"{name} has shape {arr.shape} (must be ({n},), one per id)")
        if leader_ids is not None and len(leader_ids) != n:
            raise ValueError(f"leader_ids has length {len(leader_ids)} (must be {n}, one per id)")

        if ids != self._ids:
            self._rebind(ids)
        w, kernel = self.params.w, self.params.kernel
        if self.params.upper == "none":  # no upper layer: cruise at the cap (an ACC)
            v_des = np.full(n, self.params.v_max)
        else:
            v_des = self._profiles.evaluate(
                profiles, x, v, lambda profile, at: profile.desired(at, w, kernel)
            )

        if not self._deviations:
            self._last_v_des = v_des
            self._last_law_inputs = (v, s, v_l, a_l)
            return control_law(v, s, v_l, a_l, v_des, self.params)
        return self._step_authors(v, s, v_l, a_l, v_des, leader_ids)

    # ------------------------------------------------------------------ authors' variant

    def _alloc(self, n: int) -> None:
        """Fresh per-AV arrays for ``n`` slots (no memory in any slot)."""
        self._prev_cmd = np.zeros(n)  # [m/s] previous command
        self._has_prev = np.zeros(n, dtype=bool)
        self._vl_filt = np.zeros(n)  # [m/s] filtered leader speed
        self._count = np.zeros(n, dtype=np.intp)  # valid samples in the leader history
        self._hist = np.zeros((n, self._history_len))  # [m/s] ring buffer of filtered v_l

    def _rebind(self, ids: tuple[str, ...]) -> None:
        """Re-slot the per-AV arrays to ``ids``: keep survivors, start new ids empty."""
        if len(set(ids)) != len(ids):
            raise ValueError("ids must be unique (one per AV)")
        old_slot = {vid: k for k, vid in enumerate(self._ids)}
        src = np.fromiter((old_slot.get(vid, -1) for vid in ids), dtype=np.intp, count=len(ids))
        kept = src >= 0
        old = (self._prev_cmd, self._has_prev, self._vl_filt, self._count, self._hist)
        self._alloc(len(ids))
        self._prev_cmd[kept] = old[0][src[kept]]
        self._has_prev[kept] = old[1][src[kept]]
        self._vl_filt[kept] = old[2][src[kept]]
        self._count[kept] = old[3][src[kept]]
        self._hist[kept] = old[4][src[kept]]
        if self._leader_ids is not None:
            old_leaders = self._leader_ids
            self._leader_ids = tuple(old_leaders[k] if k >= 0 else None for k in src)
        self._ids = ids

    def _step_authors(
        self,
        v: np.ndarray,
        s: np.ndarray,
        v_l: np.ndarray,
        a_l: np.ndarray,
        v_des: np.ndarray,
        leader_ids: Sequence[object] | None,
    ) -> np.ndarray:
        """The law with the selected elements of the authors' code (see the class doc)."""
        dev = self._deviations
        has_leader = (s != np.inf) & np.isfinite(v_l)
        restart = ~has_leader | (self._count == 0)
        if leader_ids is not None:
            leaders = tuple(leader_ids)
            if self._leader_ids is not None and leaders != self._leader_ids:
                changed = np.fromiter(
                    (a != b for a, b in zip(leaders, self._leader_ids, strict=True)),
                    dtype=bool,
                    count=len(leaders),
                )
                restart |= changed
            self._leader_ids = leaders

        # 1. exponential filter of the leader speed, restarted at the raw value
        keep = LEADER_FILTER_KEEP if "leader_filter" in dev else 0.0
        filtered = np.where(restart, v_l, keep * self._vl_filt + (1.0 - keep) * v_l)
        filtered = np.where(has_leader, filtered, 0.0)  # never store NaN
        self._vl_filt = filtered

        # 3. leader acceleration: min(0, least-squares slope of the last 5 s of filtered v_l)
        size = self._history_len
        self._head = (self._head + 1) % size
        self._hist[:, self._head] = filtered
        count = np.where(restart, 1, np.minimum(self._count + 1, size))
        self._count = np.where(has_leader, count, 0)
        newest_first = self._hist[:, (self._head - np.arange(size)) % size]
        slope = np.einsum("ij,ij->i", self._weights[self._count], newest_first)
        a_l_used = np.minimum(0.0, slope) if "accel_slope" in dev else a_l

        # 2. rate limit of the desired speed around the ego speed
        dt = self.dt
        if "vdes_rate_limit" in dev:
            v_des = np.minimum(
                np.maximum(v_des, v - DESIRED_DECEL_LIMIT * dt), v + DESIRED_ACCEL_LIMIT * dt
            )

        # 4. (2 - h) term of eq. (1) blends the previous command
        blend = np.where(self._has_prev, self._prev_cmd, v) if "prev_command" in dev else None
        v_l_used = np.where(has_leader, filtered, v_l)
        v_c = control_law(v, s, v_l_used, a_l_used, v_des, self.params, blend_speed=blend)
        self._last_law_inputs = (v, s, v_l_used, a_l_used)

        self._prev_cmd = v_c.copy()
        self._has_prev[:] = True
        self._last_v_des = v_des
        return v_c
