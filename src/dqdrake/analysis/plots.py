"""Plots of a pose-tracking run, laid out like the seed's Figures 7-9 (matplotlib Figure objects,
no pyplot: importing this module selects no backend), and what every kind's plots share: saving
a figure with its title as the PNG's caption, and the samples a plot can use."""

from __future__ import annotations

import copy
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from dqdrake.systems.logs import finite_prefix_length


def figure_title(fig: Figure) -> str:
    """The figure's title (its suptitle, else its first axes title), "" without one."""
    suptitle = fig.get_suptitle() if hasattr(fig, "get_suptitle") else ""
    if suptitle:
        return suptitle
    return next((ax.get_title() for ax in fig.axes if ax.get_title()), "")


def save_figure(fig: Figure, path: Path) -> Path:
    """Lay out and write ``fig`` to ``path`` (PNG), its title stored as the PNG's Title text
    (the caption of the run's report)."""
    fig.tight_layout()
    fig.savefig(path, dpi=110, metadata={"Title": figure_title(fig)})
    return path


def finite_prefix(result):
    """``result`` cut to its leading samples at which every log holds finite values (a shallow
    copy when cut). A run that logged nothing, or whose first sample is not finite (it failed
    at its start), keeps no sample: its plots and replay are then skipped."""
    logs = {k: np.asarray(v) for k, v in result.logs.items()}
    n = min(finite_prefix_length(logs), len(result.times))
    if n == len(result.times) and all(len(v) == n for v in logs.values()):
        return result
    cut = copy.copy(result)
    cut.times = np.asarray(result.times)[:n]
    cut.logs = {k: v[:n] for k, v in logs.items()}
    return cut


def _panel(ax, t, data, labels, ylabel) -> None:
    for k, label in enumerate(labels):
        ax.plot(t, data[:, k], label=label, linewidth=1.0)
    ax.set_ylabel(ylabel)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper right", fontsize=8, ncol=len(labels))


def panels_figure(title: str, t, panels, path: Path, guides: dict | None = None) -> Path:
    """One panel per (data, labels, ylabel); ``guides`` maps a panel's index to y values
    drawn as dashed lines (limits, deadzones)."""
    fig = Figure(figsize=(8, 2.6 * len(panels)))
    axes = fig.subplots(len(panels), 1, sharex=True)
    for k, (ax, (data, labels, ylabel)) in enumerate(zip(np.atleast_1d(axes), panels, strict=True)):
        _panel(ax, t, data, labels, ylabel)
        for y in (guides or {}).get(k, ()):
            ax.axhline(y, color="k", linestyle="--", linewidth=0.8)
    np.atleast_1d(axes)[-1].set_xlabel("t [s]")
    fig.suptitle(title)
    return save_figure(fig, path)


def plot_estimates(
    result, v_M_true: np.ndarray, f_d_true: np.ndarray, out_dir: Path, name: str = "estimates"
) -> Path:
    """<name>.png: v(M_hat) and f_d_hat against the truth (the seed's Figures 38-39)."""
    t, logs = result.times, result.logs
    labels = ["I11", "I12", "I13", "I22", "I23", "I33", "m"]
    fig = Figure(figsize=(11, 10))
    axes = fig.subplots(5, 3, sharex=True)
    for k, ax in enumerate(axes.flat[:7]):
        ax.plot(t, logs["mass_inertia_estimate"][:, k], linewidth=1.0, label="estimate")
        ax.axhline(v_M_true[k], color="k", linestyle="--", linewidth=0.8, label="truth")
        ax.set_ylabel(labels[k] + (" [kg]" if k == 6 else " [kg m2]"))
        ax.grid(True, alpha=0.3)
    names = [
        "f_d,x [N]",
        "f_d,y [N]",
        "f_d,z [N]",
        "tau_d,x [N m]",
        "tau_d,y [N m]",
        "tau_d,z [N m]",
    ]
    for ax in axes.flat[13:]:
        ax.set_visible(False)
    for k, ax in enumerate(axes.flat[7:13]):
        ax.plot(t, logs["disturbance_estimate"][:, k], linewidth=1.0)
        ax.axhline(f_d_true[k], color="k", linestyle="--", linewidth=0.8)
        ax.set_ylabel(names[k])
        ax.grid(True, alpha=0.3)
    axes.flat[0].legend(fontsize=7)
    for ax in (axes[-1, 0], axes[-2, 1], axes[-2, 2]):
        ax.set_xlabel("t [s]")
        ax.xaxis.set_tick_params(labelbottom=True)
    fig.suptitle(f"{result.scenario}: mass, inertia and disturbance estimates")
    return save_figure(fig, out_dir / f"{name}.png")


