"""Ensemble members of a scenario.

Member 0 is the scenario exactly as written: its inputs and its camera-noise stream are those of
a plain run (``default_rng(seed)``), bit for bit. Member k > 0 is a deterministic perturbation
drawn from (seed, k): ``SeedSequence([seed, k])`` spawns two streams, the first moves every
package's start by a uniform offset within +-2 mm in x and y and +-1 degree in yaw, the second is
the member's own camera-noise stream (used only where the scenario has noise). Obstacles, paths,
faults and parameters are the same for every member.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from omnitwin.scenario.schema import Scenario

START_POSITION_SPREAD_M = 0.002  # uniform within +- this, per axis
START_YAW_SPREAD_RAD = math.radians(1.0)  # uniform within +- this


def _streams(seed: int, member: int) -> tuple[np.random.SeedSequence, np.random.SeedSequence]:
    starts, noise = np.random.SeedSequence([seed, member]).spawn(2)
    return starts, noise


def camera_rng(seed: int, member: int) -> np.random.Generator:
    """The camera-noise generator of one member (member 0: the plain run's ``default_rng(seed)``)."""
    if member == 0:
        return np.random.default_rng(seed)
    return np.random.default_rng(_streams(seed, member)[1])


def member_scenario(scenario: Scenario, member: int) -> Scenario:
    """The scenario as ensemble member ``member`` (0: unchanged). Parked feed slots keep their starts."""
    if member < 0:
        raise ValueError(f"member must be >= 0, got {member}")
    if member == 0:
        return replace(scenario, member=0) if scenario.member != 0 else scenario
    rng = np.random.default_rng(_streams(scenario.seed, member)[0])
    offsets = rng.uniform(-1.0, 1.0, size=(len(scenario.packages), 3)) * [START_POSITION_SPREAD_M, START_POSITION_SPREAD_M, START_YAW_SPREAD_RAD]
    packages = []
    for spec, (dx, dy, dyaw) in zip(scenario.packages, offsets, strict=True):
        if spec.fed:
            packages.append(spec)
            continue
        x, y, yaw = spec.body.start_xyyaw
        packages.append(replace(spec, body=replace(spec.body, start_xyyaw=(float(x + dx), float(y + dy), float(yaw + dyaw)))))
    return replace(scenario, packages=tuple(packages), member=member)
