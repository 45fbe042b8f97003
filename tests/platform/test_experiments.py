"""The §6.7 platform experiments end to end (``kind: platform``): the shipped scenarios carry the
seed's numbers, bad fields are named, shortened runs meet the seed's figures where they apply
already, and the full runs (``long``) meet every figure of the seed's §6.7."""

import copy
from pathlib import Path

import numpy as np
import pytest

from dqdrake.algebra import euler321_to_quat
from dqdrake.config import ConfigError
from dqdrake.platform import DqMekfImuEstimator
from dqdrake.platform.allocation import ThrusterAllocation
from dqdrake.scenario import build_diagram, load_scenario, parse_scenario, simulate
from dqdrake.scenario.registry import kind_of

ROOT = Path(__file__).parents[2]


def scenario(name):
    return load_scenario(ROOT / "scenarios" / f"{name}.yaml")


FIVE_DOF = scenario("platform_5dof_thrusters_pose_tracking")
FIVE_DOF_UKF = scenario("platform_5dof_thrusters_pose_tracking_ukf")
THREE_DOF = scenario("platform_3dof_thrusters_attitude_tracking")
VSCMG = scenario("platform_3dof_vscmg_imu_attitude_tracking")
CAMERA = scenario("platform_3dof_vscmg_camera_attitude_regulation")
VSCMG_COMPENSATED = scenario("platform_3dof_vscmg_imu_attitude_tracking_deadzone_compensated")
CAMERA_COMPENSATED = scenario("platform_3dof_vscmg_camera_attitude_regulation_deadzone_compensated")


def test_the_scenarios_carry_the_seeds_numbers():
    s = FIVE_DOF
    assert (s.configuration, s.start_time, s.start_time + s.simulation.duration) == (
        "5dof",
        17.5,
        180.0,
    )
    c = s.controller
    gains = [getattr(c, k) for k in ("K_r", "K_q", "K_v", "K_omega", "K_i")]
    assert [float(K) for K in gains] == [0.74, 0.2, 84.37, 15, 500]  # times the identity
    assert s.controller_on_after == 20
    assert not c.v_M_0.any()
    assert s.sensors.vicon.rate_hz == 10.0 and THREE_DOF.sensors.vicon.rate_hz == 1.0
    assert isinstance(s.estimator, DqMekfImuEstimator)
    np.testing.assert_allclose(s.estimator.R, [1e-9] * 4 + [2.5e-7] * 4)
    assert isinstance(s.actuators, ThrusterAllocation) and s.actuators.lp_margin == 1.5
    c = THREE_DOF.controller
    assert (c.K_r, c.K_q, c.K_v, c.K_omega, c.K_i) == (0.3, 0.1, 25, 15, 1e5)
    assert c.v_M_0[6] == 410.0
    c = VSCMG.controller
    assert (c.K_r, c.K_q, c.K_v, c.K_omega, c.K_i) == (0.1, 0.1, 15, 15, 1e4)
    np.testing.assert_array_equal(VSCMG.actuators.operational, [1, 1, 1, 0])
    assert (VSCMG.actuators.w1, VSCMG.actuators.w2, VSCMG.actuators.k2) == (0.01, 0.01, 0.0)
    # The estimator's 17.50 s state: its quaternion is the seed's Euler angles.
    np.testing.assert_allclose(
        s.estimator.q_SI_0, euler321_to_quat(*np.radians([-90.4954, 1.4158, -0.3118])), atol=1e-5
    )


