"""Sweep files (TOML): loading, validation and the full-factorial expansion into run specs.

::

    [sweep]
    scenarios = ["scenarios/paper/two_packages_noise.toml"]  # paths or globs, relative to the current folder
    engines = ["ideal", "mujoco"]
    parameter_sets = ["physical"]      # optional; default: each scenario's own
    seeds = [0, 1, 2, 3]               # or seeds = { first = 0, count = 100 }
    members = 1                        # ensemble members per seed (omnitwin/scenario/members.py)
    duration_s = 20.0                  # optional override of every scenario's duration_s

    [sweep.vary]                       # dotted scenario keys; every combination is run
    "sensing.noise_std_m" = [0.0, 0.1, 0.316]
    "packages.*.mass_kg" = [2.0, 5.0]
    "controller" = ["fstc", "pose"]    # not a scenario key: every tracked package (and a feed) switched

Validated as a scenario is: every error is a ScenarioError naming the sweep file, the key and the
reason (the CLI prints one line and exits 2). The file is read with the scenario loader's checks
(a regular file, its size, UTF-8, nesting depth); integers are in range, seeds included (the last
seed of a range too); a glob matches regular files only and walks a bounded tree (no symlinked
folder, no /proc, /sys or /dev, at most MAX_GLOB_ENTRIES entries). Each varied value is checked
against every scenario and engine by loading the scenario with it, before any run starts.
"""

from __future__ import annotations

import fnmatch
import glob
import itertools
import os
import stat
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from omnitwin.model.params import PARAMETER_SETS
from omnitwin.scenario.fields import REQUIRED, Field, check_keys, reject_huge_integers, show, validate
from omnitwin.scenario.load import ENGINES, ScenarioError, load_scenario, read_toml
from omnitwin.scenario.overrides import load_with_overrides
from omnitwin.sim.executor import RunSpec

MAX_RUNS = 1_000_000
MAX_VALUES = 10_000  # per varied key, and seeds
MAX_SEED = 2**63 - 1
MAX_GLOB_ENTRIES = 20_000  # files and folders a glob may visit
PSEUDO_FILE_SYSTEMS = ("/proc", "/sys", "/dev")
RESERVED = {"seed": "sweep.seeds", "parameter_set": "sweep.parameter_sets"}

SWEEP = {
    "scenarios": Field("strings", "scenario paths or globs", length=1000),
    "engines": Field("strings", "engines", ["ideal"], length=len(ENGINES)),
    "parameter_sets": Field("strings", "parameter sets (default: the scenario's own)", length=len(PARAMETER_SETS)),
    "seeds": Field("table", "seeds"),  # a list or {first, count}: checked by _seeds
    "members": Field("integer", "ensemble members per seed", 1, lo=1, hi=MAX_VALUES),
    "duration_s": Field("number", "simulated time of every run [s]", lo=0.0, hi=86400.0, lo_open=True),
    "vary": Field("table", "[sweep.vary]", {}),
}
SEED_RANGE = {
    "first": Field("integer", "first seed", 0, lo=0, hi=MAX_SEED),
    "count": Field("integer", "number of seeds", REQUIRED, lo=1, hi=MAX_VALUES),
}


@dataclass(frozen=True)
class Sweep:
    path: Path
    scenarios: tuple[str, ...]
    engines: tuple[str, ...]
    parameter_sets: tuple[str | None, ...]
    seeds: tuple[int, ...]
    members: int = 1
    duration_s: float | None = None
    vary: dict[str, tuple[Any, ...]] = field(default_factory=dict)

    def combinations(self) -> list[dict[str, Any]]:
        keys = list(self.vary)
        return [dict(zip(keys, values, strict=True)) for values in itertools.product(*(self.vary[k] for k in keys))]

    def specs(self, record: bool = False) -> list[RunSpec]:
        """Every run, in a fixed order: scenario, engine, parameter set, varied values, seed, member."""
        base = {} if self.duration_s is None else {"duration_s": self.duration_s}
        out = []
        for scenario, engine, pset, combo in itertools.product(self.scenarios, self.engines, self.parameter_sets, self.combinations()):
            for seed, member in itertools.product(self.seeds, range(self.members)):
                out.append(RunSpec(scenario, engine, pset, seed, member, {**base, **combo}, record))
        return out

    @property
    def n_runs(self) -> int:
        n = len(self.scenarios) * len(self.engines) * len(self.parameter_sets) * len(self.seeds) * self.members
        for values in self.vary.values():
            n *= len(values)
        return n


