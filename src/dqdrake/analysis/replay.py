"""A self-contained Meshcat replay (HTML) of a pose-tracking run.

The chaser is drawn as the uniform box with its mass and inertia, with its body axes; the
desired frame D as a triad. Frames of the animation are the logged samples, decimated to
``frames_per_second`` of simulated time; frame 0 is the first sample, so playback moves at once
whatever the run's start time. The camera looks at the centre of the box bounding everything
the animation shows, from where all of it is in view.
"""

from __future__ import annotations

import logging
from pathlib import Path

import numpy as np

from dqdrake.algebra import DualQuaternion

_AXIS_COLOURS = ((1.0, 0.1, 0.1), (0.1, 0.8, 0.1), (0.1, 0.3, 1.0))


def equivalent_box(mass: float, inertia: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(edge lengths, R_B_box) of the uniform box with this mass and inertia about its centre.

    A box of edges a, b, c has principal moments m (b^2 + c^2) / 12, ... along its edges, so
    a^2 = 6 (I_2 + I_3 - I_1) / m; R_B_box holds the principal axes in body coordinates.
    """
    moments, axes = np.linalg.eigh(np.asarray(inertia, dtype=float))
    if np.linalg.det(axes) < 0.0:
        axes[:, 0] = -axes[:, 0]
    edges = np.sqrt(np.maximum(6.0 * (moments.sum() - 2.0 * moments) / mass, 0.0))
    return edges, axes


def set_triad(meshcat, path: str, length: float, radius: float) -> None:
    """Red, green and blue cylinders along the x, y and z axes of the frame at ``path``."""
    from pydrake.geometry import Cylinder, Rgba
    from pydrake.math import RigidTransform, RotationMatrix

    placements = (
        RotationMatrix.MakeYRotation(np.pi / 2),
        RotationMatrix.MakeXRotation(-np.pi / 2),
        RotationMatrix(),
    )
    for axis, (R, colour) in enumerate(zip(placements, _AXIS_COLOURS, strict=True)):
        offset = np.zeros(3)
        offset[axis] = length / 2
        meshcat.SetObject(f"{path}/{'xyz'[axis]}", Cylinder(radius, length), Rgba(*colour, 1.0))
        meshcat.SetTransform(f"{path}/{'xyz'[axis]}", RigidTransform(R, offset))


MAX_FRAMES = 3000
CAMERA_FOV_DEG = 75.0  # Meshcat's default vertical field of view
CAMERA_DIRECTION = np.array([1.0, -0.8, 0.6])  # from the target towards the camera


def frame_camera(meshcat, points: np.ndarray, pad: float = 0.0) -> tuple:
    """Point Meshcat's camera at the centre of the box bounding ``points`` (n x 3, Meshcat's
    z-up world) grown by ``pad`` on every side, from a distance at which the sphere around
    that box fills the vertical field of view with a 10% margin; near and far planes scale
    with the distance. Returns (camera position, target, camera) in the world."""
    from pydrake.geometry import Meshcat

    points = np.asarray(points, dtype=float).reshape(-1, 3)
    lo, hi = points.min(axis=0) - pad, points.max(axis=0) + pad
    target = 0.5 * (lo + hi)
    radius = max(0.5 * float(np.linalg.norm(hi - lo)), 1e-3)
    distance = 1.1 * radius / np.sin(np.radians(CAMERA_FOV_DEG) / 2.0)
    position = target + distance * CAMERA_DIRECTION / np.linalg.norm(CAMERA_DIRECTION)
    camera = Meshcat.PerspectiveCamera()
    camera.fov = CAMERA_FOV_DEG
    camera.near = 1e-3 * distance
    camera.far = 20.0 * distance
    meshcat.SetCamera(camera)
    meshcat.SetCameraPose(position, target)
    return position, target, camera


def local_meshcat():
    """A Meshcat on localhost, without Drake's line announcing its URL (replays are saved as
    HTML, not watched live)."""
    from pydrake.geometry import Meshcat, MeshcatParams

    drake_log = logging.getLogger("drake")
    level = drake_log.level
    drake_log.setLevel(logging.WARNING)
    try:
        return Meshcat(MeshcatParams(host="localhost"))
    finally:
        drake_log.setLevel(level)


def frame_indices(times: np.ndarray, frames_per_second: float) -> tuple[float, np.ndarray]:
    """(frames per simulated second, the log sample of each frame): frames from the first to
    the last sample at ``frames_per_second``, fewer per second if the run would need more
    than ``MAX_FRAMES`` (playback speed is set in Meshcat's controls)."""
    span = max(times[-1] - times[0], 1e-9)
    frames_per_second = min(frames_per_second, MAX_FRAMES / span)
    frame_times = np.arange(times[0], times[-1] + 1e-9, 1.0 / frames_per_second)
    return frames_per_second, np.minimum(np.searchsorted(times, frame_times), len(times) - 1)


def replay_frames(result, frames_per_second: float = 10.0) -> tuple[float, list[tuple]]:
    """(frames per simulated second, [(X_chaser, X_desired)] per frame) for the replay.

    Poses are in I, or in the target frame T when the run logged ``target_pose``.
    """
    frames_per_second, indices = frame_indices(result.times, frames_per_second)
    view = result.logs.get("target_pose")
    frames = []
    for k in indices:
        X = [
            DualQuaternion(result.logs[signal][k]).normalized().to_rigid_transform()
            for signal in ("pose", "reference_pose")
        ]
        if view is not None:
            X_TI = DualQuaternion(view[k]).normalized().to_rigid_transform().inverse()
            X = [X_TI @ pose for pose in X]
        frames.append(tuple(X))
    return frames_per_second, frames


def make_replay(result, scenario, frames_per_second: float = 10.0):
    """A Meshcat holding the scene and the animation of the chaser pose q_BI and of q_DI, the
    camera framed on both paths (see :func:`frame_camera`).

    Orbital runs are drawn in the target frame T (``target_pose`` log), where the relative
    motion is visible; long runs are sampled at fewer frames per simulated second so that at
    most ``MAX_FRAMES`` frames are stored (playback speed is set in Meshcat's controls).
    """
    from pydrake.geometry import Box, MeshcatAnimation, Rgba
    from pydrake.math import RigidTransform, RotationMatrix

    meshcat = local_meshcat()
    size, R_B_box = equivalent_box(scenario.body.mass, scenario.body.inertia)
    meshcat.SetObject("/chaser/body", Box(*size), Rgba(0.85, 0.6, 0.25, 0.8))
    meshcat.SetTransform("/chaser/body", RigidTransform(RotationMatrix(R_B_box), np.zeros(3)))
    set_triad(meshcat, "/chaser/axes", 1.2 * size.max(), 0.02 * size.max())
    set_triad(meshcat, "/desired", 1.2 * size.max(), 0.03 * size.max())

    frames_per_second, frames = replay_frames(result, frames_per_second)
    animation = MeshcatAnimation(frames_per_second)
    for frame, poses in enumerate(frames):
        for name, X in zip(("/chaser", "/desired"), poses, strict=True):
            animation.SetTransform(frame, name, X)
    meshcat.SetAnimation(animation)
    origins = np.array([X.translation() for poses in frames for X in poses])
    frame_camera(meshcat, origins, pad=1.2 * size.max())
    return meshcat


def write_replay(result, scenario, path: Path, frames_per_second: float = 10.0) -> Path:
    """Write ``path``: a self-contained HTML page replaying the run (see :func:`make_replay`)."""
    path.write_text(make_replay(result, scenario, frames_per_second).StaticHtml())
    return path
