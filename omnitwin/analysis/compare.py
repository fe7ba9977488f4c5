"""Fidelity comparison: the same scenario, seed and controllers on the ideal and the MuJoCo engine.

``omnitwin compare SCENARIO`` runs both engines and writes, into ``--out``:

* ``<scenario>.compare.json``: the numbers (each run's own metrics unchanged, plus the
  comparison metrics below);
* ``<scenario>.compare.md``: a report saying in plain words whether the ideal model's conclusions
  (converges, avoids, delivers) survive real contact, with the figure that shows it;
* ``<scenario>.compare.paths.png`` / ``.error.png`` / ``.slip.png``: XY paths over the plan,
  tracking error (and clearance) against time, slip and traction demand against time;
* ``<scenario>.compare.rrd``: both runs in one recording, under ``/ideal`` and ``/mujoco``.

``omnitwin compare --all`` does this for every scenario in ``scenarios/paper/`` with both
parameter sets (``DIR/<parameter set>/...``) and writes ``DIR/summary.md``.

Comparison metrics, per package:

* distance between the two engines' true positions over time, RMS and maximum [m];
* slip [m/s]: the package's speed against the no-slip speed implied by the rim speeds of the
  wheels under it. Taken from the engine's ``diagnostics()["slip_m_per_s"]`` when it has one;
  otherwise :class:`ContactCapture` computes it: least-squares fit of the rigid planar motion
  (v_x, v_y, yaw rate) that makes every wheel under the true footprint roll without slip
  (d_k . (v + w z x (p_k - c)) = r_W omega_k), and slip = |v_true - v_fit|. Median and 95th
  percentile over the steps with wheels under the package.
* traction demand [N]: the horizontal force the wheels must put on the package to produce its
  motion, F = m a + mu v + c_r sum_k a_k a_k^T v (acceleration by central differences of the
  true velocity; mu the viscous term of eq. 1, c_r the drag of one passive roller along its axle
  a_k), against the friction limit mu_c m g: fraction of time above it and its peak ratio. As a
  cross-check the same force from the wheel side, sum_k d_k (Kt i_k - zeta omega_k - I_W
  omega_k') / r_W (eq. 3 solved for the contact force), is reported too.

PNG files are written by the small rasteriser and encoder at the top of this module (numpy, zlib,
struct): matplotlib is not a dependency.
"""

from __future__ import annotations

import datetime as _dt
import math
import os
import platform
import struct
import zlib
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from omnitwin.io.atomic import write_atomic, write_json_atomic
from omnitwin.io.recording import RerunRecorder, RrdFile, default_blueprint, recording_id
from omnitwin.model.params import parameter_set
from omnitwin.scenario.schema import Scenario
from omnitwin.sim.metrics import rectangle_corners
from omnitwin.sim.runner import run_scenario

GRAVITY_M_PER_S2 = 9.81
DEFAULT_ENGINES = ("ideal", "mujoco")
ENGINE_COLOURS = ((31, 119, 180), (255, 127, 14))  # run A (ideal), run B (mujoco)
PLAN_COLOUR = (150, 150, 150)
LIMIT_COLOUR = (214, 39, 40)
OBSTACLE_COLOUR = (90, 90, 90)


# ================================================================================================
# PNG: encoder and a minimal rasteriser
# ================================================================================================
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def _chunk(kind: bytes, data: bytes) -> bytes:
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)


def encode_png(rgb: np.ndarray) -> bytes:
    """(H, W, 3) uint8 -> PNG bytes: 8-bit truecolour, no interlace, filter 0 on every row."""
    rgb = np.asarray(rgb)
    if rgb.ndim != 3 or rgb.shape[2] != 3 or rgb.dtype != np.uint8 or rgb.shape[0] == 0 or rgb.shape[1] == 0:
        raise ValueError(f"expected a non-empty (H, W, 3) uint8 array, got {rgb.dtype} {rgb.shape}")
    h, w, _ = rgb.shape
    raw = np.concatenate([np.zeros((h, 1), np.uint8), rgb.reshape(h, 3 * w)], axis=1)
    ihdr = struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)
    return PNG_SIGNATURE + _chunk(b"IHDR", ihdr) + _chunk(b"IDAT", zlib.compress(raw.tobytes(), 6)) + _chunk(b"IEND", b"")


# 3x5 bitmap font, rows top to bottom; lower case is drawn as upper case.
_GLYPHS = {
    "0": "111101101101111",
    "1": "010110010010111",
    "2": "111001111100111",
    "3": "111001111001111",
    "4": "101101111001001",
    "5": "111100111001111",
    "6": "111100111101111",
    "7": "111001001001001",
    "8": "111101111101111",
    "9": "111101111001111",
    "A": "010101111101101",
    "B": "110101110101110",
    "C": "011100100100011",
    "D": "110101101101110",
    "E": "111100110100111",
    "F": "111100110100100",
    "G": "011100101101011",
    "H": "101101111101101",
    "I": "111010010010111",
    "J": "001001001101010",
    "K": "101101110101101",
    "L": "100100100100111",
    "M": "101111111101101",
    "N": "110101101101101",
    "O": "010101101101010",
    "P": "110101110100100",
    "Q": "010101101110011",
    "R": "110101110101101",
    "S": "011100010001110",
    "T": "111010010010010",
    "U": "101101101101111",
    "V": "101101101101010",
    "W": "101101111111101",
    "X": "101101010101101",
    "Y": "101101010010010",
    "Z": "111001010100111",
    ".": "000000000000010",
    "-": "000000111000000",
    ":": "000010000010000",
    "/": "001001010100100",
    "(": "010100100100010",
    ")": "010001001001010",
    "[": "110100100100110",
    "]": "011001001001011",
    "=": "000111000111000",
    ",": "000000000010100",
    "+": "000010111010000",
    "_": "000000000000111",
    "%": "101001010100101",
    "|": "010010010010010",
    ">": "100010001010100",
    "<": "001010100010001",
    "*": "000101010101000",
    " ": "000000000000000",
    ";": "000010000010100",
    "?": "111001010000010",
    "'": "010010000000000",
}
_GLYPH_BITS = {c: np.array([int(b) for b in bits], dtype=bool).reshape(5, 3) for c, bits in _GLYPHS.items()}


