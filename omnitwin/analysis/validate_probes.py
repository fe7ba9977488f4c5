"""Measurements of ``omnitwin validate`` on the validation cluster: motor step, steady speed,
transient from rest, slip lift and Coulomb force, drift at rest. Each returns a plain dict
(JSON-ready, units in the keys); :mod:`omnitwin.analysis.validate` compares them with budgets.

The cluster (as in tests/test_twin_validation.py): a 1.8 m x 1.6 m floor (33 modules), one
0.8 x 0.4 x 0.2 m, 2 kg box at (0.9, 0.78), settled SETTLE_S at 0 V before each probe.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from omnitwin.engines.freewheel import FreeWheels
from omnitwin.engines.ideal import IdealPlant
from omnitwin.engines.mujoco.cache import compile_cached
from omnitwin.engines.mujoco.plant import MujocoPlant
from omnitwin.engines.plant import BoxBody
from omnitwin.model.floor import Floor
from omnitwin.model.params import ConveyorParams

CLUSTER = Floor(1.8, 1.6)
PACKAGE = BoxBody("box", 0.8, 0.4, 0.2, 2.0, (0.9, 0.78, 0.0))
ONE_MODULE = Floor(0.1, 0.1)
SETTLE_S = 0.2
GRAVITY_M_S2 = 9.81
STEADY_DIRECTIONS_DEG = (0, 60, 120, 180, 240, 300)
TRANSIENT_DIRECTIONS_DEG = (0, 60, 90)
TRANSIENT_SAMPLES_S = (0.01, 0.05, 0.1)
TRANSIENT_SPEED_M_S = 0.3  # no-slip steady speed the transient's voltages aim at
POSITIVE_POWER_W = 1e-3  # friction power above this counts as energy injected by the solver
SLIP_SPEEDS_M_S = (0.5, 1.0, 2.0)
# The slip probe holds the box back with a viscous drag mu = mu_c m g / SLIP_BOX_SPEED_M_S (the
# paper set's own mu = 98 N s/m is this for mu_c = 1), so the rims keep slipping under it at the
# set's own contact friction mu_c; the physical set (mu = 0) would otherwise catch up in 0.1 s.
SLIP_BOX_SPEED_M_S = 0.2
SLIP_RUN_IN_S, SLIP_MEASURE_S = 0.1, 0.4
MOTOR_SAMPLES_S = (0.05, 0.2, 0.5)
DRIFT_S = 5.0
# The no-slip model holds only while the rims' force stays below Coulomb's mu_c m g: with the
# package drag mu of eq. 1 (paper set: 98 N s/m) a box at v needs mu v, so the no-slip probes aim
# at no more than TRACTION_FRACTION of the speed mu_c m g / mu that friction can sustain.
TRACTION_FRACTION = 0.5


def noslip_speed_cap(params: ConveyorParams, fraction: float = TRACTION_FRACTION) -> float:
    """Highest no-slip speed [m/s] the probes drive the 2 kg box at (inf without package drag)."""
    mu = params.friction.package_viscous_n_s_per_m
    return math.inf if mu == 0 else fraction * params.friction.contact_friction * PACKAGE.mass_kg * GRAVITY_M_S2 / mu


def noslip_steady_state(params: ConveyorParams, floor: Floor, wheels: np.ndarray, voltages: np.ndarray) -> np.ndarray:
    """Steady package velocity (2,) [m/s] with the wheels under it rolling without slip (eq. 1-4 at
    steady state; the derivation is in tests/test_twin_validation.py)."""
    m, w = params.motor, params.wheel
    d, a = floor.wheel_drive_xy[wheels], floor.wheel_axle_xy[wheels]
    k_drive = (m.torque_constant_nm_per_a * m.back_emf_v_s_per_rad / m.resistance_ohm + w.axle_damping_nm_s_per_rad) / w.radius_m**2
    lhs = k_drive * d.T @ d + w.roller_drag_n_s_per_m * a.T @ a + params.friction.package_viscous_n_s_per_m * np.eye(2)
    rhs = (m.torque_constant_nm_per_a / (w.radius_m * m.resistance_ohm)) * d.T @ voltages[wheels]
    return np.linalg.solve(lhs, rhs)


def start_in_steady_state(plant: MujocoPlant, voltages: np.ndarray, v_pkg: np.ndarray) -> None:
    """Every wheel turning as if the package rolled on it at v_pkg (2,) [m/s], currents to match."""
    p = plant.params
    omega = plant.floor.wheel_drive_xy @ v_pkg / p.wheel.radius_m
    current = (voltages - p.motor.back_emf_v_s_per_rad * omega) / p.motor.resistance_ohm
    plant.set_state(wheel_speeds_rad_s=omega, wheel_currents_a=current, package_velocities=v_pkg[None])


def _unit(direction_deg: float) -> np.ndarray:
    return np.array([math.cos(math.radians(direction_deg)), math.sin(math.radians(direction_deg))])


def cluster_plant(params: ConveyorParams, step_s: float) -> MujocoPlant:
    """The cluster with its box settled SETTLE_S at 0 V (compiled model from the .mjb cache)."""
    model = compile_cached(CLUSTER, params, [PACKAGE], [])
    plant = MujocoPlant(CLUSTER, params, [PACKAGE], [], step_s, model=model)
    plant.step(np.zeros(CLUSTER.n_wheels), round(SETTLE_S / step_s) * step_s)
    return plant


def motor_step(params: ConveyorParams, step_s: float) -> dict:
    """1 V step on one free wheel: MuJoCo vs the exact solution of eq. 3-4 (zero-order hold) at
    MOTOR_SAMPLES_S; worst relative error of speed and current [%]."""
    plant = MujocoPlant(ONE_MODULE, params, [], [], step_s)
    volts = np.array([1.0, 0.0, 0.0])
    exact = FreeWheels(params)
    errors, elapsed = [], 0.0
    for t in MOTOR_SAMPLES_S:
        plant.step(volts, round(t - elapsed, 9))
        elapsed = t
        _, gamma = exact.discretised(t)
        _, omega, current = gamma  # from rest: x(t) = gamma V
        errors.append(max(abs(plant.wheel_speeds_rad_s()[0] / omega - 1), abs(plant.wheel_currents_a()[0] / current - 1)))
    return {"error_pct": 100 * max(errors), "error_pct_at": dict(zip(map(str, MOTOR_SAMPLES_S), (100 * e for e in errors), strict=True))}


def steady_speed(params: ConveyorParams, step_s: float) -> dict:
    """Box started in the no-slip steady state along six directions, 0.3 s at 1 V amplitude (less
    if that speed exceeds :func:`noslip_speed_cap`):
    worst speed error [%] (mean over the last 2/3 vs the no-slip model), yaw rate [rad/s], height
    ripple [mm]."""
    rows = []
    for deg in STEADY_DIRECTIONS_DEG:
        plant = cluster_plant(params, step_s)
        voltages = CLUSTER.wheel_drive_xy @ _unit(deg)
        wheels = CLUSTER.wheels_under(plant.package_poses(), PACKAGE.size_xy[None])[0]
        v_pred = noslip_steady_state(params, CLUSTER, wheels, voltages)
        scale = min(1.0, noslip_speed_cap(params) / float(np.linalg.norm(v_pred)))
        voltages, v_pred = scale * voltages, scale * v_pred
        start_in_steady_state(plant, voltages, v_pred)
        speeds, heights, yaw = [], [], []
        for _ in range(round(0.3 / step_s)):
            plant.step(voltages, step_s)
            speeds.append(plant.package_velocities()[0])
            heights.append(plant.package_heights_m()[0])
            yaw.append(plant.package_yaw_rates_rad_s()[0])
        v_mean = np.mean(speeds[len(speeds) // 3 :], axis=0)
        rows.append(
            {
                "direction_deg": deg,
                "error_pct": 100 * float(np.linalg.norm(v_mean - v_pred) / np.linalg.norm(v_pred)),
                "yaw_rate_rad_s": float(np.max(np.abs(yaw))),
                "ripple_mm": 1e3 * float(np.ptp(heights)),
                "warnings": plant.warning_count(),
            }
        )
    return {
        "error_pct": max(r["error_pct"] for r in rows),
        "yaw_rate_rad_s": max(r["yaw_rate_rad_s"] for r in rows),
        "ripple_mm": max(r["ripple_mm"] for r in rows),
        "warnings": sum(r["warnings"] for r in rows),
        "directions": rows,
    }


def _transient_one(params: ConveyorParams, step_s: float, deg: float) -> dict:
    u = _unit(deg)
    plant = cluster_plant(params, step_s)
    wheels = CLUSTER.wheels_under(plant.package_poses(), PACKAGE.size_xy[None])[0]
    unit = CLUSTER.wheel_drive_xy @ u
    target = min(TRANSIENT_SPEED_M_S, noslip_speed_cap(params))
    voltages = unit * (target / float(noslip_steady_state(params, CLUSTER, wheels, unit) @ u))
    ideal = IdealPlant(CLUSTER, [params], [[dataclasses.replace(PACKAGE, start_xyyaw=tuple(plant.package_poses()[0]))]], step_s=step_s)  # one member
    samples = {round(t / step_s): t for t in TRANSIENT_SAMPLES_S}
    out: dict = {"direction_deg": deg, "error_pct_at": {}, "friction_power_max_w": -math.inf, "steps_positive_power": 0}
    for k in range(1, max(samples) + 1):
        plant.step(voltages, step_s)
        ideal.step(voltages[None], step_s)
        power = plant.package_friction(0)["power_w"]
        out["friction_power_max_w"] = max(out["friction_power_max_w"], power)
        out["steps_positive_power"] += int(power > POSITIVE_POWER_W)
        if k in samples:
            v_twin, v_ode = float(plant.package_velocities()[0] @ u), float(ideal.package_velocities()[0, 0] @ u)
            out["error_pct_at"][f"{round(1e3 * samples[k])}ms"] = 100 * (v_twin / v_ode - 1)
    out["warnings"] = plant.warning_count()
    return out


def transient_from_rest(params: ConveyorParams, step_s: float) -> dict:
    """Box, wheels and currents at rest, then voltages for a TRANSIENT_SPEED_M_S (at most
    :func:`noslip_speed_cap`) no-slip steady speed along 0, 60 and 90 deg: speed along the direction vs the no-slip ODE (eq. 1-4, the ideal
    engine) at 10, 50, 100 ms [% of the ODE speed, worst direction]; steps (of all directions) with
    friction power above POSITIVE_POWER_W."""
    rows = [_transient_one(params, step_s, deg) for deg in TRANSIENT_DIRECTIONS_DEG]
    worst = {key: max((r["error_pct_at"][key] for r in rows), key=abs) for key in rows[0]["error_pct_at"]}
    return {
        "error_pct_at": worst,
        "steps_positive_power": sum(r["steps_positive_power"] for r in rows),
        "friction_power_max_w": max(r["friction_power_max_w"] for r in rows),
        "warnings": sum(r["warnings"] for r in rows),
        "directions": rows,
    }


def _slip_one(params: ConveyorParams, step_s: float, slip_m_s: float) -> dict:
    mu_c = params.friction.contact_friction
    drag = mu_c * PACKAGE.mass_kg * GRAVITY_M_S2 / SLIP_BOX_SPEED_M_S
    held = dataclasses.replace(params, friction=dataclasses.replace(params.friction, package_viscous_n_s_per_m=drag))
    plant = cluster_plant(held, step_s)
    z_rest = float(plant.package_heights_m()[0])
    rim = slip_m_s + SLIP_BOX_SPEED_M_S * math.cos(math.radians(30))  # box's expected speed along x
    m, w = params.motor, params.wheel
    omega = rim * (CLUSTER.wheel_drive_xy @ _unit(0)) / w.radius_m
    current = w.axle_damping_nm_s_per_rad * omega / m.torque_constant_nm_per_a  # free steady state
    voltages = m.resistance_ohm * current + m.back_emf_v_s_per_rad * omega
    plant.set_state(wheel_speeds_rad_s=omega, wheel_currents_a=current)
    lift, slip, touching, f_sum, n_sum = [], [], 0, 0.0, 0.0
    clearance, normal, traction = [], [], []
    n_skip, n_run = round(SLIP_RUN_IN_S / step_s), round(SLIP_MEASURE_S / step_s)
    for k in range(n_skip + n_run):
        plant.step(voltages, step_s)
        if k < n_skip:
            continue
        c = plant.package_friction(0)
        touching += c["n"] > 0
        f_sum += c["sliding_friction_n"]
        n_sum += c["sliding_normal_n"]
        lift.append(1e3 * (float(plant.package_heights_m()[0]) - z_rest))
        clearance.append(1e3 * max(0.0, plant.package_clearance_m(0)))
        normal.append(c["normal_n"])
        traction.append(c["friction_n"])
        slip.append(float(plant.diagnostics()["slip_m_per_s"][0]))
    return {
        "slip_target_m_s": slip_m_s,
        "slip_mean_m_s": float(np.mean(slip)),
        "lift_mean_mm": float(np.mean(lift)),
        "lift_max_mm": float(np.max(np.abs(lift))),
        "contact_fraction": touching / n_run,
        "friction_ratio": f_sum / (mu_c * n_sum) if n_sum > 0 else float("nan"),
        "clearance_mean_mm": float(np.mean(clearance)),
        "clearance_max_mm": float(np.max(clearance)),
        "normal_over_weight": float(np.mean(normal)) / (PACKAGE.mass_kg * GRAVITY_M_S2),
        "traction_over_coulomb": float(np.mean(traction)) / (mu_c * PACKAGE.mass_kg * GRAVITY_M_S2),
        "warnings": plant.warning_count(),
    }


def slip_lift(params: ConveyorParams, step_s: float) -> dict:
    """Rims slipping 0.5, 1 and 2 m/s under a box held back by a viscous drag (SLIP_BOX_SPEED_M_S):
    worst |z - z_rest| [mm], worst fraction of steps with roller contact, worst |F / (mu_c N) - 1|
    over the contacts sliding > 5 cm/s (1 = exact Coulomb); the true gap to the nearest roller
    (mj_geomDistance, 0 in contact) mean and max [mm]; the time-averaged normal force over the
    weight and traction (summed |friction| of every contact) over mu_c m g, worst |ratio - 1| [%].
    (The vector sum of the friction is lower, 0.8-0.86 of mu_c m g: passive rollers push only
    along their wheel's drive direction, three directions 120 deg apart.)"""
    rows = [_slip_one(params, step_s, s) for s in SLIP_SPEEDS_M_S]
    ratios = [r["friction_ratio"] for r in rows]
    return {
        "lift_max_mm": max(r["lift_max_mm"] for r in rows),
        "contact_fraction_min": min(r["contact_fraction"] for r in rows),
        "friction_ratio_error_pct": 100 * max(abs(x - 1) if math.isfinite(x) else math.inf for x in ratios),
        "clearance_mean_mm": max(r["clearance_mean_mm"] for r in rows),
        "clearance_max_mm": max(r["clearance_max_mm"] for r in rows),
        "normal_error_pct": 100 * max(abs(r["normal_over_weight"] - 1) for r in rows),
        "traction_error_pct": 100 * max(abs(r["traction_over_coulomb"] - 1) for r in rows),
        "warnings": sum(r["warnings"] for r in rows),
        "slips": rows,
    }


def drift_at_rest(params: ConveyorParams, step_s: float) -> dict:
    """Settled box, 0 V for DRIFT_S: planar displacement [um] and yaw change [rad]."""
    plant = cluster_plant(params, step_s)
    p0 = plant.package_poses()[0]
    plant.step(np.zeros(CLUSTER.n_wheels), round(DRIFT_S / step_s) * step_s)
    p1 = plant.package_poses()[0]
    return {"drift_um": 1e6 * float(np.hypot(*(p1[:2] - p0[:2]))), "yaw_rad": float(p1[2] - p0[2]), "warnings": plant.warning_count()}
