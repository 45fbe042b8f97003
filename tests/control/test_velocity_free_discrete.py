"""The velocity-free law in discrete time and with 8x8 gains: the zero-order-hold filter against
the exact solution of its ODE, its sampling in a loop, the convergence of the discrete loop to
the continuous law, K = k I8 against the scalar gains, and the gains the validation refuses."""

import copy

import numpy as np
import pytest
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator, SimulatorConfig
from pydrake.systems.framework import DiagramBuilder
from scipy.integrate import quad_vec, solve_ivp
from scipy.optimize import least_squares

from dqdrake.algebra import Quaternion, dq_from_pose, dual_inertia_matrix
from dqdrake.config import ConfigError
from dqdrake.control import DualVelocityReference
from dqdrake.control.laws import (
    matrix_pose_error_feedback,
    pose_error_feedback,
    velocity_free_dual_force,
    velocity_free_filter_matrices,
    zoh_velocity_free_filter_matrices,
)
from dqdrake.control.reference import SinusoidalReference
from dqdrake.control.velocity_free import VelocityFree, VelocityFreePoseTracker
from dqdrake.dynamics import pose_derivative, swap6
from dqdrake.orbit import (
    ChaserStation,
    HeldPoseFlightComputer,
    RelativeInitialState,
    RigidBody,
    TruthFlightComputer,
    connect_chaser_loop,
)
from dqdrake.orbit.scenario import validate
from dqdrake.scenario import load_scenario
from dqdrake.sensors.pose_sensor import PoseSensorConfig

ONE = np.array([1.0, 0, 0, 0, 0, 0, 0, 0])
BODY = RigidBody(mass=1.0, inertia=np.array([1.0, 0.63, 0.85]))
INITIAL = RelativeInitialState(
    q_BD=Quaternion.from_euler321(0.4, -0.3, 1.1).as_array(),
    r_BD_B=np.array([2.0, -1.0, 3.0]),
    omega_BD_B=np.array([0.05, -0.02, 0.03]),
    v_BD_B=np.array([0.1, 0.0, -0.1]),
)
REFERENCE = SinusoidalReference(
    omega_amplitude=np.full(3, 0.1), omega_frequency_hz=np.full(3, 0.05)
)
for config in (BODY, INITIAL, REFERENCE):
    config.check()  # as loading a scenario does: the systems take checked configurations
K_P = np.diag([0.2, 0.21, 0.18, 0.2, 0.9, 0.9, 0.9, 0.9])
K_P[1, 2] = K_P[2, 1] = 0.01
K_D = np.diag([0.4, 0.41, 0.37, 0.42, 1.8, 1.8, 1.8, 1.8])
K_D[1, 3] = K_D[3, 1] = 0.02
K_D[4, 6] = K_D[6, 4] = -0.1


def _random_pose(rng, scale=3.0):
    return dq_from_pose(
        Quaternion.exp(rng.normal(size=3)).as_array(), r_B=scale * rng.normal(size=3)
    )


# The zero-order-hold discretisation.


@pytest.mark.parametrize("period", [0.1, 1.0, 2.0])
def test_the_zoh_step_is_the_exact_solution_of_the_filter_under_a_held_input(period):
    kf = 10.0
    Phi, Gamma, C_bar, D_bar = zoh_velocity_free_filter_matrices(kf, K_D, period)
    A, B, C, D = velocity_free_filter_matrices(kf, K_D)
    rng = np.random.default_rng(1)
    x_0, q = rng.normal(size=8), _random_pose(rng)

    # Closed form of x' = -kf x + kf q with q held: x(t) = e^(-kf t) x_0 + (1 - e^(-kf t)) q.
    def x(t):
        return np.exp(-kf * t) * x_0 + (1.0 - np.exp(-kf * t)) * q

    np.testing.assert_allclose(Phi @ x_0 + Gamma @ q, x(period), rtol=0, atol=1e-14)
    sol = solve_ivp(lambda t, x: A @ x + B @ q, (0.0, period), x_0, rtol=1e-12, atol=1e-12)
    # The integrator at 1e-12 per step: the two agree to 1e-10 over tens of steps.
    np.testing.assert_allclose(Phi @ x_0 + Gamma @ q, sol.y[:, -1], rtol=0, atol=1e-10)
    # z over the period is the continuous output C x + D q under the held q: its mean.
    mean_z, _ = quad_vec(lambda t: C @ x(t) + D @ q, 0.0, period, epsabs=1e-13)
    np.testing.assert_allclose(C_bar @ x_0 + D_bar @ q, mean_z / period, rtol=0, atol=1e-11)


