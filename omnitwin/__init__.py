"""omnitwin: a physics-based digital twin of an omnidirectional conveyor.

The public API is ``__all__``; everything else may move between versions. Names load on first
use, so ``import omnitwin`` (and the ``omnitwin`` command's start) stays cheap.

* :class:`Simulation`: B ensemble members of a scenario on the twin or the ideal engine, stepped
  by your controller: ``reset() -> Observation``, ``step(action) -> Observation``, ``metrics()``.
* :class:`Controller`: the protocol of a control law, ``reset(info)`` and ``__call__(obs) -> action``;
  :class:`ControllerInfo` is what ``reset`` gets, :class:`Observation` what a call gets.
* Actions: :class:`PackageCommands` (eq. 16's u_c per package, optional yaw term) or
  :class:`WheelVoltages` (one voltage per motor).
* Many runs: :class:`RunSpec` (one run) and :func:`run_many` (a list of them, on processes or Ray),
  returning :class:`RunOutcome`.
* :func:`load_scenario`: a scenario file, checked (exit-2 style errors as :class:`ScenarioError`).
"""

from __future__ import annotations

import importlib
from typing import Any

__version__ = "0.1.0"

_EXPORTS = {
    "Simulation": "omnitwin.api",
    "Observation": "omnitwin.sim.api",
    "ControllerInfo": "omnitwin.sim.api",
    "Controller": "omnitwin.sim.api",
    "PackageCommands": "omnitwin.sim.api",
    "WheelVoltages": "omnitwin.sim.api",
    "RunSpec": "omnitwin.sim.executor",
    "RunOutcome": "omnitwin.sim.executor",
    "run_many": "omnitwin.sim.many",
    "load_scenario": "omnitwin.scenario.load",
    "Scenario": "omnitwin.scenario.schema",
    "ScenarioError": "omnitwin.scenario.schema",
}

__all__ = [
    "Controller",
    "ControllerInfo",
    "Observation",
    "PackageCommands",
    "RunOutcome",
    "RunSpec",
    "Scenario",
    "ScenarioError",
    "Simulation",
    "WheelVoltages",
    "load_scenario",
    "run_many",
]


def __getattr__(name: str) -> Any:
    if name in _EXPORTS:
        value = getattr(importlib.import_module(_EXPORTS[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'omnitwin' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted([*globals(), *__all__])
