"""Rerun recordings: read back with rerun.chunk.RrdReader (no viewer) and checked with `rerun rrd verify`."""

import os
import subprocess
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from rerun.chunk import RrdReader

from omnitwin.io.recording import SIGNALS, Paths, RerunRecorder, RrdFile, default_blueprint, entity_paths, recording_id
from omnitwin.io.recording.layout import Layout
from omnitwin.io.recording.paths import PATH_ERROR
from omnitwin.io.recording.series import frame_signals
from omnitwin.io.recording.trails import TRAIL_WINDOW_S, Trails
from omnitwin.model.trajectory import DRAW_POINTS, distance_to_polyline
from omnitwin.scenario.load import load_scenario
from omnitwin.sim.runner import run_scenario

from .conftest import rerun_cli

ROOT = Path(__file__).resolve().parents[1]
TWO = ROOT / "scenarios" / "paper" / "two_packages.toml"
OBSTACLE = ROOT / "scenarios" / "paper" / "static_obstacle.toml"


def verify(path: Path) -> None:
    out = subprocess.run([rerun_cli(), "rrd", "verify", str(path)], check=False, capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, f"rerun rrd verify {path} failed:\n{out.stdout}\n{out.stderr}"


def read(path: Path) -> dict[str, list]:
    """entity path -> its chunks (static and temporal), from the first recording store."""
    chunks: dict[str, list] = {}
    for chunk in RrdReader(path).stream().to_chunks():
        chunks.setdefault(chunk.entity_path, []).append(chunk)
    return chunks


def series(chunks: dict[str, list], entity: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(step, sim_time [s], values (T, k)) of a Scalars entity, sorted by step."""
    steps, times, values = [], [], []
    for chunk in chunks[entity]:
        if chunk.is_static:
            continue
        batch = chunk.to_record_batch()
        steps.append(batch.column("step").to_numpy())
        times.append(batch.column("sim_time").cast("int64").to_numpy() * 1e-9)
        values.append(np.array(batch.column("Scalars:scalars").to_pylist(), dtype=float))
    step, t, v = np.concatenate(steps), np.concatenate(times), np.concatenate(values)
    order = np.argsort(step, kind="stable")
    return step[order], t[order], v[order]


@pytest.fixture(scope="module")
def two_run(tmp_path_factory):
    scenario = load_scenario(TWO).with_overrides(duration_s=2.0)
    path = tmp_path_factory.mktemp("rec") / "two.ideal.rrd"
    recorder = RerunRecorder(path, 50.0)
    result = run_scenario(scenario, "ideal", (recorder,))
    return scenario, result, path


def test_file_is_complete_valid_and_alone(two_run):
    scenario, _, path = two_run
    verify(path)
    assert [p.name for p in path.parent.iterdir()] == [path.name]  # no temp file left behind
    reader = RrdReader(path)
    (store,) = reader.recordings()
    assert store.application_id == "omnitwin"
    assert store.recording_id == recording_id(scenario.name, "ideal", scenario.seed)
    assert len(reader.blueprints()) == 1


def test_documented_entity_paths_exist_with_their_archetype(two_run):
    scenario, result, path = two_run
    chunks = read(path)
    expected = entity_paths(scenario, diagnostics=list(result.diagnostics))
    for entity, archetype in expected.items():
        assert entity in chunks, f"{entity} missing"
        columns = {name for c in chunks[entity] for name in c.to_record_batch().column_names}
        assert any(name.startswith(f"{archetype}:") for name in columns), f"{entity}: no {archetype} column in {sorted(columns)}"
    # the table in docs/recording.md names the same paths (as patterns with <package>)
    doc = (ROOT / "docs" / "recording.md").read_text()
    for entity in expected:
        pattern = entity
        for spec in scenario.packages:
            pattern = pattern.replace(f"/{spec.body.name}/", "/<package>/").replace(f"/{spec.body.name}", "/<package>")
        pattern = pattern.replace("/diagnostics/wheels_under_count", "/diagnostics/<key>")
        assert f"`{{prefix}}{pattern}`" in doc, f"{pattern} not documented"


def test_scalar_series_equal_the_run_result_at_the_logged_steps(two_run):
    scenario, result, path = two_run
    chunks = read(path)
    for i, spec in enumerate(scenario.packages):
        base = f"/plots/{spec.body.name}"
        step, t, e_x = series(chunks, f"{base}/error/e_x")
        # decimation by sim time: 50 Hz of a 100 Hz loop is every other step, last step included
        np.testing.assert_array_equal(step, np.arange(0, len(result.t_s), 2))
        # sim_time is stored as int64 nanoseconds: exact to 0.5 ns
        np.testing.assert_allclose(t, result.t_s[step], rtol=0, atol=1e-9)
        # Scalars are float64 in rerun: the round trip is exact
        np.testing.assert_array_equal(e_x[:, 0], result.error_xy[step, i, 0])
        for sub, expected in (
            ("error/e_y", result.error_xy[step, i, 1]),
            ("sigma/x", result.sigma_xy[step, i, 0]),
            ("command/u_star_y", result.command_xy[step, i, 1]),
            ("command/u_c_x", result.adjusted_xy[step, i, 0]),
            ("fica/g_sg", result.fica_gain[step, i]),
            ("fica/theta_da", result.fica_deflection_rad[step, i]),
        ):
            np.testing.assert_array_equal(series(chunks, f"{base}/{sub}")[2][:, 0], expected, err_msg=sub)
        # |e| is recomputed by the recorder (hypot), not copied: equal to rounding (1 ulp)
        norm = np.linalg.norm(result.reference_xy[step, i] - result.true_xyyaw[step, i, :2], axis=1)
        np.testing.assert_allclose(series(chunks, f"{base}/error/norm")[2][:, 0], norm, rtol=4e-16, atol=0)
        # path error: the windowed computation equals distance_to_polyline over the whole path
        whole = distance_to_polyline(result.true_xyyaw[step, i, :2], spec.trajectory.polyline(DRAW_POINTS))
        np.testing.assert_allclose(series(chunks, f"{base}/error/path")[2][:, 0], whole, rtol=0, atol=1e-12)
    _, _, clearance = series(chunks, "/run/min_clearance")
    np.testing.assert_array_equal(clearance[:, 0], result.clearance_m)


def test_wheel_means_match_a_direct_computation(tmp_path):
    scenario = load_scenario(TWO).with_overrides(duration_s=0.3)
    frames = []

    class Keep:
        def begin(self, run):
            self.floor = run.scenario.floor

        def log_step(self, frame):
            frames.append(frame)

        def end(self, result):
            pass

    keep = Keep()
    path = tmp_path / "w.rrd"
    run_scenario(scenario, "ideal", (keep, RerunRecorder(path, 100.0)))
    chunks = read(path)
    for i, spec in enumerate(scenario.packages):
        _, _, volts = series(chunks, f"/plots/{spec.body.name}/voltage/type_1")
        _, _, amps = series(chunks, f"/plots/{spec.body.name}/current/type_2")
        for k, frame in enumerate(frames):
            wheels = frame.control.wheel_sets[i]
            ones = wheels[keep.floor.wheel_type[wheels] == 1]
            twos = wheels[keep.floor.wheel_type[wheels] == 2]
            assert volts[k, 0] == pytest.approx(frame.control.wheel_voltages_v[ones].mean() if len(ones) else 0.0, rel=1e-12, abs=1e-15)
            assert amps[k, 0] == pytest.approx(frame.wheel_currents_a[twos].mean() if len(twos) else 0.0, rel=1e-12, abs=1e-15)


def test_signals_have_unique_names_and_one_column_each():
    """Columns are keyed by entity path: every signal but the path error (computed when sent) has a named column."""
    scenario = load_scenario(TWO).with_overrides(duration_s=0.05)
    frames = []

    class Keep:
        def begin(self, run):
            self.floor = run.scenario.floor

        def log_step(self, frame):
            frames.append(frame)

        def end(self, result):
            pass

    keep = Keep()
    run_scenario(scenario, "ideal", (keep,))
    assert len({s.path for s in SIGNALS}) == len(SIGNALS)
    frame = frames[-1]
    n = len(scenario.packages)
    sets = [np.asarray(w, dtype=np.int64) for w in frame.control.wheel_sets[:n]]
    owner = np.repeat(np.arange(n), [len(w) for w in sets])
    columns = frame_signals(frame, frame.true_xyyaw[:, :2], keep.floor.wheel_type, np.concatenate(sets), owner)
    assert set(columns) == {s.path for s in SIGNALS} - {PATH_ERROR}
    np.testing.assert_array_equal(columns["sigma/y"], frame.control.sigma_xy[:, 1])
    np.testing.assert_array_equal(columns["fica/theta_da"], frame.control.fica_deflection_rad)


def test_trails_show_the_last_window_after_old_points_are_dropped(tmp_path):
    """Trails of runs longer than TRAIL_WINDOW_S, sent in several batches; the last one ends at the last point."""
    record_hz = 1.0  # one point a second: a window of 60 points, every point kept
    window = int(TRAIL_WINDOW_S * record_hz)
    layout = Layout(["A"], np.ones((1, 3)), np.zeros((1, 3), np.uint8), [None], np.zeros((0, 2)), np.zeros(0, np.int64), 0.0)
    path = tmp_path / "trail.rrd"
    rrd = RrdFile(path, "trail")
    trails = Trails(rrd.stream, Paths(), layout, record_hz, trail_hz=0.5)  # a strip every other point
    last = 2 * window + 13
    for k in range(last + 1):
        trails.add(k, float(k), np.array([[k, 2 * k]], dtype=float))
        if k % 17 == 0:
            trails.send()
    trails.finish()
    trails.send()
    rrd.close()
    sent = {}
    for chunk in read(path)["/world/packages/A/travelled"]:
        if not chunk.is_static:
            batch = chunk.to_record_batch()
            strips = batch.column("LineStrips3D:strips").to_pylist()
            sent.update({k: np.array(s[0])[:, :2] for k, s in zip(batch.column("step").to_pylist(), strips, strict=True)})
    assert sorted(sent) == [*range(0, last + 1, 2), last]
    for k, strip in sent.items():
        expected = np.arange(max(0, k + 1 - window), k + 1)
        np.testing.assert_array_equal(strip, np.column_stack([expected, 2 * expected]), err_msg=f"strip at step {k}")


def test_interrupted_run_leaves_a_valid_recording(tmp_path):
    scenario = load_scenario(TWO)
    path = tmp_path / "stopped.rrd"
    calls = [0]

    def stop() -> bool:
        calls[0] += 1
        return calls[0] > 37

    result = run_scenario(scenario, "ideal", (RerunRecorder(path, 50.0),), stop_requested=stop)
    assert result.aborted and result.aborted.startswith("interrupted")
    verify(path)
    chunks = read(path)
    step, _, _ = series(chunks, "/plots/P1/error/e_x")
    assert step[-1] == len(result.t_s) - 1 == 37  # the last (odd, undecimated) step is recorded too
    assert "/run/summary" in chunks


def test_close_without_end_keeps_the_partial_recording(tmp_path):
    """An exception in the run loop: run_scenario closes its recorders, leaving a valid partial file."""
    scenario = load_scenario(TWO).with_overrides(duration_s=1.0)
    path = tmp_path / "crash.rrd"
    recorder = RerunRecorder(path, 50.0)

    class Boom(RuntimeError):
        pass

    class Crash:
        def begin(self, run):
            pass

        def log_step(self, frame):
            if frame.step == 20:
                raise Boom

        def end(self, result):
            pass

    with pytest.raises(Boom):
        run_scenario(scenario, "ideal", (recorder, Crash()))
    assert path.exists()
    recorder.close()  # idempotent after the runner's close
    verify(path)
    assert series(read(path), "/plots/P2/error/e_x")[0][-1] == 20


def test_two_runs_share_one_file_under_prefixes(tmp_path):
    scenario = load_scenario(TWO).with_overrides(duration_s=0.5)
    path = tmp_path / "compare.rrd"
    rrd = RrdFile(path, recording_id(scenario.name, "compare", scenario.seed), default_blueprint(scenario, ("/ideal", "/other")))
    results = {}
    for prefix in ("/ideal", "/other"):
        recorder = RerunRecorder(path, 50.0, prefix=prefix, file=rrd)
        results[prefix] = run_scenario(scenario, "ideal", (recorder,))
        assert not path.exists()  # the shared file is the caller's to close
    rrd.close()
    verify(path)
    chunks = read(path)
    for prefix, result in results.items():
        for entity in entity_paths(scenario, prefix, diagnostics=list(result.diagnostics)):
            assert entity in chunks, entity
        np.testing.assert_array_equal(series(chunks, f"{prefix}/plots/P1/error/e_x")[2][:, 0], result.error_xy[::2, 0, 0])


def test_obstacles_collisions_and_engine_diagnostics(tmp_path):
    """Static obstacles; MuJoCo-like diagnostics (slip, contact forces) injected into the frames."""
    scenario = load_scenario(OBSTACLE).with_overrides(duration_s=1.0)
    n = len(scenario.packages)

    class Inject:
        def __init__(self, inner):
            self.inner = inner

        def begin(self, run):
            self.inner.begin(run)

        def log_step(self, frame):
            frame = replace(
                frame,
                diagnostics={
                    **frame.diagnostics,
                    "slip_m_per_s": np.full(n, 0.01 * frame.step),
                    "contact_force_n": np.full((n, 2), 1.0),
                    "solver_iterations": np.array(3),  # scalar: not recordable per package, reported once
                },
            )
            self.inner.log_step(frame)

        def end(self, result):
            self.inner.end(result)

    path = tmp_path / "obstacle.rrd"
    result = run_scenario(scenario, "ideal", (Inject(RerunRecorder(path, 50.0)),))
    verify(path)
    chunks = read(path)
    for o in scenario.obstacles:
        assert f"/world/obstacles/{o.name}" in chunks
    name = scenario.packages[0].body.name
    step, _, slip = series(chunks, f"/plots/{name}/diagnostics/slip_m_per_s")
    np.testing.assert_allclose(slip[:, 0], 0.01 * step)
    assert series(chunks, f"/plots/{name}/diagnostics/contact_force_n")[2].shape[1] == 2
    log_text = " ".join(str(t) for c in chunks["/log"] for t in c.to_record_batch().column("TextLog:text").to_pylist())
    assert "solver_iterations" in log_text
    _, _, colliding = series(chunks, "/run/collision")
    np.testing.assert_array_equal(colliding[:, 0], (result.clearance_m <= 0).astype(float))


def test_bad_arguments_are_errors(tmp_path):
    for kwargs in ({"record_hz": 0.0}, {"record_hz": float("nan")}, {"trail_hz": -1.0}):
        with pytest.raises(ValueError):
            RerunRecorder(tmp_path / "x.rrd", **kwargs)
    with pytest.raises(TypeError):
        RerunRecorder(tmp_path / "x.rrd", 50.0, "", None)  # file is keyword-only
    assert not os.listdir(tmp_path)


@pytest.mark.parametrize("engine", ["ideal", "mujoco"])
def test_a_recorder_that_keeps_frames_keeps_each_steps_state(engine):
    # A recorder may keep a frame (the Rerun recorder holds a decimated one until it is logged):
    # each frame's poses are that step's, not a view of state the next step overwrites.
    frames = []

    class Keeper:
        def begin(self, run):
            pass

        def log_step(self, frame):
            frames.append(frame)

        def end(self, result):
            pass

    scenario = load_scenario(ROOT / "scenarios/paper/fstc_case1.toml").with_overrides(duration_s=0.2)
    result = run_scenario(scenario, engine, (Keeper(),))
    assert len(frames) == len(result.true_xyyaw) > 10
    assert not np.array_equal(result.true_xyyaw[0], result.true_xyyaw[-1])  # the box moved
    for k, frame in enumerate(frames):
        np.testing.assert_array_equal(frame.true_xyyaw, result.true_xyyaw[k])
        np.testing.assert_array_equal(frame.measured_xyyaw, result.measured_xyyaw[k])
