"""The flat-plane probe: a box sliding on a flat moving slab with the twin's contact settings.

No rollers, wheels or motors: the validation cluster's 0.8 x 0.4 x 0.2 m, 2 kg box rests on a
heavy slab (a box geom on a slide joint along x) which moves at slip_m_s under it, while a viscous
drag on the box's x dof (mu_c m g / HOLD_SPEED_M_S, as in the slip probe of ``omnitwin validate``)
holds the box back, so it keeps sliding. If the box's centre rises here as much as on the rollers,
the slip lift is MuJoCo's soft contact in sliding, not the rollers (issue 22; docs/validation.md).
"""

from __future__ import annotations

import mujoco
import numpy as np

from omnitwin.engines.mujoco import build, names
from omnitwin.model.params import ConveyorParams

BOX_SIZE_M, BOX_MASS_KG = (0.8, 0.4, 0.2), 2.0
SLAB_HALF_SIZE_M = (20.0, 1.0, 0.05)
SLAB_MASS_KG = 1e5  # friction of ~20 N changes its speed by 2e-4 m/s^2: a moving plane
HOLD_SPEED_M_S = 0.2
GRAVITY_M_S2 = 9.81
SETTLE_S, RUN_IN_S, MEASURE_S = 0.2, 0.1, 0.4


def _model(params: ConveyorParams, step_s: float) -> mujoco.MjModel:
    spec = mujoco.MjSpec()
    build._set_options(spec)
    spec.option.timestep = step_s
    classes = build.add_default_classes(spec, params)
    slab = spec.worldbody.add_body(name="slab", pos=[0.0, 0.0, -SLAB_HALF_SIZE_M[2]])
    slab.add_joint(name="slab_slide", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[1, 0, 0])
    slab.add_geom(classes[names.CLASS_OBSTACLE], name="slab_box", type=mujoco.mjtGeom.mjGEOM_BOX, size=list(SLAB_HALF_SIZE_M), mass=SLAB_MASS_KG)
    box = spec.worldbody.add_body(name="box", pos=[0.0, 0.0, BOX_SIZE_M[2] / 2])
    box.add_freejoint(name="box_free")
    box.add_geom(classes[names.CLASS_PACKAGE], name="box_box", type=mujoco.mjtGeom.mjGEOM_BOX, size=[s / 2 for s in BOX_SIZE_M], mass=BOX_MASS_KG)
    model = spec.compile()
    build.apply_contact_set(model, params.contact)
    return model


def flat_plane_lift(params: ConveyorParams, slip_m_s: float, step_s: float = build.MAX_PHYSICS_STEP_S, friction: float | None = None) -> dict:
    """Box settled SETTLE_S on the slab at rest, then the slab at slip_m_s + the box's held speed;
    after RUN_IN_S, over MEASURE_S: the box centre's rise above its settled height, mean and max [mm],
    and the box's mean speed [m/s]. Friction mu_c (unless friction overrides it, 0 allowed) and the
    contact set are the params'."""
    model = _model(params, step_s)
    data = mujoco.MjData(model)
    slab_dof, box_dof = model.joint("slab_slide").dofadr[0], model.joint("box_free").dofadr[0]
    box_qpos = model.joint("box_free").qposadr[0]
    mu_c = params.friction.contact_friction
    model.dof_damping[box_dof] = mu_c * BOX_MASS_KG * GRAVITY_M_S2 / HOLD_SPEED_M_S
    if friction is not None:
        model.geom_friction[:, 0] = friction
    mujoco.mj_step(model, data, nstep=round(SETTLE_S / step_s))
    z_rest = float(data.qpos[box_qpos + 2])
    data.qvel[slab_dof] = slip_m_s + HOLD_SPEED_M_S if slip_m_s > 0 else 0.0
    mujoco.mj_step(model, data, nstep=round(RUN_IN_S / step_s))
    rise, speed = [], []
    for _ in range(round(MEASURE_S / step_s)):
        mujoco.mj_step(model, data)
        rise.append(1e3 * (float(data.qpos[box_qpos + 2]) - z_rest))
        speed.append(float(data.qvel[box_dof]))
    warnings = int(sum(w.number for w in data.warning))
    return {"lift_mean_mm": float(np.mean(rise)), "lift_max_mm": float(np.max(np.abs(rise))), "box_speed_m_s": float(np.mean(speed)), "warnings": warnings}
