"""dqdrake: dual-quaternion pose estimation and control for spacecraft, as Drake systems."""

__version__ = "0.1.0"
