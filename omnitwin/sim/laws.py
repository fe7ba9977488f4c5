"""The scenario's own control laws for B members: FSTC with FICA, PID, or pose (a :class:`Controller`).

``build_controller`` puts every FSTC and PID member of one floor into one ConveyorController (a
member axis); ``ScenarioControllers`` is what ``run_scenario`` and ``run_batch`` drive a
:class:`omnitwin.sim.runner.Simulation` with.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from controllers.conveyor import ControllerConfig, ControllerSettings, ControlOutput, ConveyorController, MemberSlots, Obstacles
from controllers.pid import PidParams
from omnitwin.model.footprints import FootprintIndex
from omnitwin.model.params import ConveyorParams
from omnitwin.scenario.schema import Scenario
from omnitwin.sim.api import Action, ControllerInfo, Observation, WheelVoltages
from omnitwin.sim.pose import PoseController, build_pose_controller, uses_pose


def pid_params(scenario: Scenario, params: ConveyorParams, mass_kg: float) -> PidParams:
    """SIMC PID gains for a package of mass_kg [kg]: its lag is m / mu (eq. 1), its own."""
    mu = params.friction.package_viscous_n_s_per_m
    lag_s = mass_kg / mu if mu > 0 else 0.0
    return PidParams.simc(params.rim_speed_per_volt_m_per_s, lag_s, scenario.control_period_s, scenario.pid_closed_loop_time_constant_s)


def controller_settings(scenario: Scenario, params: ConveyorParams) -> ControllerSettings:
    """The scenario's FSTC and PID settings: PID gains per package, each from its own mass."""
    pid = {i: pid_params(scenario, params, p.body.mass_kg) for i, p in enumerate(scenario.packages) if p.controller == "pid"}
    default_pid = pid_params(scenario, params, scenario.packages[0].body.mass_kg) if scenario.packages else None
    return ControllerSettings(scenario.control_period_s, params.rim_speed_per_volt_m_per_s, fstc=scenario.fstc, pid=default_pid, pid_overrides=pid)


def build_controller(scenarios: Sequence[Scenario], params: Sequence[ConveyorParams]) -> ConveyorController:
    """The FSTC and PID laws of B members of one floor (none on the pose controller), as one ConveyorController."""
    floor = scenarios[0].floor
    configs = [[ControllerConfig(p.controller, p.trajectory, (p.body.length_m, p.body.width_m), p.fica, p.feedforward) for p in s.packages] for s in scenarios]
    settings = [controller_settings(s, p) for s, p in zip(scenarios, params, strict=True)]
    obstacles = [Obstacles(np.array([o.start_xyyaw[:2] for o in s.obstacles]).reshape(-1, 2), np.array([o.width_m for o in s.obstacles])) for s in scenarios]
    half = max((0.5 * float(np.hypot(p.body.length_m, p.body.width_m)) for s in scenarios for p in s.packages), default=0.5)
    controller = ConveyorController(configs, FootprintIndex(floor, half), floor.wheel_drive_xy, settings, obstacles)
    for b, s in enumerate(scenarios):
        for i, p in enumerate(s.packages):
            if p.fed:
                controller.release(b, i)  # parked until the feed releases it
    return controller


class ScenarioControllers:
    """The scenario's own control laws (FSTC with FICA, PID or pose) for B members, as a
    :class:`Controller`. ``reset`` builds them afresh: one PoseController per pose member, and one
    ConveyorController for the other members of each obstacle count; a call steps them.
    ``outputs[b]`` keeps member b's last ControlOutput (reference, FICA, sliding surface) for the
    log; ``members[b]`` is what member b's continuous feed assigns packages to."""

    def __init__(self, scenarios: Sequence[Scenario], params: Sequence[ConveyorParams]) -> None:
        self.scenarios, self.params = list(scenarios), list(params)
        self.members: list[MemberSlots | PoseController] = []
        self.outputs: list[ControlOutput | None] = []
        self._poses: list[tuple[int, PoseController]] = []
        self._groups: list[tuple[np.ndarray, ConveyorController]] = []

    def reset(self, info: ControllerInfo) -> None:
        pairs = list(zip(self.scenarios, self.params, strict=True))
        self._poses = [(b, build_pose_controller(s, p)) for b, (s, p) in enumerate(pairs) if uses_pose(s)]
        groups: dict[int, list[int]] = {}
        for b, (s, _) in enumerate(pairs):
            if not uses_pose(s):
                groups.setdefault(len(s.obstacles), []).append(b)
        self._groups = [(np.array(rows), build_controller([self.scenarios[b] for b in rows], [self.params[b] for b in rows])) for rows in groups.values()]
        members: dict[int, MemberSlots | PoseController] = dict(self._poses)
        for rows, controller in self._groups:
            members.update({int(b): controller.member(j) for j, b in enumerate(rows)})
        self.members = [members[b] for b in range(len(pairs))]
        self.outputs = [None] * len(pairs)

    def __call__(self, obs: Observation) -> Action:
        for b, c in self._poses:
            if not obs.done[b]:
                self.outputs[b] = c.update(obs.time_s, obs.poses[b])
        for rows, controller in self._groups:
            for b, out in zip(rows, controller.update(obs.time_s, obs.poses[rows]), strict=True):
                if not obs.done[b]:
                    self.outputs[b] = out
        return WheelVoltages(np.stack([np.zeros(obs.floor.n_wheels) if o is None else o.wheel_voltages_v for o in self.outputs]))
