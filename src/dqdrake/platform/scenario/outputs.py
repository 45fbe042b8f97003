"""Plots and the Meshcat replay of a platform run, laid out like the seed's Figures 51-108
(matplotlib Figure objects, no pyplot: importing this module selects no backend).

The replay re-poses a plant of the run's configuration from the logged plant state (no second
simulation), at most ``frames_per_second`` frames per simulated second, with the path trail of
CR and the reference path drawn on the floor (seed future-work item 10.4).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure
from scipy.ndimage import maximum_filter1d

from dqdrake.algebra import dq_translation_in_parent, quat_to_euler321, quat_to_rotation
from dqdrake.analysis.plots import finite_prefix, panels_figure, plot_estimates, save_figure
from dqdrake.analysis.replay import frame_camera, frame_indices, local_meshcat
from dqdrake.platform.allocation.plume import plume_hits
from dqdrake.platform.floor import floor_force_I
from dqdrake.units import RPM

EULER = ("psi (yaw)", "theta (pitch)", "phi (roll)")
XYZ = ("x", "y", "z")
RATES = ("omega_x", "omega_y", "omega_z")  # body-axis components
HELD = 1e-3  # a reference path spanning less than this [m] is drawn as one point


def _euler_deg(q: np.ndarray) -> np.ndarray:
    return np.degrees(np.array([quat_to_euler321(row[:4]) for row in q]))


def _subplots(rows: int, columns: int, figsize, **kw):
    fig = Figure(figsize=figsize)
    return fig, fig.subplots(rows, columns, **kw)


def plot_attitude(result, out_dir: Path) -> Path:
    """attitude.png: desired, true and estimated Euler angles and angular velocities
    (Figures 74, 81, 91)."""
    t, logs = result.times, result.logs
    fig, axes = _subplots(3, 2, (11, 8), sharex=True)
    series = [("desired", "reference_pose", "reference_dual_velocity", "k--")]
    series.append(("true", "truth_pose", "truth_dual_velocity", "C0-"))
    if "pose_estimate" in logs:
        series.append(("estimated", "pose_estimate", "dual_velocity_estimate", "C1:"))
    for label, pose, velocity, style in series:
        angles = _euler_deg(logs[pose])
        rates = np.degrees(logs[velocity][:, :3])
        for i in range(3):
            axes[i, 0].plot(t, angles[:, i], style, linewidth=1.0, label=label)
            axes[i, 1].plot(t, rates[:, i], style, linewidth=1.0, label=label)
    for i in range(3):
        axes[i, 0].set_ylabel(f"{EULER[i]} [deg]")
        axes[i, 1].set_ylabel(f"{RATES[i]} [deg/s]")
    for ax in axes.flat:
        ax.grid(True, alpha=0.3)
    axes[0, 0].legend(fontsize=8)
    for ax in axes[-1]:
        ax.set_xlabel("t [s]")
    fig.suptitle(f"{result.scenario}: attitude and angular velocity")
    return save_figure(fig, out_dir / "attitude.png")


def plot_tracking_errors(result, scenario, out_dir: Path) -> Path:
    """tracking_errors.png: Euler-angle, rate, and (5-DOF) position and velocity errors,
    with the transient windows shaded (Figures 75, 82, 92, 95)."""
    t, logs = result.times, result.logs
    panels = [
        (np.degrees(logs["error_euler_error"]), EULER, "attitude error [deg]"),
        (np.degrees(logs["error_rate_error"]), RATES, "rate error omega^S_S/D [deg/s]"),
    ]
    if scenario.configuration != "3dof":
        panels.append((100.0 * logs["error_position_error"], XYZ[:2], "position error [cm]"))
        panels.append((logs["error_linear_velocity_error"], XYZ[:2], "velocity error [m/s]"))
    path = panels_figure(f"{result.scenario}: tracking errors", t, panels, out_dir / "tracking.png")
    return path


def plot_estimation(result, out_dir: Path) -> Path:
    """estimation_errors.png: the filter's pose error state vec(q_hat* q) (real and dual
    parts) against its a priori 3-sigma bounds (the envelope over 1 s, the slowest pose rate
    of the experiments), and the velocity errors (Figures 78, 86, 98, 100)."""
    from dqdrake.estimation.dq_mekf import pose_error

    t, logs = result.times, result.logs
    x = np.array([pose_error(a, b) for a, b in zip(logs["pose_estimate"], logs["truth_pose"],
                                                    strict=True)])  # fmt: skip
    sigma = 3.0 * np.sqrt(np.maximum(logs["covariance_diagonal"][:, :6], 0.0))
    # The bound shrinks at each pose update and grows between: its envelope over a window of
    # the slowest update period is the a priori bound, drawn as one line.
    window = max(1, round(1.0 / (t[1] - t[0]))) if len(t) > 1 else 1
    sigma = maximum_filter1d(sigma, size=window, axis=0)
    w_error = logs["dual_velocity_estimate"] - logs["truth_dual_velocity"]
    fig, axes = _subplots(4, 3, (12, 10), sharex=True)
    # vec(dq_r) is about half the attitude error in rad, vec(dq_d) half the position error.
    names = (("vec(dq_r)", "-"), ("vec(dq_d)", "m"), ("omega error", "deg/s"), ("v error", "mm/s"))
    for j in range(3):
        for row, (values, bound) in enumerate(((x[:, j], sigma[:, j]),
                                               (x[:, 3 + j], sigma[:, 3 + j]))):  # fmt: skip
            ax = axes[row, j]
            ax.plot(t, values, linewidth=0.8)
            ax.plot(t, bound, "k:", linewidth=0.8)
            ax.plot(t, -bound, "k:", linewidth=0.8)
            span = max(2.0 * np.median(bound), 1.2 * np.percentile(np.abs(values), 99.5))
            ax.set_ylim(-span - 1e-12, span + 1e-12)
        axes[2, j].plot(t, np.degrees(w_error[:, j]), linewidth=0.8)
        axes[3, j].plot(t, 1e3 * w_error[:, 3 + j], linewidth=0.8)
        for row in range(4):
            axes[row, j].set_ylabel(f"{names[row][0]} {XYZ[j]} [{names[row][1]}]")
            axes[row, j].grid(True, alpha=0.3)
        axes[-1, j].set_xlabel("t [s]")
    fig.suptitle(f"{result.scenario}: estimation errors (dotted: a priori 3 sigma)")
    return save_figure(fig, out_dir / "estimation_errors.png")


def _floor_axes(ax) -> None:
    """An x-y view of the floor: equal axes in I, a grid, the legend."""
    ax.set_xlabel("x_I [m]")
    ax.set_ylabel("y_I [m]")
    ax.set_aspect("equal")
    ax.grid(True, alpha=0.3)
    ax.legend()


def plot_path(result, out_dir: Path) -> Path:
    """path.png: the x-y path of CR against the reference on the floor (Figure 94)."""
    logs = result.logs
    r = np.array([dq_translation_in_parent(q) for q in logs["truth_pose"]])
    r_D = np.array([dq_translation_in_parent(q) for q in logs["reference_pose"]])
    fig, ax = _subplots(1, 1, (7, 7))
    if np.ptp(r_D[:, :2], axis=0).max() < HELD:
        # A held reference (e.g. a run shorter than the hold phases) is a point, not a line.
        ax.plot(r_D[:1, 0], r_D[:1, 1], "k+", markersize=14, markeredgewidth=2.0, zorder=3,
                label="reference (held)")  # fmt: skip
    else:
        ax.plot(r_D[:, 0], r_D[:, 1], "k--", label="reference")
    ax.plot(r[:, 0], r[:, 1], "C0-", linewidth=1.0, label="true")
    if "pose_estimate" in logs:
        r_hat = np.array([dq_translation_in_parent(q) for q in logs["pose_estimate"]])
        ax.plot(r_hat[:, 0], r_hat[:, 1], "C1:", linewidth=1.0, label="estimated")
    _floor_axes(ax)
    ax.set_title(f"{result.scenario}: path of CR")
    return save_figure(fig, out_dir / "path.png")


def plot_thrusters(result, scenario, out_dir: Path) -> list[Path]:
    """lp_solution.png: each thruster's LP thrust against T_max and T_max,LP (Figures 72, 79,
    89); duty_cycle.png: the PWM duty cycle per thruster (the on-off commands, 73, 80, 90)."""
    t, logs = result.times, result.logs
    T_max = np.asarray(scenario.platform.T_max, float)
    margin = scenario.actuators.lp_margin
    paths = []
    lp_bound = f"T_max,LP = {margin:g} T_max"
    figures = (
        ("thrust_command", "lp_solution", T_max, "T_i / T_max",
         {"T_max": (1.0, "r", "--"), lp_bound: (margin, "k", ":")},
         f"LP thrusts (dashed: T_max; dotted: the LP bound {lp_bound})"),
        ("duty_cycle", "duty_cycle", np.ones(12), "duty",
         {"duty 1 (valve open all period)": (1.0, "r", "--")},
         "PWM duty cycles (dashed: duty 1, the valve open all period)"),
    )  # fmt: skip
    for key, name, scale, ylabel, guides, title in figures:
        fig, axes = _subplots(4, 3, (12, 9), sharex=True)
        for i, ax in enumerate(axes.flat):
            ax.plot(t, logs[key][:, i] / scale[i], linewidth=0.7, label=f"thruster {i + 1}")
            for label, (y, colour, style) in guides.items():
                ax.axhline(y, color=colour, linestyle=style, linewidth=0.7, label=label)
            ax.set_ylabel(f"{ylabel} {i + 1}", fontsize=8)
            ax.grid(True, alpha=0.3)
        handles, labels = axes[0, 0].get_legend_handles_labels()
        axes[0, 0].legend(handles[1:], labels[1:], fontsize=7, loc="upper right")
        for ax in axes[-1]:
            ax.set_xlabel("t [s]")
        fig.suptitle(f"{result.scenario}: {title}")
        paths.append(save_figure(fig, out_dir / f"{name}.png"))
    return paths


def plot_vscmgs(result, scenario, out_dir: Path) -> list[Path]:
    """vscmg.png: wheel speeds and accelerations, gimbal angles and rates (dashed: the
    deadzone), and the condition numbers of C and D (Figures 52-54, 66-68)."""
    t, logs = result.times, result.logs
    rpm = 1.0 / RPM
    units = ("unit 1", "unit 2", "unit 3", "unit 4")
    panels = [
        (logs["Omega"] * rpm, units, "Omega [rpm]"),
        (logs["wheel_acceleration_command"], units, "Omega_dot cmd [rad/s2]"),
        (np.degrees(logs["gamma"]), units, "gamma [deg]"),
        (np.degrees(logs["gamma_dot"]), units, "gamma_dot [deg/s]"),
        (
            np.log10(np.maximum(logs["allocation_diagnostics"][:, :2], 1.0)),
            ("C", "D"),
            "log10 condition no.",
        ),
    ]
    deadzone = np.degrees(scenario.platform.gimbal_rate_deadzone)
    title = f"{result.scenario}: VSCMGs (dashed: the gimbal-rate deadzone)"
    return [
        panels_figure(title, t, panels, out_dir / "vscmg.png", guides={3: (-deadzone, deadzone)})
    ]


def plot_mass_inertia(result, scenario, out_dir: Path) -> Path:
    """mass_inertia.png: v(M_hat) against m_t and CR_I^S_s at the initial gimbal angles
    (Figures 56, 69, 76, 83, 96)."""
    from dqdrake.algebra import dual_inertia_matrix, vectorize_dual_inertia

    p = scenario.platform
    inertia = p.upper_stage_inertia(np.radians(scenario.initial_state.gamma_deg))
    v_M = vectorize_dual_inertia(dual_inertia_matrix(p.m_t, inertia))
    return plot_estimates(result, v_M, np.zeros(6), out_dir, name="mass_inertia")


def plot_plume(result, scenario, out_dir: Path) -> Path:
    """plume.png (with a plume keep-out): per thruster, when the target is in its plume from
    the true pose (grey), when it fires then (red: the exhaust hits the target) and, with the
    keep-out enforced, when the allocation blocks it (blue ticks); the path of CR with the
    target beneath."""
    t, logs, p = result.times, result.logs, scenario.platform
    keep_out = scenario.actuators.keep_out
    geometry = (p.thruster_positions, p.thruster_directions, keep_out)
    hits = np.array(
        [plume_hits(dq_translation_in_parent(q), q[:4], *geometry) for q in logs["truth_pose"]]
    )
    firing = logs["thrust"] > 0.01 * np.asarray(p.T_max, float)
    fig, (ax, floor) = _subplots(1, 2, (13, 5))
    for i in range(12):
        ax.fill_between(t, i + 0.6, i + 1.4, where=hits[:, i], color="0.8", step="mid")
        ax.fill_between(t, i + 0.6, i + 1.4, where=hits[:, i] & firing[:, i], color="C3",
                        step="mid")  # fmt: skip
        if "plume_hits" in logs:
            blocked = logs["plume_hits"][:, i] > 0.5
            ax.plot(t[blocked], np.full(blocked.sum(), i + 1.0), "|", color="C0", markersize=4)
    ax.set_yticks(range(1, 13))
    ax.set_xlim(t[0], t[-1])
    ax.set_ylim(0.5, 12.5)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("thruster")
    share = 100.0 * np.mean(np.any(hits & firing, axis=1))
    ax.set_title(f"target in the plume (grey), fired into (red: {share:.1f}% of the time)")
    r = np.array([dq_translation_in_parent(q) for q in logs["truth_pose"]])
    floor.plot(r[:, 0], r[:, 1], "C0-", linewidth=1.0, label="CR")
    floor.plot(*keep_out.target_r_I[:2], "r*", markersize=14, label="target")
    _floor_axes(floor)
    fig.suptitle(f"{result.scenario}: plume keep-out")
    return save_figure(fig, out_dir / "plume.png")


def plot_disturbance(result, scenario, out_dir: Path) -> Path:
    """disturbance.png (with the disturbance estimate adapted): the estimate's force f_d_hat,
    turned from S into I with the true attitude, against the floor's true in-plane gravity
    force at CR along the path (x and y in I), with the transients shaded."""
    t, logs, p = result.times, result.logs, scenario.platform
    pose = logs["truth_pose"]
    true_I = np.array(
        [floor_force_I(scenario.floor, p.m_t, p.g, *dq_translation_in_parent(q)[:2]) for q in pose]
    )
    f_hat = logs["disturbance_estimate"][:, :3]
    estimate_I = np.array([quat_to_rotation(q[:4]) @ f for q, f in zip(pose, f_hat, strict=True)])
    fig, axes = _subplots(2, 1, (10, 6), sharex=True)
    for i, (ax, axis) in enumerate(zip(axes, ("x", "y"), strict=True)):
        ax.plot(t, true_I[:, i], "k-", label="floor slope (true)")
        ax.plot(t, estimate_I[:, i], "C0-", label="f_d_hat (estimate)")
        for start, end in scenario.transients:
            ax.axvspan(start, end, color="0.9")
        ax.set_ylabel(f"force along {axis}_I [N]")
        ax.grid(True, alpha=0.3)
    axes[0].legend()
    axes[-1].set_xlabel("t [s]")
    fig.suptitle(f"{result.scenario}: disturbance estimate against the floor's gravity force")
    return save_figure(fig, out_dir / "disturbance.png")


def write_platform_outputs(result, scenario, out_dir: Path, plots: bool, replay: bool) -> None:
    """The plots and replay.html of a platform run, from its finite samples (nothing for a
    run without one, e.g. one that failed at its start)."""
    result = finite_prefix(result)
    if not result.times.size:
        return
    if plots:
        plot_attitude(result, out_dir)
        plot_tracking_errors(result, scenario, out_dir)
        plot_mass_inertia(result, scenario, out_dir)
        if "pose_estimate" in result.logs:
            plot_estimation(result, out_dir)
        if scenario.configuration != "3dof":
            plot_path(result, out_dir)
        if "thrust_command" in result.logs:
            plot_thrusters(result, scenario, out_dir)
        if getattr(scenario.actuators, "keep_out", None) is not None and "thrust" in result.logs:
            plot_plume(result, scenario, out_dir)
        if scenario.controller.adapt_disturbance and scenario.configuration != "3dof":
            plot_disturbance(result, scenario, out_dir)
        if "allocation_diagnostics" in result.logs:
            plot_vscmgs(result, scenario, out_dir)
    if replay:
        write_platform_replay(result, scenario, out_dir / "replay.html")


VIEW_ROOT = "/testbed"  # the Meshcat path holding the platform, its path and the reference
LINE_HEIGHT = 0.01  # the paths are drawn this far above the floor [m]


def make_platform_replay(result, scenario, frames_per_second: float = 10.0):
    """A Meshcat holding the platform's geometry animated from ``result.logs["state"]``, the
    path of CR (blue) and the reference path (black; 5-DOF and (2+1)-DOF), under
    ``VIEW_ROOT``.

    Drake's world is I with K_I down; Meshcat's z is up. The transform of ``VIEW_ROOT``,
    X_MI = (R_x(pi), -R_x(pi) c), turns the scene upright and puts c, the centre of the paths
    on the floor under the drawn base, at Meshcat's origin (the grid is the floor). Frame 0 is
    the first logged sample, so playback moves at once although a run's clock starts at the
    levitation instant (17.5 s in §6.7.4); the camera is framed on the paths and the platform.
    """
    from pydrake.geometry import MeshcatVisualizer, MeshcatVisualizerParams, Rgba
    from pydrake.math import RigidTransform, RotationMatrix
    from pydrake.systems.framework import DiagramBuilder

    from dqdrake.platform.multibody import CR_AT_REST, make_platform_plant

    times, state = result.times, result.logs["state"]
    frames_per_second, indices = frame_indices(times, frames_per_second)
    meshcat = local_meshcat()
    builder = DiagramBuilder()
    model = make_platform_plant(scenario.platform, scenario.configuration, 0.0, builder,
                                r_CR_OI_I=scenario.initial_state.r_CR_OI_I)  # fmt: skip
    params = MeshcatVisualizerParams()
    params.publish_period = 1.0 / frames_per_second
    params.prefix = f"{VIEW_ROOT}/platform"
    visualizer = MeshcatVisualizer.AddToBuilder(
        builder, builder.GetSubsystemByName("scene_graph"), meshcat, params
    )
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    plant, plant_context = model.plant, model.plant.GetMyMutableContextFromRoot(context)
    vis_context = visualizer.GetMyContextFromRoot(context)

    nq = plant.num_positions()
    r_CR = np.empty((len(indices), 3))
    visualizer.StartRecording(set_transforms_while_recording=False)
    for frame, k in enumerate(indices):
        # The recording keys a publish at time t on frame floor(t fps): the middle of the
        # frame's interval keys it on ``frame``, from 0 whatever the run's start time.
        context.SetTime((frame + 0.5) / frames_per_second)
        plant.SetPositions(plant_context, state[k, :nq])
        r_CR[frame] = plant.EvalBodyPoseInWorld(plant_context, model.upper_stage).translation()
        visualizer.ForcedPublish(vis_context)
    visualizer.StopRecording()
    plant.SetPositions(plant_context, state[indices[0], :nq])
    visualizer.ForcedPublish(vis_context)  # the still scene shows the first frame
    visualizer.PublishRecording()

    # The floor under the drawn base: CR_AT_REST below CR (K_I down).
    floor = r_CR[0, 2] - CR_AT_REST[2]
    paths = {"path": (r_CR, (0.1, 0.3, 1.0, 1.0))}
    if scenario.configuration != "3dof":
        r_D = [dq_translation_in_parent(q) for q in result.logs["reference_pose"][indices]]
        paths["reference_path"] = (np.array(r_D), (0.0, 0.0, 0.0, 1.0))
    xy = np.vstack([r[:, :2] for r, _ in paths.values()])
    c = np.array([*(0.5 * (xy.min(axis=0) + xy.max(axis=0))), floor])
    R_MI = RotationMatrix.MakeXRotation(np.pi)
    meshcat.SetTransform(VIEW_ROOT, RigidTransform(R_MI, -(R_MI @ c)))
    seen = [r_CR]  # the camera sees CR's path, the paths on the floor and the platform
    for name, (r, colour) in paths.items():
        on_floor = np.column_stack((r[:, :2], np.full(len(r), floor - LINE_HEIGHT)))
        meshcat.SetLine(f"{VIEW_ROOT}/{name}", on_floor.T, 3.0, Rgba(*colour))
        seen.append(on_floor)
    seen = (R_MI.matrix() @ (np.vstack(seen) - c).T).T
    frame_camera(meshcat, seen, pad=0.7)
    return meshcat


def write_platform_replay(result, scenario, path: Path, frames_per_second: float = 10.0) -> Path:
    """Write ``path``: the replay as one HTML page (see :func:`make_platform_replay`)."""
    path.write_text(make_platform_replay(result, scenario, frames_per_second).StaticHtml())
    return path
