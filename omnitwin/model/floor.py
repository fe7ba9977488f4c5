"""Hexagonal tiling of a W x H floor and the query "which wheels lie under this footprint".

Module centres lie on a triangular lattice of pitch delta = 3 r (flat-to-flat width): rows along
x spaced delta, rows spaced delta * sqrt(3) / 2 in y, odd rows shifted by delta / 2. The floor
holds every module whose centre lies in [0, W] x [0, H]. Wheel k of the floor is wheel
j = k % 3 of module k // 3, so motor indices are stable for a given floor size.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field

import numpy as np

from omnitwin.model.footprints import FootprintIndex
from omnitwin.model.geometry import nearest_owner
from omnitwin.model.params import ModuleGeometry


@dataclass(frozen=True)
class Floor:
    width_m: float
    height_m: float
    module: ModuleGeometry = field(default_factory=ModuleGeometry)
    margin_m: float = 0.0  # modules also tile this far beyond the nominal rectangle on every side

    def __post_init__(self) -> None:
        for name in ("width_m", "height_m"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0):
                raise ValueError(f"Floor.{name} must be a finite number > 0, got {v!r}")
        if not (math.isfinite(self.margin_m) and self.margin_m >= 0):
            raise ValueError(f"Floor.margin_m must be a finite number >= 0, got {self.margin_m!r}")
        for name, value in _tiling(self.width_m, self.height_m, self.module, self.margin_m).items():
            object.__setattr__(self, name, value)
        object.__setattr__(self, "_footprint_index", {})

    module_centres_xy: np.ndarray = field(init=False, repr=False, compare=False)
    wheel_xy: np.ndarray = field(init=False, repr=False, compare=False)
    wheel_type: np.ndarray = field(init=False, repr=False, compare=False)
    wheel_drive_xy: np.ndarray = field(init=False, repr=False, compare=False)
    wheel_axle_xy: np.ndarray = field(init=False, repr=False, compare=False)
    _cell_m: float = field(init=False, repr=False, compare=False)
    _grid_origin: tuple = field(init=False, repr=False, compare=False)
    _grid_shape: tuple = field(init=False, repr=False, compare=False)
    _grid_order: np.ndarray = field(init=False, repr=False, compare=False)
    _grid_starts: np.ndarray = field(init=False, repr=False, compare=False)
    _footprint_index: dict = field(init=False, repr=False, compare=False)  # largest half-diagonal [m] -> FootprintIndex

    @property
    def n_modules(self) -> int:
        return len(self.module_centres_xy)

    @property
    def n_wheels(self) -> int:
        return len(self.wheel_xy)

    def hexagon_corners_xy(self) -> np.ndarray:
        """(n_modules, 6, 2) corners of each module's hexagon (flats face the wheels)."""
        a = math.pi / 6 + np.arange(6) * math.pi / 3
        corners = self.module.hex_edge_m * np.stack([np.cos(a), np.sin(a)], axis=1)
        return self.module_centres_xy[:, None, :] + corners[None, :, :]

    def contains_xy(self, xy: np.ndarray) -> np.ndarray:
        """True where a point lies on the floor's nominal rectangle [0, W] x [0, H] (margin excluded)."""
        xy = np.asarray(xy, dtype=float)
        return (xy[..., 0] >= 0) & (xy[..., 0] <= self.width_m) & (xy[..., 1] >= 0) & (xy[..., 1] <= self.height_m)

    def _candidates(self, x: float, y: float, radius: float) -> np.ndarray:
        c = self._cell_m
        ox, oy = self._grid_origin
        nx, ny = self._grid_shape
        i0 = max(math.floor((x - radius) / c) - ox, 0)
        i1 = min(math.floor((x + radius) / c) - ox, nx - 1)
        j0 = max(math.floor((y - radius) / c) - oy, 0)
        j1 = min(math.floor((y + radius) / c) - oy, ny - 1)
        if i0 > i1 or j0 > j1:
            return np.empty(0, dtype=np.int64)
        parts = [self._grid_order[self._grid_starts[i * ny + j0] : self._grid_starts[i * ny + j1 + 1]] for i in range(i0, i1 + 1)]
        return np.concatenate(parts)

    def wheels_under(self, pose_xyyaw: np.ndarray, size_xy: np.ndarray) -> list[np.ndarray]:
        """Indices of the wheels whose contact point lies inside each package footprint.

        pose_xyyaw: (n, 3) planar poses [m, m, rad]; size_xy: (n, 2) footprint length and width [m].
        Returns n sorted index arrays. One vectorised query for all n (omnitwin/model/footprints.py,
        the same arithmetic as wheels_under_one per package: tests/test_geometry.py compares them).
        """
        pose_xyyaw = np.atleast_2d(np.asarray(pose_xyyaw, dtype=float))
        size_xy = np.atleast_2d(np.asarray(size_xy, dtype=float))
        if len(size_xy) != len(pose_xyyaw):
            raise ValueError(f"{len(pose_xyyaw)} poses and {len(size_xy)} sizes")
        if len(pose_xyyaw) == 0:
            return []
        sets = self.footprint_index(size_xy).wheels_under(pose_xyyaw, size_xy)
        return [row[row < self.n_wheels] for row in sets]

    def footprint_index(self, size_xy: np.ndarray) -> FootprintIndex:
        """The floor's footprint index for packages up to these (n, 2) sizes [m] (cached per reach):
        padded wheel sets of many packages at once, and their owners (omnitwin/model/footprints.py)."""
        size_xy = np.atleast_2d(np.asarray(size_xy, dtype=float))
        reach = float(np.max(np.hypot(0.5 * size_xy[:, 0], 0.5 * size_xy[:, 1])))
        index = self._footprint_index.get(reach)
        if index is None:
            index = self._footprint_index[reach] = FootprintIndex(self, reach)
        return index

    def __getstate__(self) -> dict:
        state = dict(self.__dict__)
        state["_footprint_index"] = {}  # rebuilt on first use: not sent with every pickled scenario
        return state

    def wheels_under_one(self, pose_xyyaw: tuple[float, float, float], size_xy: tuple[float, float]) -> np.ndarray:
        """The wheels under one footprint, through the floor's own cell grid (the reference query)."""
        (x, y, yaw), (length, width) = pose_xyyaw, size_xy
        half = 0.5 * np.array([length, width])
        cand = self._candidates(x, y, float(np.hypot(*half)))
        d = self.wheel_xy[cand] - (x, y)
        c, s = math.cos(yaw), math.sin(yaw)
        local_x = c * d[:, 0] + s * d[:, 1]
        local_y = -s * d[:, 0] + c * d[:, 1]
        inside = (np.abs(local_x) <= half[0]) & (np.abs(local_y) <= half[1])
        return np.sort(cand[inside])

    def wheel_owners(self, wheel_sets: list[np.ndarray], centres_xy: np.ndarray) -> np.ndarray:
        """(n_wheels,) package index owning each wheel (-1: none): the rule of
        :func:`omnitwin.model.geometry.nearest_owner` over this floor's wheels."""
        return nearest_owner(wheel_sets, self.wheel_xy, centres_xy, self.n_wheels)


