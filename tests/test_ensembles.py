"""Ensemble members, the executor, the bound rule, and proof that bounds are not fitted to their own members."""

import json
import math
import tomllib
from dataclasses import replace

import numpy as np
import pytest

import controllers.conveyor as conveyor
from omnitwin.analysis.bounds import (
    ALPHA,
    df_risk_above,
    estimable,
    order_rank,
    order_statistic_max,
    order_statistic_min,
    percentile,
    rate_detected_above,
    rate_detected_below,
    rate_max_bound,
    rate_min_bound,
    shift_detected_above,
    wilson,
)
from omnitwin.analysis.check import evaluate_ensemble, expectation_table, strip_expect_blocks, table_members
from omnitwin.analysis.expect_block import suggest_block
from omnitwin.cli.main import main
from omnitwin.scenario.expect import validate_expect
from omnitwin.scenario.load import load_scenario
from omnitwin.scenario.members import START_POSITION_SPREAD_M, START_YAW_SPREAD_RAD, camera_rng, member_scenario
from omnitwin.scenario.schema import ScenarioError
from omnitwin.sim.ensemble import member_specs, run_members
from omnitwin.sim.executor import RunSpec, execute_spec
from omnitwin.sim.many import SpecBatch, plan_spec_batches
from omnitwin.sim.runner import run_scenario

from .conftest import ROOT

TWO = ROOT / "scenarios/paper/two_packages.toml"
NOISE = ROOT / "scenarios/paper/two_packages_noise.toml"
VARYING = ("wall_time_s", "real_time_factor")


def _strip(m: dict) -> dict:
    return {k: v for k, v in m.items() if k not in VARYING}


# --- members ------------------------------------------------------------------------------------
def test_member_zero_is_the_run_as_written_bit_for_bit():
    s = load_scenario(NOISE).with_overrides(duration_s=2.0)
    assert member_scenario(s, 0) is s
    plain, zero = run_scenario(s), run_scenario(member_scenario(s, 0))
    np.testing.assert_array_equal(plain.true_xyyaw, zero.true_xyyaw)
    np.testing.assert_array_equal(plain.measured_xyyaw, zero.measured_xyyaw)
    assert zero.metrics["member"] == 0


def test_members_are_deterministic_small_perturbations_with_their_own_noise():
    s = load_scenario(NOISE)
    starts = np.array([p.body.start_xyyaw for p in s.packages])
    seen = []
    for k in range(1, 20):
        a, b = member_scenario(s, k), member_scenario(s, k)
        assert a == b and a.member == k
        d = np.array([p.body.start_xyyaw for p in a.packages]) - starts
        assert np.all(np.abs(d[:, :2]) <= START_POSITION_SPREAD_M) and np.all(np.abs(d[:, 2]) <= START_YAW_SPREAD_RAD)
        assert np.any(d != 0)
        seen.append(d)
        assert a.obstacles == s.obstacles and a.seed == s.seed
    assert len({d.tobytes() for d in seen}) == len(seen)
    # spread over the whole interval (19 members x 2 packages)
    assert np.ptp(np.concatenate([d[:, 0] for d in seen])) > START_POSITION_SPREAD_M
    noise = [camera_rng(s.seed, k).normal(size=4) for k in range(3)]
    np.testing.assert_array_equal(noise[0], np.random.default_rng(s.seed).normal(size=4))
    assert not np.array_equal(noise[1], noise[0]) and not np.array_equal(noise[1], noise[2])
    np.testing.assert_array_equal(camera_rng(s.seed, 2).normal(size=4), noise[2])


def test_cli_run_member_writes_its_index(tmp_path, capsys):
    assert main(["run", str(TWO), "--engine", "ideal", "--member", "5", "--duration", "0.5", "--no-record", "--out", str(tmp_path)]) == 0
    m = json.loads((tmp_path / "two_packages.ideal.m5.metrics.json").read_text())
    assert m["member"] == 5 and "member 5" in capsys.readouterr().out


def test_executor_orders_by_member_and_any_worker_count_gives_the_same_metrics():
    s = load_scenario(TWO).with_overrides(duration_s=1.0)
    tasks = member_specs(s, "ideal", "paper", (2, 0, 1))
    serial, pooled = run_members(tasks, workers=1), run_members(tasks, workers=2)
    assert [m["member"] for m in serial] == [2, 0, 1] == [m["member"] for m in pooled]
    assert [_strip(m) for m in serial] == [_strip(m) for m in pooled]
    assert _strip(serial[0]) != _strip(serial[1])


