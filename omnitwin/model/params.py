"""Physical parameters of the conveyor, as frozen dataclasses with SI units in the field names.

Values come from Table 2 of the paper (IEEE Access 2023, DOI 10.1109/ACCESS.2023.3275962)
unless a field's comment says otherwise. Two named parameter sets exist:

* ``paper``: Table 2 unchanged, including the package viscous friction mu = 98 N s/m of eq. 1.
* ``physical``: the same motors and wheels, but the package's resistance to motion comes from
  what a real floor has (passive-roller bearing drag) instead of a 98 N s/m force that no
  friction contact could overcome (see README, "Parameter sets").
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields, replace
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from _typeshed import DataclassInstance

GRAVITY_M_PER_S2 = 9.81  # standard gravity, rounded as the paper's friction figures use it


def _require_positive(obj: object, *names: str) -> None:
    for name in names:
        value = getattr(obj, name)
        if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
            raise ValueError(f"{type(obj).__name__}.{name} must be a finite number > 0, got {value!r}")


def _require_non_negative(obj: object, *names: str) -> None:
    for name in names:
        value = getattr(obj, name)
        if not (isinstance(value, (int, float)) and math.isfinite(value) and value >= 0):
            raise ValueError(f"{type(obj).__name__}.{name} must be a finite number >= 0, got {value!r}")


@dataclass(frozen=True)
class MotorParams:
    """Armature-controlled DC motor of eq. 4 (Table 2)."""

    resistance_ohm: float = 1e-3
    inductance_h: float = 1e-3
    back_emf_v_s_per_rad: float = 0.045  # Kb
    torque_constant_nm_per_a: float = 0.07  # Kt; != Kb in the paper, kept as given

    def __post_init__(self) -> None:
        _require_positive(self, "resistance_ohm", "inductance_h", "back_emf_v_s_per_rad", "torque_constant_nm_per_a")


@dataclass(frozen=True)
class WheelParams:
    """Omni-wheel of eq. 3 (Table 2) and its passive rollers (our choice, see README)."""

    radius_m: float = 0.03  # r_W
    inertia_kg_m2: float = 4.5e-5  # I_W about the axle
    axle_damping_nm_s_per_rad: float = 0.3  # zeta
    roller_count: int = 8  # per row; two staggered rows
    roller_damping_nm_s_per_rad: float = 0.0  # passive roller bearing drag
    roller_radius_m: float = 0.008  # radius of a roller at its middle (barrel)
    width_m: float = 0.03  # axial width of the wheel, both rows together

    def __post_init__(self) -> None:
        _require_positive(self, "radius_m", "inertia_kg_m2", "axle_damping_nm_s_per_rad", "roller_radius_m", "width_m")
        _require_non_negative(self, "roller_damping_nm_s_per_rad")
        if not isinstance(self.roller_count, int) or self.roller_count < 3:
            raise ValueError(f"WheelParams.roller_count must be an integer >= 3, got {self.roller_count!r}")

    @property
    def roller_drag_n_s_per_m(self) -> float:
        """Linear drag one touching roller puts on a package sliding along the roller axis."""
        return self.roller_damping_nm_s_per_rad / self.roller_radius_m**2


@dataclass(frozen=True)
class ModuleGeometry:
    """Hexagonal module of section II: three wheels at polar (r, pi/3), (r, pi), (r, -pi/3)."""

    wheel_radius_from_centre_m: float = 0.12  # r
    wheel_angles_rad: tuple[float, float, float] = (math.pi / 3, math.pi, -math.pi / 3)

    def __post_init__(self) -> None:
        _require_positive(self, "wheel_radius_from_centre_m")
        if len(self.wheel_angles_rad) != 3:
            raise ValueError("ModuleGeometry.wheel_angles_rad must hold three angles")

    @property
    def hex_edge_m(self) -> float:
        """L = sqrt(3) r, which is also the circumradius of the hexagon."""
        return math.sqrt(3.0) * self.wheel_radius_from_centre_m

    @property
    def width_m(self) -> float:
        """delta = 3 r, flat to flat: the centre-to-centre pitch of the tiling."""
        return 3.0 * self.wheel_radius_from_centre_m

    @property
    def wheel_offsets_xy(self) -> np.ndarray:
        """(3, 2) wheel positions in the module frame."""
        a = np.asarray(self.wheel_angles_rad)
        return self.wheel_radius_from_centre_m * np.stack([np.cos(a), np.sin(a)], axis=1)

    @property
    def drive_directions_xy(self) -> np.ndarray:
        """(3, 2) matrix D of eq. 16 (transpose of eq. 2): row j is d_j = (-sin theta_j, cos theta_j)."""
        a = np.asarray(self.wheel_angles_rad)
        return np.stack([-np.sin(a), np.cos(a)], axis=1)

    @property
    def axle_directions_xy(self) -> np.ndarray:
        """(3, 2) unit vectors of the wheel axles (radial); the passive rollers roll along them."""
        a = np.asarray(self.wheel_angles_rad)
        return np.stack([np.cos(a), np.sin(a)], axis=1)


@dataclass(frozen=True)
class FrictionParams:
    """Where the package's resistance to motion comes from."""

    package_viscous_n_s_per_m: float = 98.0  # mu of eq. 1, applied at the package centre
    contact_friction: float = 1.0  # Coulomb coefficient roller-package (rubber on cardboard: 0.6 to 1.0)

    def __post_init__(self) -> None:
        _require_non_negative(self, "package_viscous_n_s_per_m")
        _require_positive(self, "contact_friction")


