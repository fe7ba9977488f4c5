"""Per-package signals of the MuJoCo twin for recording and metrics (never for controllers)."""

from __future__ import annotations

import mujoco
import numpy as np

from omnitwin.model.floor import Floor
from omnitwin.model.kinematics import no_slip_twist


def warning_counts(data: mujoco.MjData) -> dict[str, int]:
    """MuJoCo warning counts since the data was made, by mjtWarning name (e.g. 'mjWARN_BADQACC')."""
    numbers = data.warning.number  # one array read: indexing the stats one by one costs ~0.1 ms a call
    return {mujoco.mjtWarning(i).name: int(numbers[i]) for i in range(mujoco.mjtWarning.mjNWARNING.value)}


def warning_message(data: mujoco.MjData) -> str | None:
    """None, or one line naming the MuJoCo warnings that fired."""
    if not np.any(data.warning.number):
        return None
    fired = {k: v for k, v in warning_counts(data).items() if v}
    return None if not fired else "MuJoCo warnings " + ", ".join(f"{k} x{v}" for k, v in fired.items())


def contact_loads(data: mujoco.MjData, geom_package: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray]:
    """(n,) contact count and (n,) summed normal force [N] per package; geom_package maps a geom
    to its package or -1."""
    count = np.zeros(n)
    force = np.zeros(n)
    if data.ncon:
        geom = data.contact.geom
        efc = data.contact.efc_address
        fn = np.where(efc >= 0, data.efc_force[np.maximum(efc, 0)], 0.0)  # first row: normal force
        for side in (0, 1):
            pk = geom_package[geom[:, side]]
            ok = pk >= 0
            np.add.at(count, pk[ok], 1.0)
            np.add.at(force, pk[ok], fn[ok])
    return count, force


def slip_fit(
    floor: Floor, poses: np.ndarray, velocities: np.ndarray, size_xy: np.ndarray, rim_speeds_m_s: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per package: (n,) wheels under it, (n,) slip |v - v_noslip| [m/s] and (n, 2) v_noslip [m/s].

    v_noslip is the least-squares planar motion whose drive-direction velocity at each wheel under
    the package equals that wheel's rim speed (n_wheels,) [m/s]; NaN with no wheel under it.
    """
    n = len(poses)
    slip = np.full(n, np.nan)
    noslip = np.full((n, 2), np.nan)
    under = np.zeros(n)
    for i, wheels in enumerate(floor.wheels_under(poses, size_xy) if n else []):
        under[i] = len(wheels)
        if len(wheels) == 0:
            continue
        twist = no_slip_twist(floor.wheel_xy[wheels], floor.wheel_drive_xy[wheels], poses[i, :2], rim_speeds_m_s[wheels])
        noslip[i] = twist[:2]
        slip[i] = float(np.hypot(*(velocities[i] - twist[:2])))
    return under, slip, noslip


# Contacts slipping faster than this [m/s] count as sliding for the Coulomb-force check.
SLIDING_SLIP_M_S = 0.05


def _point_velocity(model: mujoco.MjModel, data: mujoco.MjData, body: int, point: np.ndarray) -> np.ndarray:
    vel = np.zeros(6)
    mujoco.mj_objectVelocity(model, data, mujoco.mjtObj.mjOBJ_BODY, body, vel, 0)  # [ang, lin] at the body origin, world
    return vel[3:] + np.cross(vel[:3], point - data.xpos[body])


def package_friction(model: mujoco.MjModel, data: mujoco.MjData, body: int) -> dict[str, float]:
    """The contacts of one package body now (for validation, not for controllers): count; summed
    normal force [N]; summed |friction| [N]; friction force on the package, world x and y [N]; friction power [W] = sum
    over contacts of friction force . slip velocity (the package's material point minus the other
    body's; Coulomb friction dissipates, so > 0 means the solver injects energy); and over the
    contacts sliding faster than SLIDING_SLIP_M_S: summed |friction| and normal force [N]."""
    out = dict.fromkeys(("normal_n", "friction_n", "fx_n", "fy_n", "power_w", "sliding_friction_n", "sliding_normal_n"), 0.0)
    out["n"] = 0
    f6 = np.zeros(6)
    for i in range(data.ncon):
        c = data.contact[i]
        b1, b2 = int(model.geom_bodyid[c.geom[0]]), int(model.geom_bodyid[c.geom[1]])
        if body not in (b1, b2):
            continue
        mujoco.mj_contactForce(model, data, i, f6)
        frame = c.frame.reshape(3, 3)  # rows: normal (geom1 -> geom2), two tangents
        sign = 1.0 if b2 == body else -1.0
        f_pkg = sign * (frame.T @ f6[:3])  # the force on geom2's body, turned onto the package
        v_rel = sign * (_point_velocity(model, data, b2, c.pos) - _point_velocity(model, data, b1, c.pos))
        normal = frame[0]
        f_t = f_pkg - normal * (f_pkg @ normal)
        v_t = v_rel - normal * (v_rel @ normal)
        out["n"] += 1
        out["normal_n"] += float(f6[0])
        out["friction_n"] += float(np.linalg.norm(f_t))
        out["fx_n"] += float(f_t[0])
        out["fy_n"] += float(f_t[1])
        out["power_w"] += float(f_t @ v_t)
        if np.linalg.norm(v_t) > SLIDING_SLIP_M_S:
            out["sliding_friction_n"] += float(np.linalg.norm(f_t))
            out["sliding_normal_n"] += float(f6[0])
    return out


# package_clearance_m: geoms farther than this [m] from the box count as this far
CLEARANCE_DISTMAX_M = 0.02


def package_clearance_m(model: mujoco.MjModel, data: mujoco.MjData, package_geom: int, roller_geoms: np.ndarray) -> float:
    """Smallest signed distance [m] (mj_geomDistance; < 0: penetration) between a package's box
    and the roller geoms whose centres lie within its half-diagonal + CLEARANCE_DISTMAX_M in the
    floor plane; CLEARANCE_DISTMAX_M when none is that close."""
    centre = data.geom_xpos[package_geom, :2]
    reach = float(np.linalg.norm(model.geom_size[package_geom, :2])) + CLEARANCE_DISTMAX_M
    near = roller_geoms[np.linalg.norm(data.geom_xpos[roller_geoms, :2] - centre, axis=1) <= reach]
    return min((mujoco.mj_geomDistance(model, data, package_geom, int(g), CLEARANCE_DISTMAX_M, None) for g in near), default=CLEARANCE_DISTMAX_M)
