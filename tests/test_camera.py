"""The camera model (omnitwin/sim/vision): pinhole against the renderer, per-package dropouts,
short headless camera runs on both engines, recordings, and bad camera settings (exit 2)."""

import math
from pathlib import Path

import numpy as np
import pytest

from omnitwin.cli.main import main
from omnitwin.io.recording import RerunRecorder
from omnitwin.model.geometry import BoxBody
from omnitwin.model.optics import CameraPose, floor_grid_xyz
from omnitwin.model.params import parameter_set
from omnitwin.scenario.camera import RIG_BORDER_M, RIG_TOP_Z_M, floor_extent, with_camera_model
from omnitwin.scenario.load import ScenarioError, load_scenario, parse_scenario
from omnitwin.scenario.schema import SensingSpec
from omnitwin.sim.runner import Simulation, run_scenario
from omnitwin.sim.sensing import Camera
from omnitwin.sim.vision import detect, markers
from omnitwin.sim.vision.pipeline import VisionSource
from omnitwin.sim.vision.scene import HIDDEN_GROUP, RenderScene, TwinScene, label_height_m

from .conftest import ROOT
from .test_recording import read

CAMERA = {"position_m": [0.9, 0.8, 2.0], "resolution_px": [320, 288]}  # 7 mm per pixel on the 1.8 m x 1.6 m floor


def scenario_data(**sensing) -> dict:
    """Two 0.6 x 0.4 m boxes on a 1.8 m x 1.6 m floor, driven by the pose controller along x."""
    return {
        "duration_s": 1.5,
        "floor": {"width_m": 1.8, "height_m": 1.6},
        "sensing": {"model": "camera", "rate_hz": 20.0, "cameras": [CAMERA], **sensing},
        "packages": [
            {"name": "A", "size_m": [0.6, 0.4, 0.2], "start": [0.45, 0.4, 0.0], "trajectory": [[0.45, 0.4], [1.2, 0.4]], "controller": "pose"},
            {"name": "B", "size_m": [0.6, 0.4, 0.2], "start": [0.45, 1.2, 0.3], "trajectory": [[0.45, 1.2], [1.2, 1.2]], "controller": "pose"},
        ],
    }


def load(data: dict):
    return parse_scenario(data, Path("camera.toml"))


def test_back_projection_inverts_projection():
    rng = np.random.default_rng(3)
    camera = CameraPose("c", (1.0, 2.0, 3.0), (1.5, 1.0, 0.0), 55.0, (640, 480))  # tilted
    points = np.column_stack([rng.uniform(0.0, 3.0, (50, 2)), np.full(50, 0.2)])
    uv, front = camera.project(points)
    assert front.all()
    np.testing.assert_allclose(camera.back_project(uv, 0.2), points, atol=1e-9)


def test_pinhole_model_matches_the_rendered_marker():
    """The detected corners sit where the pinhole model projects the marker's true corners: the
    intrinsics (fovy, resolution, principal point) and the texture's orientation are MuJoCo's.
    Each corner within 1 px: the contour refinement sits ~0.65 px inside the black square's edge
    (measured; the outermost dark pixels' centres), a bias that cancels in the marker's centre,
    which must match to 0.1 px (a half-pixel principal point or a flipped axis would not)."""
    box = BoxBody("a", 0.6, 0.4, 0.2, 1.0, (0.0, 0.0, 0.0))
    camera = CameraPose("c", (0.9, 0.8, 2.0), (0.9, 0.8, 0.0), 60.0, (320, 288))
    scene = RenderScene([box], [], [camera], 5.0)
    try:
        pose = np.array([[1.1, 0.7, 0.6]])
        image = scene.render([pose])[0]
    finally:
        scene.close()
    found = detect.detect(detect.make_detector(markers.dictionary(1)), camera, image, 1)
    assert list(found.ids) == [0]
    half = markers.marker_side_m(box.width_m) / 2
    # OpenCV's corner order: the marker image's top-left, top-right, bottom-right, bottom-left
    local = np.array([[-half, half], [half, half], [half, -half], [-half, -half]])
    c, s = math.cos(pose[0, 2]), math.sin(pose[0, 2])
    world = local @ np.array([[c, s], [-s, c]]) + pose[0, :2]
    expected, _ = camera.project(np.column_stack([world, np.full(4, label_height_m(box))]))
    np.testing.assert_allclose(found.corners_px[0], expected, atol=1.0)
    np.testing.assert_allclose(found.corners_px[0].mean(axis=0), expected.mean(axis=0), atol=0.1)
    np.testing.assert_allclose(detect.marker_poses(camera, found.corners_px, np.array([label_height_m(box)]))[0], pose[0], atol=2e-3)


