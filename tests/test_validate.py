"""`omnitwin validate` for both parameter sets at the scenarios' 2 ms physics step: every item's
measured value against its budget (the budgets and their reasons are in omnitwin/analysis/validate.py).

Items the twin is known to miss (issue 14, docs/validation.md) are strict xfails: they fail the
suite the day they start passing, so the list and the docs get updated.
"""

from __future__ import annotations

import json

import pytest

from omnitwin.analysis import validate
from omnitwin.cli.main import main

STEP_S = 0.002
# Known misses (docs/validation.md "Open"): MuJoCo's soft contact turns friction damping into a
# normal push, so a slipping box hops (lift, contact); the box at rest creeps ~3 um/s.
KNOWN_OPEN = {
    "slip 0.5/1/2 m/s: lift",
    "slip 0.5/1/2 m/s: roller contact",
    "drift at rest in 5 s",
}
# Known misses of one set only (issue 22): the paper set's box slides with more lift, so its gap to
# the rollers, mean normal force and traction miss (docs/validation.md); checked as strictly.
KNOWN_OPEN_BY_SET = {
    "paper": {"slip: box-roller clearance, mean", "slip: mean normal force / (m g), |err|", "slip: mean traction / (mu_c m g), |err|"},
}
ITEM_NAMES = [
    "motor step vs eq. 3-4, speed/current",
    "steady speed, 6 directions",
    "steady yaw rate",
    "steady height ripple",
    "transient from rest at 10ms",
    "transient from rest at 50ms",
    "transient from rest at 100ms",
    "transient steps with friction power > 0",
    "slip 0.5/1/2 m/s: lift",
    "slip 0.5/1/2 m/s: roller contact",
    "slip 0.5/1/2 m/s: |F/(mu_c N) - 1|",
    "slip: box-roller clearance, mean",
    "slip: box-roller clearance, max",
    "slip: mean normal force / (m g), |err|",
    "slip: mean traction / (mu_c m g), |err|",
    "drift at rest in 5 s",
    "transfer: speed at hand-overs",
    "transfer: distance",
    "window vs full layout: pose",
    "window vs full layout: path with turns",
    "MuJoCo warnings, all runs",
]


@pytest.fixture(scope="module", params=["physical", "paper"])
def report(request, tmp_path_factory):
    path = tmp_path_factory.mktemp("validate") / f"{request.param}.json"
    code = main(["validate", "--params", request.param, "--step", str(STEP_S), "--json", str(path)])
    out = json.loads(path.read_text())
    assert code == (0 if out["passed"] else 1)
    return out


def _cases():
    for name in ITEM_NAMES:
        marks = [pytest.mark.xfail(strict=True, reason="issue 14: open, see docs/validation.md")] if name in KNOWN_OPEN else []
        yield pytest.param(name, marks=marks, id=name)


@pytest.mark.slow
@pytest.mark.parametrize("name", list(_cases()))
def test_item_within_budget(report, name):
    item = {i["name"]: i for i in report["items"]}[name]
    print(f"{report['params']}: {name}: {item['measured']:.4g} {item['unit']} (budget {item['budget']:.4g})")
    within = item["measured"] >= item["budget"] if item["at_least"] else item["measured"] <= item["budget"]
    if name in KNOWN_OPEN_BY_SET.get(report["params"], ()):
        assert not within, f"{report['params']}: {name} now passes: update KNOWN_OPEN_BY_SET and docs/validation.md"
        pytest.xfail(f"issue 22: open for the {report['params']} set, see docs/validation.md")
    assert within


def test_item_names_are_the_documented_ones():
    """Every item the command produces is asserted above (the names come from _items)."""
    names = [i.name for p in validate.PROBES for i in validate._items(p, _fake_result(p))]
    assert [*names, "MuJoCo warnings, all runs"] == ITEM_NAMES


def _fake_result(probe: str) -> dict:
    keys = {"error_pct": 0, "yaw_rate_rad_s": 0, "ripple_mm": 0, "steps_positive_power": 0, "lift_max_mm": 0, "contact_fraction_min": 1}
    keys |= {"clearance_mean_mm": 0, "clearance_max_mm": 0, "normal_error_pct": 0, "traction_error_pct": 0}
    keys |= {"friction_ratio_error_pct": 0, "drift_um": 0, "speed_deviation_pct": 0, "distance_m": 2, "pose_difference_m": 0, "path_m": 2}
    keys["error_pct_at"] = {"10ms": 0, "50ms": 0, "100ms": 0}
    return keys


@pytest.mark.parametrize(
    "argv",
    [
        ["validate", "--step", "0.005"],
        ["validate", "--step", "0.0015"],
        ["validate", "--step", "-1"],
        ["validate", "--step", "nan"],
        ["validate", "--params", "nonsense"],
        ["validate", "--contact", "nonsense"],
    ],
)
def test_bad_input_is_one_line_and_exit_2(argv, capsys):
    with pytest.raises(SystemExit) as exc:
        code = main(argv)
        raise SystemExit(code)
    assert exc.value.code == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("omnitwin: error:") and "\n" not in err


def test_a_failed_item_makes_exit_1(tmp_path, monkeypatch):
    monkeypatch.setattr(validate, "PROBES", {"drift": lambda params, step_s: {"drift_um": 11.0, "yaw_rad": 0.0, "warnings": 0}})
    path = tmp_path / "v.json"
    assert main(["validate", "--json", str(path)]) == 1
    out = json.loads(path.read_text())
    assert out["passed"] is False and [i["passed"] for i in out["items"]] == [False, True]
