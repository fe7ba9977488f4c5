"""Fuzzy Sliding-mode Tracking Control, eq. 5-8 of the paper.

sigma = a e + b e_dot (eq. 6), normalised by sigma_scale to [-1, 1] and clipped. Seven input sets
NL..PL, each mapped by rule (eq. 7) to the singleton output of the same name, defuzzified by
centre of gravity over singletons (eq. 8).

The text fixes: Z alone fires (output 0) while |e| < 0.05 m (with e_dot = 0), and beyond 1 m the
outputs are PL/NL = +-10. sigma_scale = a * 1 m makes |e| = 1 m reach the PL/NL peak. The other
breakpoints and singletons are ours (the paper's Fig. 4 is not in the text): the sets narrow
towards Z so the output rises quickly just outside the Z band, which keeps the steady lag on
a moving reference near the 0.05 m band edge. Design criterion (ours): at the paper trajectories'
peak speed, 0.86 m/s, the no-slip package needs about 1.6 V (paper set, mu = 98 N s/m), and the
sets must deliver it at an error below 0.07 m; PS = 3 V peaking at 0.08 gives 2.5 V at 0.07 m.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from controllers.fuzzy import singleton_centre_of_gravity, triangular_membership


@dataclass(frozen=True)
class FstcParams:
    surface_gain_a_per_s0: float = 3.0  # a of eq. 6 (Table 2)
    surface_gain_b_s: float = 0.2  # b of eq. 6 (Table 2)
    sigma_scale: float = 3.0  # sigma that maps to 1; = a * (1 m)
    # (left, peak, right) on normalised sigma; Z's neighbours start at the 0.05 band edge.
    input_sets: tuple[tuple[float, float, float], ...] = (
        (-1.0, -1.0, -0.3),  # NL (shoulder)
        (-1.0, -0.3, -0.08),  # NM
        (-0.3, -0.08, -0.05),  # NS
        (-0.08, 0.0, 0.08),  # Z
        (0.05, 0.08, 0.3),  # PS
        (0.08, 0.3, 1.0),  # PM
        (0.3, 1.0, 1.0),  # PL (shoulder)
    )
    output_singletons_v: tuple[float, ...] = (-10.0, -8.0, -3.0, 0.0, 3.0, 8.0, 10.0)
    derivative_filter_s: float = 0.05  # time constant of the e_dot low-pass

    def __post_init__(self) -> None:
        if len(self.input_sets) != 7 or len(self.output_singletons_v) != 7:
            raise ValueError("FSTC needs seven input sets and seven singletons (NL..PL)")
        if self.surface_gain_a_per_s0 <= 0 or self.surface_gain_b_s <= 0 or self.sigma_scale <= 0:
            raise ValueError("FSTC gains a, b and sigma_scale must be > 0")
        if self.derivative_filter_s < 0:
            raise ValueError("FSTC derivative_filter_s must be >= 0")


def sliding_surface(params: FstcParams, error_xy: np.ndarray, error_rate_xy: np.ndarray) -> np.ndarray:
    """Eq. 6, per axis: (n, 2)."""
    return params.surface_gain_a_per_s0 * error_xy + params.surface_gain_b_s * error_rate_xy


def fstc_output(params: FstcParams, sigma_xy: np.ndarray) -> np.ndarray:
    """Eq. 7-8: (n, 2) sliding surfaces -> (n, 2) force commands u* [V]."""
    normalised = np.clip(np.asarray(sigma_xy, dtype=float) / params.sigma_scale, -1.0, 1.0)
    flat = normalised.reshape(-1)
    degrees = triangular_membership(flat, np.asarray(params.input_sets))
    return singleton_centre_of_gravity(degrees, np.asarray(params.output_singletons_v)).reshape(normalised.shape)
