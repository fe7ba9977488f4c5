"""What the camera saw (model "camera"): each camera's frames at a reduced rate, JPEG-encoded,
with the detected markers' outlines and package names drawn over them by the viewer.

Decimated by simulated time as the series are (:mod:`.series`): a frame is kept when
``floor(t * CAMERA_RECORD_HZ)`` differs from the last kept one's. JPEG (OpenCV's encoder, quality
JPEG_QUALITY) keeps a 592 x 592 frame near 40 kB instead of 1 MB raw.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import cv2
import numpy as np
import rerun as rr

from omnitwin.io.recording.paths import TIMELINE_STEP, TIMELINE_TIME, Paths

if TYPE_CHECKING:
    from omnitwin.sim.runner import StepFrame

CAMERA_RECORD_HZ = 5.0
JPEG_QUALITY = 80
OUTLINE_COLOUR = (40, 230, 90)


class CameraImages:
    """Sends the camera frames of a run's steps (StepFrame.camera_frame) to a recording stream."""

    def __init__(self, rec: rr.RecordingStream, paths: Paths, names: list[str], record_hz: float = CAMERA_RECORD_HZ) -> None:
        self.rec, self.paths, self.names, self.record_hz = rec, paths, names, record_hz
        self._last_bucket: int | None = None

    def offer(self, frame: StepFrame) -> None:
        shot = frame.camera_frame
        if shot is None:
            return
        bucket = math.floor(frame.t_s * self.record_hz + 1e-9)
        if bucket == self._last_bucket:
            return
        self._last_bucket = bucket
        self.rec.set_time(TIMELINE_STEP, sequence=frame.step)
        self.rec.set_time(TIMELINE_TIME, duration=frame.t_s)
        for image, found in zip(shot.images, shot.detections, strict=True):
            root = self.paths.camera(found.camera)
            ok, jpeg = cv2.imencode(".jpg", cv2.cvtColor(image, cv2.COLOR_RGB2BGR), [cv2.IMWRITE_JPEG_QUALITY, JPEG_QUALITY])
            if ok:
                self.rec.log(f"{root}/image", rr.EncodedImage(contents=jpeg.tobytes(), media_type="image/jpeg"))
            outlines = [np.vstack([c, c[:1]]) for c in found.corners_px]
            labels = [self.names[i] for i in found.ids]
            self.rec.log(f"{root}/detections", rr.LineStrips2D(outlines, colors=OUTLINE_COLOUR, labels=labels, radii=1.0))
