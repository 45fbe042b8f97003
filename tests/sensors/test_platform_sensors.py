"""The platform's sensors (§6.2 items 2-8): noise statistics against the configured bias,
drift and sigma; the specific force in closed form and from the plant; the Butterworth
filters' response; reproducibility; the [k, z] convention with dropouts and latency."""

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, LogVectorOutput, Sine

from dqdrake.algebra import dq_from_pose, quat_exp, quat_to_rotation
from dqdrake.platform import (
    CrossbowImu,
    ImuConfig,
    butterworth,
    gimbal_encoders,
    hall_sensors,
    rate_gyros,
    vicon,
    vision,
)
from dqdrake.platform.sensors import ImuSamples, ViconConfig, VisionConfig
from dqdrake.units import DEG, RPM
from tests.kernel_paths import kernels

N = 20000


def samples(sensor, context, n=N):
    return np.array([sensor.measure(context, k) for k in range(1, n + 1)])


def check_statistics(errors, times, bias, drift, sigma):
    """Least-squares b + d t per channel; each estimate within 3 of its standard errors,
    and the residual standard deviation within 3 sigma of its sampling spread."""
    n = len(times)
    X = np.column_stack((np.ones(n), times))
    coef, *_ = np.linalg.lstsq(X, errors, rcond=None)
    residual = errors - X @ coef
    cov = np.linalg.inv(X.T @ X)
    for j in range(errors.shape[1]):
        s = sigma[j]
        if s == 0.0:
            np.testing.assert_allclose(errors[:, j], bias[j] + drift[j] * times, atol=1e-12)
            continue
        assert abs(coef[0, j] - bias[j]) < 3 * s * np.sqrt(cov[0, 0]), (j, coef[0, j], bias[j])
        assert abs(coef[1, j] - drift[j]) < 3 * s * np.sqrt(cov[1, 1]), (j, coef[1, j], drift[j])
        assert abs(residual[:, j].std() - s) < 3 * s / np.sqrt(2 * n), (j, residual[:, j].std())


@pytest.mark.parametrize(
    "make, size, bias, drift, sigma",
    [
        (rate_gyros, 3, DEG * np.array([-0.9, 1.1, 0.8]), DEG * np.array([1.2e-3, -2.3e-3, -1e-3]),
         np.full(3, 0.05 * DEG)),
        (gimbal_encoders, 4, np.zeros(4), np.zeros(4), DEG * np.array([0.3, 0.3, 0.3, 0.0])),
        (hall_sensors, 4, np.zeros(4), np.zeros(4), RPM * np.array([5.0, 5.0, 5.0, 0.0])),
    ],
)  # fmt: skip
def test_biased_sensor_statistics_match_the_seed(make, size, bias, drift, sigma):
    sensor = make(seed=3)
    context = sensor.CreateDefaultContext()
    truth = np.linspace(0.1, 0.4, size)
    sensor.get_input_port().FixValue(context, truth)
    z = samples(sensor, context)
    times = np.arange(N) / 100.0
    check_statistics(z - truth, times, bias, drift, sigma)


def imu_samples(config, q, omega, a, seed=4):
    sensor = ImuSamples(config, 9.8, seed, stream=15)
    context = sensor.CreateDefaultContext()
    for name, value in (("q_SI", q), ("omega_SI_S", omega), ("acceleration_A_S", a)):
        sensor.GetInputPort(name).FixValue(context, value)
    return sensor, context


def test_imu_gyro_and_accelerometer_statistics():
    bias, drift = np.array([0.01, -0.02, 0.0]), np.array([1e-4, 0, 0])  # [rad/s, rad/s^2]
    config = ImuConfig(gyro_bias_deg_s=bias / DEG, gyro_drift_deg_s2=drift / DEG)
    q = quat_exp(np.array([0.1, -0.2, 0.3]))
    sensor, context = imu_samples(config, q, np.array([0.1, 0.0, -0.1]), np.zeros(3))
    z = samples(sensor, context)
    times = np.arange(N) / 100.0
    check_statistics(
        z[:, :3] - [0.1, 0.0, -0.1], times, bias, drift, np.full(3, config.gyro_sigma_deg_s * DEG)
    )
    n_true = quat_to_rotation(q).T @ [0, 0, 9.8] / 9.8
    check_statistics(
        z[:, 7:] - n_true, times, config.accel_bias, np.zeros(3), np.full(3, config.accel_sigma)
    )
    np.testing.assert_allclose(z[:, 3:7], np.tile(q, (N, 1)), atol=1e-15)  # sigma_q = 0


