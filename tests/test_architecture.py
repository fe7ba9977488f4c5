"""The code's shape as a check: small modules and functions (the layer contracts are lint-imports')."""

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SOURCES = sorted([*ROOT.glob("omnitwin/**/*.py"), *ROOT.glob("controllers/**/*.py")])
MAX_MODULE_LINES = 500
MAX_FUNCTION_LINES = 80


@pytest.mark.parametrize("path", SOURCES, ids=lambda p: str(p.relative_to(ROOT)))
def test_modules_and_functions_stay_small(path):
    text = path.read_text()
    assert len(text.splitlines()) <= MAX_MODULE_LINES, f"{path.name}: split it by concept"
    for node in ast.walk(ast.parse(text)):
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
            assert node.end_lineno - node.lineno + 1 <= MAX_FUNCTION_LINES, f"{path.name}:{node.lineno} {node.name}"


def test_no_class_exists_in_a_single_and_a_batch_version():
    """Issue 21: one ideal plant, one controller per law, one log, one loop, each with a member axis.
    A class named Batch* (or *Batch, a single-run copy's batched twin) must not come back."""
    twins = []
    for path in SOURCES:
        for line in path.read_text().splitlines():
            name = line.split("class ", 1)[1].split("(", 1)[0].split(":", 1)[0] if line.startswith("class ") else ""
            if name.startswith(("Batch", "_Batch")) or (name.endswith("Batch") and name != "SpecBatch"):  # SpecBatch: a unit of work
                twins.append(f"{path.relative_to(ROOT)}: {name}")
    assert twins == []
