"""The CI gate itself: the allocation metrics mean what they say, and the mutation suite's edits
still apply to the tree (a mutant whose text has gone would silently test nothing)."""

import importlib.util
import sys

import numpy as np
import pytest

from omnitwin.model.floor import Floor
from omnitwin.sim.metrics import contested_wheel_agreement, wheel_agreement

from .conftest import ROOT

SIZE = np.array([[0.8, 0.4], [0.8, 0.4]])


def _poses(steps: int, y2: float) -> np.ndarray:
    t = np.linspace(0.0, 1.0, steps)
    p1 = np.stack([1.0 + t, np.full(steps, 1.0), np.zeros(steps)], axis=1)
    p2 = np.stack([1.0 + t, np.full(steps, y2), np.zeros(steps)], axis=1)
    return np.stack([p1, p2], axis=1)  # (T, 2, 3)


def _driven(floor: Floor, poses: np.ndarray, slots: int = 64) -> np.ndarray:
    """The wheels a controller with exact sensing drives: the nearer-centre owner of each measured set."""
    ids = np.full((len(poses), poses.shape[1], slots), -1, dtype=np.int32)
    for k, pose in enumerate(poses):
        sets = floor.wheels_under(pose, SIZE)
        owner = floor.wheel_owners(sets, pose[:, :2])
        for i in range(poses.shape[1]):
            owned = np.flatnonzero(owner == i)
            ids[k, i, : len(owned)] = owned
    return ids


def test_wheel_agreement_is_one_for_exact_allocation_and_falls_with_each_error():
    floor = Floor(4.0, 3.0)
    true = _poses(20, 1.6)
    exact = _driven(floor, true)
    assert wheel_agreement(floor, true, SIZE, exact) == [1.0, 1.0]
    late = _driven(floor, np.concatenate([true[:1], true[:-1]]))  # ownership from the previous step's poses
    lagged = wheel_agreement(floor, true, SIZE, late)
    assert all(0.5 < a < 1.0 for a in lagged)
    half = exact.copy()
    half[:, 0, 1::2] = -1  # package 0 drives every other one of its wheels
    a0, a1 = wheel_agreement(floor, true, SIZE, half)
    assert a0 == pytest.approx(0.5, abs=0.05) and a1 == 1.0
    assert wheel_agreement(floor, true[:, :1] + [100.0, 0, 0], SIZE[:1], np.full((20, 1, 4), -1)) == [None]  # off the floor: nothing


def test_contested_wheel_agreement_scores_the_ownership_rule_only():
    floor = Floor(4.0, 3.0)
    true = _poses(40, 1.44)  # 4 cm apart: no wheel under both true footprints
    measured = true.copy()
    measured[:, 1, 1] -= 0.16  # package 1 measured 16 cm towards package 0: their measured footprints overlap by 12 cm
    assert contested_wheel_agreement(floor, true, true, SIZE, _driven(floor, true)) is None  # exact sensing: nothing contested
    nearer = contested_wheel_agreement(floor, true, measured, SIZE, _driven(floor, measured))
    ids = _driven(floor, measured)
    swapped = ids.copy()
    contested = [np.intersect1d(*floor.wheels_under(m, SIZE)) for m in measured]
    for k, wheels in enumerate(contested):  # hand every contested wheel to the other package
        for i in (0, 1):
            row = ids[k, 1 - i]
            take = np.intersect1d(row[row >= 0], wheels)
            mine = [w for w in ids[k, i] if w >= 0 and w not in wheels] + list(take)
            swapped[k, i] = -1
            swapped[k, i, : len(mine)] = mine
    farther = contested_wheel_agreement(floor, true, measured, SIZE, swapped)
    assert nearer is not None and farther is not None and nearer + farther == pytest.approx(1.0) and nearer != farther


def test_every_mutant_applies_to_exactly_one_place_of_the_tree():
    spec = importlib.util.spec_from_file_location("mutants", ROOT / "scripts" / "mutants.py")
    mutants = importlib.util.module_from_spec(spec)
    sys.modules["mutants"] = mutants
    spec.loader.exec_module(mutants)
    assert len(mutants.MUTANTS) >= 12 and len({m.id for m in mutants.MUTANTS}) == len(mutants.MUTANTS)
    for m in mutants.MUTANTS:
        assert (ROOT / m.file).read_text().count(m.old) == 1, m.id
        assert m.old != m.new
