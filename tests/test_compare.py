"""omnitwin compare: the PNG writer, the comparison metrics, the files and the CLI.

MuJoCo-free: the "mujoco" side is replaced by the ideal engine (itself, or with the other
parameter set), which is what makes exact expectations possible (distance 0, slip 0).
"""

import json
import struct
import zlib
from pathlib import Path

import numpy as np
import pytest
from rerun.chunk import RrdReader

from omnitwin.analysis.compare import (
    PNG_SIGNATURE,
    Canvas,
    ContactCapture,
    compare_results,
    compare_scenario,
    encode_png,
    engine_series,
    nice_ticks,
    summary_markdown,
)
from omnitwin.cli.main import main
from omnitwin.model.params import PAPER, PHYSICAL
from omnitwin.scenario.load import load_scenario
from omnitwin.sim.runner import run_scenario

ROOT = Path(__file__).resolve().parents[1]
OBSTACLE = ROOT / "scenarios" / "paper" / "static_obstacle.toml"
CASE1 = ROOT / "scenarios" / "paper" / "fstc_case1.toml"
SHORT_S = 2.5


# --- PNG ------------------------------------------------------------------------------------------
def decode_png(data: bytes) -> tuple[dict, np.ndarray]:
    """Minimal independent reader for what encode_png writes: checks every CRC, returns (IHDR, pixels)."""
    assert data[:8] == PNG_SIGNATURE
    pos, chunks = 8, []
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos : pos + 4])
        kind, body = data[pos + 4 : pos + 8], data[pos + 8 : pos + 8 + length]
        (crc,) = struct.unpack(">I", data[pos + 8 + length : pos + 12 + length])
        assert crc == zlib.crc32(kind + body) & 0xFFFFFFFF, kind
        chunks.append((kind, body))
        pos += 12 + length
    assert chunks[0][0] == b"IHDR" and chunks[-1] == (b"IEND", b"")
    w, h, depth, colour, comp, filt, interlace = struct.unpack(">IIBBBBB", chunks[0][1])
    header = {"width": w, "height": h, "depth": depth, "colour": colour, "compression": comp, "filter": filt, "interlace": interlace}
    raw = zlib.decompress(b"".join(body for kind, body in chunks if kind == b"IDAT"))
    rows = np.frombuffer(raw, np.uint8).reshape(h, 1 + 3 * w)
    assert np.all(rows[:, 0] == 0), "filter type 0 on every row"
    return header, rows[:, 1:].reshape(h, w, 3)


def test_png_round_trip_gives_the_pixels_back():
    rgb = np.random.default_rng(0).integers(0, 256, size=(7, 11, 3), dtype=np.uint8)
    header, pixels = decode_png(encode_png(rgb))
    assert header == {"width": 11, "height": 7, "depth": 8, "colour": 2, "compression": 0, "filter": 0, "interlace": 0}
    np.testing.assert_array_equal(pixels, rgb)


@pytest.mark.parametrize("bad", [np.zeros((4, 4), np.uint8), np.zeros((4, 4, 4), np.uint8), np.zeros((4, 4, 3), np.float64), np.zeros((0, 4, 3), np.uint8)])
def test_png_rejects_what_it_cannot_encode(bad):
    with pytest.raises(ValueError):
        encode_png(bad)


def test_canvas_lines_land_on_the_expected_pixels():
    c = Canvas(20, 10)
    c.polyline(np.array([[2, 3], [12, 3]]), (255, 0, 0))
    red = np.all(c.rgb == (255, 0, 0), axis=-1)
    assert set(zip(*np.nonzero(red))) == {(3, x) for x in range(2, 13)}
    c.polyline(np.array([[0, 0], [np.nan, np.nan], [-50, -50], [500, 500]]), (0, 0, 255), width=3)  # NaN breaks, off-canvas clipped
    blue = np.all(c.rgb == (0, 0, 255), axis=-1)
    assert blue[5, 5] and blue[9, 9] and blue[4, 5]  # the diagonal, 3 px wide
    c.text(1, 1, "P1 0.5 m")
    _, pixels = decode_png(c.png())
    np.testing.assert_array_equal(pixels, c.rgb)


def test_dashed_line_leaves_gaps():
    c = Canvas(100, 5)
    c.polyline(np.array([[0, 2], [99, 2]]), (0, 0, 0), dash_px=10)
    row = np.all(c.rgb[2] == 0, axis=-1)
    assert row[:10].all() and not row[10:20].any() and row[20:30].all()


