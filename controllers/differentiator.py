"""Error derivative from positions only: a backward difference through a first-order low-pass.

e_dot_raw[k] = (e[k] - e[k-1]) / T,  e_dot[k] = alpha e_dot[k-1] + (1 - alpha) e_dot_raw[k],
alpha = exp(-T / tau). The first sample has no history and gives 0. A camera measures only
position, so every D term and every sliding surface in this package uses this filter.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass
class FilteredDifferentiator:
    period_s: float
    time_constant_s: float
    previous: np.ndarray | None = None
    derivative: np.ndarray | None = None

    def update(self, value: np.ndarray) -> np.ndarray:
        if self.previous is None:
            self.derivative = np.zeros_like(value)
        else:
            alpha = math.exp(-self.period_s / self.time_constant_s) if self.time_constant_s > 0 else 0.0
            raw = (value - self.previous) / self.period_s
            assert self.derivative is not None  # set on the first update, together with previous
            self.derivative = alpha * self.derivative + (1.0 - alpha) * raw
        self.previous = value.copy()
        return self.derivative
