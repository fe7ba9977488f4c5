"""Marker detection with OpenCV's aruco module, and the planar pose from a marker's corners.

A detected marker's four corners are back-projected through the pinhole model onto the plane of
its box's label (:meth:`omnitwin.model.optics.CameraPose.back_project`): the package's centre is
their mean, its yaw the mean direction of the marker's two x edges and two y edges. The marker is
not symmetric, so the yaw is unambiguous over the full turn (a plain box leaves it ambiguous by
180 degrees).

Two refinements of the corners, one for each job (measured on 64 markers at 16 mm per pixel,
half aligned with the image axes, half at random yaw, 2026-12-17):

- yaw from OpenCV's contour refinement (lines fitted to the contour): yaw p95 0.22 degrees
  aligned, 0.78 at random yaw (gradient refinement: 0.54 and 2.3);
- the centre from those corners refined again on the image gradient (``cv2.cornerSubPix``):
  mean error 1.8 mm aligned and 1.3 mm at random yaw. Contour corners alone give 0.6 mm at random
  yaw but 5.0 mm when the marker's edges run along pixel rows: the contour then sits on whole
  pixels, and a box on a conveyor is mostly aligned with a camera mounted square to it.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from omnitwin.model.optics import CameraPose

SUBPIX_WINDOW = (3, 3)  # half-size [px]: inside the smallest marker cell of the default rig (3.4 px)
SUBPIX_CRITERIA = (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_COUNT, 40, 0.001)


@dataclass(frozen=True)
class Detections:
    """One camera's detections in one frame: (k,) ids and (k, 4, 2) corners [px] (OpenCV's order:
    the marker image's top-left, top-right, bottom-right, bottom-left), contour-refined (for the
    yaw) and gradient-refined (for the centre)."""

    camera: str
    ids: np.ndarray
    corners_px: np.ndarray
    centre_corners_px: np.ndarray


def make_detector(dictionary: cv2.aruco.Dictionary) -> cv2.aruco.ArucoDetector:
    params = cv2.aruco.DetectorParameters()
    # contour refinement for the yaw; the centre is refined again in detect() (module docstring)
    params.cornerRefinementMethod = cv2.aruco.CORNER_REFINE_CONTOUR
    return cv2.aruco.ArucoDetector(dictionary, params)


def detect(detector: cv2.aruco.ArucoDetector, camera: CameraPose, image_rgb: np.ndarray, n_ids: int) -> Detections:
    """The markers with ids below n_ids in one (H, W, 3) frame (a larger id is a misread)."""
    grey = cv2.cvtColor(image_rgb, cv2.COLOR_RGB2GRAY)
    corners, ids, _ = detector.detectMarkers(grey)
    if ids is None:
        return Detections(camera.name, np.zeros(0, dtype=np.int64), np.zeros((0, 4, 2)), np.zeros((0, 4, 2)))
    ids = ids.ravel().astype(np.int64)
    keep = ids < n_ids
    contour = np.asarray(corners, dtype=np.float32).reshape(-1, 4, 2)[keep]
    gradient = contour.reshape(-1, 1, 2).copy()
    if len(gradient):
        cv2.cornerSubPix(grey, gradient, SUBPIX_WINDOW, (-1, -1), SUBPIX_CRITERIA)
    return Detections(camera.name, ids[keep], contour.astype(float), gradient.reshape(-1, 4, 2).astype(float))


def marker_poses(camera: CameraPose, corners_px: np.ndarray, label_z_m: np.ndarray, centre_corners_px: np.ndarray | None = None) -> np.ndarray:
    """(k, 4, 2) corners and (k,) label heights [m] -> (k, 3) planar poses x, y [m], yaw [rad];
    the centre from centre_corners_px if given (module docstring)."""
    world = camera.back_project(corners_px, label_z_m[:, None])[..., :2]  # (k, 4, 2)
    centre_from = world if centre_corners_px is None else camera.back_project(centre_corners_px, label_z_m[:, None])[..., :2]
    centre = centre_from.mean(axis=1)
    x_axis = (world[:, 1] - world[:, 0]) + (world[:, 2] - world[:, 3])
    y_axis = (world[:, 0] - world[:, 3]) + (world[:, 1] - world[:, 2])
    # the y edges turned by -90 degrees point along x too: average the four edges' direction
    axis = x_axis + np.column_stack([y_axis[:, 1], -y_axis[:, 0]])
    return np.column_stack([centre, np.arctan2(axis[:, 1], axis[:, 0])])


def off_centre(camera: CameraPose, corners_px: np.ndarray) -> np.ndarray:
    """(k,) distance [px] of each marker from the image centre: the least oblique view wins a tie."""
    return np.linalg.norm(corners_px.mean(axis=1) - np.asarray(camera.principal_px), axis=1)
