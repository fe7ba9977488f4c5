"""The [sensing] table of the camera model: its keys checked against each other and the floor.

A bad camera is a scenario error (exit 2, one line): a camera that sees no floor, a resolution
outside [MIN_RESOLUTION_PX, MAX_RESOLUTION_PX] or not whole pixels, a rig of more than
MAX_RIG_PIXELS, a frame rate above the control rate, an exposure longer than the control period
(the blur interpolates the poses between two control steps), or Gaussian-model keys (the camera
makes its own errors). Without [[sensing.cameras]] the rig is one overhead camera that sees the
whole floor (:func:`omnitwin.model.optics.overhead_rig`).
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any

from omnitwin.model.floor import Floor
from omnitwin.model.optics import CameraPose, floor_grid_xyz, overhead_rig
from omnitwin.scenario.fields import Fail, check_name, validate
from omnitwin.scenario.keys import CAMERA, MAX_RESOLUTION_PX, MAX_RIG_PIXELS
from omnitwin.scenario.schema import Scenario, ScenarioError, SensingSpec

CAMERA_ONLY = ("cameras", "exposure_s", "processing_s", "blur_subframes", "ground_sample_m")
GAUSSIAN_ONLY = ("noise_std_m", "yaw_noise_std_deg", "latency_s")
DEFAULT_RATE_HZ = 25.0  # a machine-vision camera on a conveyor: 25-30 fps
DEFAULT_FOVY_DEG = 60.0
DEFAULT_GROUND_SAMPLE_M = 0.016  # 3.4 px per cell of the 0.33 m marker on a 0.4 m box (omnitwin/sim/vision/markers.py)
DEFAULT_RIG_MAX_PX = 1024
RIG_BORDER_M = 0.3  # the default rig also sees a box that overhangs the floor's edge by this much
# ... at the height of its label: a 0.4 m tall box on the twin's rollers (their tops 8 cm up). At
# z = 0 instead, a 0.2 m box on the twin kept only 13 cm of that border, and labels of boxes over
# the floor's edge fell out of the frame (validate --camera, twin scene: 4 of 120 missed at rest).
RIG_TOP_Z_M = 0.5


def floor_extent(floor: Floor) -> tuple[tuple[float, float], tuple[float, float]]:
    """x and y ranges [m] of the tiled floor (margin included)."""
    m = floor.margin_m
    return (-m, floor.width_m + m), (-m, floor.height_m + m)


def camera_values(values: dict[str, Any], table: dict, floor: Floor, control_period_s: float, fail: Fail) -> dict[str, Any]:
    """values (the validated [sensing] keys) with the camera model's checked in and defaults
    filled (rate_hz, the rig); the Gaussian model's values unchanged."""
    if values["model"] != "camera":
        for key in CAMERA_ONLY:
            if key in table:
                raise fail(f"sensing.{key}", "only for model = 'camera'")
        values.pop("cameras", None)
        return values
    for key in GAUSSIAN_ONLY:
        if key in table:
            raise fail(f"sensing.{key}", "not with model = 'camera': the camera's own errors replace it (latency = exposure_s + processing_s)")
    rate = values.setdefault("rate_hz", DEFAULT_RATE_HZ)
    control_hz = 1.0 / control_period_s
    if rate == 0:
        values["rate_hz"] = control_hz
    elif rate > control_hz * (1 + 1e-9):
        raise fail("sensing.rate_hz", f"frame rate {rate:g} Hz above the control rate {control_hz:g} Hz (1 / control_period_s): frames would be lost")
    if values.get("exposure_s", 0.0) > control_period_s:
        raise fail("sensing.exposure_s", f"longer than control_period_s ({control_period_s:g} s), got {values['exposure_s']:g}")
    ground_sample = values.pop("ground_sample_m", DEFAULT_GROUND_SAMPLE_M)
    tables = values.pop("cameras")
    if tables:
        rig = tuple(_camera(t, i, fail) for i, t in enumerate(tables))
    else:
        (x0, x1), (y0, y1) = floor_extent(floor)
        b = RIG_BORDER_M
        rig = (overhead_rig((x0 - b, x1 + b), (y0 - b, y1 + b), DEFAULT_FOVY_DEG, ground_sample, DEFAULT_RIG_MAX_PX, RIG_TOP_Z_M),)
    _check_rig(rig, floor, fail)
    values["cameras"] = rig
    return values


def _camera(table: dict, i: int, fail: Fail) -> CameraPose:
    prefix = f"sensing.cameras[{i}]."
    v = validate(table, CAMERA, prefix, fail)
    name = check_name(v.get("name", f"C{i + 1}"), prefix + "name", fail)
    x, y, _ = v["position_m"]
    look_at = v.get("look_at_m", (x, y, 0.0))
    if tuple(look_at) == tuple(v["position_m"]):
        raise fail(prefix + "look_at_m", "equals position_m: the camera looks nowhere")
    res = v["resolution_px"]
    if any(r != int(r) for r in res):
        raise fail(prefix + "resolution_px", f"must be whole pixels, got {list(res)}")
    return CameraPose(name, tuple(v["position_m"]), tuple(look_at), v["fovy_deg"], (int(res[0]), int(res[1])))


def _check_rig(rig: tuple[CameraPose, ...], floor: Floor, fail: Fail) -> None:
    names = [c.name for c in rig]
    if len(set(names)) != len(names):
        raise fail("sensing.cameras", f"camera names must be unique, got {names}")
    pixels = sum(c.resolution_px[0] * c.resolution_px[1] for c in rig)
    if pixels > MAX_RIG_PIXELS:
        raise fail("sensing.cameras", f"{pixels:,} pixels per frame over all cameras; at most {MAX_RIG_PIXELS:,} ({MAX_RESOLUTION_PX} px per side)")
    grid = floor_grid_xyz(*floor_extent(floor))
    for i, c in enumerate(rig):
        if not c.sees(grid).any():
            raise fail(f"sensing.cameras[{i}]", f"camera {c.name} at {list(c.position_m)} looking at {list(c.look_at_m)} sees no floor")


def with_camera_model(scenario: Scenario) -> Scenario:
    """The scenario seen by the camera model's default rig and defaults instead of its Gaussian
    sensing (its noise and latency dropped; its dropouts and policy kept): the same scenario file
    under a real vision pipeline (scripts/controller_ensembles.py --sensing camera)."""
    s = scenario.sensing

    def fail(key: str, reason: str) -> ScenarioError:
        return ScenarioError(scenario.path, key, reason)

    values = camera_values({"model": "camera", "cameras": []}, {}, scenario.floor, scenario.control_period_s, fail)
    return replace(scenario, sensing=SensingSpec(dropouts_s=s.dropouts_s, dropout_policy=s.dropout_policy, **values))
