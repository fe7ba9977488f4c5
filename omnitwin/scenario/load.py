"""Scenario files (TOML): loading and validation into the frozen dataclasses of schema.py.

The schema is declarative: keys.py lists every key as a :class:`~omnitwin.scenario.fields.Field`
(kind, range, default, unit) and one generic validator (fields.validate) checks a table against
it; this module only adds the checks that relate keys to each other (steps dividing the control
period, boxes on the floor and apart, wheel indices on this floor). Dataclasses with one generic
validator rather than pydantic: the `FILE: KEY: REASON` messages stay exactly ours, with no
translation layer over pydantic's error types, and no new dependency.

Every error is a :class:`ScenarioError` naming the file, the key and the reason, so the CLI can
print one line and exit 2.
"""

from __future__ import annotations

import stat
import tomllib
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np
from scipy.spatial import cKDTree

from controllers.fstc import FstcParams
from controllers.pose import YAW_MODES
from omnitwin.model.floor import Floor
from omnitwin.model.geometry import BoxBody, parking_pose, rectangle_corners, rectangles_overlap
from omnitwin.model.params import DriveLimits
from omnitwin.model.trajectory import DRAW_POINTS, NAMED_CURVES, BezierTrajectory
from omnitwin.scenario.camera import camera_values
from omnitwin.scenario.expect import validate_expect
from omnitwin.scenario.fields import Fail, check_name, number, reject_huge_integers, show, validate
from omnitwin.scenario.keys import (
    FAULTS,
    FEED,
    FEED_LANE_POINT,
    FLOOR,
    FSTC,
    LIMITS,
    MAX_PACKAGE_SPEED_M_S,
    MAX_PACKAGES,
    MAX_SUBSTEPS,
    OBSTACLE,
    PACKAGE,
    PID,
    SENSING,
    TOP,
    TWIN,
)
from omnitwin.scenario.limits import check_engine_limits, check_run_size
from omnitwin.scenario.schema import (  # noqa: F401  (re-exported: the loader's public types)
    DEFAULT_MASS_KG,
    DROPOUT_POLICIES,
    ENGINES,
    FaultSpec,
    FeedSpec,
    PackageSpec,
    Scenario,
    ScenarioError,
    SensingSpec,
    with_controller,
)
from omnitwin.scenario.sidecar import SUFFIX, merge_expect, read_sidecar, sidecar_path

MAX_FILE_BYTES = 16 * 2**20
MAX_DEPTH = 32  # tables and arrays inside one another; the deepest real key ([expect] bounds) is 6


def _read_text(path: Path, kind: str) -> str:
    def fail(reason: str) -> ScenarioError:
        return ScenarioError(path, "(file)", reason)

    try:
        st = path.stat()
        if stat.S_ISDIR(st.st_mode):
            raise fail(f"is a directory, not a {kind} file")
        if not stat.S_ISREG(st.st_mode):
            raise fail("not a regular file")
        if st.st_size > MAX_FILE_BYTES:
            raise fail(f"larger than {MAX_FILE_BYTES // 2**20} MB ({st.st_size} bytes)")
        return path.read_bytes().decode("utf-8")
    except ScenarioError:
        raise
    except FileNotFoundError:
        raise fail("no such file") from None
    except IsADirectoryError:
        raise fail(f"is a directory, not a {kind} file") from None
    except PermissionError:
        raise fail("not readable (permission denied)") from None
    except UnicodeDecodeError as exc:
        raise fail(f"not UTF-8 text ({exc.reason})") from None
    except OSError as exc:  # a symlink loop, a name too long, an I/O error
        raise fail(f"cannot be read ({exc.strerror or exc})") from None
    except ValueError as exc:  # a NUL in the path
        raise fail(f"not a usable path ({exc})") from None


