from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PAPER_SCENARIOS = sorted((ROOT / "scenarios" / "paper").glob("*.toml"))


@pytest.fixture(autouse=True)
def _isolated_cache(tmp_path_factory, monkeypatch):
    # compiled-model cache per test session, never the user's own
    monkeypatch.setenv("OMNITWIN_CACHE_DIR", str(tmp_path_factory.getbasetemp() / "model-cache"))