@pytest.mark.parametrize(
    "old, new, message",
    [
        ("configuration: 5dof", "configuration: 4dof", "configuration must be one of"),
        ("{rate_hz: 10.0}", "{rate_hz: 300.0}", "sensors.vicon.rate_hz must be in"),
        ("slope: [0.25e-3, -0.2e-3]", "slope: [0.001]", "floor.slope must be a list of 2 numbers"),
        ("transients: [[20.0, 30.0]", "transients: [[30.0, 20.0]", "transients must be a list"),
        ("start_time: 17.5", "start_time: -1.0", "start_time must be non-negative"),
        ("policy: least_violation", "policy: retry", "actuators.policy must be one of stop"),
        ("K_i: 500.0", "K_i: 0.0", "controller.K_i must be positive"),
        # The floor is a plane through CR: the state may not leave it.
        (
            "v_CR_I_I: [0.0, 0.0, 0.0]",
            "v_CR_I_I: [0.0, 0.0, 0.1]",
            r"initial_state\.v_CR_I_I must be zero in entry 2 on the 5dof platform",
        ),
        # CR's height is the initial state's, not a parameter of its own.
        ("seed: 1\n", "seed: 1\nplatform: {cr_height: -1.2}\n", "unknown key 'platform.cr_height'"),
        (
            "plant_time_step: 0.002",
            "plant_time_step: 0.002\nplant_integration: implicit",
            "plant_integration must be one of discrete, continuous",
        ),
        # A continuous plant is integrated at most one plant step at a time.
        (
            "plant_time_step: 0.002",
            "plant_time_step: 0.002\nplant_integration: continuous",
            r"simulation\.max_step must be at most plant_time_step \(0\.002 s\)",
        ),
    ],
)
def test_bad_fields_are_named(old, new, message):
    text = (ROOT / "scenarios" / "platform_5dof_thrusters_pose_tracking.yaml").read_text()
    assert old in text
    with pytest.raises(ConfigError, match=message):
        parse_scenario(text.replace(old, new))


@pytest.mark.parametrize("rate", ["2.0", "3.9999999995", "30.0"])
def test_a_compensation_rate_the_shaper_would_drop_or_clip_is_refused(rate):
    name = "platform_3dof_vscmg_imu_attitude_tracking_deadzone_compensated.yaml"
    text = (ROOT / "scenarios" / name).read_text()
    old = "deadzone_compensation_deg_s: 4.0"
    assert old in text
    with pytest.raises(ConfigError, match=r"deadzone_compensation_deg_s must be 0 \(off\) or"):
        parse_scenario(text.replace(old, f"deadzone_compensation_deg_s: {rate}"))


def system_names(diagram) -> set[str]:
    """Every system's name, nested diagrams' included."""
    names = set()
    for system in diagram.GetSystems():
        names.add(system.get_name())
        if hasattr(system, "GetSystems"):
            names |= system_names(system)
    return names


def test_the_diagram_wires_the_seeds_loop():
    diagram = build_diagram(copy.deepcopy(FIVE_DOF))
    top = {system.get_name() for system in diagram.GetSystems()}
    assert {"station", "flight_computer", "reference", "run_monitor"} <= top
    names = system_names(diagram)
    loop = {"platform", "vicon", "rate_gyros", "imu", "estimator", "planar_view", "controller"}
    assert loop | {"allocation_command", "thruster_allocator", "pwm_schmitt"} <= names
    names = system_names(build_diagram(copy.deepcopy(VSCMG)))
    assert {"vscmg_allocator", "measured_pose", "gamma_sensor", "Omega_sensor"} <= names
    assert kind_of(VSCMG).name == "platform"


def within(value, seed, factor=1.5):
    return seed / factor <= value <= seed * factor


# The seed's figures: ("rms", x) within a factor 1.5 of x, ("max", x) below x.
ATTITUDE_BOUNDS = {
    "max_abs_yaw_error_deg_after_transient": ("max", 2.0),
    "max_abs_pitch_error_deg_after_transient": ("max", 1.0),
    "max_abs_roll_error_deg_after_transient": ("max", 1.0),
}
FIVE_DOF_ESTIMATION = {
    "rms_attitude_estimation_error_deg": ("rms", 0.24),
    "rms_angular_velocity_estimation_error_deg_s": ("rms", 0.37),
    "rms_position_estimation_error_mm": ("rms", 2.4),
    "rms_linear_velocity_estimation_error_mm_s": ("rms", 12.5),
}
THREE_DOF_ESTIMATION = {
    "rms_attitude_estimation_error_deg": ("rms", 0.35),
    "rms_angular_velocity_estimation_error_deg_s": ("rms", 0.27),
}