def check_depth(data: dict, path: Path) -> None:
    """ScenarioError naming the key where tables and arrays nest more than MAX_DEPTH deep (checked
    without recursion, before any recursive validation sees the data)."""
    stack: list[tuple[Any, list[str]]] = [(data, [])]
    while stack:
        value, keys = stack.pop()
        if len(keys) > MAX_DEPTH:
            shown = ".".join(keys[:4]) + "..."
            raise ScenarioError(path, shown, f"tables or arrays nested more than {MAX_DEPTH} deep")
        if isinstance(value, dict):
            stack.extend((v, [*keys, str(k)]) for k, v in value.items())
        elif isinstance(value, list):
            stack.extend((v, [*keys, f"[{i}]"]) for i, v in enumerate(value))


def read_toml(path: str | Path, kind: str = "scenario") -> dict:
    """A TOML file's data, or ScenarioError (path, "(file)" or the deep key, reason): a regular file
    of at most MAX_FILE_BYTES, UTF-8, valid TOML, nested at most MAX_DEPTH deep. kind names the
    file in the messages (scenario, sweep)."""
    path = Path(path)
    text = _read_text(path, kind)
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioError(path, "(file)", f"not valid TOML: {exc}") from None
    except RecursionError:
        raise ScenarioError(path, "(file)", f"tables or arrays nested more than {MAX_DEPTH} deep") from None
    check_depth(data, path)
    return data


def load_scenario(path: str | Path, engine: str | None = None) -> Scenario:
    """Load and validate a scenario file; with engine, also that engine's own limits."""
    path = Path(path)
    if path.name.endswith(SUFFIX):
        raise ScenarioError(path, "(file)", f"a sidecar of bounds, not a scenario: load {path.name.removesuffix(SUFFIX)}.toml")
    scenario = parse_scenario(read_toml(path), path)
    if (side := sidecar_path(path)).exists():
        scenario = _with_sidecar(scenario, side)
    if engine is not None:
        check_engine_limits(scenario, engine)
    return scenario


def _with_sidecar(scenario: Scenario, side: Path) -> Scenario:
    """The scenario with the sidecar's bounds merged in (validated on their own, so that an error
    names the sidecar)."""
    expect = read_sidecar(side, read_toml(side, "sidecar"))
    validate_expect(expect, {p.body.name for p in scenario.packages}, lambda key, reason: ScenarioError(side, key, reason))
    return replace(scenario, expect=merge_expect(scenario.expect, expect, side))


def parse_scenario(data: dict, path: Path) -> Scenario:
    def fail(key: str, reason: str) -> ScenarioError:
        return ScenarioError(path, key, reason)

    reject_huge_integers(data, "", fail)
    top = validate(data, TOP, "", fail)
    name = check_name(top.get("name", path.stem), "name" if "name" in top else "name (the file name)", fail)
    timing = _timing(top, fail)
    floor = Floor(**validate(top["floor"], FLOOR, "floor.", fail))
    sensing = _sensing(top["sensing"], floor, timing["control_period_s"], fail)
    limits = DriveLimits(**validate(top["limits"], LIMITS, "limits.", fail))
    twin_contact = validate(top["twin"], TWIN, "twin.", fail)["contact"]
    fstc = FstcParams(**validate(top["fstc"], FSTC, "fstc.", fail))
    pid = validate(top["pid"], PID, "pid.", fail)

    packages = [_package(entry, i, floor, top["duration_s"], fail) for i, entry in enumerate(top["packages"])]
    feed = _feed(top["feed"], floor, len(packages), fail) if "feed" in top else None
    if not packages and feed is None:
        raise fail("packages", "a scenario needs at least one [[packages]] entry (or a [feed])")
    obstacles = [
        _box(validate(entry, OBSTACLE, f"obstacles[{i}].", fail), f"obstacles[{i}].", "pose", f"O{i + 1}", fail) for i, entry in enumerate(top["obstacles"])
    ]
    labelled = [(f"packages[{i}]", p.body, "start") for i, p in enumerate(packages)] + [(f"obstacles[{i}]", o, "pose") for i, o in enumerate(obstacles)]
    _check_names(labelled, fail)
    _check_placement(floor, labelled, fail)
    if feed is not None:
        packages += _feed_slots(feed, {b.name for _, b, _ in labelled}, len(packages), fail)
    check_pose_alone(packages, feed, fail)
    faults = _faults(top["faults"], floor, packages, fail)
    validate_expect(top["expect"], {p.body.name for p in packages}, fail)
    scenario = Scenario(
        path=path,
        name=name,
        description=top["description"],
        seed=top["seed"],
        parameter_set=top["parameter_set"],
        convergence_tolerance_m=top["convergence_tolerance_m"],
        settle_time_s=top["settle_time_s"],
        floor=floor,
        sensing=sensing,
        packages=tuple(packages),
        obstacles=tuple(obstacles),
        fstc=fstc,
        pid_closed_loop_time_constant_s=pid["closed_loop_time_constant_s"],
        faults=faults,
        limits=limits,
        twin_contact=twin_contact,
        feed=feed,
        expect=top["expect"],
        duration_s=timing["duration_s"],
        control_period_s=timing["control_period_s"],
        physics_step_s=timing["physics_step_s"],
        ideal_step_s=timing["ideal_step_s"],
    )
    check_run_size(scenario)
    return scenario


