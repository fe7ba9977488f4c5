"""Scenario files (TOML): loading and validation.

Every error is a :class:`ScenarioError` naming the file, the key and the reason, so the CLI can
print one line and exit 2. The schema lives in this module only: SCHEMA below lists every key.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import fields
from pathlib import Path

import numpy as np

from controllers.conveyor import TRACKING_KINDS
from controllers.fstc import FstcParams
from omnitwin.model.floor import Floor
from omnitwin.model.geometry import BoxBody, parking_pose, rectangle_corners, rectangles_overlap
from omnitwin.model.params import PARAMETER_SETS, DriveLimits
from omnitwin.model.trajectory import NAMED_CURVES, BezierTrajectory
from omnitwin.scenario.expect import validate_expect
from omnitwin.scenario.schema import (  # noqa: F401  (re-exported: the loader's public types)
    DROPOUT_POLICIES,
    ENGINES,
    FaultSpec,
    FeedSpec,
    PackageSpec,
    Scenario,
    ScenarioError,
    SensingSpec,
)

# --- schema ---------------------------------------------------------------------------------------
TOP_KEYS = {
    "name": "string",
    "description": "string",
    "duration_s": "number > 0",
    "seed": "integer >= 0",
    "parameter_set": f"one of {', '.join(PARAMETER_SETS)}",
    "control_period_s": "number > 0",
    "physics_step_s": "number > 0",
    "ideal_step_s": "number > 0",
    "convergence_tolerance_m": "number > 0",
    "settle_time_s": "number >= 0",
    "floor": "table",
    "sensing": "table",
    "packages": "array of tables",
    "obstacles": "array of tables",
    "fstc": "table",
    "pid": "table",
    "expect": "table",
    "faults": "table",
    "limits": "table",
    "feed": "table",
}
FLOOR_KEYS = {"width_m", "height_m", "margin_m"}
SENSING_KEYS = {"noise_std_m", "rate_hz", "latency_s", "dropouts", "dropout_policy"}
FAULT_KEYS = {"dead_wheels", "seized_wheels", "dead_wheel_per_module_along"}
FEED_KEYS = {"pool", "interval_s", "lanes", "speed_m_per_s", "size_m", "mass_kg", "exit_grace_s", "entry_clearance_m", "exit_tolerance_m", "controller"}
LIMIT_KEYS = {"max_voltage_v", "max_rim_speed_m_per_s", "max_rim_accel_m_per_s2"}
PACKAGE_KEYS = {"name", "size_m", "mass_kg", "start", "trajectory", "trajectory_duration_s", "controller", "fica", "feedforward"}
OBSTACLE_KEYS = {"name", "size_m", "pose"}
PID_KEYS = {"closed_loop_time_constant_s"}
FSTC_KEYS = {f.name for f in fields(FstcParams)} - {"input_sets", "output_singletons_v", "z_band_m"}


class _Reader:
    def __init__(self, path: Path) -> None:
        self.path = path

    def fail(self, key: str, reason: str) -> ScenarioError:
        return ScenarioError(self.path, key, reason)

    def check_keys(self, table: dict, valid: set[str] | dict, prefix: str) -> None:
        for key in table:
            if key not in valid:
                raise self.fail(prefix + key, f"unknown key; valid keys: {', '.join(sorted(valid))}")

    def number(self, table: dict, key: str, prefix: str, default: float | None = None, minimum: float | None = None, strict: bool = True) -> float:
        if key not in table:
            if default is None:
                raise self.fail(prefix + key, "required key is missing")
            return default
        value = table[key]
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise self.fail(prefix + key, f"expected a number, got {type(value).__name__} {value!r}")
        value = float(value)
        if not math.isfinite(value):
            raise self.fail(prefix + key, f"must be finite, got {value}")
        if minimum is not None and (value <= minimum if strict else value < minimum):
            raise self.fail(prefix + key, f"must be {'>' if strict else '>='} {minimum:g}, got {value:g}")
        return value

    def vector(self, table: dict, key: str, prefix: str, length: int, default: list | None = None) -> list[float]:
        if key not in table:
            if default is None:
                raise self.fail(prefix + key, "required key is missing")
            return default
        value = table[key]
        if not isinstance(value, list) or len(value) != length:
            raise self.fail(prefix + key, f"expected a list of {length} numbers, got {value!r}")
        out = []
        for i, v in enumerate(value):
            if isinstance(v, bool) or not isinstance(v, (int, float)):
                raise self.fail(f"{prefix}{key}[{i}]", f"expected a number, got {v!r}")
            if not math.isfinite(float(v)):
                raise self.fail(f"{prefix}{key}[{i}]", f"must be finite, got {v}")
            out.append(float(v))
        return out

    def boolean(self, table: dict, key: str, prefix: str, default: bool) -> bool:
        value = table.get(key, default)
        if not isinstance(value, bool):
            raise self.fail(prefix + key, f"expected true or false, got {value!r}")
        return value

    def string(self, table: dict, key: str, prefix: str, default: str | None = None) -> str:
        if key not in table:
            if default is None:
                raise self.fail(prefix + key, "required key is missing")
            return default
        value = table[key]
        if not isinstance(value, str):
            raise self.fail(prefix + key, f"expected a string, got {value!r}")
        return value

    def table(self, data: dict, key: str) -> dict:
        value = data.get(key, {})
        if not isinstance(value, dict):
            raise self.fail(key, f"expected a table, got {type(value).__name__}")
        return value

    def tables(self, data: dict, key: str) -> list[dict]:
        value = data.get(key, [])
        if not isinstance(value, list) or not all(isinstance(v, dict) for v in value):
            raise self.fail(key, "expected an array of tables ([[" + key + "]])")
        return value


def _box(reader: _Reader, entry: dict, prefix: str, pose_key: str, default_name: str) -> BoxBody:
    name = reader.string(entry, "name", prefix, default_name)
    size = reader.vector(entry, "size_m", prefix, 3, [0.8, 0.4, 0.2])
    for i, v in enumerate(size):
        if v <= 0:
            raise reader.fail(f"{prefix}size_m[{i}]", f"must be > 0, got {v:g}")
    if size[1] > size[0]:
        raise reader.fail(prefix + "size_m", "give length before width (length >= width)")
    mass = reader.number(entry, "mass_kg", prefix, 2.0, minimum=0.0)
    pose = reader.vector(entry, pose_key, prefix, 3)
    return BoxBody(name, size[0], size[1], size[2], mass, (pose[0], pose[1], pose[2]))


def load_scenario(path: str | Path) -> Scenario:
    path = Path(path)
    try:
        text = path.read_bytes().decode("utf-8")
    except FileNotFoundError:
        raise ScenarioError(path, "(file)", "no such file") from None
    except IsADirectoryError:
        raise ScenarioError(path, "(file)", "is a directory, not a scenario file") from None
    except PermissionError:
        raise ScenarioError(path, "(file)", "not readable (permission denied)") from None
    except UnicodeDecodeError as exc:
        raise ScenarioError(path, "(file)", f"not UTF-8 text ({exc.reason})") from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioError(path, "(file)", f"not valid TOML: {exc}") from None
    return parse_scenario(data, path)


def parse_scenario(data: dict, path: Path) -> Scenario:
    r = _Reader(path)
    r.check_keys(data, TOP_KEYS, "")
    name = r.string(data, "name", "", path.stem)
    description = r.string(data, "description", "", "")
    duration = r.number(data, "duration_s", "", minimum=0.0)
    seed = data.get("seed", 0)
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise r.fail("seed", f"expected an integer >= 0, got {seed!r}")
    pset = r.string(data, "parameter_set", "", "paper")
    if pset not in PARAMETER_SETS:
        raise r.fail("parameter_set", f"unknown parameter set {pset!r}; valid: {', '.join(PARAMETER_SETS)}")
    control_period = r.number(data, "control_period_s", "", 0.01, minimum=0.0)
    physics_step = r.number(data, "physics_step_s", "", 0.002, minimum=0.0)
    ideal_step = r.number(data, "ideal_step_s", "", control_period, minimum=0.0)
    for key, step in (("physics_step_s", physics_step), ("ideal_step_s", ideal_step)):
        ratio = control_period / step
        if step > control_period or abs(ratio - round(ratio)) > 1e-9:
            raise r.fail(key, f"must divide control_period_s ({control_period:g} s) a whole number of times, got {step:g}")
    if control_period > duration:
        raise r.fail("control_period_s", f"longer than duration_s ({duration:g} s)")
    tolerance = r.number(data, "convergence_tolerance_m", "", 0.1, minimum=0.0)
    settle = r.number(data, "settle_time_s", "", 1.5, minimum=0.0, strict=False)

    floor_t = r.table(data, "floor")
    r.check_keys(floor_t, FLOOR_KEYS, "floor.")
    floor = Floor(
        r.number(floor_t, "width_m", "floor.", 10.0, minimum=0.0),
        r.number(floor_t, "height_m", "floor.", 10.0, minimum=0.0),
        margin_m=r.number(floor_t, "margin_m", "floor.", 0.0, minimum=0.0, strict=False),
    )

    sensing_t = r.table(data, "sensing")
    r.check_keys(sensing_t, SENSING_KEYS, "sensing.")
    dropouts = []
    raw_dropouts = sensing_t.get("dropouts", [])
    if not isinstance(raw_dropouts, list):
        raise r.fail("sensing.dropouts", "expected a list of [start_s, duration_s] pairs")
    for i, _ in enumerate(raw_dropouts):
        start, length = r.vector({f"dropouts[{i}]": raw_dropouts[i]}, f"dropouts[{i}]", "sensing.", 2)
        if start < 0 or length <= 0:
            raise r.fail(f"sensing.dropouts[{i}]", f"needs start >= 0 and duration > 0 s, got {raw_dropouts[i]!r}")
        dropouts.append((start, length))
    policy = r.string(sensing_t, "dropout_policy", "sensing.", "hold")
    if policy not in DROPOUT_POLICIES:
        raise r.fail("sensing.dropout_policy", f"unknown policy {policy!r}; valid: {', '.join(DROPOUT_POLICIES)}")
    sensing = SensingSpec(
        noise_std_m=r.number(sensing_t, "noise_std_m", "sensing.", 0.0, minimum=0.0, strict=False),
        rate_hz=r.number(sensing_t, "rate_hz", "sensing.", 0.0, minimum=0.0, strict=False),
        latency_s=r.number(sensing_t, "latency_s", "sensing.", 0.0, minimum=0.0, strict=False),
        dropouts_s=tuple(dropouts),
        dropout_policy=policy,
    )

    limits_t = r.table(data, "limits")
    r.check_keys(limits_t, LIMIT_KEYS, "limits.")
    limits = DriveLimits(**{k: r.number(limits_t, k, "limits.", minimum=0.0) for k in limits_t})

    fstc_t = r.table(data, "fstc")
    r.check_keys(fstc_t, FSTC_KEYS, "fstc.")
    fstc_kwargs = {k: r.number(fstc_t, k, "fstc.", minimum=0.0, strict=k != "derivative_filter_s") for k in fstc_t}
    fstc = FstcParams(**fstc_kwargs)
    pid_t = r.table(data, "pid")
    r.check_keys(pid_t, PID_KEYS, "pid.")
    pid_tc = r.number(pid_t, "closed_loop_time_constant_s", "pid.", 0.25, minimum=0.0)

    packages = []
    seen_names: set[str] = set()
    for i, entry in enumerate(r.tables(data, "packages")):
        prefix = f"packages[{i}]."
        r.check_keys(entry, PACKAGE_KEYS, prefix)
        body = _box(r, entry, prefix, "start", f"P{i + 1}")
        controller = r.string(entry, "controller", prefix, "fstc")
        if controller not in TRACKING_KINDS:
            raise r.fail(prefix + "controller", f"unknown controller {controller!r}; valid: {', '.join(TRACKING_KINDS)}")
        trajectory = None
        if "trajectory" in entry:
            spec = entry["trajectory"]
            if isinstance(spec, str):
                if spec not in NAMED_CURVES:
                    raise r.fail(prefix + "trajectory", f"unknown curve {spec!r}; valid: {', '.join(NAMED_CURVES)} or a list of [x, y] points")
                points = NAMED_CURVES[spec]
            elif isinstance(spec, list) and len(spec) >= 2 and all(isinstance(p, list) and len(p) == 2 for p in spec):
                points = []
                for j, p in enumerate(spec):
                    for v in p:
                        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(float(v)):
                            raise r.fail(f"{prefix}trajectory[{j}]", f"expected finite numbers, got {p!r}")
                    points.append((float(p[0]), float(p[1])))
                points = tuple(points)
            else:
                raise r.fail(prefix + "trajectory", f"expected a curve name or a list of [x, y] points, got {spec!r}")
            traj_duration = r.number(entry, "trajectory_duration_s", prefix, duration, minimum=0.0)
            trajectory = BezierTrajectory(points, traj_duration)
            path_pts = trajectory.polyline(200)
            off = ~floor.contains_xy(path_pts)
            if np.any(off):
                x, y = path_pts[np.argmax(off)]
                raise r.fail(prefix + "trajectory", f"leaves the floor ({floor.width_m:g} x {floor.height_m:g} m) at ({x:.2f}, {y:.2f})")
        elif controller != "none":
            raise r.fail(prefix + "trajectory", f"required for a {controller} package")
        if body.name in seen_names:
            raise r.fail(prefix + "name", f"duplicate name {body.name!r}")
        seen_names.add(body.name)
        packages.append(PackageSpec(body, controller, trajectory, r.boolean(entry, "fica", prefix, True), r.boolean(entry, "feedforward", prefix, False)))
    feed = _parse_feed(r, r.table(data, "feed"), floor) if "feed" in data else None
    if not packages and feed is None:
        raise r.fail("packages", "a scenario needs at least one [[packages]] entry (or a [feed])")

    obstacles = []
    for i, entry in enumerate(r.tables(data, "obstacles")):
        prefix = f"obstacles[{i}]."
        r.check_keys(entry, OBSTACLE_KEYS, prefix)
        obstacle = _box(r, entry, prefix, "pose", f"O{i + 1}")
        if obstacle.name in seen_names:
            raise r.fail(prefix + "name", f"duplicate name {obstacle.name!r}")
        seen_names.add(obstacle.name)
        obstacles.append(obstacle)

    bodies = [(f"packages[{i}]", p.body, "start") for i, p in enumerate(packages) if not p.fed] + [(f"obstacles[{i}]", o, "pose") for i, o in enumerate(obstacles)]
    for label, body, key in bodies:
        x, y, _ = body.start_xyyaw
        if not floor.contains_xy(np.array([x, y])):
            raise r.fail(f"{label}.{key}", f"centre ({x:g}, {y:g}) is off the {floor.width_m:g} x {floor.height_m:g} m floor")
        if body.length_m > max(floor.width_m, floor.height_m):
            raise r.fail(f"{label}.size_m", f"box {body.length_m:g} m long is larger than the floor")
    corners = [rectangle_corners(np.array([b.start_xyyaw]), b.size_xy) for _, b, _ in bodies]
    for i in range(len(bodies)):
        for j in range(i + 1, len(bodies)):
            if rectangles_overlap(corners[i], corners[j])[0]:
                raise r.fail(f"{bodies[j][0]}.{bodies[j][2]}", f"footprint overlaps {bodies[i][1].name!r} at the start")

    if feed is not None:
        for k in range(feed.pool):
            slot_name = f"F{k + 1}"
            if slot_name in seen_names:
                raise r.fail("feed.pool", f"feed slot name {slot_name!r} is already a package or obstacle name")
            body = BoxBody(slot_name, feed.size_m[0], feed.size_m[1], feed.size_m[2], feed.mass_kg, parking_pose(len(packages)))
            packages.append(PackageSpec(body, "none", None, True, False, fed=True))

    faults_t = r.table(data, "faults")
    r.check_keys(faults_t, FAULT_KEYS, "faults.")
    wheel_lists = {}
    for key in ("dead_wheels", "seized_wheels"):
        value = faults_t.get(key, [])
        if not isinstance(value, list) or not all(isinstance(v, int) and not isinstance(v, bool) for v in value):
            raise r.fail(f"faults.{key}", f"expected a list of wheel indices, got {value!r}")
        bad = [v for v in value if not 0 <= v < floor.n_wheels]
        if bad:
            raise r.fail(f"faults.{key}", f"wheel index {bad[0]} is outside 0..{floor.n_wheels - 1} of this floor")
        wheel_lists[key] = tuple(value)
    along = faults_t.get("dead_wheel_per_module_along", [])
    if not isinstance(along, list) or not all(isinstance(v, str) for v in along):
        raise r.fail("faults.dead_wheel_per_module_along", f"expected a list of package names, got {along!r}")
    for pname in along:
        match = [p for p in packages if p.body.name == pname]
        if not match or match[0].trajectory is None:
            raise r.fail("faults.dead_wheel_per_module_along", f"{pname!r} is not a package with a trajectory")
    faults = FaultSpec(wheel_lists["dead_wheels"], wheel_lists["seized_wheels"], tuple(along))

    expect = r.table(data, "expect")
    validate_expect(expect, {p.body.name for p in packages}, r.fail)
    return Scenario(
        path=path,
        name=name,
        description=description,
        duration_s=duration,
        seed=seed,
        parameter_set=pset,
        control_period_s=control_period,
        physics_step_s=physics_step,
        ideal_step_s=ideal_step,
        convergence_tolerance_m=tolerance,
        settle_time_s=settle,
        floor=floor,
        sensing=sensing,
        packages=tuple(packages),
        obstacles=tuple(obstacles),
        fstc=fstc,
        pid_closed_loop_time_constant_s=pid_tc,
        faults=faults,
        limits=limits,
        feed=feed,
        expect=expect,
    )


def _parse_feed(r: _Reader, t: dict, floor: Floor) -> FeedSpec:
    r.check_keys(t, FEED_KEYS, "feed.")
    pool = t.get("pool")
    if isinstance(pool, bool) or not isinstance(pool, int) or pool < 1:
        raise r.fail("feed.pool", f"expected an integer >= 1, got {pool!r}")
    raw_lanes = t.get("lanes")
    if not isinstance(raw_lanes, list) or not raw_lanes:
        raise r.fail("feed.lanes", "expected a list of [[x0, y0], [x1, y1]] entry-exit pairs")
    lanes = []
    for i, lane in enumerate(raw_lanes):
        if not isinstance(lane, list) or len(lane) != 2:
            raise r.fail(f"feed.lanes[{i}]", f"expected [[x0, y0], [x1, y1]], got {lane!r}")
        a = r.vector({"entry": lane[0]}, "entry", f"feed.lanes[{i}].", 2)
        b = r.vector({"exit": lane[1]}, "exit", f"feed.lanes[{i}].", 2)
        if not (floor.contains_xy(np.array(a)) and floor.contains_xy(np.array(b))):
            raise r.fail(f"feed.lanes[{i}]", f"entry {a} or exit {b} is off the {floor.width_m:g} x {floor.height_m:g} m floor")
        if a == b:
            raise r.fail(f"feed.lanes[{i}]", "entry and exit are the same point")
        lanes.append((tuple(a), tuple(b)))
    size = r.vector(t, "size_m", "feed.", 3, [0.8, 0.4, 0.2])
    if min(size) <= 0 or size[1] > size[0]:
        raise r.fail("feed.size_m", f"expected positive length >= width, got {size}")
    controller = r.string(t, "controller", "feed.", "fstc")
    if controller not in ("fstc", "pid"):
        raise r.fail("feed.controller", f"expected fstc or pid, got {controller!r}")
    spec = FeedSpec(
        pool=pool,
        interval_s=r.number(t, "interval_s", "feed.", minimum=0.0),
        lanes=tuple(lanes),
        speed_m_per_s=r.number(t, "speed_m_per_s", "feed.", minimum=0.0),
        size_m=(size[0], size[1], size[2]),
        mass_kg=r.number(t, "mass_kg", "feed.", 2.0, minimum=0.0),
        exit_grace_s=r.number(t, "exit_grace_s", "feed.", 5.0, minimum=0.0, strict=False),
        entry_clearance_m=r.number(t, "entry_clearance_m", "feed.", 1.2, minimum=0.0, strict=False),
        exit_tolerance_m=r.number(t, "exit_tolerance_m", "feed.", 0.3, minimum=0.0),
        controller=controller,
    )
    return spec