def assert_figures(result, *tables) -> None:
    assert result.status == "completed", result.reason
    for table in tables:
        for key, (rule, seed) in table.items():
            value = result.metrics[key]
            assert within(value, seed) if rule == "rms" else value < seed, (key, value, seed)


# The DQ-UKF flies §6.7.4 with the DQ-MEKF's tuning and is held to the same figures.
@pytest.mark.parametrize("base", [FIVE_DOF, FIVE_DOF_UKF], ids=["dq_mekf", "dq_ukf"])
def test_5dof_shortened_run_estimates_as_the_seed_and_holds_the_pose(base):
    # 17.5 s to 32 s: the filter from its 17.50 s state, the controller on at 20 s.
    result = simulate(copy.deepcopy(base), duration=14.5)
    m = result.metrics
    assert_figures(result, FIVE_DOF_ESTIMATION, ATTITUDE_BOUNDS)
    assert m["max_lp_thrust_over_T_max"] <= 1.5 + 1e-9
    assert m["lp_least_violation_count"] == 0.0
    # The thrusters fire only once the controller is on.
    thrust = result.logs["thrust_command"]
    assert not thrust[result.times < 20.0].any() and thrust[result.times > 21.0].any()


def test_3dof_thrusters_shortened_run_estimates_as_the_seed():
    result = simulate(copy.deepcopy(THREE_DOF), duration=31.9)  # 13.1 s to 45 s
    m = result.metrics
    assert_figures(result, THREE_DOF_ESTIMATION, ATTITUDE_BOUNDS)
    assert m["max_lp_thrust_over_T_max"] <= 1.0
    assert "rms_position_estimation_error_mm" not in m  # 3-DOF: CR does not move


@pytest.mark.parametrize("base", [VSCMG, VSCMG_COMPENSATED], ids=["as_flown", "compensated"])
def test_vscmg_shortened_run_starts_where_the_seed_does_and_closes_the_loop(base):
    result = simulate(copy.deepcopy(base), duration=30.0)
    assert result.status == "completed", result.reason
    q_0 = euler321_to_quat(*np.radians([-6.1477, 0.3568, 1.4642]))
    np.testing.assert_allclose(result.logs["q_SI"][0], q_0, atol=1e-12)
    yaw = np.degrees(np.abs(result.logs["error_euler_error"][:, 0]))
    at = {t: yaw[np.searchsorted(result.times, t)] for t in (5.0, 29.9)}
    # Measured: 8.1 / 8.0 deg at 5 s, 0.92 / 1.87 deg at 30 s (as flown / compensated).
    assert at[29.9] < 0.3 * at[5.0], at
    rate = np.degrees(np.abs(result.logs["error_rate_error"]))
    assert rate[result.times > 25.0].max() < 0.5
    Omega = result.logs["Omega"]
    assert np.abs(Omega[:, 3]).max() < 1e-2  # unit 4 off: held at rest by its servo [rad/s]
    assert np.all(np.isfinite(result.logs["allocation_diagnostics"]))
    # As flown, some commands fall inside the 4 deg/s deadzone and are lost; compensated, none.
    lost = result.metrics["fraction_of_gimbal_commands_in_deadzone"]
    assert (lost == 0.0) if base is VSCMG_COMPENSATED else (lost > 0.05), lost


