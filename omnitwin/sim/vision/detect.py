"""Marker detection with OpenCV's aruco module, and the planar pose from a marker's corners.

A detected marker's four corners (sub-pixel refined) are back-projected through the pinhole
model onto the plane of its box's label (:meth:`omnitwin.model.optics.CameraPose.back_project`):
the package's centre is their mean, its yaw the mean direction of the marker's two x edges and
two y edges. The marker is not symmetric, so the yaw is unambiguous over the full turn (a plain
box leaves it ambiguous by 180 degrees).
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from omnitwin.model.optics import CameraPose


@dataclass(frozen=True)
class Detections:
    """One camera's detections in one frame: (k,) ids and (k, 4, 2) corners [px] (OpenCV's order:
    the marker image's top-left, top-right, bottom-right, bottom-left)."""

    camera: str
    ids: np.ndarray
    corners_px: np.ndarray


def make_detector(dictionary: cv2.aruco.Dictionary) -> cv2.aruco.ArucoDetector:
    params = cv2.aruco.DetectorParameters()
    # contour refinement: 0.3 mm mean error and 0.3 deg yaw std on the default rig, vs 0.9 mm and 1.1 deg with
    # SUBPIX (measured on 20 renders at 10 mm per pixel, 2026-12-17)
    params.cornerRefinementMethod = cv2.aruco.CORNER_REFINE_CONTOUR
    return cv2.aruco.ArucoDetector(dictionary, params)


def detect(detector: cv2.aruco.ArucoDetector, camera: CameraPose, image_rgb: np.ndarray, n_ids: int) -> Detections:
    """The markers with ids below n_ids in one (H, W, 3) frame (a larger id is a misread)."""
    corners, ids, _ = detector.detectMarkers(cv2.cvtColor(image_rgb, cv2.COLOR_RGB2GRAY))
    if ids is None:
        return Detections(camera.name, np.zeros(0, dtype=np.int64), np.zeros((0, 4, 2)))
    ids = ids.ravel().astype(np.int64)
    keep = ids < n_ids
    return Detections(camera.name, ids[keep], np.asarray(corners, dtype=float).reshape(-1, 4, 2)[keep])


def marker_poses(camera: CameraPose, corners_px: np.ndarray, label_z_m: np.ndarray) -> np.ndarray:
    """(k, 4, 2) corners and (k,) label heights [m] -> (k, 3) planar poses x, y [m], yaw [rad]."""
    world = camera.back_project(corners_px, label_z_m[:, None])[..., :2]  # (k, 4, 2)
    centre = world.mean(axis=1)
    x_axis = (world[:, 1] - world[:, 0]) + (world[:, 2] - world[:, 3])
    y_axis = (world[:, 0] - world[:, 3]) + (world[:, 1] - world[:, 2])
    # the y edges turned by -90 degrees point along x too: average the four edges' direction
    axis = x_axis + np.column_stack([y_axis[:, 1], -y_axis[:, 0]])
    return np.column_stack([centre, np.arctan2(axis[:, 1], axis[:, 0])])


def off_centre(camera: CameraPose, corners_px: np.ndarray) -> np.ndarray:
    """(k,) distance [px] of each marker from the image centre: the least oblique view wins a tie."""
    return np.linalg.norm(corners_px.mean(axis=1) - np.asarray(camera.principal_px), axis=1)
