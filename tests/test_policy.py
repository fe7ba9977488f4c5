"""The committed Track-v0 policy (examples/policies/track_ppo.npz) evaluated with numpy only: no torch
or stable-baselines3 is imported (CI installs neither), the evaluation's JSON keys, a delivery outcome
that the committed policy was measured to reach, and bad input."""

import importlib.util
import json
import sys
from pathlib import Path

import numpy as np
import pytest

from .conftest import ROOT

POLICY = ROOT / "examples" / "policies" / "track_ppo.npz"
CASE1 = ROOT / "scenarios" / "paper" / "fstc_case1.toml"
SUMMARY_KEYS = {"delivery_rate", "at_end_rate", "rms_error_median_m", "convergence_time_median_s", "yaw_error_max_deg", "contact_loss_fraction_max", "members"}


def _evaluate_track():
    spec = importlib.util.spec_from_file_location("evaluate_track", ROOT / "examples" / "evaluate_track.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_policy_file_is_small_and_numpy():
    assert POLICY.stat().st_size < 2_000_000
    total = sum(p.stat().st_size for p in POLICY.parent.iterdir())
    assert total < 2_000_000, f"examples/policies/ holds {total} bytes"
    with np.load(POLICY, allow_pickle=False) as data:
        assert {"w0", "b0", "w_out", "b_out", "obs_scale", "obs_names"} <= set(data.files)


def test_policy_delivers_case1_ideal_without_torch(tmp_path, capsys):
    # Rule: facts measured on the committed policy (docs/results.md, 2026-12-18 (midday)): on the
    # ideal engine and the scenario's paper set it delivers fstc_case1 in members 0 and 1 by the
    # project's definition (final path error 0.026 and 0.027 m <= 0.1 m), with an rms error of
    # 0.764 m in both (bound 0.85: 1.11x pose's 0.764 on this set; FSTC's is 0.460), and ends
    # 0.064 m from the end point in both (at_end: within 0.1 m). An untrained policy fails all of
    # it (it starts 3.2 m off the path and never converges: rms 3.41 m). Retraining the policy
    # means re-measuring this.
    out = tmp_path / "case1.json"
    module = _evaluate_track()
    assert module.main([str(POLICY), "--scenario", str(CASE1), "--engine", "ideal", "--members", "2", "--json", str(out)]) == 0
    assert "torch" not in sys.modules and "stable_baselines3" not in sys.modules
    printed = json.loads(capsys.readouterr().out)
    data = json.loads(out.read_text())
    assert SUMMARY_KEYS <= set(data) and SUMMARY_KEYS <= set(printed)
    assert data["members"] == 2 and [r["member"] for r in data["member_runs"]] == [0, 1]
    assert data["member_runs"][0]["rms_error_m"] != data["member_runs"][1]["rms_error_m"]  # two different members
    assert data["delivery_rate"] == 1.0 and data["rms_error_median_m"] < 0.85 and data["at_end_rate"] == 1.0
    assert data["contact_loss_fraction_max"] is None  # the ideal engine has no roller contact


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        ([str(ROOT / "no_such.npz"), "--heldout-seed", "0"], "no_such.npz: (file)"),
        ([str(POLICY), "--scenario", str(ROOT / "no_such.toml")], "no_such.toml: (file): no such file"),
        ([str(POLICY), "--scenario", str(ROOT / "scenarios" / "paper" / "two_packages.toml")], "one package that has a trajectory"),
        ([str(POLICY), "--heldout-seed", "0", "--members", "0"], "--members"),
        ([str(POLICY), "--heldout-seed", "-1"], "--heldout-seed"),
        ([str(POLICY)], "--scenario"),
    ],
)
def test_bad_input_exits_2_on_one_line(args, needle, capsys):
    with pytest.raises(SystemExit) as exc:
        _evaluate_track().main(args)
    assert exc.value.code == 2
    err = capsys.readouterr().err.strip()
    assert needle in err and "\n" not in err and "Traceback" not in err


