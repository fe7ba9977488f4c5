"""The overhead camera: the only thing controllers see is a package's measured planar pose.

Frames are taken at ``rate_hz`` (every control step when 0) and carry Gaussian noise on x and y
(standard deviation ``noise_std_m``), drawn once per frame from the run's seeded generator, and
on yaw (``yaw_noise_std_deg``). The yaw noise is drawn only when its std is > 0 and after the xy
draw of the same frame, so a scenario without it keeps its random stream exactly.
A controller at time t gets the newest frame taken at or before t - latency_s; before the first
such frame exists it gets the first frame (the camera saw the start pose).

During a dropout no frame is taken. Policy "hold": the controller keeps getting the last frame.
Policy "predict": the last frame extrapolated to the present at the velocity between the last
two frames (a constant-velocity predictor: it also bridges latency and the gaps between frames
of a slow camera; with noisy frames it extrapolates the noise too).
"""

from __future__ import annotations

from collections import deque

import numpy as np

from omnitwin.scenario.schema import SensingSpec


class Camera:
    def __init__(self, spec: SensingSpec, control_period_s: float, rng: np.random.Generator) -> None:
        self.spec = spec
        self.rng = rng
        self.frame_period_s = 1.0 / spec.rate_hz if spec.rate_hz > 0 else control_period_s
        self._next_frame_s = 0.0
        self._frames: deque[tuple[float, np.ndarray]] = deque()
        self._previous_delivered: tuple[float, np.ndarray] | None = None
        self._eps = 1e-9 * control_period_s

    def in_dropout(self, t_s: float) -> bool:
        return any(start - self._eps <= t_s < start + length - self._eps for start, length in self.spec.dropouts_s)

    def measure(self, t_s: float, true_xyyaw: np.ndarray) -> np.ndarray:
        """(n, 3) measured poses at control time t_s, given the (n, 3) true poses now."""
        if t_s + self._eps >= self._next_frame_s:
            if not self.in_dropout(t_s) or not self._frames:
                frame = true_xyyaw.copy()
                if self.spec.noise_std_m > 0:
                    frame[:, :2] += self.rng.normal(0.0, self.spec.noise_std_m, size=(len(frame), 2))
                if self.spec.yaw_noise_std_deg > 0:
                    frame[:, 2] += self.rng.normal(0.0, np.radians(self.spec.yaw_noise_std_deg), size=len(frame))
                self._frames.append((t_s, frame))
            while self._next_frame_s <= t_s + self._eps:
                self._next_frame_s += self.frame_period_s
        cutoff = t_s - self.spec.latency_s + self._eps
        while len(self._frames) > 1 and self._frames[1][0] <= cutoff:
            self._previous_delivered = self._frames.popleft()
        taken_s, frame = self._frames[0]
        frame = frame.copy()
        stale_s = t_s - taken_s
        if self.spec.dropout_policy == "predict" and self._previous_delivered is not None and stale_s > self._eps:
            t0, f0 = self._previous_delivered
            if taken_s > t0:
                frame[:, :2] += (frame[:, :2] - f0[:, :2]) / (taken_s - t0) * stale_s
        return frame
