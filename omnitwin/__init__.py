"""omnitwin: a physics-based digital twin of an omnidirectional conveyor."""

import os

# The camera model renders offscreen; MuJoCo picks its OpenGL backend when it is first imported,
# so choose Mesa's EGL (headless, no display) before anything imports mujoco. A user's own
# MUJOCO_GL wins.
os.environ.setdefault("MUJOCO_GL", "egl")

__version__ = "0.1.0"
