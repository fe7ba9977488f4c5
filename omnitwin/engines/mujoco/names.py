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


def module_in_row_prefix(module: int) -> str:
    return f"{module:04d}_"


def module_prefix(module: int) -> str:
    """Prefix of every element of floor module ``module``: 'm0042_'."""
    return ROW_PREFIX + module_in_row_prefix(module)


def slot_prefix(slot: int) -> str:
    """Prefix of the elements of window slot ``slot``: 'slot007_'."""
    return f"slot{slot:03d}_"


def slot_base_name(slot: int) -> str:
    return slot_prefix(slot) + "base"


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
    """Index arrays of a compiled twin model: its module slots (P of them; in the full layout slot
    k is floor module k) and its packages (n). Shapes in the comments."""

    def __init__(self, model: mujoco.MjModel, prefixes: Sequence[str], packages: Sequence[BoxBody], with_base: bool) -> None:
        n_slots = len(prefixes)

        def wheels(what: str) -> list[str]:  # slot-major, then wheel j
            return [p + wheel_local_name(j, what) for p in prefixes for j in range(3)]

        self.motor = _ids(model, "actuator", wheels("motor")).reshape(n_slots, 3)
        axle = _ids(model, "joint", wheels("axle")).reshape(n_slots, 3)
        self.axle_dof = model.jnt_dofadr[axle].astype(np.int64)  # (P, 3)
        self.axle_qpos = model.jnt_qposadr[axle].astype(np.int64)  # (P, 3)
        self.motor_act = model.actuator_actadr[self.motor].astype(np.int64)  # (P, 3)
        if np.any(self.motor_act < 0):
            raise RuntimeError("every wheel motor must have an activation (dcmotor with inductance)")
        hubs = _ids(model, "body", wheels("hub"))
        self.base = _ids(model, "body", [slot_base_name(s) for s in range(n_slots)]) if with_base else None  # (P,)
        # every dof / qpos / geom below a slot's hubs (hub + rollers), for resetting a slot
        parent = model.body_parentid
        slot_of_body = np.full(model.nbody, -1, dtype=np.int64)
        slot_of_body[hubs] = np.repeat(np.arange(n_slots), 3)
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
        self.geom_package = np.full(model.ngeom, -1, dtype=np.int64)  # (ngeom,) package, or -1
        self.geom_package[_ids(model, "geom", [package_geom_name(p.name) for p in packages])] = np.arange(len(packages))