def _timing(top: dict, fail: Fail) -> dict[str, float]:
    duration, period = top["duration_s"], top["control_period_s"]
    steps = {"physics_step_s": top["physics_step_s"], "ideal_step_s": top.get("ideal_step_s", period)}
    for key, step in steps.items():
        ratio = period / step
        if step > period or abs(ratio - round(ratio)) > 1e-9:
            raise fail(key, f"must divide control_period_s ({period:g} s) a whole number of times, got {step:g}")
        if round(ratio) > MAX_SUBSTEPS:
            raise fail(key, f"{round(ratio)} steps per control period; at most {MAX_SUBSTEPS}")
    if period > duration:
        raise fail("control_period_s", f"longer than duration_s ({duration:g} s)")
    return {"duration_s": duration, "control_period_s": period, **steps}


def _sensing(table: dict, floor: Floor, control_period_s: float, fail: Fail) -> SensingSpec:
    values = camera_values(validate(table, SENSING, "sensing.", fail), table, floor, control_period_s, fail)
    dropouts = values.pop("dropouts", ())
    for i, (start, length) in enumerate(dropouts):
        if start < 0 or length <= 0:
            raise fail(f"sensing.dropouts[{i}]", f"needs start >= 0 and duration > 0 s, got {[start, length]}")
    return SensingSpec(dropouts_s=dropouts, **values)


def _box(values: dict, prefix: str, pose_key: str, default_name: str, fail: Fail) -> BoxBody:
    name = check_name(values.get("name", default_name), prefix + "name", fail)
    length, width, height = values["size_m"]
    if width > length:
        raise fail(prefix + "size_m", "give length before width (length >= width)")
    return BoxBody(name, length, width, height, values.get("mass_kg", DEFAULT_MASS_KG), values[pose_key])


def _package(entry: dict, i: int, floor: Floor, duration_s: float, fail: Fail) -> PackageSpec:
    prefix = f"packages[{i}]."
    yaw = entry.get("yaw", "hold")
    if isinstance(yaw, str):  # a yaw mode; an angle is a number key of PACKAGE
        if yaw not in YAW_MODES:
            raise fail(prefix + "yaw", f"unknown yaw mode {show(yaw)}; valid: {', '.join(YAW_MODES)} or an angle in rad")
        entry = {k: v for k, v in entry.items() if k != "yaw"}
    values = validate(entry, PACKAGE, prefix, fail)
    body = _box(values, prefix, "start", f"P{i + 1}", fail)
    controller = values["controller"]
    trajectory = None
    if "trajectory" in values:
        trajectory = _trajectory(values, prefix, floor, duration_s, fail)
    elif controller != "none":
        raise fail(prefix + "trajectory", f"required for a {controller} package")
    return PackageSpec(body, controller, trajectory, values["fica"], values["feedforward"], yaw=values.get("yaw", yaw))


