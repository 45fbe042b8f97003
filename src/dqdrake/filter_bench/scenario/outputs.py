"""Outputs of a filter bench: its plots (Figures 19-22, 24-27, and the NEES against time) and
the RMS table printed after a run (Tables 6-7)."""

from __future__ import annotations

import dataclasses as dc
from pathlib import Path

from dqdrake.filter_bench.scenario.metrics import error_state_kind
from dqdrake.filter_bench.scenario.schema import FilterBench

BENCH_ROWS = (
    ("attitude [deg]", "rms_attitude_error_deg"),
    ("position [mm]", "rms_position_error_mm"),
    ("angular velocity [deg/s]", "rms_angular_velocity_error_deg_s"),
    ("linear velocity [mm/s]", "rms_linear_velocity_error_mm_s"),
)
# Rows printed when a filter of the bench has them.
OPTIONAL_ROWS = (
    ("mean NEES (6: consistent)", "mean_nees"),
    ("mean NEES from diag(P)", "mean_diagonal_nees"),
    ("convergence time [s]", "convergence_time_s"),
)


def write_outputs(result, bench: FilterBench, out: Path, plots: bool, replay: bool) -> None:
    """The bench's plots from its finite samples (a bench has no replay; nothing for a run
    without a finite sample)."""
    from dqdrake.analysis.plots import finite_prefix
    from dqdrake.filter_bench.plots import plot_filter_bench

    result = finite_prefix(result)
    if plots and result.times.size:
        # A filter sharing another kind's error state is drawn as that kind (its labels and
        # covariance entries).
        drawn = [dc.replace(f, kind=error_state_kind(f.kind)) for f in bench.filters]
        plot_filter_bench(result, dc.replace(bench, filters=drawn), out)
        if all(f"{f.name}_nees" in result.logs for f in bench.filters):
            plot_nees(result, bench, out)


def plot_nees(result, bench: FilterBench, out: Path) -> Path:
    """nees.png: each filter's NEES against time (the full pose block where the filter logs
    it, else from diag(P)), with the two-sided 95% band of a chi-square with 6 degrees of
    freedom and its mean 6."""
    from matplotlib.figure import Figure
    from scipy.stats import chi2

    from dqdrake.analysis.plots import save_figure

    fig = Figure(figsize=(9, 4.5))
    ax = fig.subplots()
    for f in bench.filters:
        full = f"{f.name}_pose_covariance" in result.logs
        label = f.name if full else f"{f.name} (diag P)"
        ax.plot(result.times, result.logs[f"{f.name}_nees"], linewidth=0.7, label=label)
    for level, style in ((0.025, ":"), (0.5, "-"), (0.975, ":")):
        value = 6.0 if level == 0.5 else float(chi2.ppf(level, 6))
        ax.axhline(value, color="k", linestyle=style, linewidth=0.8)
    ax.axvline(bench.settle_time, color="0.5", linestyle="--", linewidth=0.8)
    ax.set_yscale("log")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("NEES of the pose error (6 dof)")
    ax.grid(True, alpha=0.3, which="both")
    ax.legend(fontsize=8)
    fig.suptitle(
        f"{result.scenario}: NEES, 95% chi-square(6) band (dotted), mean 6, settle time (dashed)"
    )
    return save_figure(fig, out / "nees.png")


def bench_report(bench: FilterBench, metrics: dict) -> str:
    """The RMS errors after the settle time, a column per filter (the seed's Tables 6-7)."""
    names = [f.name for f in bench.filters]
    head = f"RMS estimation error after {bench.settle_time:g} s"
    rows = list(BENCH_ROWS)
    rows += [r for r in OPTIONAL_ROWS if any(f"{n}_{r[1]}" in metrics for n in names)]
    width = max(len(head), *(len(r) for r, _ in rows))
    lines = [f"  {head:<{width}}" + "".join(f"  {n:>12}" for n in names)]
    for label, key in rows:
        cells = (metrics.get(f"{n}_{key}") for n in names)
        lines.append(
            f"  {label:<{width}}"
            + "".join(f"  {'n/a' if v is None else f'{v:.4g}':>12}" for v in cells)
        )
    return "\n".join(lines)
