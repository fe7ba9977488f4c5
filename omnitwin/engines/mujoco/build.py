"""MJCF generator for the conveyor floor, built with ``mujoco.MjSpec``.

A module (hexagonal chassis, three omni-wheels, their motors) is added to the scene once per
module with a name prefix, ``m<k>_`` for floor module k (:func:`build_floor_spec`, the full
floor), and a single wheel once per window slot, ``slot<p>_`` (:func:`build_window_spec`, the
engine's window layout on big floors). Elements are added directly rather than by attaching a
module spec: MjSpec.attach and to_xml grew quadratically with the parent. Packages (free boxes)
and static obstacles are added to the scene directly too.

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
conaffinity bits below); chassis and hubs are visual only. Both live in Menagerie-style default
classes (:func:`add_default_classes`): ``visual`` and ``collision`` (with ``roller``, ``package``,
``obstacle``), and ``axle`` / ``roller`` for the hinges, so the XML does not repeat them per geom.

Names come from :mod:`omnitwin.engines.mujoco.names`, part sizes and inertias from
:mod:`omnitwin.engines.mujoco.parts`; the compiled-model cache is :mod:`omnitwin.engines.mujoco.cache`.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
from collections.abc import Callable, Sequence
from pathlib import Path

import mujoco
import numpy as np

from omnitwin.engines.mujoco import names, parts
from omnitwin.engines.plant import BoxBody
from omnitwin.model.floor import Floor
from omnitwin.model.params import PHYSICAL, ConveyorParams

# --- Contact model --------------------------------------------------------------------------------
# condim 3: Coulomb sliding friction only. Rubber rollers touch a package over a few mm^2, so
# torsional friction at one contact is negligible; the package's yaw is resisted by the sliding
# friction of contacts spread over its footprint, as on the real floor.
CONTACT_CONDIM = 3
# Contact time constant 4 ms (>= 2 physics steps at dt <= 2 ms, MuJoCo's stability rule) with
# critical damping: a 2 kg package sinks ~0.01 mm into the rollers, far below the 1 mm ripple budget.
CONTACT_SOLREF = (0.004, 1.0)
CONTACT_SOLIMP = (0.9, 0.95, 0.001, 0.5, 2.0)  # MuJoCo's default
# Named contact sets (ConveyorParams.contact): (solref, impratio), applied to the compiled model by
# apply_contact_set. "low_damping": a direct solref (stiffness 1e5, damping 20) with impratio 100
# cuts the lift of a sliding box 16x and keeps the physical set's validate items, but breaks the
# paper set's steady speed and transfer (issue 22; docs/validation.md): for slip studies only.
LOW_DAMPING_SOLREF = (-1e5, -20.0)
LOW_DAMPING_IMPRATIO = 100.0
# Elliptic friction cones with impratio > 1 make the friction dimensions stiffer than the normal
# one, which keeps the soft-contact creep (slip under a tangential load) small.
IMPRATIO = 10.0
# Integrator "discrete" (MuJoCo 4.0, doc/computation "Discrete-time"): the constraint solve runs in
# the metric M + h D that also performs the implicit update. Under implicitfast the contact forces
# were computed against M alone while the hub's axle damping zeta was applied implicitly afterwards;
# with h zeta / I_W ~ 13 at 2 ms the solver expected the wheel to yield when it did not, pushed
# packages ahead of their rims (positive friction power) and accelerated them from rest up to 2x
# too fast (issue 14; docs/validation.md). Same cost per step. Stored as int for the cache key.
INTEGRATOR = int(mujoco.mjtIntegrator.mjINT_DISCRETE)
# Largest physics step the twin is validated at (``omnitwin validate``, tests/test_twin_validation.py).
MAX_PHYSICS_STEP_S = 0.002
DEFAULT_TIMESTEP_S = 0.001
ARENA_BASE_BYTES = 64 * 2**20
ARENA_BYTES_PER_BODY = 2 * 2**10
BROADPHASE_BYTES_PER_BODY_PAIR = 8

# Collision bits: a geom pair collides iff (type1 & affinity2) or (type2 & affinity1).
BIT_PACKAGE, BIT_ROLLER, BIT_OBSTACLE = 1, 2, 4
PACKAGE_CONTYPE, PACKAGE_CONAFFINITY = BIT_PACKAGE, BIT_PACKAGE | BIT_ROLLER | BIT_OBSTACLE
ROLLER_CONTYPE, ROLLER_CONAFFINITY = BIT_ROLLER, 0
OBSTACLE_CONTYPE, OBSTACLE_CONAFFINITY = BIT_OBSTACLE, 0

# Friction triplet of every colliding geom: (sliding = the parameter set's contact_friction,
# torsional, rolling); with condim 3 only the sliding one acts.
TORSIONAL_FRICTION = 0.005
ROLLING_FRICTION = 0.0001
VISUAL_GROUP = 1  # visual-only geoms (chassis, hubs, ground); collision geoms stay in group 0


def contact_set(name: str) -> tuple[tuple[float, float], float]:
    """(solref, impratio) of a named contact set (ConveyorParams.contact)."""
    sets = {"default": (CONTACT_SOLREF, IMPRATIO), "low_damping": (LOW_DAMPING_SOLREF, LOW_DAMPING_IMPRATIO)}
    return sets[name]


def apply_contact_set(model: mujoco.MjModel, name: str) -> None:
    """Every geom's and explicit pair's solref, and the impratio, of the named set (the compiled
    model holds "default"; contact parameters are mixed per contact at run time)."""
    solref, impratio = contact_set(name)
    model.geom_solref[:] = solref
    if model.npair:
        model.pair_solref[:] = solref
    model.opt.impratio = impratio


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


# --- Specs ----------------------------------------------------------------------------------------
def _set_options(spec: mujoco.MjSpec) -> None:
    spec.compiler.degree = False
    spec.compiler.autolimits = True
    spec.option.timestep = DEFAULT_TIMESTEP_S
    spec.option.integrator = mujoco.mjtIntegrator(INTEGRATOR)
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    spec.option.impratio = IMPRATIO
    spec.option.solver = mujoco.mjtSolver.mjSOL_NEWTON


def add_default_classes(spec: mujoco.MjSpec, params: ConveyorParams) -> dict[str, mujoco.MjsDefault]:
    """Menagerie-style default classes, by name (see :mod:`omnitwin.engines.mujoco.names`):

    ``visual`` (no collisions, group VISUAL_GROUP); ``collision`` (condim, friction, solref,
    solimp) with children ``roller``, ``package`` and ``obstacle`` (their collision bits; ``roller``
    also holds the roller hinge); ``axle`` (the actuated wheel hinge, damping zeta).
    """
    main = spec.default
    visual = spec.add_default(names.CLASS_VISUAL, main)
    visual.geom.contype, visual.geom.conaffinity, visual.geom.group = 0, 0, VISUAL_GROUP
    collision = spec.add_default(names.CLASS_COLLISION, main)
    collision.geom.condim = CONTACT_CONDIM
    collision.geom.friction = [params.friction.contact_friction, TORSIONAL_FRICTION, ROLLING_FRICTION]
    collision.geom.solref = list(CONTACT_SOLREF)
    collision.geom.solimp = list(CONTACT_SOLIMP)
    classes = {"main": main, names.CLASS_VISUAL: visual, names.CLASS_COLLISION: collision}
    for name, contype, conaffinity in (
        (names.CLASS_ROLLER, ROLLER_CONTYPE, ROLLER_CONAFFINITY),
        (names.CLASS_PACKAGE, PACKAGE_CONTYPE, PACKAGE_CONAFFINITY),
        (names.CLASS_OBSTACLE, OBSTACLE_CONTYPE, OBSTACLE_CONAFFINITY),
    ):
        cls = classes[name] = spec.add_default(name, collision)
        cls.geom.contype, cls.geom.conaffinity = contype, conaffinity
    for name, damping in ((names.CLASS_ROLLER, params.wheel.roller_damping_nm_s_per_rad), (names.CLASS_AXLE, params.wheel.axle_damping_nm_s_per_rad)):
        cls = classes[name] if name in classes else spec.add_default(name, main)
        cls.joint.type = mujoco.mjtJoint.mjJNT_HINGE
        cls.joint.axis = [0, 0, 1]
        cls.joint.damping = [damping, 0, 0]
        classes[name] = cls
    return classes


def _add_assets(spec: mujoco.MjSpec, params: ConveyorParams) -> None:
    spec.assets = parts.mesh_assets(params)
    if parts.ROLLER_SHAPE == "barrel":
        spec.add_mesh(name="roller", file=parts.ROLLER_MESH_FILE)
    spec.add_mesh(name="chassis", file=parts.CHASSIS_MESH_FILE)


def _add_rollers(hub: mujoco.MjsBody, j: int, params: ConveyorParams, classes: dict[str, mujoco.MjsDefault], prefix: str = "") -> list[mujoco.MjsGeom]:
    """Wheel j's two staggered rows of passive rollers, each on its hinge along the rim tangent;
    returns their collision geoms."""
    w = params.wheel
    n = w.roller_count
    lay = parts.roller_layout(params)
    i_roller = parts.roller_inertia(params)
    shape = (
        {"type": mujoco.mjtGeom.mjGEOM_ELLIPSOID, "size": list(parts.ellipsoid_roller_semi_axes(params))}
        if parts.ROLLER_SHAPE == "ellipsoid"
        else {"type": mujoco.mjtGeom.mjGEOM_MESH, "meshname": "roller"}
    )
    geoms = []
    for row in range(2):
        z_off = (-0.25 if row == 0 else 0.25) * w.width_m
        for i in range(n):
            phi = 2 * math.pi * i / n + (math.pi / n if row else 0.0)
            radial = np.array([math.cos(phi), math.sin(phi), 0.0])
            tangent = np.array([-math.sin(phi), math.cos(phi), 0.0])
            name = prefix + names.roller_local_name(j, row, i)
            roller = hub.add_body(
                name=name,
                pos=[lay["c"] * radial[0], lay["c"] * radial[1], z_off],
                quat=_frame_quat(radial, np.cross(tangent, radial), tangent),
            )
            roller.explicitinertial = True
            roller.ipos = [0, 0, 0]
            roller.mass = parts.ROLLER_MASS_KG
            roller.inertia = i_roller
            roller.add_joint(classes[names.CLASS_ROLLER], name=name + "_hinge")
            rgba = [0.9, 0.45, 0.1, 1] if row == 0 else [0.95, 0.6, 0.2, 1]
            geoms.append(roller.add_geom(classes[names.CLASS_ROLLER], name=name + "_geom", **shape, rgba=rgba))
    return geoms


def _add_wheel(
    spec: mujoco.MjSpec,
    parent: mujoco.MjsBody,
    j: int,
    th: float,
    xyz: Sequence[float],
    params: ConveyorParams,
    classes: dict,
    prefix: str = "",
) -> tuple[mujoco.MjsBody, list[mujoco.MjsGeom]]:
    """Wheel j (hub on its actuated hinge, 2 x n rollers, dcmotor), element names ``prefix`` +
    local name, with its axle at xyz [m] and axle angle th [rad]; returns the hub and its roller geoms."""
    w = params.wheel
    lay = parts.roller_layout(params)
    i_hub = parts.hub_inertia_kg_m2(params)
    k_motor, _ = parts.motor_constants(params)
    axle = -np.array([math.cos(th), math.sin(th), 0.0])
    drive = np.array([-math.sin(th), math.cos(th), 0.0])
    # Hub frame: x up, y along the drive direction, z along the hinge axis.
    hub = parent.add_body(name=prefix + names.wheel_local_name(j, "hub"), pos=[float(c) for c in xyz], quat=_frame_quat(np.array([0.0, 0.0, 1.0]), drive, axle))
    hub.explicitinertial = True
    hub.ipos = [0, 0, 0]
    hub.mass = parts.HUB_MASS_KG
    hub.inertia = [0.6 * i_hub, 0.6 * i_hub, i_hub]  # only Izz (about the axle) matters
    hub.add_joint(classes[names.CLASS_AXLE], name=prefix + names.wheel_local_name(j, "axle"))
    hub.add_geom(
        classes[names.CLASS_VISUAL],
        name=prefix + names.wheel_local_name(j, "hub_visual"),
        type=mujoco.mjtGeom.mjGEOM_CYLINDER,
        size=[0.8 * lay["c"], 0.5 * w.width_m, 0],
        rgba=[0.2, 0.2, 0.25, 1],
    )
    rollers = _add_rollers(hub, j, params, classes, prefix)
    motor = spec.add_actuator(
        classes["main"], name=prefix + names.wheel_local_name(j, "motor"), target=prefix + names.wheel_local_name(j, "axle"), trntype=mujoco.mjtTrn.mjTRN_JOINT
    )
    motor.set_to_dcmotor(
        motorconst=[k_motor, k_motor],
        resistance=params.motor.resistance_ohm,
        inductance=[params.motor.inductance_h, 0.0],
    )
    return hub, rollers


def _add_module(spec: mujoco.MjSpec, centre_xy: Sequence[float], params: ConveyorParams, classes: dict, prefix: str = "") -> None:
    """One module centred at centre_xy [m]: the (visual) chassis and its three wheels."""
    geo = params.module
    cx, cy = (float(c) for c in centre_xy)
    visual = classes[names.CLASS_VISUAL]
    mesh = {"type": mujoco.mjtGeom.mjGEOM_MESH, "meshname": "chassis"}
    spec.worldbody.add_geom(visual, name=prefix + "chassis_visual", **mesh, pos=[cx, cy, 0.0], rgba=[0.55, 0.57, 0.6, 1])
    for j, (th, (x, y)) in enumerate(zip(geo.wheel_angles_rad, geo.wheel_offsets_xy, strict=True)):
        _add_wheel(spec, spec.worldbody, j, th, (cx + x, cy + y, parts.AXLE_HEIGHT_M), params, classes, prefix)


def build_module_spec(params: ConveyorParams) -> mujoco.MjSpec:
    """One module at the origin as its own spec: chassis geom, three hubs on actuated hinges,
    2 x n rollers each (for attaching elsewhere; the floor and window specs add their wheels
    directly, since MjSpec.attach and to_xml grow quadratically with the parent). Its geoms
    reference the meshes 'chassis' and 'roller', which the parent must define."""
    spec = mujoco.MjSpec()
    spec.compiler.degree = False
    _add_module(spec, (0.0, 0.0), params, add_default_classes(spec, params))
    return spec


def _add_box(parent: mujoco.MjsBody, cls: mujoco.MjsDefault, body_name: str, geom_name: str, box: BoxBody, z: float, rgba: Sequence[float]) -> mujoco.MjsBody:
    x, y, yaw = box.start_xyyaw
    body = parent.add_body(name=body_name, pos=[x, y, z], quat=[math.cos(yaw / 2), 0, 0, math.sin(yaw / 2)])
    body.add_geom(
        cls,
        name=geom_name,
        type=mujoco.mjtGeom.mjGEOM_BOX,
        size=[box.length_m / 2, box.width_m / 2, box.height_m / 2],
        mass=box.mass_kg,
        rgba=list(rgba),
    )
    return body


def _check_names(boxes: Sequence[BoxBody]) -> None:
    box_names = [b.name for b in boxes]
    if len(set(box_names)) != len(box_names):
        raise ValueError(f"box names must be unique, got {box_names}")
    for n in box_names:
        if not n or not all(ch.isalnum() or ch == "_" for ch in n):
            raise ValueError(f"box name {n!r} must be non-empty snake_case (letters, digits, _)")


def _scene_spec(
    params: ConveyorParams, extent_xy: tuple[float, float], n_bodies_total: int, packages: Sequence[BoxBody], obstacles: Sequence[BoxBody]
) -> mujoco.MjSpec:
    """Options, default classes, assets, light, ground; packages first (so the sparse
    factorisation of the package-roller contact Hessian has no fill-in), then obstacles."""
    _check_names(list(packages) + list(obstacles))
    spec = mujoco.MjSpec()
    spec.modelname = "omnitwin_floor"
    _set_options(spec)
    spec.memory = arena_bytes(n_bodies_total)
    classes = add_default_classes(spec, params)
    _add_assets(spec, params)
    top = parts.envelope_top_z_m(params)
    w, h = extent_xy
    spec.worldbody.add_light(name="sun", pos=[w / 2, h / 2, 8.0], dir=[0, 0, -1], type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL)
    spec.worldbody.add_geom(
        classes[names.CLASS_VISUAL],
        name="ground_visual",
        type=mujoco.mjtGeom.mjGEOM_PLANE,
        size=[w / 2 + 0.5, h / 2 + 0.5, 0.1],
        pos=[w / 2, h / 2, 0],
        rgba=[0.3, 0.3, 0.32, 1],
    )
    for p in packages:
        body = _add_box(
            spec.worldbody,
            classes[names.CLASS_PACKAGE],
            names.package_body_name(p.name),
            names.package_geom_name(p.name),
            p,
            top + p.height_m / 2,
            [0.75, 0.6, 0.4, 1],
        )
        body.add_freejoint(name=names.package_joint_name(p.name))
    for o in obstacles:
        _add_box(
            spec.worldbody,
            classes[names.CLASS_OBSTACLE],
            names.obstacle_body_name(o.name),
            names.obstacle_geom_name(o.name),
            o,
            top + o.height_m / 2,
            [0.5, 0.2, 0.2, 1],
        )
    return spec


def _classes(spec: mujoco.MjSpec) -> dict[str, mujoco.MjsDefault]:
    """The scene's default classes by name (made by :func:`add_default_classes`)."""
    return {"main": spec.default} | {n: spec.find_default(n) for n in _CLASS_NAMES}


