"""Two-layer speed-harmonization controller of the seed paper (section II), in pure numpy.

Read next to the paper: eq. (1) :func:`target_speed`, eqs. (2)-(3) :func:`desired_speed` (on the
profile of :func:`speed_profile`), the gap-regulation term :func:`gap_regulation`, eq. (4)
:func:`safety_speed`, eq. (5) :func:`command_speed`. :class:`TwoLayerController`
(:mod:`.two_layer`) is the stateful controller the coupling calls every step; its
``variant="authors"`` reproduces the authors' code. :mod:`.protocol` is the interface every
controller the coupling runs follows (``Observation`` in, speed commands out); :mod:`.declare`
declares and checks every parameter (the controllers', the scenario tables', the network
facts'); :mod:`.registry` resolves ``controller.kind`` to a class, :mod:`.baselines` holds
Stern et al. (2018)'s reference controllers, :mod:`.circles_rl` the CIRCLES consortium's trained
RL cruise controller (its stable-baselines3 checkpoint read without PyTorch by :mod:`.sb3`), and
:mod:`.safety` puts eq. (4)'s safety filter on any controller's command (``safety = "eq4"``).
Every function is vectorised over the AVs of a step (arrays of shape ``(n_av,)``).
"""

from .baselines import FollowerStopper, PISaturation
from .circles_rl import CirclesRL, CirclesRLParams
from .declare import Param, ParamError, check_fields, param
from .kernels import KERNELS, ProfileVersions, SpeedProfile, desired_speed, speed_profile
from .law import command_speed, gap_regulation, safety_speed, target_speed, time_gap
from .params import DEVIATIONS, VARIANTS, WINDOW_LENGTH, ControllerParams
from .protocol import (
    DESIRED_SPEED,
    SAFETY_SPEED,
    BaseController,
    Controller,
    NoParams,
    Observation,
)
from .safety import SAFETY_LAYERS, SafetyLayer
from .two_layer import TwoLayerController, slope_weights

__all__ = [
    "DESIRED_SPEED",
    "DEVIATIONS",
    "KERNELS",
    "SAFETY_LAYERS",
    "SAFETY_SPEED",
    "VARIANTS",
    "WINDOW_LENGTH",
    "BaseController",
    "CirclesRL",
    "CirclesRLParams",
    "Controller",
    "ControllerParams",
    "FollowerStopper",
    "NoParams",
    "Observation",
    "PISaturation",
    "Param",
    "ParamError",
    "ProfileVersions",
    "SafetyLayer",
    "SpeedProfile",
    "TwoLayerController",
    "check_fields",
    "command_speed",
    "desired_speed",
    "gap_regulation",
    "param",
    "safety_speed",
    "slope_weights",
    "speed_profile",
    "target_speed",
    "time_gap",
]
