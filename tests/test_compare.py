"""omnitwin compare: the comparison metrics, the figures, the files and the CLI.

MuJoCo-free: the "mujoco" side is replaced by the ideal engine (itself, or with the other
parameter set), which is what makes exact expectations possible (distance 0, slip 0).
"""

import itertools
import json
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from matplotlib.image import imread
from rerun.chunk import RrdReader

import omnitwin.analysis.compare as compare_module
from omnitwin.analysis.capture import ContactCapture
from omnitwin.analysis.claims import ensemble_claims, rate_interval, survives
from omnitwin.analysis.compare import compare_scenario, summary_markdown
from omnitwin.analysis.fidelity import compare_results, engine_series
from omnitwin.analysis.figures import figure_error, figure_paths, figure_slip, png_bytes
from omnitwin.cli.main import main
from omnitwin.model.params import PAPER, PHYSICAL
from omnitwin.scenario.load import load_scenario
from omnitwin.scenario.members import member_scenario
from omnitwin.sim.runner import run_scenario

ROOT = Path(__file__).resolve().parents[1]
OBSTACLE = ROOT / "scenarios" / "paper" / "static_obstacle.toml"
CASE1 = ROOT / "scenarios" / "paper" / "fstc_case1.toml"
TWO = ROOT / "scenarios" / "paper" / "two_packages.toml"
SHORT_S = 2.5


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


def _new_wheel_steps(result) -> np.ndarray:
    """(T,) True where a wheel is under package 0's true footprint that was not under it one step before."""
    s = result.context.scenario
    size = np.array([[p.body.length_m, p.body.width_m] for p in s.packages])
    sets = [set(s.floor.wheels_under(pose, size)[0].tolist()) for pose in result.true_xyyaw]
    return np.array([False] + [not now <= before for before, now in itertools.pairwise(sets)])


def test_no_slip_engine_shows_no_slip_and_both_traction_estimates_agree(short_obstacle):
    """The ideal engine rolls every wheel that was under the package during the step with it
    (omega = d.v / r_W): the rim-speed fit must give the package velocity back. A wheel the step
    brought under the footprint still spins freely (the ideal hand-over sets its speed on the next
    step), so on those steps the one estimator (every wheel under the footprint, as the MuJoCo
    plant's slip) sees slip. The two traction estimates (package side m a + mu v, wheel side
    eq. 3) are the same force in this model; they differ by the free-spinning wheels that come
    under the footprint (their speed jumps) and by sampling the currents at the step start, a few
    per cent."""
    for params in (PAPER, PHYSICAL):
        result, cap = _run(short_obstacle, params)
        series = engine_series(result, cap)
        assert series.slip_source.startswith("rim-speed fit")
        with_wheels = ~series.no_wheels[:, 0]
        handover = _new_wheel_steps(result)
        assert np.nanmax(series.slip_m_per_s[with_wheels & ~handover, 0]) < 1e-9
        assert np.all(series.slip_m_per_s[with_wheels & handover, 0] > 1e-3)  # the free wheel is seen, not averaged away
        settled = result.t_s > 1.0  # after the start-up transient
        ratio = np.median(series.traction_wheel_side_n[settled, 0]) / np.median(series.traction_n[settled, 0])
        # rel 0.15: the wheel-side force differentiates omega numerically, and a wheel the package
        # captures jumps to the no-slip speed in one step (the ideal hand-over), so the two estimates
        # of the same force differ by those transients; a wrong sign or missing term is off by far more
        assert ratio == pytest.approx(1.0, rel=0.15)


def test_figures_are_reproducible_bytes(short_obstacle):
    (a, cap_a), (b, cap_b) = _run(short_obstacle, PAPER), _run(short_obstacle, PHYSICAL)
    sa, sb = engine_series(a, cap_a), engine_series(b, cap_b)
    labels = ("ideal_paper", "ideal_physical")
    for make in (lambda: figure_paths(a, b, labels), lambda: figure_error(a, b, sa, sb, labels), lambda: figure_slip(a, sa, sb, labels)):
        first = png_bytes(make())
        assert first == png_bytes(make())
        assert b"matplotlib" not in first.lower()  # no version string in the metadata