@dataclass(frozen=True)
class DriveLimits:
    """Limits of the motor drives, on each terminal voltage after the controller: the drive's
    firmware, applied in one place (omnitwin/sim/drive.py). 0 means no limit."""

    max_voltage_v: float = 0.0  # 0 = none
    max_rim_speed_m_per_s: float = 0.0
    max_rim_accel_m_per_s2: float = 0.0

    @property
    def active(self) -> bool:
        return self.max_voltage_v > 0 or self.max_rim_speed_m_per_s > 0 or self.max_rim_accel_m_per_s2 > 0


def combine_limits(a: DriveLimits, b: DriveLimits) -> DriveLimits:
    """The tighter of two limit sets, field by field (0 = no limit)."""

    def tighter(x: float, y: float) -> float:
        return min(v for v in (x, y) if v > 0) if (x > 0 or y > 0) else 0.0

    return DriveLimits(*(tighter(getattr(a, f), getattr(b, f)) for f in ("max_voltage_v", "max_rim_speed_m_per_s", "max_rim_accel_m_per_s2")))


def voltage_cap_v(limits: DriveLimits, rim_speed_per_volt_m_per_s: float) -> float:
    """The largest voltage [V] the limits let through: the voltage cap, or the rim-speed cap's no-load
    voltage, the tighter (inf: neither is set)."""
    k_v = rim_speed_per_volt_m_per_s
    caps = [c for c in (limits.max_voltage_v, limits.max_rim_speed_m_per_s / k_v if limits.max_rim_speed_m_per_s > 0 else 0.0) if c > 0]
    return min(caps) if caps else math.inf


CONTACT_SETS = ("default", "low_damping")


@dataclass(frozen=True)
class ConveyorParams:
    """Everything physical about the conveyor floor; one named set per ``parameter_set`` key."""

    name: str
    motor: MotorParams = field(default_factory=MotorParams)
    wheel: WheelParams = field(default_factory=WheelParams)
    module: ModuleGeometry = field(default_factory=ModuleGeometry)
    friction: FrictionParams = field(default_factory=FrictionParams)
    drive: DriveLimits = field(default_factory=DriveLimits)
    # The twin's contact model, one of CONTACT_SETS (values in engines/mujoco/build.py): "default",
    # or "low_damping" for slip studies (a box sliding on the rollers lifts 16x less; docs/validation.md).
    contact: str = "default"

    def __post_init__(self) -> None:
        if self.contact not in CONTACT_SETS:
            raise ValueError(f"ConveyorParams.contact must be one of {', '.join(CONTACT_SETS)}, got {self.contact!r}")

    def no_load_speed_rad_s_per_v(self) -> float:
        """Steady free-wheel speed per volt: V = (R zeta / Kt + Kb) omega."""
        m, w = self.motor, self.wheel
        return 1.0 / (m.resistance_ohm * w.axle_damping_nm_s_per_rad / m.torque_constant_nm_per_a + m.back_emf_v_s_per_rad)

    @property
    def rim_speed_per_volt_m_per_s(self) -> float:
        """k_v: steady no-load rim speed per terminal volt, r_W / (Kb + R zeta / Kt) [m/s per V].

        With no slip it is also the package speed per volt of eq. 16's command (0.609 m/s per V
        with Table 2). The one name of this constant in the project."""
        return self.wheel.radius_m * self.no_load_speed_rad_s_per_v()


PAPER = ConveyorParams(name="paper")

# Physical set: mu of eq. 1 is replaced by passive-roller bearing drag. 2e-5 N m s/rad on an 8 mm
# roller is 0.31 N s/m per touching roller, a few N s/m under a package: the order of a
# ball-bearing roller's drag, and small enough that Coulomb friction (mu_c = 0.8) can transmit
# the accelerations the paper's trajectories need. The drives cap the rim speed at 1.5 m/s
# (omni-wheel conveyors in service run at 1 to 2 m/s): with R = 1 mOhm a wheel is a stiff speed
# source, and FSTC's +-10 V would ask for 6 m/s rims that slip and throw boxes off the rollers
# (measured on the twin: 17 mm hops, README "Findings").
PHYSICAL = ConveyorParams(
    name="physical",
    wheel=replace(WheelParams(), roller_damping_nm_s_per_rad=2e-5),
    friction=FrictionParams(package_viscous_n_s_per_m=0.0, contact_friction=0.8),
    drive=DriveLimits(max_rim_speed_m_per_s=1.5),
)

PARAMETER_SETS: dict[str, ConveyorParams] = {p.name: p for p in (PAPER, PHYSICAL)}


def parameter_set(name: str) -> ConveyorParams:
    try:
        return PARAMETER_SETS[name]
    except KeyError:
        raise KeyError(f"unknown parameter set {name!r}; valid: {', '.join(PARAMETER_SETS)}") from None


def as_dict(obj: DataclassInstance) -> dict:
    """Nested plain-dict view of a parameter dataclass (for hashing and metrics files)."""
    out = {}
    for f in fields(obj):
        v = getattr(obj, f.name)
        out[f.name] = as_dict(v) if hasattr(v, "__dataclass_fields__") else (list(v) if isinstance(v, tuple) else v)
    return out
