"""The plots, read back as matplotlib figures (legends, axis labels, lines) from small
synthetic logs, and every kind's outputs on runs with one sample, none, or a first sample that
is not finite (a run that failed at its start).

``Figure.savefig`` is replaced by a recorder in these tests, and ``tight_layout`` by nothing:
the figures are built and checked, but neither laid out nor rasterised (what takes the
time)."""

import copy
import re
import types
from pathlib import Path

import numpy as np
import pytest
from matplotlib.figure import Figure

from dqdrake.algebra import dq_from_pose, euler321_to_quat
from dqdrake.analysis.plots import figure_title, finite_prefix, save_figure
from dqdrake.scenario import load_scenario, parse_scenario, simulate
from dqdrake.scenario.registry import kind_of
from dqdrake.systems.logs import logged_names

ROOT = Path(__file__).parents[2]
N = 21
T = np.linspace(0.0, 2.0, N)
UNIT = re.compile(r"\[[^\]]+\]")


@pytest.fixture
def figures(monkeypatch):
    """{file name: Figure} of every figure saved while the test runs (an empty file is
    written in its place)."""
    saved = {}

    def record(fig, path, **kwargs):
        saved[Path(path).name] = fig
        Path(path).write_bytes(b"")

    monkeypatch.setattr(Figure, "savefig", record)
    monkeypatch.setattr(Figure, "tight_layout", lambda fig, **kwargs: None)
    return saved


def run(logs: dict, times=T, name="synthetic") -> types.SimpleNamespace:
    return types.SimpleNamespace(times=times, logs=logs, scenario=name)


def poses(r: np.ndarray, psi: np.ndarray) -> np.ndarray:
    """Dual quaternions of the poses (yaw psi [rad], position r (N, 3) in I)."""
    return np.array(
        [dq_from_pose(euler321_to_quat(a, 0.0, 0.0), r_I=p) for a, p in zip(psi, r, strict=True)]
    )


def legend_texts(ax) -> list[str]:
    legend = ax.get_legend()
    return [t.get_text() for t in legend.get_texts()] if legend else []


def all_texts(fig) -> list[str]:
    texts = [figure_title(fig)]
    for ax in fig.axes:
        texts += [ax.get_title(), ax.get_ylabel(), ax.get_xlabel(), *legend_texts(ax)]
        texts += [line.get_label() for line in ax.get_lines()]
    return texts


def guides(ax) -> dict[float, str]:
    """{y: label} of the horizontal guide lines (axhline) of ``ax``."""
    return {
        float(line.get_ydata()[0]): line.get_label()
        for line in ax.get_lines()
        if list(line.get_xdata()) == [0, 1] and len(set(line.get_ydata())) == 1
    }


PLATFORM = types.SimpleNamespace(
    platform=types.SimpleNamespace(T_max=np.full(12, 0.5), gimbal_rate_deadzone=np.radians(4.0)),
    actuators=types.SimpleNamespace(lp_margin=1.5),
    configuration="5dof",
)


def test_lp_solution_and_duty_cycle_name_each_dashed_and_dotted_line_truthfully(tmp_path, figures):
    from dqdrake.platform.scenario.outputs import plot_thrusters

    thrust = 0.4 * np.abs(np.sin(np.outer(T, np.arange(1, 13))))
    plot_thrusters(run({"thrust_command": thrust, "duty_cycle": thrust / 0.5}), PLATFORM, tmp_path)
    lp, duty = figures["lp_solution.png"], figures["duty_cycle.png"]
    # Each panel of the LP plot: T_i / T_max with T_max at 1 and the LP bound at 1.5.
    for ax in lp.axes:
        assert guides(ax) == {1.0: "T_max", 1.5: "T_max,LP = 1.5 T_max"}
    assert legend_texts(lp.axes[0]) == ["T_max", "T_max,LP = 1.5 T_max"]
    assert "dotted: the LP bound T_max,LP = 1.5 T_max" in figure_title(lp)
    # The duty-cycle plot has one guide, duty 1, and says nothing of T_max.
    for ax in duty.axes:
        assert list(guides(ax)) == [1.0] and guides(ax)[1.0].startswith("duty 1")
    assert not any("T_max" in text for text in all_texts(duty)), all_texts(duty)