def test_ideal_members_are_batched_and_get_exactly_their_single_run_metrics():
    s = load_scenario(TWO).with_overrides(duration_s=1.0)
    tasks = [
        RunSpec(s, "ideal", "paper", member=0),
        RunSpec(s, "mujoco", "physical", member=0),
        RunSpec(s, "ideal", "physical", member=3),
        RunSpec(s, "ideal", "paper", member=1),
    ]
    units = plan_spec_batches(tasks, workers=2)
    batches = [u for u in units if isinstance(u, SpecBatch)]
    assert [len(b.specs) for b in batches] == [2, 1]  # 3 ideal members over 2 workers; the twin run alone
    held = [spec for u in units for spec in (u.specs if isinstance(u, SpecBatch) else (u,))]
    assert sorted(map(id, held)) == sorted(map(id, tasks))
    ideal = [t for t in tasks if t.engine == "ideal"]
    batched = run_members(ideal, workers=1)
    assert [_strip(m) for m in batched] == [_strip(execute_spec(t).metrics) for t in ideal]


# --- the bound rule -------------------------------------------------------------------------------
def test_percentiles_and_order_ranks():
    assert percentile([1.0, 2.0, 3.0, 4.0], 50) == 2.5
    assert percentile([1.0, 2.0, math.inf, 4.0], 50) == 3.0
    assert percentile([1.0, 2.0, 3.0, math.inf], 90) == math.inf
    assert percentile([1.0], 90) == 1.0
    assert order_rank("p90", 4, upper=True) == 4 and order_rank("median", 4, upper=True) == 3 and order_rank("median", 4, upper=False) == 2
    assert order_rank("min", 4, upper=False) == 1 and order_rank("p90", 32, upper=True) == 29


def test_rate_bounds_cover_the_binomial_sampling_error_of_the_checked_size():
    lo, hi = wilson(32, 32)
    assert hi == 1.0 and 0.85 < lo < 0.9
    # all 32 fitted deliver: 4 members deliver at least j with probability >= 1 - ALPHA at p_lo
    assert rate_min_bound(32, 32, 4) == 0.25 and rate_min_bound(32, 32, 32) > 0.6
    assert rate_min_bound(0, 32, 4) == 0.0
    assert rate_max_bound(32, 32, 4) == 1.0 and rate_max_bound(4, 32, 4) >= 0.5
    assert rate_max_bound(16, 32, 8) >= 0.75


def test_order_statistic_bounds_are_beyond_the_fitted_spread_and_shrink_with_fit_size():
    rng = np.random.default_rng(0)
    x8, x32 = list(rng.normal(1.0, 0.1, 8)), list(rng.normal(1.0, 0.1, 32))
    for x in (x8, x32):
        assert order_statistic_max(x, 4, 4) > max(x) and order_statistic_min(x, 1, 4) < min(x)
        assert order_statistic_max(x, 3, 4) >= max(x)  # the median of 4: no fit of m <= 100 resolves it below the fitted maximum
    assert order_statistic_max(x8, 4, 4) - 1.0 > order_statistic_max(x32, 4, 4) - 1.0  # a smaller fit, a wider sd limit
    assert order_statistic_max([0.5] * 32, 4, 4) == 0.5  # no spread: the slack is the margin
    assert order_statistic_max([1.0] * 30 + [math.inf] * 2, 4, 4) is None  # p90 of 4 would be +inf too often
    assert order_statistic_max([1.0] * 31 + [math.inf], 1, 4) == 1.0  # the minimum of 4 is +inf with p = (1/32)^4 < ALPHA
    assert (1 / 32) ** 4 < ALPHA


def test_distribution_free_risk_is_the_exact_exchangeable_probability():
    # P(the median-bounding 3rd of 4 new members exceeds the maximum of 32): both of the two largest of 36 are new
    assert df_risk_above(32, 32, 4, 3) == pytest.approx((4 / 36) * (3 / 35))
    # checked by simulation on a distribution far from normal (exponential)
    rng = np.random.default_rng(1)
    fit, new = rng.exponential(size=(20000, 16)), rng.exponential(size=(20000, 4))
    k = 14
    y = np.sort(fit, axis=1)[:, k - 1]
    frequency = np.mean(np.sort(new, axis=1)[:, 2] > y)
    assert frequency == pytest.approx(df_risk_above(k, 16, 4, 3), abs=0.01)
    # with m > 100 fitted members the median of 4 is bounded inside the fitted range
    assert order_statistic_max(list(rng.normal(size=200)), 3, 4) < 4.0


