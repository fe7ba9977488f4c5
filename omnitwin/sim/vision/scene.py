"""What the cameras see, on each engine: a scene posed at the true poses and rendered offscreen
(Mesa's EGL: no display needed).

* :class:`RenderScene` (the ideal engine, and ``omnitwin validate --camera``): its own small MJCF
  built with MjSpec (floor, labelled boxes, obstacles, cameras). Packages are mocap bodies, so
  posing them is a copy into ``data.mocap_pos/quat``, then ``mj_kinematics`` and ``mj_camlight``;
  nothing is simulated here. The floor carries a grey checker at the module pitch so the detector
  sees edges and corners besides the markers, as it would over rollers.
* :class:`TwinScene` (the twin): the twin's own model (rollers, hubs, the window's slots where
  the engine put them, the boxes with their tilt and bounce), rebuilt from the same inputs with a
  label on every box top and the cameras added, and mirrored from the running plant before each
  frame (qpos, and the window's ``body_pos``/``body_quat``). Labels and cameras are never in the
  simulated model: the model the engine steps, and every call it makes, are the Gaussian run's.

Both render with shadows off (llvmpipe renders a shadow map per frame at twice the cost) under one
light, a ring light at the lens (:func:`_ring_light`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import mujoco
import numpy as np

from omnitwin.engines.mujoco import build, parts
from omnitwin.engines.mujoco.plant import MujocoPlant
from omnitwin.model.geometry import BoxBody
from omnitwin.model.optics import CameraPose
from omnitwin.sim.vision import markers

BOX_RGBA = (0.76, 0.62, 0.42, 1.0)  # cardboard
OBSTACLE_RGBA = (0.45, 0.2, 0.2, 1.0)
FLOOR_CHECKER_M = 0.36  # the module pitch
LABEL_LIFT_M = 0.0005  # the label geom floats this far above the box top (no z-fighting)
HEADLIGHT = (0.45, 0.55)  # ambient, diffuse
SCENE_BORDER_M = 20.0  # the hall floor reaches this far beyond the tiled floor (what an oblique camera sees)
NEAR_M, FAR_M = 0.05, 200.0  # clipping planes from the lens [m], the same in both scenes (MuJoCo's are relative to the model's extent)


def label_height_m(box: BoxBody) -> float:
    """Height of a package's label above the conveying plane [m]: the plane its corners are back-projected on."""
    return box.height_m + LABEL_LIFT_M


def _yaw_quat(yaw: np.ndarray) -> np.ndarray:
    return np.column_stack([np.cos(yaw / 2), np.zeros_like(yaw), np.zeros_like(yaw), np.sin(yaw / 2)])


def _label_material(spec: mujoco.MjSpec, dict_, i: int) -> str:
    """Texture and material of package i's label (ArUco id i); returns the material's name."""
    tex = markers.label_texture(dict_, i)
    texture = spec.add_texture(name=f"label{i}", type=mujoco.mjtTexture.mjTEXTURE_2D, width=tex.shape[1], height=tex.shape[0], nchannel=3)
    texture.data = tex.tobytes()
    material = spec.add_material(name=f"label{i}")
    material.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = f"label{i}"
    return f"label{i}"


def _add_label(body: mujoco.MjsBody, box: BoxBody, material: str, z_m: float) -> None:
    """The label: a plane at z_m in the body's frame (MuJoCo allows planes in static and mocap bodies only)."""
    half = markers.label_side_m(box.width_m) / 2
    body.add_geom(type=mujoco.mjtGeom.mjGEOM_PLANE, size=[half, half, 0.01], pos=[0, 0, z_m], material=material, contype=0, conaffinity=0)


def _add_cameras(spec: mujoco.MjSpec, cameras: Sequence[CameraPose]) -> None:
    spec.visual.quality.shadowsize = 0
    spec.visual.global_.offwidth = max(c.resolution_px[0] for c in cameras)
    spec.visual.global_.offheight = max(c.resolution_px[1] for c in cameras)
    for c in cameras:
        spec.worldbody.add_camera(name=c.name, pos=list(c.position_m), quat=list(c.quat_wxyz()), fovy=c.fovy_deg)


def _ring_light(spec: mujoco.MjSpec) -> None:
    """The cameras' only light: MuJoCo's headlight, which shines from the viewpoint, as a ring light
    around the lens does (diffuse, no specular highlight, no shadow). Measured on the twin's scene:
    under the viewer's overhead sun instead, the boxes' unlit side faces beside the labels pulled
    the corners of boxes at the image's edge 5.5-5.9 mm towards its centre (four_packages at rest),
    against at most 1.7 mm under this light."""
    spec.visual.headlight.active = 1
    spec.visual.headlight.ambient = [HEADLIGHT[0]] * 3
    spec.visual.headlight.diffuse = [HEADLIGHT[1]] * 3
    spec.visual.headlight.specular = [0.0] * 3


