"""The pose controller (controllers/pose.py) built from a scenario and a parameter set.

The controller's drive model is the parameter set's motors and wheels (eq. 3-4), its traction the
roller-package friction mu_c, its drive limits the same combined limits the drive applies
(omnitwin/sim/drive.py), so it plans inside what the drive will let through.
"""

from __future__ import annotations

import numpy as np

from controllers.avoidance import ObstacleBoxes
from controllers.pose import PoseController, PosePackage, PoseParams, PoseSettings
from controllers.traction import WheelMotorModel
from omnitwin.model.params import ConveyorParams
from omnitwin.scenario.schema import Scenario
from omnitwin.sim.drive import combine_limits

POSE_COMPATIBLE = ("pose", "none")  # the kinds a pose scenario's packages may have


def uses_pose(scenario: Scenario) -> bool:
    return any(p.controller == "pose" for p in scenario.packages) or (scenario.feed is not None and scenario.feed.controller == "pose")


def wheel_motor_model(scenario: Scenario, params: ConveyorParams) -> WheelMotorModel:
    limits = combine_limits(scenario.limits, params.drive)
    m, w, f = params.motor, params.wheel, params.friction
    return WheelMotorModel(
        resistance_ohm=m.resistance_ohm,
        inductance_h=m.inductance_h,
        back_emf_v_s_per_rad=m.back_emf_v_s_per_rad,
        torque_constant_nm_per_a=m.torque_constant_nm_per_a,
        wheel_radius_m=w.radius_m,
        wheel_inertia_kg_m2=w.inertia_kg_m2,
        axle_damping_nm_s_per_rad=w.axle_damping_nm_s_per_rad,
        contact_friction=f.contact_friction,
        max_voltage_v=limits.max_voltage_v,
        max_rim_speed_m_per_s=limits.max_rim_speed_m_per_s,
        max_rim_accel_m_per_s2=limits.max_rim_accel_m_per_s2,
        package_drag_n_s_per_m=f.package_viscous_n_s_per_m,
    )


def rim_speed_cap_m_per_s(scenario: Scenario, params: ConveyorParams) -> float:
    """The rim speed [m/s] the pose controller plans with: the tighter of the drive's speed limit
    and its voltage limit times k_v (controllers/traction.py), else the planner's default."""
    return wheel_motor_model(scenario, params).rim_speed_cap_m_per_s(PoseParams().default_rim_speed_cap_m_per_s)


def build_pose_controller(scenario: Scenario, params: ConveyorParams) -> PoseController:
    """One PoseController for every package: "pose" packages track, "none" ones are avoided."""
    kinds = {p.controller for p in scenario.packages} - set(POSE_COMPATIBLE)
    if kinds:
        raise ValueError(f"a scenario with pose packages cannot also have {', '.join(sorted(kinds))} packages")
    packages = [
        PosePackage(p.trajectory if p.controller == "pose" else None, (p.body.length_m, p.body.width_m), p.body.mass_kg, p.yaw) for p in scenario.packages
    ]
    obstacles = ObstacleBoxes(
        np.array([o.start_xyyaw for o in scenario.obstacles], dtype=float).reshape(-1, 3),
        np.array([[o.length_m, o.width_m] for o in scenario.obstacles], dtype=float).reshape(-1, 2),
    )
    controller = PoseController(packages, scenario.floor, PoseSettings(scenario.control_period_s, wheel_motor_model(scenario, params)), obstacles)
    for i, p in enumerate(scenario.packages):
        if p.fed:
            controller.release(i)  # parked until the feed releases it
    return controller
