"""Outputs of a closed-loop run: plots (Figures 7-9, 11, 31-39) and the Meshcat replay."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from dqdrake.algebra import dual_inertia_matrix, vectorize_dual_inertia
from dqdrake.orbit.scenario.schema import OrbitScenario


def branch_logs(scenario: OrbitScenario, result) -> list[tuple[str, dict]]:
    """(branch name, its logs without the prefix, with "t") for each branch."""
    runs = []
    for branch in scenario.branches:
        prefix = f"{branch.name}_"
        logs = {k[len(prefix) :]: v for k, v in result.logs.items() if k.startswith(prefix)}
        runs.append((branch.name, {"t": result.times, **logs}))
    return runs


def write_outputs(result, scenario: OrbitScenario, out: Path, plots: bool, replay: bool) -> None:
    """The plots (one set per loop, or the branches overlaid) and replay.html (single loops),
    from the run's finite samples (nothing for a run without one, e.g. one that failed at its
    start)."""
    from dqdrake.analysis.plots import (
        finite_prefix,
        plot_comparison,
        plot_estimates,
        plot_pose_tracking,
        plot_reference_motion,
    )
    from dqdrake.analysis.replay import write_replay

    result = finite_prefix(result)
    if not result.times.size:
        return
    if scenario.branches:
        # Figures 31-34: the branches overlaid (the replay shows single loops only).
        if plots:
            plot_comparison(branch_logs(scenario, result), out)
        return
    if plots:
        plot_pose_tracking(result, out)
        if "relative_pose" in result.logs:
            plot_reference_motion(result, out)
        if "mass_inertia_estimate" in result.logs:
            v_M = vectorize_dual_inertia(
                dual_inertia_matrix(scenario.body.mass, scenario.body.inertia)
            )
            e = scenario.environment
            plot_estimates(result, v_M, e.f_d if e is not None else np.zeros(6), out)
    if replay:
        write_replay(result, scenario, out / "replay.html")