@pytest.mark.parametrize("held", [True, False], ids=["held_reference", "moving_reference"])
def test_path_draws_every_line_its_legend_lists(tmp_path, figures, held):
    from dqdrake.platform.scenario.outputs import plot_path

    a = np.zeros(N) if held else np.linspace(0.0, np.pi / 2, N)
    r_D = np.column_stack((2.0 + 1.2 * np.cos(a), 2.0 + 1.2 * np.sin(a), np.zeros(N)))
    r = r_D + np.column_stack((0.01 * np.sin(5 * T), 0.01 * np.cos(5 * T), np.zeros(N)))
    logs = {"truth_pose": poses(r, a), "reference_pose": poses(r_D, a)}
    plot_path(run({**logs, "pose_estimate": poses(r + 0.002, a)}), tmp_path)
    (ax,) = figures["path.png"].axes
    lines = {line.get_label(): line for line in ax.get_lines()}
    assert len(legend_texts(ax)) == 3
    for label in legend_texts(ax):
        line = lines[label]
        xy = np.column_stack((line.get_xdata(), line.get_ydata()))
        spread = np.ptp(xy, axis=0).max()
        # Drawn: a line that spans some distance, or a marker where it stays.
        assert spread > 1e-3 or line.get_marker() not in ("None", "", None), label
    if held:
        reference = lines["reference (held)"]
        np.testing.assert_allclose(reference.get_xydata()[0], r_D[0, :2], atol=1e-12)
        assert reference.get_zorder() > lines["true"].get_zorder()


def platform_logs(n=N, times=T) -> dict:
    a = 0.1 * np.sin(times)
    r = np.column_stack((3.0 + 0.1 * times, 2.0 + 0.05 * times, np.zeros(n)))
    w = np.zeros((n, 6))
    w[:, 0], w[:, 3] = 0.01 * np.cos(times), 0.1
    return {
        "truth_pose": poses(r, a),
        "truth_dual_velocity": w,
        "reference_pose": poses(r + 0.01, a + 0.01),
        "reference_dual_velocity": w + 0.001,
        "pose_estimate": poses(r - 0.003, a - 0.002),
        "dual_velocity_estimate": w - 0.002,
        "covariance_diagonal": np.full((n, 12), 1e-6),
        "error_euler_error": np.column_stack((a, 0.5 * a, 0.2 * a)),
        "error_rate_error": np.column_stack((0.1 * a, 0.2 * a, 0.3 * a)),
        "error_position_error": np.column_stack((0.01 * a, 0.02 * a)),
        "error_linear_velocity_error": np.column_stack((0.001 * a, 0.002 * a)),
        "Omega": np.full((n, 4), 100.0),
        "wheel_acceleration_command": np.zeros((n, 4)),
        "gamma": np.zeros((n, 4)),
        "gamma_dot": np.full((n, 4), 0.01),
        "allocation_diagnostics": np.full((n, 3), 10.0),
    }


def test_platform_rate_legends_and_labels_name_the_components(tmp_path, figures):
    from dqdrake.platform.scenario.outputs import plot_attitude, plot_tracking_errors, plot_vscmgs

    result = run(platform_logs())
    plot_tracking_errors(result, PLATFORM, tmp_path)
    plot_attitude(result, tmp_path)
    plot_vscmgs(result, PLATFORM, tmp_path)
    rate_panel = figures["tracking.png"].axes[1]
    assert legend_texts(rate_panel) == ["omega_x", "omega_y", "omega_z"]
    assert "[deg/s]" in rate_panel.get_ylabel()
    assert [ax.get_ylabel() for ax in figures["attitude.png"].axes[1::2]] == [
        "omega_x [deg/s]",
        "omega_y [deg/s]",
        "omega_z [deg/s]",
    ]
    # No legend anywhere names a component by a bare number.
    for name, fig in figures.items():
        for ax in fig.axes:
            assert not any(text.isdigit() for text in legend_texts(ax)), (name, legend_texts(ax))


def test_estimation_error_axes_carry_units(tmp_path, figures):
    from dqdrake.filter_bench.plots import plot_consistency
    from dqdrake.platform.scenario.outputs import plot_estimation

    plot_estimation(run(platform_logs()), tmp_path)
    labels = [ax.get_ylabel() for ax in figures["estimation_errors.png"].axes]
    assert len(labels) == 12 and all(UNIT.search(label) for label in labels), labels
    assert labels[:3] == ["vec(dq_r) x [-]", "vec(dq_r) y [-]", "vec(dq_r) z [-]"]
    assert labels[3:6] == ["vec(dq_d) x [m]", "vec(dq_d) y [m]", "vec(dq_d) z [m]"]

    m = 6
    logs = {
        "f_pose_error_state": 1e-3 * np.sin(np.outer(T, np.arange(1, 7))),
        "f_covariance_diagonal": np.full((N, 12), 1e-6),
        "f_innovation": 1e-3 * np.cos(np.outer(T, np.arange(1, m + 1))),
        "f_innovation_covariance": np.tile(1e-6 * np.eye(m).ravel(), (N, 1)),
    }
    for kind in ("dq_mekf", "qv_aekf"):
        figures.clear()
        plot_consistency(run(logs), types.SimpleNamespace(name="f", kind=kind), tmp_path)
        state_axes = figures["consistency_f.png"].axes[0::2]
        assert all(UNIT.search(ax.get_ylabel()) for ax in state_axes), kind


