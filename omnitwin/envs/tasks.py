"""Tasks of the environments: a scenario file, or a seeded generator of starts and 4th-order
Bezier curves within the floor, built as an ordinary scenario (the same loader checks both).

Generated tasks (:func:`generated_scenario`): a 10 x 10 m floor (0.5 m margin, as the paper's), a
0.8 x 0.4 m, 2 kg box starting at rest at a uniform point of [1, 9]^2 m with a uniform yaw in
[-pi/2, pi/2]; its curve ends 2 to 6 m away in a uniform direction (clipped into [1, 9]^2), the
three inner control points lie on the chord plus N(0, 1 m) per axis (clipped into [0.8, 9.2]^2,
so by the convex hull property the curve stays on the floor), and it is run at a uniform
0.3 to 0.8 m/s mean speed. The task lasts the curve's duration plus SETTLE_S.

Splits: task seed s of split "train" draws from ``SeedSequence(s, spawn_key=(0,))``, of split
"heldout" from ``spawn_key=(1,)``: two disjoint streams, so no seed of the training split
reproduces a held-out task. :data:`HELD_OUT_SEEDS` are the held-out tasks of the report.

Options (noise, latency, faults, drive limits) are scenario keys: ``scenario_keys`` is a dict of
top-level scenario tables merged over the task's own, e.g. ``{"sensing": {"noise_std_m": 0.005,
"latency_s": 0.04}, "faults": {"dead_wheels": [12]}, "limits": {"max_voltage_v": 24.0}}``.
"""

from __future__ import annotations

import tomllib
from pathlib import Path
from typing import Any

import numpy as np

from omnitwin.model.trajectory import DRAW_POINTS, BezierTrajectory
from omnitwin.scenario.load import parse_scenario
from omnitwin.scenario.schema import Scenario, ScenarioError

SPLITS = ("train", "heldout")
HELD_OUT_SEEDS = (0, 1, 2)  # of split "heldout": the three generator tasks no training run sees
FLOOR_M = 10.0
EDGE_M = 1.0  # starts and ends at least this far inside the floor
INNER_EDGE_M = 0.8  # inner control points at least this far inside
SETTLE_S = 3.0  # a task lasts its curve's duration plus this


def merge_keys(data: dict, overrides: dict | None) -> dict:
    """data with the tables of overrides merged in, one level deep (a table's keys replace)."""
    out = dict(data)
    for key, value in (overrides or {}).items():
        out[key] = {**out.get(key, {}), **value} if isinstance(value, dict) and isinstance(out.get(key), dict) else value
    return out


def generated_task(seed: int, split: str = "train") -> dict:
    """The scenario dict of generated task `seed` of `split` (module docstring)."""
    if split not in SPLITS:
        raise ValueError(f"unknown split {split!r}; valid: {', '.join(SPLITS)}")
    rng = np.random.default_rng(np.random.SeedSequence(int(seed), spawn_key=(SPLITS.index(split),)))
    lo, hi = EDGE_M, FLOOR_M - EDGE_M
    start = rng.uniform(lo, hi, 2)
    heading = rng.uniform(-np.pi, np.pi)
    end = np.clip(start + rng.uniform(2.0, 6.0) * np.array([np.cos(heading), np.sin(heading)]), lo, hi)
    inner = start + np.outer(np.arange(1, 4) / 4.0, end - start) + rng.normal(0.0, 1.0, (3, 2))
    points = np.vstack([start, np.clip(inner, INNER_EDGE_M, FLOOR_M - INNER_EDGE_M), end])
    yaw = rng.uniform(-np.pi / 2, np.pi / 2)
    speed = rng.uniform(0.3, 0.8)
    length = BezierTrajectory(tuple(map(tuple, points)), 1.0).length_m(DRAW_POINTS)
    curve_s = round(max(length / speed, 1.0), 2)
    return {
        "name": f"track_{split}_{int(seed)}",
        "description": f"generated Track-v0 task {int(seed)} of split {split}",
        "duration_s": round(curve_s + SETTLE_S, 2),
        "seed": int(seed),
        "parameter_set": "paper",
        "control_period_s": 0.01,
        "physics_step_s": 0.002,
        "floor": {"width_m": FLOOR_M, "height_m": FLOOR_M, "margin_m": 0.5},
        "sensing": {"noise_std_m": 0.0},
        "packages": [
            {
                "name": "P1",
                "size_m": [0.8, 0.4, 0.2],
                "mass_kg": 2.0,
                "start": [float(start[0]), float(start[1]), float(yaw)],
                "trajectory": [[float(x), float(y)] for x, y in points],
                "trajectory_duration_s": curve_s,
                "controller": "none",
            }
        ],
    }


def read_scenario_file(path: str | Path) -> dict:
    """A scenario file's TOML as a dict (errors as ScenarioError, FILE: KEY: REASON)."""
    p = Path(path)
    try:
        return tomllib.loads(p.read_text(encoding="utf-8"))
    except OSError as exc:
        raise ScenarioError(p, "(file)", f"cannot read: {exc.strerror or exc}") from None
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise ScenarioError(p, "(file)", f"not valid TOML: {exc}") from None


def build_task(data: dict, path: Path, scenario_keys: dict | None, params: str | None) -> Scenario:
    """The checked Scenario of a task dict with its option keys and parameter set applied."""
    merged = merge_keys(data, scenario_keys)
    if params is not None:
        merged["parameter_set"] = params
    return parse_scenario(merged, path)


class TaskSource:
    """Where an environment's tasks come from: one scenario file (every reset the same task) or
    the generator (each reset draws a task seed from the env's np_random, or takes
    ``options["task_seed"]``)."""

    def __init__(self, scenario: str | Path | None, split: str, scenario_keys: dict | None, params: str | None, duration_s: float | None = None) -> None:
        if split not in SPLITS:
            raise ValueError(f"unknown split {split!r}; valid: {', '.join(SPLITS)}")
        number = isinstance(duration_s, int | float | np.integer | np.floating) and not isinstance(duration_s, bool)
        if duration_s is not None and (not number or not 0 < duration_s < np.inf):
            raise ValueError(f"duration_s must be a finite time > 0 [s], got {duration_s!r}")
        self.split, self.scenario_keys, self.params, self.duration_s = split, scenario_keys, params, duration_s
        self.path = Path(scenario) if scenario is not None else None
        self.fixed: Scenario | None = None
        if scenario_keys is not None and not isinstance(scenario_keys, dict):
            raise ValueError(f"scenario_keys must be a dict of scenario tables, got {type(scenario_keys).__name__}")
        if self.path is not None:
            self.fixed = self._length(build_task(read_scenario_file(self.path), self.path, scenario_keys, params))
        else:  # the keys and the parameter set are checked now, on a task of the split, not at the first reset
            self._length(build_task(generated_task(0, split), Path(f"<{split} task 0>"), scenario_keys, params))

    def _length(self, task: Scenario) -> Scenario:
        """The task run for duration_s (its curves keep their own durations), as Simulation's duration_s."""
        return task if self.duration_s is None else task.with_overrides(duration_s=self.duration_s)

    def task(self, rng: np.random.Generator, options: dict[str, Any] | None) -> Scenario:
        if self.fixed is not None:
            return self.fixed
        seed = (options or {}).get("task_seed")
        seed = int(rng.integers(0, 2**31 - 1)) if seed is None else int(seed)
        return self._length(build_task(generated_task(seed, self.split), Path(f"<{self.split} task {seed}>"), self.scenario_keys, self.params))
