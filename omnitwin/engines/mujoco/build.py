"""MJCF generator for the conveyor floor, built with ``mujoco.MjSpec``.

One module (hexagonal chassis, three omni-wheels, their motors) is built once as its own spec
(:func:`build_module_spec`) and attached once per module with a name prefix: ``m<k>_`` for floor
module k (:func:`build_floor_spec`, the full floor) or ``slot<p>_`` for a movable module slot
(:func:`build_window_spec`, used by the engine's window layout on big floors). Packages (free
boxes) and static obstacles are added to the scene directly.

Geometry of a wheel (section II of the paper):

* The hub turns on an actuated hinge whose axis is radial, pointing to the module centre,
  ``-(cos th_j, sin th_j, 0)``: a positive hub speed then moves the top of the rim along the
  drive direction ``d_j = (-sin th_j, cos th_j)``. Hub + rollers have inertia I_W about the axle.
* The hub carries two staggered rows (offset by half a pitch, and by +-width/4 along the axle) of
  ``roller_count`` passive rollers, each on its own hinge along the rim tangent. A roller is an
  ellipsoid (semi-axes rho, rho, sqrt(rho r_W)) whose crest matches the rim circle of radius r_W
  to second order; the higher of the two rows is never more than 0.015 mm below the circle, so
  the rolling envelope is round (no polygon judder) and smooth all round the roller (rolling
  sideways on it gives no facet ripple either). ``ROLLER_SHAPE = "barrel"`` gives mesh barrels
  with profile ``sqrt(r_W^2 - s^2) - c`` instead; their facets tilt the contact normal by up to
  6 degrees, which cost 3-4 % of the package speed and 0.04 mm ripple in the validation tests
  (ellipsoids: 0.1 % and 0.015 mm), so ellipsoids are the default.

Collisions happen only package-roller, package-package and package-obstacle (contype /
conaffinity bits below); chassis and hubs are visual only.

The compiled model is cached as ``.mjb`` under ``$OMNITWIN_CACHE_DIR`` (else ``~/.cache/omnitwin``)
keyed by a sha256 of everything that goes into the model (see :func:`model_key`).
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import tempfile
from collections.abc import Sequence
from pathlib import Path

import mujoco
import numpy as np

from omnitwin.engines.plant import BoxBody
from omnitwin.model.floor import Floor
from omnitwin.model.params import PHYSICAL, ConveyorParams, as_dict

# Bump whenever the generated model changes for the same inputs (invalidates the .mjb cache).
GENERATOR_VERSION = "1"

# --- Geometry and inertia choices (not in the paper) -------------------------------------------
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

# --- Contact model --------------------------------------------------------------------------------
# condim 3: Coulomb sliding friction only. Rubber rollers touch a package over a few mm^2, so
# torsional friction at one contact is negligible; the package's yaw is resisted by the sliding
# friction of contacts spread over its footprint, as on the real floor.
CONTACT_CONDIM = 3
# Contact time constant 4 ms (>= 2 physics steps at dt <= 2 ms, MuJoCo's stability rule) with
# critical damping: a 2 kg package sinks ~0.01 mm into the rollers, far below the 1 mm ripple budget.
CONTACT_SOLREF = (0.004, 1.0)
CONTACT_SOLIMP = (0.9, 0.95, 0.001, 0.5, 2.0)  # MuJoCo's default
# Elliptic friction cones with impratio > 1 make the friction dimensions stiffer than the normal
# one, which keeps the soft-contact creep (slip under a tangential load) small.
IMPRATIO = 10.0
DEFAULT_TIMESTEP_S = 0.001
ARENA_BASE_BYTES = 64 * 2**20
ARENA_BYTES_PER_BODY = 2 * 2**10
BROADPHASE_BYTES_PER_BODY_PAIR = 8

# Collision bits: a geom pair collides iff (type1 & affinity2) or (type2 & affinity1).
BIT_PACKAGE, BIT_ROLLER, BIT_OBSTACLE = 1, 2, 4
PACKAGE_CONTYPE, PACKAGE_CONAFFINITY = BIT_PACKAGE, BIT_PACKAGE | BIT_ROLLER | BIT_OBSTACLE
ROLLER_CONTYPE, ROLLER_CONAFFINITY = BIT_ROLLER, 0
OBSTACLE_CONTYPE, OBSTACLE_CONAFFINITY = BIT_OBSTACLE, 0


# --- Names: the one place where MuJoCo element names are made --------------------------------------
def module_prefix(module: int) -> str:
    """Prefix of every element of floor module ``module``: 'm0042_'."""
    return _ROW_PREFIX + _module_in_row_prefix(module)


# The floor attaches modules into row specs and rows into the floor, and prefixes concatenate:
# row prefix 'm' + module prefix '0042_' gives 'm0042_' (an empty row prefix would trigger
# MuJoCo's "empty prefix" warning).
_ROW_PREFIX = "m"


def _module_in_row_prefix(module: int) -> str:
    return f"{module:04d}_"


def slot_prefix(slot: int) -> str:
    """Prefix of the elements of window slot ``slot``: 'slot007_'."""
    return f"slot{slot:03d}_"


def wheel_local_name(j: int, what: str) -> str:
    """Name inside one module spec of wheel j's element: 'hub', 'axle' (joint) or 'motor'."""
    return f"wheel{j}_{what}"