def test_camera_shortened_run_spins_up_the_wheels_then_regulates_relative_to_the_target():
    # 16 s (levitation) to 30 s: the wheels reach 1800 rpm at 20 s, then the Q-MEKF's q_ST
    # drives the controller toward q_DT = (-2, 8, -90) deg.
    result = simulate(copy.deepcopy(CAMERA), duration=14.0)
    m, t = result.metrics, result.times
    assert result.status == "completed", result.reason
    rpm = result.logs["Omega"] * 60 / (2 * np.pi)
    k = np.searchsorted(t, 20.0)
    np.testing.assert_allclose(rpm[k, :3], 1800.0, atol=25.0)
    assert np.all(np.abs(result.logs["gimbal_rate_command"][:k]) == 0.0)  # gimbals held
    # With the target still, the camera's 1e-4 noise leaves 0.019 deg (measured); while the
    # target turns the filter's omega_T/I = 0 assumption is violated (0.24 deg over a full run).
    assert m["rms_attitude_estimation_error_deg"] < 0.1
    error = np.degrees(np.abs(result.logs["error_euler_error"]))
    assert error[t > 28.0].max() < 3.0, error[t > 28.0].max()
    # The truth logged is relative to the target: q_ST(0) is the seed's (-1.5, 7.8, -89.5) deg
    # (the target's angles in the scenario are rounded to 1e-4 deg), Table 13's a posteriori
    # guess [0.7090, -0.7018, 0.0570, 0.0385].
    q_ST = result.logs["truth_pose"][0, :4]
    np.testing.assert_allclose(q_ST, euler321_to_quat(*np.radians([-1.5, 7.8, -89.5])), atol=1e-5)
    np.testing.assert_allclose(q_ST, [0.7090, -0.7018, 0.0570, 0.0385], atol=1e-3)


@pytest.mark.long
@pytest.mark.parametrize("base", [FIVE_DOF, FIVE_DOF_UKF], ids=["dq_mekf", "dq_ukf"])
def test_5dof_full_run_meets_the_seeds_figures(base):
    result = simulate(copy.deepcopy(base))
    translation = {
        "max_abs_position_error_cm_after_transient": ("max", 4.0),
        "max_abs_linear_velocity_error_m_s_after_transient": ("max", 0.05),
    }
    assert_figures(result, FIVE_DOF_ESTIMATION, ATTITUDE_BOUNDS, translation)


SECTION_6_7_2_BOUNDS = {  # the seed's experiment: +-2 deg, +-1 deg/s
    "max_abs_yaw_error_deg_after_transient": ("max", 2.0),
    "max_abs_pitch_error_deg_after_transient": ("max", 2.0),
    "max_abs_roll_error_deg_after_transient": ("max", 2.0),
    "max_abs_rate_error_deg_s_after_transient": ("max", 1.0),
}
SECTION_6_7_1_BOUNDS = {  # the seed's simulation: +-1 deg, +-0.5 deg/s
    "max_abs_euler_error_deg_after_transient": ("max", 1.0),
    "max_abs_rate_error_deg_s_after_transient": ("max", 0.5),
}


@pytest.mark.long
def test_characterisation_camera_full_run_as_flown_deadzone_holds_a_roll_error():
    # A characterisation (bounds fitted to our runs, not the seed's figures). Measured:
    # 1.79 / 0.84 / 3.24 deg, 0.24 deg/s. Commands below the 4 deg/s deadzone are
    # lost, so the error rests where the law's command reaches the deadzone's smallest torque.
    result = simulate(copy.deepcopy(CAMERA))
    bounds = {**SECTION_6_7_2_BOUNDS, "max_abs_roll_error_deg_after_transient": ("max", 3.5)}
    assert_figures(result, bounds)


@pytest.mark.long
def test_characterisation_imu_full_run_as_flown_completes_but_misses_one_degree():
    # A characterisation (the 2.5 deg bound is fitted to our run; the seed's is 1 deg).
    # Measured: 1.98 deg / 0.20 deg/s after 60 s, 71% of the nonzero gimbal commands inside
    # the deadzone; the compensated variant below meets +-1 deg.
    result = simulate(copy.deepcopy(VSCMG))
    bounds = {**SECTION_6_7_1_BOUNDS, "max_abs_euler_error_deg_after_transient": ("max", 2.5)}
    assert_figures(result, bounds)
    assert result.metrics["fraction_of_gimbal_commands_in_deadzone"] > 0.2


@pytest.mark.long
@pytest.mark.parametrize(
    "base, bounds",
    [(CAMERA_COMPENSATED, SECTION_6_7_2_BOUNDS), (VSCMG_COMPENSATED, SECTION_6_7_1_BOUNDS)],
    ids=["6.7.2", "6.7.1"],
)
def test_deadzone_compensated_full_runs_meet_the_seeds_figures(base, bounds):
    result = simulate(copy.deepcopy(base))
    assert_figures(result, bounds)
    assert result.metrics["max_wheel_speed_rpm"] < 3000.0