def test_paper_mu_needs_more_traction_than_friction_gives(short_obstacle):
    # READING.md: holding 0.67 m/s against mu = 98 N s/m takes ~65 N; mu_c m g = 19.6 N
    (a, cap_a), (b, cap_b) = _run(short_obstacle, PAPER), _run(short_obstacle, PHYSICAL)
    c = compare_results(a, b, cap_a, cap_b)
    assert c["labels"] == ["ideal_paper", "ideal_physical"]
    pkg = c["packages"][0]
    assert pkg["ideal_paper"]["traction_limit_n"] == pytest.approx(1.0 * 2.0 * 9.81)  # mu_c m g, standard gravity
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
        for pkg, own_pkg in zip(data["packages"], own["packages"], strict=True):
            for key in ("convergence_time_s", "rms_error_m", "path_rms_error_m", "final_error_m", "yaw_drift_rad", "time_without_wheels_s"):
                assert pkg[label][key] == own_pkg[key], (label, key)
        assert {k: v for k, v in stored["metrics"].items() if k not in ("wall_time_s", "real_time_factor")} == {
            k: v for k, v in json.loads(json.dumps(own)).items() if k not in ("wall_time_s", "real_time_factor")
        }
    assert data["machine"]["cores"] and data["date"]


def test_every_file_is_written_and_valid(written, short_obstacle):
    out, comparison, files = written
    # (height, width) [px]: one package, and an obstacle, so the error figure has a clearance panel
    sizes = {"paths": (820, 900), "error": (650, 1000), "slip": (350, 1400)}
    assert set(files.figures) == set(sizes)
    for key, path in files.figures.items():
        assert path.name == f"static_obstacle.compare.{key}.png"
        pixels = imread(path)  # a valid PNG, or this raises
        assert pixels.shape[:2] == sizes[key] and pixels.shape[2] in (3, 4)
        assert pixels[..., :3].std() > 0.05  # something is drawn, not a blank page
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
    md = summary_markdown(
        [("paper", comparison, "paper/static_obstacle.compare.md")], "2026-01-01", {"platform": "Linux-x", "cpu": "CPU-y", "cores": 4, "python": "3.11"}
    )
    assert "Linux-x" in md and "CPU-y" in md and "4 cores" in md and "member 0 (n = 1)" in md
    assert md.count("| static_obstacle | paper | P1 |") == 1
    assert md.count("| static_obstacle | paper | P1 converges |") == 1 and md.count("| static_obstacle | paper | P1 delivers |") == 1


# --- rates over members ---------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("k", "n", "low", "high"),
    [
        # Newcombe (1998), Stat. Med. 17:857, table I, method 3 (Wilson score), to 4 decimals
        (81, 263, 0.2553, 0.3662),
        (15, 148, 0.0624, 0.1605),
        (0, 20, 0.0, 0.1611),
        (1, 29, 0.0061, 0.1718),
        # closed form at n = 1: z^2 / (1 + z^2) with z = 1.959964
        (0, 1, 0.0, 0.7935),
        (1, 1, 0.2065, 1.0),
    ],
)
def test_rate_interval_is_the_wilson_95_interval(k, n, low, high):
    r = rate_interval(k, n)
    assert (r["k"], r["n"], r["rate"]) == (k, n, k / n)
    assert r["low"] == pytest.approx(low, abs=5e-5) and r["high"] == pytest.approx(high, abs=5e-5)


@pytest.mark.parametrize("n", range(1, 41))
def test_rate_interval_ends_are_exact_at_none_and_all(n):
    """Floating point gives 0.9999999999999999 for n of n at some n (10, 13): the rule compares with 1.0."""
    assert rate_interval(n, n)["high"] == 1.0 and rate_interval(0, n)["low"] == 0.0


def test_rate_interval_refuses_impossible_counts():
    for k, n in ((3, 2), (-1, 4), (0, 0)):
        with pytest.raises(ValueError):
            rate_interval(k, n)


