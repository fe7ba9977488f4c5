"""VisionSource: one frame of every camera from the engine's true poses, as the camera model's
source of measured poses (:class:`omnitwin.sim.sensing.Camera`).

A frame triggered at control time t exposes over [t - exposure_s, t]: its ``blur_subframes``
renders are taken at poses interpolated linearly between the previous control step's true poses
and these (the exposure is at most one control period), averaged, and given Gaussian read noise
(READ_NOISE_DN, from the run's seeded generator, so a run stays deterministic). Each camera's
markers are detected; a package seen by several cameras takes the detection nearest an image
centre. A package no camera decodes gets NaN: a missed detection, which the Camera turns into a
dropout of that package alone. The frame is stamped at the start of its exposure, so the
controller gets it exposure_s + processing_s later.

Statistics against the truth at mid-exposure (what the frame shows): detection rate over the
packages on the floor (parked feed slots are not), position and yaw errors, render and detect
time per frame (wall and CPU). They are the ``camera`` section of a run's metrics.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from omnitwin.engines.mujoco.plant import MujocoPlant
from omnitwin.scenario.camera import floor_extent
from omnitwin.scenario.schema import Scenario
from omnitwin.sim.vision import detect, markers
from omnitwin.sim.vision.scene import SCENE_BORDER_M, RenderScene, TwinScene

READ_NOISE_DN = 2.0  # std of the sensor's read noise, in 8-bit grey levels


@dataclass(frozen=True)
class Frame:
    """One frame of the rig, for recorders: each camera's image and detections, and the fused poses."""

    t_s: float
    images: tuple[np.ndarray, ...]
    detections: tuple[detect.Detections, ...]
    poses_xyyaw: np.ndarray  # (n, 3); NaN rows: not detected


