"""A self-contained Meshcat replay (HTML) of a platform run, with the path trail of CR and the
reference path drawn on the floor (seed future-work item 10.4).

The replay re-poses a plant of the run's configuration from the logged plant state (no second
simulation), at most ``frames_per_second`` frames per simulated second (:func:`frame_indices`).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from dqdrake.algebra import dq_translation_in_parent
from dqdrake.analysis.replay import frame_indices, local_meshcat


def make_platform_replay(result, scenario, frames_per_second: float = 10.0):
    """A Meshcat holding the platform's geometry animated from ``result.logs["state"]``, the
    path of CR (blue) and the reference path (black)."""
    from pydrake.geometry import (
        MeshcatVisualizer,
        MeshcatVisualizerParams,
        Rgba,
    )
    from pydrake.systems.framework import DiagramBuilder

    from dqdrake.platform.experiment import platform_parameters
    from dqdrake.platform.plant import make_platform_plant

    meshcat = local_meshcat()
    builder = DiagramBuilder()
    model = make_platform_plant(platform_parameters(scenario), scenario.configuration, 0.0,
                                builder)  # fmt: skip
    params = MeshcatVisualizerParams()
    params.publish_period = 1.0 / frames_per_second
    visualizer = MeshcatVisualizer.AddToBuilder(
        builder, builder.GetSubsystemByName("scene_graph"), meshcat, params
    )
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    plant_context = model.plant.GetMyMutableContextFromRoot(context)
    vis_context = visualizer.GetMyContextFromRoot(context)

    times, state = result.times, result.logs["state"]
    nq = model.plant.num_positions()
    _, indices = frame_indices(times, frames_per_second)
    visualizer.StartRecording(set_transforms_while_recording=False)
    for k in indices:
        context.SetTime(times[k])
        model.plant.SetPositions(plant_context, state[k, :nq])
        visualizer.ForcedPublish(vis_context)
    visualizer.StopRecording()
    visualizer.PublishRecording()

    for name, log, colour in (("reference_path", "reference_pose", (0.0, 0.0, 0.0, 1.0)),
                              ("path", "truth_pose", (0.1, 0.3, 1.0, 1.0))):  # fmt: skip
        if scenario.configuration == "3dof" and name == "reference_path":
            continue
        r = np.array([dq_translation_in_parent(q) for q in result.logs[log]])
        r[:, 2] = -0.01  # just above the floor (K_I down)
        meshcat.SetLine(f"/{name}", r.T, 3.0, Rgba(*colour))
    return meshcat


def write_platform_replay(result, scenario, path: Path, frames_per_second: float = 10.0) -> Path:
    """Write ``path``: the replay as one HTML page (see :func:`make_platform_replay`)."""
    path.write_text(make_platform_replay(result, scenario, frames_per_second).StaticHtml())
    return path
