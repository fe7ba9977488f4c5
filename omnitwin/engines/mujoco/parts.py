"""The parts of one conveyor module: sizes, masses and inertias, roller shape, meshes, motor law.

Choices not in the paper are the constants below (geometry in the docstring of
:mod:`omnitwin.engines.mujoco.build`). Everything here is plain numbers and arrays; the MjSpec
assembly is in ``build``.
"""

from __future__ import annotations

import math

import numpy as np

from omnitwin.model.params import ConveyorParams

AXLE_HEIGHT_M = 0.05  # wheel axles above the floor plane z = 0
CHASSIS_HEIGHT_M = 0.06  # top of the (visual) hexagonal chassis; wheels stick out above it
ROLLER_MASS_KG = 0.002  # one passive roller
HUB_MASS_KG = 0.05
ROLLER_ARC_FILL = 0.85  # a roller spans this fraction of its row's angular pitch (< 1: no overlap in a row)
ROLLER_MESH_RINGS = 13  # profile samples along a roller; chord sag on the envelope ~0.01 mm
ROLLER_MESH_SEGMENTS = 32  # samples around a roller; sag ~0.04 mm when it rolls sideways
ROLLER_MESH_FILE = "roller.obj"
# Roller shape: "ellipsoid" (default) or "barrel" (the mesh above). See module docstring.
ROLLER_SHAPE = "ellipsoid"
CHASSIS_MESH_FILE = "chassis.obj"


def envelope_top_z_m(params: ConveyorParams) -> float:
    """Height of the top of every wheel's rolling envelope: where a package bottom rests."""
    return AXLE_HEIGHT_M + params.wheel.radius_m


def roller_layout(params: ConveyorParams) -> dict[str, float]:
    """Barrel geometry: axis distance c, half-length s_max, half-arc psi_max, end radius."""
    w = params.wheel
    n = w.roller_count
    c = w.radius_m - w.roller_radius_m
    if c <= 0:
        raise ValueError("WheelParams.roller_radius_m must be smaller than radius_m")
    psi_max = ROLLER_ARC_FILL * math.pi / n  # the row pitch is 2 pi / n; half of it is pi / n
    if psi_max <= 0.5 * math.pi / n:
        raise ValueError("rollers must span more than half a pitch for the two rows to overlap")
    end_radius = w.radius_m * math.cos(psi_max) - c
    if end_radius <= 0:
        raise ValueError(f"roller_count {n} too small for barrel rollers of radius {w.roller_radius_m} m")
    return {"c": c, "s_max": w.radius_m * math.sin(psi_max), "psi_max": psi_max, "end_radius": end_radius}


def roller_mesh_arrays(params: ConveyorParams) -> tuple[np.ndarray, np.ndarray]:
    """(V, 3) vertices and (F, 3) faces of one barrel roller, axis along its local z."""
    w = params.wheel
    lay = roller_layout(params)
    # Crest points r_W (sin psi, cos psi) sampled uniformly in the angle psi around the wheel
    # axle, so the chord sag of the envelope is even.
    psi = np.linspace(-lay["psi_max"], lay["psi_max"], ROLLER_MESH_RINGS)
    s = w.radius_m * np.sin(psi)
    rho = w.radius_m * np.cos(psi) - lay["c"]
    th = 2 * math.pi * np.arange(ROLLER_MESH_SEGMENTS) / ROLLER_MESH_SEGMENTS
    ring = np.stack([np.cos(th), np.sin(th)], axis=1)
    verts = [np.column_stack([r * ring, np.full(len(th), z)]) for r, z in zip(rho, s, strict=True)]
    verts.append(np.array([[0.0, 0.0, s[0]], [0.0, 0.0, s[-1]]]))
    v = np.concatenate(verts)
    m = ROLLER_MESH_SEGMENTS
    faces = []
    for k in range(ROLLER_MESH_RINGS - 1):
        for t in range(m):
            a, b = k * m + t, k * m + (t + 1) % m
            faces += [(a, b, b + m), (a, b + m, a + m)]
    bottom, top = len(v) - 2, len(v) - 1
    last = (ROLLER_MESH_RINGS - 1) * m
    for t in range(m):
        faces.append((bottom, (t + 1) % m, t))
        faces.append((top, last + t, last + (t + 1) % m))
    return v, np.asarray(faces, dtype=np.int64)