def build_render_spec(packages: Sequence[BoxBody], obstacles: Sequence[BoxBody], cameras: Sequence[CameraPose], extent_m: float) -> mujoco.MjSpec:
    """The render scene's spec: packages p0, p1, ... (mocap, labelled with marker id i), obstacles, cameras."""
    spec = mujoco.MjSpec()
    spec.modelname = "omnitwin_camera_scene"
    _ring_light(spec)
    checker = spec.add_texture(name="floor", type=mujoco.mjtTexture.mjTEXTURE_2D, builtin=mujoco.mjtBuiltin.mjBUILTIN_CHECKER, width=64, height=64)
    checker.rgb1, checker.rgb2 = [0.32, 0.32, 0.34], [0.22, 0.22, 0.24]
    floor = spec.add_material(name="floor", texrepeat=[1.0 / FLOOR_CHECKER_M] * 2, texuniform=True)
    floor.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = "floor"
    spec.worldbody.add_geom(name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[extent_m, extent_m, 0.1], material="floor")
    dict_ = markers.dictionary(len(packages))
    for i, box in enumerate(packages):
        body = spec.worldbody.add_body(name=f"p{i}", mocap=True, pos=[*box.start_xyyaw[:2], box.height_m / 2])
        body.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=[box.length_m / 2, box.width_m / 2, box.height_m / 2], rgba=list(BOX_RGBA))
        _add_label(body, box, _label_material(spec, dict_, i), box.height_m / 2 + LABEL_LIFT_M)
    for o in obstacles:
        x, y, yaw = o.start_xyyaw
        spec.worldbody.add_geom(
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[o.length_m / 2, o.width_m / 2, o.height_m / 2],
            pos=[x, y, o.height_m / 2],
            quat=[math.cos(yaw / 2), 0, 0, math.sin(yaw / 2)],
            rgba=list(OBSTACLE_RGBA),
        )
    _add_cameras(spec, cameras)
    return spec


class _Scene:
    """A compiled scene with one offscreen renderer per camera; subclasses pose it."""

    def __init__(self, model: mujoco.MjModel, cameras: Sequence[CameraPose], label_z_m: np.ndarray) -> None:
        self.cameras, self.model = list(cameras), model
        model.vis.map.znear, model.vis.map.zfar = NEAR_M / model.stat.extent, FAR_M / model.stat.extent
        self.data = mujoco.MjData(model)
        self.label_z_m = label_z_m  # (n,) each label's height above z = 0 [m]: the plane its corners are back-projected on
        self.option = mujoco.MjvOption()
        self._renderers = [mujoco.Renderer(model, c.resolution_px[1], c.resolution_px[0]) for c in cameras]

    def pose(self, poses_xyyaw: np.ndarray) -> None:
        raise NotImplementedError

    def render(self, subframe_poses: Sequence[np.ndarray]) -> list[np.ndarray]:
        """Each camera's (H, W, 3) uint8 frame: the mean of its renders at each of the (n, 3)
        poses of subframe_poses (the exposure's sub-frames; one pose array gives a sharp frame)."""
        sums = [np.zeros((c.resolution_px[1], c.resolution_px[0], 3), dtype=np.float32) for c in self.cameras]
        for poses in subframe_poses:
            self.pose(poses)
            for acc, camera, renderer in zip(sums, self.cameras, self._renderers, strict=True):
                renderer.update_scene(self.data, camera=camera.name, scene_option=self.option)
                acc += renderer.render()
        return [np.clip(np.rint(acc / len(subframe_poses)), 0, 255).astype(np.uint8) for acc in sums]

    def close(self) -> None:
        for r in self._renderers:
            r.close()
        self._renderers = []
        self.data = None  # a closed scene renders nothing


class RenderScene(_Scene):
    """The render scene of the ideal engine (module docstring), compiled, one renderer per camera."""

    def __init__(self, packages: Sequence[BoxBody], obstacles: Sequence[BoxBody], cameras: Sequence[CameraPose], extent_m: float) -> None:
        self.packages = list(packages)
        super().__init__(build_render_spec(packages, obstacles, cameras, extent_m).compile(), cameras, np.array([label_height_m(p) for p in packages]))
        self.half_height_m = np.array([p.height_m / 2 for p in packages])

    def pose(self, poses_xyyaw: np.ndarray) -> None:
        """Put the boxes at the (n, 3) planar poses [m, m, rad]."""
        self.data.mocap_pos[:] = np.column_stack([poses_xyyaw[:, :2], self.half_height_m])
        self.data.mocap_quat[:] = _yaw_quat(poses_xyyaw[:, 2])
        mujoco.mj_kinematics(self.model, self.data)
        mujoco.mj_camlight(self.model, self.data)  # the cameras' poses (mj_kinematics leaves them)