def test_nice_ticks_are_round_and_cover_the_range():
    np.testing.assert_allclose(nice_ticks(0.0, 20.0), [0, 5, 10, 15, 20])
    np.testing.assert_allclose(nice_ticks(-0.013, 0.41), [0.0, 0.1, 0.2, 0.3, 0.4])


# --- metrics --------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def short_obstacle():
    return load_scenario(OBSTACLE).with_overrides(duration_s=SHORT_S)


def _run(scenario, params=None):
    cap = ContactCapture()
    return run_scenario(scenario, "ideal", (cap,), params=params), cap


def test_an_engine_compared_with_itself_is_at_distance_zero(short_obstacle):
    (a, cap_a), (b, cap_b) = _run(short_obstacle), _run(short_obstacle)
    c = compare_results(a, b, cap_a, cap_b)
    assert c["labels"] == ["ideal_a", "ideal_b"]
    for pkg in c["packages"]:
        assert pkg["distance_rms_m"] == 0.0 and pkg["distance_max_m"] == 0.0
        assert pkg["ideal_a"] == pkg["ideal_b"]
    assert all(v["survives"] in (True, None) for v in c["verdict"])
    json.dumps(c, allow_nan=False)


def test_no_slip_engine_shows_no_slip_and_both_traction_estimates_agree(short_obstacle):
    """The ideal engine rolls every wheel under the package with it (omega = d.v / r_W): the
    rim-speed fit must give the package velocity back. The two traction estimates (package side
    m a + mu v, wheel side eq. 3) are the same force in this model; they differ by the free-spinning
    wheels that come under the footprint (their speed jumps) and by sampling the currents at the
    step start, a few per cent."""
    for params in (PAPER, PHYSICAL):
        result, cap = _run(short_obstacle, params)
        series = engine_series(result, cap)
        assert series.slip_source.startswith("rim-speed fit")
        with_wheels = ~series.no_wheels[:, 0]
        assert np.nanmax(series.slip_m_per_s[with_wheels, 0]) < 1e-9
        settled = result.t_s > 1.0  # after the start-up transient
        ratio = np.median(series.traction_wheel_side_n[settled, 0]) / np.median(series.traction_n[settled, 0])
        # rel 0.15: the wheel-side force differentiates omega numerically, and a wheel the package
        # captures jumps to the no-slip speed in one step (the ideal hand-over), so the two estimates
        # of the same force differ by those transients; a wrong sign or missing term is off by far more
        assert ratio == pytest.approx(1.0, rel=0.15)


def test_paper_mu_needs_more_traction_than_friction_gives(short_obstacle):
    # READING.md: holding 0.67 m/s against mu = 98 N s/m takes ~65 N; mu_c m g = 19.6 N
    (a, cap_a), (b, cap_b) = _run(short_obstacle, PAPER), _run(short_obstacle, PHYSICAL)
    c = compare_results(a, b, cap_a, cap_b)
    assert c["labels"] == ["ideal_paper", "ideal_physical"]
    pkg = c["packages"][0]
    assert pkg["ideal_paper"]["traction_limit_n"] == pytest.approx(1.0 * 2.0 * 9.81)
    assert pkg["ideal_paper"]["traction_fraction_above_limit"] > 0.9
    assert pkg["ideal_physical"]["traction_fraction_above_limit"] < pkg["ideal_paper"]["traction_fraction_above_limit"]
    assert pkg["distance_max_m"] > 0.0


def test_compare_results_refuses_runs_of_different_scenarios(short_obstacle):
    other = load_scenario(ROOT / "scenarios" / "paper" / "two_packages.toml").with_overrides(duration_s=0.2)
    a, _ = _run(short_obstacle)
    b, _ = _run(other)
    with pytest.raises(ValueError, match="same scenario"):
        compare_results(a, b)


# --- files ----------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def written(tmp_path_factory, short_obstacle):
    out = tmp_path_factory.mktemp("compare")
    comparison, files = compare_scenario(short_obstacle, out, engines=("ideal", "ideal"), params=(PAPER, PHYSICAL), record_hz=25.0)
    return out, comparison, files