class VisionSource:
    """Renders, detects and fuses one frame per call; keeps the run's camera statistics."""

    def __init__(self, scenario: Scenario, rng: np.random.Generator, plant: object = None) -> None:
        """plant: the twin's MujocoPlant, whose own scene the cameras then see (TwinScene); else
        the render scene is posed from the true poses (RenderScene: the ideal engine, validate)."""
        s = scenario.sensing
        self.spec, self.rng = s, rng
        self.period_s = scenario.control_period_s
        bodies = [p.body for p in scenario.packages]
        (x0, x1), (y0, y1) = floor_extent(scenario.floor)
        self._floor_box = (x0, x1, y0, y1)
        extent = max(x1 - x0, y1 - y0) / 2 + SCENE_BORDER_M
        self.scene = TwinScene(plant, s.cameras) if isinstance(plant, MujocoPlant) else RenderScene(bodies, scenario.obstacles, s.cameras, extent)
        self.detector = detect.make_detector(markers.dictionary(len(bodies)))
        self.label_z_m = self.scene.label_z_m
        self.n = len(bodies)
        self.last_frame: Frame | None = None
        self._previous: np.ndarray | None = None
        self._frames = 0
        self._expected = 0
        self._position_errors: list[np.ndarray] = []
        self._yaw_errors: list[np.ndarray] = []
        self._cost_s = np.zeros(4)  # render, detect: wall and CPU (the process's, renderer threads included) [s]

    def observe(self, true_xyyaw: np.ndarray) -> None:
        """The true poses at a control step without a frame: the next frame's blur starts from them."""
        self._previous = true_xyyaw.copy()

    def frame(self, t_s: float, true_xyyaw: np.ndarray) -> tuple[float, np.ndarray]:
        """(stamp [s], (n, 3) poses) of the frame whose exposure ends now, at t_s; NaN rows are missed."""
        before = self._previous if self._previous is not None else true_xyyaw
        self._previous = true_xyyaw.copy()
        e = self.spec.exposure_s
        delta = true_xyyaw - before
        delta[:, 2] = (delta[:, 2] + np.pi) % (2 * np.pi) - np.pi
        ends = np.linspace(0.0, 1.0, self.spec.blur_subframes) if self.spec.blur_subframes > 1 else np.ones(1)
        back = e / self.period_s if e > 0 else 0.0
        subposes = [true_xyyaw - delta * back * (1.0 - a) for a in ends]
        t0, c0 = time.perf_counter(), time.process_time()
        images = [self._noisy(im) for im in self.scene.render(subposes)]
        t1, c1 = time.perf_counter(), time.process_time()
        found = tuple(detect.detect(self.detector, c, im, self.n) for c, im in zip(self.scene.cameras, images, strict=True))
        poses = self._fuse(found)
        self._cost_s += np.array([t1 - t0, time.perf_counter() - t1, c1 - c0, time.process_time() - c1])
        self._score(poses, true_xyyaw - delta * back * 0.5)
        self.last_frame = Frame(t_s - e, tuple(images), found, poses)
        return t_s - e, poses

    def _noisy(self, image: np.ndarray) -> np.ndarray:
        noise = self.rng.standard_normal(image.shape, dtype=np.float32) * READ_NOISE_DN
        return np.clip(image + noise, 0, 255).astype(np.uint8)

    def _fuse(self, found: tuple[detect.Detections, ...]) -> np.ndarray:
        poses = np.full((self.n, 3), np.nan)
        best = np.full(self.n, np.inf)
        for d, camera in zip(found, self.scene.cameras, strict=True):
            if not len(d.ids):
                continue
            estimates = detect.marker_poses(camera, d.corners_px, self.label_z_m[d.ids], d.centre_corners_px)
            for i, dist, pose in zip(d.ids, detect.off_centre(camera, d.corners_px), estimates, strict=True):
                if dist < best[i]:
                    best[i], poses[i] = dist, pose
        return poses

    def _score(self, poses: np.ndarray, truth: np.ndarray) -> None:
        x0, x1, y0, y1 = self._floor_box
        on_floor = (truth[:, 0] >= x0) & (truth[:, 0] <= x1) & (truth[:, 1] >= y0) & (truth[:, 1] <= y1)
        seen = on_floor & np.isfinite(poses[:, 0])
        self._frames += 1
        self._expected += int(np.count_nonzero(on_floor))
        self._position_errors.append(np.hypot(*(poses[seen, :2] - truth[seen, :2]).T))
        self._yaw_errors.append(np.abs((poses[seen, 2] - truth[seen, 2] + np.pi) % (2 * np.pi) - np.pi))

    def metrics(self) -> dict:
        """The ``camera`` section of a run's metrics."""
        pos = np.concatenate(self._position_errors) if self._position_errors else np.zeros(0)
        yaw = np.degrees(np.concatenate(self._yaw_errors)) if self._yaw_errors else np.zeros(0)
        frames = max(self._frames, 1)

        def stat(values: np.ndarray, fn) -> float | None:
            return float(fn(values)) if values.size else None

        return {
            "detection_rate": len(pos) / self._expected if self._expected else None,
            "detections": len(pos),
            "position_error_mean_m": stat(pos, np.mean),
            "position_error_p95_m": stat(pos, lambda v: np.percentile(v, 95)),
            "yaw_error_mean_deg": stat(yaw, np.mean),
            "yaw_error_p95_deg": stat(yaw, lambda v: np.percentile(v, 95)),
            "frames": self._frames,
            "cameras": [c.name for c in self.scene.cameras],
            "resolution_px": [list(c.resolution_px) for c in self.scene.cameras],
            "ms_per_frame": 1e3 * float(self._cost_s[:2].sum()) / frames,  # wall, render + detect
            "ms_per_frame_stages": dict(zip(("render", "detect", "render_cpu", "detect_cpu"), (1e3 * self._cost_s / frames).tolist(), strict=True)),
        }

    def close(self) -> None:
        self.scene.close()