def load_sweep(path: str | Path) -> Sweep:
    """Load and validate a sweep file (ScenarioError on the first problem)."""
    path = Path(path)

    def fail(key: str, reason: str) -> ScenarioError:
        return ScenarioError(path, key, reason)

    data = read_toml(path, "sweep")
    reject_huge_integers(data, "", fail)
    top = validate(data, {"sweep": Field("table", "[sweep]", REQUIRED)}, "", fail)
    raw = dict(top["sweep"])
    check_keys(raw, SWEEP, "sweep.", fail)
    raw_seeds = raw.pop("seeds", None)
    values = validate(raw, {k: f for k, f in SWEEP.items() if k != "seeds"}, "sweep.", fail)
    if "scenarios" not in values or not values["scenarios"]:
        raise fail("sweep.scenarios", "required: a list of scenario paths or globs")
    for i, engine in enumerate(values["engines"]):
        if engine not in ENGINES:
            raise fail(f"sweep.engines[{i}]", f"unknown engine {show(engine)}; valid: {', '.join(ENGINES)}")
    psets = values.get("parameter_sets")
    for i, name in enumerate(psets or ()):
        if name not in PARAMETER_SETS:
            raise fail(f"sweep.parameter_sets[{i}]", f"unknown parameter set {show(name)}; valid: {', '.join(PARAMETER_SETS)}")
    sweep = Sweep(
        path=path,
        scenarios=_scenarios(values["scenarios"], fail),
        engines=_unique(values["engines"], "sweep.engines", fail),
        parameter_sets=_unique(psets, "sweep.parameter_sets", fail) if psets else (None,),
        seeds=_seeds(raw_seeds, fail),
        members=values["members"],
        duration_s=values.get("duration_s"),
        vary=_vary(values["vary"], values.get("duration_s"), fail),
    )
    if sweep.n_runs > MAX_RUNS:
        raise fail("sweep", f"{sweep.n_runs} runs; at most {MAX_RUNS}")
    check_runs(sweep)
    return sweep


def _unique(items: tuple, key: str, fail) -> tuple:
    if not items:
        raise fail(key, "must not be empty")
    if len(set(items)) != len(items):
        raise fail(key, f"duplicate entries in {show(list(items))}")
    return tuple(items)


def _matches(parts: list[str], names: list[str]) -> bool:
    """names (a path's components) match the glob's parts, as glob.glob(recursive=True) has it:
    ``**`` any number of folders, a hidden name only where the part starts with a dot."""
    if not parts:
        return not names
    if parts[0] == "**":
        return any(_matches(parts[1:], names[k:]) for k in range(len(names) + 1) if not any(n.startswith(".") for n in names[:k]))
    if not names or (names[0].startswith(".") and not parts[0].startswith(".")):
        return False
    return fnmatch.fnmatchcase(names[0], parts[0]) and _matches(parts[1:], names[1:])


def confined_glob(pattern: str, key: str, fail) -> list[str]:
    """The regular files a glob matches, sorted, named as glob.glob names them; the walk follows no
    symlinked folder, never enters /proc, /sys or /dev, and visits at most MAX_GLOB_ENTRIES entries."""
    parts = pattern.split("/")
    literal = next(k for k, part in enumerate(parts) if glob.has_magic(part))
    root = "/".join(parts[:literal]) or ("/" if pattern.startswith("/") else "")
    rest = parts[literal:]
    real = os.path.realpath(root or ".")
    if any(real == p or real.startswith(p + "/") for p in PSEUDO_FILE_SYSTEMS):
        raise fail(key, f"the glob {show(pattern)} reaches into {real}: only real files can be scenarios")
    max_depth = None if "**" in rest else len(rest)
    found, visited = [], 0
    for folder, dirs, files in os.walk(root or ".", followlinks=False):
        rel = os.path.relpath(folder, root or ".")
        names = [] if rel == "." else rel.split(os.sep)
        here = os.path.abspath(folder)  # the walk follows no symlink: a path's text says where it is
        dirs[:] = sorted(d for d in dirs if os.path.join(here, d) not in PSEUDO_FILE_SYSTEMS)
        if max_depth is not None and len(names) + 1 >= max_depth:
            dirs.clear()
        visited += len(dirs) + len(files)
        if visited > MAX_GLOB_ENTRIES:
            raise fail(key, f"the glob {show(pattern)} visits more than {MAX_GLOB_ENTRIES:,} files and folders; give a narrower one")
        for name in files:
            full = os.path.join(folder, name)
            if _matches(rest, [*names, name]) and _is_regular(full):
                found.append(os.path.join(root, *names, name) if root else os.path.join(*names, name))
    return sorted(found)