def test_only_statistics_the_ensemble_can_estimate_are_bounded():
    assert estimable(4) == ("median",) and estimable(9) == ("median",) and estimable(10) == ("median", "p90")
    s = load_scenario(TWO)
    members = [
        {"member": k, "collisions": 0, "min_clearance_m": 0.2 + 0.001 * k, "diverged": False, "warnings": 0,
         "packages": [{"name": p.body.name, "rms_error_m": 0.1, "convergence_time_s": 9.0 + 0.01 * k,
                       "rms_error_after_settle_m": 0.1, "final_path_error_m": 0.02} for p in s.packages]}
        for k in range(32)
    ]  # fmt: skip
    small = tomllib.loads(suggest_block(s, "ideal", "paper", members, 4, "test"))["expect"]["ideal"]
    assert not any("p90" in key or key.endswith("_min_m") for key in small["packages"]["P1"]) and "min_clearance_min_m" not in small
    assert "convergence_time_median_s" in small["packages"]["P1"] and small["members"] == 4
    large = tomllib.loads(suggest_block(s, "ideal", "paper", members, 12, "test"))["expect"]["ideal"]
    assert "convergence_time_p90_s" in large["packages"]["P1"] and "min_clearance_min_m" in large


def test_power_is_the_shift_detected_with_probability_one_minus_alpha():
    # a rate bound { min = 0.25 } over 4 members fails for sure only once almost no member delivers
    p = rate_detected_below(0.25, 4)
    assert (1 - p) ** 4 == pytest.approx(1 - ALPHA, rel=1e-6)
    q = rate_detected_above(0.0, 4)
    assert 1 - (1 - q) ** 4 == pytest.approx(1 - ALPHA, rel=1e-6)
    # a median bound: shifting every member by the power puts the median of 4 over the bound at least 999 times in 1000
    rng = np.random.default_rng(2)
    fit = rng.normal(1.0, 0.1, 32)
    bound = order_statistic_max(list(fit), 3, 4)
    shift = shift_detected_above(list(fit), bound, 4)
    trials = np.median(rng.normal(1.0, 0.1, (20000, 4)), axis=1) + shift
    assert np.mean(trials > bound) >= 1 - 2 * ALPHA
    assert np.mean(trials - 0.5 * shift > bound) < 0.999  # and half the shift is not enough


def test_strip_expect_blocks_keeps_everything_else():
    text = TWO.read_text().split("\n# ideal engine")[0] + (
        "\n# a comment of the block\n[expect.ideal]\nmembers = 4\ncollision_rate = { max = 0 }\n"
        "\n[expect.ideal.packages.P1]\ndelivery_rate = { min = 0.25 }\n"
        "\n[expect.ideal.params.physical]\ncollision_rate = { max = 0 }\n"
        "\n# twin\n[expect.mujoco.params.physical]\nmembers = 2\n"
    )
    bare = strip_expect_blocks(text)
    assert "[expect" not in bare and "a comment of the block" not in bare
    assert tomllib.loads(bare)["packages"] == tomllib.loads(text)["packages"]
    one = tomllib.loads(strip_expect_blocks(text, "ideal", "physical", "paper"))["expect"]
    assert "params" not in one["ideal"] and one["ideal"]["packages"]["P1"] and "mujoco" in one
    own = tomllib.loads(strip_expect_blocks(text, "ideal", "paper", "paper"))["expect"]
    assert set(own["ideal"]) == {"params"} and "mujoco" in own


# --- bounds are not fitted to their own members ---------------------------------------------------
FIT_M, N_CI = 8, 4  # small, so that it runs in CI; the generated files fit >= 32 members


@pytest.fixture(scope="module")
def fitted():
    """two_packages (two bodies, FICA) on the ideal engine: bounds for N_CI members fitted on members 0..FIT_M-1."""
    s = load_scenario(TWO)
    members = run_members(member_specs(s, "ideal", "paper", range(FIT_M)), workers=2)
    block = suggest_block(s, "ideal", "paper", members, N_CI, "test")
    expect = tomllib.loads(block)["expect"]
    validate_expect(expect, {p.body.name for p in s.packages}, lambda key, reason: ScenarioError("block", key, reason))
    return replace(s, expect=expect), members


