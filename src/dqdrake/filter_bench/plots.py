"""Plots of a filter bench, laid out like the seed's Figures 19-22 and 24-27 (matplotlib Figure
objects, no pyplot: importing this module selects no backend)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from dqdrake.analysis.estimation_metrics import (
    POSE_COVARIANCE_ENTRIES,
    estimation_errors,
    update_rows,
)
from dqdrake.analysis.plots import save_figure


def plot_estimation_errors(result, bench, out_dir: Path) -> Path:
    """estimation_errors.png: attitude, position, angular and linear velocity errors of every
    filter on common axes (Figures 19-20, 24-25)."""
    t, logs = result.times, result.logs
    fig = Figure(figsize=(9, 10))
    axes = fig.subplots(4, 1, sharex=True)
    for f in bench.filters:
        e = estimation_errors(
            logs["truth_pose"],
            logs["truth_dual_velocity"],
            logs[f"{f.name}_pose_estimate"],
            logs[f"{f.name}_dual_velocity_estimate"],
        )
        series = (
            np.degrees(e["attitude_error_rad"]),
            1e3 * e["position_error_m"],
            np.degrees(np.linalg.norm(e["angular_velocity_error"], axis=1)),
            1e3 * np.linalg.norm(e["linear_velocity_error"], axis=1),
        )
        for ax, y in zip(axes, series, strict=True):
            ax.plot(t, y, linewidth=0.9, label=f.name)
    labels = ("attitude [deg]", "position [mm]", "|omega error| [deg/s]", "|v error| [mm/s]")
    for ax, label in zip(axes, labels, strict=True):
        ax.set_ylabel(label)
        ax.set_yscale("log")
        ax.axvline(bench.settle_time, color="k", linestyle=":", linewidth=0.8)
        ax.grid(True, alpha=0.3, which="both")
    axes[0].legend(fontsize=8, ncol=len(bench.filters))
    axes[-1].set_xlabel("t [s]")
    fig.suptitle(f"{result.scenario}: estimation errors (dotted: settle time)")
    return save_figure(fig, out_dir / "estimation_errors.png")


def plot_consistency(result, f, out_dir: Path) -> Path:
    """consistency_<filter>.png: the six pose error-state components against their 3-sigma
    bounds from P (Figure 21), and the innovation at each update against 3 sqrt(S_ii)
    (Figure 22)."""
    t, logs = result.times, result.logs
    x = logs[f"{f.name}_pose_error_state"]
    sigma = np.sqrt(logs[f"{f.name}_covariance_diagonal"][:, POSE_COVARIANCE_ENTRIES[f.kind]])
    nu = logs[f"{f.name}_innovation"]
    m = nu.shape[1]
    S_diag = logs[f"{f.name}_innovation_covariance"][:, :: m + 1][:, :m]
    rows = update_rows(nu)
    fig = Figure(figsize=(11, 12))
    axes = fig.subplots(6, 2, sharex=True)
    # vec(dq_r) is about half the attitude error in rad, vec(dq_d) half the position error.
    state_labels = (
        [f"vec(dq_r) {c} [-]" for c in "xyz"] + [f"vec(dq_d) {c} [m]" for c in "xyz"]
        if f.kind.startswith("dq_mekf")
        else [f"vec(dq_r) {c} [-]" for c in "xyz"] + [f"r^B {c} [m]" for c in "xyz"]
    )
    for k in range(6):
        ax = axes[k, 0]
        ax.plot(t, x[:, k], linewidth=0.8)
        ax.plot(t, 3 * sigma[:, k], "r", linewidth=0.6)
        ax.plot(t, -3 * sigma[:, k], "r", linewidth=0.6)
        ax.set_ylabel(state_labels[k])
        ax.grid(True, alpha=0.3)
    for k in range(min(m, 6)):
        ax = axes[k, 1]
        ax.plot(t[rows], nu[rows, k], ".", markersize=2)
        bound = 3 * np.sqrt(S_diag[rows, k])
        ax.plot(t[rows], bound, "r", linewidth=0.6)
        ax.plot(t[rows], -bound, "r", linewidth=0.6)
        ax.set_ylabel(f"nu_{k + 1}")
        ax.grid(True, alpha=0.3)
    axes[0, 0].set_title("pose error state and 3 sigma (P)")
    axes[0, 1].set_title(f"innovation and 3 sigma (S), first 6 of {m}")
    for ax in axes[-1]:
        ax.set_xlabel("t [s]")
    fig.suptitle(f"{result.scenario}: {f.name} consistency")
    return save_figure(fig, out_dir / f"consistency_{f.name}.png")


def plot_imu_biases(result, bench, f, out_dir: Path) -> Path:
    """biases_<filter>.png: the gyro and accelerometer bias estimates against the simulated
    biases (Figures 26-27 show measured minus bias-corrected signals; the difference is this)."""
    t, b = result.times, result.logs[f"{f.name}_bias_estimate"]
    fig = Figure(figsize=(9, 6))
    axes = fig.subplots(2, 1, sharex=True)
    for k, axis in enumerate("xyz"):
        line = axes[0].plot(t, np.degrees(b[:, k]), linewidth=0.9, label=f"b_omega,{axis}")
        axes[0].axhline(bench.imu.gyro_bias_deg_s[k], color=line[0].get_color(), ls="--", lw=0.7)
        line = axes[1].plot(t, 1e3 * b[:, 6 + k], linewidth=0.9, label=f"b_n,{axis}")
        axes[1].axhline(1e3 * bench.imu.accel_bias[k], color=line[0].get_color(), ls="--", lw=0.7)
    axes[0].set_ylabel("gyro bias [deg/s]")
    axes[1].set_ylabel("accelerometer bias [mg]")
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8, ncol=3)
    axes[-1].set_xlabel("t [s]")
    fig.suptitle(f"{result.scenario}: {f.name} bias estimates (dashed: truth)")
    return save_figure(fig, out_dir / f"biases_{f.name}.png")


def plot_filter_bench(result, bench, out_dir: Path) -> list[Path]:
    paths = [plot_estimation_errors(result, bench, out_dir)]
    for f in bench.filters:
        paths.append(plot_consistency(result, f, out_dir))
        if f.kind == "dq_mekf_imu":
            paths.append(plot_imu_biases(result, bench, f, out_dir))
    return paths
