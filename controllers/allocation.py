"""Allocation of eq. 16: the wheels a package owns get V = D u_c in their module frame.

Which package owns a wheel is the floor's question (a wheel under two measured footprints goes to
the package whose measured centre is nearer: ``Floor.wheel_owners``); the controller is handed it
through :class:`controllers.conveyor.FloorQuery`. Voltage limits are not applied here: the drive
(omnitwin/sim/drive.py) alone limits what reaches the motors.
"""

from __future__ import annotations

import numpy as np


def allocate_wheel_voltages(command_xy: np.ndarray, owner: np.ndarray, wheel_drive_xy: np.ndarray) -> np.ndarray:
    """(B, n_wheels) commanded voltages [V] of B members: row j of D times the owner's u_c, 0 V for unowned wheels.

    command_xy (B, n, 2) u_c per package [V]; owner (B, n_wheels) package index (within its
    member) or -1; wheel_drive_xy (n_wheels, 2) rows of D.
    """
    voltages = np.zeros(owner.shape)
    active = owner >= 0
    member, wheel = np.nonzero(active)
    voltages[active] = np.sum(wheel_drive_xy[wheel] * command_xy[member, owner[active]], axis=1)
    return voltages
