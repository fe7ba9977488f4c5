"""The generated MuJoCo model: structure, names, default classes, collision filter, wheel inertia,
motor law, cache, and the commands that write it."""

from __future__ import annotations

import hashlib
import math
import xml.etree.ElementTree as ET
from pathlib import Path

import mujoco
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from omnitwin.cli.main import main
from omnitwin.engines.mujoco import build as mjcf
from omnitwin.engines.mujoco import cache, names, parts, scene_files
from omnitwin.engines.mujoco.plant import MujocoPlant
from omnitwin.engines.plant import BoxBody
from omnitwin.model.floor import Floor
from omnitwin.model.params import PAPER, PHYSICAL

MODELS = Path(__file__).resolve().parents[1] / "models"
ONE_MODULE = Floor(*mjcf.REFERENCE_FLOORS["one_module"])
FLOOR_2X2 = Floor(*mjcf.REFERENCE_FLOORS["floor_2x2"])


def test_reference_floors_have_the_documented_module_counts():
    assert ONE_MODULE.n_modules == 1
    assert FLOOR_2X2.n_modules == 4


@pytest.mark.parametrize("name", sorted(mjcf.REFERENCE_FLOORS))
def test_committed_models_match_the_generator(name, tmp_path):
    """models/<name> is what `python -m omnitwin.engines.mujoco.build` writes (regenerate and commit if this fails)."""
    mjcf.regenerate_reference_models(tmp_path)
    for generated in sorted((tmp_path / name).rglob("*")):
        if generated.is_file():
            committed = MODELS / name / generated.relative_to(tmp_path / name)
            assert committed.is_file(), f"{committed} missing"
            assert committed.read_bytes() == generated.read_bytes(), f"{committed} differs from the generator"


@pytest.mark.parametrize("name", sorted(mjcf.REFERENCE_FLOORS))
def test_committed_scene_compiles_and_runs_random_control_without_warnings(name):
    model = mujoco.MjModel.from_xml_path(str(MODELS / name / "scene.xml"))
    data = mujoco.MjData(model)
    rng = np.random.default_rng(0)
    for _ in range(200):
        data.ctrl[:] = rng.uniform(-2.0, 2.0, model.nu)
        mujoco.mj_step(model, data)
    assert sum(w.number for w in data.warning) == 0
    assert np.all(np.isfinite(data.qpos))


def test_xml_round_trip_gives_the_same_model():
    """MjSpec.to_xml writes 6 significant digits, hence rtol 1e-5; the engines compile the spec
    itself, the XML is for inspection."""
    spec = mjcf.build_floor_spec(FLOOR_2X2, PHYSICAL)
    direct = spec.compile()
    spec.assets  # noqa: B018  (keeps the spec alive with its buffers)
    again = mujoco.MjSpec.from_string(spec.to_xml(), assets=parts.mesh_assets(PHYSICAL)).compile()
    for field in ("nbody", "njnt", "ngeom", "nu", "na", "nv"):
        assert getattr(direct, field) == getattr(again, field)
    np.testing.assert_allclose(again.dof_damping, direct.dof_damping, rtol=1e-5)
    np.testing.assert_allclose(again.actuator_gainprm, direct.actuator_gainprm, rtol=1e-5)
    np.testing.assert_allclose(again.body_inertia, direct.body_inertia, rtol=1e-5)


def _scene_with_boxes():
    pkgs = [BoxBody("a", 0.3, 0.3, 0.1, 1.0, (0.1, 0.1, 0.0)), BoxBody("b", 0.3, 0.3, 0.1, 1.0, (0.4, 0.2, 0.0))]
    obst = [BoxBody("wall", 0.2, 0.2, 0.2, 1.0, (0.3, 0.0, 0.0))]
    return mjcf.build_floor_spec(FLOOR_2X2, PHYSICAL, pkgs, obst).compile(), pkgs, obst


def test_every_body_joint_actuator_and_geom_is_named_and_unique():
    model, _, _ = _scene_with_boxes()
    for kind, count in (
        (mujoco.mjtObj.mjOBJ_BODY, model.nbody),
        (mujoco.mjtObj.mjOBJ_JOINT, model.njnt),
        (mujoco.mjtObj.mjOBJ_ACTUATOR, model.nu),
        (mujoco.mjtObj.mjOBJ_GEOM, model.ngeom),
    ):
        names = [mujoco.mj_id2name(model, kind, i) for i in range(1 if kind == mujoco.mjtObj.mjOBJ_BODY else 0, count)]
        assert all(names), f"unnamed {kind.name}"
        assert len(set(names)) == len(names)