def test_the_zoh_output_tends_to_the_continuous_one_at_first_order():
    # C_bar - C A = K_d (e^(-kf h) - 1 + kf h) / h = K_d kf^2 h / 2 + O(h^2).
    kf = 10.0
    _, _, C, _ = velocity_free_filter_matrices(kf, K_D)
    gaps = []
    for h in (1e-3, 5e-4, 2.5e-4):
        _, _, C_bar, D_bar = zoh_velocity_free_filter_matrices(kf, K_D, h)
        gaps.append(np.abs(C_bar - C).max())
        np.testing.assert_allclose(C_bar + D_bar, 0.0, atol=1e-9)  # a constant q gives z = 0
    orders = np.log2(np.array(gaps[:-1]) / np.array(gaps[1:]))
    np.testing.assert_allclose(orders, 1.0, atol=0.01)
    np.testing.assert_allclose(gaps[0], np.abs(K_D).max() * kf**2 * 1e-3 / 2, rtol=0.01)


# The discrete law in a loop.


def _loop(computer_for, sensor=None):
    builder = DiagramBuilder()
    reference = builder.AddNamedSystem("reference", DualVelocityReference.from_config(REFERENCE))
    station = builder.AddNamedSystem(
        "station", ChaserStation(BODY, INITIAL, reference, pose_sensor=sensor, seed=3)
    )
    computer = builder.AddNamedSystem("flight_computer", computer_for(station))
    connect_chaser_loop(builder, reference, station, computer)
    simulator = Simulator(builder.Build())
    ApplySimulatorConfig(
        SimulatorConfig(integration_scheme="runge_kutta5", accuracy=1e-11, max_step_size=0.01),
        simulator,
    )
    simulator.Initialize()
    return station, computer, simulator


def _controller(**options):
    return VelocityFree(kp=0.2, kd=0.4, kf=1.0, filter_initial_state="pose_error", **options)


def _held_loop(rate_hz, sigma=0.0, **options):
    sensor = PoseSensorConfig(rate_hz=rate_hz, sigma_q=sigma, sigma_r=sigma, position_frame="body")
    return _loop(
        lambda station: HeldPoseFlightComputer(
            _controller(filter="zoh", **options),
            BODY,
            rate_hz,
            initial_pose_error=station.initial_relative_pose(),
        ),
        sensor,
    )


def _pose_history(station, simulator, times):
    poses = []
    for t in times:
        simulator.AdvanceTo(t)
        poses.append(
            station.GetOutputPort("pose").Eval(
                station.GetMyContextFromRoot(simulator.get_context())
            )
        )
    return np.array(poses)


