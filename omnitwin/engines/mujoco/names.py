"""MuJoCo element names of the twin, and the one adapter from those names to array indices.

The generator (:mod:`omnitwin.engines.mujoco.build`) names every element with the functions
below, and :class:`ModelIndex` looks them up once in a compiled model; nothing else spells a
MuJoCo name or calls ``model.body(...)``. Controllers see neither.
"""

from __future__ import annotations

from collections.abc import Sequence

import mujoco
import numpy as np

from omnitwin.engines.plant import BoxBody

# The floor attaches modules into row specs and rows into the floor, and prefixes concatenate:
# row prefix 'm' + module prefix '0042_' gives 'm0042_' (an empty row prefix would trigger
# MuJoCo's "empty prefix" warning).
ROW_PREFIX = "m"

# Default classes (Menagerie style): geoms and joints name one of these instead of repeating
# contact parameters and collision bits; see build.add_default_classes.
CLASS_VISUAL = "visual"
CLASS_COLLISION = "collision"
CLASS_ROLLER = "roller"  # roller geoms (collision) and roller hinges
CLASS_PACKAGE = "package"
CLASS_OBSTACLE = "obstacle"
CLASS_AXLE = "axle"  # the actuated wheel hinges
PAIR_SINK_GEOM = "pair_sink"  # window model: where unused package-roller pairs point


def module_in_row_prefix(module: int) -> str:
    return f"{module:04d}_"


def module_prefix(module: int) -> str:
    """Prefix of every element of floor module ``module``: 'm0042_'."""
    return ROW_PREFIX + module_in_row_prefix(module)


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


def _ids(model: mujoco.MjModel, kind: str, names: Sequence[str]) -> np.ndarray:
    find = getattr(model, kind)
    return np.array([find(n).id for n in names], dtype=np.int64)


class ModelIndex:
    """Index arrays of a compiled twin model: its slots (P of them, ``wheels_per_slot`` wheels
    each) and its packages (n). In the full layout a slot is a floor module (3 wheels; slot k is
    module k); in the window layout (with_base) a slot is one wheel whose hub the window moves, with
    explicit package-roller pairs. Shapes in the comments."""

    def __init__(self, model: mujoco.MjModel, prefixes: Sequence[str], packages: Sequence[BoxBody], with_base: bool) -> None:
        n_slots = len(prefixes)
        self.wheels_per_slot = k = 1 if with_base else 3

        def wheels(what: str) -> list[str]:  # slot-major, then wheel j
            return [p + wheel_local_name(j, what) for p in prefixes for j in range(k)]

        self.motor = _ids(model, "actuator", wheels("motor")).reshape(n_slots, k)
        axle = _ids(model, "joint", wheels("axle")).reshape(n_slots, k)
        self.axle_dof = model.jnt_dofadr[axle].astype(np.int64)  # (P, k)
        self.axle_qpos = model.jnt_qposadr[axle].astype(np.int64)  # (P, k)
        self.motor_act = model.actuator_actadr[self.motor].astype(np.int64)  # (P, k)
        if np.any(self.motor_act < 0):
            raise RuntimeError("every wheel motor must have an activation (dcmotor with inductance)")
        hubs = _ids(model, "body", wheels("hub"))
        self.base = hubs if with_base else None  # (P,) the body the window moves: the slot's hub
        self.slot_tree = model.body_treeid[hubs].reshape(n_slots, k)[:, 0].astype(np.int64)  # (P,) kinematic tree
        # every dof / qpos / geom below a slot's hubs (hub + rollers), for resetting a slot
        parent = model.body_parentid
        slot_of_body = np.full(model.nbody, -1, dtype=np.int64)
        slot_of_body[hubs] = np.repeat(np.arange(n_slots), k)
        for b in range(model.nbody):  # bodies come after their parents
            if slot_of_body[b] < 0 and parent[b] != b and slot_of_body[parent[b]] >= 0:
                slot_of_body[b] = slot_of_body[parent[b]]
        self.slot_of_body = slot_of_body  # (nbody,) slot, or -1
        jnt_slot = slot_of_body[model.jnt_bodyid]
        self.slot_dofs = [model.jnt_dofadr[np.flatnonzero(jnt_slot == s)].astype(np.int64) for s in range(n_slots)]
        self.slot_qpos = [model.jnt_qposadr[np.flatnonzero(jnt_slot == s)].astype(np.int64) for s in range(n_slots)]
        self.geom_slot = slot_of_body[model.geom_bodyid]  # (ngeom,) slot, or -1
        free = _ids(model, "joint", [package_joint_name(p.name) for p in packages])
        self.pkg_qpos = model.jnt_qposadr[free].astype(np.int64)  # (n,)
        self.pkg_dof = model.jnt_dofadr[free].astype(np.int64)  # (n,)
        self.pkg_body = _ids(model, "body", [package_body_name(p.name) for p in packages])  # (n,)
        self.pkg_geom = _ids(model, "geom", [package_geom_name(p.name) for p in packages])  # (n,)
        self.geom_package = np.full(model.ngeom, -1, dtype=np.int64)  # (ngeom,) package, or -1
        self.geom_package[self.pkg_geom] = np.arange(len(packages))
        # window: (P, K, rollers) explicit package-roller pairs of each slot's rollers, K per roller (build.PAIRS_PER_ROLLER)
        self.sink_geom = model.geom(PAIR_SINK_GEOM).id if with_base else -1
        self.slot_pairs = np.zeros((n_slots, 0, 0), dtype=np.int64)
        if with_base and model.npair:
            # geom1 is the package (or the sink), geom2 the roller: MuJoCo orders a pair by body id
            pair_slot = self.geom_slot[model.pair_geom2]
            per_roller = model.npair // len(np.unique(model.pair_geom2))
            order = np.argsort(pair_slot, kind="stable")  # pairs were added slot by slot, roller by roller
            self.slot_pairs = order.reshape(n_slots, -1, per_roller).transpose(0, 2, 1).copy()
