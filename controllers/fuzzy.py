"""Vectorised fuzzy-set primitives: triangular memberships and singleton defuzzification."""

from __future__ import annotations

import numpy as np

# A set is (left foot, peak, right foot). A foot equal to its peak makes a shoulder on that side:
# the membership stays 1 beyond the peak (used for the outermost sets).


def triangular_membership(x: np.ndarray, sets_lpr: np.ndarray) -> np.ndarray:
    """Membership degrees of inputs x (n,) in k triangular sets (k, 3); returns (n, k)."""
    x = np.asarray(x, dtype=float)[..., None]
    left, peak, right = (np.asarray(sets_lpr, dtype=float)[:, i] for i in range(3))
    with np.errstate(divide="ignore", invalid="ignore"):
        rising = np.where(peak > left, (x - left) / (peak - left), 1.0)
        falling = np.where(right > peak, (right - x) / (right - peak), 1.0)
    return np.clip(np.minimum(rising, falling), 0.0, 1.0)


def singleton_centre_of_gravity(degrees: np.ndarray, singletons: np.ndarray) -> np.ndarray:
    """Eq. 8 / 14: weighted average of singleton outputs; (n, k) degrees -> (n,)."""
    total = degrees.sum(axis=-1)
    return (degrees @ np.asarray(singletons, dtype=float)) / np.where(total > 0, total, 1.0)