def test_json_numbers_are_the_engines_own_metrics(written, short_obstacle):
    out, _, files = written
    data = json.loads(files.json.read_text())
    assert files.json == out / "static_obstacle.compare.json"
    for label, params in (("ideal_paper", PAPER), ("ideal_physical", PHYSICAL)):
        own = run_scenario(short_obstacle, "ideal", params=params).metrics  # an independent run: determinism
        stored = data["runs"][label]
        for key in ("min_clearance_m", "collisions"):
            assert stored[key] == own[key]
        for pkg, own_pkg in zip(data["packages"], own["packages"]):
            for key in ("convergence_time_s", "rms_error_m", "path_rms_error_m", "final_error_m", "yaw_drift_rad", "time_without_wheels_s"):
                assert pkg[label][key] == own_pkg[key], (label, key)
        assert {k: v for k, v in stored["metrics"].items() if k not in ("wall_time_s", "real_time_factor")} == {
            k: v for k, v in json.loads(json.dumps(own)).items() if k not in ("wall_time_s", "real_time_factor")
        }
    assert data["machine"]["cores"] and data["date"]


def test_every_file_is_written_and_valid(written, short_obstacle):
    out, comparison, files = written
    assert set(files.figures) == {"paths", "error", "slip"}
    for key, path in files.figures.items():
        assert path.name == f"static_obstacle.compare.{key}.png"
        header, pixels = decode_png(path.read_bytes())
        assert header["width"] >= 800 and pixels.std() > 0  # something is drawn
    md = files.markdown.read_text()
    assert "survive" in md.lower()
    for key in ("paths", "error", "slip"):
        assert f"](static_obstacle.compare.{key}.png)" in md
    entities = {chunk.entity_path for chunk in RrdReader(files.rrd).stream().to_chunks()}
    for label in comparison["labels"]:
        assert f"/{label}/world/packages/P1/box" in entities
        assert f"/{label}/plots/P1/error/norm" in entities
    assert not [p for p in out.iterdir() if p.name.startswith(".")]  # no temporary files left


def test_summary_lists_machine_and_every_package(written):
    _, comparison, _ = written
    md = summary_markdown([("paper", comparison, "paper/static_obstacle.compare.md")], "2026-01-01", {"platform": "Linux-x", "cpu": "CPU-y", "cores": 4, "python": "3.11"})
    assert "Linux-x" in md and "CPU-y" in md and "4 cores" in md
    assert md.count("| static_obstacle | paper | P1 |") == 1


# --- CLI ------------------------------------------------------------------------------------------
def _main(argv: list[str]) -> int:
    return main(argv)


def test_cli_writes_the_files(tmp_path, capsys):
    code = _main(["compare", str(CASE1), "--engines", "ideal,ideal", "--duration", "2", "--out", str(tmp_path), "--no-record"])
    assert code == 0
    names = sorted(p.name for p in tmp_path.iterdir())
    assert names == [f"fstc_case1.compare.{x}" for x in ("error.png", "json", "md", "paths.png", "slip.png")]
    assert "fstc_case1.compare.json" in capsys.readouterr().out


@pytest.mark.parametrize(
    "argv",
    [
        ["compare"],  # neither a scenario nor --all
        ["compare", str(CASE1), "--all"],
        ["compare", "no/such/file.toml"],
        ["compare", str(CASE1), "--engines", "ideal"],
        ["compare", str(CASE1), "--engines", "ideal,bogus"],
    ],
)
def test_cli_bad_input_exits_2_before_writing(tmp_path, argv):
    out = tmp_path / "out"
    assert _main(argv + ["--out", str(out)]) == 2
    assert not out.exists()


def test_cli_rejects_bad_option_values(tmp_path):
    for argv in (["compare", str(CASE1), "--params", "nope"], ["compare", str(CASE1), "--duration", "-1"], ["compare", str(CASE1), "--seed", "x"]):
        with pytest.raises(SystemExit) as exc:
            _main(argv)
        assert exc.value.code == 2


def test_capture_survives_a_diverged_step(short_obstacle):
    """A diverging engine hands NaN poses to the recorders once before the run stops."""
    from dataclasses import replace

    cap = ContactCapture()
    frames = []

    class Spy:
        def begin(self, run):
            cap.begin(run)

        def log_step(self, frame):
            frames.append(frame)

        def end(self, result):
            pass

    run_scenario(short_obstacle.with_overrides(duration_s=0.05), "ideal", (Spy(),))
    for k, frame in enumerate(frames):
        cap.log_step(replace(frame, true_xyyaw=np.full_like(frame.true_xyyaw, np.nan)) if k == len(frames) - 1 else frame)
    arrays = cap.arrays()
    assert arrays["noslip_velocity_xy"].shape[0] == len(frames)
    assert np.all(np.isnan(arrays["noslip_velocity_xy"][-1]))
