"""Vehicle types, ids and SUMO modes every part of a run agrees on (a leaf module)."""

from __future__ import annotations

from xml.sax.saxutils import quoteattr

from i24sim.scenarios.drivers import av_inherited
from i24sim.scenarios.schema import AV, Drivers, Scenario

HUMAN_TYPE = "human"
AV_TYPE = "av"

#: SUMO speed mode for AVs (bit field, TraCI docs "speed mode"). 30 = 0b11110:
#: bit0 OFF  - no SUMO safe-speed check: the paper's safety filter, eq. (4), keeps AVs safe,
#:             so a failure of it shows up as a collision instead of being masked;
#: bit1 ON   - regard the AV type's maximum acceleration;
#: bit2 ON   - regard the AV type's maximum deceleration (commands cannot brake harder);
#: bit3 ON   - regard right of way at junctions; bit4 ON - brake for red lights (none here).
AV_SPEED_MODE = 30
#: Speed mode when the AV bounds its braking itself (:func:`av_speed_mode`): 26 = 30 without
#: bit 2, so SUMO does not clip braking at the AV type's ``decel``; the actuation model bounds it
#: instead (comfort at ``decel``; the AEB and, with ``av.safety_braking = "emergency"``, the
#: safety filter down to ``emergencyDecel``).
AV_SPEED_MODE_OWN_BRAKING = 26


def brakes_itself(av: AV) -> bool:
    """Whether the AV may brake beyond ``av.decel`` (an AEB, or the safety filter's braking)."""
    return av.aeb != "off" or av.safety_braking == "emergency"


def av_speed_mode(av: AV) -> int:
    """SUMO speed mode of the AVs of ``[av]``."""
    return AV_SPEED_MODE_OWN_BRAKING if brakes_itself(av) else AV_SPEED_MODE


#: SUMO lane-change modes (bit field, TraCI docs "lane change mode") per AV policy.
#: native 1621: SUMO default (strategic, cooperative, speed gain, keep right; respect others);
#: strategic 1537: only the changes the route needs (strategic), no discretionary ones;
#: none 1536: no lane changes at all (AVs are then only drawn from mainline-through traffic).
AV_LANE_CHANGE_MODES = {"native": 1621, "strategic": 1537, "none": 1536}

LEADER_ID = "leader"
"""Vehicle id of the platoon leader."""
LEADER_TYPE = "leader"
"""Vehicle type of the platoon leader (never counted by the AV fleet)."""
CUTIN_TYPE = "human_lc"
"""Vehicle type of vehicles inserted by the lane-change model (IDM like ``human``, not
counted by the AV fleet, so cut-ins do not shift which followers are AVs)."""


def av_drivers(scenario: Scenario) -> Drivers:
    """The ``[drivers]`` values the AV type inherits (Table I's under every ``drivers.model``).

    The AV type's own values are ``[av]``'s accel, decel and emergencyDecel; it inherits
    carFollowModel, tau, minGap, delta, length, speedFactor, laneChangeModel and the ``lc``
    parameters (:func:`i24sim.scenarios.drivers.av_inherited`).
    """
    return av_inherited(scenario.drivers)


def vtype_xml(type_id: str, scenario: Scenario, av: bool) -> str:
    """The ``<vType>`` element of a human (``[drivers]``, its model's preset) or AV type.

    The human type carries ``[drivers]`` as resolved (``drivers.model = "i24_calibrated"``: the
    calibrated driver, with its maxSpeed); the AV type ``[av]``'s own limits and
    :func:`av_drivers`.
    """
    d = av_drivers(scenario) if av else scenario.drivers
    a = scenario.av
    attrs = {
        "id": type_id,
        "vClass": "passenger",
        "carFollowModel": d.car_following,
        "accel": a.accel if av else d.accel,
        "decel": a.decel if av else d.decel,
        "emergencyDecel": a.emergency_decel if av else d.emergency_decel,
        "tau": d.tau,
        "minGap": d.min_gap,
        "delta": d.delta,
        "length": d.length,
        "speedFactor": d.speed_factor,
        "laneChangeModel": d.lane_change_model,
        "color": "red" if av else "white",
    }
    if d.max_speed_ms > 0 and not av:
        attrs["maxSpeed"] = d.max_speed_ms
    if d.action_step_s > 0 and not av:
        attrs["actionStepLength"] = d.action_step_s
    attrs.update(d.lc)
    body = " ".join(f"{k}={quoteattr(str(v))}" for k, v in attrs.items())
    params = []
    if d.noise == "driverstate" and not av:
        params.append('        <param key="has.driverstate.device" value="true"/>')
        params += [
            f'        <param key="device.driverstate.{k}" value="{v}"/>'
            for k, v in d.noise_params.items()
        ]
    if not params:
        return f"    <vType {body}/>"
    return "\n".join([f"    <vType {body}>", *params, "    </vType>"])
