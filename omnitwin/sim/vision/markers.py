"""ArUco markers on the package tops: the dictionary, each package's id and its label texture.

Package i carries marker id i of the smallest 4x4 dictionary that holds every package (50, 100,
250 or 1000 ids: a smaller dictionary has a larger minimum Hamming distance between its codes, so
fewer false ids). The label is a white square of LABEL_FRACTION of the box's width, centred on
the top, its x axis along the box's; the marker inside it (a black border bit and 4 x 4 data
bits: 6 cells) leaves half a cell of white quiet zone on every side (7 cells in all), and the
cardboard around the label adds to it. On the 0.4 m wide paper box the marker is 0.33 m across.
"""

from __future__ import annotations

import cv2
import numpy as np

DICTIONARIES = ((50, cv2.aruco.DICT_4X4_50), (100, cv2.aruco.DICT_4X4_100), (250, cv2.aruco.DICT_4X4_250), (1000, cv2.aruco.DICT_4X4_1000))
LABEL_FRACTION = 0.95  # of the box's width (the shorter side)
MARKER_CELLS, LABEL_CELLS = 6, 7  # marker (border + 4 x 4 bits) and label (marker + quiet zone) in cells
TEXTURE_PX_PER_CELL = 16  # texture resolution: sharp well beyond any camera's pixel on the label


def dictionary(n_packages: int) -> cv2.aruco.Dictionary:
    for size, key in DICTIONARIES:
        if n_packages <= size:
            return cv2.aruco.getPredefinedDictionary(key)
    raise ValueError(f"at most {DICTIONARIES[-1][0]} markers, got {n_packages} packages")


def label_side_m(width_m: float) -> float:
    return LABEL_FRACTION * width_m


def marker_side_m(width_m: float) -> float:
    """Side of the black square (the corners OpenCV finds) [m]."""
    return label_side_m(width_m) * MARKER_CELLS / LABEL_CELLS


def label_texture(dict_: cv2.aruco.Dictionary, marker_id: int) -> np.ndarray:
    """(side, side, 3) uint8 RGB: the marker with its white quiet zone; row 0 is the label's +y edge."""
    k = TEXTURE_PX_PER_CELL
    marker = cv2.aruco.generateImageMarker(dict_, marker_id, MARKER_CELLS * k, borderBits=1)
    label = np.pad(marker, k // 2, constant_values=255)
    return np.repeat(label[:, :, None], 3, axis=2)
