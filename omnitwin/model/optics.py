"""The overhead camera as a pinhole: pose, intrinsics, projection and back-projection onto a plane.

Conventions are MuJoCo's (the renderer draws the frames): a camera looks along its local -z, with
+x to the right of the image and +y up; ``fovy_deg`` is the full vertical field of view; pixels
are square. Pixel coordinates are OpenCV's: (u, v) from the top-left, pixel centres at integers,
so the principal point of a W x H image is ((W - 1) / 2, (H - 1) / 2). There is no lens
distortion (MuJoCo renders an ideal pinhole), so OpenCV's corners need no undistortion.

World z = 0 is the conveying plane (where the packages' bottoms rest); a marker lies on a box's
top at z = height. Everything here is plain numpy; no MuJoCo, no OpenCV.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class CameraPose:
    """One overhead camera: where it is, what it looks at, its field of view and resolution."""

    name: str
    position_m: tuple[float, float, float]
    look_at_m: tuple[float, float, float]
    fovy_deg: float
    resolution_px: tuple[int, int]  # width, height

    @property
    def rotation(self) -> np.ndarray:
        """(3, 3) camera-to-world rotation: columns are the camera's x (right), y (up), z (backwards)."""
        forward = np.subtract(self.look_at_m, self.position_m, dtype=float)
        norm = float(np.linalg.norm(forward))
        if norm == 0.0:
            raise ValueError(f"camera {self.name}: look_at_m equals position_m")
        z = -forward / norm
        # image up is world +y for a camera looking down (or tilted); world +z for one looking along y
        hint = np.array([0.0, 1.0, 0.0]) if abs(z[1]) < 0.99 else np.array([0.0, 0.0, 1.0])
        y = hint - (hint @ z) * z
        y /= np.linalg.norm(y)
        return np.column_stack([np.cross(y, z), y, z])

    @property
    def focal_px(self) -> float:
        return 0.5 * self.resolution_px[1] / math.tan(0.5 * math.radians(self.fovy_deg))

    @property
    def principal_px(self) -> tuple[float, float]:
        w, h = self.resolution_px
        return (0.5 * (w - 1), 0.5 * (h - 1))

    def quat_wxyz(self) -> np.ndarray:
        """The camera body's orientation for MuJoCo (w, x, y, z)."""
        r = self.rotation
        w = math.sqrt(max(0.0, 1.0 + r[0, 0] + r[1, 1] + r[2, 2])) / 2
        x = math.copysign(math.sqrt(max(0.0, 1.0 + r[0, 0] - r[1, 1] - r[2, 2])) / 2, r[2, 1] - r[1, 2])
        y = math.copysign(math.sqrt(max(0.0, 1.0 - r[0, 0] + r[1, 1] - r[2, 2])) / 2, r[0, 2] - r[2, 0])
        z = math.copysign(math.sqrt(max(0.0, 1.0 - r[0, 0] - r[1, 1] + r[2, 2])) / 2, r[1, 0] - r[0, 1])
        return np.array([w, x, y, z])

    def project(self, points_xyz: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(..., 3) world points -> (..., 2) pixels (u, v) and (...,) whether each is in front."""
        rel = (np.asarray(points_xyz, dtype=float) - np.asarray(self.position_m)) @ self.rotation
        depth = -rel[..., 2]
        with np.errstate(divide="ignore", invalid="ignore"):
            u = self.principal_px[0] + self.focal_px * rel[..., 0] / depth
            v = self.principal_px[1] - self.focal_px * rel[..., 1] / depth
        return np.stack([u, v], axis=-1), depth > 0

    def back_project(self, pixels_uv: np.ndarray, plane_z_m: float | np.ndarray) -> np.ndarray:
        """(..., 2) pixels -> (..., 3) points where their rays meet the plane z = plane_z_m
        (broadcast over the leading dims); NaN where the ray runs parallel to or away from it."""
        uv = np.asarray(pixels_uv, dtype=float)
        cx, cy = self.principal_px
        ray_cam = np.stack([(uv[..., 0] - cx) / self.focal_px, -(uv[..., 1] - cy) / self.focal_px, -np.ones(uv.shape[:-1])], axis=-1)
        ray = ray_cam @ self.rotation.T
        origin = np.asarray(self.position_m, dtype=float)
        with np.errstate(divide="ignore", invalid="ignore"):
            s = (np.asarray(plane_z_m, dtype=float) - origin[2]) / ray[..., 2]
        s = np.where(s > 0, s, np.nan)
        return origin + s[..., None] * ray

    def ground_sample_m(self, plane_z_m: float = 0.0) -> float:
        """Metres per pixel at the image centre on the plane z = plane_z_m (the ground sample distance)."""
        centre = self.back_project(np.array(self.principal_px), plane_z_m)
        return float(np.linalg.norm(centre - np.asarray(self.position_m))) / self.focal_px

    def sees(self, points_xyz: np.ndarray) -> np.ndarray:
        """(...,) whether each world point projects inside the image, in front of the camera and
        below it (a camera under the floor sees its underside, not the box tops)."""
        uv, front = self.project(points_xyz)
        w, h = self.resolution_px
        front &= np.asarray(points_xyz)[..., 2] < self.position_m[2]
        return front & (uv[..., 0] >= -0.5) & (uv[..., 0] <= w - 0.5) & (uv[..., 1] >= -0.5) & (uv[..., 1] <= h - 0.5)


def floor_grid_xyz(x_range_m: tuple[float, float], y_range_m: tuple[float, float], n: int = 21) -> np.ndarray:
    """(n * n, 3) points on the plane z = 0 covering the rectangle: what "sees the floor" samples."""
    xs, ys = np.meshgrid(np.linspace(*x_range_m, n), np.linspace(*y_range_m, n))
    return np.column_stack([xs.ravel(), ys.ravel(), np.zeros(xs.size)])


def overhead_rig(
    x_range_m: tuple[float, float], y_range_m: tuple[float, float], fovy_deg: float, ground_sample_m: float, max_px: int, top_z_m: float = 0.0
) -> CameraPose:
    """One camera above the rectangle's centre looking straight down, high enough that the whole
    rectangle fits the image at height top_z_m (and so at every height below it), with the
    resolution that gives ground_sample_m at z = 0, where a pixel is largest (rounded up to a
    multiple of 16 px, at most max_px per side)."""
    width_m, height_m = x_range_m[1] - x_range_m[0], y_range_m[1] - y_range_m[0]
    aspect = max(1.0, width_m / height_m)
    tan_half = math.tan(0.5 * math.radians(fovy_deg))
    z = top_z_m + max(0.5 * height_m, 0.5 * width_m / aspect) / tan_half
    px_h = min(max_px, 16 * math.ceil(2.0 * z * tan_half / ground_sample_m / 16))  # the image's height at z = 0
    px_w = min(max_px, 16 * math.ceil(px_h * aspect / 16))
    cx, cy = 0.5 * (x_range_m[0] + x_range_m[1]), 0.5 * (y_range_m[0] + y_range_m[1])
    return CameraPose("overhead", (cx, cy, z), (cx, cy, 0.0), fovy_deg, (px_w, px_h))