def test_the_discrete_loop_converges_to_the_continuous_law_at_first_order():
    """Theorem 2 in continuous time: the law on the true pose, the filter integrated with it.
    The discrete law holds the pose sample and the filter's mean output over each period h,
    so the force differs from the continuous one by O(h) and the trajectory too: the error
    should halve with h (order 1). 20 s of the kf = 1 loop at 20, 40 and 80 Hz.

    The order alone does not see a wrong O(h) term, so the error constant max|q - q_c| / h is
    pinned too. Characterisation bound, fitted to this loop's own output (not derived):
    measured 0.1169, 0.1152, 0.1144 at 20, 40, 80 Hz (5.85e-3, 2.88e-3, 1.43e-3); the band is
    [0.10, 0.13]. Holding the continuous output at the instant (C_seed A, C_seed B instead of
    the mean over the period) gives 0.259 and damping scaled by (1 + kf h) 0.49, both order 1.
    """
    times = np.arange(1.0, 20.0 + 1e-9, 1.0)
    station, _, simulator = _loop(
        lambda station: TruthFlightComputer(
            _controller(), BODY, initial_pose_error=station.initial_relative_pose()
        )
    )
    continuous = _pose_history(station, simulator, times)
    errors = []
    for rate_hz in (20.0, 40.0, 80.0):
        station, _, simulator = _held_loop(rate_hz)
        errors.append(np.abs(_pose_history(station, simulator, times) - continuous).max())
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    # Order 1 within 0.1 (the O(h^2) terms at kf h <= 0.05; integration error ~1e-9).
    np.testing.assert_allclose(orders, 1.0, atol=0.1)
    constants = np.array(errors) * np.array([20.0, 40.0, 80.0])  # error / h
    assert np.all((0.10 <= constants) & (constants <= 0.13)), constants


def test_the_sampled_filter_steps_with_each_new_sample_in_the_loop():
    # x_p[k+1] = Phi x_p[k] + Gamma q_BD[k] and z[k] = C_bar x_p[k] + D_bar q_BD[k], with
    # q_BD[k] the sample the pose hold takes at t_k (not the one before it).
    rate_hz, kf, kd = 5.0, 1.0, 0.4
    station, computer, simulator = _held_loop(rate_hz, sigma=1e-3)
    tracker = computer.GetSubsystemByName("controller")
    filter_ = tracker.GetSubsystemByName("filter")
    Phi, Gamma, C_bar, D_bar = zoh_velocity_free_filter_matrices(kf, kd, 1.0 / rate_hz)
    x_p = station.initial_relative_pose()
    for k in range(12):
        simulator.AdvanceTo((k + 0.5) / rate_hz)
        context = simulator.get_context()
        q_BD = computer.GetOutputPort("measured_relative_pose").Eval(
            computer.GetMyContextFromRoot(context)
        )
        z = C_bar @ x_p + D_bar @ q_BD
        x_p = Phi @ x_p + Gamma @ q_BD
        state = filter_.GetMyContextFromRoot(context).get_discrete_state(0).get_value()
        # The filter's q_BD is q_DI* (q_DI q_BD): q_BD to rounding.
        np.testing.assert_allclose(state[:8], x_p, rtol=0, atol=1e-13)
        np.testing.assert_allclose(state[8:], z, rtol=0, atol=1e-13)
        np.testing.assert_array_equal(
            tracker.GetOutputPort("filter_output").Eval(tracker.GetMyContextFromRoot(context)),
            state[8:],
        )


def test_the_sampled_filter_outputs_its_first_sample_before_the_first_step():
    # x_p(0) = 0: z[0] = D_bar q_BD[0] already at t = 0, before the t = 0 update.
    rate_hz, kf, kd = 2.0, 1.0, 0.4
    sensor = PoseSensorConfig(rate_hz=rate_hz, sigma_q=0.0, sigma_r=0.0, position_frame="body")
    station, computer, simulator = _loop(
        lambda station: HeldPoseFlightComputer(
            VelocityFree(kp=0.2, kd=kd, kf=kf, filter="zoh"), BODY, rate_hz
        ),
        sensor,
    )
    tracker = computer.GetSubsystemByName("controller")
    z = tracker.GetOutputPort("filter_output").Eval(
        tracker.GetMyContextFromRoot(simulator.get_context())
    )
    _, _, _, D_bar = zoh_velocity_free_filter_matrices(kf, kd, 1.0 / rate_hz)
    np.testing.assert_allclose(z, D_bar @ station.initial_relative_pose(), rtol=0, atol=1e-15)


# Matrix gains.


