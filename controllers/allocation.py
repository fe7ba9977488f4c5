"""Allocation of eq. 16: the wheels a package owns get V = D u_c in their module frame.

Which package owns a wheel is the floor's question (a wheel under two measured footprints goes to
the package whose measured centre is nearer: ``Floor.wheel_owners``); the controller is handed it
through :class:`controllers.conveyor.FloorQuery`. Voltage limits are not applied here: the drive
(omnitwin/sim/drive.py) alone limits what reaches the motors.
"""

from __future__ import annotations

import numpy as np


def owning_mask(owner: np.ndarray, sets: np.ndarray) -> np.ndarray:
    """(P, K) true where footprint p owns its wheel sets[p, k]: owner (B, n_wheels) as above, sets
    (P, K) the wheels under each of the P = B x n footprints padded with n_wheels (from which the
    owners were drawn: a package owns only wheels under its footprint)."""
    w = owner.shape[1]
    n = len(sets) // len(owner)
    row = np.arange(len(sets))[:, None]
    safe = np.minimum(sets, w - 1)
    return (sets < w) & (owner[row // n, safe] == row % n)


def pairs_of(owns: np.ndarray, sets: np.ndarray, packages_per_member: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(member, wheel, package) of every owned wheel, from the (P, K) mask of the footprints'
    owning entries (:func:`owning_mask`, or the floor's ``FootprintIndex.owning``), row by row."""
    p, k = np.nonzero(owns)
    n = packages_per_member
    return p // n, sets[p, k], p % n


def owned_pairs(owner: np.ndarray, sets: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(member, wheel, package) of every owned wheel: owner (B, n_wheels) as above. With sets (P, K)
    (:func:`owning_mask`) they are found among those few instead of the whole floor; the pairs
    then come in another order, each once."""
    if sets is None or not sets.size or not len(owner):
        member, wheel = np.nonzero(owner >= 0)
        return member, wheel, owner[member, wheel]
    return pairs_of(owning_mask(owner, sets), sets, len(sets) // len(owner))


def owned_rows(owns: np.ndarray, sets: np.ndarray, n_wheels: int) -> np.ndarray:
    """(P, K) the wheels each of the P footprints owns, ascending, padded with -1 (the run log's
    rows): owns the (P, K) mask of its owning entries, sets (P, K) as in :func:`owning_mask`."""
    if not sets.size:
        return np.full(sets.shape, -1, dtype=np.int64)
    rows = np.sort(np.where(owns, sets, n_wheels), axis=1)  # sets are ascending: the owned ones first, in order
    return np.where(rows < n_wheels, rows, -1)


def wheel_voltages(command_xy: np.ndarray, pairs: tuple[np.ndarray, np.ndarray, np.ndarray], shape: tuple[int, int], wheel_drive_xy: np.ndarray) -> np.ndarray:
    """(B, n_wheels) = shape commanded voltages [V]: at each owned (member, wheel, package) of
    pairs, row j of D times the package's u_c (command_xy (B, n, 2)); 0 V elsewhere."""
    voltages = np.zeros(shape)
    member, wheel, package = pairs
    voltages[member, wheel] = np.sum(wheel_drive_xy[wheel] * command_xy[member, package], axis=1)
    return voltages


def allocate_wheel_voltages(command_xy: np.ndarray, owner: np.ndarray, wheel_drive_xy: np.ndarray, sets: np.ndarray | None = None) -> np.ndarray:
    """(B, n_wheels) commanded voltages [V] of B members: row j of D times the owner's u_c, 0 V for unowned wheels.

    command_xy (B, n, 2) u_c per package [V]; owner (B, n_wheels) package index (within its
    member) or -1; wheel_drive_xy (n_wheels, 2) rows of D; sets: the footprints' wheel sets the
    owners came from, if known (:func:`owned_pairs`).
    """
    return wheel_voltages(command_xy, owned_pairs(owner, sets), owner.shape, wheel_drive_xy)
