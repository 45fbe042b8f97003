"""A self-contained Meshcat replay (HTML) of a quadrotor run: each controller's vehicle (arms,
rotor disks coloured by spin direction, body axes) and its desired attitude Q_d as a triad.

Position-step runs are drawn where the vehicles fly, with the set point as a sphere; in a
reorientation (constant target acceleration) the vehicles accelerate away, so each is drawn at
a fixed anchor (side by side, 1 m apart) with its logged attitude only.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from dqdrake.analysis.replay import frame_indices, local_meshcat, set_triad
from dqdrake.quadrotor.parameters import SPIN_DIRECTIONS


def _set_vehicle(meshcat, path: str, p) -> None:
    from pydrake.geometry import Box, Cylinder, Rgba
    from pydrake.math import RigidTransform

    l = p.arm_length
    meshcat.SetObject(f"{path}/arm_x", Box(2 * l, 0.02, 0.015), Rgba(0.3, 0.3, 0.3, 1.0))
    meshcat.SetObject(f"{path}/arm_y", Box(0.02, 2 * l, 0.015), Rgba(0.3, 0.3, 0.3, 1.0))
    for j, (r_j, s_j) in enumerate(zip(p.rotor_positions(), SPIN_DIRECTIONS, strict=True)):
        colour = (0.9, 0.3, 0.2, 0.6) if s_j < 0 else (0.2, 0.4, 0.9, 0.6)
        meshcat.SetObject(f"{path}/rotor_{j + 1}", Cylinder(0.12, 0.005), Rgba(*colour))
        meshcat.SetTransform(
            f"{path}/rotor_{j + 1}", RigidTransform(r_j + np.array([0.0, 0.0, 0.02]))
        )
    set_triad(meshcat, f"{path}/axes", 1.6 * l, 0.006)


def make_replay(result, scenario, frames_per_second: float = 20.0):
    """A Meshcat holding the scene and the animation (see the module docstring)."""
    from pydrake.common.eigen_geometry import Quaternion as DrakeQuaternion
    from pydrake.geometry import MeshcatAnimation, Rgba, Sphere
    from pydrake.math import RigidTransform

    from dqdrake.quadrotor.scenario import PositionSteps, prefix

    meshcat = local_meshcat()
    flying = isinstance(scenario.reference, PositionSteps)
    p = scenario.vehicle
    names = [prefix(c) or "vehicle_" for c in scenario.controllers]
    for name in names:
        _set_vehicle(meshcat, f"/{name}quadrotor", p)
        set_triad(meshcat, f"/{name}desired", 2.2 * p.arm_length, 0.004)
    if flying:
        meshcat.SetObject("/set_point", Sphere(0.04), Rgba(0.1, 0.7, 0.2, 0.8))

    frames_per_second, indices = frame_indices(result.times, frames_per_second)
    animation = MeshcatAnimation(frames_per_second)
    for frame, k in enumerate(indices):
        for n, (name, c) in enumerate(zip(names, scenario.controllers, strict=True)):
            x = result.logs[f"{prefix(c)}body_state"][k]
            Q_d = result.logs[f"{prefix(c)}desired_attitude"][k]
            anchor = x[4:7] if flying else np.array([0.0, 1.0 * n, 0.0])
            q = DrakeQuaternion(x[0:4] / np.linalg.norm(x[0:4]))
            animation.SetTransform(frame, f"/{name}quadrotor", RigidTransform(q, anchor))
            desired = DrakeQuaternion(Q_d / np.linalg.norm(Q_d))
            animation.SetTransform(frame, f"/{name}desired", RigidTransform(desired, anchor))
        if flying:
            animation.SetTransform(
                frame, "/set_point", RigidTransform(result.logs["reference"][k, 0:3])
            )
    meshcat.SetAnimation(animation)
    return meshcat


def write_replay(result, scenario, path: Path, frames_per_second: float = 20.0) -> Path:
    """Write ``path``: a self-contained HTML page replaying the run."""
    path.write_text(make_replay(result, scenario, frames_per_second).StaticHtml())
    return path