def test_matrix_gains_k_identity_reproduce_the_scalar_law():
    M = dual_inertia_matrix(100.0, np.array([[22.0, 0.2, 0.5], [0.2, 20.0, 0.4], [0.5, 0.4, 23.0]]))
    kp, kd, kf = 0.2, 0.4, 10.0
    for h in (None, 0.1, 2.0):
        scalar = (
            velocity_free_filter_matrices(kf, kd)
            if h is None
            else zoh_velocity_free_filter_matrices(kf, kd, h)
        )
        matrix = (
            velocity_free_filter_matrices(kf, kd * np.eye(8))
            if h is None
            else zoh_velocity_free_filter_matrices(kf, kd * np.eye(8), h)
        )
        for a, b in zip(scalar, matrix, strict=True):
            np.testing.assert_array_equal(a, b)
    rng = np.random.default_rng(4)
    for _ in range(50):
        q, z = _random_pose(rng), rng.normal(size=8)
        w, wdot = rng.normal(size=6), rng.normal(size=6)
        f = velocity_free_dual_force(M, kp, q, z, w, wdot)
        f_matrix = velocity_free_dual_force(M, kp * np.eye(8), q, z, w, wdot)
        assert np.abs(f_matrix - f).max() <= 1e-15 * max(1.0, np.abs(f).max())
        np.testing.assert_allclose(
            matrix_pose_error_feedback(kp * np.eye(8), q), kp * pose_error_feedback(q), atol=1e-15
        )


def test_a_tracker_with_k_identity_matrices_gives_the_scalar_force():
    q_BI = _random_pose(np.random.default_rng(5))
    q_DI = dq_from_pose(Quaternion.from_euler321(0.1, 0.2, -0.3).as_array(), r_B=[1.0, 2.0, 0.5])
    forces = []
    for kp, kd in ((0.2, 0.4), (0.2 * np.eye(8), 0.4 * np.eye(8))):
        tracker = VelocityFreePoseTracker(1.0, np.diag([1.0, 0.63, 0.85]), kp, kd, 10.0)
        context = tracker.CreateDefaultContext()
        tracker.GetInputPort("pose").FixValue(context, q_BI)
        tracker.GetInputPort("reference_pose").FixValue(context, q_DI)
        tracker.GetInputPort("reference_dual_velocity").FixValue(context, np.full(6, 0.1))
        tracker.GetInputPort("reference_dual_acceleration").FixValue(context, np.full(6, 0.01))
        context.SetContinuousState(np.linspace(-1.0, 1.0, 8))
        forces.append(tracker.GetOutputPort("dual_force").Eval(context))
    assert np.abs(forces[1] - forces[0]).max() <= 1e-15 * np.abs(forces[0]).max()


def test_the_matrix_law_does_the_power_of_the_lyapunov_derivative():
    # Lemma 33 with K_p: 2 (K_p (q - 1)) o q' = (w^B_B/D)^s o (q* (K_p (q - 1))^s), and the law's
    # proportional term is minus the vector part of the latter: its power is -dV_1/dt.
    rng = np.random.default_rng(6)
    for _ in range(20):
        q, w = _random_pose(rng), rng.normal(size=6)
        power = swap6(w) @ -matrix_pose_error_feedback(K_P, q)
        dV_1 = 2.0 * (K_P @ (q - ONE)) @ pose_derivative(q, w)
        np.testing.assert_allclose(power, -dV_1, rtol=1e-12, atol=1e-14)


def test_the_proportional_term_vanishes_only_at_the_identity_for_an_accepted_k_p():
    VelocityFree(kp=K_P.copy(), kd=K_D.copy()).check()

    def residual(p):
        return matrix_pose_error_feedback(
            K_P, dq_from_pose(Quaternion.exp(p[:3]).as_array(), r_B=p[3:])
        )

    rng = np.random.default_rng(7)
    zeros = 0
    for _ in range(40):
        fit = least_squares(residual, rng.normal(size=6) * [2, 2, 2, 5, 5, 5], xtol=1e-15)
        if np.linalg.norm(fit.fun) < 1e-10:
            zeros += 1
            q = dq_from_pose(Quaternion.exp(fit.x[:3]).as_array(), r_B=fit.x[3:])
            assert np.abs(np.abs(q[0]) - 1.0) < 1e-8 and np.abs(q[4:]).max() < 1e-8
    assert zeros >= 20