@functools.lru_cache(maxsize=32)
def _tiling(width_m: float, height_m: float, module: ModuleGeometry, margin_m: float) -> dict:
    """A floor's modules, wheels and wheel grid, computed once per size (read-only arrays, shared
    by every Floor of that size: an environment builds one per episode)."""
    out: dict = {}
    pitch = module.width_m
    row_dy = pitch * math.sqrt(3.0) / 2.0
    centres = []
    # lattice anchored at the nominal origin, so a margin adds rings without moving modules
    row_lo = -math.floor(margin_m / row_dy + 1e-9)
    row_hi = math.floor((height_m + margin_m) / row_dy + 1e-9)
    for row in range(row_lo, row_hi + 1):
        x0 = 0.5 * pitch if row % 2 else 0.0
        k_lo = math.ceil((-margin_m - x0) / pitch - 1e-9)
        k_hi = math.floor((width_m + margin_m - x0) / pitch + 1e-9)
        xs = x0 + pitch * np.arange(k_lo, k_hi + 1)
        centres.append(np.stack([xs, np.full(len(xs), row * row_dy)], axis=1))
    module_centres = np.concatenate(centres).astype(np.float64)
    offsets = module.wheel_offsets_xy
    wheel_xy = (module_centres[:, None, :] + offsets[None, :, :]).reshape(-1, 2)
    out["module_centres_xy"] = module_centres
    out["wheel_xy"] = wheel_xy
    out["wheel_type"] = np.tile(np.arange(3), len(module_centres))
    out["wheel_drive_xy"] = np.tile(module.drive_directions_xy, (len(module_centres), 1))
    out["wheel_axle_xy"] = np.tile(module.axle_directions_xy, (len(module_centres), 1))
    # Uniform grid of wheel indices so a footprint query only tests nearby wheels.
    cell = 0.5
    out["_cell_m"] = cell
    gx = np.floor(wheel_xy[:, 0] / cell).astype(np.int64)
    gy = np.floor(wheel_xy[:, 1] / cell).astype(np.int64)
    out["_grid_origin"] = (gx.min(), gy.min())
    out["_grid_shape"] = (gx.max() - gx.min() + 1, gy.max() - gy.min() + 1)
    flat = (gx - gx.min()) * (gy.max() - gy.min() + 1) + (gy - gy.min())
    order = np.argsort(flat, kind="stable")
    starts = np.searchsorted(flat[order], np.arange(out["_grid_shape"][0] * out["_grid_shape"][1] + 1))
    out["_grid_order"] = order
    out["_grid_starts"] = starts
    for value in out.values():
        if isinstance(value, np.ndarray):
            value.flags.writeable = False
    return out
