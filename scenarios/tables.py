"""The scenario tables: one frozen dataclass per concern, and :class:`Scenario` with its hash.

A scenario file is TOML with one table per concern (``[simulation]``, ``[demand]``,
``[boundary]``, ``[drivers]``, ``[av]``, ``[controller]``, ``[tse]``, ``[planner]``,
``[outputs]``, and for the paper's platoon experiment ``[platoon]`` and ``[lane_changes]``) and
three top-level keys (``name``, ``description``, ``seed``). Every field's range, choices and
unit live next to it (declared with :func:`i24sim.controller.declare.param`, the
declaration the controllers' parameters use too), and a table's rules across fields are named
by its ``_scenario_check``; :mod:`.checks` is generic over both, so adding a knob is adding one
field. Reading files is :mod:`.loader`; :mod:`.schema` is the public face
of all three.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, ClassVar

from i24sim.controller.declare import param
from i24sim.controller.params import ControllerParams

from .checks import (
    TWO_LAYER,
    TWO_LAYER_KEYS,
    Check,
    Normalise,
    build,
    check_control,
    check_demand_table,
    check_lane_changes,
    check_scenario,
    normalise_control,
    set_dotted,
)
from .drivers import DRIVER_MODELS, check_drivers_table, normalise_drivers, preset_keys
from .errors import parameter

SCENARIO_DIR = Path(__file__).resolve().parent

#: Table-valued keys that ``extends`` and a sweep's ``[set]`` replace whole (never key by key).
WHOLE_TABLES = ("on_ramp_vph", "off_ramp_share", "lc", "noise_params", "params")


# ---- one dataclass per concern ------------------------------------------------------------------


@dataclass(frozen=True)
class Simulation:
    """Time and network of a run."""

    step_s: float = param(0.1, lo=0.0, hi=1.0, lo_open=True, unit="s", doc="SUMO step length")
    horizon_s: float = param(
        3600.0, lo=0.0, hi=86400.0, lo_open=True, unit="s", doc="simulated time"
    )
    warmup_s: float = param(
        600.0, lo=0.0, hi=86400.0, unit="s", doc="initial time excluded from scores"
    )
    net: str = param("", doc="network file; empty = the committed I-24 westbound net")
    time_to_teleport_s: float = param(
        300.0, lo=-1.0, hi=3600.0, unit="s", doc="SUMO --time-to-teleport (-1 disables teleports)"
    )
    position_update: str = param(
        "euler",
        choices=("euler", "ballistic"),
        doc="SUMO's position update (--step-method.ballistic): euler x += v' dt (SUMO's"
        " default); ballistic x += (v + v') dt / 2 (the CIRCLES simulator's)",
    )
    gui: bool = param(False, doc="watch in sumo-gui over TraCI (slow)")
    kind: str = param(
        "network",
        choices=("network", "platoon"),
        doc="the I-24 network, or the paper's single-lane platoon behind a replayed leader",
    )


@dataclass(frozen=True)
class Demand:
    """Traffic entering and leaving the network (AM-peak profile)."""

    _scenario_check: ClassVar[Check] = staticmethod(check_demand_table)

    level: str = param(
        "moderate",
        choices=("light", "moderate", "heavy", "custom"),
        doc="calibrated level the numbers below belong to",
    )
    upstream_vph: float = param(
        6000.0, lo=0.0, hi=12000.0, unit="veh/h", doc="peak flow entering at the upstream end"
    )
    on_ramp_vph: dict = param({}, lo=0.0, hi=3000.0, unit="veh/h", doc="peak flow per on-ramp id")
    off_ramp_share: dict = param(
        {}, lo=0.0, hi=0.5, doc="share of passing mainline traffic leaving at each off-ramp"
    )
    profile: list = param(
        [[0.0, 1.0]],
        lo=0.0,
        unit="[s, factor]",
        doc="piecewise-linear (time, factor) multiplying the peak flows",
    )
    depart_speed: str = param(
        "desired", choices=("desired", "max", "avg", "speedLimit", "random"), doc="SUMO departSpeed"
    )
    depart_lane: str = param(
        "best", choices=("best", "free", "random", "allowed", "first"), doc="SUMO departLane"
    )
    profile_step_s: float = param(
        60.0,
        lo=1.0,
        hi=3600.0,
        unit="s",
        doc="flows are piecewise constant over steps of this length",
    )


@dataclass(frozen=True)
class Boundary:
    """The downstream boundary: the AM queue imposed or produced (see docs/congestion.md).

    ``speed_series``: a variable speed limit on the 1-km boundary edge replays a speed series
    (the keys below); ``bottleneck``: the run uses the network continued by the real
    downstream corridor (Haywood Ln on-ramp, Harding Pl interchange), whose merges produce the
    queue from the demand on its ramps (``demand.on_ramp_vph`` / ``off_ramp_share`` of
    ``x57_on``, ``x56_off``, ``x56_on``); the series keys are then unused.
    """

    kind: str = param(
        "none", choices=("none", "speed_series", "bottleneck"), doc="congestion mechanism"
    )
    series: str = param(
        "synthetic", doc="'synthetic' or a CIRCLES trajectory CSV to replay (speed over time)"
    )
    severity: str = param(
        "moderate", choices=("light", "moderate", "heavy"), doc="synthetic series severity"
    )
    start_s: float = param(0.0, lo=0.0, unit="s", doc="time the replay starts")
    update_s: float = param(0.1, lo=0.1, hi=60.0, unit="s", doc="speed-limit update period")
    max_decel: float = param(
        1.5, lo=0.1, hi=9.0, unit="m/s^2", doc="fastest drop of the replayed speed limit"
    )
    max_accel: float = param(
        1.0, lo=0.1, hi=9.0, unit="m/s^2", doc="fastest rise of the replayed speed limit"
    )
    min_speed_ms: float = param(1.0, lo=0.1, hi=40.0, unit="m/s", doc="floor of replayed speeds")
    cruise_ms: float = param(
        0.0, lo=0.0, hi=40.0, unit="m/s",
        doc="synthetic series: speed between slowdowns (0: the severity's)",
    )  # fmt: skip
    interval_s: float = param(
        0.0, lo=0.0, hi=3600.0, unit="s",
        doc="synthetic series: mean time between slowdowns (0: the severity's)",
    )  # fmt: skip


@dataclass(frozen=True)
class Drivers:
    """Human drivers: IDM with Table I and SUMO's lane changing, or the calibrated I-24 driver.

    ``model = "i24_calibrated"`` sets the keys of :data:`.drivers.I24_CALIBRATED` (Wang et al.
    2024); a key given with another value is an error (:mod:`.drivers`).
    """

    _scenario_normalise: ClassVar[Normalise] = staticmethod(normalise_drivers)
    _scenario_check: ClassVar[Check] = staticmethod(check_drivers_table)

    model: str = param(
        "table1",
        choices=DRIVER_MODELS,
        doc="table1: the keys below (defaults: Table I); i24_calibrated: the calibrated I-24"
        " driver (Wang, de Souza, Zhang, Karbowski 2024) sets them; docs/coupling.md",
    )
    car_following: str = param("IDM", choices=("IDM", "EIDM"), doc="SUMO carFollowModel")
    accel: float = param(1.3, lo=0.1, hi=5.0, unit="m/s^2", doc="a, Table I")
    decel: float = param(2.0, lo=0.1, hi=9.0, unit="m/s^2", doc="b, Table I")
    emergency_decel: float = param(9.0, lo=0.1, hi=20.0, unit="m/s^2", doc="physical braking limit")
    tau: float = param(1.0, lo=0.1, hi=5.0, unit="s", doc="T, Table I")
    min_gap: float = param(2.0, lo=0.0, hi=20.0, unit="m", doc="s0, Table I")
    delta: float = param(4.0, lo=1.0, hi=10.0, doc="delta, Table I")
    length: float = param(5.0, lo=1.0, hi=20.0, unit="m", doc="vehicle length")
    speed_factor: str = param(
        "normc(1.05,0.08,0.80,1.25)", doc="SUMO speedFactor distribution (desired speed / limit)"
    )
    lane_change_model: str = param(
        "LC2013", choices=("LC2013", "SL2015"), doc="SUMO laneChangeModel"
    )
    lc: dict = param({}, lo=0.0, hi=100.0, doc="lane-change parameters (lcAssertive, ...)")
    noise: str = param(
        "none",
        choices=("none", "driverstate", "acceleration"),
        doc="acceleration-noise mechanism (acceleration: sqrt(dt) N(0, sigma), Table I)",
    )
    noise_params: dict = param(
        {}, doc="parameters of the noise mechanism (acceleration: sigma [m/s^2], record)"
    )
    action_step_s: float = param(
        0.0, lo=0.0, hi=2.0, unit="s", doc="SUMO actionStepLength (0 = every step)"
    )
    max_speed_ms: float = param(
        0.0, lo=0.0, hi=100.0, unit="m/s",
        doc="SUMO maxSpeed of the humans (0: SUMO's default, 55.55 m/s for passenger cars)",
    )  # fmt: skip


@dataclass(frozen=True)
class AV:
    """Automated vehicles: which vehicles, and how SUMO lets them move."""

    penetration: float = param(0.04, lo=0.0, hi=1.0, doc="p: every round(1/p)-th inserted vehicle")
    lane_change: str = param(
        "native", choices=("native", "strategic", "none"), doc="AV lane-change policy"
    )
    accel: float = param(1.5, lo=0.1, hi=5.0, unit="m/s^2", doc="AV acceleration limit")
    decel: float = param(3.0, lo=0.1, hi=9.0, unit="m/s^2", doc="AV braking limit for commands")
    emergency_decel: float = param(9.0, lo=0.1, hi=20.0, unit="m/s^2", doc="physical braking limit")
    first_index: int = param(
        0,
        lo=0,
        hi=100000,
        doc="insertion index of the first AV (0: the n-th, n = round(1/p); 1: the first counted"
        " vehicle, i.e. directly behind a platoon's leader, as the authors' code)",
    )
    actuation: str = param(
        "first_order",
        choices=("instant", "first_order"),
        doc="how the vehicle executes a speed command: next speed (instant)"
        " or a first-order speed-tracking lag (safety braking of eq. (4) never lagged);"
        " docs/coupling.md",
    )
    actuation_lag_s: float = param(
        0.5, lo=0.0, hi=5.0, lo_open=True, unit="s", doc="first_order: time constant (Rajamani)"
    )
    jerk_limit: float = param(
        0.0, lo=0.0, hi=100.0, unit="m/s^3", doc="first_order: |jerk| bound on tracking, 0 = none"
    )
    leader_accel: str = param(
        "authors",
        choices=("instant", "difference", "authors"),
        doc="a_l given to eq. (4): SUMO's value, (v_l(t) - v_l(t - W)) / W, or min(0, least-"
        "squares slope of v_l over W) as the authors' code",
    )
    leader_accel_window_s: float = param(
        5.0, lo=0.0, hi=60.0, lo_open=True, unit="s", doc="W of leader_accel (authors' code: 5 s)"
    )
    radar_gap_std_m: float = param(0.0, lo=0.0, hi=10.0, unit="m", doc="sensed gap noise (std)")
    radar_speed_std_ms: float = param(
        0.0, lo=0.0, hi=10.0, unit="m/s", doc="sensed relative-speed noise (std)"
    )
    sensing_delay_s: float = param(
        0.0, lo=0.0, hi=5.0, unit="s", doc="age of the leader measurements the law sees"
    )
    safety_braking: str = param(
        "decel",
        choices=("decel", "emergency"),
        doc="braking bound of the controller's commands, eq. (4) included: av.decel (decel), or"
        " av.emergency_decel where eq. (4) asks for more (emergency; comfort at av.decel)",
    )
    aeb: str = param(
        "on",
        choices=("on", "off"),
        doc="automatic emergency braking: brakes up to av.emergency_decel when braking at"
        " av.decel cannot keep av.aeb_margin_m to the leader (required deceleration,"
        " Brannstrom et al. 2010); coupling/av/aeb.py, docs/safety.md",
    )
    aeb_margin_m: float = param(
        2.0, lo=0.0, hi=20.0, unit="m", doc="gap the AEB keeps at standstill (Table I's s0)"
    )


@dataclass(frozen=True)
class Control:
    """The AVs' controller: ``kind`` names it, ``params`` builds its ``Params`` dataclass.

    ``kind`` is ``two_layer`` (the paper's; ``Params`` is
    :class:`~i24sim.controller.params.ControllerParams`, Table III), another built-in, or a class
    path following :mod:`i24sim.controller.protocol` (see :func:`.checks.controller_params`).
    The two-layer keys are also accepted at the top of ``[controller]``, where they sat before
    (:func:`.checks.normalise_control`).

    Attributes:
        unused: the two-layer keys given at the top of ``[controller]`` with another ``kind``:
            ignored by the simulation, but counted by the hash (as they always were). Internal:
            not a key; :meth:`Scenario.to_dict` writes them back at the top of ``[controller]``.
    """

    _scenario_normalise: ClassVar[Normalise] = staticmethod(normalise_control)
    _scenario_check: ClassVar[Check] = staticmethod(check_control)

    kind: str = param(
        TWO_LAYER,
        doc="the controller: two_layer (the paper's), follower_stopper, pi_saturation,"
        " circles_rl (a trained RL policy, its checkpoint in params), or a class path"
        " 'package.module:Class'",
    )
    params: dict = param(
        {},
        doc="parameters of the controller (its Params dataclass; two_layer: the keys"
        " controller.params.*, which may also sit at the top of [controller])",
    )
    unused: dict = field(default_factory=dict, metadata={"internal": True})


@dataclass(frozen=True)
class TSE:
    """Synthetic INRIX-like traffic state estimates from detectors."""

    period_s: float = param(60.0, lo=1.0, hi=3600.0, unit="s", doc="update period")
    delay_s: float = param(0.0, lo=0.0, hi=3600.0, unit="s", doc="publication delay")
    noise_std_ms: float = param(0.0, lo=0.0, hi=20.0, unit="m/s", doc="Gaussian noise std")
    bias_ms: float = param(0.0, lo=-20.0, hi=20.0, unit="m/s", doc="bias added to every speed")
    dropout: float = param(0.0, lo=0.0, hi=1.0, doc="probability a segment is missing")
    segment_length_m: float = param(
        804.67, lo=100.0, hi=5000.0, unit="m", doc="segment length (0.5 mi)"
    )
    feed: str = param(
        "detectors",
        choices=("detectors", "files", "run"),
        doc="TSE from detectors, read from files, or replayed from a run's tse.parquet (open loop)",
    )
    run: str = param(
        "",
        doc="run: a finished run folder whose recorded TSE the AVs get at its publication times"
        " ({seed} = the scenario's seed); docs/coupling.md",
    )
    segments_file: str = param("", doc="files: segment positions (JSON list or CSV column x) [m]")
    speeds_file: str = param(
        "", doc="files: CSV, column time [s] then one speed column per segment"
    )
    x_origin: str = param(
        "leader",
        choices=("leader", "road"),
        doc="files: positions measured from the platoon leader's start or the road's start",
    )
    speed_unit: str = param("m/s", choices=("m/s", "km/h", "mph"), doc="files: unit of the speeds")
    segment_positions: str = param(
        "points",
        choices=("points", "starts"),
        doc="files: positions are the profile's points x_i, or segment starts (INRIX; the "
        "controller gets the centres, the last segment as long as the one before)",
    )
    confidence_file: str = param(
        "", doc="files: optional CSV of confidence per row and segment, same layout as speeds"
    )
    cvalue_file: str = param("", doc="files: optional CSV of INRIX cvalue, same layout as speeds")
    min_confidence: float = param(
        0.0, lo=0.0, hi=100.0, doc="files: speeds of lower confidence are missing (0 = keep all)"
    )


@dataclass(frozen=True)
class Planner:
    """The field test's speed planner (section V, docs/planner.md): profiles, pings, fusion.

    With ``period_s = 0`` there is no planner: each TSE snapshot reaches every AV the step it is
    published (the paper's simulation setup). Otherwise a planner builds a speed profile every
    ``period_s`` from the newest TSE snapshot (``method``: as published, shifted along the
    characteristics by its age, fused with the probes' pings, or both) and broadcasts it; each
    AV receives it ``latency_s`` later unless it is lost. The fusion and the prediction are the
    adaptive smoothing method (Treiber & Helbing 2002; data fusion: Treiber, Kesting & Wilson
    2011) with the parameters below.
    """

    period_s: float = param(
        0.0, lo=0.0, hi=3600.0, unit="s",
        doc="planner update period; 0 = no planner (snapshots go to the AVs as published)",
    )  # fmt: skip
    latency_s: float = param(
        0.0, lo=0.0, hi=600.0, unit="s", doc="time from a planner update to the AVs' receipt"
    )
    loss: float = param(
        0.0, lo=0.0, hi=1.0, doc="probability that an AV misses a broadcast profile"
    )
    max_age_s: float = param(
        0.0, lo=0.0, hi=86400.0, unit="s",
        doc="an AV drops a profile older than this and drives without one (0 = never)",
    )  # fmt: skip
    method: str = param(
        "none",
        choices=("none", "prediction", "fusion", "both"),
        doc="profile: the TSE as published, predicted over its age, fused with pings, or both",
    )
    ping_period_s: float = param(
        1.0, lo=0.1, hi=60.0, unit="s", doc="probe ping period (the field test's 1 Hz)"
    )
    probe_share: float = param(
        0.0, lo=0.0, hi=1.0, doc="share of human vehicles that also ping (connected vehicles)"
    )
    gps_noise_m: float = param(0.0, lo=0.0, hi=100.0, unit="m", doc="ping position noise (std)")
    speed_noise_ms: float = param(0.0, lo=0.0, hi=10.0, unit="m/s", doc="ping speed noise (std)")
    grid_m: float = param(
        100.0, lo=10.0, hi=1000.0, unit="m", doc="cell of the predicted and fused fields"
    )
    free_speed_kmh: float = param(
        80.0, lo=1.0, hi=200.0, unit="km/h",
        doc="ASM: propagation speed of free-flow patterns (Treiber & Helbing 2002)",
    )  # fmt: skip
    wave_speed_kmh: float = param(
        18.0, lo=1.0, hi=50.0, unit="km/h",
        doc="ASM: upstream speed of congested patterns (I-24 MOTION: 18-21 km/h, Ji et al. 2024)",
    )  # fmt: skip
    crossover_kmh: float = param(
        60.0, lo=1.0, hi=200.0, unit="km/h",
        doc="ASM: speed between free and congested (V_c, Treiber & Helbing 2002)",
    )  # fmt: skip
    crossover_width_kmh: float = param(
        20.0, lo=0.1, hi=100.0, unit="km/h",
        doc="ASM: width of the free/congested transition (Delta V, Treiber & Helbing 2002)",
    )  # fmt: skip
    sigma_m: float = param(
        600.0, lo=10.0, hi=10000.0, unit="m", doc="ASM: spatial smoothing (Treiber & Helbing 2002)"
    )
    tau_s: float = param(
        66.0, lo=1.0, hi=3600.0, unit="s", doc="ASM: temporal smoothing (1.1 min, idem)"
    )
    tse_weight: float = param(
        1.0, lo=0.0, hi=1e6,
        doc="fusion: weight of one TSE segment value relative to one ping (GASM source weight)",
    )  # fmt: skip


@dataclass(frozen=True)
class Platoon:
    """The paper's single-lane platoon behind a replayed leader (``simulation.kind = platoon``)."""

    leader: str = param("synthetic", doc="'synthetic' or a CIRCLES trajectory CSV (Time, Velocity)")
    severity: str = param(
        "moderate", choices=("light", "moderate", "heavy"), doc="synthetic leader severity"
    )
    leader_seed: int = param(1, lo=0, hi=2**31 - 1, doc="synthetic leader seed")
    duration_s: float = param(600.0, lo=1.0, hi=86400.0, unit="s", doc="synthetic leader duration")
    followers: int = param(200, lo=1, hi=5000, doc="vehicles behind the leader (section III-B)")
    initial_gap: str = param(
        "time_gap",
        choices=("time_gap", "idm_equilibrium"),
        doc="initial gaps: initial_time_gap_s x the leader's speed (footnote 1), or IDM's",
    )
    initial_time_gap_s: float = param(
        2.0, lo=0.0, hi=10.0, lo_open=True, unit="s", doc="initial gap / leader speed (footnote)"
    )
    speed_limit_ms: float = param(
        45.0, lo=1.0, hi=80.0, unit="m/s", doc="road speed limit = IDM v0 (Table I)"
    )
    upstream_margin_m: float = param(
        100.0, lo=0.0, hi=10000.0, unit="m", doc="road before the last follower"
    )
    downstream_margin_m: float = param(
        500.0, lo=50.0, hi=10000.0, unit="m", doc="road beyond the leader's last position"
    )


@dataclass(frozen=True)
class LaneChanges:
    """Stochastic cut-ins and cut-outs in the platoon (section IV-E); see docs/platoon.md."""

    _scenario_check: ClassVar[Check] = staticmethod(check_lane_changes)

    enabled: bool = param(False, doc="insert vehicles into large gaps and remove vehicles")
    cut_in_slow: list = param(
        [1.9e-2, -8.975e-4, 1.002e-4],
        doc="cut-in probability [% per 0.1 s] = c0 + c1 s + c2 s^2 (gap s [m]), leader slow",
    )
    cut_in_fast: list = param(
        [-5.068e-3, 1.347e-3, 8.912e-6],
        doc="as cut_in_slow, leader faster than split_speed_ms",
    )
    cut_out: list = param(
        [-8.98e-3, 8.763e-3, -2.1e-4],
        doc="cut-out probability [% per 0.1 s] = c0 + c1 v + c2 v^2 (leader speed v [m/s])",
    )
    split_speed_ms: float = param(
        25.0, lo=0.0, hi=80.0, unit="m/s", doc="leader speed separating the cut-in fits"
    )
    cut_in_scale: float = param(1.0, lo=0.0, hi=100.0, doc="multiplies every cut-in probability")
    cut_out_scale: float = param(1.0, lo=0.0, hi=100.0, doc="multiplies every cut-out probability")
    balance_gain: float = param(
        10.0, lo=0.0, hi=1000.0, doc="k: rates x exp(-k x relative gain/loss of vehicles)"
    )
    min_gap_m: float = param(
        1.0, lo=0.0, hi=100.0, unit="m", doc="least gap either side of a cut-in"
    )
    min_time_gap_s: float = param(
        0.5, lo=0.0, hi=10.0, unit="s", doc="least time gap either side of a cut-in"
    )
    gap_ratio_mean: float = param(
        0.439, lo=0.0, hi=1.0, doc="where in the admissible range the cut-in lands (mean)"
    )
    gap_ratio_std: float = param(0.2175, lo=0.0, hi=10.0, doc="... (standard deviation)")


@dataclass(frozen=True)
class Outputs:
    """What a run writes."""

    fcd: bool = param(True, doc="write SUMO's FCD (parquet)")
    fcd_period_s: float = param(0.1, lo=0.0, hi=60.0, unit="s", doc="FCD period (0 = every step)")
    fcd_share: float = param(
        1.0, lo=0.0, hi=1.0, doc="share of vehicles with an FCD device (a deterministic sample)"
    )
    report: bool = param(True, doc="write report.md after a paired run")


@dataclass(frozen=True)
class Scenario:
    """One resolved scenario.

    Attributes:
        name: short name (not part of the hash).
        description: free text (not part of the hash).
        seed: SUMO and noise seed (not part of the hash: runs are keyed by hash + seed).
        source: the file it was loaded from (not part of the hash).
    """

    _scenario_check: ClassVar[Check] = staticmethod(check_scenario)

    name: str = param("scenario")
    description: str = param("")
    seed: int = param(1, lo=0, hi=2**31 - 1)
    simulation: Simulation = field(default_factory=Simulation)
    demand: Demand = field(default_factory=Demand)
    boundary: Boundary = field(default_factory=Boundary)
    drivers: Drivers = field(default_factory=Drivers)
    av: AV = field(default_factory=AV)
    controller: Control = field(default_factory=Control)
    tse: TSE = field(default_factory=TSE)
    planner: Planner = field(default_factory=Planner)
    outputs: Outputs = field(default_factory=Outputs)
    platoon: Platoon = field(default_factory=Platoon)
    lane_changes: LaneChanges = field(default_factory=LaneChanges)
    source: str = field(default="", compare=False, metadata={"internal": True})

    def to_dict(self) -> dict[str, Any]:
        """Plain nested dict (JSON/TOML-able) of every field (loads back to an equal scenario).

        ``controller`` is ``{"kind", "params"}`` and, with another kind, the ignored two-layer
        keys of the old placement at its top (:attr:`Control.unused`).
        """
        out = dataclasses.asdict(self)
        out["controller"] = {**out["controller"].pop("unused"), **out["controller"]}
        return out

    @property
    def hash(self) -> str:
        """Stable 16-hex-digit hash of everything that changes the simulation."""
        content = self.to_dict()
        for key in ("name", "description", "seed", "source"):
            content.pop(key)
        content["controller"] = _control_hash_content(content["controller"])
        _omit_unused(content)
        blob = json.dumps(content, sort_keys=True, separators=(",", ":"), default=str)
        return hashlib.sha256(blob.encode()).hexdigest()[:16]

    def with_overrides(self, overrides: Mapping[str, Any], origin: str = "") -> Scenario:
        """A copy with dotted-key overrides applied (validated like a file).

        ``origin`` starts the error messages (default: the caller's ``overrides`` parameter).
        """
        origin = origin or parameter("overrides")
        raw = self.to_dict()
        raw.pop("source")
        if "drivers.model" in overrides:  # a new model: its preset, not the old model's values
            for key in preset_keys():
                raw["drivers"].pop(key)
        for key, value in overrides.items():
            table, _, name = key.partition(".")
            if table == "controller" and name in TWO_LAYER_KEYS:  # the old placement wins
                raw["controller"]["params"].pop(name, None)
            set_dotted(raw, key, value, origin)
        return dataclasses.replace(build(Scenario, raw, origin, ""), source=self.source)


#: Keys added after runs were first keyed by their hash, and the value that reproduces the runs
#: from before the key existed: left out of the hash while at that value, so those scenarios keep
#: their hash (and their runs). Where the default is another value (the AV's actuation and
#: leader sensing), a scenario at the default is a different simulation and has a new hash.
_ADDED_KEYS: dict[tuple[str, str], Any] = {
    ("av", "first_index"): 0,
    ("drivers", "model"): "table1",
    ("drivers", "max_speed_ms"): 0.0,
    ("boundary", "cruise_ms"): 0.0,
    ("boundary", "interval_s"): 0.0,
    ("av", "actuation"): "instant",
    ("av", "actuation_lag_s"): 0.5,
    ("av", "jerk_limit"): 0.0,
    ("av", "leader_accel"): "instant",
    ("av", "leader_accel_window_s"): 5.0,
    ("av", "radar_gap_std_m"): 0.0,
    ("av", "radar_speed_std_ms"): 0.0,
    ("av", "sensing_delay_s"): 0.0,
    ("av", "safety_braking"): "decel",
    ("av", "aeb"): "off",
    ("av", "aeb_margin_m"): 2.0,
    ("controller", "deviations"): [],
    ("controller", "upper"): "tse",
    ("controller", "kind"): "two_layer",
    ("controller", "params"): {},
    ("simulation", "kind"): "network",
    ("simulation", "position_update"): "euler",
    ("tse", "feed"): "detectors",
    ("tse", "segments_file"): "",
    ("tse", "run"): "",
    ("tse", "speeds_file"): "",
    ("tse", "x_origin"): "leader",
    ("tse", "speed_unit"): "m/s",
    ("tse", "segment_positions"): "points",
    ("tse", "confidence_file"): "",
    ("tse", "cvalue_file"): "",
    ("tse", "min_confidence"): 0.0,
    **{("planner", f.name): f.default for f in dataclasses.fields(Planner)},
}
#: Tables added after runs were keyed by their hash: left out while every key is at its default.
_ADDED_TABLES = ("planner",)
#: Tables that only the platoon uses (a network run ignores them).
_PLATOON_TABLES = ("platoon", "lane_changes")


def _control_hash_content(table: dict[str, Any]) -> dict[str, Any]:
    """The ``[controller]`` content the hash has always seen (before ``[controller.params]``).

    Every two-layer key at its value (the defaults of ``ControllerParams``, then the keys
    given), ``kind``, and ``params`` (the given keys of another kind's ``Params``; ``{}`` for
    two_layer). ``_omit_unused`` then drops what is at the value of runs from before.
    """
    kind = table["kind"]
    two_layer = {f.name: f.default for f in dataclasses.fields(ControllerParams)}
    given = table["params"] if kind == TWO_LAYER else table
    two_layer.update({k: v for k, v in given.items() if k in TWO_LAYER_KEYS})
    two_layer["deviations"] = list(two_layer["deviations"])
    return {**two_layer, "kind": kind, "params": {} if kind == TWO_LAYER else table["params"]}


def _omit_unused(content: dict[str, Any]) -> None:
    """Drop what cannot change this scenario's simulation from its hash content (in place)."""
    if content["simulation"]["kind"] == "network":
        for table in _PLATOON_TABLES:
            content.pop(table, None)
    for (table, key), default in _ADDED_KEYS.items():
        if content.get(table, {}).get(key, object()) == default:
            content[table].pop(key)
    for table in _ADDED_TABLES:
        if not content.get(table, True):
            content.pop(table)