def test_pose_sensor_statistics_vicon_and_vision():
    q = quat_exp(np.array([0.05, 0.1, -0.2]))
    pose = dq_from_pose(q, r_I=[-0.5, 2.0, -1.0])
    sensor = vicon(seed=5)
    context = sensor.CreateDefaultContext()
    sensor.get_input_port().FixValue(context, pose)
    z = samples(sensor, context)
    times = np.arange(N) / 10.0
    check_statistics(
        z[:, 4:] - [-0.5, 2.0, -1.0], times, np.zeros(3), np.zeros(3), np.full(3, 1.5e-3)
    )
    # Renormalising removes the noise along q, so |q_m - q|^2 averages 3 sigma^2 (the tangent
    # space's three dimensions); its sample mean has a relative spread sqrt(2 / (3 N)).
    spread = np.mean(np.sum((z[:, :4] - q) ** 2, axis=1)) / (3 * 1.2e-3**2)
    assert abs(spread - 1.0) < 3 * np.sqrt(2 / (3 * N)) + 1e-3, spread
    target = dq_from_pose(quat_exp(np.array([0.0, 0.0, 0.5])), r_I=[1.0, 1.0, -1.0])
    camera = vision(5, target=target)
    context = camera.CreateDefaultContext()
    camera.get_input_port().FixValue(context, pose)
    z = samples(camera, context, 5000)
    from dqdrake.algebra import dq_conj, dq_mul, dq_translation_in_parent

    r_T = dq_translation_in_parent(dq_mul(dq_conj(target), pose))
    check_statistics(
        z[:, 4:] - r_T, np.arange(5000) / 10.0, np.zeros(3), np.zeros(3), np.full(3, 1.7e-3)
    )


def test_specific_force_at_rest_and_level_is_gravity_over_c():
    sensor, context = imu_samples(
        ImuConfig(gyro_sigma_deg_s=0.0, accel_sigma=0.0, accel_bias=np.zeros(3)),
        np.array([1.0, 0, 0, 0]), np.zeros(3), np.zeros(3),
    )  # fmt: skip
    np.testing.assert_allclose(sensor.measure(context, 1)[7:], [0.0, 0.0, 1.0], atol=1e-15)


def test_specific_force_from_the_plant_matches_the_rigid_body_kinematics():
    # A 3-DOF continuous plant, tumbling with the wheels spinning and a thruster firing: the
    # accelerometer's a_A (Drake) equals alpha x r_A + omega x (omega x r_A) (CR fixed), with
    # alpha from the plant's own generalized accelerations.
    from dqdrake.platform import PlatformInitialState, PlatformPlant

    initial = PlatformInitialState(
        omega_deg_s=np.array([0.05, -0.1, 0.2]) / DEG,
        gamma_deg=np.array([30.0, 60.0, 90.0, 0.0]),
        Omega_rpm=np.full(4, 150.0 / RPM),
    )
    platform = PlatformPlant(configuration="3dof", time_step=0.0, initial_state=initial)
    context = platform.CreateDefaultContext()
    platform.GetInputPort("gimbal_rate_command").FixValue(context, DEG * np.array([10, 0, -10, 0]))
    platform.GetInputPort("wheel_acceleration_command").FixValue(context, np.array([5.0, 0, 0, 0]))
    valves = np.zeros(12)
    valves[2] = 1.0
    platform.GetInputPort("valve_command").FixValue(context, valves)
    model = platform.model
    plant = model.plant
    plant_context = platform.GetMutableSubsystemContext(plant, context)
    Simulator(platform, context).AdvanceTo(0.2)
    a_drake = platform.GetOutputPort("imu_acceleration").Eval(context)
    R_IS = model.upper_stage.EvalPoseInWorld(plant_context).rotation().matrix()
    omega = platform.GetOutputPort("omega_SI_S").Eval(context)
    v_dot = plant.EvalTimeDerivatives(plant_context).get_generalized_velocity().CopyToVector()
    alpha = R_IS.T @ v_dot[model.joint_velocity_indices("air_bearing")]
    r = model.parameters.r_A_CR_S
    a_kinematics = np.cross(alpha, r) + np.cross(omega, np.cross(omega, r))
    np.testing.assert_allclose(
        a_drake, a_kinematics, atol=1e-9 * max(1.0, np.abs(a_kinematics).max())
    )
    assert np.linalg.norm(a_kinematics) > 1e-3


