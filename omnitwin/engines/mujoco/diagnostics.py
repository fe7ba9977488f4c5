"""Per-package signals of the MuJoCo twin for recording and metrics (never for controllers)."""

from __future__ import annotations

import mujoco
import numpy as np

from omnitwin.model.floor import Floor
from omnitwin.model.kinematics import no_slip_twist


def warning_counts(data: mujoco.MjData) -> dict[str, int]:
    """MuJoCo warning counts since the data was made, by mjtWarning name (e.g. 'mjWARN_BADQACC')."""
    return {mujoco.mjtWarning(i).name: int(data.warning[i].number) for i in range(mujoco.mjtWarning.mjNWARNING.value)}


def warning_message(data: mujoco.MjData) -> str | None:
    """None, or one line naming the MuJoCo warnings that fired."""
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
