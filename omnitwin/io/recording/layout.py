"""What a recording draws of a run, computed once at its start: packages, floor, planned paths."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from omnitwin.model.trajectory import DRAW_POINTS

if TYPE_CHECKING:
    from omnitwin.sim.runner import RunContext

# Points of the planned-path polyline, drawn and used for the path error. The default of
# Trajectory.polyline, named here: docs/recording.md states it ("400-point polyline").


# Package bottoms rest on the wheels' rolling envelope: mjcf.AXLE_HEIGHT_M + r_W
# (mjcf.envelope_top_z_m). Not imported from omnitwin.engines.mujoco.build, which would load mujoco into ideal
# runs; the 3D view of the ideal engine only needs it approximately.
AXLE_HEIGHT_M = 0.05

# tab10: one colour per package, cycled
PALETTE = np.array(
    [
        [31, 119, 180],
        [255, 127, 14],
        [44, 160, 44],
        [214, 39, 40],
        [148, 103, 189],
        [140, 86, 75],
        [227, 119, 194],
        [127, 127, 127],
        [188, 189, 34],
        [23, 190, 207],
    ],
    dtype=np.uint8,
)


@dataclass(frozen=True)
class Layout:
    """Per-package names, sizes, colours and planned paths; wheel positions and types; the floor height."""

    names: list[str]
    sizes_m: np.ndarray  # (n, 3) length, width, height
    colours: np.ndarray  # (n, 3) uint8
    polylines_xy: list[np.ndarray | None]  # (DRAW_POINTS, 2) per package, None without a trajectory
    wheel_xy: np.ndarray  # (w, 2)
    wheel_type: np.ndarray  # (w,) 0, 1 or 2
    bottom_z_m: float  # height of the package bottoms and of the drawn floor

    @classmethod
    def of(cls, run: RunContext) -> Layout:
        s = run.scenario
        names = [p.body.name for p in s.packages]
        return cls(
            names=names,
            sizes_m=np.array([[p.body.length_m, p.body.width_m, p.body.height_m] for p in s.packages], dtype=float).reshape(-1, 3),
            colours=PALETTE[np.arange(len(names)) % len(PALETTE)],
            polylines_xy=[p.trajectory.polyline(DRAW_POINTS) if p.trajectory is not None else None for p in s.packages],
            wheel_xy=s.floor.wheel_xy,
            wheel_type=s.floor.wheel_type,
            bottom_z_m=AXLE_HEIGHT_M + run.params.wheel.radius_m,
        )

    def colour(self, i: int) -> tuple[int, int, int]:
        r, g, b = (int(c) for c in self.colours[i])
        return r, g, b


def yaw_quaternions_xyzw(yaw_rad: np.ndarray | float) -> np.ndarray:
    """Rotations about z by yaw [rad], as (..., 4) quaternions x, y, z, w."""
    half = 0.5 * np.asarray(yaw_rad, dtype=float)
    q = np.zeros((*half.shape, 4))
    q[..., 2] = np.sin(half)
    q[..., 3] = np.cos(half)
    return q
