"""The public API: omnitwin.__all__, Simulation with a member axis, your own controller from
Python and from the command line, and the errors a bad controller or action gets."""

import copy
import dataclasses
import json
import pickle
import subprocess
import sys
from dataclasses import replace

import numpy as np
import pytest

import omnitwin
from omnitwin import ControllerInfo, Observation, PackageCommands, RunSpec, Simulation, WheelVoltages, load_scenario, run_many
from omnitwin.cli.main import main
from omnitwin.model.params import parameter_set
from omnitwin.scenario.schema import with_controller
from omnitwin.sim import runner
from omnitwin.sim.api import ActionError
from omnitwin.sim.laws import ScenarioControllers, build_controller
from omnitwin.sim.plugins import make_controller
from omnitwin.sim.runner import run_scenario

from .conftest import ROOT

CASE1 = ROOT / "scenarios" / "paper" / "fstc_case1.toml"
TWO = ROOT / "scenarios" / "paper" / "two_packages.toml"
EXAMPLE = f"{ROOT / 'examples' / 'follow_reference.py'}:FollowReference"
TIMING = ("wall_time_s", "real_time_factor")


def _strip(m: dict) -> dict:
    return {k: v for k, v in m.items() if k not in TIMING}


def test_the_facade_exports_exactly_its_names():
    expected = {"Simulation", "Observation", "Controller", "ControllerInfo", "PackageCommands", "WheelVoltages", "RunSpec", "RunOutcome"}
    assert expected | {"run_many", "load_scenario", "Scenario", "ScenarioError"} == set(omnitwin.__all__)
    namespace: dict = {}
    exec("from omnitwin import *", namespace)
    assert set(omnitwin.__all__) <= set(namespace)
    exec("from controllers import *", namespace)  # every name controllers.__all__ lists is importable
    with pytest.raises(AttributeError):
        _ = omnitwin.NoSuchName


def test_import_omnitwin_loads_no_engine():
    code = "import sys, omnitwin; print(sorted(m for m in ('mujoco', 'ray', 'rerun') if m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


class Proportional:
    """A controller of the tests' own: u_c = k e / k_v, no yaw term."""

    def __init__(self, gain_per_s: float = 3.0) -> None:
        self.gain_per_s = gain_per_s
        self.info: ControllerInfo | None = None

    def reset(self, info: ControllerInfo) -> None:
        self.info = info

    def __call__(self, obs: Observation) -> PackageCommands:
        assert self.info is not None
        return PackageCommands(self.gain_per_s * (obs.reference_xy - obs.poses[..., :2]) / self.info.rim_speed_per_volt_m_per_s)


def _drive(sim: Simulation, controller) -> list[dict]:
    controller.reset(sim.info)
    obs = sim.reset()
    assert obs.poses.shape == (sim.members, len(obs.package_names), 3) and obs.reference_xy.shape == (sim.members, len(obs.package_names), 2)
    steps = 0
    while not obs.done.all():
        obs = sim.step(controller(obs))
        steps += 1
    assert steps == round(sim.scenarios[0].duration_s / sim.info.control_period_s) + 1
    return sim.metrics()


def test_members_stepped_together_equal_each_member_alone():
    with Simulation(TWO, engine="ideal", members=3, duration_s=2.0) as sim:
        together = _drive(sim, Proportional())
    assert [m["member"] for m in together] == [0, 1, 2]
    for k in (0, 2):
        with Simulation(TWO, engine="ideal", first_member=k, duration_s=2.0) as sim:
            (alone,) = _drive(sim, Proportional())
        assert _strip(alone) == _strip(together[k])
    assert _strip(together[0]) != _strip(together[1])  # members differ
    p = together[0]["packages"][0]
    assert p["controller"] == "fstc" and p["final_error_m"] < 0.5  # the package's own label: the sim does not know your name


def test_your_controller_tracks_and_the_same_member_is_bit_identical():
    runs = []
    for _ in range(2):
        with Simulation(CASE1, engine="ideal", duration_s=6.0) as sim:
            runs.append(_drive(sim, Proportional())[0])
    assert _strip(runs[0]) == _strip(runs[1])
    assert runs[0]["packages"][0]["final_error_m"] < 0.3


