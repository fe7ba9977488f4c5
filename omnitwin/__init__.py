"""omnitwin: a physics-based digital twin of an omnidirectional conveyor."""

__version__ = "0.1.0"
