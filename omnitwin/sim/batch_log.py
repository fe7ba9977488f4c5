"""The run log of a batch: runner._Log's arrays with a leading member axis, written once per step.

``result(m, ...)`` gives member m's RunResult with the arrays, shapes and dtypes run_scenario's
log would hold, assembled by run_log.result_from_arrays as a single run's are.
"""

from __future__ import annotations

import numpy as np

from controllers.conveyor import BatchControlOutput
from omnitwin.scenario.schema import Scenario
from omnitwin.sim.run_log import RunContext, RunResult, result_from_arrays, wheel_slots_per_package


class BatchLog:
    def __init__(self, scenarios: list[Scenario], steps: int) -> None:
        b, n = len(scenarios), len(scenarios[0].packages)
        self.slots = [wheel_slots_per_package(s) for s in scenarios]
        slots = max(self.slots)
        self.b, self.n = b, n
        self.scenarios = scenarios
        self.a = {
            "t": np.full(steps, 0.0),
            "true": np.full((b, steps, n, 3), 0.0),
            "meas": np.full((b, steps, n, 3), 0.0),
            "ref": np.full((b, steps, n, 2), 0.0),
            "err": np.full((b, steps, n, 2), 0.0),
            "sig": np.full((b, steps, n, 2), 0.0),
            "cmd": np.full((b, steps, n, 2), 0.0),
            "adj": np.full((b, steps, n, 2), 0.0),
            "gain": np.full((b, steps, n), 0.0),
            "defl": np.full((b, steps, n), 0.0),
            "vel": np.full((b, steps, n, 2), 0.0),
            "under": np.full((b, steps, n), 0, dtype=np.int64),
            "wheel_ids": np.full((b, steps, n, slots), -1, dtype=np.int32),
            "commanded_v": np.full((b, steps, n, slots), 0.0, dtype=np.float32),
            "applied_v": np.full((b, steps, n, slots), 0.0, dtype=np.float32),
            "wheels_under_count": np.full((b, steps, n), 0, dtype=np.int64),
        }

    def record(self, k: int, t: float, true, measured, control: BatchControlOutput, applied_v: np.ndarray, velocity, under_count, running) -> None:
        a = self.a
        a["t"][k] = t
        for name, value in (
            ("true", true),
            ("meas", measured),
            ("ref", control.reference_xy),
            ("err", control.error_xy),
            ("sig", control.sigma_xy),
            ("cmd", control.command_xy),
            ("adj", control.adjusted_xy),
            ("gain", control.fica_gain),
            ("defl", control.fica_deflection_rad),
            ("vel", velocity),
            ("under", control.wheel_set_sizes),
            ("wheels_under_count", under_count),
        ):
            a[name][:, k] = value
        # each package's owned wheels in ascending order, the first `slots` of them (as _Log.record)
        owner = control.wheel_owner
        member, wheel = np.nonzero(owner >= 0)
        key = member * self.n + owner[member, wheel]
        order = np.argsort(key, kind="stable")
        key, member, wheel = key[order], member[order], wheel[order]
        counts = np.bincount(key, minlength=self.b * self.n)
        rank = np.arange(len(key)) - (np.cumsum(counts) - counts)[key]
        keep = rank < a["wheel_ids"].shape[3]
        member, wheel, package, rank = member[keep], wheel[keep], (key % self.n)[keep], rank[keep]
        a["wheel_ids"][member, k, package, rank] = wheel
        a["commanded_v"][member, k, package, rank] = control.wheel_voltages_v[member, wheel]
        a["applied_v"][member, k, package, rank] = applied_v[member, wheel]

    def result(self, m: int, count: int, context: RunContext, aborted: str | None, wall_time_s: float) -> RunResult:
        slots = self.slots[m]
        arr = {name: v[:count] if name == "t" else v[m, :count] for name, v in self.a.items()}
        for name in ("wheel_ids", "commanded_v", "applied_v"):
            arr[name] = np.ascontiguousarray(arr[name][..., :slots])
        arr["diagnostics"] = {"wheels_under_count": arr.pop("wheels_under_count")}
        return result_from_arrays(context, arr, aborted, wall_time_s, plant_warnings=0)
