"""``omnitwin validate --camera``: the camera model's calibration against the true poses.

The rig under test is the one a paper scenario gets (scenarios/paper: a 10 m x 10 m floor with a
0.5 m margin, the default overhead camera, 0.8 x 0.4 x 0.2 m boxes). Each case renders FRAMES
frames of PACKAGES boxes at random poses over the whole floor, uniform in position, and in yaw
either uniform ("random", moving in a random direction) or square to the camera ("aligned": a
multiple of 90 degrees, moving along x or y, as boxes mostly do on a conveyor; the case where
the pixel grid quantises edges worst), at the case's speed, through the run's own pipeline
(omnitwin/sim/vision: render with blur, read noise, detection, back-projection), and compares
the detections with the truth at mid-exposure. Seeded: the same figures on one machine, except
the wall times.

Every case runs on both scenes a camera can see (omnitwin/sim/vision/scene.py): the render scene
of the ideal engine, and the twin's own scene, where the boxes are placed on the twin's rollers
at each frame's poses (``MujocoPlant.place_package``, which moves the window's wheels under them),
with the same budgets. The cost items are each scene's mean over its cases.
"""

from __future__ import annotations

import math
import time
from pathlib import Path

import numpy as np

from omnitwin.analysis.validate import Item, Validation
from omnitwin.model.geometry import BoxBody, rectangle_corners, rectangles_overlap
from omnitwin.model.params import parameter_set
from omnitwin.scenario.load import parse_scenario
from omnitwin.scenario.schema import Scenario
from omnitwin.sim.runner import make_plant
from omnitwin.sim.vision.pipeline import VisionSource

CASES = ((0.0, "random"), (0.0, "aligned"), (0.5, "random"), (1.0, "random"), (1.0, "aligned"))  # speed [m/s], yaw
SCENES = ("render", "twin")  # the ideal engine's render scene; the twin's own (physical parameter set)
FRAMES = 30
PACKAGES = 4
SEED = 2026
BOX = BoxBody("box", 0.8, 0.4, 0.2, 2.0, (0.0, 0.0, 0.0))

# --- Budgets -----------------------------------------------------------------------------------
# Position: the controllers converge to 0.1 m (convergence_tolerance_m) and FICA keeps boxes apart
# by a few cm, so the camera's error must be an order below: 10 mm at rest (about half a pixel of
# the default rig, 16 mm), 20 mm moving (plus the blur of a 4 ms exposure: 4 mm at 1 m/s, and the
# interpolated pose of the mid-exposure instant).
POSITION_P95_MM = {0.0: 10.0, 0.5: 20.0, 1.0: 20.0}
POSITION_MEAN_MM = {0.0: 5.0, 0.5: 10.0, 1.0: 10.0}
# Yaw: 2 degrees turn a 0.8 m box's corner by 14 mm, the position budget's size; 3 moving.
YAW_P95_DEG = {0.0: 2.0, 0.5: 3.0, 1.0: 3.0}
YAW_MEAN_DEG = {0.0: 1.0, 0.5: 1.5, 1.0: 1.5}
# Detection: a miss is a dropout of that package (held or predicted); at 25 Hz a 95 % rate leaves
# one frame in twenty to bridge, well inside what the dropout scenarios already survive (100 ms).
DETECTION_RATE = {0.0: 0.99, 0.5: 0.95, 1.0: 0.95}
# Cost, in CPU time of the process (the renderer's threads included; wall time on a shared
# machine says more about the neighbours): a 20 s run at 25 Hz takes 500 frames, so 200 ms of
# render and 50 ms of detection per frame add at most ~2 CPU minutes to a paper run.
RENDER_MS = 200.0
DETECT_MS = 50.0


def calibration_scenario() -> Scenario:
    """The rig of the paper scenarios with PACKAGES boxes (their start poses do not matter)."""
    packages = [
        {"name": f"P{i + 1}", "size_m": [BOX.length_m, BOX.width_m, BOX.height_m], "start": [1.0 + 2.0 * i, 1.0, 0.0], "controller": "none"}
        for i in range(PACKAGES)
    ]
    data = {"duration_s": 1.0, "floor": {"width_m": 10.0, "height_m": 10.0, "margin_m": 0.5}, "sensing": {"model": "camera"}, "packages": packages}
    return parse_scenario(data, Path("validate-camera"))


