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

Model "camera" (omnitwin/sim/vision): the frames come from a :class:`FrameSource` (rendered,
detected) instead of the noise above, stamped at the start of their exposure, with latency
exposure_s + processing_s. A package the source missed (a NaN row) is a dropout of that package
alone, under the same policy: "hold" fills it with its value in the previous frame, "predict" with
that value moved on at the velocity between the previous two frames; before any frame exists the
camera saw the start pose, as above.
"""

from __future__ import annotations

from collections import deque
from typing import Protocol

import numpy as np

from omnitwin.scenario.schema import Scenario, SensingSpec


class FrameSource(Protocol):
    def observe(self, true_xyyaw: np.ndarray) -> None: ...
    def frame(self, t_s: float, true_xyyaw: np.ndarray) -> tuple[float, np.ndarray]: ...
    def metrics(self) -> dict: ...
    def close(self) -> None: ...


class Camera:
    def __init__(self, spec: SensingSpec, control_period_s: float, rng: np.random.Generator, source: FrameSource | None = None) -> None:
        self.spec = spec
        self.rng = rng
        self.source = source
        self.latency_s = spec.latency_s if source is None else spec.exposure_s + spec.processing_s
        self.frame_taken = None  # the source's frame taken by the last measure() call, or None (for recorders)
        self._taken: deque[tuple[float, np.ndarray]] = deque(maxlen=2)  # the newest two frames, delivered or not
        self.frame_period_s = 1.0 / spec.rate_hz if spec.rate_hz > 0 else control_period_s
        self._next_frame = 0  # the next frame's index: it is taken at index x frame_period_s (a product: no drift over a long run)
        self._frames: deque[tuple[float, np.ndarray]] = deque()
        self._previous_delivered: tuple[float, np.ndarray] | None = None
        self._eps = 1e-9 * control_period_s
        # every control step's frame, delivered at once (a frame per step, no latency, no dropouts,
        # no frame source): measure() is then noisy() of the true poses (measure_many skips the queue)
        self.direct = source is None and spec.rate_hz <= 0 and self.latency_s == 0 and not spec.dropouts_s

    def in_dropout(self, t_s: float) -> bool:
        return any(start - self._eps <= t_s < start + length - self._eps for start, length in self.spec.dropouts_s)

    def measure(self, t_s: float, true_xyyaw: np.ndarray) -> np.ndarray:
        """(n, 3) measured poses at control time t_s, given the (n, 3) true poses now."""
        self.frame_taken = None
        if t_s + self._eps >= self._next_frame * self.frame_period_s:
            if not self.in_dropout(t_s) or not self._frames:
                self._frames.append(self._take(t_s, true_xyyaw))
            elif self.source is not None:
                self.source.observe(true_xyyaw)
            while self._next_frame * self.frame_period_s <= t_s + self._eps:
                self._next_frame += 1
        elif self.source is not None:
            self.source.observe(true_xyyaw)
        cutoff = t_s - self.latency_s + self._eps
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

    def _take(self, t_s: float, true_xyyaw: np.ndarray) -> tuple[float, np.ndarray]:
        if self.source is None:
            return t_s, self.noisy(true_xyyaw)
        taken_s, frame = self.source.frame(t_s, true_xyyaw)
        self.frame_taken = getattr(self.source, "last_frame", None)
        missed = ~np.isfinite(frame[:, 0])
        if missed.any():
            frame = frame.copy()
            frame[missed] = self._fill(taken_s, missed, true_xyyaw)
        self._taken.append((taken_s, frame))
        return taken_s, frame

    def noisy(self, true_xyyaw: np.ndarray) -> np.ndarray:
        """A Gaussian frame of the (n, 3) true poses: its noise drawn from the run's generator."""
        frame = true_xyyaw.copy()
        if self.spec.noise_std_m > 0:
            frame[:, :2] += self.rng.normal(0.0, self.spec.noise_std_m, size=(len(frame), 2))
        if self.spec.yaw_noise_std_deg > 0:
            frame[:, 2] += self.rng.normal(0.0, np.radians(self.spec.yaw_noise_std_deg), size=len(frame))
        return frame

    def _fill(self, taken_s: float, missed: np.ndarray, true_xyyaw: np.ndarray) -> np.ndarray:
        """The missed packages' rows of a new frame: a per-package dropout (module docstring)."""
        if not self._taken:
            return true_xyyaw[missed]
        t1, f1 = self._taken[-1]
        held = f1[missed]
        if self.spec.dropout_policy == "predict" and len(self._taken) > 1:
            t0, f0 = self._taken[0]
            if t1 > t0:
                held = held.copy()
                held[:, :2] += (f1[missed, :2] - f0[missed, :2]) / (t1 - t0) * (taken_s - t1)
        return held

    def metrics(self) -> dict | None:
        """The camera model's statistics (the ``camera`` section of the metrics), or None."""
        return None if self.source is None else self.source.metrics()

    def close(self) -> None:
        if self.source is not None:
            self.source.close()


def measure_many(cameras: list[Camera], times_s: np.ndarray, true_xyyaw: np.ndarray) -> np.ndarray:
    """(R, n, 3) measured poses of R cameras at their times (R,), given the (R, n, 3) true poses:
    each camera's measure(); a direct one's (a noise-free one: the true poses) without its queue."""
    measured = true_xyyaw.copy()
    for j, camera in enumerate(cameras):
        if not camera.direct:
            measured[j] = camera.measure(float(times_s[j]), true_xyyaw[j])
        else:
            camera.frame_taken = None
            if camera.spec.noise_std_m > 0 or camera.spec.yaw_noise_std_deg > 0:
                measured[j] = camera.noisy(true_xyyaw[j])
    return measured


def make_camera(scenario: Scenario, rng: np.random.Generator, plant: object = None) -> Camera:
    """The scenario's camera: Gaussian, or rendered and detected (model "camera"; on the twin,
    ``plant``'s own scene is rendered: omnitwin/sim/vision/scene.py)."""
    source = None
    if scenario.sensing.model == "camera":
        from omnitwin.sim.vision.pipeline import VisionSource  # noqa: PLC0415  (OpenCV and the renderer load only for camera runs)

        source = VisionSource(scenario, rng, plant)
    return Camera(scenario.sensing, scenario.control_period_s, rng, source)