def test_counts_per_wheel():
    model, pkgs, obst = _scene_with_boxes()
    n_w, n_r = FLOOR_2X2.n_wheels, PHYSICAL.wheel.roller_count
    assert model.nu == n_w
    assert model.nbody == mjcf.n_bodies(FLOOR_2X2.n_modules, PHYSICAL, len(pkgs) + len(obst))
    assert model.njnt == n_w * (1 + 2 * n_r) + len(pkgs)


def test_only_package_contacts_are_possible():
    """(contype_i & conaffinity_j) | (contype_j & conaffinity_i) is set only for package-roller,
    package-package and package-obstacle geom pairs."""
    model, _, _ = _scene_with_boxes()
    names = [model.geom(i).name for i in range(model.ngeom)]

    def kind(n: str) -> str:
        return "package" if n.startswith("package_") else "obstacle" if n.startswith("obstacle_") else "roller" if "_roller_" in n else "other"

    kinds = np.array([kind(n) for n in names])
    ct, ca = model.geom_contype, model.geom_conaffinity
    collide = ((ct[:, None] & ca[None, :]) | (ct[None, :] & ca[:, None])) != 0
    allowed = {("package", "roller"), ("roller", "package"), ("package", "package"), ("package", "obstacle"), ("obstacle", "package")}
    for i, j in zip(*np.nonzero(collide), strict=True):
        assert (kinds[i], kinds[j]) in allowed, (names[i], names[j])
    assert np.all(ct[kinds == "other"] == 0) and np.all(ca[kinds == "other"] == 0)
    rollers = kinds == "roller"
    assert np.all(model.geom_friction[rollers, 0] == PHYSICAL.friction.contact_friction)
    assert np.all(model.geom_condim[rollers] == mjcf.CONTACT_CONDIM)


def test_wheel_inertia_about_the_axle_is_i_w_including_rollers():
    plant = MujocoPlant(ONE_MODULE, PAPER, [], [], use_cache=False)
    full = np.zeros((plant.model.nv, plant.model.nv))
    mujoco.mj_fullM(plant.model, plant.data, full)
    dofs = plant.index.axle_dof
    np.testing.assert_allclose(full[dofs, dofs], PAPER.wheel.inertia_kg_m2, rtol=1e-9)
    np.testing.assert_allclose(plant.model.dof_damping[dofs], PAPER.wheel.axle_damping_nm_s_per_rad)


def test_positive_wheel_speed_moves_the_top_of_the_rim_along_the_drive_direction():
    plant = MujocoPlant(ONE_MODULE, PAPER, [], [], use_cache=False)
    m, d = plant.model, plant.data
    plant.set_state(wheel_speeds_rad_s=np.ones(3))
    for k in range(3):
        hub = m.body(names.wheel_element_name(k, "hub")).id
        top = d.xpos[hub] + np.array([0.0, 0.0, PAPER.wheel.radius_m])
        jacp = np.zeros((3, m.nv))
        mujoco.mj_jac(m, d, jacp, None, top, hub)
        v_top = jacp @ d.qvel
        np.testing.assert_allclose(v_top[:2], PAPER.wheel.radius_m * ONE_MODULE.wheel_drive_xy[k], atol=1e-12)
        assert abs(v_top[2]) < 1e-12


def test_rollers_form_a_round_envelope():
    """Highest roller point above each axle, over a full turn: within 0.02 mm of r_W."""
    plant = MujocoPlant(ONE_MODULE, PAPER, [], [], use_cache=False)
    m, d = plant.model, plant.data
    a, b, c = parts.ellipsoid_roller_semi_axes(PAPER)
    hub0 = m.body(names.wheel_element_name(0, "hub")).id
    rollers = [g for g in range(m.ngeom) if m.geom_bodyid[g] != hub0 and m.body_parentid[m.geom_bodyid[g]] == hub0]
    assert len(rollers) == 2 * PAPER.wheel.roller_count
    tops = []
    for angle in np.linspace(0, 2 * math.pi, 721):
        d.qpos[m.jnt_qposadr[m.body_jntadr[hub0]]] = angle
        mujoco.mj_kinematics(m, d)
        best = -np.inf
        for g in rollers:
            rot = d.geom_xmat[g].reshape(3, 3)
            # support of an ellipsoid along +z: centre_z + || diag(a, b, c) R^T e_z ||
            best = max(best, d.geom_xpos[g][2] + np.linalg.norm(np.array([a, b, c]) * rot[2]))
        tops.append(best - d.xpos[hub0][2])
    tops = np.asarray(tops)
    assert np.max(np.abs(tops - PAPER.wheel.radius_m)) < 2e-5, (tops.min(), tops.max())