def test_saved_png_carries_the_figure_title_for_the_report(tmp_path):
    from PIL import Image

    from dqdrake.analysis.report import png_caption

    fig = Figure(figsize=(2, 2))
    fig.subplots().plot([0, 1], [1, 0])
    fig.suptitle("run: attitude and angular velocity")
    path = save_figure(fig, tmp_path / "attitude.png")
    with Image.open(path) as image:
        assert image.size == (220, 220)
    assert png_caption(path) == "run: attitude and angular velocity"


def test_finite_prefix_keeps_the_samples_before_the_first_non_finite_one():
    logs = {"a": np.arange(10.0).reshape(5, 2), "b": np.arange(5.0)[:, None]}
    logs["a"][3, 1] = np.inf
    result = run(logs, times=np.arange(5.0))
    cut = finite_prefix(result)
    assert cut.times.tolist() == [0.0, 1.0, 2.0] and cut.logs["a"].shape == (3, 2)
    assert result.times.size == 5  # the result itself is left whole
    assert finite_prefix(run({"a": logs["a"][:3]}, times=np.arange(3.0))).times.size == 3
    assert finite_prefix(run({}, times=np.arange(3.0))).times.size == 0
    logs["b"][0] = np.nan
    assert finite_prefix(result).times.size == 0


# One scenario per kind and per set of plots: (scenario, what a one-sample run writes).
ONE_SAMPLE_OUTPUTS = {
    "rigid_body_sinusoidal_tracking": {
        "relative_pose.png",
        "relative_velocity.png",
        "control.png",
        "replay.html",
    },
    "orbit_velocity_free_vs_dq_mekf": {
        "compare_relative_pose.png",
        "compare_relative_velocity.png",
        "compare_control.png",
    },
    "platform_5dof_thrusters_pose_tracking": {
        "attitude.png",
        "tracking.png",
        "mass_inertia.png",
        "estimation_errors.png",
        "path.png",
        "lp_solution.png",
        "duty_cycle.png",
        "replay.html",
    },
    "platform_3dof_vscmg_imu_attitude_tracking": {
        "attitude.png",
        "tracking.png",
        "mass_inertia.png",
        "vscmg.png",
        "replay.html",
    },
    "quadrotor_hover_step": {"position.png", "attitude.png", "rotors.png", "replay.html"},
    "quadrotor_large_reorientation": {
        "reorientation.png",
        "attitude.png",
        "rotors.png",
        "replay.html",
    },
    "filter_bench_case2_imu": {
        "estimation_errors.png",
        "consistency_dq_mekf_imu.png",
        "biases_dq_mekf_imu.png",
        "nees.png",
    },
    "platform_3dof_balancing": {"balancing.png"},
}


@pytest.mark.parametrize("name", list(ONE_SAMPLE_OUTPUTS))
def test_outputs_cope_with_one_sample_none_and_a_failed_start(tmp_path, figures, monkeypatch, name):
    import dqdrake.quadrotor.scenario.outputs as quadrotor_outputs

    # The motor bench's step response reads no log (and is a simulation of its own).
    monkeypatch.setattr(quadrotor_outputs, "plot_motor_step", lambda scenario, out: None)
    scenario = load_scenario(ROOT / "scenarios" / f"{name}.yaml")
    write = kind_of(scenario).write_outputs
    one = simulate(copy.deepcopy(scenario), duration=1e-3)  # shorter than the log period
    assert one.times.size == 1, one.times

    out = tmp_path / "one"
    out.mkdir()
    write(one, scenario, out, True, True)
    assert {p.name for p in out.iterdir()} == ONE_SAMPLE_OUTPUTS[name]

    # The logs a failed start leaves: the loggers' first sample, not finite, and none of the
    # logs the metrics derive (they are not computed); logs without rows; no logs at all.
    logged = set(logged_names(one.diagram))
    nan = {k: np.full_like(v, np.nan) for k, v in one.logs.items() if k in logged}
    variants = {
        "failed_start": {"logs": nan},
        "no_rows": {"logs": {k: v[:0] for k, v in one.logs.items()}, "times": one.times[:0]},
        "no_logs": {"logs": {}, "times": one.times[:0]},
    }
    for variant, fields in variants.items():
        out = tmp_path / variant
        out.mkdir()
        result = copy.copy(one)
        for field, value in fields.items():
            setattr(result, field, value)
        write(result, scenario, out, True, True)
        assert list(out.iterdir()) == [], variant


def test_closed_loop_run_stopped_at_its_first_sample_writes_no_plots(tmp_path, figures):
    text = (ROOT / "scenarios" / "rigid_body_sinusoidal_tracking.yaml").read_text()
    scenario = parse_scenario(text.replace("kp: 0.2", "kp: 1.0e+308"))
    with np.errstate(over="ignore", invalid="ignore"):
        result = simulate(scenario, duration=1.0)
    assert result.status == "stopped" and "t=0.00" in result.reason, result.reason
    kind_of(scenario).write_outputs(result, scenario, tmp_path, True, True)
    assert list(tmp_path.iterdir()) == []
