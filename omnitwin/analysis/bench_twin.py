"""Figures of `omnitwin bench` about the twin's window against its physical limit, and side-by-side
runs of other interpreters (MuJoCo versions) or code trees, each measured in the same bench run.

* physical limit (``twin.limit_ratio``): the scenario runs on the window layout for a while; then,
  in blocks, plants holding only the wheels under the boxes, and only those carrying them (fixed
  windows, no pool), are built in the window's state, and all are stepped with the same voltages
  for the same control steps; the ratio of their CPU times per physics step is the window's
  overhead (:func:`limit_ratio`).
* side by side: each (label, python, code tree) runs the scenario in a subprocess (the snippet
  below uses only the API every tree since round 1 has), interleaved and repeated, so slow drifts
  of a shared machine reach every row alike.
"""

from __future__ import annotations

import dataclasses
import json
import os
import subprocess
import time
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from omnitwin.engines.mujoco.plant import MujocoPlant
from omnitwin.engines.plant import Plant
from omnitwin.model.params import ConveyorParams, parameter_set
from omnitwin.scenario.schema import Scenario
from omnitwin.sim.runner import run_scenario

LIMIT_WARM_S = 1.0  # the state the comparison starts from: this far into the scenario
LIMIT_CONTROL_STEPS = 5  # per block: the last voltages held longer would be another scenario
LIMIT_REPEATS = 6


def _copy_package_state(src: MujocoPlant, dst: MujocoPlant) -> None:
    """Free-joint qpos (7) and qvel (6) of every package, and every floor wheel's angle, speed and
    current (dst's rollers start at rest on their hubs, and its solver cold)."""
    for i, j in zip(src.index.pkg_qpos, dst.index.pkg_qpos, strict=True):
        dst.data.qpos[j : j + 7] = src.data.qpos[i : i + 7]
    for i, j in zip(src.index.pkg_dof, dst.index.pkg_dof, strict=True):
        dst.data.qvel[j : j + 6] = src.data.qvel[i : i + 6]
    dst.set_state(wheel_speeds_rad_s=src.wheel_speeds_rad_s(), wheel_currents_a=src.wheel_currents_a(), wheel_angles_rad=src.wheel_angles_rad())


def _applied_voltages(plant: MujocoPlant) -> np.ndarray:
    """(n_wheels,) the terminal voltages of the last step, as MuJoCo's ctrl holds them."""
    v = np.zeros(plant.n_wheels)
    active = np.flatnonzero(plant.slots.active())
    v[plant.slots.slot_wheels(active).reshape(-1)] = plant.data.ctrl[plant.index.motor[active].reshape(-1)] / plant.slots.voltage_scale
    return v


def _timed_steps(plant: MujocoPlant, voltages: np.ndarray, control_s: float, steps: int) -> float:
    """CPU time [s] of this process over the steps (wall time on a shared machine counts the others)."""
    t0 = time.process_time()
    for _ in range(steps):
        plant.step(voltages, control_s)
    return time.process_time() - t0


def _touching_wheels(plant: MujocoPlant) -> list[np.ndarray]:
    """Per package: the floor wheels whose (active) slot has a contact with it now."""
    touching = plant.slots.touching() & plant.slots.active()[:, None]  # (slots, packages)
    return [plant.slots.slot_wheels(np.flatnonzero(touching[:, i])).reshape(-1) for i in range(touching.shape[1])]


def _limit_plant(window: MujocoPlant, params: ConveyorParams, wheels: list[np.ndarray]) -> MujocoPlant:
    """A plant holding only the given wheels (per package; a fixed window, no pool), in the
    window's state now (:func:`_copy_package_state`). Not cached: its boxes start where the
    window's are, a model no other run shares."""
    poses = window.package_poses()
    boxes = [dataclasses.replace(b, start_xyyaw=(float(pose[0]), float(pose[1]), float(pose[2]))) for b, pose in zip(window.packages, poses, strict=True)]
    n = len(np.unique(np.concatenate(wheels))) if wheels else 0
    limit = MujocoPlant(
        window.floor, params, boxes, window.obstacles, window.physics_dt_s, layout="window", n_slots=max(n, 1), fixed_window=wheels, use_cache=False
    )
    _copy_package_state(window, limit)
    return limit


LIMITS = ("under", "carrying")


