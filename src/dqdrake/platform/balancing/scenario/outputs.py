"""A balancing run's plots: the estimated against the true offset per iteration (with the
estimates' 3 sigma), the residual after each iteration, and the run's time history."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from dqdrake.algebra import quat_to_euler321
from dqdrake.analysis.plots import finite_prefix, save_figure
from dqdrake.platform.balancing.scenario.metrics import AXES, UM
from dqdrake.units import RPM


def _iterations(metrics: dict) -> int:
    k = 0
    while f"iteration_{k + 1}_residual_offset_um" in metrics:
        k += 1
    return k


def plot_offsets(result, out: Path) -> Path:
    """Estimated (with 3 sigma) against true offset per axis, and the residual per iteration."""
    m, n = result.metrics, _iterations(result.metrics)
    fig = Figure(figsize=(9, 6))
    axes = fig.subplots(2, 2)
    k = np.arange(1, n + 1)
    for i, axis in enumerate(AXES):
        ax = axes.flat[i]
        true = [m[f"iteration_{j}_true_offset_{axis}_um"] for j in k]
        est = [m[f"iteration_{j}_estimated_offset_{axis}_um"] for j in k]
        sigma = [m[f"iteration_{j}_three_sigma_{axis}_um"] for j in k]
        ax.plot(k, true, "ko", label="true")
        ax.errorbar(k + 0.1, est, yerr=sigma, fmt="s", capsize=3, label="estimate (3 sigma)")
        ax.axhline(0.0, color="k", linewidth=0.5)
        ax.set_title(f"r_{axis} before each iteration's correction")
        ax.set_xlabel("iteration")
        ax.set_ylabel("offset [um]")
        ax.set_xticks(k)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    ax = axes.flat[3]
    residual = [m["initial_offset_um"]] + [m[f"iteration_{j}_residual_offset_um"] for j in k]
    ax.semilogy(np.arange(n + 1), residual, "o-")
    ax.set_title("|r_s/CR| after each iteration")
    ax.set_xlabel("iteration (0: before)")
    ax.set_ylabel("offset [um]")
    ax.set_xticks(np.arange(n + 1))
    ax.grid(True, which="both", alpha=0.3)
    fig.suptitle(f"{result.scenario}: centre-of-mass offset, estimated and true")
    return save_figure(fig, out / "offset.png")


def plot_history(result, out: Path) -> Path:
    """The stage's attitude, the true offset, the slides and the wheels over the run, with
    the releases shaded."""
    t, logs = result.times, result.logs
    euler = np.degrees(np.array([quat_to_euler321(q) for q in logs["q_SI"]]))
    fig = Figure(figsize=(9, 10))
    axes = fig.subplots(4, 1, sharex=True)
    panels = (
        (euler, ("yaw", "pitch", "roll"), "attitude [deg]"),
        (UM * logs["true_offset"], AXES, "true r_s/CR [um]"),
        (1e3 * logs["balance_mass_position"], AXES, "slides d [mm]"),
        (logs["Omega"] / RPM, ("1", "2", "3", "4"), "wheel speed [rpm]"),
    )
    release = logs["balancing_status"][:, 0] == 1.0
    for ax, (data, labels, ylabel) in zip(axes, panels, strict=True):
        for j, label in enumerate(labels):
            ax.plot(t, data[:, j], label=label, linewidth=1.0)
        ax.fill_between(t, 0, 1, where=release, color="0.85", transform=ax.get_xaxis_transform(),
                        label="release")  # fmt: skip
        ax.set_ylabel(ylabel)
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper right", fontsize=8, ncol=len(labels) + 1)
    axes[-1].set_xlabel("t [s]")
    fig.suptitle(f"{result.scenario}: balancing (shaded: free releases)")
    return save_figure(fig, out / "balancing.png")


def write_balancing_outputs(result, scenario, out: Path, plots: bool, replay: bool) -> None:
    """The plots (a balancing run has no replay)."""
    result = finite_prefix(result)
    if plots and result.times.size:
        plot_history(result, out)
        if _iterations(result.metrics):
            plot_offsets(result, out)


def balancing_report(scenario, metrics: dict) -> str:
    """Per iteration: the estimate against the truth and the residual [um]."""
    lines = ["  iteration   estimated r [um]            true r [um]                 "
             "3 sigma [um]                residual [um]"]  # fmt: skip
    for k in range(1, _iterations(metrics) + 1):
        cells = []
        for what in ("estimated_offset", "true_offset", "three_sigma"):
            cells.append(" ".join(f"{metrics[f'iteration_{k}_{what}_{a}_um']:8.3f}" for a in AXES))
        lines.append(f"  {k:9d}   " + "   ".join(cells)
                     + f"   {metrics[f'iteration_{k}_residual_offset_um']:10.3f}")  # fmt: skip
    for k in range(1, _iterations(metrics) + 1):
        clipped = int(metrics.get(f"iteration_{k}_slides_at_travel", 0))
        if clipped:
            lines.append(
                f"  iteration {k}: {clipped} slide(s) at their travel "
                f"(±{1e3 * scenario.platform.balance_travel:g} mm): the offset is beyond the "
                "balance masses' reach (heavier masses or a longer travel would cancel it)"
            )
    return "\n".join(lines)