@pytest.mark.parametrize(
    ("ideal", "twin", "expected"),
    [
        ((8, 8), (8, 8), True),
        ((8, 8), (7, 8), False),  # 7/8's upper end 0.98 < 1: one failure in 8 is credibly below "always"
        ((29, 32), (3, 8), False),  # the issue's four_packages P4: 3/8's upper end 0.69 < 0.906
        ((3, 8), (2, 8), True),  # 2/8's upper end 0.59 >= 0.375
        ((4, 4), (2, 4), False),  # 2/4's upper end 0.85 < 1
        ((1, 1), (1, 1), True),  # n = 1: the single-run verdict
        ((1, 1), (0, 1), False),
        ((0, 8), (0, 8), None),  # the ideal engine never makes the claim
        ((0, 8), (5, 8), None),
    ],
)
def test_survive_rule_on_hand_made_rates(ideal, twin, expected):
    assert survives(rate_interval(*ideal), rate_interval(*twin)) is expected


def test_ensemble_claims_count_each_claim_over_members():
    def record(member, a, b):
        return {"member": member, "verdict": [{"claim": "converges", "subject": "P1", "ideal": a, "mujoco": b}]}

    records = [record(0, True, True), record(1, True, False), record(2, False, False), record(3, True, True)]
    (claim,) = ensemble_claims(records, ("ideal", "mujoco"))
    assert (claim["ideal"]["k"], claim["ideal"]["n"], claim["mujoco"]["k"]) == (3, 4, 2)
    assert claim["lost_on_members"] == [1]
    assert claim["survives"] is True  # 2/4's upper end 0.85 >= 3/4


def test_a_member_that_fails_twice_stops_the_comparison(tmp_path, monkeypatch, short_obstacle):
    """A rate must not stand on the members that happened to run: member 1 raising (on each try) raises, naming it."""
    real = compare_module.run_scenario
    tries = []

    def flaky(scenario, *args, **kwargs):
        if scenario.member == 1:
            tries.append(1)
            raise RuntimeError("boom")
        return real(scenario, *args, **kwargs)

    monkeypatch.setattr(compare_module, "run_scenario", flaky)
    short = short_obstacle.with_overrides(duration_s=0.2)
    with pytest.raises(RuntimeError, match="1 of 2 members failed; first: static_obstacle member 1: RuntimeError: boom"):
        compare_scenario(short, tmp_path, engines=("ideal", "ideal"), params=(PAPER, PHYSICAL), record=False, members=3)
    assert len(tries) == 2  # member 1: its try and the one retry
    assert not list(tmp_path.iterdir())  # nothing written


def test_one_member_keeps_the_single_run_verdict(written):
    """n = 1: the rule reproduces the member's own verdict claim by claim."""
    _, comparison, _ = written
    assert comparison["members"] == {**comparison["members"], "n": 1, "first": 0, "list": [0]}
    single = {(c["subject"], c["claim"]): c["survives"] for c in comparison["verdict"]}
    assert {(c["subject"], c["claim"]): c["survives"] for c in comparison["ensemble"]["claims"]} == single
    assert all(
        s["p90"] is None and s["n"] == 1
        for pkg in comparison["ensemble"]["packages"]
        for s in (pkg["distance_rms_m"], pkg["ideal_paper"]["slip_median_m_per_s"])
    )


# --- CLI ------------------------------------------------------------------------------------------
def _main(argv: list[str]) -> int:
    return main(argv)


def test_cli_writes_the_files(tmp_path, capsys):
    code = _main(["compare", str(CASE1), "--engines", "ideal,ideal", "--duration", "2", "--out", str(tmp_path), "--no-record"])
    assert code == 0
    names = sorted(p.name for p in tmp_path.iterdir())
    assert names == [f"fstc_case1.compare.{x}" for x in ("error.png", "json", "md", "paths.png", "slip.png")]
    assert "fstc_case1.compare.json" in capsys.readouterr().out


