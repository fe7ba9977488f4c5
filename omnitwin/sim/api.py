"""What a controller sees and what it may answer: the public types of :class:`Simulation`.

A controller reads only measured positions (the camera's poses), the reference it is asked to
track and the floor's geometry; it never sees velocities, forces or the engine. It answers with one
of two actions, each with a leading member axis B (dropped when B = 1):

* :class:`PackageCommands` ``u`` of shape (B, n, 2) or (B, n, 3): eq. 16's u_c [V] per package,
  plus an optional yaw term [V/m]. The shipped allocation maps it onto the wheels under each
  *measured* footprint (a wheel under two footprints goes to the nearer measured centre):
  wheel j owned by package i gets ``V_j = d_j . u_c,i + u_yaw,i * (r_x d_y - r_y d_x)``, with r the
  wheel's offset from the measured centre and d_j its drive direction. Under no slip the package
  then moves at about k_v u_c [m/s] and turns at about k_v u_yaw [rad/s].
* :class:`WheelVoltages` ``v`` of shape (B, n_motors): one voltage per motor [V], as given.

Either way the drive (omnitwin/sim/drive.py) applies faults and limits afterwards: a controller
cannot exceed what the motor drives let through.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Protocol, runtime_checkable

import numpy as np

from controllers.allocation import owned_rows, pairs_of, wheel_voltages
from omnitwin.model.floor import Floor
from omnitwin.model.params import ConveyorParams, DriveLimits


@dataclass(frozen=True)
class Observation:
    """One control step, as the controllers see it. Arrays carry the member axis B first.

    time_s: the control time [s] since :meth:`Simulation.reset`, the same for every member.
    poses: (B, n, 3) measured x [m], y [m], yaw [rad] (the camera's, with its noise and latency).
    reference_xy, reference_velocity_xy: (B, n, 2) the reference B(t) [m] and B'(t) [m/s] of each
        package (a package without a trajectory: its measured position and 0).
    package_names: the n names, as in the scenario file.
    done: (B,) true once a member's run has reached its duration (or stopped early).
    floor: the floor's geometry: ``wheel_xy`` (n_motors, 2) [m], ``wheel_drive_xy`` (n_motors, 2)
        unit drive directions, and ``wheels_under(poses (n, 3), sizes (n, 2))`` -> the wheel indices
        under each footprint.
    member_time_s: (B,) each member's own run time [s]: time_s, except for a member that
        :meth:`Simulation.reset_member` started afresh later (an environment's new episode),
        whose clock, reference and duration count from its restart.
    """

    time_s: float
    poses: np.ndarray
    reference_xy: np.ndarray
    reference_velocity_xy: np.ndarray
    package_names: tuple[str, ...]
    done: np.ndarray
    floor: Floor
    member_time_s: np.ndarray | None = None


@dataclass(frozen=True)
class ControllerInfo:
    """Handed to :meth:`Controller.reset` once per run, before the first observation.

    floor: as in :class:`Observation`. package_sizes_m: (n, 2) length and width [m];
    package_masses_kg: (n,). control_period_s: the period of ``__call__`` [s]. limits: the drive
    limits the drive will apply (0 = none). params: the engine's parameter set (Table 2 or the
    physical set). members: B. rim_speed_per_volt_m_per_s: k_v, the no-load rim speed per volt.
    """

    floor: Floor
    package_names: tuple[str, ...]
    package_sizes_m: np.ndarray
    package_masses_kg: np.ndarray
    control_period_s: float
    limits: DriveLimits
    params: ConveyorParams
    members: int
    rim_speed_per_volt_m_per_s: float


@dataclass(frozen=True)
class PackageCommands:
    """u: (B, n, 2) or (B, n, 3) [V, V, V/m]; (n, 2) or (n, 3) when B = 1 (module docstring)."""

    u: Any


@dataclass(frozen=True)
class WheelVoltages:
    """v: (B, n_motors) commanded motor voltages [V]; (n_motors,) when B = 1."""

    v: Any


Action = PackageCommands | WheelVoltages


@runtime_checkable
class Controller(Protocol):
    """Your control law. ``reset(info)`` once per run; then ``controller(obs)`` once per control
    period returns a :class:`PackageCommands` or a :class:`WheelVoltages` for all B members."""

    def reset(self, info: ControllerInfo) -> None: ...

    def __call__(self, obs: Observation) -> Action: ...


class ActionError(ValueError):
    """An action of the wrong kind, shape or values."""


def real_array(value: Any, what: str) -> np.ndarray:
    """value as a float array, or an ActionError saying why it is not one (not numbers, complex)."""
    try:
        raw = np.asarray(value)
        if raw.dtype.kind not in "biuf":
            raise ActionError(f"{what} holds {raw.dtype} values, not real numbers")
        return np.asarray(raw, dtype=float)
    except (TypeError, ValueError) as exc:
        if isinstance(exc, ActionError):
            raise
        raise ActionError(f"{what} is not an array of real numbers: {str(exc).splitlines()[0] if str(exc) else type(exc).__name__}") from None


def member_rows(value: Any, members: int, shape: tuple[int, ...], what: str) -> np.ndarray:
    """value as a float array (members, *shape); a missing leading axis is allowed when members = 1."""
    a = real_array(value, what)
    if members == 1 and a.shape == shape:
        a = a[None]
    if a.shape != (members, *shape):
        raise ActionError(f"{what} has shape {a.shape}; expected {(members, *shape)}" + (f" or {shape}" if members == 1 else ""))
    return a


@dataclass(frozen=True)
class Allocation:
    """The action of B members mapped onto the motors: the voltages and the wheels each package
    owns, a member axis first."""

    wheel_voltages_v: np.ndarray  # (B, n_motors)
    wheel_sets: np.ndarray  # (B, n, K) the wheels under each measured footprint, ascending, padded with n_motors
    command_xy: np.ndarray  # (B, n, 2) u_c [V]; zeros for WheelVoltages
    owned_ids: np.ndarray  # (B, n, K) the wheels each package owns, ascending, -1 padded
    support: tuple[np.ndarray, np.ndarray] | None = None  # (member, wheel) outside which every voltage is 0 V; None: anywhere


def allocate(action: Action, members: int, measured_xyyaw: np.ndarray, floor: Floor, sizes_xy: np.ndarray, rows: np.ndarray | None = None) -> Allocation:
    """The :class:`Allocation` of an action of B members; measured_xyyaw (B, n, 3). One footprint
    query and one owner pass for all B x n measured footprints. rows: only these members' (R,)
    allocation (the action is checked whole; the Allocation's rows are theirs, in rows' order)."""
    n, w = measured_xyyaw.shape[1], floor.n_wheels
    count = members if rows is None else len(rows)
    flat = np.asarray(measured_xyyaw, dtype=float).reshape(-1, 3)
    if n:  # every member's footprints (the floor's index may answer the plant's same question), then the rows'
        sizes = np.tile(np.asarray(sizes_xy, dtype=float).reshape(n, 2), (len(measured_xyyaw), 1))
        index = floor.footprint_index(sizes)
        sets = index.wheels_under(flat, sizes)
        owns = index.owning(sets, flat[:, :2], n)
        if rows is not None:
            sets, owns = (a.reshape(len(measured_xyyaw), n, -1)[rows].reshape(count * n, -1) for a in (sets, owns))
    else:
        sets = owns = np.zeros((0, 0), dtype=np.int64)
    if rows is not None:
        measured_xyyaw = measured_xyyaw[rows]
    pairs = pairs_of(owns, sets, max(n, 1))
    if isinstance(action, PackageCommands):
        u = real_array(action.u, "PackageCommands.u")
        cols = u.shape[-1] if u.ndim else 0
        if cols not in (2, 3):
            raise ActionError(f"PackageCommands.u has shape {u.shape}; its last axis must be 2 (u_c) or 3 (u_c and yaw)")
        u = member_rows(u, members, (n, cols), "PackageCommands.u")
        u = u if rows is None else u[rows]
        with np.errstate(invalid="ignore", over="ignore"):  # a non-finite command: the run stops on its voltages (divergence), without warnings
            volts = wheel_voltages(u[..., :2], pairs, (count, w), floor.wheel_drive_xy)
            if cols == 3:  # the yaw term: V_j += u_yaw (r_j x d_j), r_j from the owner's measured centre
                member, wheel, package = pairs
                r = floor.wheel_xy[wheel] - measured_xyyaw[member, package, :2]
                d = floor.wheel_drive_xy[wheel]
                volts[member, wheel] += u[member, package, 2] * (r[:, 0] * d[:, 1] - r[:, 1] * d[:, 0])
        commands = u[..., :2].copy()
    elif isinstance(action, WheelVoltages):
        volts = member_rows(action.v, members, (w,), "WheelVoltages.v")
        volts = volts.copy() if rows is None else volts[rows]
        commands = np.zeros((count, n, 2))
    else:
        raise ActionError(f"a controller returned {type(action).__name__}; expected PackageCommands or WheelVoltages")
    k = sets.shape[1]
    support = pairs[:2] if isinstance(action, PackageCommands) else None
    return Allocation(volts, sets.reshape(count, n, k), commands, owned_rows(owns, sets, w).reshape(count, n, k), support)