def test_dcmotor_change_of_variables_is_exact():
    """V' = s V, i' = s i with K = sqrt(Kt Kb), s = sqrt(Kt / Kb): L di'/dt = V' - R i' - K w and
    K i' = Kt i, for arbitrary values."""
    k, s = parts.motor_constants(PAPER)
    m = PAPER.motor
    rng = np.random.default_rng(1)
    v, i, w = rng.normal(size=(3, 10))
    paper_di = (v - m.resistance_ohm * i - m.back_emf_v_s_per_rad * w) / m.inductance_h
    mj_di = (s * v - m.resistance_ohm * (s * i) - k * w) / m.inductance_h
    np.testing.assert_allclose(mj_di, s * paper_di, rtol=1e-12)
    np.testing.assert_allclose(k * (s * i), m.torque_constant_nm_per_a * i, rtol=1e-12)


def _eq34_free_wheel(params, t_eval):
    m, w = params.motor, params.wheel

    def rhs(_t, y):
        i, omega = y
        return [
            (1.0 - m.resistance_ohm * i - m.back_emf_v_s_per_rad * omega) / m.inductance_h,
            (m.torque_constant_nm_per_a * i - w.axle_damping_nm_s_per_rad * omega) / w.inertia_kg_m2,
        ]

    sol = solve_ivp(rhs, (0, t_eval[-1]), [0.0, 0.0], method="Radau", t_eval=t_eval, rtol=1e-10, atol=1e-12)
    return sol.y[1], sol.y[0]


@pytest.mark.parametrize("physics_dt_s", [1e-3, 2e-3])
def test_free_wheel_step_response_matches_eq_3_4(physics_dt_s):
    """1 V step on one free wheel (no package). Tolerance 1%: the dcmotor current is integrated
    with one explicit step per physics step, 0.4% error at 50 ms with dt = 1 ms, 0.8% at 2 ms."""
    t = np.array([0.05, 0.2, 0.5, 2.0])
    omega_ref, current_ref = _eq34_free_wheel(PAPER, t)
    np.testing.assert_allclose(omega_ref[:3], [8.86, 18.26, 20.23], atol=0.005)  # READING.md
    plant = MujocoPlant(ONE_MODULE, PAPER, [], [], physics_dt_s, use_cache=False)
    volts = np.array([1.0, 0.0, 0.0])
    omega, current, elapsed = [], [], 0.0
    for t_k in t:
        plant.step(volts, round(t_k - elapsed, 9))
        elapsed = t_k
        omega.append(plant.wheel_speeds_rad_s()[0])
        current.append(plant.wheel_currents_a()[0])
    print("omega", np.round(omega, 4), "ref", np.round(omega_ref, 4))
    np.testing.assert_allclose(omega, omega_ref, rtol=0.01)
    np.testing.assert_allclose(current, current_ref, rtol=0.01)
    np.testing.assert_allclose(omega[-1], PAPER.no_load_speed_rad_s_per_v(), rtol=1e-4)
    assert np.all(np.abs(plant.wheel_speeds_rad_s()[1:]) < 1e-12)  # the other wheels stay still
    assert plant.warning_count() == 0