@pytest.mark.parametrize("frequency, gain", [(0.0, 1.0), (10.0, 1.0 / np.sqrt(2.0))])
def test_butterworth_gain_at_dc_and_at_the_cutoff(frequency, gain):
    builder = DiagramBuilder()
    lowpass = builder.AddSystem(butterworth(4, 10.0, 100.0, 1))
    if frequency == 0.0:
        source = builder.AddSystem(ConstantVectorSource([1.0]))
    else:
        source = builder.AddSystem(Sine([1.0], [2 * np.pi * frequency], [0.0]))
    builder.Connect(source.get_output_port(0), lowpass.get_input_port())
    log = LogVectorOutput(lowpass.get_output_port(), builder, 0.01)
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    Simulator(diagram, context).AdvanceTo(5.0)
    y = log.FindLog(context).data()[0]
    steady = y[300:]
    if frequency == 0.0:
        np.testing.assert_allclose(steady, gain, atol=1e-9)
    else:
        # Sampled at 100 Hz, a 10 Hz sine is sampled 10 times per period: the peak of the
        # sampled output is within cos(pi/10) of the amplitude.
        amplitude = np.abs(steady).max()
        assert gain * np.cos(np.pi / 10) - 0.01 < amplitude < gain + 0.01, amplitude


@pytest.mark.parametrize(
    "order, cutoff_hz, rate_hz",
    [(4, 10.0, 100.0), (1, 1.0, 10.0), (3, 40.0, 100.0), (6, 20.0, 250.0)],
)
def test_butterworth_design_is_scipy_signals(order, cutoff_hz, rate_hz):
    # The reference: scipy.signal's design and its controllable canonical form, bit for bit
    # (the IMU's filtered outputs stay those of the runs before).
    scipy_signal = pytest.importorskip("scipy.signal")
    b, a = scipy_signal.butter(order, cutoff_hz, fs=rate_hz)
    A, B, C, D = scipy_signal.tf2ss(b, a)
    lowpass = butterworth(order, cutoff_hz, rate_hz, 1)
    for ours, theirs in ((lowpass.A(), A), (lowpass.B(), B), (lowpass.C(), C), (lowpass.D(), D)):
        np.testing.assert_array_equal(ours, theirs)


def test_imu_filters_start_in_steady_state_and_pass_dc():
    imu = CrossbowImu(ImuConfig(gyro_sigma_deg_s=0.0, accel_sigma=0.0), seed=1)
    q = quat_exp(np.array([0.1, 0.0, 0.2]))

    def fixed_context():
        context = imu.CreateDefaultContext()
        imu.GetInputPort("q_SI").FixValue(context, q)
        imu.GetInputPort("omega_SI_S").FixValue(context, [0.1, 0.2, 0.3])
        imu.GetInputPort("acceleration_A_S").FixValue(context, np.zeros(3))
        return context

    imu.start_filters_at(imu.raw_sample(fixed_context(), 1))
    context = fixed_context()  # its default state: the filters in steady state
    np.testing.assert_allclose(
        imu.GetOutputPort("angular_velocity_measurement").Eval(context)[1:], [0.1, 0.2, 0.3],
        atol=1e-12,
    )  # fmt: skip
    Simulator(imu, context).AdvanceTo(1.0)
    np.testing.assert_allclose(
        imu.GetOutputPort("attitude_measurement").Eval(context)[1:], q, atol=1e-9
    )
    w = imu.GetOutputPort("angular_velocity_measurement").Eval(context)
    assert w[0] == 101.0  # [k, z]: the 101st sample at t = 1 s
    np.testing.assert_allclose(w[1:], [0.1, 0.2, 0.3], atol=1e-9)