class _Blind:
    """A frame source that misses package 1 after its first frame."""

    def __init__(self) -> None:
        self.calls = 0

    def observe(self, true_xyyaw):
        pass

    def frame(self, t_s, true_xyyaw):
        self.calls += 1
        out = true_xyyaw.copy()
        if self.calls > 2:
            out[1] = np.nan
        return t_s, out


@pytest.mark.parametrize("policy", ["hold", "predict"])
def test_a_missed_detection_is_a_dropout_of_that_package(policy):
    spec = SensingSpec(model="camera", rate_hz=100.0, exposure_s=0.0, processing_s=0.0, dropout_policy=policy)
    camera = Camera(spec, 0.01, np.random.default_rng(0), _Blind())
    seen = [camera.measure(0.01 * k, np.array([[0.1 * k, 0.0, 0.0], [0.2 * k, 1.0, 0.0]])) for k in range(5)]
    np.testing.assert_allclose(seen[4][0], [0.4, 0.0, 0.0])  # package 0 is still seen
    if policy == "hold":
        np.testing.assert_allclose(seen[4][1], [0.2, 1.0, 0.0])  # its last detection, at k = 1
    else:
        np.testing.assert_allclose(seen[4][1], [0.8, 1.0, 0.0], atol=1e-12)  # moved on at 20 m/s


@pytest.mark.slow
@pytest.mark.parametrize("engine", ["ideal", "mujoco"])
def test_short_camera_run_headless(engine, tmp_path):
    """1.5 s of a camera run: every frame rendered and decoded within the calibration budgets
    (validate_camera: 10 mm p95, 2 deg p95, at this rig's finer 7 mm per pixel), the controllers
    fed by it, the frames in the recording."""
    scenario = load(scenario_data())
    recorder = RerunRecorder(tmp_path / "run.rrd")
    result = run_scenario(scenario, engine, recorders=(recorder,), params=None)
    cam = result.metrics["camera"]
    assert cam["frames"] == 31  # 20 Hz over 1.5 s, both ends
    assert cam["detection_rate"] >= 0.99
    assert 0 < cam["position_error_p95_m"] <= 0.010
    assert 0 < cam["yaw_error_p95_deg"] <= 2.0
    assert result.aborted is None
    moved = result.true_xyyaw[-1, :, 0] - result.true_xyyaw[0, :, 0]
    assert np.all(moved > 0.1), moved  # the pose controller drove both boxes along x on the camera's poses
    error = np.hypot(*(result.measured_xyyaw[:, :, :2] - result.true_xyyaw[:, :, :2]).T)
    assert 0 < np.max(error) < 0.1  # latency and pixels, not the truth
    chunks = read(tmp_path / "run.rrd")
    assert "/camera/C1/image" in chunks and "/camera/C1/detections" in chunks


@pytest.mark.slow
def test_the_twin_camera_sees_the_twin_model():
    """On the twin the cameras render the plant's own model (rollers, window slots, the boxes'
    3D poses), mirrored before each frame: a box moved in the plant moves in the frame, the
    simulated model holds no camera or label, and parked window slots are left out of the frame."""
    scenario = with_camera_model(load_scenario(ROOT / "scenarios/paper/four_packages.toml", engine="mujoco"))
    sim = Simulation([scenario], "mujoco", [parameter_set("physical")])
    sim.reset()
    try:
        plant = sim.runs[0].plant
        source = sim.runs[0].camera.source
        assert isinstance(source, VisionSource) and isinstance(source.scene, TwinScene)
        assert plant.model.ncam == 0 and source.scene.model.nbody == plant.model.nbody + len(scenario.packages)
        true = plant.package_poses()
        _, seen = source.frame(0.0, true)
        assert np.all(np.hypot(*(seen[:, :2] - true[:, :2]).T) < 0.010), seen - true  # the at-rest budget of validate_camera
        plant.data.qpos[plant.index.pkg_qpos[1]] += 0.25  # the plant's box 1 moves 0.25 m along x; the others stay
        moved = plant.package_poses()
        source.observe(moved)  # at rest there (no blur from the jump)
        _, seen = source.frame(0.01, moved)
        np.testing.assert_allclose(seen[:, 0] - true[:, 0], [0.0, 0.25, 0.0, 0.0], atol=0.010)
        parked = ~plant.slots.active()
        assert parked.any() and plant.layout == "window"
        groups = source.scene.model.geom_group[: plant.model.ngeom][plant.index.geom_slot >= 0]
        assert np.all((groups == HIDDEN_GROUP) == parked[plant.index.geom_slot[plant.index.geom_slot >= 0]])
    finally:
        sim.close()