def test_a_k_p_with_a_small_scalar_entry_has_another_equilibrium_and_is_refused():
    # K_v = 3 a I: q_r = [-1/2, sqrt(3)/2 n] (a 120 deg error) zeroes the proportional term.
    a = 0.1
    K_p = np.diag([a, 3 * a, 3 * a, 3 * a, 1.0, 1.0, 1.0, 1.0])
    n = np.array([1.0, 2.0, -2.0]) / 3.0
    q = np.concatenate(([-0.5], np.sqrt(3.0) / 2.0 * n, np.zeros(4)))
    np.testing.assert_allclose(matrix_pose_error_feedback(K_p, q), 0.0, atol=1e-15)
    assert np.abs(pose_error_feedback(q)).max() > 0.5  # the scalar law pushes there
    with pytest.raises(ConfigError, match=r"controller\.kp\[0\]\[0\] = 0.1 must be at least half"):
        VelocityFree(kp=K_p).check()


def _bad(change):
    K = K_P.copy()
    change(K)
    return K.tolist()


@pytest.mark.parametrize(
    ("field", "value", "message"),
    [
        ("kp", np.eye(7).tolist(), r"controller\.kp must be a number or an 8x8 matrix"),
        ("kd", [[1.0] * 8] * 7 + [[1.0] * 7], r"controller\.kd must be a number or an 8x8"),
        ("kd", _bad(lambda K: K.__setitem__((1, 2), 0.02)), r"controller\.kd must be symmetric"),
        ("kd", np.diag([1.0] * 7 + [-0.1]).tolist(), r"controller\.kd must be positive definite"),
        ("kp", _bad(lambda K: K.__setitem__((0, 0), np.nan)), r"controller\.kp must be finite"),
        (
            "kp",
            _bad(lambda K: (K.__setitem__((1, 5), 0.01), K.__setitem__((5, 1), 0.01))),
            r"controller\.kp must not couple the real and dual parts",
        ),
        (
            "kp",
            _bad(lambda K: (K.__setitem__((0, 2), 0.01), K.__setitem__((2, 0), 0.01))),
            r"controller\.kp must not couple the real part's scalar",
        ),
        ("kp", 0.0, r"controller\.kp must be positive"),
        ("filter", "euler", r"controller\.filter"),
    ],
)
def test_bad_gains_are_refused_naming_the_field(field, value, message):
    config = VelocityFree(kp=K_P.tolist(), kd=K_D.tolist())
    setattr(config, field, value)
    with pytest.raises(ConfigError, match=message):
        config.check()


def test_a_scenario_names_the_branch_of_a_bad_gain_and_needs_a_sensor_for_zoh():
    scenario = load_scenario("scenarios/orbit_velocity_free_discrete_1hz.yaml")
    bad = copy.deepcopy(scenario)
    bad.branches[2].controller.kd = np.diag([1.0] * 7 + [0.0]).tolist()
    with pytest.raises(ConfigError, match=r"branches\[2\]\.controller\.kd must be positive"):
        validate(bad)
    no_sensor = copy.deepcopy(scenario)
    no_sensor.pose_sensor = None
    no_sensor.branches = no_sensor.branches[1:2]
    with pytest.raises(ConfigError, match=r"branches\[0\]\.controller\.filter zoh"):
        validate(no_sensor)
    with pytest.raises(ConfigError, match="filter zoh samples the pose measurements"):
        TruthFlightComputer(_controller(filter="zoh"), BODY, initial_pose_error=ONE)
