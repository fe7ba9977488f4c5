"""Faults, drive limits, divergence, interruption, crowding and soak (ideal engine; the twin's are slow tests)."""

import json
import math
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from omnitwin.cli.main import main
from omnitwin.engines.faults import WheelFaults
from omnitwin.engines.ideal import IdealPlant
from omnitwin.engines.mujoco.plant import MujocoPlant
from omnitwin.engines.plant import BoxBody
from omnitwin.model.floor import Floor
from omnitwin.model.params import PAPER, PHYSICAL, DriveLimits
from omnitwin.scenario.load import SensingSpec, load_scenario
from omnitwin.sim.drive import Drive
from omnitwin.sim.faults import wheel_faults
from omnitwin.sim.runner import run_scenario
from omnitwin.sim.sensing import Camera, measure_many

from .conftest import ROOT, rerun_cli


def _camera(**kw) -> Camera:
    return Camera(SensingSpec(**kw), 0.01, np.random.default_rng(0))


def _truth(t: float) -> np.ndarray:
    return np.array([[t, 2 * t, 0.0]])  # a package moving at (1, 2) m/s


def test_camera_rate_and_latency():
    cam = _camera(rate_hz=25.0, latency_s=0.04)
    seen = {round(t, 2): cam.measure(t, _truth(t))[0, 0] for t in np.arange(0, 0.3, 0.01)}
    # frames every 40 ms, delivered 40 ms late: at t = 0.13 the newest deliverable frame is from 0.08
    assert seen[0.13] == pytest.approx(0.08)
    assert seen[0.12] == pytest.approx(0.08)
    assert seen[0.11] == pytest.approx(0.04)
    assert seen[0.02] == pytest.approx(0.0)  # before any frame is old enough: the first frame


def test_camera_dropout_hold_and_predict():
    hold = _camera(dropouts_s=((0.1, 0.1),))
    predict = _camera(dropouts_s=((0.1, 0.1),), dropout_policy="predict")
    for t in np.arange(0, 0.3, 0.01):
        h, p = hold.measure(t, _truth(t)), predict.measure(t, _truth(t))
        if 0.1 <= t < 0.2 - 1e-9:
            assert h[0, 0] == pytest.approx(0.09)  # the last frame before the dropout
            np.testing.assert_allclose(p[0, :2], _truth(t)[0, :2], atol=1e-9)  # exact for constant velocity
        else:
            np.testing.assert_allclose(h[0, :2], _truth(t)[0, :2], atol=1e-12)