def _trajectory(values: dict, prefix: str, floor: Floor, duration_s: float, fail: Fail) -> BezierTrajectory:
    spec = values["trajectory"]
    points = NAMED_CURVES[spec] if isinstance(spec, str) else spec
    duration = values.get("trajectory_duration_s", duration_s)
    trajectory = BezierTrajectory(points, duration)
    path_pts = trajectory.polyline(DRAW_POINTS)
    off = ~floor.contains_xy(path_pts)
    if np.any(off):
        x, y = path_pts[np.argmax(off)]
        raise fail(prefix + "trajectory", f"leaves the floor ({floor.width_m:g} x {floor.height_m:g} m) at ({x:.2f}, {y:.2f})")
    length = float(np.sum(np.linalg.norm(np.diff(path_pts, axis=0), axis=1)))
    if length / duration > MAX_PACKAGE_SPEED_M_S:
        key = "trajectory_duration_s" if "trajectory_duration_s" in values else "trajectory"
        raise fail(prefix + key, f"{length:.3g} m in {duration:g} s is {length / duration:.3g} m/s; at most {MAX_PACKAGE_SPEED_M_S:g} m/s")
    return trajectory


def _check_names(labelled: list[tuple[str, BoxBody, str]], fail: Fail) -> None:
    seen: set[str] = set()
    for label, body, _ in labelled:
        if body.name in seen:
            raise fail(f"{label}.name", f"duplicate name {body.name!r}")
        seen.add(body.name)


def _check_placement(floor: Floor, labelled: list[tuple[str, BoxBody, str]], fail: Fail) -> None:
    """Every box on the floor and no two footprints overlapping at the start. Candidate pairs come
    from a k-d tree on the centres (bounding circles), so 1,000 boxes take milliseconds."""
    if not labelled:
        return
    poses = np.array([b.start_xyyaw for _, b, _ in labelled])
    on = floor.contains_xy(poses[:, :2])
    for (label, body, key), ok in zip(labelled, on, strict=True):
        x, y, _ = body.start_xyyaw
        if not ok:
            raise fail(f"{label}.{key}", f"centre ({x:g}, {y:g}) is off the {floor.width_m:g} x {floor.height_m:g} m floor")
        if body.length_m > max(floor.width_m, floor.height_m):
            raise fail(f"{label}.size_m", f"box {body.length_m:g} m long is larger than the floor")
    radius = np.array([0.5 * np.hypot(b.length_m, b.width_m) for _, b, _ in labelled])
    pairs = cKDTree(poses[:, :2]).query_pairs(2.0 * radius.max(), output_type="ndarray")
    if not len(pairs):
        return
    i, j = np.sort(pairs, axis=1).T
    near = np.hypot(*(poses[i, :2] - poses[j, :2]).T) < radius[i] + radius[j]
    i, j = i[near], j[near]
    corners = np.concatenate([rectangle_corners(poses[k : k + 1], b.size_xy) for k, (_, b, _) in enumerate(labelled)])
    hit = rectangles_overlap(corners[i], corners[j]) if len(i) else np.zeros(0, bool)
    if np.any(hit):
        first = np.lexsort((i[hit], j[hit]))[0]  # the earliest box that overlaps an earlier one
        a, b = i[hit][first], j[hit][first]
        raise fail(f"{labelled[b][0]}.{labelled[b][2]}", f"footprint overlaps {labelled[a][1].name!r} at the start")


def _lane(lane: Any, i: int, floor: Floor, fail: Fail) -> tuple[tuple[float, float], tuple[float, float]]:
    key = f"feed.lanes[{i}]"
    if not isinstance(lane, list) or len(lane) != 2:
        raise fail(key, f"expected [[x0, y0], [x1, y1]], got {show(lane)}")
    a = tuple(number(v, FEED_LANE_POINT, f"{key}.entry", fail) for v in _pair(lane[0], f"{key}.entry", fail))
    b = tuple(number(v, FEED_LANE_POINT, f"{key}.exit", fail) for v in _pair(lane[1], f"{key}.exit", fail))
    if not (floor.contains_xy(np.array(a)) and floor.contains_xy(np.array(b))):
        raise fail(key, f"entry {list(a)} or exit {list(b)} is off the {floor.width_m:g} x {floor.height_m:g} m floor")
    if a == b:
        raise fail(key, "entry and exit are the same point")
    return (a[0], a[1]), (b[0], b[1])  # each has two numbers (_pair)