# tessellation of the twin's round geoms (rollers) in camera frames: MuJoCo's 28 x 16 took 3x the
# render time (472 against 156 ms CPU a render, four_packages); from 10 m up a roller is ~2 px wide
TWIN_SLICES, TWIN_STACKS = 8, 4
HIDDEN_GROUP = 5  # the render model's group for parked slots' geoms, which the cameras' scene option leaves out


class TwinScene(_Scene):
    """The twin's own scene (module docstring), mirrored from ``plant`` before each frame."""

    def __init__(self, plant: MujocoPlant, cameras: Sequence[CameraPose]) -> None:
        self.plant = plant
        window = plant.layout == "window"
        spec = build.build_spec(plant.floor, plant.params, plant.packages, plant.obstacles, n_slots=plant.n_slots if window else None)
        dict_ = markers.dictionary(len(plant.packages))
        for i, box in enumerate(plant.packages):  # mocap bodies after every simulated one: the ids of those stay the plant's
            label = spec.worldbody.add_body(name=f"label{i}", mocap=True, pos=[*box.start_xyyaw[:2], -1.0])
            _add_label(label, box, _label_material(spec, dict_, i), 0.0)
        _add_cameras(spec, cameras)
        ground = spec.geom("ground_visual")  # the hall floor around the conveyor, as the render scene's (not the void)
        ground.size[:2] = [plant.floor.width_m / 2 + SCENE_BORDER_M, plant.floor.height_m / 2 + SCENE_BORDER_M]
        spec.visual.quality.numslices, spec.visual.quality.numstacks = TWIN_SLICES, TWIN_STACKS
        spec.memory = -1  # MuJoCo's default arena: the render data runs kinematics only, never contacts
        for light in spec.lights:  # the viewer's sun lights the tops and leaves the side faces black
            light.active = False
        _ring_light(spec)
        model = spec.compile()
        sim = plant.model
        n = len(plant.packages)
        same = np.array_equal(model.geom_type[: sim.ngeom], sim.geom_type) and np.array_equal(model.body_mocapid[sim.nbody :], np.arange(n))
        if (model.nbody - n, model.nq, model.ngeom - n) != (sim.nbody, sim.nq, sim.ngeom) or not same:
            raise RuntimeError(f"the twin's render model has {model.nbody} bodies and {model.nq} qpos, the plant {sim.nbody} (+ {n} labels) and {sim.nq}")
        self._nbody = sim.nbody
        self._label_offset = np.column_stack([np.zeros((n, 2)), [p.height_m / 2 + LABEL_LIFT_M for p in plant.packages]])
        top = parts.envelope_top_z_m(plant.params)  # the boxes rest on the rollers' tops
        super().__init__(model, cameras, np.array([top + label_height_m(p) for p in plant.packages]))
        self.option.geomgroup[HIDDEN_GROUP] = 0
        self._slot_geoms = [np.flatnonzero(plant.index.geom_slot == s) for s in range(plant.n_slots)] if window else []
        self._group = model.geom_group.copy()

    def pose(self, poses_xyyaw: np.ndarray) -> None:
        """The plant's state, with each box moved in the plane to its (n, 3) pose [m, m, rad]
        (an exposure's sub-frame) and its height, tilt and the rollers' angles as they are now."""
        sim, simdata, idx = self.plant.model, self.plant.data, self.plant.index
        m, d = self.model, self.data
        d.qpos[:] = simdata.qpos
        m.body_pos[: self._nbody] = sim.body_pos  # the window's slots where the engine put them
        m.body_quat[: self._nbody] = sim.body_quat
        if self._slot_geoms:
            m.geom_group[:] = self._group
            for s in np.flatnonzero(~self.plant.slots.active()):
                m.geom_group[self._slot_geoms[s]] = HIDDEN_GROUP
        now = self.plant.package_poses()
        for i, adr in enumerate(idx.pkg_qpos):
            d.qpos[adr : adr + 2] = poses_xyyaw[i, :2]
            turn = _yaw_quat(np.array([poses_xyyaw[i, 2] - now[i, 2]]))[0]
            q = np.empty(4)
            mujoco.mju_mulQuat(q, turn, simdata.qpos[adr + 3 : adr + 7])
            d.qpos[adr + 3 : adr + 7] = q
            mujoco.mju_rotVecQuat(d.mocap_pos[i], self._label_offset[i], q)  # the label on the box's top face, tilt included
            d.mocap_pos[i] += d.qpos[adr : adr + 3]
            d.mocap_quat[i] = q
        mujoco.mj_kinematics(m, d)
        mujoco.mj_camlight(m, d)
