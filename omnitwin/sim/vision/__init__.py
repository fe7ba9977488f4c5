"""The camera model of ``[sensing] model = "camera"``: frames rendered by MuJoCo, ArUco markers
detected with OpenCV, planar poses from the pixels through the pinhole model.

- :mod:`.markers`: the marker dictionary and each package's label texture;
- :mod:`.scene`: the render scene (its own small MJCF: floor, boxes with labels, cameras) and
  its offscreen renderer, posed from any engine's true poses;
- :mod:`.detect`: detection and the back-projection of a marker's corners onto the box top;
- :mod:`.pipeline`: :class:`VisionSource`, one frame of every camera (render, blur, detect,
  fuse), the source of :class:`omnitwin.sim.sensing.Camera`, and the run's camera statistics.

Why a scene of its own, on the twin too: the twin's model holds thousands of rollers (and on big
floors only a window of modules that moves with the packages); from overhead the boxes sit on
top of all of it, so the rollers hide no part of a box top and the twin's own rendering would add
only background texture between the boxes, at many times the cost. The render scene takes the
engine's true planar poses and the boxes' real sizes, so perspective, occlusion of one box's
label by a taller neighbour, pixel quantisation, motion blur and missed detections are all in
the frames; what it leaves out is the twin's box tilt and bounce (< 1 mm, README "Validation").
"""