_CLASS_NAMES = (names.CLASS_VISUAL, names.CLASS_COLLISION, names.CLASS_ROLLER, names.CLASS_PACKAGE, names.CLASS_OBSTACLE, names.CLASS_AXLE)
PROGRESS_EVERY_MODULES = 100


def build_floor_spec(
    floor: Floor,
    params: ConveyorParams,
    packages: Sequence[BoxBody] = (),
    obstacles: Sequence[BoxBody] = (),
    progress: Callable[[int, int], None] | None = None,
) -> mujoco.MjSpec:
    """The whole floor: every module's chassis and wheels added to the scene directly, named
    ``m<k>_...``; progress(done, total) every PROGRESS_EVERY_MODULES modules.

    Building with MjSpec.attach (a module spec per module, or per lattice row) grew quadratically
    with the floor: 150 modules took 26 s, the 10 m x 10 m floor (924) did not finish in 24 min
    (issue 22). Adding the elements directly is linear. Compiling still costs minutes on that
    floor (mj_setConst nbody x nv) and it steps at ~60 ms: use :func:`build_window_spec` to run it.
    """
    n_total = n_bodies(floor.n_modules, params, len(packages) + len(obstacles))
    spec = _scene_spec(params, (floor.width_m, floor.height_m), n_total, packages, obstacles)
    classes = _classes(spec)
    for k, centre in enumerate(floor.module_centres_xy):
        _add_module(spec, centre, params, classes, names.module_prefix(k))
        if progress is not None and ((k + 1) % PROGRESS_EVERY_MODULES == 0 or k + 1 == floor.n_modules):
            progress(k + 1, floor.n_modules)
    return spec


