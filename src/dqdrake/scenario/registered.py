"""Outputs of the closed-loop and filter-bench kinds (moving into their kind packages)."""

from __future__ import annotations

from pathlib import Path

from dqdrake.scenario.schema import FilterBench, Scenario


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


BENCH_ROWS = (
    ("attitude [deg]", "rms_attitude_error_deg"),
    ("position [mm]", "rms_position_error_mm"),
    ("angular velocity [deg/s]", "rms_angular_velocity_error_deg_s"),
    ("linear velocity [mm/s]", "rms_linear_velocity_error_mm_s"),
)


def bench_report(bench: FilterBench, metrics: dict) -> str:
    """The RMS errors after the settle time, a column per filter (the seed's Tables 6-7)."""
    names = [f.name for f in bench.filters]
    head = f"RMS estimation error after {bench.settle_time:g} s"
    width = max(len(head), *(len(r) for r, _ in BENCH_ROWS))
    lines = [f"  {head:<{width}}" + "".join(f"  {n:>12}" for n in names)]
    for label, key in BENCH_ROWS:
        cells = (metrics.get(f"{n}_{key}") for n in names)
        lines.append(
            f"  {label:<{width}}"
            + "".join(f"  {'n/a' if v is None else f'{v:.4g}':>12}" for v in cells)
        )
    return "\n".join(lines)