def test_wheel_voltages_reach_the_motors_and_zero_volts_leave_the_box_at_rest():
    with Simulation(CASE1, engine="ideal", duration_s=1.0) as sim:
        obs = sim.reset()
        start = obs.poses.copy()
        while not obs.done.all():
            obs = sim.step(WheelVoltages(np.zeros(obs.floor.n_wheels)))  # B = 1: the member axis may be dropped
        np.testing.assert_allclose(obs.poses, start, atol=1e-9)
        (m,) = sim.metrics()
    assert m["sim_time_s"] == pytest.approx(1.0)


@pytest.mark.parametrize("engine", ["ideal", pytest.param("mujoco", marks=pytest.mark.slow)])
def test_a_yaw_term_turns_the_package_on_the_twin(engine):
    """The paper's model (eq. 1-4) has no rotation: on the ideal engine yaw stays where it starts."""
    with Simulation(CASE1, engine=engine, params="physical", duration_s=1.0) as sim:
        obs = sim.reset()
        while not obs.done.all():
            obs = sim.step(PackageCommands(np.array([[0.0, 0.0, 2.0]])))
        turned = abs(obs.poses[0, 0, 2] - load_scenario(CASE1).packages[0].body.start_xyyaw[2])
        drift = np.hypot(*(obs.poses[0, 0, :2] - load_scenario(CASE1).packages[0].body.start_xyyaw[:2]))
    if engine == "ideal":
        assert turned == 0.0
    else:
        assert turned > 0.1 and drift < 0.05  # a pure yaw command turns the box in place


def test_a_bad_action_is_refused_with_its_shape():
    with Simulation(CASE1, engine="ideal", duration_s=0.5) as sim:
        sim.reset()
        with pytest.raises(ActionError, match="shape"):
            sim.step(PackageCommands(np.zeros((2, 1, 2))))
        with pytest.raises(ActionError, match=r"WheelVoltages\.v"):
            sim.step(WheelVoltages(np.zeros(3)))
        with pytest.raises(ActionError, match="expected PackageCommands or WheelVoltages"):
            sim.step(np.zeros((1, 2)))


def test_the_shipped_controllers_run_through_simulation_as_run_scenario_runs_them():
    scenario = load_scenario(TWO).with_overrides(duration_s=2.0)
    with Simulation(scenario, engine="ideal") as sim:
        via_sim = sim.run(ScenarioControllers(sim.scenarios, sim.params))[0].metrics
    assert _strip(via_sim) == _strip(run_scenario(scenario, "ideal").metrics)


@pytest.mark.parametrize("engine", ["ideal", pytest.param("mujoco", marks=pytest.mark.slow)])
def test_the_example_controller_runs_from_the_command_line_and_records(engine, tmp_path, capsys):
    args = ["run", str(CASE1), "--engine", engine, "--params", "physical", "--controller", EXAMPLE, "--out", str(tmp_path), "--duration", "5"]
    assert main(args) == 0
    stem = f"fstc_case1.{engine}.FollowReference.physical"
    m = json.loads((tmp_path / f"{stem}.metrics.json").read_text())
    p = m["packages"][0]
    assert p["controller"] == EXAMPLE and not m["aborted"]
    assert p["convergence_time_s"] is not None and p["final_error_m"] < 0.2  # it reaches the reference from 3.2 m away, and follows it
    assert (tmp_path / f"{stem}.rrd").stat().st_size > 0


@pytest.mark.slow
def test_the_example_controller_runs_from_python_on_the_twin_with_two_members(tmp_path):
    with Simulation(CASE1, engine="mujoco", params="physical", members=2, duration_s=2.0, record=tmp_path / "case1.rrd") as sim:
        metrics = _drive(sim, make_controller(EXAMPLE))
    assert [m["member"] for m in metrics] == [0, 1] and not any(m["aborted"] for m in metrics)
    assert (tmp_path / "case1.m0.rrd").stat().st_size > 0 and (tmp_path / "case1.m1.rrd").stat().st_size > 0