def slot_parking_xyz(slot: int) -> tuple[float, float, float]:
    """Where an unused window slot waits: a grid 1 m below and away from the floor."""
    return (-2.0 - 0.2 * (slot % 50), -2.0 - 0.2 * (slot // 50), -1.0)


# Window model: each roller has PAIRS_PER_ROLLER explicit package-roller pairs, pointed at run time
# (model.pair_geom1, omnitwin/engines/mujoco/window.py) at the packages near its wheel, or at the
# sink geom (static, far below everything) when unused or parked. Two: a wheel's reach, 3.4 cm,
# touches at most two boxes unless three meet within 7 cm of it (refused at run time).
PAIRS_PER_ROLLER = 2
PAIR_SINK_XYZ = (-50.0, -50.0, -50.0)


def _add_roller_pairs(spec: mujoco.MjSpec, params: ConveyorParams, rollers: Sequence[Sequence[mujoco.MjsGeom]]) -> None:
    """Rollers (per slot, their geoms) out of the broad phase (contype 0), package-roller contact
    through explicit pairs with the parameters a broad-phase package-roller contact would get."""
    spec.worldbody.add_geom(
        spec.find_default(names.CLASS_VISUAL), name=names.PAIR_SINK_GEOM, type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[0.001, 0, 0], pos=list(PAIR_SINK_XYZ)
    )
    mu = params.friction.contact_friction
    for geoms in rollers:
        for roller in geoms:
            roller.contype, roller.conaffinity = 0, 0
            for _ in range(PAIRS_PER_ROLLER):
                spec.add_pair(  # geom1 the package side: MuJoCo orders a pair's geoms by body id
                    geomname1=names.PAIR_SINK_GEOM,
                    geomname2=roller.name,
                    condim=CONTACT_CONDIM,
                    friction=[mu, mu, TORSIONAL_FRICTION, ROLLING_FRICTION, ROLLING_FRICTION],
                    solref=list(CONTACT_SOLREF),
                    solimp=list(CONTACT_SOLIMP),
                )


def build_window_spec(floor: Floor, params: ConveyorParams, n_slots: int, packages: Sequence[BoxBody] = (), obstacles: Sequence[BoxBody] = ()) -> mujoco.MjSpec:
    """Packages, obstacles and ``n_slots`` wheel slots ``slot<p>_...``, each one wheel (hub, rollers,
    motor) whose hub, a kinematic tree's root, the engine moves and turns (model.body_pos,
    body_quat) to whichever floor wheel a package is near (omnitwin/engines/mujoco/window.py).
    Package-roller contact goes through explicit pairs (:func:`_add_roller_pairs`). For MuJoCo's
    sleeping islands (off unless the engine sets the flag) a slot's tree may sleep (the pool lets
    only parked slots sleep, by model.tree_sleep_policy); the packages' trees never do."""
    if n_slots < 1:
        raise ValueError(f"n_slots must be >= 1, got {n_slots}")
    n_total = 1 + len(packages) + len(obstacles) + n_slots * (1 + 2 * params.wheel.roller_count)
    spec = _scene_spec(params, (floor.width_m, floor.height_m), n_total, packages, obstacles)
    classes = _classes(spec)
    rollers = []
    for p in range(n_slots):
        x, y, z = slot_parking_xyz(p)
        hub, geoms = _add_wheel(spec, spec.worldbody, 0, 0.0, (x, y, z + parts.AXLE_HEIGHT_M), params, classes, names.slot_prefix(p))
        hub.sleep = mujoco.mjtSleepPolicy.mjSLEEP_ALLOWED
        rollers.append(geoms)
    for b in packages:
        spec.body(names.package_body_name(b.name)).sleep = mujoco.mjtSleepPolicy.mjSLEEP_NEVER
    _add_roller_pairs(spec, params, rollers)
    return spec


def build_spec(
    floor: Floor,
    params: ConveyorParams,
    packages: Sequence[BoxBody] = (),
    obstacles: Sequence[BoxBody] = (),
    n_slots: int | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> mujoco.MjSpec:
    """The full floor (n_slots None; progress as in :func:`build_floor_spec`) or a window of n_slots wheel slots."""
    if n_slots is None:
        return build_floor_spec(floor, params, packages, obstacles, progress)
    return build_window_spec(floor, params, n_slots, packages, obstacles)


# --- Files for inspection: omnitwin/engines/mujoco/scene_files.py ------------------------------------
# Committed inspection models (models/README.md): name -> floor. 'floor_2x2' is two rows of two modules.
REFERENCE_FLOORS: dict[str, tuple[float, float]] = {"one_module": (0.1, 0.1), "floor_2x2": (0.54, 0.32)}
DEFAULT_MODELS_DIR = Path(__file__).resolve().parents[3] / "models"


def regenerate_reference_models(models_dir: str | os.PathLike, params: ConveyorParams | None = None) -> list[Path]:
    """Rewrite models/<name>/scene.xml (+ assets) for every REFERENCE_FLOORS entry (PHYSICAL params)."""
    from omnitwin.engines.mujoco.scene_files import write_model  # noqa: PLC0415  (scene_files imports this module)

    params = PHYSICAL if params is None else params
    return [write_model(Floor(w, h), params, Path(models_dir) / name) for name, (w, h) in REFERENCE_FLOORS.items()]


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m omnitwin.engines.mujoco.build [--out DIR]``: regenerate the reference models."""
    parser = argparse.ArgumentParser(
        prog="python -m omnitwin.engines.mujoco.build", description="Regenerate the committed reference models (models/README.md)."
    )
    parser.add_argument("--out", type=Path, default=DEFAULT_MODELS_DIR, metavar="DIR", help=f"models directory (default: {DEFAULT_MODELS_DIR})")
    args = parser.parse_args(argv)
    for p in regenerate_reference_models(args.out):
        print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main())