def _holds_on(scenario, members):
    rows = evaluate_ensemble(scenario, "ideal", members, "paper")
    assert len(rows) >= 9  # run rates, clearance, and per package the medians (8 fitted members bound no delivery rate for 4)
    return [f"{r.metric}: {r.measured} outside {r.bound}" for r in rows if not r.passed]


def test_bounds_hold_on_members_disjoint_from_the_fit(fitted):
    scenario, fit = fitted
    fresh = run_members(member_specs(scenario, "ideal", "paper", range(100, 100 + N_CI)), workers=2)
    assert [m["member"] for m in fresh] == list(range(100, 100 + N_CI))
    assert not {m["member"] for m in fresh} & {m["member"] for m in fit}
    assert _holds_on(scenario, fresh) == []


def test_a_rounding_level_change_still_passes(fitted):
    scenario, fit = fitted
    nudged = replace(
        scenario,
        packages=tuple(
            replace(p, body=replace(p.body, start_xyyaw=(p.body.start_xyyaw[0] + 1e-12, p.body.start_xyyaw[1] + 1e-12, p.body.start_xyyaw[2])))
            for p in scenario.packages
        ),
    )
    runs = run_members(member_specs(nudged, "ideal", "paper", range(N_CI)), workers=2)
    assert [_strip(m) for m in runs] != [_strip(m) for m in fit[:N_CI]]  # the change is seen ...
    assert _holds_on(scenario, runs) == []  # ... and the check still passes


# --- the twin: bounds fitted on members 0-31 hold on 100-103 and under rounding-level changes ----
TWIN_PORTABLE = ROOT / "scenarios/paper/fstc_case2.toml"  # the cheapest twin scenario (seconds per member)


def _reversed_sum_allocation(command_xy, owner, wheel_drive_xy, sets=None):
    """allocate_wheel_voltages with the two products of each row summed in the other order (sets: the same owned wheels)."""
    voltages = np.zeros(owner.shape)
    active = owner >= 0
    member, wheel = np.nonzero(active)
    u = command_xy[member, owner[active]]
    voltages[active] = wheel_drive_xy[wheel, 1] * u[:, 1] + wheel_drive_xy[wheel, 0] * u[:, 0]
    return voltages


@pytest.mark.slow
def test_twin_bounds_fitted_on_0_31_hold_on_100_103_and_under_rounding_changes(monkeypatch):
    scenario = load_scenario(TWIN_PORTABLE)
    side = (ROOT / "scenarios/paper/fstc_case2.expect.toml").read_text()
    assert "# mujoco engine, paper parameters: fitted on 32 members (0..31)" in side
    n = table_members(expectation_table(scenario, "mujoco", "paper"))
    assert n >= 4
    fresh = [execute_spec(spec).metrics for spec in member_specs(scenario, "mujoco", "paper", range(100, 100 + n))]
    rows = evaluate_ensemble(scenario, "mujoco", fresh, "paper")
    assert len(rows) >= 4 and [f"{r.metric}: {r.measured} outside {r.bound}" for r in rows if not r.passed] == []
    # every start moved by 1e-12 m, and the allocation's sums in the other order: what another CPU does
    plain = execute_spec(RunSpec(scenario, "mujoco", "paper", member=0)).metrics
    monkeypatch.setattr(conveyor, "allocate_wheel_voltages", _reversed_sum_allocation)
    nudged = replace(
        scenario,
        packages=tuple(
            replace(p, body=replace(p.body, start_xyyaw=(p.body.start_xyyaw[0] + 1e-12, p.body.start_xyyaw[1] + 1e-12, p.body.start_xyyaw[2])))
            for p in scenario.packages
        ),
    )
    runs = [execute_spec(spec).metrics for spec in member_specs(nudged, "mujoco", "paper", range(n))]
    assert _strip(runs[0]) != _strip(plain)  # the change is seen ...
    rows = evaluate_ensemble(scenario, "mujoco", runs, "paper")
    assert [f"{r.metric}: {r.measured} outside {r.bound}" for r in rows if not r.passed] == []  # ... and the check still passes
