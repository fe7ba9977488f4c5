"""The camera model of ``[sensing] model = "camera"``: frames rendered by MuJoCo, ArUco markers
detected with OpenCV, planar poses from the pixels through the pinhole model.

- :mod:`.markers`: the marker dictionary and each package's label texture;
- :mod:`.scene`: what the cameras see: on the twin, the twin's own model mirrored from the plant
  (rollers, window slots, the boxes' 3D poses), with labels and cameras added to a render copy;
  on the ideal engine, a render scene of its own (floor, boxes with labels, cameras) posed from
  the true planar poses;
- :mod:`.detect`: detection and the back-projection of a marker's corners onto the box top;
- :mod:`.pipeline`: :class:`VisionSource`, one frame of every camera (render, blur, detect,
  fuse), the source of :class:`omnitwin.sim.sensing.Camera`, and the run's camera statistics.

Perspective, occlusion of one box's label by a taller neighbour, pixel quantisation, motion blur
and missed detections are in the frames of both; the twin's also show its box tilt and bounce and
the rollers around the boxes (docs/camera.md).
"""