class Canvas:
    """An RGB raster with the few drawing primitives the comparison figures need."""

    def __init__(self, width_px: int, height_px: int, background: tuple[int, int, int] = (255, 255, 255)) -> None:
        self.rgb = np.empty((height_px, width_px, 3), np.uint8)
        self.rgb[:] = background

    @property
    def size(self) -> tuple[int, int]:
        return self.rgb.shape[1], self.rgb.shape[0]

    def _stamp(self, x: np.ndarray, y: np.ndarray, colour: Sequence[int], width: int, clip: tuple[int, int, int, int] | None) -> None:
        w, h = self.size
        x0, y0, x1, y1 = clip if clip is not None else (0, 0, w - 1, h - 1)
        lo = -((width - 1) // 2)
        for dx in range(lo, lo + width):
            for dy in range(lo, lo + width):
                xs, ys = x + dx, y + dy
                keep = (xs >= x0) & (xs <= x1) & (ys >= y0) & (ys <= y1)
                self.rgb[ys[keep], xs[keep]] = colour

    def polyline(self, xy_px: np.ndarray, colour: Sequence[int], width: int = 1, clip: tuple[int, int, int, int] | None = None, dash_px: int = 0) -> None:
        """Draw (N, 2) pixel coordinates as connected segments; NaN points break the line."""
        xy = np.asarray(xy_px, dtype=float).reshape(-1, 2)
        if len(xy) == 1 and np.all(np.isfinite(xy)):
            xy = np.vstack([xy, xy])
        if len(xy) < 2:
            return
        p0, p1 = xy[:-1], xy[1:]
        ok = np.all(np.isfinite(p0), axis=1) & np.all(np.isfinite(p1), axis=1)
        p0, p1 = p0[ok], p1[ok]
        if len(p0) == 0:
            return
        limit = 4 * sum(self.size)  # a segment far off the canvas is not sampled finer than this
        n = np.clip(np.ceil(np.abs(p1 - p0).max(axis=1)).astype(np.int64), 1, limit)
        seg = np.repeat(np.arange(len(n)), n)
        start = np.repeat(np.cumsum(n) - n, n)
        frac = (np.arange(int(n.sum())) - start) / np.repeat(n, n)
        pts = p0[seg] + frac[:, None] * (p1 - p0)[seg]
        pts = np.vstack([pts, p1[-1:]])
        if dash_px > 0:
            arc = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(pts, axis=0).T))])
            pts = pts[(arc // dash_px) % 2 == 0]
        px = np.rint(pts).astype(np.int64)
        self._stamp(px[:, 0], px[:, 1], colour, width, clip)

    def fill_rect(self, x0: int, y0: int, x1: int, y1: int, colour: Sequence[int]) -> None:
        w, h = self.size
        xa, xb = sorted((max(0, min(w, x0)), max(0, min(w, x1))))
        ya, yb = sorted((max(0, min(h, y0)), max(0, min(h, y1))))
        self.rgb[ya:yb, xa:xb] = colour

    def fill_polygon(self, xy_px: np.ndarray, colour: Sequence[int], clip: tuple[int, int, int, int] | None = None) -> None:
        """Fill a convex polygon given by its (k, 2) pixel corners (even-odd test per pixel)."""
        poly = np.asarray(xy_px, dtype=float)
        w, h = self.size
        x0, y0, x1, y1 = clip if clip is not None else (0, 0, w - 1, h - 1)
        xa, xb = int(max(x0, math.floor(poly[:, 0].min()))), int(min(x1, math.ceil(poly[:, 0].max())))
        ya, yb = int(max(y0, math.floor(poly[:, 1].min()))), int(min(y1, math.ceil(poly[:, 1].max())))
        if xa > xb or ya > yb:
            return
        gx, gy = np.meshgrid(np.arange(xa, xb + 1), np.arange(ya, yb + 1))
        inside = np.zeros(gx.shape, dtype=bool)
        for (ax, ay), (bx, by) in zip(poly, np.roll(poly, -1, axis=0)):
            crosses = (ay > gy) != (by > gy)
            with np.errstate(divide="ignore", invalid="ignore"):
                x_at = ax + (gy - ay) * (bx - ax) / (by - ay)
            inside ^= crosses & (gx < x_at)
        self.rgb[gy[inside], gx[inside]] = colour

    def text(self, x: int, y: int, text: str, colour: Sequence[int] = (0, 0, 0), scale: int = 2, anchor: str = "left", vertical: bool = False) -> None:
        """Draw text with its top-left (anchor "left"), top-centre ("centre") or top-right ("right") at (x, y)."""
        glyphs = [_GLYPH_BITS.get(c.upper(), _GLYPH_BITS["?"]) for c in text]
        if not glyphs:
            return
        bitmap = np.concatenate([np.pad(g, ((0, 0), (0, 1))) for g in glyphs], axis=1)[:, :-1]
        bitmap = np.kron(bitmap, np.ones((scale, scale), dtype=bool))
        if vertical:
            bitmap = np.rot90(bitmap)
        bh, bw = bitmap.shape
        if anchor == "centre":
            x -= bw // 2 if not vertical else 0
            y -= bh // 2 if vertical else 0
        elif anchor == "right":
            x -= bw
        ys, xs = np.nonzero(bitmap)
        self._stamp(xs + x, ys + y, colour, 1, None)

    def png(self) -> bytes:
        return encode_png(self.rgb)


def text_width_px(text: str, scale: int = 2) -> int:
    return max(0, (4 * len(text) - 1) * scale)


def nice_ticks(lo: float, hi: float, target: int = 5) -> np.ndarray:
    """Round tick values (1, 2, 5 x 10^k steps) covering [lo, hi]."""
    if not (math.isfinite(lo) and math.isfinite(hi)) or hi <= lo:
        return np.array([lo])
    raw = (hi - lo) / max(target, 1)
    mag = 10 ** math.floor(math.log10(raw))
    step = next(m * mag for m in (1, 2, 5, 10) if m * mag >= raw)
    first = math.ceil(lo / step - 1e-9) * step
    ticks = np.arange(first, hi + 1e-9 * step, step)
    return np.round(ticks / step) * step


def _tick_label(v: float, step: float) -> str:
    decimals = max(0, -math.floor(math.log10(step))) if step > 0 else 0
    return "0" if abs(v) < 1e-6 * step else f"{v:.{decimals}f}"


class Axes:
    """A data-to-pixel mapping over a box of the canvas, with frame, ticks, labels and legend."""

    def __init__(self, canvas: Canvas, box_px: tuple[int, int, int, int], xlim: tuple[float, float], ylim: tuple[float, float], *, equal: bool = False) -> None:
        self.canvas = canvas
        x0, y0, x1, y1 = box_px
        xlim, ylim = _padded(xlim), _padded(ylim)
        if equal:  # same metres per pixel on both axes: grow the tighter range
            sx = (xlim[1] - xlim[0]) / (x1 - x0)
            sy = (ylim[1] - ylim[0]) / (y1 - y0)
            s = max(sx, sy)
            cx, cy = 0.5 * sum(xlim), 0.5 * sum(ylim)
            xlim = (cx - 0.5 * s * (x1 - x0), cx + 0.5 * s * (x1 - x0))
            ylim = (cy - 0.5 * s * (y1 - y0), cy + 0.5 * s * (y1 - y0))
        self.box, self.xlim, self.ylim = box_px, xlim, ylim

    def to_px(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        x0, y0, x1, y1 = self.box
        px = x0 + (np.asarray(x, dtype=float) - self.xlim[0]) / (self.xlim[1] - self.xlim[0]) * (x1 - x0)
        py = y1 - (np.asarray(y, dtype=float) - self.ylim[0]) / (self.ylim[1] - self.ylim[0]) * (y1 - y0)
        return np.stack([px, py], axis=-1)

    def line(self, x: np.ndarray, y: np.ndarray, colour: Sequence[int], width: int = 2, dash_px: int = 0) -> None:
        self.canvas.polyline(self.to_px(x, y), colour, width, clip=self.box, dash_px=dash_px)

    def polygon(self, xy: np.ndarray, colour: Sequence[int]) -> None:
        self.canvas.fill_polygon(self.to_px(xy[:, 0], xy[:, 1]), colour, clip=self.box)

    def frame(self, title: str = "", xlabel: str = "", ylabel: str = "") -> None:
        c, (x0, y0, x1, y1) = self.canvas, self.box
        grid = (225, 225, 225)
        xt, yt = nice_ticks(*self.xlim), nice_ticks(*self.ylim)
        xstep = float(xt[1] - xt[0]) if len(xt) > 1 else 1.0
        ystep = float(yt[1] - yt[0]) if len(yt) > 1 else 1.0
        for v in xt:
            px = round(float(self.to_px(v, self.ylim[0])[0]))
            c.polyline(np.array([[px, y0], [px, y1]]), grid)
            c.polyline(np.array([[px, y1], [px, y1 + 4]]), (0, 0, 0))
            c.text(px, y1 + 7, _tick_label(v, xstep), anchor="centre")
        for v in yt:
            py = round(float(self.to_px(self.xlim[0], v)[1]))
            c.polyline(np.array([[x0, py], [x1, py]]), grid)
            c.polyline(np.array([[x0 - 4, py], [x0, py]]), (0, 0, 0))
            c.text(x0 - 7, py - 5, _tick_label(v, ystep), anchor="right")
        c.polyline(np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1], [x0, y0]]), (0, 0, 0))
        if title:
            c.text((x0 + x1) // 2, y0 - 16, title, anchor="centre")
        if xlabel:
            c.text((x0 + x1) // 2, y1 + 22, xlabel, anchor="centre")
        if ylabel:
            c.text(x0 - 86, (y0 + y1) // 2, ylabel, anchor="centre", vertical=True)

    def legend(self, entries: Sequence[tuple[str, Sequence[int]]], avoid_xy: Sequence[np.ndarray] = ()) -> None:
        """Legend in the corner of the box that covers the fewest of the avoid_xy (k, 2) data points."""
        if not entries:
            return
        c, (x0, y0, x1, y1) = self.canvas, self.box
        width = max(text_width_px(label) for label, _ in entries) + 34
        height = 10 + 16 * len(entries)
        corners = [(x1 - width - 6, y0 + 6), (x0 + 6, y0 + 6), (x1 - width - 6, y1 - height - 6), (x0 + 6, y1 - height - 6)]
        if avoid_xy:
            pts = self.to_px(*np.concatenate([np.asarray(a, float).reshape(-1, 2) for a in avoid_xy]).T)

            def covered(corner: tuple[int, int]) -> int:
                lx, ty = corner
                return int(np.count_nonzero((pts[:, 0] >= lx) & (pts[:, 0] <= lx + width) & (pts[:, 1] >= ty) & (pts[:, 1] <= ty + height)))

            corners.sort(key=covered)
        left, top = corners[0]
        c.fill_rect(left, top, left + width, top + height, (255, 255, 255))
        for k, (label, colour) in enumerate(entries):
            y = top + 6 + 16 * k
            c.polyline(np.array([[left + 4, y + 5], [left + 22, y + 5]]), colour, 3)
            c.text(left + 28, y, label)


def _padded(lim: tuple[float, float]) -> tuple[float, float]:
    lo, hi = float(lim[0]), float(lim[1])
    if not (math.isfinite(lo) and math.isfinite(hi)):
        return (0.0, 1.0)
    if hi - lo < 1e-12:
        pad = max(abs(lo) * 0.1, 1e-3)
        return (lo - pad, hi + pad)
    pad = 0.04 * (hi - lo)
    return (lo - pad, hi + pad)


def _finite_range(*arrays: np.ndarray, floor_zero: bool = False) -> tuple[float, float]:
    vals = np.concatenate([np.asarray(a, dtype=float).ravel() for a in arrays] or [np.zeros(1)])
    vals = vals[np.isfinite(vals)]
    if vals.size == 0:
        return (0.0, 1.0)
    lo, hi = float(vals.min()), float(vals.max())
    return (min(lo, 0.0) if floor_zero else lo, hi)


# ================================================================================================
# What the comparison needs per step: a Recorder
# ================================================================================================
@dataclass
class ContactCapture:
    """Recorder (runner protocol): per step and package, what the wheels under the true footprint imply.

    Fills, per control step, (n,) or (n, 2) rows of:
    ``noslip_velocity_xy``: the rigid-motion fit of the rim speeds (see module docstring) [m/s],
    NaN when fewer than two wheels (or a rank-deficient set) lie under the package;
    ``wheel_force_xy``: contact force from the wheel side, eq. 3 [N];
    ``axle_outer``: (n, 2, 2) sum of a_k a_k^T over the wheels under the package (roller drag);
    ``wheel_count``: wheels under the true footprint.
    """

    noslip_velocity_xy: list[np.ndarray] = field(default_factory=list)
    wheel_force_xy: list[np.ndarray] = field(default_factory=list)
    axle_outer: list[np.ndarray] = field(default_factory=list)
    wheel_count: list[np.ndarray] = field(default_factory=list)

    def begin(self, run: Any) -> None:
        s = run.scenario
        self._floor = s.floor
        self._params = run.params
        self._sizes = np.array([[p.body.length_m, p.body.width_m] for p in s.packages], dtype=float).reshape(-1, 2)
        self._prev: tuple[float, np.ndarray] | None = None
        self._prev_pose: np.ndarray | None = None

    def log_step(self, frame: Any) -> None:
        floor, p = self._floor, self._params
        r_w, kt, zeta, inertia = p.wheel.radius_m, p.motor.torque_constant_nm_per_a, p.wheel.axle_damping_nm_s_per_rad, p.wheel.inertia_kg_m2
        omega = np.asarray(frame.wheel_speeds_rad_s, dtype=float)
        current = np.asarray(frame.wheel_currents_a, dtype=float)
        if self._prev is not None and frame.t_s > self._prev[0]:
            omega_dot = (omega - self._prev[1]) / (frame.t_s - self._prev[0])
        else:
            omega_dot = np.zeros_like(omega)
        self._prev = (frame.t_s, omega.copy())
        poses = np.asarray(frame.true_xyyaw, dtype=float).reshape(-1, 3)
        if not (np.all(np.isfinite(poses)) and np.all(np.isfinite(omega)) and np.all(np.isfinite(current))):
            # the last step of a diverged run: nothing to fit, keep the rows aligned with the run's
            n = len(poses)
            self.noslip_velocity_xy.append(np.full((n, 2), np.nan))
            self.wheel_force_xy.append(np.full((n, 2), np.nan))
            self.axle_outer.append(np.zeros((n, 2, 2)))
            self.wheel_count.append(np.zeros(n, dtype=np.int64))
            return
        sets = floor.wheels_under(poses, self._sizes) if len(poses) else []
        # The rim-speed fit uses only wheels well inside the footprint: a wheel at the edge may
        # have come under it during the last step (still spinning freely), or touch only partly.
        moved_m = np.zeros(len(poses))
        if self._prev_pose is not None and len(self._prev_pose) == len(poses):
            moved_m = np.hypot(*(poses[:, :2] - self._prev_pose[:, :2]).T)
        self._prev_pose = poses.copy()
        margin = r_w + moved_m
        inner = floor.wheels_under(poses, np.maximum(self._sizes - 2 * margin[:, None], 0.0)) if len(poses) else []
        n = len(poses)
        v_fit = np.full((n, 2), np.nan)
        force = np.zeros((n, 2))
        outer = np.zeros((n, 2, 2))
        count = np.zeros(n, dtype=np.int64)
        for i, idx in enumerate(sets):
            count[i] = len(idx)
            if len(idx) == 0:
                continue
            d = floor.wheel_drive_xy[idx]
            a = floor.wheel_axle_xy[idx]
            outer[i] = a.T @ a
            force[i] = d.T @ ((kt * current[idx] - zeta * omega[idx] - inertia * omega_dot[idx]) / r_w)
            fit = inner[i] if len(inner[i]) >= 3 else idx
            d_fit = floor.wheel_drive_xy[fit]
            rel = floor.wheel_xy[fit] - poses[i, :2]
            rows = np.column_stack([d_fit, d_fit[:, 0] * -rel[:, 1] + d_fit[:, 1] * rel[:, 0]])
            rim = r_w * omega[fit]
            if len(fit) >= 3 and np.linalg.matrix_rank(rows) == 3:
                v_fit[i] = np.linalg.lstsq(rows, rim, rcond=None)[0][:2]
            elif len(fit) >= 2 and np.linalg.matrix_rank(d_fit) == 2:
                v_fit[i] = np.linalg.lstsq(d_fit, rim, rcond=None)[0]
        self.noslip_velocity_xy.append(v_fit)
        self.wheel_force_xy.append(force)
        self.axle_outer.append(outer)
        self.wheel_count.append(count)

    def end(self, result: Any) -> None:
        pass

    def arrays(self) -> dict[str, np.ndarray]:
        return {
            "noslip_velocity_xy": np.asarray(self.noslip_velocity_xy, dtype=float),
            "wheel_force_xy": np.asarray(self.wheel_force_xy, dtype=float),
            "axle_outer": np.asarray(self.axle_outer, dtype=float),
            "wheel_count": np.asarray(self.wheel_count, dtype=np.int64),
        }


# ================================================================================================
# Metrics
# ================================================================================================
def _clean(v: Any) -> Any:
    """JSON-safe: NaN and inf become None, numpy scalars become Python numbers."""
    if isinstance(v, dict):
        return {k: _clean(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_clean(x) for x in v]
    if isinstance(v, np.generic):
        v = v.item()
    if isinstance(v, float) and not math.isfinite(v):
        return None
    return v


def _percentiles(x: np.ndarray) -> tuple[float | None, float | None, float | None]:
    x = np.asarray(x, dtype=float)
    x = x[np.isfinite(x)]
    if x.size == 0:
        return None, None, None
    return float(np.median(x)), float(np.percentile(x, 95)), float(x.max())


@dataclass
class EngineSeries:
    """Per-step signals of one run derived for the comparison; arrays (T, n) unless noted."""

    t_s: np.ndarray  # (T,)
    error_m: np.ndarray  # |B(t) - true|
    slip_m_per_s: np.ndarray
    slip_source: str
    traction_n: np.ndarray  # package side |m a + mu v + roller drag|
    traction_wheel_side_n: np.ndarray | None  # |sum_k d_k F_k| from currents and speeds
    traction_limit_n: np.ndarray  # (n,) mu_c m g
    no_wheels: np.ndarray  # bool


def engine_series(result: Any, capture: ContactCapture | None = None) -> EngineSeries:
    """Slip, traction demand and error of every package at every step of one run."""
    s: Scenario = result.context.scenario
    params = result.context.params
    t = np.asarray(result.t_s, dtype=float)
    n = len(s.packages)
    true_xy = result.true_xyyaw[..., :2]
    error = np.linalg.norm(result.reference_xy - true_xy, axis=-1)
    vel = np.asarray(result.velocity_xy, dtype=float).reshape(len(t), n, 2)
    cap = capture.arrays() if capture is not None and len(capture.wheel_count) == len(t) else None
    slip_diag = result.diagnostics.get("slip_m_per_s")
    if slip_diag is not None and np.shape(slip_diag) == (len(t), n):
        slip, source = np.asarray(slip_diag, dtype=float), "engine diagnostics slip_m_per_s"
    elif cap is not None:
        slip = np.linalg.norm(vel - cap["noslip_velocity_xy"], axis=-1)
        source = "rim-speed fit of the wheels under the true footprint (compare.ContactCapture)"
    else:
        slip, source = np.full((len(t), n), np.nan), "unavailable"
    mass = np.array([p.body.mass_kg for p in s.packages], dtype=float)
    if len(t) >= 2:
        acc = np.gradient(vel, t, axis=0)
    else:
        acc = np.zeros_like(vel)
    force = mass[None, :, None] * acc + params.friction.package_viscous_n_s_per_m * vel
    if cap is not None:
        force = force + params.wheel.roller_drag_n_s_per_m * np.einsum("tnij,tnj->tni", cap["axle_outer"], vel)
    traction = np.linalg.norm(force, axis=-1)
    wheel_side = np.linalg.norm(cap["wheel_force_xy"], axis=-1) if cap is not None else None
    limit = params.friction.contact_friction * mass * GRAVITY_M_PER_S2
    under = result.diagnostics.get("wheels_under_count")
    if under is not None and np.shape(under) == (len(t), n):
        no_wheels = np.asarray(under) == 0
    elif cap is not None:
        no_wheels = cap["wheel_count"] == 0
    else:
        no_wheels = np.asarray(result.wheels_under) == 0
    return EngineSeries(t, error, slip, source, traction, wheel_side, limit, no_wheels)


def _package_summary(series: EngineSeries, i: int, metrics: dict) -> dict:
    """One engine's numbers for package i: its own metrics plus slip and traction."""
    own = metrics["packages"][i]
    slip = series.slip_m_per_s[:, i][~series.no_wheels[:, i]]
    med, p95, smax = _percentiles(slip)
    ratio = series.traction_n[:, i] / series.traction_limit_n[i]
    out = {
        "convergence_time_s": own.get("convergence_time_s"),
        "rms_error_m": own.get("rms_error_m"),
        "final_error_m": own.get("final_error_m"),
        "path_rms_error_m": own.get("path_rms_error_m"),
        "final_path_error_m": own.get("final_path_error_m"),
        "yaw_drift_rad": own.get("yaw_drift_rad"),
        "time_without_wheels_s": own.get("time_without_wheels_s"),
        "slip_median_m_per_s": med,
        "slip_p95_m_per_s": p95,
        "slip_max_m_per_s": smax,
        "slip_source": series.slip_source,
        "traction_limit_n": float(series.traction_limit_n[i]),
        "traction_peak_n": float(np.max(series.traction_n[:, i])) if len(ratio) else None,
        "traction_peak_ratio": float(np.max(ratio)) if len(ratio) else None,
        "traction_fraction_above_limit": float(np.mean(ratio > 1.0)) if len(ratio) else None,
    }
    if series.traction_wheel_side_n is not None:
        w_ratio = series.traction_wheel_side_n[:, i] / series.traction_limit_n[i]
        out["traction_wheel_side_fraction_above_limit"] = float(np.mean(w_ratio > 1.0)) if len(w_ratio) else None
        out["traction_wheel_side_median_n"] = float(np.median(series.traction_wheel_side_n[:, i])) if len(w_ratio) else None
    out["traction_median_n"] = float(np.median(series.traction_n[:, i])) if len(ratio) else None
    return out


def position_distance(result_a: Any, result_b: Any) -> tuple[np.ndarray, np.ndarray]:
    """(t (T,), distance (T, n)) between the two runs' true positions over their common time span.

    Run B is linearly interpolated onto run A's steps (identical grids in practice: both runs
    step at the scenario's control period), so a run compared with itself gives exactly 0.
    """
    ta, tb = np.asarray(result_a.t_s, dtype=float), np.asarray(result_b.t_s, dtype=float)
    if len(ta) == 0 or len(tb) == 0:
        return np.zeros(0), np.zeros((0, result_a.true_xyyaw.shape[1] if result_a.true_xyyaw.ndim == 3 else 0))
    keep = ta <= tb[-1] + 1e-9
    t = ta[keep]
    xa = result_a.true_xyyaw[keep, :, :2]
    if len(ta) == len(tb) and np.array_equal(ta, tb):
        xb = result_b.true_xyyaw[:, :, :2]
    else:
        xb = np.stack([np.stack([np.interp(t, tb, result_b.true_xyyaw[:, i, k]) for k in range(2)], axis=-1) for i in range(xa.shape[1])], axis=1)
    return t, np.linalg.norm(xa - xb, axis=-1)


def run_labels(engine_a: str, engine_b: str, params_a: str, params_b: str) -> tuple[str, str]:
    """Names of the two runs in outputs and .rrd prefixes: the engine names, made distinct."""
    if engine_a != engine_b:
        return engine_a, engine_b
    if params_a != params_b:
        return f"{engine_a}_{params_a}", f"{engine_b}_{params_b}"
    return f"{engine_a}_a", f"{engine_b}_b"


def _default_labels(result_a: Any, result_b: Any) -> tuple[str, str]:
    return run_labels(result_a.context.engine, result_b.context.engine, result_a.context.params.name, result_b.context.params.name)


def compare_results(
    result_a: Any,
    result_b: Any,
    capture_a: ContactCapture | None = None,
    capture_b: ContactCapture | None = None,
    labels: tuple[str, str] | None = None,
) -> dict:
    """Comparison metrics of two runs of one scenario (A is the reference: the ideal engine).

    result_a, result_b: RunResult of the same scenario; capture_a/b: the ContactCapture recorders
    that ran with them (optional: without them slip comes only from engine diagnostics and the
    wheel-side traction is missing). labels: names of the runs in the output (default: engine
    names, made distinct). Returns a JSON-ready dict (see docs/compare.md).
    """
    s: Scenario = result_a.context.scenario
    if [p.body.name for p in result_b.context.scenario.packages] != [p.body.name for p in s.packages]:
        raise ValueError("the two results are not runs of the same scenario (packages differ)")
    la, lb = labels or _default_labels(result_a, result_b)
    if la == lb:
        raise ValueError(f"the two runs need distinct labels, got {la!r} twice")
    sa, sb = engine_series(result_a, capture_a), engine_series(result_b, capture_b)
    t_d, dist = position_distance(result_a, result_b)
    packages = []
    for i, spec in enumerate(s.packages):
        d = dist[:, i] if dist.size else np.zeros(0)
        packages.append(
            {
                "name": spec.body.name,
                "controller": spec.controller,
                "distance_rms_m": float(np.sqrt(np.mean(d**2))) if d.size else None,
                "distance_max_m": float(d.max()) if d.size else None,
                "distance_final_m": float(d[-1]) if d.size else None,
                la: _package_summary(sa, i, result_a.metrics),
                lb: _package_summary(sb, i, result_b.metrics),
            }
        )
    runs = {}
    for label, result in ((la, result_a), (lb, result_b)):
        m = result.metrics
        runs[label] = {
            "engine": result.context.engine,
            "parameter_set": result.context.params.name,
            "seed": result.context.seed,
            "min_clearance_m": m.get("min_clearance_m"),
            "collisions": m.get("collisions"),
            "aborted": m.get("aborted"),
            "diverged": m.get("diverged"),
            "metrics": m,
        }
    out = {
        "scenario": s.name,
        "labels": [la, lb],
        "seed": result_a.context.seed,
        "duration_s": s.duration_s,
        "compared_time_s": float(t_d[-1]) if len(t_d) else 0.0,
        "runs": runs,
        "packages": packages,
    }
    out["verdict"] = verdict(out, s)
    return _clean(out)


# --- plain-words conclusions ----------------------------------------------------------------------
def verdict(comparison: dict, scenario: Scenario) -> list[dict]:
    """Each conclusion of run A (the ideal model) and whether run B (real contact) keeps it.

    Claims: a tracked package "converges" (its convergence time exists), "delivers" (it ends
    within the convergence tolerance of the end of its plan), the run "avoids" collisions (only
    when there are two bodies to collide). ``survives`` is None when A does not make the claim.
    """
    la, lb = comparison["labels"]
    runs = comparison["runs"]
    tol = scenario.convergence_tolerance_m
    claims = []
    b_stopped = runs[lb].get("aborted")

    def fmt_t(v: float | None) -> str:
        return "never" if v is None else f"at {v:.2f} s"

    for spec, pkg in zip(scenario.packages, comparison["packages"]):
        if spec.trajectory is None:
            continue
        a, b = pkg[la], pkg[lb]
        conv_a, conv_b = a["convergence_time_s"] is not None, b["convergence_time_s"] is not None and not b_stopped
        claims.append(
            {
                "claim": "converges",
                "subject": pkg["name"],
                la: conv_a,
                lb: conv_b,
                "survives": (conv_b if conv_a else None),
                "text": f"{pkg['name']} converges {fmt_t(a['convergence_time_s'])} on {la}, {fmt_t(b['convergence_time_s']) if not b_stopped else 'never (run stopped)'} on {lb}",
                "figure": "error",
            }
        )
        fin_a = a["final_error_m"] is not None and a["final_error_m"] < tol
        fin_b = b["final_error_m"] is not None and b["final_error_m"] < tol and not b_stopped
        claims.append(
            {
                "claim": "delivers",
                "subject": pkg["name"],
                la: fin_a,
                lb: fin_b,
                "survives": (fin_b if fin_a else None),
                "text": f"{pkg['name']} ends {_m(a['final_error_m'])} from the end of its plan on {la}, {_m(b['final_error_m'])} on {lb} (tolerance {tol:g} m)",
                "figure": "paths",
            }
        )
    if runs[la].get("min_clearance_m") is not None:
        av_a = runs[la]["collisions"] == 0
        av_b = runs[lb]["collisions"] == 0 and not b_stopped
        claims.append(
            {
                "claim": "avoids",
                "subject": "run",
                la: av_a,
                lb: av_b,
                "survives": (av_b if av_a else None),
                "text": f"{runs[la]['collisions']} collision(s) and min clearance {_m(runs[la]['min_clearance_m'])} on {la}; "
                f"{runs[lb]['collisions']} collision(s) and min clearance {_m(runs[lb]['min_clearance_m'])} on {lb}",
                "figure": "error",
            }
        )
    return claims


def _m(v: float | None) -> str:
    return "-" if v is None else f"{v:.3f} m"


# ================================================================================================
# Figures
# ================================================================================================
FIGURES = ("paths", "error", "slip")


def figure_paths(result_a: Any, result_b: Any, labels: tuple[str, str]) -> Canvas:
    """XY paths of both runs over the planned trajectories, obstacles filled."""

    s: Scenario = result_a.context.scenario
    canvas = Canvas(900, 820)
    plans = [p.trajectory.polyline(400) if p.trajectory is not None else None for p in s.packages]
    xs = [result_a.true_xyyaw[..., 0], result_b.true_xyyaw[..., 0]] + [pl[:, 0] for pl in plans if pl is not None]
    ys = [result_a.true_xyyaw[..., 1], result_b.true_xyyaw[..., 1]] + [pl[:, 1] for pl in plans if pl is not None]
    for o in s.obstacles:
        xs.append(np.array([o.start_xyyaw[0] - o.length_m, o.start_xyyaw[0] + o.length_m]))
        ys.append(np.array([o.start_xyyaw[1] - o.length_m, o.start_xyyaw[1] + o.length_m]))
    ax = Axes(canvas, (100, 50, 870, 740), _finite_range(*xs), _finite_range(*ys), equal=True)
    ax.frame(f"{s.name}: XY paths", "X [M]", "Y [M]")
    for o in s.obstacles:
        ax.polygon(rectangle_corners(np.asarray(o.start_xyyaw, float), np.array([o.length_m, o.width_m])), OBSTACLE_COLOUR)
    for plan in plans:
        if plan is not None:
            ax.line(plan[:, 0], plan[:, 1], PLAN_COLOUR, 2, dash_px=8)
    for result, colour in ((result_a, ENGINE_COLOURS[0]), (result_b, ENGINE_COLOURS[1])):
        for i, spec in enumerate(s.packages):
            xy = result.true_xyyaw[:, i, :2]
            if len(xy) == 0:
                continue
            ax.line(xy[:, 0], xy[:, 1], colour, 2)
            start = ax.to_px(xy[0, 0], xy[0, 1])
            canvas.fill_rect(int(start[0]) - 4, int(start[1]) - 4, int(start[0]) + 5, int(start[1]) + 5, colour)
            end = rectangle_corners(result.true_xyyaw[-1, i], np.array([spec.body.length_m, spec.body.width_m]))
            ax.line(np.append(end[:, 0], end[0, 0]), np.append(end[:, 1], end[0, 1]), colour, 2)
    avoid = [result_a.true_xyyaw[..., :2], result_b.true_xyyaw[..., :2]] + [pl for pl in plans if pl is not None]
    ax.legend(
        [(labels[0], ENGINE_COLOURS[0]), (labels[1], ENGINE_COLOURS[1]), ("plan", PLAN_COLOUR)] + ([("obstacle", OBSTACLE_COLOUR)] if s.obstacles else []),
        avoid,
    )
    canvas.text(100, 790, "squares: start; outlines: final footprint; dashed: planned path")
    return canvas


def _panel_boxes(n_rows: int, n_cols: int, width: int, row_height: int, top: int = 50) -> list[list[tuple[int, int, int, int]]]:
    col_w = width // n_cols
    return [
        [(c * col_w + 100, top + r * row_height, (c + 1) * col_w - 30, top + r * row_height + row_height - 90) for c in range(n_cols)] for r in range(n_rows)
    ]


def figure_error(result_a: Any, result_b: Any, sa: EngineSeries, sb: EngineSeries, labels: tuple[str, str]) -> Canvas:
    """|B(t) - true| against time for both runs, one panel per package, plus clearance if any."""
    s: Scenario = result_a.context.scenario
    has_clearance = np.any(np.isfinite(result_a.clearance_m)) or np.any(np.isfinite(result_b.clearance_m))
    rows = len(s.packages) + int(bool(has_clearance))
    row_h = 300
    canvas = Canvas(1000, 50 + rows * row_h)
    boxes = _panel_boxes(rows, 1, 1000, row_h)
    legend = [(labels[0], ENGINE_COLOURS[0]), (labels[1], ENGINE_COLOURS[1])]
    t_range = _finite_range(sa.t_s, sb.t_s)
    for i, spec in enumerate(s.packages):
        ax = Axes(canvas, boxes[i][0], t_range, _finite_range(sa.error_m[:, i], sb.error_m[:, i], floor_zero=True))
        ax.frame(f"{spec.body.name}: tracking error |B(t) - true|", "TIME [S]", "ERROR [M]")
        ax.line(np.array(t_range), np.full(2, s.convergence_tolerance_m), LIMIT_COLOUR, 1, dash_px=6)
        ax.line(sa.t_s, sa.error_m[:, i], ENGINE_COLOURS[0], 2)
        ax.line(sb.t_s, sb.error_m[:, i], ENGINE_COLOURS[1], 2)
        ax.legend(
            legend + [(f"tolerance {s.convergence_tolerance_m:g} m", LIMIT_COLOUR)],
            [np.column_stack([sa.t_s, sa.error_m[:, i]]), np.column_stack([sb.t_s, sb.error_m[:, i]])],
        )
    if has_clearance:
        ca, cb = np.asarray(result_a.clearance_m, float), np.asarray(result_b.clearance_m, float)
        ax = Axes(canvas, boxes[-1][0], t_range, _finite_range(ca, cb, floor_zero=True))
        ax.frame("min clearance between bodies (0 = collision)", "TIME [S]", "CLEARANCE [M]")
        ax.line(np.array(t_range), np.zeros(2), LIMIT_COLOUR, 1, dash_px=6)
        ax.line(result_a.t_s, ca, ENGINE_COLOURS[0], 2)
        ax.line(result_b.t_s, cb, ENGINE_COLOURS[1], 2)
        ax.legend(legend, [np.column_stack([result_a.t_s, ca]), np.column_stack([result_b.t_s, cb])])
    return canvas


def figure_slip(result_a: Any, sa: EngineSeries, sb: EngineSeries, labels: tuple[str, str]) -> Canvas:
    """Per package: slip speed against time (left), traction demand / friction limit (right)."""
    s: Scenario = result_a.context.scenario
    rows, row_h = len(s.packages), 300
    canvas = Canvas(1400, 50 + rows * row_h)
    boxes = _panel_boxes(rows, 2, 1400, row_h)
    legend = [(labels[0], ENGINE_COLOURS[0]), (labels[1], ENGINE_COLOURS[1])]
    t_range = _finite_range(sa.t_s, sb.t_s)
    for i, spec in enumerate(s.packages):
        ax = Axes(canvas, boxes[i][0], t_range, _finite_range(sa.slip_m_per_s[:, i], sb.slip_m_per_s[:, i], floor_zero=True))
        ax.frame(f"{spec.body.name}: slip |v - v no-slip|", "TIME [S]", "SLIP [M/S]")
        ax.line(sa.t_s, sa.slip_m_per_s[:, i], ENGINE_COLOURS[0], 2)
        ax.line(sb.t_s, sb.slip_m_per_s[:, i], ENGINE_COLOURS[1], 2)
        ax.legend(legend, [np.column_stack([sa.t_s, sa.slip_m_per_s[:, i]]), np.column_stack([sb.t_s, sb.slip_m_per_s[:, i]])])
        ra, rb = sa.traction_n[:, i] / sa.traction_limit_n[i], sb.traction_n[:, i] / sb.traction_limit_n[i]
        # the ratio spikes where a wheel set changes; clip the axis at the 99th percentile so the body shows
        finite = np.concatenate([ra[np.isfinite(ra)], rb[np.isfinite(rb)], [1.0]])
        top = float(max(1.2, np.percentile(finite, 99) * 1.1))
        ax = Axes(canvas, boxes[i][1], t_range, (0.0, top))
        ax.frame(f"{spec.body.name}: traction demand / (MU_C M G)", "TIME [S]", "RATIO [-]")
        ax.line(np.array(t_range), np.ones(2), LIMIT_COLOUR, 2, dash_px=6)
        ax.line(sa.t_s, ra, ENGINE_COLOURS[0], 2)
        ax.line(sb.t_s, rb, ENGINE_COLOURS[1], 2)
        ax.legend(legend + [("friction limit", LIMIT_COLOUR)], [np.column_stack([sa.t_s, np.minimum(ra, top)]), np.column_stack([sb.t_s, np.minimum(rb, top)])])
    return canvas


# ================================================================================================
# Report
# ================================================================================================
def machine_info() -> dict:
    """Where the numbers were measured: platform, CPU model (/proc/cpuinfo), core count."""
    cpu = platform.processor() or "unknown"
    try:
        with open("/proc/cpuinfo", encoding="utf-8", errors="replace") as f:
            for line in f:
                if line.lower().startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return {"platform": platform.platform(), "python": platform.python_version(), "cpu": cpu, "cores": os.cpu_count()}


def _f(v: Any, digits: int = 3) -> str:
    if v is None:
        return "-"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, float):
        return f"{v:.{digits}f}"
    return str(v)


def _pct(v: float | None) -> str:
    return "-" if v is None else f"{100 * v:.0f}%"


def verdict_sentence(comparison: dict) -> str:
    """One plain sentence on whether the reference run's conclusions survive."""
    la, lb = comparison["labels"]
    made = [c for c in comparison["verdict"] if c["survives"] is not None]
    lost = [c for c in made if not c["survives"]]
    if not made:
        return f"The {la} run reaches none of the conclusions checked (converges, delivers, avoids), so there is nothing for {lb} to confirm."
    if not lost:
        return f"Yes: every conclusion of the {la} model ({', '.join(sorted({c['claim'] for c in made}))}) survives on {lb}."
    kept = [c for c in made if c["survives"]]
    text = f"No: on {lb}, " + "; ".join(
        f"{c['subject']} no longer {c['claim'][:-1]}s" if c["subject"] != "run" else "the run no longer avoids collisions" for c in lost
    )
    if kept:
        text += "; still holding: " + ", ".join(f"{c['subject']} {c['claim']}" for c in kept)
    return text + "."


def report_markdown(comparison: dict, figures: dict[str, str], scenario: Scenario) -> str:
    la, lb = comparison["labels"]
    runs = comparison["runs"]
    lines = [
        f"# {comparison['scenario']}: {la} vs {lb}",
        "",
        f"{scenario.description}".strip(),
        "",
        (
            f"Parameter set `{runs[la]['parameter_set']}`"
            + (f" on {la}, `{runs[lb]['parameter_set']}` on {lb}" if runs[lb]["parameter_set"] != runs[la]["parameter_set"] else "")
            + f", seed {comparison['seed']}, {comparison['duration_s']:g} s; same controllers and camera on both engines. "
            f"Measured {comparison.get('date', '-')} on {comparison.get('machine', {}).get('cpu', '-')} ({comparison.get('machine', {}).get('cores', '-')} cores)."
        ),
        "",
        "## Does the ideal model's conclusion survive real contact?",
        "",
        verdict_sentence(comparison),
        "",
    ]
    for c in comparison["verdict"]:
        status = "not claimed by the ideal run" if c["survives"] is None else ("survives" if c["survives"] else "**does not survive**")
        fig = figures.get(c["figure"])
        lines.append(f"- {c['subject']} {c['claim']}: {status}. {c['text']}." + (f" See [{c['figure']}]({fig})." if fig else ""))
    for label in (la, lb):
        if runs[label].get("aborted"):
            lines.append(f"- The {label} run stopped: {runs[label]['aborted']}.")
    lines.append("")
    for pkg in comparison["packages"]:
        a, b = pkg[la], pkg[lb]
        why = (
            f"{pkg['name']}: the {la} run asks the wheels for more force than friction can give (mu_c m g = {a['traction_limit_n']:.1f} N) "
            f"{_pct(a['traction_fraction_above_limit'])} of the time (peak {_f(a['traction_peak_ratio'], 1)}x); "
            f"on {lb} the package slips by {_f(b['slip_median_m_per_s'])} m/s (median), {_f(b['slip_p95_m_per_s'])} m/s (95th percentile), "
            f"and the two engines' positions differ by {_f(pkg['distance_rms_m'])} m RMS, {_f(pkg['distance_max_m'])} m at most."
        )
        lines.append(why + (f" See [slip]({figures['slip']})." if "slip" in figures else ""))
        lines.append("")
    lines += ["## Per package", "", f"| package | metric | {la} | {lb} |", "|---|---|---:|---:|"]
    rows = [
        ("convergence time [s]", "convergence_time_s", 2),
        ("rms tracking error [m]", "rms_error_m", 3),
        ("final error [m]", "final_error_m", 3),
        ("rms path error [m]", "path_rms_error_m", 3),
        ("yaw drift [rad]", "yaw_drift_rad", 3),
        ("time with no wheel under it [s]", "time_without_wheels_s", 2),
        ("slip median [m/s]", "slip_median_m_per_s", 3),
        ("slip 95th percentile [m/s]", "slip_p95_m_per_s", 3),
        ("traction demand median [N]", "traction_median_n", 1),
        ("traction demand peak / limit [-]", "traction_peak_ratio", 2),
    ]
    for pkg in comparison["packages"]:
        a, b = pkg[la], pkg[lb]
        lines.append(f"| {pkg['name']} | distance between the two runs [m] | rms {_f(pkg['distance_rms_m'])} | max {_f(pkg['distance_max_m'])} |")
        for title, key, digits in rows:
            lines.append(f"| {pkg['name']} | {title} | {_f(a.get(key), digits)} | {_f(b.get(key), digits)} |")
        lines.append(
            f"| {pkg['name']} | time above the friction limit | {_pct(a['traction_fraction_above_limit'])} | {_pct(b['traction_fraction_above_limit'])} |"
        )
        if "traction_wheel_side_fraction_above_limit" in a:
            lines.append(
                f"| {pkg['name']} | same, force from wheel currents (eq. 3) | {_pct(a.get('traction_wheel_side_fraction_above_limit'))} | {_pct(b.get('traction_wheel_side_fraction_above_limit'))} |"
            )
    lines += [
        "",
        "## Run",
        "",
        f"| metric | {la} | {lb} |",
        "|---|---:|---:|",
        f"| min clearance [m] | {_f(runs[la]['min_clearance_m'])} | {_f(runs[lb]['min_clearance_m'])} |",
        f"| collisions | {_f(runs[la]['collisions'])} | {_f(runs[lb]['collisions'])} |",
        f"| wall time [s] | {_f(runs[la]['metrics'].get('wall_time_s'), 2)} | {_f(runs[lb]['metrics'].get('wall_time_s'), 2)} |",
        f"| stopped | {runs[la]['aborted'] or 'no'} | {runs[lb]['aborted'] or 'no'} |",
        "",
        "## Figures",
        "",
    ]
    captions = {
        "paths": "XY paths of both engines over the planned trajectory (dashed).",
        "error": "Tracking error against time (and clearance, when there are bodies to collide).",
        "slip": "Slip against time (left) and traction demand over the friction limit mu_c m g (right).",
    }
    for key, fig in figures.items():
        lines += [f"{captions.get(key, key)}", "", f"![{key}]({fig})", ""]
    slip_sources = sorted({pkg[lb]["slip_source"] for pkg in comparison["packages"]})
    lines += [
        "## How the numbers are made",
        "",
        (
            f"Slip on {lb}: {', '.join(slip_sources)}. Traction demand: |m a + mu v + roller drag| of the true motion, "
            "against mu_c m g (see omnitwin/compare.py). Distance: between the two engines' true package centres at the same control steps."
        ),
        "",
    ]
    return "\n".join(lines)


# ================================================================================================
# Running
# ================================================================================================
@dataclass
class ComparisonFiles:
    json: Path
    markdown: Path
    figures: dict[str, Path]
    rrd: Path | None


def compare_scenario(
    scenario: Scenario,
    out_dir: Path,
    params_name: str | None = None,
    engines: tuple[str, str] = DEFAULT_ENGINES,
    record: bool = True,
    record_hz: float = 50.0,
    params: tuple[Any, Any] | None = None,
    progress: Any = None,
    stop_requested: Any = None,
) -> tuple[dict, ComparisonFiles]:
    """Run the scenario on both engines (same seed, same controllers) and write every output file.

    params_name: parameter set for both runs (default: the scenario's own); params: explicit
    (ConveyorParams, ConveyorParams) per run instead (tests: a different set stands in for
    MuJoCo). Returns the comparison dict and the paths written.
    """

    if params is None:
        p = parameter_set(params_name or scenario.parameter_set)
        params = (p, p)
    engine_a, engine_b = engines
    labels = run_labels(engine_a, engine_b, params[0].name, params[1].name)
    stem = f"{scenario.name}.compare"
    rrd = None
    recorders_a: list[Any] = []
    recorders_b: list[Any] = []
    if record:
        prefixes = tuple(f"/{x}" for x in labels)
        rrd = RrdFile(
            out_dir / f"{stem}.rrd",
            recording_id(scenario.name, "+".join(labels), scenario.seed),
            default_blueprint(scenario, prefixes),
            f"{scenario.name}: {labels[0]} vs {labels[1]}, seed {scenario.seed}",
        )
        recorders_a.append(RerunRecorder(rrd.path, record_hz, prefixes[0], file=rrd))
        recorders_b.append(RerunRecorder(rrd.path, record_hz, prefixes[1], file=rrd))
    try:
        cap_a, cap_b = ContactCapture(), ContactCapture()
        results = []
        for engine, p, cap, recs, label in ((engine_a, params[0], cap_a, recorders_a, labels[0]), (engine_b, params[1], cap_b, recorders_b, labels[1])):
            prog = progress(f"{scenario.name}/{label}") if progress is not None else None
            results.append(run_scenario(scenario, engine, (cap, *recs), progress=prog, params=p, stop_requested=stop_requested))
        if rrd is not None:
            rrd.close()
    except BaseException:
        if rrd is not None:
            rrd.discard()
        raise
    result_a, result_b = results
    comparison = compare_results(result_a, result_b, cap_a, cap_b, labels)
    comparison["date"] = _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds")
    comparison["machine"] = machine_info()
    sa, sb = engine_series(result_a, cap_a), engine_series(result_b, cap_b)
    canvases = {
        "paths": figure_paths(result_a, result_b, labels),
        "error": figure_error(result_a, result_b, sa, sb, labels),
        "slip": figure_slip(result_a, sa, sb, labels),
    }
    figure_paths_out = {}
    for key, canvas in canvases.items():
        path = out_dir / f"{stem}.{key}.png"
        write_atomic(path, canvas.png())
        figure_paths_out[key] = path
    comparison["figures"] = {k: v.name for k, v in figure_paths_out.items()}
    if rrd is not None:
        comparison["recording"] = rrd.path.name
    json_path, md_path = out_dir / f"{stem}.json", out_dir / f"{stem}.md"
    write_json_atomic(json_path, comparison)
    write_atomic(md_path, report_markdown(comparison, comparison["figures"], scenario).encode())
    return comparison, ComparisonFiles(json_path, md_path, figure_paths_out, rrd.path if rrd is not None else None)


def summary_markdown(rows: Sequence[tuple[str, dict, str]], date: str, machine: dict) -> str:
    """rows: (parameter set, comparison, link to its report)."""
    la, lb = rows[0][1]["labels"] if rows else DEFAULT_ENGINES
    lines = [
        "# omnitwin compare --all",
        "",
        f"Measured {date} on {machine['platform']}, CPU {machine['cpu']}, {machine['cores']} cores (Python {machine['python']}).",
        "",
        f"| scenario | params | package | conv. {la} [s] | conv. {lb} [s] | distance rms / max [m] | slip {lb} median / p95 [m/s] | time over friction limit ({la}) | collisions {la} / {lb} | conclusions survive? | report |",
        "|---|---|---|---:|---:|---:|---:|---:|---:|---|---|",
    ]
    for pset, c, link in rows:
        la, lb = c["labels"]
        runs = c["runs"]
        made = [v for v in c["verdict"] if v["survives"] is not None]
        survive = (
            "-"
            if not made
            else ("yes" if all(v["survives"] for v in made) else "no: " + ", ".join(f"{v['subject']} {v['claim']}" for v in made if not v["survives"]))
        )
        for pkg in c["packages"]:
            a, b = pkg[la], pkg[lb]
            lines.append(
                f"| {c['scenario']} | {pset} | {pkg['name']} | {_f(a['convergence_time_s'], 2)} | {_f(b['convergence_time_s'], 2)} | "
                f"{_f(pkg['distance_rms_m'])} / {_f(pkg['distance_max_m'])} | {_f(b['slip_median_m_per_s'])} / {_f(b['slip_p95_m_per_s'])} | "
                f"{_pct(a['traction_fraction_above_limit'])} | {_f(runs[la]['collisions'])} / {_f(runs[lb]['collisions'])} | {survive} | [report]({link}) |"
            )
    return "\n".join(lines) + "\n"


def paper_scenarios(root: Path) -> list[Path]:
    return sorted((root / "scenarios" / "paper").glob("*.toml"))