def plot_pose_tracking(result, out_dir: Path) -> list[Path]:
    """relative_pose.png (Fig. 7), relative_velocity.png (Fig. 8), control.png (Fig. 9)."""
    out_dir.mkdir(parents=True, exist_ok=True)
    t, logs, name = result.times, result.logs, result.scenario
    xyz = ["x", "y", "z"]
    return [
        panels_figure(
            f"{name}: pose of B relative to D",
            t,
            [
                (logs["error_q_BD"][:, :4], [f"q{k}" for k in range(4)], "q_B/D"),
                (logs["error_r_BD_B"], xyz, "r^B_B/D [m]"),
            ],
            out_dir / "relative_pose.png",
        ),
        panels_figure(
            f"{name}: velocity of B relative to D",
            t,
            [
                (np.degrees(logs["error_omega_BD_B"]), xyz, "omega^B_B/D [deg/s]"),
                (logs["error_v_BD_B"], xyz, "v^B_B/D [m/s]"),
            ],
            out_dir / "relative_velocity.png",
        ),
        panels_figure(
            f"{name}: control dual force",
            t,
            [
                (logs["dual_force"][:, :3], xyz, "f^B [N]"),
                (logs["dual_force"][:, 3:], xyz, "tau^B [N m]"),
            ],
            out_dir / "control.png",
        ),
    ]


def plot_reference_motion(result, out_dir: Path) -> Path:
    """reference_motion.png: D relative to T, position, attitude, angular and linear velocity
    (the seed's Figures 11, 35 and 41)."""
    from dqdrake.algebra import dq_translation_in_parent

    out_dir.mkdir(parents=True, exist_ok=True)
    t, logs = result.times, result.logs
    q_DT = logs["relative_pose"]
    r = np.array([dq_translation_in_parent(q) for q in q_DT])
    w = logs["relative_velocity"]
    xyz = ["x", "y", "z"]
    return panels_figure(
        f"{result.scenario}: desired frame D relative to the target frame T",
        t,
        [
            (r, xyz, "r^T_D/T [m]"),
            (q_DT[:, :4], [f"q{k}" for k in range(4)], "q_D/T"),
            (np.degrees(w[:, :3]), xyz, "omega^T_D/T [deg/s]"),
            (w[:, 3:], xyz, "v^T_D/T [m/s]"),
        ],
        out_dir / "reference_motion.png",
    )


def _overlay(axes, runs, key: str, labels: list[str], scale: float = 1.0) -> None:
    for k, ax in enumerate(axes):
        for name, log in runs:
            ax.plot(log["t"], scale * log[key][:, k], label=name, linewidth=1.0)
        ax.set_ylabel(labels[k])
        ax.grid(True, alpha=0.3)


def plot_comparison(runs: list[tuple[str, dict]], out_dir: Path) -> list[Path]:
    """Overlay several runs, one line per run, like the seed's Figures 7-9 overlay its cases.

    ``runs`` is a list of (label, log) with log the contents of a run's ``log.npz``. Writes
    compare_relative_pose.png, compare_relative_velocity.png and compare_control.png.
    """
    out_dir.mkdir(parents=True, exist_ok=True)
    layouts = [
        (
            "compare_relative_pose.png",
            "pose of B relative to D",
            [
                ("error_q_BD", [f"q{k} B/D" for k in range(4)], 1.0),
                ("error_r_BD_B", [f"r{c} [m]" for c in "xyz"], 1.0),
            ],
        ),
        (
            "compare_relative_velocity.png",
            "velocity of B relative to D",
            [
                ("error_omega_BD_B", [f"omega_{c} [deg/s]" for c in "xyz"], np.degrees(1.0)),
                ("error_v_BD_B", [f"v_{c} [m/s]" for c in "xyz"], 1.0),
            ],
        ),
        (
            "compare_control.png",
            "control dual force (body frame)",
            [
                ("force", [f"f_{c} [N]" for c in "xyz"], 1.0),
                ("torque", [f"tau_{c} [N m]" for c in "xyz"], 1.0),
            ],
        ),
    ]
    runs = [
        (name, {**log, "force": log["dual_force"][:, :3], "torque": log["dual_force"][:, 3:]})
        for name, log in runs
    ]
    written = []
    for filename, title, columns in layouts:
        rows = max(len(labels) for _, labels, _ in columns)
        fig = Figure(figsize=(11, 1.9 * rows))
        axes = fig.subplots(rows, len(columns), sharex=True, squeeze=False)
        for j, (key, labels, scale) in enumerate(columns):
            _overlay(axes[: len(labels), j], runs, key, labels, scale)
            for ax in axes[len(labels) :, j]:
                ax.set_visible(False)
            axes[len(labels) - 1, j].set_xlabel("t [s]")
        axes[0, 0].legend(loc="upper right", fontsize=7)
        fig.suptitle(title)
        written.append(save_figure(fig, out_dir / filename))
    return written