def limit_ratio(
    scenario: Scenario, warm_s: float = LIMIT_WARM_S, steps: int = LIMIT_CONTROL_STEPS, repeats: int = LIMIT_REPEATS, plant_options: dict | None = None
) -> dict:
    """The window plant's CPU time per physics step over that of a plant holding only the wheels
    under the boxes. The scenario runs warm_s on the window layout; then, ``repeats`` times, limit
    plants are built in the window's state at that moment (:func:`_limit_plant`), and all are
    stepped ``steps`` control steps with the window's last voltages, the window first in even
    blocks and last in odd ones; the CPU times are summed. Each block starts from the window's
    state: a limit plant kept for every block would lose its boxes as they move off the wheels it
    holds, and get cheaper for it.

    Two limits, each with its ratio: ``limit_ratio``, the wheels whose centres lie under a
    footprint (Floor.wheels_under, the issue's definition; ``wheels_under_boxes``, the mean over
    blocks), and ``carrying``, those plus every wheel with a roller touching a box (a box's edge
    can rest on rollers of wheels just outside it). ``contacts_window_mean``,
    ``contacts_limit_mean`` and ``carrying.contacts_mean``: MuJoCo's contacts at the end of each
    block, averaged over blocks, a check that a limit carries the boxes as the window does.
    plant_options: extra MujocoPlant options of the window (e.g. sleep_parked_slots)."""
    if repeats < 1 or steps < 1:
        raise ValueError(f"limit_ratio needs repeats >= 1 and steps >= 1, got {repeats} and {steps}")
    params = parameter_set(scenario.parameter_set)
    warm = scenario.with_overrides(duration_s=min(warm_s, scenario.duration_s))
    out: dict = {}

    def measure(plant: Plant) -> None:  # before the run closes the plant
        assert isinstance(plant, MujocoPlant)  # the twin's run
        window = plant
        voltages = _applied_voltages(window)
        sizes = np.array([p.size_xy for p in window.packages], dtype=float).reshape(-1, 2)
        out["used"], out["slots"] = int(np.count_nonzero(window.slots.active())), window.n_slots
        totals = dict.fromkeys(("window", *LIMITS), 0.0)
        contacts: dict[str, list[int]] = {key: [] for key in totals}
        counts: dict[str, list[int]] = {key: [] for key in LIMITS}
        warnings = 0
        for block in range(repeats):
            under = window.floor.wheels_under(window.package_poses(), sizes) if len(sizes) else []
            carrying = [np.union1d(u, t) for u, t in zip(under, _touching_wheels(window), strict=True)]
            limits: dict[str, MujocoPlant] = {}
            try:
                for key, wheels in zip(LIMITS, (under, carrying), strict=True):
                    limits[key] = _limit_plant(window, params, wheels)
                    counts[key].append(len(np.unique(np.concatenate(wheels))) if wheels else 0)
                plants = {"window": window, **limits}
                for key in list(plants) if block % 2 == 0 else list(plants)[::-1]:
                    totals[key] += _timed_steps(plants[key], voltages, scenario.control_period_s, steps)
                    contacts[key].append(plants[key].data.ncon)
                warnings += sum(limit.warning_count() for limit in limits.values())
            finally:
                for limit in limits.values():
                    limit.close()
        out.update(totals=totals, contacts=contacts, counts=counts, warnings=warnings + window.warning_count())

    run_scenario(warm, "mujoco", params=params, plant_options={"layout": "window", **(plant_options or {})}, inspect_plant=measure)
    n_phys = repeats * steps * round(scenario.control_period_s / scenario.physics_step_s)
    totals, contacts, counts = out["totals"], out["contacts"], out["counts"]
    return {
        "warm_s": warm.duration_s,
        "control_steps": repeats * steps,
        "window_slots": out["slots"],
        "window_slots_active": out["used"],
        "wheels_under_boxes": round(float(np.mean(counts["under"]))),
        "window_ms_per_physics_step": 1e3 * totals["window"] / n_phys,
        "limit_ms_per_physics_step": 1e3 * totals["under"] / n_phys,
        "limit_ratio": totals["window"] / totals["under"],
        "contacts_window_mean": float(np.mean(contacts["window"])),
        "contacts_limit_mean": float(np.mean(contacts["under"])),
        "carrying": {
            "wheels": round(float(np.mean(counts["carrying"]))),
            "ms_per_physics_step": 1e3 * totals["carrying"] / n_phys,
            "limit_ratio": totals["window"] / totals["carrying"],
            "contacts_mean": float(np.mean(contacts["carrying"])),
        },
        "warnings": out["warnings"],
    }