def random_poses(rng: np.random.Generator, scenario: Scenario, aligned: bool = False) -> np.ndarray:
    """(PACKAGES, 3) poses over the tiled floor with no two boxes overlapping (redrawn until so);
    aligned: yaw a multiple of 90 degrees."""
    floor = scenario.floor
    lo, hi = -floor.margin_m, (floor.width_m + floor.margin_m, floor.height_m + floor.margin_m)
    while True:
        yaw = rng.integers(-1, 3, PACKAGES) * (math.pi / 2) if aligned else rng.uniform(-math.pi, math.pi, PACKAGES)
        poses = np.column_stack([rng.uniform(lo, hi[0], PACKAGES), rng.uniform(lo, hi[1], PACKAGES), yaw])
        corners = rectangle_corners(poses, BOX.size_xy)
        if not any(rectangles_overlap(corners[i : i + 1], corners[j : j + 1])[0] for i in range(PACKAGES) for j in range(i)):
            return poses


def measure(speed_m_s: float, yaw: str, scenario: Scenario, rng: np.random.Generator, scene: str = "render") -> dict:
    """The camera statistics of FRAMES frames of one case (VisionSource.metrics) on one scene."""
    plant = make_plant(scenario, parameter_set("physical")) if scene == "twin" else None
    period = scenario.control_period_s
    aligned = yaw == "aligned"
    try:
        source = VisionSource(scenario, rng, plant)
        try:
            for k in range(FRAMES):
                now = random_poses(rng, scenario, aligned)
                heading = rng.integers(0, 4, PACKAGES) * (math.pi / 2) if aligned else rng.uniform(-math.pi, math.pi, PACKAGES)
                before = now - np.column_stack([np.cos(heading), np.sin(heading), np.zeros(PACKAGES)]) * speed_m_s * period
                if plant is not None:
                    for i, pose in enumerate(now):
                        plant.place_package(i, pose)
                source.observe(before)
                source.frame(k * period, now)
            return source.metrics()
        finally:
            source.close()
    finally:
        if plant is not None:
            plant.close()


def _items(speed: float, yaw: str, m: dict, scene: str) -> list[Item]:
    at = f"camera ({scene} scene) at {speed:g} m/s, {yaw} yaw"
    mm = 1e3
    return [
        Item(f"{at}: position error mean", m["position_error_mean_m"] * mm, POSITION_MEAN_MM[speed], "mm"),
        Item(f"{at}: position error p95", m["position_error_p95_m"] * mm, POSITION_P95_MM[speed], "mm"),
        Item(f"{at}: yaw error mean", m["yaw_error_mean_deg"], YAW_MEAN_DEG[speed], "deg"),
        Item(f"{at}: yaw error p95", m["yaw_error_p95_deg"], YAW_P95_DEG[speed], "deg"),
        Item(f"{at}: detection rate", m["detection_rate"], DETECTION_RATE[speed], "of boxes", at_least=True),
    ]


def run_camera_validation(progress=None) -> Validation:
    """Every case of CASES on the paper rig, on each of SCENES; each scene's cost per frame over its cases."""
    scenario = calibration_scenario()
    items, results, seconds = [], {}, {}
    for scene in SCENES:
        rng = np.random.default_rng(SEED)  # both scenes see the same poses
        for speed, yaw in CASES:
            case = f"{scene}_{speed:g}_m_s_{yaw}"
            if progress is not None:
                progress(f"camera ({scene} scene) at {speed:g} m/s, {yaw} yaw")
            t0 = time.perf_counter()
            results[case] = m = measure(speed, yaw, scenario, rng, scene)
            seconds[case] = time.perf_counter() - t0
            items.extend(_items(speed, yaw, m, scene))
    for scene in SCENES:  # each scene's own cost: a twin camera run pays the twin's
        own = [r for case, r in results.items() if case.startswith(f"{scene}_")]
        render = float(np.mean([r["ms_per_frame_stages"]["render_cpu"] for r in own]))
        detect = float(np.mean([r["ms_per_frame_stages"]["detect_cpu"] for r in own]))
        items += [
            Item(f"camera ({scene} scene): render per frame, CPU", render, RENDER_MS, "ms"),
            Item(f"camera ({scene} scene): detect per frame, CPU", detect, DETECT_MS, "ms"),
        ]
    camera = scenario.sensing.cameras[0]
    rig = f"camera {camera.resolution_px[0]}x{camera.resolution_px[1]} px, {1e3 * camera.ground_sample_m(BOX.height_m):.1f} mm/px"
    title = f"validate --camera: paper rig, {rig}, {FRAMES} frames of {PACKAGES} boxes a case, render and twin scenes"
    return Validation("camera", scenario.control_period_s, items, results, seconds, title=title)