def test_your_controller_in_many_runs_and_in_check(tmp_path, capsys):
    specs = [RunSpec(str(CASE1), "ideal", member=k, controller=EXAMPLE, overrides={"duration_s": 1.0}) for k in (0, 1)]
    outcomes = run_many(specs, backend="process", workers=2)
    assert [o.status for o in outcomes] == ["ok", "ok"] and [o.metrics["member"] for o in outcomes] == [0, 1]
    code = main(["check", str(CASE1), "--engine", "ideal", "--params", "paper", "--members", "2", "--controller", EXAMPLE, "--out", str(tmp_path), "--quiet"])
    assert code in (0, 1)  # held to the file's FSTC bounds: pass or fail, every row is evaluated
    rows = json.loads((tmp_path / "check.json").read_text())["rows"]
    assert rows and all(r["members"] == 2 for r in rows)


@pytest.mark.parametrize(
    "ref, says",
    [
        ("no_such_module_xyz:Thing", "No module named"),
        ("examples/no_such_file.py:Thing", "no such file"),
        (f"{ROOT / 'examples' / 'follow_reference.py'}:Missing", "has no attribute 'Missing'"),
        ("json:dumps", "raised TypeError"),
        ("json:JSONDecoder", "not a Controller"),
        ("justaname:", "expected module:attr"),
    ],
)
def test_a_controller_that_cannot_be_loaded_is_exit_2_and_one_line(ref, says, tmp_path, capsys):
    assert main(["run", str(CASE1), "--engine", "ideal", "--controller", ref, "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and err.startswith("omnitwin: error: --controller: ") and says in err
    assert not (tmp_path / "out").exists()


BAD_CONTROLLERS = """
import sys
import numpy as np
from omnitwin import PackageCommands, WheelVoltages


class Base:
    def reset(self, info):
        self.b, self.n, self.w = info.members, len(info.package_names), info.floor.n_wheels

    def __call__(self, obs):
        return self.act(obs)


class WrongShape(Base):
    def act(self, obs):
        return WheelVoltages(np.zeros((self.b, self.w + 1)))


class NotAnAction(Base):
    def act(self, obs):
        return None


class Words(Base):
    def act(self, obs):
        return WheelVoltages("abc")


class Complex(Base):
    def act(self, obs):
        return WheelVoltages(np.zeros((self.b, self.w)) + 1j)


class Raises(Base):
    def act(self, obs):
        raise RuntimeError("boom in call")


class Exits(Base):
    def act(self, obs):
        sys.exit(7)


class ResetRaises(Base):
    def reset(self, info):
        raise ValueError("bad reset")


class InfYaw(Base):
    def act(self, obs):
        return PackageCommands(np.full((self.b, self.n, 3), np.inf))
"""


@pytest.mark.parametrize(
    "name, says",
    [
        ("WrongShape", "its action at t = 0.000 s: WheelVoltages.v has shape (1, "),
        ("NotAnAction", "its action at t = 0.000 s: a controller returned NoneType"),
        ("Words", "WheelVoltages.v holds <U3 values, not real numbers"),
        ("Complex", "WheelVoltages.v holds complex128 values, not real numbers"),
        ("Raises", "__call__(obs) at t = 0.000 s raised RuntimeError: boom in call"),
        ("Exits", "__call__(obs) at t = 0.000 s raised SystemExit: 7"),
        ("ResetRaises", "reset(info) raised ValueError: bad reset"),
    ],
)
def test_a_controller_that_fails_while_it_runs_is_exit_2_and_one_line_naming_it(name, says, tmp_path, capsys):
    """It was exit 1 (an action error) or an exit with your code and no word (SystemExit), and the reference was never named."""
    (tmp_path / "bad.py").write_text(BAD_CONTROLLERS)
    ref = f"{tmp_path / 'bad.py'}:{name}"
    assert main(["run", str(CASE1), "--engine", "ideal", "--controller", ref, "--out", str(tmp_path / "out"), "--duration", "0.5", "--no-record"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and err.startswith(f"omnitwin: error: --controller: {ref}: ") and says in err, err
    assert not list(tmp_path.glob("__pycache__")) and not list((tmp_path / "out").glob("*.json"))


def test_an_infinite_yaw_command_stops_the_run_as_diverged_without_warnings(tmp_path, capsys):
    (tmp_path / "bad.py").write_text(BAD_CONTROLLERS)
    assert main(["run", str(CASE1), "--engine", "ideal", "--controller", f"{tmp_path / 'bad.py'}:InfYaw", "--out", str(tmp_path), "--no-record"]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "NaN or inf in the wheel voltages" in err[0], err


def test_a_voltage_beyond_bounds_stops_only_its_member():
    # member 1's command drives its wheels far beyond the drives' bound: it stops as diverged at
    # t = 0 with the voltage named; member 0 (a sane command) runs to its end
    scenario = load_scenario(CASE1).with_overrides(duration_s=0.2)
    sim = runner.Simulation([scenario, scenario], "ideal")
    obs = sim.reset()
    while not sim.finished():
        u = 20.0 * (obs.reference_xy - obs.poses[..., :2])
        u[1] = 1e6
        obs = sim.step(PackageCommands(u))
    sane, wild = sim.run_results()
    assert sane.metrics["aborted"] is None and len(sane.t_s) == 21
    assert wild.metrics["diverged"] and "diverged at t = 0.000 s: wheel voltage" in wild.metrics["aborted"] and "V beyond" in wild.metrics["aborted"]


def test_a_module_reference_is_found_in_the_current_folder(tmp_path, monkeypatch, capsys):
    """As ``python -m omnitwin`` finds it; the console script did not (its path holds no current folder)."""
    (tmp_path / "my_law.py").write_text((ROOT / "examples" / "follow_reference.py").read_text())
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(sys, "path", [p for p in sys.path if p not in ("", str(tmp_path))])
    assert main(["run", str(CASE1), "--engine", "ideal", "--controller", "my_law:FollowReference", "--out", "o", "--duration", "0.5", "--no-record"]) == 0
    assert str(tmp_path) not in sys.path and not (tmp_path / "__pycache__").exists()


def test_a_controller_loaded_by_reference_copies_and_keeps_its_attributes():
    law = make_controller(EXAMPLE)
    assert type(law.controller).__name__ == "FollowReference" and copy.copy(law).ref == law.ref == EXAMPLE
    assert pickle.loads(pickle.dumps(law)).ref == EXAMPLE
    with pytest.raises(AttributeError):
        _ = law.no_such_attribute


def test_the_observation_is_read_only_and_member_indices_are_checked():
    """A controller that wrote obs.reference_xy changed the logged reference, and its own rms error (to 0)."""
    with Simulation(CASE1, engine="ideal", members=2, duration_s=0.5) as sim:
        obs = sim.reset()
        for a in (obs.poses, obs.reference_xy, obs.reference_velocity_xy, obs.done, obs.member_time_s):
            with pytest.raises(ValueError, match="read-only"):
                a[...] = 0
        for b in (-1, 2, 1.0, True):
            for call in (sim.reset_member, sim.end_member, sim.hold_member):
                with pytest.raises(IndexError, match=r"is not one of 0\.\.1"):
                    call(b)
        obs = sim.step(PackageCommands(np.zeros((2, 1, 2))))
        assert not obs.done.any() and len(sim.metrics()) == 2


@pytest.mark.parametrize(
    "kwargs, says",
    [
        ({"duration_s": -1.0}, "duration_s must be"),
        ({"duration_s": float("nan")}, "duration_s must be"),
        ({"duration_s": 1e-9}, "at least one control period"),
        ({"members": 2.5}, "members must be an integer >= 1"),
        ({"members": "2"}, "members must be an integer >= 1"),
        ({"first_member": -1}, "first_member must be an integer >= 0"),
        ({"threads": 0}, "threads must be an integer >= 1"),
        ({"params": "x"}, "unknown parameter set 'x'"),
    ],
)
def test_simulation_refuses_bad_arguments_with_one_line(kwargs, says):
    with pytest.raises(ValueError, match=says):
        Simulation(CASE1, engine="ideal", **kwargs)


def test_pid_gains_are_each_packages_own():
    scenario = with_controller(load_scenario(TWO), "pid")
    light, other = scenario.packages
    heavy = replace(scenario, packages=(light, replace(other, body=replace(other.body, mass_kg=10 * other.body.mass_kg))))
    paper = parameter_set("paper")
    same, different = build_controller([scenario], [paper]), build_controller([heavy], [paper])
    assert same.pid_per_package[0] == same.pid_per_package[1]  # equal masses, equal gains
    assert different.pid_per_package[0] == same.pid_per_package[0] and different.pid_per_package[1] != same.pid_per_package[1]


def test_the_readme_python_example_runs_as_written(tmp_path, monkeypatch, capsys):
    text = (ROOT / "README.md").read_text()
    block = text.split("```python\n", 1)[1].split("```", 1)[0]
    monkeypatch.chdir(tmp_path)
    (tmp_path / "scenarios").symlink_to(ROOT / "scenarios")
    exec(compile(block, "README.md", "exec"), {})
    assert capsys.readouterr().out.strip() == "[0, 0, 0, 0]"
    assert sorted(p.name for p in (tmp_path / "runs").iterdir()) == [f"two.m{k}.rrd" for k in range(4)]


def test_ray_is_imported_by_its_backend_only():
    code = (
        "import sys; from omnitwin import RunSpec, run_many; "
        f"o = run_many([RunSpec({str(CASE1)!r}, 'ideal', overrides={{'duration_s': 1.0}})], backend='inline'); "
        "print(o[0].status, 'ray' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=ROOT).stdout
    assert out.strip() == "ok False"


def test_metrics_need_a_step_and_truth_is_apart_from_the_observation():
    with Simulation(CASE1, engine="ideal", duration_s=1.0) as sim:
        with pytest.raises(RuntimeError, match="reset"):
            sim.metrics()
        obs = sim.reset()
        with pytest.raises(RuntimeError, match="step"):
            sim.metrics()
        np.testing.assert_array_equal(sim.true_poses(), obs.poses)  # no sensing noise in this file
        assert sim.true_velocities().shape == (1, 1, 2)


def test_a_stopped_ideal_member_keeps_its_last_sensed_state():
    """true_velocities() describes the state true_poses() does: after the run's last step, not the parked plant's rest."""
    with Simulation(load_scenario(CASE1), engine="ideal", duration_s=0.2) as sim:
        obs = sim.reset()
        while True:
            v_before, p_before = sim.true_velocities(), sim.true_poses()
            obs = sim.step(PackageCommands(np.full((1, 1, 2), 3.0)))
            if obs.done[0]:
                break
        assert np.hypot(*v_before[0, 0]) > 0.1  # moving at its end
        assert np.array_equal(sim.true_velocities(), v_before) and np.array_equal(sim.true_poses(), p_before)


def test_an_ideal_member_that_diverges_when_sensed_is_parked_and_the_others_run_on():
    """Member 0 blows up (200 m/s, found when sensed); it is parked, no warning arises from its state, and
    member 1 runs as it would alone (pytest turns every warning into an error here)."""
    scenario = load_scenario(CASE1)
    n_wheels = scenario.floor.n_wheels
    volts = np.zeros((2, n_wheels))
    volts[0] = 9000.0
    with Simulation(scenario, engine="ideal", members=2, duration_s=0.3) as sim:
        obs = sim.reset()
        while not obs.done.all():
            obs = sim.step(WheelVoltages(volts))
        plant = sim._shared  # the members' one IdealPlant: member 0 is parked at its start, at rest, and not stepped on
        assert plant is not None and np.array_equal(plant.pose[:1], plant.starts[0]) and not np.any(plant.velocity[:1])
        both = sim.metrics()
    assert both[0]["diverged"] is True and "beyond 50 m/s" in both[0]["aborted"]
    with Simulation(scenario, engine="ideal", first_member=1, duration_s=0.3) as alone:
        obs = alone.reset()
        while not obs.done.all():
            obs = alone.step(WheelVoltages(np.zeros(n_wheels)))
        single = alone.metrics()[0]
    strip = lambda m: {k: v for k, v in m.items() if k not in ("wall_time_s", "real_time_factor")}  # noqa: E731
    assert strip(both[1]) == strip(single)


def test_a_reference_whose_hash_raises_is_keyed_by_identity():
    """A frozen dataclass of arrays has a __hash__ that raises: the controller's reference cache must not."""

    @dataclasses.dataclass(frozen=True)
    class ArrayReference:
        point: np.ndarray

        def position(self, t_s: float) -> np.ndarray:
            return self.point

        def velocity(self, t_s: float) -> np.ndarray:
            return np.zeros(2)

    scenario = load_scenario(CASE1)
    package = replace(scenario.packages[0], trajectory=ArrayReference(np.array([2.0, 2.0])))
    controller = build_controller([replace(scenario, packages=(package,))], [parameter_set("paper")])
    out = controller.update(0.0, np.array([[[1.0, 1.0, 0.0]]]))[0]
    assert np.array_equal(out.reference_xy, [[2.0, 2.0]]) and np.any(out.wheel_voltages_v != 0.0)


def test_a_reference_of_your_own_reaches_the_observation():
    # any object with position(t) and velocity(t) is a reference (controllers/conveyor.py Reference),
    # evaluated on its own beside the Bezier curves, which are evaluated together
    @dataclasses.dataclass(frozen=True)
    class Fixed:
        point: np.ndarray

        def position(self, t_s: float) -> np.ndarray:
            return self.point + t_s

        def velocity(self, t_s: float) -> np.ndarray:
            return np.ones(2)

    scenario = load_scenario(TWO).with_overrides(duration_s=0.05)
    package = replace(scenario.packages[0], trajectory=Fixed(np.array([2.0, 2.0])))
    sim = runner.Simulation([replace(scenario, packages=(package, scenario.packages[1]))], "ideal")
    sim.reset()
    obs = sim.step(PackageCommands(np.zeros((1, 2, 2))))
    curve = scenario.packages[1].trajectory
    assert curve is not None and np.array_equal(obs.reference_xy[0, 0], [2.01, 2.01]) and np.array_equal(obs.reference_velocity_xy[0, 0], [1.0, 1.0])
    assert np.allclose(obs.reference_xy[0, 1], curve.position(0.01), rtol=0, atol=1e-12)


def _follow(obs: Observation) -> PackageCommands:
    """A proportional law on the observation's own reference: its commands depend on each member's time."""
    return PackageCommands(20.0 * (obs.reference_xy - obs.poses[..., :2]))


def test_a_member_restarted_mid_run_runs_as_a_fresh_run_of_its_scenario():
    # reset_member(b, s) at step 15: member b then runs s from its own time 0 (its reference, log
    # and duration), bit for bit as a one-member Simulation of s, while member 0 runs on undisturbed
    case1 = load_scenario(CASE1).with_overrides(duration_s=0.5)
    other = case1.with_overrides(seed=7, duration_s=0.3)
    alone = runner.Simulation([other], "ideal")
    obs = alone.reset()
    while not alone.finished():
        obs = alone.step(_follow(obs))
    expected = alone.run_results()[0]
    reference = runner.Simulation([case1], "ideal")
    obs = reference.reset()
    while not reference.finished():
        obs = reference.step(_follow(obs))
    untouched = reference.run_results()[0]

    sim = runner.Simulation([case1, case1], "ideal")
    obs = sim.reset()
    for _ in range(15):
        obs = sim.step(_follow(obs))
    first = sim.end_member(1)
    assert first.metrics["aborted"].startswith("interrupted") and len(first.t_s) == 16
    sim.reset_member(1, other)
    obs = sim.observation()
    assert obs.member_time_s[1] == 0.0 and obs.member_time_s[0] == pytest.approx(0.15) and obs.time_s == pytest.approx(0.15)
    while not sim.finished():
        obs = sim.step(_follow(obs))
    got = sim.run_results()
    for mine, theirs in ((got[1], expected), (got[0], untouched)):
        assert _strip(mine.metrics) == _strip(theirs.metrics)
        assert np.array_equal(mine.t_s, theirs.t_s) and np.array_equal(mine.true_xyyaw, theirs.true_xyyaw)
        assert np.array_equal(mine.reference_xy, theirs.reference_xy)
        for name in ("wheel_ids", "commanded_v", "applied_v", "wheels_under"):  # its log row held the ended run
            assert np.array_equal(getattr(mine, name), getattr(theirs, name)), name
        assert mine.diagnostics.keys() == theirs.diagnostics.keys()
        assert all(np.array_equal(mine.diagnostics[key], theirs.diagnostics[key]) for key in mine.diagnostics)
    with pytest.raises(ValueError, match="members must share"):
        sim.reset_member(0, load_scenario(TWO))