# Runs in the subprocess of each side-by-side row: load_scenario, run_scenario(stage_times_s), the
# result's t_s and the scenario's parameter_set, packages' controller and trajectory, which every
# code tree since round 1 has; with a controller (bench --controller), also
# omnitwin.scenario.schema.with_controller, which trees since 93b7a72 have.
SIDE_BY_SIDE_SNIPPET = """
import json, os, sys, time
import mujoco
import omnitwin
from omnitwin.scenario.load import load_scenario
from omnitwin.sim.runner import run_scenario
sc = load_scenario(sys.argv[1]).with_overrides(duration_s=float(sys.argv[2]))
if sys.argv[3]:  # the parameter set, and the controller, the bench runs (omnitwin bench --params, --controller)
    import dataclasses
    sc = dataclasses.replace(sc, parameter_set=sys.argv[3])
if sys.argv[4]:
    from omnitwin.scenario.schema import with_controller
    sc = with_controller(sc, sys.argv[4])
run_scenario(sc.with_overrides(duration_s=0.1), "mujoco")  # the model into the cache, the code warm
stages = {}
t0, c0 = time.perf_counter(), time.process_time()
r = run_scenario(sc, "mujoco", stage_times_s=stages)
wall, cpu = time.perf_counter() - t0, time.process_time() - c0
loop = sum(sum(v) for v in stages.values())
steps = round(sc.duration_s / sc.physics_step_s)
print(json.dumps({"mujoco": mujoco.__version__, "sim_s": float(r.t_s[-1]), "real_time_factor": float(r.t_s[-1]) / wall,
                  "loop_real_time_factor": float(r.t_s[-1]) / loop, "physics_ms_per_step": 1e3 * sum(stages["physics"]) / steps,
                  "cpu_real_time_factor": float(r.t_s[-1]) / cpu, "parameter_set": sc.parameter_set,
                  "controllers": sorted({p.controller for p in sc.packages if p.trajectory is not None}), "omnitwin_file": os.path.abspath(omnitwin.__file__)}))
"""


@dataclasses.dataclass(frozen=True)
class SideRun:
    """One side-by-side row: a label, the python interpreter, and the code tree (None: this one)."""

    label: str
    python: str
    tree: str | None = None


def run_in_tree(python: str, code: str, args: Sequence[str], tree: str | Path, label: str, env: dict[str, str] | None = None) -> dict:
    """``python -c code *args`` inside a checkout: the JSON object its last line prints, with the
    checkout's commit (``git rev-parse HEAD``, "" outside git). The child runs in the tree (``python -c``
    puts the working directory before PYTHONPATH: a child started in another checkout's root imports
    that checkout's code, as every side-by-side row did until 2026-12-25) and must print
    ``omnitwin_file``, the package it imported; one from outside the tree is an error."""
    root = Path(tree).resolve()  # the physical path, as the child's working directory is
    interpreter = str(Path(python).absolute()) if os.sep in python else python  # not looked up in the tree
    done = subprocess.run(
        [interpreter, "-c", code, *args], cwd=root, env={**os.environ, **(env or {}), "PYTHONPATH": str(root)}, capture_output=True, text=True, check=True
    )
    row = json.loads(done.stdout.strip().splitlines()[-1])
    if not Path(row["omnitwin_file"]).is_relative_to(root):
        raise RuntimeError(f"row {label!r} imported {row['omnitwin_file']}, not the code of {root}")
    try:
        head = subprocess.run(["git", "-C", str(root), "rev-parse", "HEAD"], capture_output=True, text=True, check=False)
        row["commit"] = head.stdout.strip() if head.returncode == 0 else ""
    except OSError:  # no git on this machine
        row["commit"] = ""
    return row


def side_by_side(
    scenario_path: str | Path, duration_s: float, runs: Sequence[SideRun], repeats: int = 2, parameter_set: str = "", controller: str = ""
) -> dict:
    """Each run's twin speed on the scenario file (duration_s simulated; on parameter_set and with
    every tracked package's controller switched to controller, where given), in subprocesses, rows
    interleaved ``repeats`` times; per row the best of its repeats, and its speed over the first row's,
    by wall time (loop only) and by the process's CPU time (robust on a shared, overloaded machine)."""
    here = str(Path(__file__).resolve().parents[2])
    scenario_path = Path(scenario_path).resolve()
    samples: dict[str, list[dict]] = {r.label: [] for r in runs}
    for _ in range(repeats):
        for r in runs:
            args = [str(scenario_path), repr(duration_s), parameter_set, controller]
            samples[r.label].append(run_in_tree(r.python, SIDE_BY_SIDE_SNIPPET, args, r.tree or here, r.label))
    rows = []
    for r in runs:
        best = max(samples[r.label], key=lambda x: x["loop_real_time_factor"])
        rows.append({"label": r.label, "python": r.python, "tree": r.tree or here, **best, "repeats": repeats})
    for row in rows:
        row["speed_over_first"] = row["loop_real_time_factor"] / rows[0]["loop_real_time_factor"]
        row["cpu_speed_over_first"] = row["cpu_real_time_factor"] / rows[0]["cpu_real_time_factor"]
    return {"scenario": str(scenario_path), "duration_s": duration_s, "parameter_set": parameter_set, "controller": controller, "rows": rows}
