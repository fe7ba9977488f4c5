"""Allocation of eq. 16: the wheels a package owns get V = D u_c in their module frame.

Which package owns a wheel is the floor's question (a wheel under two measured footprints goes to
the package whose measured centre is nearer: ``Floor.wheel_owners``); the controller is handed it
through :class:`controllers.conveyor.FloorQuery`. Voltage limits are not applied here: the drive
(omnitwin/sim/drive.py) alone limits what reaches the motors.
"""

from __future__ import annotations

import numpy as np


def owned_pairs(owner: np.ndarray, sets: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(member, wheel, package) of every owned wheel: owner (B, n_wheels) as above. With sets (P, K),
    the wheels under each of the P = B x n footprints padded with n_wheels (from which the owners
    were drawn: a package owns only wheels under its footprint), they are found among those few
    instead of the whole floor; the pairs then come in another order, each once."""
    if sets is None or not sets.size or not len(owner):
        member, wheel = np.nonzero(owner >= 0)
        return member, wheel, owner[member, wheel]
    n = len(sets) // len(owner)
    row = np.broadcast_to(np.arange(len(sets))[:, None], sets.shape)
    member = row // n
    safe = np.minimum(sets, owner.shape[1] - 1)
    owned = (sets < owner.shape[1]) & (owner[member, safe] == row % n)
    return member[owned], sets[owned], (row % n)[owned]


def owned_rows(owner: np.ndarray, sets: np.ndarray) -> np.ndarray:
    """(P, K) the wheels each of the P = B x n footprints owns, ascending, padded with -1 (the
    run log's rows): sets (P, K) as in :func:`owned_pairs`, owner (B, n_wheels)."""
    w = owner.shape[1]
    if not sets.size:
        return np.full(sets.shape, -1, dtype=np.int64)
    n = len(sets) // len(owner)
    row = np.arange(len(sets))[:, None]
    safe = np.minimum(sets, w - 1)
    owned = (sets < w) & (owner[row // n, safe] == row % n)
    rows = np.sort(np.where(owned, sets, w), axis=1)  # sets are ascending: the owned ones first, in order
    return np.where(rows < w, rows, -1)


def allocate_wheel_voltages(command_xy: np.ndarray, owner: np.ndarray, wheel_drive_xy: np.ndarray, sets: np.ndarray | None = None) -> np.ndarray:
    """(B, n_wheels) commanded voltages [V] of B members: row j of D times the owner's u_c, 0 V for unowned wheels.

    command_xy (B, n, 2) u_c per package [V]; owner (B, n_wheels) package index (within its
    member) or -1; wheel_drive_xy (n_wheels, 2) rows of D; sets: the footprints' wheel sets the
    owners came from, if known (:func:`owned_pairs`).
    """
    voltages = np.zeros(owner.shape)
    member, wheel, package = owned_pairs(owner, sets)
    voltages[member, wheel] = np.sum(wheel_drive_xy[wheel] * command_xy[member, package], axis=1)
    return voltages
