"""The render scene: its own small MJCF (floor, labelled boxes, obstacles, cameras) built with
MjSpec, posed from an engine's true poses, rendered offscreen (Mesa's EGL: no display needed).

Packages are mocap bodies, so posing them is a copy into ``data.mocap_pos/quat``, then
``mj_kinematics`` and ``mj_camlight``; nothing is simulated here. Shadows are off (one overhead light, and llvmpipe
renders a shadow map per frame at twice the cost). The floor carries a grey checker at the module
pitch so the detector sees edges and corners besides the markers, as it would over rollers.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import mujoco
import numpy as np

from omnitwin.model.geometry import BoxBody
from omnitwin.model.optics import CameraPose
from omnitwin.sim.vision import markers

BOX_RGBA = (0.76, 0.62, 0.42, 1.0)  # cardboard
OBSTACLE_RGBA = (0.45, 0.2, 0.2, 1.0)
FLOOR_CHECKER_M = 0.36  # the module pitch
LABEL_LIFT_M = 0.0005  # the label geom floats this far above the box top (no z-fighting)
HEADLIGHT = (0.45, 0.55)  # ambient, diffuse


def label_height_m(box: BoxBody) -> float:
    """Height of a package's label above the conveying plane [m]: the plane its corners are back-projected on."""
    return box.height_m + LABEL_LIFT_M


def _yaw_quat(yaw: np.ndarray) -> np.ndarray:
    return np.column_stack([np.cos(yaw / 2), np.zeros_like(yaw), np.zeros_like(yaw), np.sin(yaw / 2)])


def build_render_spec(packages: Sequence[BoxBody], obstacles: Sequence[BoxBody], cameras: Sequence[CameraPose], extent_m: float) -> mujoco.MjSpec:
    """The render scene's spec: packages p0, p1, ... (mocap, labelled with marker id i), obstacles, cameras."""
    spec = mujoco.MjSpec()
    spec.modelname = "omnitwin_camera_scene"
    spec.visual.quality.shadowsize = 0
    spec.visual.global_.offwidth = max(c.resolution_px[0] for c in cameras)
    spec.visual.global_.offheight = max(c.resolution_px[1] for c in cameras)
    spec.visual.headlight.active = 1
    spec.visual.headlight.ambient = [HEADLIGHT[0]] * 3
    spec.visual.headlight.diffuse = [HEADLIGHT[1]] * 3
    spec.visual.headlight.specular = [0.0] * 3
    checker = spec.add_texture(name="floor", type=mujoco.mjtTexture.mjTEXTURE_2D, builtin=mujoco.mjtBuiltin.mjBUILTIN_CHECKER, width=64, height=64)
    checker.rgb1, checker.rgb2 = [0.32, 0.32, 0.34], [0.22, 0.22, 0.24]
    floor = spec.add_material(name="floor", texrepeat=[1.0 / FLOOR_CHECKER_M] * 2, texuniform=True)
    floor.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = "floor"
    spec.worldbody.add_geom(name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[extent_m, extent_m, 0.1], material="floor")
    dict_ = markers.dictionary(len(packages))
    for i, box in enumerate(packages):
        tex = markers.label_texture(dict_, i)
        texture = spec.add_texture(name=f"label{i}", type=mujoco.mjtTexture.mjTEXTURE_2D, width=tex.shape[1], height=tex.shape[0], nchannel=3)
        texture.data = tex.tobytes()
        material = spec.add_material(name=f"label{i}")
        material.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = f"label{i}"
        body = spec.worldbody.add_body(name=f"p{i}", mocap=True, pos=[*box.start_xyyaw[:2], box.height_m / 2])
        body.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=[box.length_m / 2, box.width_m / 2, box.height_m / 2], rgba=list(BOX_RGBA))
        half = markers.label_side_m(box.width_m) / 2
        body.add_geom(type=mujoco.mjtGeom.mjGEOM_PLANE, size=[half, half, 0.01], pos=[0, 0, box.height_m / 2 + LABEL_LIFT_M], material=f"label{i}")
    for o in obstacles:
        x, y, yaw = o.start_xyyaw
        spec.worldbody.add_geom(
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[o.length_m / 2, o.width_m / 2, o.height_m / 2],
            pos=[x, y, o.height_m / 2],
            quat=[math.cos(yaw / 2), 0, 0, math.sin(yaw / 2)],
            rgba=list(OBSTACLE_RGBA),
        )
    for c in cameras:
        spec.worldbody.add_camera(name=c.name, pos=list(c.position_m), quat=list(c.quat_wxyz()), fovy=c.fovy_deg)
    return spec


class RenderScene:
    """The compiled render scene and one offscreen renderer per camera."""

    def __init__(self, packages: Sequence[BoxBody], obstacles: Sequence[BoxBody], cameras: Sequence[CameraPose], extent_m: float) -> None:
        self.packages, self.cameras = list(packages), list(cameras)
        self.model = build_render_spec(packages, obstacles, cameras, extent_m).compile()
        self.data = mujoco.MjData(self.model)
        self.half_height_m = np.array([p.height_m / 2 for p in packages])
        self._renderers = [mujoco.Renderer(self.model, c.resolution_px[1], c.resolution_px[0]) for c in cameras]

    def pose(self, poses_xyyaw: np.ndarray) -> None:
        """Put the boxes at the (n, 3) planar poses [m, m, rad]."""
        self.data.mocap_pos[:] = np.column_stack([poses_xyyaw[:, :2], self.half_height_m])
        self.data.mocap_quat[:] = _yaw_quat(poses_xyyaw[:, 2])
        mujoco.mj_kinematics(self.model, self.data)
        mujoco.mj_camlight(self.model, self.data)  # the cameras' poses (mj_kinematics leaves them)

    def render(self, subframe_poses: Sequence[np.ndarray]) -> list[np.ndarray]:
        """Each camera's (H, W, 3) uint8 frame: the mean of its renders at each of the (n, 3)
        poses of subframe_poses (the exposure's sub-frames; one pose array gives a sharp frame)."""
        sums = [np.zeros((c.resolution_px[1], c.resolution_px[0], 3), dtype=np.float32) for c in self.cameras]
        for poses in subframe_poses:
            self.pose(poses)
            for acc, camera, renderer in zip(sums, self.cameras, self._renderers, strict=True):
                renderer.update_scene(self.data, camera=camera.name)
                acc += renderer.render()
        return [np.clip(np.rint(acc / len(subframe_poses)), 0, 255).astype(np.uint8) for acc in sums]

    def close(self) -> None:
        for r in self._renderers:
            r.close()
        self._renderers = []
