"""What ``dqdrake run`` writes for a quadrotor scenario besides the summary and logs: plots
(position steps, the reorientation comparison, rotors, the motor bench's step response) and a
self-contained Meshcat replay.

The replay draws each controller's vehicle (arms, rotor disks coloured by spin direction, body
axes) and its desired attitude Q_d as a triad. Position-step runs are drawn where the vehicles
fly, with the set point as a sphere; in a reorientation (constant target acceleration) the
vehicles accelerate away, so each is drawn at a fixed anchor (side by side, 1 m apart) with its
logged attitude only.

Figures are ``matplotlib.figure.Figure`` objects saved directly (no pyplot, no backend
selected).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure
from pydrake.common.eigen_geometry import Quaternion as DrakeQuaternion
from pydrake.geometry import Box, Cylinder, MeshcatAnimation, Rgba, Sphere
from pydrake.math import RigidTransform

from dqdrake.algebra import quat_to_euler321
from dqdrake.analysis.plots import finite_prefix, save_figure
from dqdrake.analysis.replay import frame_indices, local_meshcat, set_triad
from dqdrake.quadrotor.motor_bench import measured_time_constant, motor_step_response
from dqdrake.quadrotor.parameters import SPIN_DIRECTIONS
from dqdrake.quadrotor.scenario.metrics import axis_deviation, eigenaxis_errors
from dqdrake.quadrotor.scenario.schema import PositionSteps, prefix


def _runs(result, scenario) -> list[tuple[str, dict]]:
    runs = []
    for c in scenario.controllers:
        p = prefix(c)
        logs = {k[len(p) :]: v for k, v in result.logs.items() if k.startswith(p)}
        runs.append((c.name or c.attitude_error, logs))
    return runs


def plot_position_steps(result, scenario, out: Path) -> list[Path]:
    """position.png (r against r_ref) and attitude.png (Euler angles, error angle)."""
    t, ref = result.times, result.logs["reference"]
    fig = Figure(figsize=(8, 7))
    axes = fig.subplots(3, 1, sharex=True)
    for name, logs in _runs(result, scenario):
        for k, ax in enumerate(axes):
            ax.plot(t, logs["body_state"][:, 4 + k], label=name, linewidth=1.2)
    tol = scenario.reference.tolerance_m
    for k, ax in enumerate(axes):
        ax.plot(t, ref[:, k], "k--", linewidth=0.8, label="reference")
        ax.fill_between(t, ref[:, k] - tol, ref[:, k] + tol, color="0.85", label=f"±{tol} m")
        ax.set_ylabel(f"{'xyz'[k]} [m]")
        ax.grid(True, alpha=0.3)
    axes[0].legend(fontsize=8)
    axes[-1].set_xlabel("t [s]")
    fig.suptitle("Position steps")
    paths = [save_figure(fig, out / "position.png")]
    paths.append(_plot_attitude(result, scenario, out))
    return paths


def _plot_attitude(result, scenario, out: Path) -> Path:
    t = result.times
    fig = Figure(figsize=(8, 6))
    axes = fig.subplots(2, 1, sharex=True)
    for name, logs in _runs(result, scenario):
        euler = np.degrees([quat_to_euler321(q) for q in logs["body_state"][:, 0:4]])
        for k, label in enumerate(("psi", "theta", "phi")):
            axes[0].plot(t, euler[:, k], label=f"{name} {label}", linewidth=1.0)
        a = eigenaxis_errors(logs["body_state"][:, 0:4], logs["desired_attitude"])
        axes[1].semilogy(t, np.degrees(np.linalg.norm(a, axis=1)) + 1e-6, label=name)
    axes[0].set_ylabel("3-2-1 Euler angles [deg]")
    axes[1].set_ylabel("error angle alpha [deg]")
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8, ncol=3)
    axes[-1].set_xlabel("t [s]")
    fig.suptitle("Attitude (error angle of Eq. 32, shortest path)")
    return save_figure(fig, out / "attitude.png")


def plot_reorientation(result, scenario, out: Path) -> list[Path]:
    """reorientation.png: error angle, eigenaxis deviation from the initial axis, and the
    rotation angle travelled, per controller."""
    t = result.times
    threshold = scenario.reference.threshold_deg
    fig = Figure(figsize=(8, 8))
    axes = fig.subplots(3, 1, sharex=True)
    for name, logs in _runs(result, scenario):
        a = eigenaxis_errors(logs["body_state"][:, 0:4], logs["desired_attitude"])
        alpha = np.degrees(np.linalg.norm(a, axis=1))
        below = np.flatnonzero(alpha < threshold)
        end = below[0] if below.size else len(t)
        omega = np.linalg.norm(logs["body_state"][:, 7:10], axis=1)
        travelled = np.concatenate(([0.0], np.cumsum(0.5 * (omega[1:] + omega[:-1]) * np.diff(t))))
        axes[0].plot(t, alpha, label=name)
        axes[1].plot(t[:end], np.degrees(axis_deviation(a[:end])), label=name)
        axes[2].plot(
            t, np.degrees(travelled), label=f"{name}: {math.degrees(travelled[-1]):.1f} deg"
        )
    axes[0].axhline(threshold, color="k", linestyle=":", linewidth=0.8)
    axes[1].axhline(2.0, color="k", linestyle=":", linewidth=0.8, label="2 deg")
    axes[0].set_ylabel("error angle [deg]")
    axes[1].set_ylabel(f"axis deviation [deg]\n(until error < {threshold:g} deg)")
    axes[1].set_yscale("symlog", linthresh=1.0)
    axes[1].set_ylim(0.0, 200.0)
    axes[2].set_ylabel("rotation travelled [deg]")
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    axes[-1].set_xlabel("t [s]")
    fig.suptitle("Large reorientation: eigenaxis vs Euler-angle error")
    return [save_figure(fig, out / "reorientation.png"), _plot_attitude(result, scenario, out)]


def plot_rotors(result, scenario, out: Path) -> Path:
    """rotors.png: rotor speeds and thrusts (with the commanded thrusts) per controller."""
    t = result.times
    runs = _runs(result, scenario)
    fig = Figure(figsize=(6 * len(runs), 6))
    axes = fig.subplots(2, len(runs), sharex=True, squeeze=False)
    for col, (name, logs) in enumerate(runs):
        for j in range(4):
            axes[0, col].plot(t, logs["rotor_speed"][:, j], label=f"omega_{j + 1}", linewidth=1.0)
            line = axes[1, col].plot(t, logs["thrust"][:, j], label=f"T_{j + 1}", linewidth=1.0)
            axes[1, col].plot(
                t, logs["thrust_command"][:, j], ":", color=line[0].get_color(), linewidth=0.8
            )
        axes[0, col].set_title(name)
        axes[0, col].set_ylabel("rotor speed [rad/s]")
        axes[1, col].set_ylabel("thrust [N] (dotted: command)")
        axes[1, col].set_xlabel("t [s]")
        for ax in axes[:, col]:
            ax.grid(True, alpha=0.3)
            ax.legend(fontsize=8, ncol=4)
    fig.suptitle("Rotor speeds and thrusts")
    return save_figure(fig, out / "rotors.png")


def plot_motor_step(scenario, out: Path) -> Path:
    """motor_step_response.png: the motor bench's step up and back down around hover, with the
    measured time constants (the asymmetric response of §II-B)."""
    p = scenario.vehicle
    high = p.omega_0 + 0.25 * (p.omega_max - p.omega_0)
    fig = Figure(figsize=(8, 4))
    ax = fig.subplots()
    for start, end, label in ((p.omega_0, high, "up"), (high, p.omega_0, "down")):
        t, omega = motor_step_response(p, start, end)
        tau = measured_time_constant(t, omega[:, 0], end)
        ax.plot(t * 1e3, omega[:, 0], label=f"step {label}: measured tau = {tau * 1e3:.1f} ms")
    ax.set_xlabel("t after the duty step [ms]")
    ax.set_ylabel("rotor speed [rad/s]")
    ax.grid(True, alpha=0.3)
    ax.legend()
    ax.set_title(
        f"Motor step response (tau_up = {p.tau_up * 1e3:g} ms, tau_down = {p.tau_down * 1e3:g} ms)"
    )
    return save_figure(fig, out / "motor_step_response.png")


def plot_run(result, scenario, out: Path) -> list[Path]:
    """Every plot of a run (see the module docstring)."""
    if isinstance(scenario.reference, PositionSteps):
        paths = plot_position_steps(result, scenario, out)
    else:
        paths = plot_reorientation(result, scenario, out)
    return [*paths, plot_rotors(result, scenario, out), plot_motor_step(scenario, out)]


def _set_vehicle(meshcat, path: str, p) -> None:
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


def write_outputs(result, s, out: Path, plots: bool, replay: bool) -> None:
    """The kind's plots and replay under ``out``, from the run's finite samples (nothing for a
    run without one, e.g. one that failed at its start)."""
    result = finite_prefix(result)
    if not result.times.size:
        return
    if plots:
        plot_run(result, s, out)
    if replay:
        write_replay(result, s, out / "replay.html")