def test_cli_members_run_the_same_members_on_both_engines(tmp_path, capsys):
    """The twin for 0.2 s, members 3 and 4: the JSON's rates, figures and rule; each member's two runs share member, seed and starts."""
    code = _main(
        ["compare", str(TWO), "--members", "2", "--first-member", "3", "--duration", "0.2", "--params", "physical", "--out", str(tmp_path), "--no-record"]
    )
    assert code == 0
    assert "(n = 2)" in capsys.readouterr().out
    data = json.loads((tmp_path / "two_packages.compare.json").read_text())
    assert {k: data["members"][k] for k in ("requested", "n", "first", "list")} == {"requested": 2, "n": 2, "first": 3, "list": [3, 4]}
    assert data["runs"]["ideal"]["member"] == data["runs"]["mujoco"]["member"] == 3  # the illustration is the first member
    scenario = load_scenario(TWO)
    for rec, m in zip(data["members"]["records"], (3, 4), strict=True):
        ideal, twin = rec["runs"]["ideal"], rec["runs"]["mujoco"]
        assert rec["member"] == ideal["member"] == twin["member"] == m
        assert ideal["seed"] == twin["seed"] == scenario.seed
        assert ideal["starts_xyyaw"] == twin["starts_xyyaw"] == [list(p.body.start_xyyaw) for p in member_scenario(scenario, m).packages]
        assert (ideal["engine"], twin["engine"]) == ("ideal", "mujoco")
    assert data["members"]["records"][0]["runs"]["ideal"]["starts_xyyaw"] != data["members"]["records"][1]["runs"]["ideal"]["starts_xyyaw"]
    ens = data["ensemble"]
    assert ens["n"] == 2 and "Wilson" in ens["interval"] and "upper end of the twin" in ens["survive_rule"] and "10" in ens["p90_rule"]
    assert [(c["subject"], c["claim"]) for c in ens["claims"]] == [
        ("P1", "converges"),
        ("P1", "delivers"),
        ("P2", "converges"),
        ("P2", "delivers"),
        ("run", "avoids"),
    ]
    for c in ens["claims"]:
        for label in ("ideal", "mujoco"):
            hits = [next(v[label] for v in rec["verdict"] if (v["subject"], v["claim"]) == (c["subject"], c["claim"])) for rec in data["members"]["records"]]
            assert c[label] == rate_interval(sum(hits), 2)
        assert c["survives"] == survives(c["ideal"], c["mujoco"])
    for pkg in ens["packages"]:
        assert pkg["distance_rms_m"]["n"] == 2 and pkg["distance_rms_m"]["p90"] is None  # n < 10: no p90
        distances = sorted(rec["packages"][ens["packages"].index(pkg)]["distance_rms_m"] for rec in data["members"]["records"])
        assert pkg["distance_rms_m"]["median"] == pytest.approx(sum(distances) / 2)
        assert set(pkg["mujoco"]) >= {"slip_median_m_per_s", "traction_fraction_above_limit", "convergence_time_s"}
    md = (tmp_path / "two_packages.compare.md").read_text()
    assert "| claim | ideal rate [interval] | mujoco rate [interval] | survives |" in md and "n < 10" in md and "members 3-4 (n = 2" in md


@pytest.mark.parametrize(
    ("flags", "message"),
    [
        (["--members", "0"], "--members: must be between 1 and"),
        (["--members", "x"], "--members: must be an integer, got 'x'"),
        (["--members", "1.5"], "--members: must be an integer"),
        (["--first-member", "-1"], "--first-member: must be between 0 and"),
    ],
)
def test_cli_bad_member_flags_exit_2_with_one_line(tmp_path, capsys, flags, message):
    out = tmp_path / "out"
    assert _main(["compare", str(CASE1), "--engines", "ideal,ideal", *flags, "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith(f"omnitwin: error: {message}")
    assert not out.exists()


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
    assert _main([*argv, "--out", str(out)]) == 2
    assert not out.exists()


def test_cli_rejects_bad_option_values(tmp_path):
    for argv in (["compare", str(CASE1), "--params", "nope"], ["compare", str(CASE1), "--duration", "-1"], ["compare", str(CASE1), "--seed", "x"]):
        with pytest.raises(SystemExit) as exc:
            _main(argv)
        assert exc.value.code == 2


def test_capture_survives_a_diverged_step(short_obstacle):
    """A diverging engine hands NaN poses to the recorders once before the run stops."""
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