def _pair(value: Any, key: str, fail: Fail) -> list:
    if not isinstance(value, list) or len(value) != 2:
        raise fail(key, f"expected a list of 2 numbers, got {show(value)}")
    return value


def _feed(table: dict, floor: Floor, n_packages: int, fail: Fail) -> FeedSpec:
    if not isinstance(table, dict):
        raise fail("feed", f"expected a table, got {type(table).__name__}")
    raw_lanes = table.get("lanes")
    if "lanes" in table and (not isinstance(raw_lanes, list) or not raw_lanes):
        raise fail("feed.lanes", "expected a list of [[x0, y0], [x1, y1]] entry-exit pairs")
    values = validate({k: v for k, v in table.items() if k != "lanes"}, {k: f for k, f in FEED.items() if k != "lanes"}, "feed.", fail)
    if raw_lanes is None:
        raise fail("feed.lanes", "required key is missing")
    if len(raw_lanes) > FEED["lanes"].length:
        raise fail("feed.lanes", f"at most {FEED['lanes'].length} lanes, got {len(raw_lanes)}")
    if n_packages + values["pool"] > MAX_PACKAGES:
        raise fail("feed.pool", f"packages + pool must be <= {MAX_PACKAGES}, got {n_packages} + {values['pool']}")
    size = values.get("size_m")
    if size is not None and size[1] > size[0]:
        raise fail("feed.size_m", f"expected positive length >= width, got {list(size)}")
    if size is not None and size[0] > max(floor.width_m, floor.height_m):
        raise fail("feed.size_m", f"box {size[0]:g} m long is larger than the floor")
    lanes = tuple(_lane(lane, i, floor, fail) for i, lane in enumerate(raw_lanes))
    return FeedSpec(lanes=lanes, **values)


def check_pose_alone(packages: list[PackageSpec], feed: FeedSpec | None, fail: Fail) -> None:
    """One pose controller runs the whole floor: it cannot share it with fstc or pid packages."""
    kinds = [(f"packages[{i}].controller", p.controller) for i, p in enumerate(packages) if not p.fed and p.controller != "none"]
    if feed is not None:
        kinds.append(("feed.controller", feed.controller))
    if any(k == "pose" for _, k in kinds):
        other = next(((key, k) for key, k in kinds if k != "pose"), None)
        if other is not None:
            raise fail(other[0], f"{other[1]!r} on a floor with pose packages: one pose controller runs every tracked package, so all must be 'pose'")


def _feed_slots(feed: FeedSpec, names: set[str], first: int, fail: Fail) -> list[PackageSpec]:
    slots = []
    for k in range(feed.pool):
        slot_name = f"F{k + 1}"
        if slot_name in names:
            raise fail("feed.pool", f"feed slot name {slot_name!r} is already a package or obstacle name")
        body = BoxBody(slot_name, *feed.size_m, feed.mass_kg, parking_pose(first + k))
        slots.append(PackageSpec(body, "none", None, True, False, fed=True))
    return slots


def _faults(table: dict, floor: Floor, packages: list[PackageSpec], fail: Fail) -> FaultSpec:
    values = validate(table, FAULTS, "faults.", fail)
    for key in ("dead_wheels", "seized_wheels"):
        bad = [v for v in values.get(key, ()) if not 0 <= v < floor.n_wheels]
        if bad:
            raise fail(f"faults.{key}", f"wheel index {show(bad[0])} is outside 0..{floor.n_wheels - 1} of this floor")
    tracked = {p.body.name for p in packages if p.trajectory is not None}
    for pname in values.get("dead_wheel_per_module_along", ()):
        if pname not in tracked:
            raise fail("faults.dead_wheel_per_module_along", f"{show(pname)} is not a package with a trajectory")
    return FaultSpec(**values)