def test_compile_cached_writes_and_reuses_an_mjb(tmp_path, monkeypatch):
    monkeypatch.setenv("OMNITWIN_CACHE_DIR", str(tmp_path))
    pkg = [BoxBody("p", 0.3, 0.3, 0.1, 1.0, (0.0, 0.0, 0.0))]
    first = cache.compile_cached(ONE_MODULE, PHYSICAL, pkg)
    files = list(tmp_path.glob("*.mjb"))
    assert len(files) == 1 and files[0].stem.endswith(cache.model_key(ONE_MODULE, PHYSICAL, pkg))
    assert not list(tmp_path.glob("*.tmp"))
    second = cache.compile_cached(ONE_MODULE, PHYSICAL, pkg)
    assert second.nbody == first.nbody and second.nu == first.nu
    np.testing.assert_array_equal(second.body_mass, first.body_mass)
    # a different input is a different key
    assert cache.model_key(ONE_MODULE, PAPER, pkg) != cache.model_key(ONE_MODULE, PHYSICAL, pkg)
    moved = [BoxBody("p", 0.3, 0.3, 0.1, 1.0, (0.01, 0.0, 0.0))]
    assert cache.model_key(ONE_MODULE, PHYSICAL, moved) != cache.model_key(ONE_MODULE, PHYSICAL, pkg)


def test_package_viscous_friction_is_minus_mu_v_in_the_world_frame():
    """PAPER set: a package sliding at v on a floor with no motor torque feels -mu v, so without
    contacts (a package in the air) v decays with time constant m / mu."""
    pkg = BoxBody("p", 0.3, 0.3, 0.1, 2.0, (0.0, 0.0, 0.0))
    plant = MujocoPlant(ONE_MODULE, PAPER, [pkg], [], use_cache=False)
    plant.model.opt.gravity[:] = 0.0  # no contact: isolate the viscous term
    plant.data.qpos[plant.index.pkg_qpos + 2] += 0.05
    plant.set_state(package_velocities=np.array([[0.3, -0.2]]))
    plant.step(np.zeros(3), 0.02)
    tau = pkg.mass_kg / PAPER.friction.package_viscous_n_s_per_m
    # discrete (like implicitfast) integrates the damping implicitly: v_n = v_0 (1 + dt / tau)^-n exactly
    # (2% from exp(-t / tau) at dt = 1 ms, tau = 20 ms).
    np.testing.assert_allclose(plant.package_velocities()[0], np.array([0.3, -0.2]) * (1 + 1e-3 / tau) ** -20, rtol=1e-9)
    assert plant.package_yaw_rates_rad_s()[0] == 0.0


def test_step_rejects_bad_inputs():
    plant = MujocoPlant(ONE_MODULE, PAPER, [], [], use_cache=False)
    with pytest.raises(ValueError):
        plant.step(np.zeros(4), 0.01)
    with pytest.raises(ValueError):
        plant.step(np.zeros(3), 0.0015)
    with pytest.raises(ValueError):
        MujocoPlant(ONE_MODULE, PAPER, [], [], physics_dt_s=0.01, use_cache=False)
    with pytest.raises(ValueError):
        mjcf.build_floor_spec(ONE_MODULE, PAPER, [BoxBody("bad name", 0.3, 0.3, 0.1, 1.0, (0, 0, 0))])


# --- default classes: the XML is shorter, the compiled model is the same -----------------------------
# sha256 of the arrays below for _scene_with_boxes(), from the generator before the default classes
# (commit 1b7fba6, explicit attributes on every geom and joint). MuJoCo is pinned (4.0.1), so the
# compiled values are reproducible bit for bit; a change here changes the simulated physics.
COMPILED_DIGEST_FLOOR_2X2 = "96f0adb9c51db2dcdfc0b142a68563adf94ebd0ea8a0d6de0a489cca62ddff2b"


def _compiled_digest(model: mujoco.MjModel) -> str:
    fields = ["geom_contype", "geom_conaffinity", "geom_condim", "geom_friction", "geom_solref", "geom_solimp", "body_mass", "body_inertia"]
    fields += sorted(f for f in dir(model) if f.startswith(("jnt_", "dof_", "actuator_")) and isinstance(getattr(model, f), np.ndarray))
    h = hashlib.sha256()
    for f in fields:
        h.update(f.encode())
        h.update(np.ascontiguousarray(getattr(model, f)).tobytes())
    return h.hexdigest()


def test_default_classes_leave_the_compiled_model_bit_identical():
    model, _, _ = _scene_with_boxes()
    assert _compiled_digest(model) == COMPILED_DIGEST_FLOOR_2X2


