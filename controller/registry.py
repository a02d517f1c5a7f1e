"""Which controller a scenario's ``controller.kind`` names: a built-in name or a class path.

``kind`` is one of :data:`BUILTIN` or ``"package.module:Class"``, a class following
:mod:`i24sim.controller.protocol`. The module must be importable: installed, on ``PYTHONPATH``,
or a file in the working folder (``my_controller.py`` -> ``"my_controller:MyController"``);
the simulation processes inherit the Python path of the process that starts them.
"""

from __future__ import annotations

import importlib
import os
import sys

from .baselines import FollowerStopper, PISaturation
from .circles_rl import CirclesRL
from .two_layer import TwoLayerController

#: The controllers that ship with i24sim, by ``controller.kind``.
BUILTIN: dict[str, type] = {
    "two_layer": TwoLayerController,
    "follower_stopper": FollowerStopper,
    "pi_saturation": PISaturation,
    "circles_rl": CirclesRL,
}


def controller_class(kind: str) -> type:
    """The class ``kind`` names.

    Raises:
        ValueError: one line, for an unknown name, a module that does not import, a missing
            class, or an object that is not a controller class.
    """
    if kind in BUILTIN:
        return BUILTIN[kind]
    module_name, sep, name = kind.partition(":")
    if not sep or not module_name or not name:
        raise ValueError(
            f"{kind!r} (must be one of {', '.join(BUILTIN)} or a class path 'package.module:Class')"
        )
    try:
        module = _import(module_name)
    except Exception as exc:  # any import failure of user code becomes one line
        raise ValueError(f"{kind!r}: module {module_name} does not import ({exc})") from None
    cls = getattr(module, name, None)
    if not isinstance(cls, type):
        raise ValueError(f"{kind!r}: {module_name} has no class {name}")
    if not callable(getattr(cls, "step", None)) or not callable(getattr(cls, "set_tse", None)):
        raise ValueError(f"{kind!r}: {name} has no step(obs) and set_tse(x, speed) methods")
    return cls


def _import(module_name: str):
    """Import a module, also from the working folder (console scripts do not search it)."""
    try:
        return importlib.import_module(module_name)
    except ModuleNotFoundError as exc:
        cwd = os.getcwd()
        if exc.name != module_name.partition(".")[0] or cwd in sys.path:
            raise
        sys.path.append(cwd)
        return importlib.import_module(module_name)