def wheel_element_name(wheel: int, what: str) -> str:
    """Floor-level name of floor wheel ``wheel``'s element ('hub', 'axle' or 'motor')."""
    return module_prefix(wheel // 3) + wheel_local_name(wheel % 3, what)


def roller_local_name(j: int, row: int, i: int) -> str:
    return f"wheel{j}_roller_{'ab'[row]}{i}"


def package_body_name(name: str) -> str:
    return f"package_{name}"


def package_joint_name(name: str) -> str:
    return f"package_{name}_free"


def package_geom_name(name: str) -> str:
    return f"package_{name}_box"


def obstacle_body_name(name: str) -> str:
    return f"obstacle_{name}"


def obstacle_geom_name(name: str) -> str:
    return f"obstacle_{name}_box"


# --- Derived geometry -----------------------------------------------------------------------------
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
    verts = [np.column_stack([r * ring, np.full(len(th), z)]) for r, z in zip(rho, s)]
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
    import trimesh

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


def n_bodies(n_modules: int, params: ConveyorParams, n_boxes: int) -> int:
    """Bodies of a compiled model with n_modules modules and n_boxes boxes, world included."""
    return 1 + n_boxes + 3 * n_modules * (1 + 2 * params.wheel.roller_count)


def arena_bytes(n_bodies_total: int) -> int:
    """mjData arena size. MuJoCo's guess grows with nv^2 (1 GB at 4k dofs) and is too small for
    what it really needs: mj_collision reserves nbody (nbody - 1) / 2 ints for broadphase pairs
    and mj_broadphase as much again (8.4 GB of address space on the full 10 m x 10 m floor; only
    the pairs found are written, so few pages are touched). Contacts are few (packages only):
    a fixed budget plus a little per body."""
    nb = n_bodies_total
    return ARENA_BASE_BYTES + ARENA_BYTES_PER_BODY * nb + BROADPHASE_BYTES_PER_BODY_PAIR * (nb * (nb - 1) // 2)


def _frame_quat(x_axis: np.ndarray, y_axis: np.ndarray, z_axis: np.ndarray) -> np.ndarray:
    mat = np.column_stack([x_axis, y_axis, z_axis]).astype(np.float64)
    q = np.zeros(4)
    mujoco.mju_mat2Quat(q, mat.reshape(-1))
    return q


def motor_constants(params: ConveyorParams) -> tuple[float, float]:
    """(K, s) of the exact dcmotor mapping of eq. 4 with Kt != Kb.

    MuJoCo's dcmotor uses one constant K for torque and back-EMF. With K = sqrt(Kt Kb), terminal
    voltage V' = s V and current i' = s i, where s = sqrt(Kt / Kb), multiply the paper's
    L di/dt = V - R i - Kb w by s:  L di'/dt = V' - R i' - K w, and its torque K i' = Kt i.
    """
    m = params.motor
    kt, kb = m.torque_constant_nm_per_a, m.back_emf_v_s_per_rad
    return math.sqrt(kt * kb), math.sqrt(kt / kb)


# --- Specs ----------------------------------------------------------------------------------------
def _set_options(spec: mujoco.MjSpec) -> None:
    spec.compiler.degree = False
    spec.compiler.autolimits = True
    spec.option.timestep = DEFAULT_TIMESTEP_S
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    spec.option.impratio = IMPRATIO
    spec.option.solver = mujoco.mjtSolver.mjSOL_NEWTON


def mesh_assets(params: ConveyorParams) -> dict[str, bytes]:
    """File name -> contents of every mesh asset the model uses."""
    assets = {CHASSIS_MESH_FILE: obj_bytes(*chassis_mesh_arrays(params))}
    if ROLLER_SHAPE == "barrel":
        assets[ROLLER_MESH_FILE] = obj_bytes(*roller_mesh_arrays(params))
    return assets


def _add_assets(spec: mujoco.MjSpec, params: ConveyorParams) -> None:
    spec.assets = mesh_assets(params)
    if ROLLER_SHAPE == "barrel":
        spec.add_mesh(name="roller", file=ROLLER_MESH_FILE)
    spec.add_mesh(name="chassis", file=CHASSIS_MESH_FILE)


def build_module_spec(params: ConveyorParams) -> mujoco.MjSpec:
    """One module at the origin: static chassis body, three hubs on actuated hinges, 2 x n rollers each.

    The geoms reference the meshes 'roller' and 'chassis', which only the floor spec defines (one
    copy each): attaching prefixes the references, and :func:`build_floor_spec` points them back.
    """
    w, geo = params.wheel, params.module
    spec = mujoco.MjSpec()
    spec.compiler.degree = False
    lay = roller_layout(params)
    i_roller = roller_inertia(params)
    i_hub = hub_inertia_kg_m2(params)
    k_motor, _ = motor_constants(params)
    # Chassis geom and hubs hang off the module's worldbody, which attaching turns into a frame:
    # no static chassis body, since every body costs the broadphase nbody^2 / 2 ints of stack.
    chassis = spec.worldbody
    chassis.add_geom(
        name="chassis_visual",
        type=mujoco.mjtGeom.mjGEOM_MESH,
        meshname="chassis",
        contype=0,
        conaffinity=0,
        group=1,
        rgba=[0.55, 0.57, 0.6, 1],
    )
    n = w.roller_count
    for j, (th, (x, y)) in enumerate(zip(geo.wheel_angles_rad, geo.wheel_offsets_xy)):
        axle = -np.array([math.cos(th), math.sin(th), 0.0])
        drive = np.array([-math.sin(th), math.cos(th), 0.0])
        # Hub frame: x up, y along the drive direction, z along the hinge axis.
        hub = chassis.add_body(
            name=wheel_local_name(j, "hub"),
            pos=[x, y, AXLE_HEIGHT_M],
            quat=_frame_quat(np.array([0.0, 0.0, 1.0]), drive, axle),
        )
        hub.explicitinertial = True
        hub.ipos = [0, 0, 0]
        hub.mass = HUB_MASS_KG
        hub.inertia = [0.6 * i_hub, 0.6 * i_hub, i_hub]  # only Izz (about the axle) matters
        hub.add_joint(
            name=wheel_local_name(j, "axle"),
            type=mujoco.mjtJoint.mjJNT_HINGE,
            axis=[0, 0, 1],
            damping=[w.axle_damping_nm_s_per_rad, 0, 0],
        )
        hub.add_geom(
            name=wheel_local_name(j, "hub_visual"),
            type=mujoco.mjtGeom.mjGEOM_CYLINDER,
            size=[0.8 * lay["c"], 0.5 * w.width_m, 0],
            contype=0,
            conaffinity=0,
            group=1,
            rgba=[0.2, 0.2, 0.25, 1],
        )
        for row in range(2):
            z_off = (-0.25 if row == 0 else 0.25) * w.width_m
            for i in range(n):
                phi = 2 * math.pi * i / n + (math.pi / n if row else 0.0)
                radial = np.array([math.cos(phi), math.sin(phi), 0.0])
                tangent = np.array([-math.sin(phi), math.cos(phi), 0.0])
                name = roller_local_name(j, row, i)
                roller = hub.add_body(
                    name=name,
                    pos=[lay["c"] * radial[0], lay["c"] * radial[1], z_off],
                    quat=_frame_quat(radial, np.cross(tangent, radial), tangent),
                )
                roller.explicitinertial = True
                roller.ipos = [0, 0, 0]
                roller.mass = ROLLER_MASS_KG
                roller.inertia = i_roller
                roller.add_joint(
                    name=name + "_hinge",
                    type=mujoco.mjtJoint.mjJNT_HINGE,
                    axis=[0, 0, 1],
                    damping=[w.roller_damping_nm_s_per_rad, 0, 0],
                )
                shape = (
                    {"type": mujoco.mjtGeom.mjGEOM_ELLIPSOID, "size": list(ellipsoid_roller_semi_axes(params))}
                    if ROLLER_SHAPE == "ellipsoid"
                    else {"type": mujoco.mjtGeom.mjGEOM_MESH, "meshname": "roller"}
                )
                roller.add_geom(
                    name=name + "_geom",
                    **shape,
                    contype=ROLLER_CONTYPE,
                    conaffinity=ROLLER_CONAFFINITY,
                    condim=CONTACT_CONDIM,
                    friction=[params.friction.contact_friction, 0.005, 0.0001],
                    solref=list(CONTACT_SOLREF),
                    solimp=list(CONTACT_SOLIMP),
                    rgba=[0.9, 0.45, 0.1, 1] if row == 0 else [0.95, 0.6, 0.2, 1],
                )
        motor = spec.add_actuator(name=wheel_local_name(j, "motor"), target=wheel_local_name(j, "axle"), trntype=mujoco.mjtTrn.mjTRN_JOINT)
        motor.set_to_dcmotor(
            motorconst=[k_motor, k_motor],
            resistance=params.motor.resistance_ohm,
            inductance=[params.motor.inductance_h, 0.0],
        )
    return spec


def _add_box(
    parent: mujoco.MjsBody, body_name: str, geom_name: str, box: BoxBody, z: float, contype: int, conaffinity: int, friction: float, rgba: Sequence[float]
) -> mujoco.MjsBody:
    x, y, yaw = box.start_xyyaw
    body = parent.add_body(name=body_name, pos=[x, y, z], quat=[math.cos(yaw / 2), 0, 0, math.sin(yaw / 2)])
    body.add_geom(
        name=geom_name,
        type=mujoco.mjtGeom.mjGEOM_BOX,
        size=[box.length_m / 2, box.width_m / 2, box.height_m / 2],
        mass=box.mass_kg,
        contype=contype,
        conaffinity=conaffinity,
        condim=CONTACT_CONDIM,
        friction=[friction, 0.005, 0.0001],
        solref=list(CONTACT_SOLREF),
        solimp=list(CONTACT_SOLIMP),
        rgba=list(rgba),
    )
    return body


def _check_names(boxes: Sequence[BoxBody]) -> None:
    names = [b.name for b in boxes]
    if len(set(names)) != len(names):
        raise ValueError(f"box names must be unique, got {names}")
    for n in names:
        if not n or not all(ch.isalnum() or ch == "_" for ch in n):
            raise ValueError(f"box name {n!r} must be non-empty snake_case (letters, digits, _)")


def _scene_spec(
    params: ConveyorParams, extent_xy: tuple[float, float], n_bodies_total: int, packages: Sequence[BoxBody], obstacles: Sequence[BoxBody]
) -> mujoco.MjSpec:
    """Options, assets, light, ground; packages first (so the sparse factorisation of the
    package-roller contact Hessian has no fill-in), then obstacles."""
    _check_names(list(packages) + list(obstacles))
    spec = mujoco.MjSpec()
    spec.modelname = "omnitwin_floor"
    spec.copy_during_attach = True
    _set_options(spec)
    spec.memory = arena_bytes(n_bodies_total)
    _add_assets(spec, params)
    top = envelope_top_z_m(params)
    w, h = extent_xy
    spec.worldbody.add_light(name="sun", pos=[w / 2, h / 2, 8.0], dir=[0, 0, -1], type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL)
    spec.worldbody.add_geom(
        name="ground_visual",
        type=mujoco.mjtGeom.mjGEOM_PLANE,
        size=[w / 2 + 0.5, h / 2 + 0.5, 0.1],
        pos=[w / 2, h / 2, 0],
        contype=0,
        conaffinity=0,
        group=1,
        rgba=[0.3, 0.3, 0.32, 1],
    )
    mu = params.friction.contact_friction
    for p in packages:
        body = _add_box(
            spec.worldbody,
            package_body_name(p.name),
            package_geom_name(p.name),
            p,
            top + p.height_m / 2,
            PACKAGE_CONTYPE,
            PACKAGE_CONAFFINITY,
            mu,
            [0.75, 0.6, 0.4, 1],
        )
        body.add_freejoint(name=package_joint_name(p.name))
    for o in obstacles:
        _add_box(
            spec.worldbody,
            obstacle_body_name(o.name),
            obstacle_geom_name(o.name),
            o,
            top + o.height_m / 2,
            OBSTACLE_CONTYPE,
            OBSTACLE_CONAFFINITY,
            mu,
            [0.5, 0.2, 0.2, 1],
        )
    return spec


def _finish_attached(spec: mujoco.MjSpec, default_prefixes: Sequence[str]) -> mujoco.MjSpec:
    # Each attachment also copies the child's (empty) 'main' default class as '<prefix>main'
    # (the row copies of build_floor_spec share one name, which makes the XML invalid). Nothing
    # uses them: delete.
    for prefix in default_prefixes:
        while (default := spec.find_default(prefix + "main")) is not None:
            spec.delete(default)
    # Attaching rewrote the mesh references to '<prefix>chassis'; point them at the shared meshes.
    # (Meshes inside the module spec would be copied per module, and MuJoCo 4.0.1 also prefixes
    # the child's mesh *file* names cumulatively at each attachment.)
    for geom in spec.geoms:
        if geom.type == mujoco.mjtGeom.mjGEOM_MESH:
            geom.meshname = geom.meshname.rsplit("_", 1)[-1]
    return spec


def build_floor_spec(floor: Floor, params: ConveyorParams, packages: Sequence[BoxBody] = (), obstacles: Sequence[BoxBody] = ()) -> mujoco.MjSpec:
    """The whole floor: one attached module spec per floor module, named ``m<k>_...``.

    Fine up to a few hundred modules. MuJoCo 4.0.1's MjSpec grows quadratically (attach costs
    parent size x child size, compile's mj_setConst nbody x nv): the 10 m x 10 m floor takes
    ~2 min to build and ~2 min to compile, and steps at ~60 ms. Use :func:`build_window_spec`
    for big floors.
    """
    n_total = n_bodies(floor.n_modules, params, len(packages) + len(obstacles))
    spec = _scene_spec(params, (floor.width_m, floor.height_m), n_total, packages, obstacles)
    # Attaching 924 modules one by one into the floor is quadratic (174 s); attach the modules
    # of one lattice row into a row spec, then the rows into the floor (names: module_prefix).
    module = build_module_spec(params)
    centres = floor.module_centres_xy
    row_of = np.round(centres[:, 1] / (floor.module.width_m * math.sqrt(3.0) / 2.0)).astype(int)
    for r in np.unique(row_of):
        row = mujoco.MjSpec()
        row.copy_during_attach = True
        for k in np.flatnonzero(row_of == r):
            x, y = centres[k]
            row.attach(module, frame=row.worldbody.add_frame(pos=[float(x), float(y), 0.0]), prefix=_module_in_row_prefix(int(k)))
        spec.attach(row, frame=spec.worldbody.add_frame(), prefix=_ROW_PREFIX)
    return _finish_attached(spec, [module_prefix(k) for k in range(floor.n_modules)] + [_ROW_PREFIX])


def slot_parking_xyz(slot: int) -> tuple[float, float, float]:
    """Where an unused window slot waits: a grid 1 m below and away from the floor."""
    return (-2.0 - 0.5 * (slot % 20), -2.0 - 0.5 * (slot // 20), -1.0)


def build_window_spec(floor: Floor, params: ConveyorParams, n_slots: int, packages: Sequence[BoxBody] = (), obstacles: Sequence[BoxBody] = ()) -> mujoco.MjSpec:
    """Packages, obstacles and ``n_slots`` module slots ``slot<p>_...``, each a module on a static
    base body ``slot<p>_base`` that the engine moves (model.body_pos) to whichever floor module
    a package is near (see omnitwin/engine_mujoco.py, "window")."""
    if n_slots < 1:
        raise ValueError(f"n_slots must be >= 1, got {n_slots}")
    n_total = n_bodies(n_slots, params, len(packages) + len(obstacles)) + n_slots
    spec = _scene_spec(params, (floor.width_m, floor.height_m), n_total, packages, obstacles)
    module = build_module_spec(params)
    for p in range(n_slots):
        base = spec.worldbody.add_body(name=slot_prefix(p) + "base", pos=list(slot_parking_xyz(p)))
        spec.attach(module, frame=base.add_frame(), prefix=slot_prefix(p))
    return _finish_attached(spec, [slot_prefix(p) for p in range(n_slots)])


# --- Compilation cache ------------------------------------------------------------------------------
def cache_dir() -> Path:
    """$OMNITWIN_CACHE_DIR, else ~/.cache/omnitwin."""
    env = os.environ.get("OMNITWIN_CACHE_DIR")
    return Path(env) if env else Path.home() / ".cache" / "omnitwin"


def _box_dict(b: BoxBody) -> dict:
    return {"name": b.name, "size_m": [b.length_m, b.width_m, b.height_m], "mass_kg": b.mass_kg, "start_xyyaw": list(b.start_xyyaw)}


def model_key(floor: Floor, params: ConveyorParams, packages: Sequence[BoxBody] = (), obstacles: Sequence[BoxBody] = (), n_slots: int | None = None) -> str:
    """sha256 of everything the compiled model depends on: generator version, MuJoCo version,
    floor size and module geometry, all parameters, packages, obstacles, and the window size
    (None: the full floor)."""
    payload = {
        "n_slots": n_slots,
        "generator_version": GENERATOR_VERSION,
        "mujoco_version": mujoco.__version__,
        "floor": {"width_m": floor.width_m, "height_m": floor.height_m, "margin_m": floor.margin_m, "module": as_dict(floor.module)},
        "params": as_dict(params),
        "packages": [_box_dict(b) for b in packages],
        "obstacles": [_box_dict(b) for b in obstacles],
    }
    return hashlib.sha256(json.dumps(payload, sort_keys=True).encode()).hexdigest()


def compile_cached(
    floor: Floor,
    params: ConveyorParams,
    packages: Sequence[BoxBody] = (),
    obstacles: Sequence[BoxBody] = (),
    *,
    n_slots: int | None = None,
    use_cache: bool = True,
) -> mujoco.MjModel:
    """Compiled model of the full floor (n_slots None) or of a window of n_slots module slots,
    loaded from ``cache_dir()/<model_key>.mjb`` when present, else built, compiled and saved
    there (temp file + os.replace, so a crash never leaves a torn file)."""
    path = cache_dir() / f"floor_{model_key(floor, params, packages, obstacles, n_slots)}.mjb"
    if use_cache and path.is_file():
        try:
            return mujoco.MjModel.from_binary_path(str(path))
        except ValueError:  # a file from an incompatible MuJoCo build: rebuild it
            path.unlink(missing_ok=True)
    if n_slots is None:
        model = build_floor_spec(floor, params, packages, obstacles).compile()
    else:
        model = build_window_spec(floor, params, n_slots, packages, obstacles).compile()
    if use_cache:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=path.stem, suffix=".tmp")
        os.close(fd)
        try:
            mujoco.mj_saveModel(model, tmp, None)
            os.replace(tmp, path)
        finally:
            if os.path.exists(tmp):
                os.unlink(tmp)
    return model


# --- Files for inspection ---------------------------------------------------------------------------
def scene_xml(floor: Floor, params: ConveyorParams, packages: Sequence[BoxBody] = (), obstacles: Sequence[BoxBody] = ()) -> str:
    """MJCF text of the scene, meshes referenced from ``assets/``."""
    spec = build_floor_spec(floor, params, packages, obstacles)
    spec.meshdir = "assets"
    return spec.to_xml()


def write_model(floor: Floor, params: ConveyorParams, out_dir: str | os.PathLike, packages: Sequence[BoxBody] = (), obstacles: Sequence[BoxBody] = ()) -> Path:
    """Write ``out_dir/scene.xml`` and its meshes to ``out_dir/assets/``; returns the scene path."""
    out = Path(out_dir)
    (out / "assets").mkdir(parents=True, exist_ok=True)
    for name, data in mesh_assets(params).items():
        (out / "assets" / name).write_bytes(data)
    path = out / "scene.xml"
    path.write_text(scene_xml(floor, params, packages, obstacles))
    return path


# Committed inspection models (models/README.md): name -> floor. 'floor_2x2' is two rows of two modules.
REFERENCE_FLOORS: dict[str, tuple[float, float]] = {"one_module": (0.1, 0.1), "floor_2x2": (0.54, 0.32)}


def regenerate_reference_models(models_dir: str | os.PathLike, params: ConveyorParams | None = None) -> list[Path]:
    """Rewrite models/<name>/scene.xml (+ assets) for every REFERENCE_FLOORS entry (PHYSICAL params)."""

    params = PHYSICAL if params is None else params
    return [write_model(Floor(w, h), params, Path(models_dir) / name) for name, (w, h) in REFERENCE_FLOORS.items()]


if __name__ == "__main__":
    import sys

    target = sys.argv[1] if len(sys.argv) > 1 else str(Path(__file__).resolve().parents[3] / "models")
    for p in regenerate_reference_models(target):
        print(p)
