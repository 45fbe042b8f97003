"""Outputs of a filter bench: its plots (Figures 19-22, 24-27) and the RMS table printed
after a run (Tables 6-7)."""

from __future__ import annotations

from pathlib import Path

from dqdrake.kinds.filter_bench.schema import FilterBench

BENCH_ROWS = (
    ("attitude [deg]", "rms_attitude_error_deg"),
    ("position [mm]", "rms_position_error_mm"),
    ("angular velocity [deg/s]", "rms_angular_velocity_error_deg_s"),
    ("linear velocity [mm/s]", "rms_linear_velocity_error_mm_s"),
)


def write_outputs(result, bench: FilterBench, out: Path, plots: bool, replay: bool) -> None:
    """The bench's plots from its finite samples (a bench has no replay; nothing for a run
    without a finite sample)."""
    from dqdrake.analysis.bench_plots import plot_filter_bench
    from dqdrake.analysis.plots import finite_prefix

    result = finite_prefix(result)
    if plots and result.times.size:
        plot_filter_bench(result, bench, out)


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
