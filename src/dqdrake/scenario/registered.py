"""The two kinds defined by this package: closed loops (no ``kind:``) and filter benches."""

from __future__ import annotations

from pathlib import Path

from dqdrake.scenario.bench import bench_metrics, build_bench_diagram
from dqdrake.scenario.builders import build_loop_diagram, create_initial_context
from dqdrake.scenario.kinds import ScenarioKind, register_kind
from dqdrake.scenario.schema import FilterBench, Scenario, validate, validate_bench


def _loop_metrics(scenario: Scenario, logs: dict, times) -> dict:
    from dqdrake.scenario.simulate import loop_metrics

    metrics: dict = {}
    for loop in scenario.loops():
        metrics.update(loop_metrics(scenario, loop, logs, times))
    return metrics


def branch_logs(scenario: Scenario, result) -> list[tuple[str, dict]]:
    """(branch name, its logs without the prefix, with "t") for each branch."""
    runs = []
    for branch in scenario.branches:
        prefix = f"{branch.name}_"
        logs = {k[len(prefix) :]: v for k, v in result.logs.items() if k.startswith(prefix)}
        runs.append((branch.name, {"t": result.times, **logs}))
    return runs


def _loop_outputs(result, scenario: Scenario, out: Path, plots: bool, replay: bool) -> None:
    import numpy as np

    from dqdrake.algebra import dual_inertia_matrix, vectorize_dual_inertia
    from dqdrake.analysis.plots import (
        plot_comparison,
        plot_estimates,
        plot_pose_tracking,
        plot_reference_motion,
    )
    from dqdrake.analysis.replay import write_replay

    if scenario.branches:
        # Figures 31-34: the branches overlaid (the replay shows single loops only).
        if plots and result.times.size:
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


def _bench_outputs(result, bench: FilterBench, out: Path, plots: bool, replay: bool) -> None:
    from dqdrake.analysis.bench_plots import plot_filter_bench

    if plots and result.times.size:
        plot_filter_bench(result, bench, out)


LOOP_KEYS = ("name", "body", "initial_state", "reference", "controller", "simulation")

CLOSED_LOOP = register_kind(
    ScenarioKind(
        name=None,
        schema=Scenario,
        required_keys=LOOP_KEYS,
        validate=validate,
        build_diagram=build_loop_diagram,
        create_context=create_initial_context,
        metrics=_loop_metrics,
        write_outputs=_loop_outputs,
        # Branches carry their own controllers.
        required_keys_of=lambda raw: tuple(
            k for k in LOOP_KEYS if not (k == "controller" and "branches" in raw)
        ),
    )
)

FILTER_BENCH = register_kind(
    ScenarioKind(
        name="filter_bench",
        schema=FilterBench,
        required_keys=("kind", "name", "truth", "pose_sensor", "filters", "simulation"),
        validate=validate_bench,
        build_diagram=build_bench_diagram,
        create_context=lambda bench, diagram: diagram.CreateDefaultContext(),
        metrics=bench_metrics,
        write_outputs=_bench_outputs,
    )
)
