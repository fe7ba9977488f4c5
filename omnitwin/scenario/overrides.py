"""Overrides of a scenario's keys, applied to its TOML data before validation.

A run spec (omnitwin/sim/executor.py) and a sweep's varied keys name scenario keys with dots
(``"sensing.noise_std_m"``, ``"packages.*.mass_kg"``); :func:`load_with_overrides` sets them in
the file's data and validates the result exactly as if it were written in the file. The key
``"controller"`` (:data:`CONTROLLER_KEY`) is not a scenario key: it switches every tracked package
(:func:`omnitwin.scenario.schema.with_controller`), or names your own controller.
"""

from __future__ import annotations

import copy
import tomllib
from collections.abc import Mapping
from dataclasses import replace
from pathlib import Path
from typing import Any

from omnitwin.model.params import parameter_set
from omnitwin.scenario.limits import check_engine_limits
from omnitwin.scenario.load import Scenario, ScenarioError, load_scenario, parse_scenario, with_controller
from omnitwin.scenario.schema import SWITCHABLE_CONTROLLERS, is_controller_reference

CONTROLLER_KEY = "controller"  # not a scenario key: switches every tracked package (scenario.schema.with_controller)


def _set(node: Any, parts: list[str], value: Any, done: str, key: str, path: Path) -> None:
    def fail(reason: str) -> ScenarioError:
        return ScenarioError(path, key, reason)

    part, rest = parts[0], parts[1:]
    here = f"{done}.{part}" if done else part
    if isinstance(node, list):
        if part == "*":
            if not node:
                raise fail(f"{done} has no entries for '*' to match")
            for i in range(len(node)):
                if rest:
                    _set(node[i], rest, value, f"{done}[{i}]", key, path)
                else:
                    node[i] = copy.deepcopy(value)
            return
        if not part.isdigit() or int(part) >= len(node):
            raise fail(f"{done} is a list of {len(node)}: use '*' or an index 0..{len(node) - 1}, got {part!r}")
        if rest:
            _set(node[int(part)], rest, value, f"{done}[{part}]", key, path)
        else:
            node[int(part)] = copy.deepcopy(value)
        return
    if not isinstance(node, dict):
        raise fail(f"{done} is a value, not a table")
    if part == "*":
        raise fail(f"'*' needs a list of tables, and {done or 'the top level'} is a table")
    if not rest:
        node[part] = copy.deepcopy(value)
        return
    if part not in node:
        node[part] = {}  # a table the file leaves out ([sensing] with defaults only)
    _set(node[part], rest, value, here, key, path)


def apply_overrides(data: dict, overrides: Mapping[str, Any], path: str | Path) -> dict:
    """A copy of the scenario's TOML data with each dotted key set. ``*`` matches every entry of
    an array of tables (``packages.*.mass_kg``), a number one entry (``packages.0.mass_kg``).
    A key that cannot be placed raises ScenarioError(path, key, reason); one that can but is not
    a scenario key is rejected by the scenario's own validation, which lists the valid keys."""
    out = copy.deepcopy(data)
    for key, value in overrides.items():
        parts = key.split(".")
        if not all(parts):
            raise ScenarioError(path, key, "empty part in the dotted key")
        _set(out, parts, value, "", key, Path(path))
    return out


def load_with_overrides(path: str | Path, overrides: Mapping[str, Any], engine: str | None = None) -> Scenario:
    """load_scenario, with overrides applied to the file's data before validation. The key
    "controller" (fstc, pid or pose) switches every tracked package and the feed afterwards."""
    path = Path(path)
    overrides = dict(overrides)
    controller = overrides.pop(CONTROLLER_KEY, None)
    scenario = load_scenario(path)  # the file itself: readable, TOML, valid
    if overrides:
        scenario = parse_scenario(apply_overrides(tomllib.loads(path.read_text("utf-8")), overrides, path), path)
    scenario = _switched(scenario, controller, path)
    if engine is not None:
        check_engine_limits(scenario, engine)
    return scenario


def _switched(scenario: Scenario, controller: Any, path: Path) -> Scenario:
    if controller is not None:
        if not isinstance(controller, str) or (controller not in SWITCHABLE_CONTROLLERS and not is_controller_reference(controller)):
            valid = ", ".join(SWITCHABLE_CONTROLLERS)
            raise ScenarioError(path, CONTROLLER_KEY, f"unknown controller {controller!r}; valid: {valid}, or your own as module:attr or file.py:attr")
        scenario = with_controller(scenario, controller)  # every tracked package and the feed: no mix is left
    return scenario


LOADED_OVERRIDES = ("duration_s", "seed", "parameter_set", CONTROLLER_KEY)  # what a loaded scenario takes


def loaded_with_overrides(scenario: Scenario, overrides: Mapping[str, Any], engine: str | None) -> Scenario:
    """A loaded scenario with the overrides it can take (LOADED_OVERRIDES); others need its file."""
    unknown = sorted(set(overrides) - set(LOADED_OVERRIDES))
    if unknown:
        raise ScenarioError(scenario.path, unknown[0], f"a loaded scenario takes only {', '.join(LOADED_OVERRIDES)}; give the file's path for other overrides")
    s = scenario.with_overrides(seed=overrides.get("seed"), duration_s=overrides.get("duration_s"))
    if overrides.get("parameter_set") is not None:
        s = replace(s, parameter_set=parameter_set(overrides["parameter_set"]).name)
    s = _switched(s, overrides.get(CONTROLLER_KEY), s.path)
    if engine is not None:
        check_engine_limits(s, engine)
    return s