@pytest.mark.parametrize("engine", ["ideal", pytest.param("mujoco", marks=pytest.mark.slow)])
def test_camera_runs_are_deterministic(engine):
    data = scenario_data()
    data["duration_s"] = 0.3
    a, b = (run_scenario(load(data), engine) for _ in range(2))
    np.testing.assert_array_equal(a.measured_xyyaw, b.measured_xyyaw)
    np.testing.assert_array_equal(a.true_xyyaw, b.true_xyyaw)


BAD = {
    "sees_no_floor": ({"cameras": [{"position_m": [0.9, 0.8, 2.0], "look_at_m": [0.9, 0.8, 5.0]}]}, "sensing.cameras[0]", "sees no floor"),
    "below_the_floor": ({"cameras": [{"position_m": [0.9, 0.8, -1.0]}]}, "sensing.cameras[0]", "sees no floor"),
    "far_away": ({"cameras": [{"position_m": [500.0, 0.8, 2.0]}]}, "sensing.cameras[0]", "sees no floor"),
    "resolution_0": ({"cameras": [{"position_m": [0.9, 0.8, 2.0], "resolution_px": [0, 480]}]}, "sensing.cameras[0].resolution_px[0]", "must be > 0 (>= 16"),
    "resolution_huge": ({"cameras": [{"position_m": [0.9, 0.8, 2.0], "resolution_px": [640, 100000]}]}, "sensing.cameras[0].resolution_px[1]", "<= 4096"),
    "resolution_fraction": ({"cameras": [{"position_m": [0.9, 0.8, 2.0], "resolution_px": [640.5, 480]}]}, "sensing.cameras[0].resolution_px", "whole pixels"),
    "rate_above_control": ({"rate_hz": 200.0}, "sensing.rate_hz", "above the control rate"),
    "exposure_too_long": ({"exposure_s": 0.05}, "sensing.exposure_s", "longer than control_period_s"),
    "gaussian_noise_too": ({"noise_std_m": 0.1}, "sensing.noise_std_m", "not with model = 'camera'"),
}


@pytest.mark.parametrize("case", BAD, ids=list(BAD))
def test_bad_camera_settings_are_scenario_errors(case):
    sensing, key, reason = BAD[case]
    data = scenario_data()
    data["sensing"].update(sensing)
    with pytest.raises(ScenarioError) as err:
        load(data)
    assert err.value.key == key and reason in err.value.reason, str(err.value)


def test_camera_keys_need_the_camera_model():
    data = scenario_data()
    data["sensing"]["model"] = "gaussian"
    with pytest.raises(ScenarioError) as err:
        load(data)
    assert err.value.key == "sensing.cameras"


def test_bad_camera_exits_2_with_one_line(tmp_path, capsys):
    path = tmp_path / "bad.toml"
    path.write_text(
        'duration_s = 1.0\n[floor]\nwidth_m = 1.8\nheight_m = 1.6\n[sensing]\nmodel = "camera"\n'
        "[[sensing.cameras]]\nposition_m = [0.9, 0.8, 2.0]\nresolution_px = [0, 480]\n"
        "[[packages]]\nstart = [0.9, 0.8, 0.0]\n"
    )
    assert main(["run", str(path), "--out", str(tmp_path / "out"), "--no-record"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "sensing.cameras[0].resolution_px[0]" in err[0], err
    assert not (tmp_path / "out").exists()


def test_default_rig_sees_the_whole_floor_at_box_height():
    """The paper floor under the camera model's default rig (with_camera_model): one camera that
    sees every point of the tiled floor at the height of a 0.2 m box top, dropouts kept."""
    base = load_scenario(ROOT / "scenarios" / "faults" / "camera_dropout_100ms.toml")
    scenario = with_camera_model(base)
    assert scenario.sensing.model == "camera" and scenario.sensing.dropouts_s == base.sensing.dropouts_s
    (camera,) = scenario.sensing.cameras
    grid = floor_grid_xyz(*floor_extent(scenario.floor))
    grid[:, 2] = 0.2
    assert camera.sees(grid).all()
    assert camera.ground_sample_m(0.0) <= 0.016  # z = 0, where a pixel is largest
    (x0, x1), (y0, y1) = floor_extent(scenario.floor)
    b = RIG_BORDER_M
    border = np.array([[x, y, RIG_TOP_Z_M] for x in (x0 - b, x1 + b) for y in (y0 - b, y1 + b)])  # its corners at the rig's design height
    assert camera.sees(border).all()
    assert not camera.sees(border + [[0.05, 0.05, 0.0]] * np.sign(border - [[5.0, 5.0, 0.0]])).all()  # and just so: the rig is no higher than needed
