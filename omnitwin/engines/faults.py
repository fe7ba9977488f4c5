"""Which wheels of the floor are broken: the masks both plants simulate."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class WheelFaults:
    dead: np.ndarray  # (n_wheels,) bool
    seized: np.ndarray  # (n_wheels,) bool

    @classmethod
    def none(cls, n_wheels: int) -> WheelFaults:
        return cls(np.zeros(n_wheels, dtype=bool), np.zeros(n_wheels, dtype=bool))

    @property
    def any(self) -> bool:
        return bool(np.any(self.dead) or np.any(self.seized))
