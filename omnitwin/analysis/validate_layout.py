"""Measurements of ``omnitwin validate`` across modules: transfer of a box from module to module,
and the window layout against the full layout (see :mod:`omnitwin.engines.mujoco.plant`)."""

from __future__ import annotations

import math

import numpy as np

from omnitwin.analysis.validate_probes import noslip_speed_cap, noslip_steady_state, start_in_steady_state
from omnitwin.engines.mujoco.plant import MujocoPlant
from omnitwin.engines.mujoco.window import window_margin_m
from omnitwin.engines.plant import BoxBody
from omnitwin.model.floor import Floor
from omnitwin.model.params import ConveyorParams, DriveLimits

TRANSFER_FLOOR = Floor(3.0, 1.0)  # 34 modules in a strip
TRANSFER_PACKAGE = BoxBody("box", 0.8, 0.4, 0.2, 2.0, (0.6, 0.47, 0.0))
TRANSFER_DISTANCE_M = 1.5  # about four module pitches; the run lasts this distance at the no-slip speed
TRANSFER_MAX_S = 15.0
SMOOTHING_S = 0.02  # moving average: the speed kept, not the judder of one roller hand-over
LAYOUT_FLOOR = Floor(3.0, 1.6)  # 51 modules, full layout still cheap
LAYOUT_PACKAGE = BoxBody("box", 0.6, 0.4, 0.2, 2.0, (0.45, 0.8, 0.0))
LAYOUT_CONTROL_S = 0.01
LAYOUT_PATH_M = 2.0  # the comparison runs until the box has travelled this far
LAYOUT_SPEED_M_S = 0.8  # no-slip steady speed of the voltages (at most the traction cap below)
LAYOUT_TRACTION_FRACTION = 0.8  # a different physics (slip, hops) would not compare layouts
LAYOUT_TURN_RAD, LAYOUT_TURN_PERIOD_S = 0.6, 2.0  # heading = TURN sin(2 pi t / PERIOD)


def transfer(params: ConveyorParams, step_s: float) -> dict:
    """Box started in the no-slip steady state along +x on a strip (1 V, or the speed
    :func:`noslip_speed_cap`), for TRANSFER_DISTANCE_M at that speed: worst deviation of its
    smoothed speed from the no-slip speed [%], distance travelled [m]."""
    floor, pkg = TRANSFER_FLOOR, TRANSFER_PACKAGE
    plant = MujocoPlant(floor, params, [pkg], [], step_s)
    plant.step(np.zeros(floor.n_wheels), round(0.2 / step_s) * step_s)
    voltages = floor.wheel_drive_xy @ np.array([1.0, 0.0])
    wheels = floor.wheels_under(plant.package_poses(), pkg.size_xy[None])[0]
    v_pred = noslip_steady_state(params, floor, wheels, voltages)
    scale = min(1.0, noslip_speed_cap(params) / float(np.linalg.norm(v_pred)))
    voltages, v_pred = scale * voltages, scale * v_pred
    start_in_steady_state(plant, voltages, v_pred)
    speeds = []
    duration_s = min(TRANSFER_MAX_S, TRANSFER_DISTANCE_M / float(np.linalg.norm(v_pred)))
    for _ in range(round(duration_s / step_s)):
        plant.step(voltages, step_s)
        speeds.append(np.linalg.norm(plant.package_velocities()[0]))
    window = max(1, round(SMOOTHING_S / step_s))
    smooth = np.convolve(speeds, np.ones(window) / window, mode="valid")
    return {
        "speed_deviation_pct": 100 * float(np.max(np.abs(smooth / np.linalg.norm(v_pred) - 1))),
        "distance_m": float(plant.package_poses()[0, 0] - pkg.start_xyyaw[0]),
        "predicted_speed_m_s": float(np.linalg.norm(v_pred)),
        "duration_s": duration_s,
        "warnings": plant.warning_count(),
    }


def _turning_voltages(floor: Floor, scale_v: float, t_s: float) -> np.ndarray:
    heading = LAYOUT_TURN_RAD * math.sin(2 * math.pi * t_s / LAYOUT_TURN_PERIOD_S)
    return scale_v * (floor.wheel_drive_xy @ np.array([math.cos(heading), math.sin(heading)]))


def window_vs_full(params: ConveyorParams, step_s: float) -> dict:
    """The same open-loop run in both layouts (the window's pool sized as a run's): box from rest, heading swinging +-LAYOUT_TURN_RAD,
    until it has travelled LAYOUT_PATH_M: worst difference of the package poses [m] (position)
    and [rad] (yaw), wheel speeds [rad/s] at the end, path length [m]."""
    floor, pkg = LAYOUT_FLOOR, LAYOUT_PACKAGE
    margin = window_margin_m(params, DriveLimits(), LAYOUT_CONTROL_S, step_s)  # the pool a run on this set gets (sim/member.make_plant)
    plants = [MujocoPlant(floor, params, [pkg], [], step_s, layout=layout, window_margin_m=margin) for layout in ("full", "window")]
    wheels = floor.wheels_under(np.array([pkg.start_xyyaw]), pkg.size_xy[None])[0]
    unit = floor.wheel_drive_xy @ np.array([1.0, 0.0])
    speed = min(LAYOUT_SPEED_M_S, noslip_speed_cap(params, LAYOUT_TRACTION_FRACTION))
    scale = speed / float(noslip_steady_state(params, floor, wheels, unit)[0])
    max_s = 3 * LAYOUT_PATH_M / speed
    path, pos_diff, yaw_diff, t = 0.0, 0.0, 0.0, 0.0
    last = plants[0].package_poses()[0, :2].copy()
    while path < LAYOUT_PATH_M and t < max_s:
        v = _turning_voltages(floor, scale, t)
        for plant in plants:
            plant.step(v, LAYOUT_CONTROL_S)
        t += LAYOUT_CONTROL_S
        full, window = (p.package_poses()[0] for p in plants)
        pos_diff = max(pos_diff, float(np.hypot(*(full[:2] - window[:2]))))
        yaw_diff = max(yaw_diff, abs(float(full[2] - window[2])))
        path += float(np.hypot(*(full[:2] - last)))
        last = full[:2].copy()
    return {
        "pose_difference_m": pos_diff,
        "yaw_difference_rad": yaw_diff,
        "wheel_speed_difference_rad_s": float(np.max(np.abs(plants[0].wheel_speeds_rad_s() - plants[1].wheel_speeds_rad_s()))),
        "path_m": path,
        "duration_s": t,
        "warnings": sum(p.warning_count() for p in plants),
    }