def test_scene_xml_uses_default_classes_instead_of_per_geom_attributes():
    text = (MODELS / "floor_2x2" / "scene.xml").read_text()
    root = ET.fromstring(text)
    classes = {d.get("class") for d in root.iter("default")} - {None}
    assert {"visual", "collision", "roller", "package", "obstacle", "axle"} <= classes
    geoms = list(root.find("worldbody").iter("geom"))
    assert geoms and all(g.get("class") in classes for g in geoms)
    assert not any(g.get(attr) is not None for g in geoms for attr in ("contype", "conaffinity", "condim", "friction", "solref", "solimp"))
    joints = list(root.find("worldbody").iter("joint"))
    assert joints and all(j.get("class") in ("axle", "roller") and j.get("damping") is None for j in joints)


# --- cache key -------------------------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("module", "name", "value"),
    [
        (parts, "ROLLER_MASS_KG", 0.003),
        (parts, "HUB_MASS_KG", 0.06),
        (parts, "AXLE_HEIGHT_M", 0.06),
        (parts, "ROLLER_ARC_FILL", 0.8),
        (parts, "ROLLER_MESH_RINGS", 15),
        (parts, "ROLLER_SHAPE", "barrel"),
        (mjcf, "CONTACT_SOLREF", (0.005, 1.0)),
        (mjcf, "CONTACT_SOLIMP", (0.8, 0.95, 0.001, 0.5, 2.0)),
        (mjcf, "IMPRATIO", 5.0),
        (mjcf, "INTEGRATOR", int(mujoco.mjtIntegrator.mjINT_IMPLICITFAST)),
        (mjcf, "CONTACT_CONDIM", 4),
        (mjcf, "TORSIONAL_FRICTION", 0.01),
    ],
)
def test_model_key_covers_every_generator_constant(monkeypatch, module, name, value):
    before = cache.model_key(ONE_MODULE, PHYSICAL)
    monkeypatch.setattr(module, name, value)
    assert cache.model_key(ONE_MODULE, PHYSICAL) != before


def test_model_key_covers_the_generator_source(monkeypatch):
    before = cache.model_key(ONE_MODULE, PHYSICAL)
    monkeypatch.setattr(cache, "generator_source_sha256", lambda: "0" * 64)
    assert cache.model_key(ONE_MODULE, PHYSICAL) != before
    sources = {Path(m.__file__).name for m in cache.GENERATOR_MODULES}
    assert {"build.py", "names.py", "parts.py"} <= sources


def test_a_changed_constant_rebuilds_the_cached_model(tmp_path, monkeypatch):
    monkeypatch.setenv("OMNITWIN_CACHE_DIR", str(tmp_path))
    light = cache.compile_cached(ONE_MODULE, PHYSICAL)
    monkeypatch.setattr(parts, "HUB_MASS_KG", 2 * parts.HUB_MASS_KG)
    heavy = cache.compile_cached(ONE_MODULE, PHYSICAL)
    assert len(list(tmp_path.glob("*.mjb"))) == 2
    hub = heavy.body(names.wheel_element_name(0, "hub")).id
    assert heavy.body_mass[hub] == 2 * light.body_mass[hub]


# --- command lines -----------------------------------------------------------------------------------------
@pytest.mark.parametrize("layout", ["full", "window"])
def test_build_model_writes_a_loadable_scene_and_mjb(tmp_path, capsys, layout):
    out = tmp_path / "model"
    assert main(["build-model", "--floor", "1x1", "--params", "paper", "--layout", layout, "--out", str(out)]) == 0
    from_xml = mujoco.MjModel.from_xml_path(str(out / "scene.xml"))
    from_mjb = mujoco.MjModel.from_binary_path(str(out / "scene.mjb"))
    assert (out / "assets" / "chassis.obj").is_file()
    n_wheels = Floor(1.0, 1.0).n_wheels if layout == "full" else 1  # a window slot is one wheel
    assert from_xml.nu == from_mjb.nu == n_wheels
    assert from_xml.nbody == from_mjb.nbody
    assert str(out / "scene.xml") in capsys.readouterr().out


@pytest.mark.parametrize(
    "argv",
    [
        ["--floor", "1by1"],
        ["--floor", "0x1"],
        ["--floor", "1x-2"],
        ["--floor", "1x1", "--params", "nope"],
        ["--floor", "1x1", "--layout", "auto"],
        ["--floor", "1x1", "--slots", "3"],
        ["--floor", "1x1", "--layout", "window", "--slots", "0"],
        ["--floor", "1x1", "--out", "{file}"],
    ],
)
def test_build_model_rejects_bad_input_with_one_line_and_exit_2(tmp_path, capsys, argv):
    (tmp_path / "file").write_text("")
    argv = [a.format(file=tmp_path / "file") for a in argv]
    with pytest.raises(SystemExit) as exc:  # argparse errors exit from the parser, the others return
        raise SystemExit(main(["build-model", "--out", str(tmp_path / "m"), *argv]))
    assert exc.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("omnitwin: error: ")
    assert not (tmp_path / "m" / "scene.xml").exists()