@pytest.mark.parametrize(
    ("change", "needle"),
    [
        ({"obs_clip": np.zeros(3)}, "obs_clip: float64 array of shape (3,); expected real numbers of shape ()"),
        ({"w0": np.zeros((64, 7))}, "w0: float64 array of shape (64, 7); expected real numbers of shape (*, 14)"),
        ({"w_out": np.zeros((5, 64))}, "w_out: float64 array of shape (5, 64)"),
        ({"b0": np.full(64, np.nan)}, "b0: holds NaN or inf"),
    ],
)
def test_a_damaged_policy_is_named_not_the_scenario(change, needle, tmp_path, capsys):
    """A policy of the wrong shapes was blamed on the scenario file (exit 2, the wrong file), or crashed with a traceback."""
    with np.load(POLICY, allow_pickle=False) as data:
        arrays = {k: data[k] for k in data.files}
    bad = tmp_path / "bad.npz"
    np.savez(bad, **{**arrays, **change})
    with pytest.raises(SystemExit) as exc:
        _evaluate_track().main([str(bad), "--scenario", str(CASE1)])
    err = capsys.readouterr().err.strip()
    assert exc.value.code == 2 and err.startswith(f"omnitwin: error: {bad}: (file): ") and needle in err and "\n" not in err


def test_a_policy_in_velocity_units_is_divided_by_the_speed_limit():
    """action_speed_m_s: the network's translation outputs are velocities in its units, so Track-v0's
    action (scaled by the task's speed limit) is output x action_speed / speed limit, clipped; the
    turn output is passed through; without it the outputs are the actions."""
    _evaluate_track()
    tp = sys.modules["track_policy"]  # examples/track_policy.py, as evaluate_track imports it
    SPEED_LIMIT, NumpyPolicy, to_track_action = tp.SPEED_LIMIT, tp.NumpyPolicy, tp.to_track_action
    obs = np.zeros((2, 14))
    obs[:, SPEED_LIMIT] = [1.5, 6.0]
    y = np.array([[1.0, -0.5, 0.25], [1.0, -0.5, 0.25]])
    np.testing.assert_allclose(to_track_action(y, obs, 1.5), [[1.0, -0.5, 0.25], [0.25, -0.125, 0.25]])
    np.testing.assert_allclose(to_track_action(y, obs, 3.0), [[1.0, -1.0, 0.25], [0.5, -0.25, 0.25]])  # clipped on the 1.5 m/s task
    assert to_track_action(y, obs, None) is y
    with np.load(POLICY, allow_pickle=False) as data:
        arrays = {k: data[k] for k in data.files}
    policy = NumpyPolicy(arrays)
    raw = NumpyPolicy({k: v for k, v in arrays.items() if k != "action_speed_m_s"})
    assert policy.action_speed_m_s == pytest.approx(1.5)  # the committed policy's unit
    o = np.tile(np.linspace(-0.3, 0.3, 14), (2, 1))
    o[:, SPEED_LIMIT] = [1.5, 6.0]
    np.testing.assert_allclose(policy(o), to_track_action(raw(o), o, 1.5))
    for bad in (0.0, -1.0, np.nan):
        with pytest.raises(ValueError, match="action_speed_m_s"):
            NumpyPolicy({**arrays, "action_speed_m_s": np.array(bad)})


def test_a_file_that_is_no_policy_archive_exits_2(tmp_path, capsys):
    np.save(tmp_path / "one.npy", np.zeros(3))
    (tmp_path / "one.npy").rename(tmp_path / "one.npz")  # a single array under the archive's suffix
    (tmp_path / "noise.npz").write_bytes(bytes(range(256)) * 12)
    for path in (tmp_path / "one.npz", tmp_path / "noise.npz"):
        with pytest.raises(SystemExit) as exc:
            _evaluate_track().main([str(path), "--scenario", str(CASE1)])
        err = capsys.readouterr().err.strip()
        assert exc.value.code == 2 and "not an .npz archive" in err and "pickle" not in err and "\n" not in err, err


@pytest.mark.skipif(not Path("/proc/self").exists(), reason="needs Linux /proc: a folder that exists and takes no new files")
def test_an_unwritable_json_exits_2_with_one_line_after_the_summary(capsys):
    """It was a traceback after the whole evaluation (FileNotFoundError)."""
    with pytest.raises(SystemExit) as exc:
        _evaluate_track().main([str(POLICY), "--heldout-seed", "0", "--json", "/proc/omnitwin_evaluation.json"])
    captured = capsys.readouterr()
    assert exc.value.code == 2 and "delivery_rate" in captured.out
    assert captured.err.strip().startswith("omnitwin: error: --json: cannot write /proc/omnitwin_evaluation.json") and "\n" not in captured.err.strip()
