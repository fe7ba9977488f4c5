"""The public Python API: a scenario file in, your controller's actions, metrics out.

Everything a user needs is re-exported by ``omnitwin`` (``omnitwin.__all__``); the rest of the
package may move between versions.
"""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np

from omnitwin.io.recording import RerunRecorder
from omnitwin.model.params import PARAMETER_SETS, parameter_set
from omnitwin.scenario.limits import check_engine_limits
from omnitwin.scenario.load import ENGINES, load_scenario
from omnitwin.scenario.members import member_scenario
from omnitwin.scenario.schema import Scenario
from omnitwin.sim import runner

RECORD_HZ = 50.0  # rate of the recording's fast signals [Hz], as `omnitwin run` records


class Simulation(runner.Simulation):
    """B ensemble members of one scenario on one engine, stepped by your controller.

    Arguments:
        scenario: a scenario file (path) or a loaded :class:`Scenario`.
        engine: ``"mujoco"`` (the twin: boxes on real roller contact) or ``"ideal"`` (eq. 1-4).
        params: ``"paper"`` or ``"physical"``; default the scenario's own ``parameter_set``.
        members: B, the ensemble members run side by side: member k > 0 moves every start within
            +-2 mm and +-1 deg and draws its own sensing noise; member 0 is the file as written.
        first_member: the first member's index (members first_member .. first_member + B - 1).
        duration_s: the run's length [s]; default the scenario's.
        record: a ``.rrd`` path: each member's run is recorded there (``NAME.mK.rrd`` for B > 1).
        threads: twin members stepped at once (``mj_step`` releases the GIL); default 2 on the
            twin, 1 on the ideal engine.

    Use::

        with Simulation("scenarios/paper/fstc_case1.toml", engine="ideal") as sim:
            obs = sim.reset()
            while not obs.done.all():
                obs = sim.step(PackageCommands(3.0 * (obs.reference_xy - obs.poses[..., :2])))
            print(sim.metrics()[0]["packages"][0]["rms_error_m"])

    ``reset() -> Observation`` starts every member afresh at step 0; ``step(action) -> Observation``
    applies one :class:`PackageCommands` or :class:`WheelVoltages` for all members and advances
    one control period; ``metrics() -> list[dict]`` gives one metrics dict per member, the same as
    ``omnitwin run`` writes to ``metrics.json``; ``close()`` releases the engines. ``info`` is the
    :class:`ControllerInfo` a controller's ``reset`` takes; ``run(controller)`` does the whole loop.
    Same scenario, seed and member: the same result, bit for bit, on one machine.
    """

    def __init__(
        self,
        scenario: str | Path | Scenario,
        *,
        engine: str = "mujoco",
        params: str | None = None,
        members: int = 1,
        first_member: int = 0,
        duration_s: float | None = None,
        record: str | Path | None = None,
        threads: int | None = None,
    ) -> None:
        if engine not in ENGINES:
            raise ValueError(f"unknown engine {engine!r}; valid: {', '.join(ENGINES)}")
        for name, value, low in (("members", members, 1), ("first_member", first_member, 0), ("threads", 1 if threads is None else threads, 1)):
            if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < low:
                raise ValueError(f"{name} must be an integer >= {low}, got {value!r}")
        if params is not None and (not isinstance(params, str) or params not in PARAMETER_SETS):
            raise ValueError(f"unknown parameter set {params!r}; valid: {', '.join(PARAMETER_SETS)}")
        base = scenario if isinstance(scenario, Scenario) else load_scenario(scenario, engine=engine)
        if duration_s is not None:
            period = base.control_period_s
            number = not isinstance(duration_s, bool) and isinstance(duration_s, int | float | np.integer | np.floating)
            if not number or not math.isfinite(duration_s) or duration_s < period:
                raise ValueError(f"duration_s must be a finite time of at least one control period ({period:g} s), got {duration_s!r}")
            base = base.with_overrides(duration_s=float(duration_s))
        if params is not None:
            base = replace(base, parameter_set=parameter_set(params).name)
        check_engine_limits(base, engine)
        scenarios = [member_scenario(base, first_member + b) for b in range(members)]
        recorders = None
        if record is not None:
            path = Path(record)

            def recorders(b: int) -> tuple[RerunRecorder, ...]:
                member_path = path if members == 1 else path.with_name(f"{path.stem}.m{first_member + b}{path.suffix}")
                return (RerunRecorder(member_path, RECORD_HZ),)

        super().__init__(scenarios, engine, recorders=recorders, threads=threads if threads is not None else (2 if engine == "mujoco" else 1))
