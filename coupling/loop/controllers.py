"""The controller of a run, built from its scenario through the controller protocol."""

from __future__ import annotations

import dataclasses
from pathlib import Path

from i24sim.controller.declare import declared
from i24sim.controller.protocol import Controller
from i24sim.controller.registry import controller_class
from i24sim.coupling.execution.paths import resolve_path
from i24sim.scenarios.schema import Scenario, ScenarioError, controller_params


def resolved_params(scenario: Scenario) -> object:
    """The scenario's controller ``Params``, its file paths resolved against the scenario file.

    A field declared with ``param(path=True)`` (e.g. ``circles_rl``'s ``checkpoint``) holding a
    relative path names a file next to the scenario, like every other path of a scenario
    (:func:`~i24sim.coupling.execution.paths.resolve_path`); the controller gets it absolute.
    """
    params = controller_params(scenario)
    if not dataclasses.is_dataclass(params):
        return params
    paths = {
        f.name: str(resolve_path(scenario, value))
        for f in dataclasses.fields(params)
        if declared(f).path and isinstance(value := getattr(params, f.name), str) and value
    }
    return dataclasses.replace(params, **paths) if paths else params


def check_controller_files(scenario: Scenario) -> None:
    """Every file path of the controller's ``Params`` exists (before any SUMO process starts).

    Raises:
        ScenarioError: one line naming ``controller.params.<key>`` and the missing file.
    """
    params = resolved_params(scenario)
    if not dataclasses.is_dataclass(params):
        return
    for f in dataclasses.fields(params):
        value = getattr(params, f.name)
        if declared(f).path and isinstance(value, str) and value and not Path(value).is_file():
            raise ScenarioError(
                f"{scenario.source or 'scenario'}: controller.params.{f.name} = {value}:"
                " file not found"
            )


def make_controller(scenario: Scenario, dt: float) -> Controller:
    """The controller ``controller.kind`` names, constructed as ``Class(params, dt=dt)``.

    Every kind, the paper's ``two_layer`` too, takes its ``Params`` from
    ``[controller.params]`` (validated at load; the two-layer keys may also sit at the top of
    ``[controller]``, see :func:`i24sim.scenarios.checks.normalise_control`), with its file
    paths resolved (:func:`resolved_params`).
    """
    return controller_class(scenario.controller.kind)(resolved_params(scenario), dt=dt)