@pytest.mark.long
def test_3dof_thrusters_full_run_meets_the_seeds_figures():
    result = simulate(copy.deepcopy(THREE_DOF))
    rate = {"max_abs_rate_error_deg_s_after_transient": ("max", 1.0)}
    assert_figures(result, THREE_DOF_ESTIMATION, ATTITUDE_BOUNDS, rate)
    assert result.metrics["max_lp_thrust_over_T_max"] <= 1.0


@pytest.mark.parametrize(
    "name, figures",
    [
        ("platform_5dof_thrusters_pose_tracking",
         {"estimation_errors", "path", "lp_solution", "duty_cycle"}),
        ("platform_3dof_vscmg_imu_attitude_tracking", {"vscmg"}),
    ],
)  # fmt: skip
def test_dqdrake_run_writes_the_summary_plots_replay_and_graph(tmp_path, name, figures):
    import json

    from dqdrake.cli import main

    out = tmp_path / name
    code = main(["run", str(ROOT / "scenarios" / f"{name}.yaml"), "--duration", "3", "--quiet",
                 "--out", str(out)])  # fmt: skip
    assert code == 0
    summary = json.loads((out / "summary.json").read_text())
    assert (
        summary["status"] == "completed"
        and "max_abs_euler_error_deg_after_transient" in (summary["metrics"])
    )
    written = {p.stem for p in out.glob("*.png")}
    assert {"attitude", "tracking", "mass_inertia"} | figures <= written, written
    assert (out / "replay.html").read_text().startswith("<!DOCTYPE html>")
    assert (out / "diagram.dot").is_file() and (out / "log.npz").is_file()


def test_an_infeasible_lp_under_the_stop_policy_ends_the_run():
    # Thrusters a thousand times too weak for the law switched on at 17.6 s: the LP's first
    # update then is infeasible, and the run monitor ends the run at its next 100 Hz check.
    s = copy.deepcopy(FIVE_DOF)
    s.actuators.policy = "stop"
    s.controller_on_after = 17.6
    s.platform.T_max = s.platform.T_max * 1e-3
    result = simulate(s, duration=0.5)
    assert result.status == "stopped"
    assert result.reason == "stopped at t=17.61 s: thruster LP infeasible at t=17.60 s"
    # The logs end at the stop, the infeasible update included.
    assert result.times[-1] == pytest.approx(17.61)
    assert result.logs["lp_status"][-1, 0] == 0.0
    assert result.metrics["lp_least_violation_count"] == 1.0


def test_a_wheel_at_its_speed_limit_ends_the_run_at_once():
    s = copy.deepcopy(VSCMG)
    s.initial_state.Omega_rpm = np.array([1797.0, 3500.0, 1791.0, 0.0])
    result = simulate(s, duration=1.0)
    assert result.status == "stopped"
    assert result.reason == "stopped at t=0.00 s: wheel 2 over speed at t=0.00 s (3500 rpm)"


def test_the_stop_condition_reads_the_wheel_speeds_and_the_lp_status():
    from dqdrake.platform.scenario.build import stop_condition

    s = copy.deepcopy(FIVE_DOF)
    s.actuators.policy = "stop"
    stop = stop_condition(s)
    calm = {"Omega": np.zeros(4), "lp_status": np.array([1.0, 0.0, 0.0]),
            "first_infeasible_time": np.array([-1.0])}  # fmt: skip
    assert stop(calm, 81.2) is None
    fast = dict(calm, Omega=np.array([0.0, -3600.0, 0.0, 0.0]) * 2 * np.pi / 60)
    assert stop(fast, 81.2) == "wheel 2 over speed at t=81.20 s (3600 rpm)"
    infeasible = dict(calm, lp_status=np.array([0.0, 3.0, 2.0]),
                      first_infeasible_time=np.array([30.01]))  # fmt: skip
    assert stop(infeasible, 30.5) == "thruster LP infeasible at t=30.01 s"
    s.actuators.policy = "least_violation"
    assert stop_condition(s)(infeasible, 30.5) is None