def _is_regular(path: str) -> bool:
    try:
        return stat.S_ISREG(os.stat(path).st_mode)
    except (OSError, ValueError):
        return False


def _scenarios(patterns: tuple[str, ...], fail) -> tuple[str, ...]:
    found: list[str] = []
    for i, pattern in enumerate(patterns):
        matches = confined_glob(pattern, f"sweep.scenarios[{i}]", fail) if glob.has_magic(pattern) else [pattern]
        if not matches:
            raise fail(f"sweep.scenarios[{i}]", f"the glob {show(pattern)} matches no file (paths are relative to the current folder)")
        for match in matches:
            if match not in found:
                found.append(match)
    return tuple(found)


def _seeds(raw: Any, fail) -> tuple[int, ...]:
    if raw is None:
        return (0,)
    if isinstance(raw, dict):
        rng = validate(raw, SEED_RANGE, "sweep.seeds.", fail)
        if rng["first"] + rng["count"] - 1 > MAX_SEED:
            raise fail("sweep.seeds.count", f"the last seed, first + count - 1 = {rng['first'] + rng['count'] - 1}, is beyond 2^63 - 1")
        return tuple(range(rng["first"], rng["first"] + rng["count"]))
    if not isinstance(raw, list) or not raw:
        raise fail("sweep.seeds", f"expected a list of integers or {{ first = 0, count = N }}, got {show(raw)}")
    seed = Field("integer", lo=0, hi=MAX_SEED)
    for i, s in enumerate(raw):

        def seed_fail(_k: str, reason: str, i: int = i) -> ScenarioError:
            return fail(f"sweep.seeds[{i}]", reason)

        validate({"s": s}, {"s": seed}, "", seed_fail)
    if len(raw) > MAX_VALUES:
        raise fail("sweep.seeds", f"at most {MAX_VALUES} seeds, got {len(raw)}")
    return _unique(tuple(raw), "sweep.seeds", fail)


def _vary(table: dict, duration_s: float | None, fail) -> dict[str, tuple[Any, ...]]:
    out = {}
    for key, values in table.items():
        label = f'sweep.vary."{key}"'
        if key in RESERVED:
            raise fail(label, f"use {RESERVED[key]} for this key")
        if key == "duration_s" and duration_s is not None:
            raise fail(label, "given twice: also sweep.duration_s")
        if not isinstance(values, list) or not values:
            raise fail(label, f"expected a non-empty list of values, got {show(values)}")
        if len(values) > MAX_VALUES:
            raise fail(label, f"at most {MAX_VALUES} values, got {len(values)}")
        out[key] = tuple(values)
    return out


def check_runs(sweep: Sweep) -> None:
    """Load every scenario for every engine, and with each varied value alone: a bad file, key or
    value fails here, naming the sweep file, before any run starts."""

    def fail(key: str, reason: str) -> ScenarioError:
        return ScenarioError(sweep.path, key, reason)

    base = {} if sweep.duration_s is None else {"duration_s": sweep.duration_s}
    for i, scenario in enumerate(sweep.scenarios):
        for engine in sweep.engines:
            try:
                load_scenario(scenario, engine)
                if base:
                    load_with_overrides(scenario, base, engine)
            except ScenarioError as exc:
                where = "sweep.duration_s" if base and exc.path == scenario and exc.key == "duration_s" else f"sweep.scenarios[{i}]"
                raise fail(where, f"{exc} (engine {engine})") from None
            for key, values in sweep.vary.items():
                for value in values:
                    try:
                        load_with_overrides(scenario, {**base, key: value}, engine)
                    except ScenarioError as exc:
                        raise fail(f'sweep.vary."{key}"', f"{show(value)} in {scenario} (engine {engine}): {exc.key}: {exc.reason}") from None