def chassis_mesh_arrays(params: ConveyorParams) -> tuple[np.ndarray, np.ndarray]:
    """Hexagonal prism of circumradius L = sqrt(3) r (flats face the wheels), z in [0, CHASSIS_HEIGHT_M]."""
    a = math.pi / 6 + np.arange(6) * math.pi / 3
    xy = params.module.hex_edge_m * np.stack([np.cos(a), np.sin(a)], axis=1)
    v = np.concatenate([np.column_stack([xy, np.zeros(6)]), np.column_stack([xy, np.full(6, CHASSIS_HEIGHT_M)])])
    faces = [(0, 2, 1), (0, 3, 2), (0, 4, 3), (0, 5, 4), (6, 7, 8), (6, 8, 9), (6, 9, 10), (6, 10, 11)]
    for k in range(6):
        n = (k + 1) % 6
        faces += [(k, n, n + 6), (k, n + 6, k + 6)]
    return v, np.asarray(faces, dtype=np.int64)


def obj_bytes(vertices: np.ndarray, faces: np.ndarray) -> bytes:
    """Deterministic Wavefront OBJ text (so regenerated assets compare byte for byte)."""
    lines = [f"v {x:.9g} {y:.9g} {z:.9g}" for x, y, z in vertices]
    lines += [f"f {a + 1} {b + 1} {c + 1}" for a, b, c in faces]
    return ("\n".join(lines) + "\n").encode()


def ellipsoid_roller_semi_axes(params: ConveyorParams) -> tuple[float, float, float]:
    """(radial, axle-wise, along-the-roller) semi-axes [m] of an ellipsoid roller.

    Its crest c + rho sqrt(1 - s^2 / a^2) matches the rim circle sqrt(r_W^2 - s^2) to second
    order when a^2 = rho r_W, and stays below it by s^4 (1/rho - 1/r_W) / (8 r_W^2): 0.015 mm at
    the hand-over between the two rows (s = r_W sin(pi / 2n)) for the default wheel.
    """
    w = params.wheel
    return w.roller_radius_m, w.roller_radius_m, math.sqrt(w.roller_radius_m * w.radius_m)


def roller_inertia(params: ConveyorParams) -> np.ndarray:
    """Principal inertia (Ixx, Iyy, Izz) [kg m^2] of one roller of mass ROLLER_MASS_KG about its
    centre; z is its spin axis."""
    if ROLLER_SHAPE == "ellipsoid":
        a, b, c = ellipsoid_roller_semi_axes(params)
        m = ROLLER_MASS_KG
        return np.array([m * (b * b + c * c) / 5, m * (a * a + c * c) / 5, m * (a * a + b * b) / 5])
    import trimesh  # noqa: PLC0415  (optional heavy extra, only for barrel rollers)

    v, f = roller_mesh_arrays(params)
    mesh = trimesh.Trimesh(vertices=v, faces=f, process=False)
    if not mesh.is_watertight or mesh.volume <= 0:
        raise RuntimeError("roller mesh must be closed and outward-oriented")
    inertia = np.diag(mesh.moment_inertia) * (ROLLER_MASS_KG / mesh.volume)  # trimesh uses density 1
    return inertia


def hub_inertia_kg_m2(params: ConveyorParams) -> float:
    """Hub inertia about the axle such that hub + rollers total I_W (eq. 3)."""
    w = params.wheel
    c = roller_layout(params)["c"]
    i_roller = roller_inertia(params)
    # About the wheel axle each roller adds m c^2 plus its own inertia about an axis
    # perpendicular to its spin axis (its spin does not turn with the wheel).
    rollers = 2 * w.roller_count * (ROLLER_MASS_KG * c**2 + i_roller[0])
    hub = w.inertia_kg_m2 - rollers
    if hub <= 0:
        raise ValueError(f"rollers alone ({rollers:.3g} kg m^2) exceed I_W = {w.inertia_kg_m2} kg m^2: lower ROLLER_MASS_KG")
    return hub


def motor_constants(params: ConveyorParams) -> tuple[float, float]:
    """(K, s) of the exact dcmotor mapping of eq. 4 with Kt != Kb.

    MuJoCo's dcmotor uses one constant K for torque and back-EMF. With K = sqrt(Kt Kb), terminal
    voltage V' = s V and current i' = s i, where s = sqrt(Kt / Kb), multiply the paper's
    L di/dt = V - R i - Kb w by s:  L di'/dt = V' - R i' - K w, and its torque K i' = Kt i.
    """
    m = params.motor
    kt, kb = m.torque_constant_nm_per_a, m.back_emf_v_s_per_rad
    return math.sqrt(kt * kb), math.sqrt(kt / kb)


def mesh_assets(params: ConveyorParams) -> dict[str, bytes]:
    """File name -> contents of every mesh asset the model uses."""
    assets = {CHASSIS_MESH_FILE: obj_bytes(*chassis_mesh_arrays(params))}
    if ROLLER_SHAPE == "barrel":
        assets[ROLLER_MESH_FILE] = obj_bytes(*roller_mesh_arrays(params))
    return assets