def test_build_module_main_has_a_real_command_line(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(SystemExit) as exc:
        mjcf.main(["--help"])
    assert exc.value.code == 0 and "--out" in capsys.readouterr().out
    assert list(tmp_path.iterdir()) == []  # '--help' used to create a directory named --help
    assert mjcf.main(["--out", str(tmp_path / "models")]) == 0
    for name in mjcf.REFERENCE_FLOORS:
        mujoco.MjModel.from_xml_path(str(tmp_path / "models" / name / "scene.xml"))


# --- window model (wheel slots, explicit package-roller pairs) ------------------------------------
@pytest.mark.parametrize("params", [PHYSICAL, PAPER], ids=["physical", "paper"])
def test_window_pairs_carry_the_broad_phase_contact_parameters(params):
    """A window slot is one wheel (1 + 2n bodies, one motor); each roller has PAIRS_PER_ROLLER
    pairs, out of the broad phase, whose parameters equal what MuJoCo mixes for a broad-phase
    package-roller contact of the full layout (same geoms, same defaults)."""
    box = BoxBody("box", 0.4, 0.3, 0.2, 2.0, (0.05, 0.05, 0.0))
    window = mjcf.build_window_spec(ONE_MODULE, params, 3, [box]).compile()
    n_r = 2 * params.wheel.roller_count
    assert window.nu == 3 and window.nbody == 1 + 1 + 3 * (1 + n_r)
    assert window.npair == 3 * n_r * mjcf.PAIRS_PER_ROLLER
    full = mjcf.build_floor_spec(ONE_MODULE, params, [box]).compile()
    data = mujoco.MjData(full)
    mujoco.mj_forward(full, data)
    assert data.ncon > 0
    c = data.contact[0]
    np.testing.assert_array_equal(window.pair_friction, np.tile(c.friction, (window.npair, 1)))
    np.testing.assert_array_equal(window.pair_solref, np.tile(c.solref, (window.npair, 1)))
    np.testing.assert_array_equal(window.pair_solimp, np.tile(c.solimp, (window.npair, 1)))
    assert np.all(window.pair_dim == c.dim)
    rollers = window.pair_geom2
    assert not np.any(window.geom_contype[rollers] | window.geom_conaffinity[rollers])


@pytest.mark.parametrize("floor", [ONE_MODULE, FLOOR_2X2, Floor(1.2, 0.9)], ids=["one_module", "floor_2x2", "1.2x0.9"])
def test_floor_xml_compiles_to_the_floor_spec_model(floor):
    """build-model writes the full floor's XML row by row (floor_xml, so that MjSpec.to_xml never
    compiles the whole floor): it must compile to exactly the model of build_floor_spec."""
    box = BoxBody("box", 0.3, 0.2, 0.2, 2.0, (0.2, 0.15, 0.0))
    from_spec = mjcf.build_floor_spec(floor, PHYSICAL, [box]).compile()
    from_xml = mujoco.MjModel.from_xml_string(scene_files.floor_xml(floor, PHYSICAL, [box]), {f"assets/{k}": v for k, v in parts.mesh_assets(PHYSICAL).items()})
    for attr in ("nbody", "njnt", "ngeom", "nu", "nv", "nmesh"):
        assert getattr(from_xml, attr) == getattr(from_spec, attr), attr
    for attr in (
        "body_pos",
        "body_quat",
        "body_mass",
        "body_inertia",
        "geom_size",
        "geom_pos",
        "geom_type",
        "geom_contype",
        "geom_solref",
        "geom_friction",
        "dof_damping",
        "actuator_gainprm",
        "actuator_biasprm",
        "actuator_dynprm",
        "jnt_axis",
    ):
        np.testing.assert_array_equal(getattr(from_xml, attr), getattr(from_spec, attr), err_msg=attr)
    for i in range(from_spec.nbody):
        assert from_xml.body(i).name == from_spec.body(i).name
