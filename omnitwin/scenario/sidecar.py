"""Generated bounds live beside their scenario: ``fstc_case1.expect.toml`` next to
``fstc_case1.toml``, so that the scenario file reads as a scenario.

A sidecar holds only ``[expect...]`` tables, in the same layout as a scenario's own [expect]
(omnitwin/scenario/expect.py). The loader merges it into the scenario's expectations; a bound set
in both files is an error (which one would hold?). ``suggest-expect --replace`` and
scripts/regenerate_expectations.sh write the sidecar; hand-written bounds may stay in the scenario.
"""

from __future__ import annotations

from pathlib import Path

from omnitwin.scenario.schema import ScenarioError

SUFFIX = ".expect.toml"


def sidecar_path(path: Path) -> Path:
    """Where the generated bounds of the scenario at `path` live."""
    return path.with_name(path.name.removesuffix(".toml") + SUFFIX)


def is_scenario_file(path: Path) -> bool:
    """A scenario file (not a sidecar of bounds)."""
    return path.suffix == ".toml" and not path.name.endswith(SUFFIX)


def scenario_files(directory: Path, recursive: bool = True) -> list[Path]:
    """Every scenario file under `directory`, sorted (sidecars left out)."""
    found = directory.rglob("*.toml") if recursive else directory.glob("*.toml")
    return sorted(p for p in found if is_scenario_file(p))


def read_sidecar(path: Path, data: dict) -> dict:
    """The [expect] tables of the sidecar at `path` (its TOML data read by the caller, with the
    scenario loader's checks: omnitwin.scenario.load.read_toml)."""
    for key in data:
        if key != "expect":
            raise ScenarioError(path, key, "a sidecar of bounds holds only [expect...] tables")
    expect = data.get("expect", {})
    if not isinstance(expect, dict):
        raise ScenarioError(path, "expect", "expected a table")
    return expect


def merge_expect(own: dict, side: dict, side_path: Path, prefix: str = "expect") -> dict:
    """The scenario's own [expect] with the sidecar's; a key set in both is an error."""
    out = dict(own)
    for key, value in side.items():
        if key not in out:
            out[key] = value
        elif isinstance(out[key], dict) and isinstance(value, dict) and not set(value) <= {"min", "max"}:
            out[key] = merge_expect(out[key], value, side_path, f"{prefix}.{key}")
        else:
            raise ScenarioError(side_path, f"{prefix}.{key}", "also set in the scenario file: set each bound in one file")
    return out