def test_same_seed_same_stream_other_seed_other_stream():
    def stream(seed):
        sensor = rate_gyros(seed=seed)
        context = sensor.CreateDefaultContext()
        sensor.get_input_port().FixValue(context, np.zeros(3))
        return samples(sensor, context, 100)

    assert np.array_equal(stream(1), stream(1))
    assert not np.allclose(stream(1), stream(2))


def run_and_log_k(sensor, t_end, input_value):
    builder = DiagramBuilder()
    builder.AddSystem(sensor)
    source = builder.AddSystem(ConstantVectorSource(input_value))
    builder.Connect(source.get_output_port(), sensor.get_input_port())
    log = LogVectorOutput(sensor.GetOutputPort(sensor.get_output_port(0).get_name()), builder, 0.01)
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    Simulator(diagram, context).AdvanceTo(t_end)
    data = log.FindLog(context)
    return data.sample_times(), data.data()[0]


def test_a_dropout_window_holds_the_last_sample_so_the_filter_sees_no_new_k():
    pose = dq_from_pose([1.0, 0, 0, 0], r_I=[0, 0, -1.2])
    sensor = vicon(1, ViconConfig(rate_hz=10.0, dropout_windows=np.array([[0.3, 0.6]])))
    t, k = run_and_log_k(sensor, 1.0, pose)
    # Logged before each step's updates: at t the output holds the sample of the last instant.
    held = {round(ti, 2): ki for ti, ki in zip(t, k, strict=True)}
    assert held[0.25] == 3 and held[0.35] == 3 and held[0.55] == 3  # samples 4-6 dropped
    assert held[0.65] == 7 and held[0.95] == 10


def test_random_dropouts_drop_the_stated_fraction():
    sensor = rate_gyros(seed=2, dropout_probability=0.3)
    kept = np.mean([sensor.valid(k) for k in range(1, N + 1)])
    assert abs(kept - 0.7) < 3 * np.sqrt(0.21 / N)


def test_latency_delays_delivery():
    target = dq_from_pose([1.0, 0, 0, 0], r_I=[1.0, 0, 0])
    camera = vision(1, VisionConfig(latency=0.05), target=target)
    t, k = run_and_log_k(camera, 0.5, dq_from_pose([1.0, 0, 0, 0], r_I=[0, 0, 0]))
    held = {round(ti, 2): ki for ti, ki in zip(t, k, strict=True)}
    # Sample 2 (taken at 0.1 s) is delivered at 0.15 s.
    assert held[0.12] == 1 and held[0.16] == 2


def test_vicon_rate_limit():
    with pytest.raises(ValueError, match="250 Hz"):
        vicon(1, ViconConfig(rate_hz=300.0))


def test_the_imu_kernel_follows_the_numpy_path():
    # Random attitudes, rates, accelerations, biases and drifts over 300 samples each; the
    # same bits where numpy's OpenBLAS runs scipy's compute kernels (the development machine).
    rng = np.random.default_rng(13)
    for _ in range(20):
        config = ImuConfig(
            gyro_bias_deg_s=rng.normal(size=3), gyro_drift_deg_s2=rng.normal(size=3) * 1e-3,
            accel_bias=rng.normal(size=3) * 1e-2, attitude_sigma=1e-3,
            misalignment_deg=rng.normal(size=3),
        )  # fmt: skip
        q = rng.normal(size=4)
        sensor, context = imu_samples(config, q / np.linalg.norm(q), rng.normal(size=3),
                                      rng.normal(size=3))  # fmt: skip
        paths = []
        for enabled in (False, True):
            with kernels(enabled):
                paths.append(samples(sensor, context, 300))
        np.testing.assert_allclose(paths[1], paths[0], rtol=1e-15, atol=1e-15)
