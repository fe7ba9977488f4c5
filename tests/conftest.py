import shutil
import sys
from pathlib import Path

import pytest

import omnitwin  # noqa: F401  (first: it picks MuJoCo's headless EGL backend before any test imports mujoco)
from omnitwin.scenario.sidecar import scenario_files

ROOT = Path(__file__).resolve().parents[1]
PAPER_SCENARIOS = scenario_files(ROOT / "scenarios" / "paper", recursive=False)


@pytest.fixture(autouse=True)
def _isolated_cache(tmp_path_factory, monkeypatch):
    # compiled-model cache per test session, never the user's own
    monkeypatch.setenv("OMNITWIN_CACHE_DIR", str(tmp_path_factory.getbasetemp() / "model-cache"))


def rerun_cli() -> str:
    """The `rerun` executable installed with rerun-sdk (a declared dependency: missing is a failure)."""
    beside = Path(sys.executable).with_name("rerun")
    found = str(beside) if beside.exists() else shutil.which("rerun")
    if found is None:
        pytest.fail("the rerun CLI (installed with rerun-sdk) is missing")
    return found