def test_a_camera_takes_its_frames_on_time_over_a_long_run():
    # frames are scheduled by index (index x frame period): a schedule summed step by step drifts,
    # and at 10 ms it skipped its 9,173rd frame (t = 91.72 s), handing the controller the last one
    # again; the direct path (measure_many) and the queue agree at every step
    every_step, at_25_hz = _camera(), _camera(rate_hz=25.0)
    direct = _camera()
    assert every_step.direct and not at_25_hz.direct
    for k in range(12_000):
        t, true = k * 0.01, np.array([[float(k), 0.0, 0.0]])
        assert every_step.measure(t, true)[0, 0] == k
        assert measure_many([direct], np.array([t]), true[None])[0, 0, 0] == k
        assert at_25_hz.measure(t, true)[0, 0] == 4 * (k // 4)  # a frame each 0.04 s


def test_drive_limits_clamp_and_slew():
    k_v = 0.6  # m/s per V
    drive = Drive(DriveLimits(max_voltage_v=24.0, max_rim_speed_m_per_s=1.2, max_rim_accel_m_per_s2=3.0), k_v, 0.01, 2)
    out = [drive.apply(np.array([10.0, -10.0])) for _ in range(100)]
    assert out[0] == pytest.approx([0.05, -0.05])  # 3 m/s^2 / 0.6 * 0.01 s = 0.05 V per step
    assert out[-1] == pytest.approx([2.0, -2.0])  # 1.2 m/s / 0.6 = 2 V cap, below the 24 V saturation


def test_the_drive_of_many_members_is_each_members_own_drive():
    # one Drive with a member axis: mixed limits (none, clamp only, clamp and slew) and faults; a
    # member's voltages are the one-member drive's, bit for bit, whichever members are driven
    k_v, wheels = 0.6, 5
    limits = [DriveLimits(), DriveLimits(max_voltage_v=3.0), DriveLimits(max_voltage_v=24.0, max_rim_speed_m_per_s=1.2, max_rim_accel_m_per_s2=3.0)]
    cut = np.zeros(wheels, dtype=bool)
    cut[1] = True
    faults = [None, WheelFaults(cut, np.zeros(wheels, dtype=bool)), WheelFaults(np.zeros(wheels, dtype=bool), cut)]
    alone = [Drive(lim, k_v, 0.01, wheels, f) for lim, f in zip(limits, faults, strict=True)]
    together = Drive(DriveLimits(), k_v, 0.01, wheels, members=3)
    for b, (lim, f) in enumerate(zip(limits, faults, strict=True)):
        together.set_member(b, lim, k_v, f)
    rng = np.random.default_rng(0)
    for step in range(40):
        rows = np.array([0, 1, 2]) if step % 3 else np.array([2, 0])  # some steps drive only some members
        commanded = rng.uniform(-30, 30, (len(rows), wheels))
        got = together.apply(commanded, rows)
        for j, b in enumerate(rows):
            assert np.array_equal(got[j], alone[b].apply(commanded[j]))
    assert np.all(together.apply(np.full((3, wheels), 9.0))[1:, 1] == 0.0)  # the cut wheels get 0 V


def test_a_reused_log_row_keeps_nothing_of_the_previous_run():
    from controllers.conveyor import ControlOutput  # noqa: PLC0415
    from omnitwin.sim.run_log import RunLog, StepControls  # noqa: PLC0415

    def control(owned: list[int]) -> StepControls:
        volts = np.arange(1.0, 9.0)
        ids = np.array([owned], dtype=np.int64)
        out = ControlOutput(volts, np.full(8, -1), *(np.zeros((1, 2)),) * 5, np.ones(1), np.zeros(1), [np.array(owned)], ids)
        return StepControls.stack([out])

    log = RunLog(1, 3, 1, 4)
    rows, k = np.array([0]), np.array([0])
    for owned in ([1, 2, 3, 5], [6]):  # the member's first run owns 4 wheels at step 0; its next run 1
        c = control(owned)
        log.record(rows, k, 0.01, np.zeros((1, 1, 3)), np.zeros((1, 1, 3)), c, c.wheel_voltages_v, np.zeros((1, 1, 2)), {})
    got = log.trimmed(0, 1, 4)
    assert got["wheel_ids"].tolist() == [[[6, -1, -1, -1]]]
    assert got["commanded_v"].tolist() == [[[7.0, 0.0, 0.0, 0.0]]] and got["applied_v"].tolist() == [[[7.0, 0.0, 0.0, 0.0]]]
    log.fit(5, 6)  # a longer run with more slots: what is logged stays, the new slots are padded
    grown = log.trimmed(0, 1, 6)
    assert grown["wheel_ids"].tolist() == [[[6, -1, -1, -1, -1, -1]]] and log.a["t"].shape == (1, 5)
    for step, size in enumerate((1, 1, 2)):  # a signal whose shape changes is not logged at all, nor what was
        log.record(
            rows,
            np.array([step]),
            0.01,
            np.zeros((1, 1, 3)),
            np.zeros((1, 1, 3)),
            c,
            c.wheel_voltages_v,
            np.zeros((1, 1, 2)),
            {"points": np.ones((1, size)), "count": np.ones((1, 1))},
        )
        assert ("points" in log.trimmed(0, step + 1, 6)["diagnostics"]) == (size == 1)
    assert "count" in log.trimmed(0, 3, 6)["diagnostics"]
    # a signal whose shape differs between members (left out of the step's diagnostics, named variable) goes too
    log.record(rows, np.array([3]), 0.01, np.zeros((1, 1, 3)), np.zeros((1, 1, 3)), c, c.wheel_voltages_v, np.zeros((1, 1, 2)), {}, variable=["count"])
    assert "count" not in log.trimmed(0, 4, 6)["diagnostics"]


def test_dead_motors_give_no_drive_and_coast_while_seized_hubs_stand():

    floor = Floor(3.0, 2.0)
    body = BoxBody("P1", 0.8, 0.4, 0.2, 2.0, (1.5, 1.0, 0.0))
    under = floor.wheels_under(np.array([body.start_xyyaw]), body.size_xy[None])[0]
    dead = np.zeros(floor.n_wheels, dtype=bool)
    dead[under[floor.wheel_type[under] == 1]] = True  # every wheel under the box that drives along -y
    volts = np.zeros(floor.n_wheels)
    volts[under] = floor.wheel_drive_xy[under] @ np.array([0.0, 0.3])
    speeds = []
    for faults in (WheelFaults.none(floor.n_wheels), WheelFaults(dead, np.zeros_like(dead))):
        plant = IdealPlant(floor, [PHYSICAL], [[body]], 0.01, faults=[faults]).member(0)
        for _ in range(30):
            plant.step(volts, 0.01)
        speeds.append(plant.package_velocities()[0, 1])
    # +y is driven by the type-1 wheels (d = (0, -1)) at -0.3 V and by types 0 and 2 at +0.15 V:
    # with the type-1 motors dead, only the others drive, so the box is clearly slower
    assert 0 < speeds[1] < 0.8 * speeds[0]
    assert np.all(plant.wheel_currents_a()[dead] == 0.0)

    # a dead free wheel spinning at 20 rad/s coasts down under zeta alone: exp(-zeta t / I_W)
    free_dead = np.zeros(floor.n_wheels, dtype=bool)
    free_dead[0] = True
    plant = IdealPlant(floor, [PHYSICAL], [[]], 0.001, faults=[WheelFaults(free_dead, np.zeros_like(free_dead))]).member(0)
    plant.plant.omega[0, 0] = 20.0  # member 0, wheel 0
    plant.step(np.full(floor.n_wheels, 1.0), 0.001)  # one 1 ms step: a 1 V command must not reach an open circuit
    w = PHYSICAL.wheel
    assert plant.wheel_speeds_rad_s()[0] == pytest.approx(20.0 * math.exp(-0.001 * w.axle_damping_nm_s_per_rad / w.inertia_kg_m2), rel=1e-12)

    s2 = load_scenario(ROOT / "scenarios/faults/seized_wheels.toml")
    seized = wheel_faults(s2).seized
    p = IdealPlant(s2.floor, [PAPER], [[pk.body for pk in s2.packages]], 0.01, faults=[wheel_faults(s2)]).member(0)
    for _ in range(50):
        p.step(np.full(s2.floor.n_wheels, 2.0), 0.01)
    assert np.all(p.wheel_speeds_rad_s()[seized] == 0.0)
    free = ~seized
    free[np.concatenate(s2.floor.wheels_under(p.package_poses(), p.size_xy))] = False  # under the boxes now
    assert np.all(p.wheel_speeds_rad_s()[free] > 10.0)  # the others spin up towards 40.6 rad/s at 2 V


def test_a_seized_wheel_brakes_a_package_sliding_over_it():

    floor = Floor(3.0, 2.0)
    body = BoxBody("P1", 0.8, 0.4, 0.2, 2.0, (1.5, 1.0, 0.0))
    under = floor.wheels_under(np.array([body.start_xyyaw]), body.size_xy[None])[0]
    seized = np.zeros(floor.n_wheels, dtype=bool)
    seized[under[floor.wheel_type[under] == 1]] = True  # the wheels driving along -y
    speeds = []
    for faults in (WheelFaults.none(floor.n_wheels), WheelFaults(np.zeros(floor.n_wheels, bool), seized)):
        plant = IdealPlant(floor, [PHYSICAL], [[body]], 0.01, faults=[faults]).member(0)
        volts = np.zeros(floor.n_wheels)
        volts[under] = floor.wheel_drive_xy[under] @ np.array([0.0, 0.3])
        for _ in range(30):
            plant.step(volts, 0.01)
        speeds.append(plant.package_velocities()[0, 1])
    # the live motors (R = 1 mOhm: nearly stiff speed sources) make up most of the ~4 N drag,
    # so the package loses a few percent of its speed rather than stopping
    assert 0.9 * speeds[0] < speeds[1] < speeds[0] - 1e-3


def test_crowding_has_twelve_packages_and_no_collision():
    s = load_scenario(ROOT / "scenarios/crowding/crowd_12.toml")
    assert len(s.packages) >= 12
    m = run_scenario(s).metrics
    assert m["collisions"] == 0 and m["min_clearance_m"] > 0


@pytest.mark.parametrize("engine", ["ideal", pytest.param("mujoco", marks=pytest.mark.slow)])
def test_soak_first_minute_is_stable_and_delivers(engine):
    s = load_scenario(ROOT / "scenarios/soak/continuous_feed.toml").with_overrides(duration_s=60.0)
    m = run_scenario(s, engine).metrics
    feed = m["feed"]
    assert not m["diverged"] and m["warnings"] == 0 and m["collisions"] == 0
    # two lanes, a release every 3 s from t = 0: 21 released in 60 s; a lane is 8.8 m at 0.6 m/s
    # (14.7 s), so the packages released before t = 45.3 s (16 of them) have arrived
    assert feed["released"] == 21 and feed["delivered"] == 16 and feed["failed"] == 0
    assert feed["throughput_per_hour"] == pytest.approx(feed["delivered"] * 60)


def test_nan_in_the_state_stops_the_run_with_time_and_cause(tmp_path, monkeypatch, capsys):
    original = IdealPlant.package_poses  # what the run loop reads of the ideal engine: (members, packages, 3)
    original_step = IdealPlant.step
    steps = {"n": 0}

    def counting_step(self, *args):
        steps["n"] += 1
        original_step(self, *args)

    def poisoned(self):
        poses = original(self)
        if steps["n"] >= 50:  # from the 51st control step on, t = 0.50 s
            poses[0, 0, 0] = math.nan
        return poses

    monkeypatch.setattr(IdealPlant, "step", counting_step)

    monkeypatch.setattr(IdealPlant, "package_poses", poisoned)
    code = main(["run", str(ROOT / "scenarios/paper/fstc_case1.toml"), "--engine", "ideal", "--out", str(tmp_path), "--no-record"])
    assert code == 1
    metrics = json.loads((tmp_path / "fstc_case1.ideal.metrics.json").read_text())
    assert metrics["diverged"] is True
    assert "t = 0.50" in metrics["aborted"] and "NaN" in metrics["aborted"]  # the first step whose state is poisoned
    assert "diverged at t = 0.50" in capsys.readouterr().err


def test_sigterm_mid_run_leaves_valid_files(tmp_path):
    out = tmp_path / "out"
    old = out / "continuous_feed.ideal.metrics.json"
    out.mkdir()
    old.write_text('{"earlier": true}\n')  # an earlier run's output: replaced only by a complete file
    proc = subprocess.Popen(
        [sys.executable, "-m", "omnitwin", "run", str(ROOT / "scenarios/soak/continuous_feed.toml"), "--engine", "ideal", "--out", str(out)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        cwd=ROOT,
    )
    rrd = out / "continuous_feed.ideal.rrd"
    deadline = time.monotonic() + 120
    # wait until the recording grows past its static part (the first flush: the run is under way)
    first_size = None
    while True:
        assert time.monotonic() < deadline and proc.poll() is None, "the run did not start recording"
        sizes = [f.stat().st_size for f in out.glob(".continuous_feed.ideal.rrd*")]
        if sizes and first_size is None:
            first_size = sizes[0]
        elif sizes and sizes[0] > first_size + 500_000:  # half a megabyte of time series: steps are being logged
            break
        time.sleep(0.2)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err.decode()
    metrics = json.loads(old.read_text())
    assert metrics["aborted"].startswith("interrupted at t =") and 0 < metrics["sim_time_s"] < 600
    assert not list(out.glob(".*.tmp")) and not list(out.glob(".*tmp*"))
    subprocess.run([rerun_cli(), "rrd", "verify", str(rrd)], check=True, capture_output=True)


@pytest.mark.slow
def test_a_mujoco_warning_stops_the_twin_with_time_and_cause(tmp_path, monkeypatch, capsys):
    """A NaN velocity makes MuJoCo warn (mjWARN_BADQVEL) and reset; the run loop must stop there."""

    monkeypatch.chdir(tmp_path)  # MuJoCo's default is to write MUJOCO_LOG.TXT into the working directory

    original = MujocoPlant.step
    calls = {"n": 0}

    def poisoned_step(self, voltages, duration_s):
        calls["n"] += 1
        if calls["n"] == 30:  # after 0.3 s
            self.data.qvel[self.index.pkg_dof[0]] = math.nan
        original(self, voltages, duration_s)

    monkeypatch.setattr(MujocoPlant, "step", poisoned_step)
    code = main(["run", str(ROOT / "scenarios/paper/fstc_case2.toml"), "--engine", "mujoco", "--out", str(tmp_path / "out"), "--no-record", "--duration", "1"])
    assert code == 1
    metrics = json.loads((tmp_path / "out" / "fstc_case2.mujoco.metrics.json").read_text())
    assert metrics["diverged"] is True and metrics["warnings"] >= 1
    assert "t = 0.300 s" in metrics["aborted"] and "mjWARN_BADQVEL" in metrics["aborted"]
    assert "diverged at t = 0.300 s" in capsys.readouterr().err
    assert not (tmp_path / "MUJOCO_LOG.TXT").exists()  # the twin counts warnings itself, and writes nothing outside --out


@pytest.mark.slow
def test_the_twin_is_bit_identical_for_one_seed_and_differs_for_another():
    s = load_scenario(ROOT / "scenarios/paper/two_packages_noise.toml").with_overrides(duration_s=1.0)
    a, b = run_scenario(s, "mujoco"), run_scenario(s, "mujoco")
    c = run_scenario(s.with_overrides(seed=3), "mujoco")
    np.testing.assert_array_equal(a.true_xyyaw, b.true_xyyaw)
    np.testing.assert_array_equal(a.command_xy, b.command_xy)
    strip = lambda m: {k: v for k, v in m.items() if k not in ("wall_time_s", "real_time_factor")}  # noqa: E731
    assert strip(a.metrics) == strip(b.metrics)
    assert not np.array_equal(a.true_xyyaw, c.true_xyyaw)


@pytest.mark.slow
def test_metrics_file_is_written_when_a_value_is_undefined(tmp_path):
    """Parked feed slots have no wheel under them, so the twin's slip is undefined (NaN) for them:
    the metrics file must still be written, with null there (JSON has no NaN)."""
    code = main(["run", str(ROOT / "scenarios/soak/continuous_feed.toml"), "--engine", "mujoco", "--duration", "2", "--no-record", "--out", str(tmp_path)])
    assert code == 0
    metrics = json.loads((tmp_path / "continuous_feed.mujoco.metrics.json").read_text())
    slips = {p["name"]: p["max_slip_m_per_s"] for p in metrics["packages"]}
    assert slips["F12"] is None  # never released in 2 s
    assert slips["F1"] is not None and slips["F1"] >= 0  # released at t = 0


def test_a_member_that_cannot_open_closes_what_was_opened(monkeypatch):
    """Simulation.reset: when member 1's camera fails to open, every twin plant already built is
    closed (no MjData or renderer is left behind) and the error reaches the caller."""
    import omnitwin.sim.member as member  # noqa: PLC0415  (the module whose make_camera is patched)
    import omnitwin.sim.runner as runner  # noqa: PLC0415

    scenario = load_scenario(ROOT / "scenarios" / "paper" / "fstc_case1.toml").with_overrides(duration_s=0.1)
    opened, closed = [], []
    real_camera, real_close = member.make_camera, MujocoPlant.close

    def camera(s, rng, plant=None):
        opened.append(plant)
        if len(opened) == 2:
            raise RuntimeError("no EGL display")
        return real_camera(s, rng, plant)

    def close(self):
        closed.append(self)
        real_close(self)

    monkeypatch.setattr(member, "make_camera", camera)
    monkeypatch.setattr(MujocoPlant, "close", close)
    sim = runner.Simulation([scenario, scenario], "mujoco", [PHYSICAL, PHYSICAL])
    with pytest.raises(RuntimeError, match="no EGL display"):
        sim.reset()
    assert len(opened) == 2 and {id(p) for p in closed} >= {id(p) for p in opened} and sim.runs == []
