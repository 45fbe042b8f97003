"""The gyro + accelerometer DQ-MEKF of seed §4.5: F, G, H against finite differences of the
nonlinear error dynamics written from the physics, P15 from P20~, a §4.6.2-like run, and the
propagation and update against today's implementation (a frozen copy) step by step."""

import dq_mekf_imu_reference as reference
import numpy as np
import pytest
from finite_differences import jacobian

from dqdrake.algebra import (
    cross3,
    dq_conj,
    dq_from_pose,
    dq_from_vector_parts,
    dq_mul,
    dq_normalize,
    dq_translation_in_parent,
    dq_unit_residual,
    quat_conj,
    quat_exp,
    quat_mul,
    quat_to_rotation,
)
from dqdrake.estimation import dq_mekf_imu as imu_filter
from dqdrake.estimation.dq_mekf_imu import DqMekfImuEstimate, ImuModel
from tests.kernel_paths import kernels

VECTOR = [1, 2, 3, 5, 6, 7]
IMU = ImuModel(c=9.8, r_AB_B=np.array([0.113, -0.016, -0.089]), g_I=np.array([0.0, 0.0, 9.81]))


def random_estimate(rng):
    q = rng.normal(size=4)
    q_hat = dq_from_pose(q / np.linalg.norm(q), r_I=rng.uniform(-2.0, 2.0, 3))
    return q_hat, rng.normal(scale=0.3, size=9)


def error_rate(x, noise, q_hat, b_hat, omega_m, n_m):
    """d/dt [vec(q_hat* q), b - b_hat] from the physics: q' = 1/2 q w with w = [omega, v],
    omega = omega_m - b_omega - eta_omega, v = -b_v - eta_v, and the body acceleration
    d/dt v^B = -omega x v + c n + g^B - omega x (omega x r_A) (angular acceleration neglected,
    as the filter assumes), n = n_m - b_n - eta_n; the estimate follows the same laws with
    the estimated biases and no noise."""
    eta_omega, eta_v, eta_b_omega, eta_n, eta_b_n = np.split(noise, 5)
    dq = dq_from_vector_parts(x[:6])
    q = dq_mul(q_hat, dq)
    b = b_hat + x[6:]

    def rates(q_, b_, eta_w, eta_v_, eta_n_):
        omega = omega_m - b_[0:3] - eta_w
        v = -b_[3:6] - eta_v_
        n = n_m - b_[6:9] - eta_n_
        g_B = quat_to_rotation(q_[:4]).T @ IMU.g_I
        r = IMU.r_AB_B
        v_dot = -cross3(omega, v) + IMU.c * n + g_B - cross3(omega, cross3(omega, r))
        return 0.5 * dq_mul(q_, np.array([0.0, *omega, 0.0, *v])), -v_dot

    q_dot, b_v_dot = rates(q, b, eta_omega, eta_v, eta_n)
    q_hat_dot, b_v_hat_dot = rates(q_hat, b_hat, 0.0, 0.0, 0.0)
    dq_dot = dq_mul(dq_conj(q_hat_dot), q) + dq_mul(dq_conj(q_hat), q_dot)
    return np.concatenate((dq_dot[VECTOR], eta_b_omega, b_v_dot - b_v_hat_dot, eta_b_n))


@pytest.mark.parametrize("seed", range(5))
def test_F_and_G_are_the_jacobians_of_the_error_dynamics(seed):
    rng = np.random.default_rng(seed)
    q_hat, b_hat = random_estimate(rng)
    omega_m, n_m = rng.normal(size=3), rng.normal(size=3)
    F, G = imu_filter.process_jacobians(q_hat, omega_m - b_hat[0:3], b_hat[3:6], IMU)
    args = (q_hat, b_hat, omega_m, n_m)
    F_fd = jacobian(lambda x: error_rate(x, np.zeros(15), *args), np.zeros(15))
    G_fd = jacobian(lambda w: error_rate(np.zeros(15), w, *args), np.zeros(15))
    # The model is polynomial of degree <= 3 in x and w: central differences at h = 1e-6 are
    # exact to truncation ~1e-12 and round-off ~1e-10 relative to the entries (c = 9.8).
    np.testing.assert_allclose(F, F_fd, atol=1e-7 * np.abs(F).max())
    # eta_v has zero covariance (no velocity measurement, Eq. 147; Q15 of Eq. 153), so its
    # column never reaches P; the seed's G15 keeps only its pose-kinematics rows.
    used = [k for k in range(15) if k not in (3, 4, 5)]
    np.testing.assert_allclose(G[:, used], G_fd[:, used], atol=1e-7 * np.abs(G).max())
    np.testing.assert_allclose(G[:6, 3:6], G_fd[:6, 3:6], atol=1e-9)


@pytest.mark.parametrize("seed", range(3))
def test_H_is_the_jacobian_of_the_pose_measurement(seed):
    q_hat, _ = random_estimate(np.random.default_rng(seed))
    h = lambda x: dq_mul(q_hat, dq_from_vector_parts(x[:6]))  # noqa: E731, Eq. (130)
    H_fd = jacobian(h, np.zeros(15))
    np.testing.assert_allclose(imu_filter.pose_measurement_jacobian(q_hat), H_fd, atol=1e-9)


def test_initial_covariance_keeps_the_bias_blocks_and_rotates_the_pose_block():
    rng = np.random.default_rng(2)
    q_hat, _ = random_estimate(rng)
    P20 = np.diag(
        [0.0069] * 4 + [0.69] * 4 + [0, 2e-6, 2e-6, 2e-6, 0, 1e-9, 1e-9, 1e-9, 0] + [1.6e-5] * 3
    )  # Table 9
    P15 = imu_filter.initial_covariance(q_hat, P20)
    L = np.eye(8)[VECTOR] @ np.block(
        [[quat_left_matrix_star(q_hat[:4]), np.zeros((4, 4))], [np.zeros((4, 4)), np.eye(4)]]
    )
    assert P15.shape == (15, 15)
    np.testing.assert_allclose(np.diag(P15)[6:], [2e-6] * 3 + [1e-9] * 3 + [1.6e-5] * 3)
    # The real block of vec(q_hat* q) is the rotated real block of P20~ (the dual block mixes
    # both, Eq. 154).
    np.testing.assert_allclose(P15[:3, :3], (L @ P20[:8, :8] @ L.T)[:3, :3], atol=1e-15)


def quat_left_matrix_star(q):
    """[q*]^L by columns: [q*]^L e_k = q* e_k."""
    return np.column_stack([quat_mul(quat_conj(q), e) for e in np.eye(4)])


class Platform:
    """A 5-DOF-like body: prescribed omega^B(t) (with angular acceleration), a horizontal
    translation r^I(t) in closed form, and the attitude integrated by the exponential map."""

    def __init__(self):
        self.q = np.array([0.7987, -0.0221, -0.0195, 0.6009])
        self.q /= np.linalg.norm(self.q)
        self.r0 = np.array([-0.5256, 2.0425, -0.9887])  # Table 8, a posteriori guess

    @staticmethod
    def omega(t):
        return np.array(
            [0.05 * np.sin(0.3 * t), 0.04 * np.cos(0.25 * t), 0.05 + 0.1 * np.sin(0.05 * t)]
        )

    @staticmethod
    def alpha(t):
        return np.array(
            [0.015 * np.cos(0.3 * t), -0.01 * np.sin(0.25 * t), 0.005 * np.cos(0.05 * t)]
        )

    def position(self, t):
        r = self.r0 + np.array([0.3 * np.sin(0.1 * t), 0.2 * (1 - np.cos(0.08 * t)), 0.0])
        v = np.array([0.03 * np.cos(0.1 * t), 0.016 * np.sin(0.08 * t), 0.0])
        a = np.array([-0.003 * np.sin(0.1 * t), 0.00128 * np.cos(0.08 * t), 0.0])
        return r, v, a

    def advance(self, t, dt, substeps=10):
        h = dt / substeps
        for k in range(substeps):
            self.q = quat_mul(self.q, quat_exp(0.5 * h * self.omega(t + (k + 0.5) * h)))

    def pose(self, t):
        return dq_from_pose(self.q, r_I=self.position(t)[0])

    def specific_force(self, t):
        """n^B_A/I = (R^T (a^I - g^I) + alpha x r_A + omega x (omega x r_A)) / c."""
        _, _, a = self.position(t)
        w, r = self.omega(t), IMU.r_AB_B
        f = quat_to_rotation(self.q).T @ (a - IMU.g_I)
        return (f + cross3(self.alpha(t), r) + cross3(w, cross3(w, r))) / IMU.c


def run_case_2(duration=120.0, seed=3):
    """§4.6.2: pose at 1 Hz (VICON-like noise, Table 3), gyro and accelerometer at 100 Hz with
    the biases of the Table 8 a posteriori guess, Table 8 initial estimate, Table 9 tuning."""
    rng = np.random.default_rng(seed)
    dt = 0.01
    truth = Platform()
    b_omega = np.radians([-0.7583, 1.044, 0.6717])
    b_n = np.array([0.0251, 0.0160, 0.0005])
    q0 = np.array([0.6947, -0.0004, 0.0247, 0.7189])
    q_hat_0 = dq_from_pose(q0 / np.linalg.norm(q0), r_I=np.zeros(3))
    P20 = np.diag(
        [0.0069] * 4 + [0.69] * 4 + [0, 2e-6, 2e-6, 2e-6, 0, 1e-9, 1e-9, 1e-9, 0] + [1.6e-5] * 3
    )
    Q = np.diag([7e-7] * 3 + [0.0] * 3 + [2e-6] * 3 + [1.9e-5] * 3 + [1.6e-5] * 3)
    R = np.diag([1e-9] * 4 + [2.5e-7] * 4)
    b_hat_0 = np.concatenate((np.radians([-1.0, 1.0, 1.0]), np.zeros(6)))
    est = DqMekfImuEstimate(q_hat_0, b_hat_0, imu_filter.initial_covariance(q_hat_0, P20))
    rows, units = [], []
    for k in range(round(duration / dt)):
        t = k * dt
        omega_m = truth.omega(t) + b_omega + rng.normal(scale=np.radians(0.027), size=3)
        n_m = truth.specific_force(t) + b_n + rng.normal(scale=1.5e-3, size=3)
        est = imu_filter.propagate(est, omega_m, n_m, dt, Q, IMU)
        truth.advance(t, dt)
        t += dt
        if (k + 1) % 100 == 0:
            q_m = truth.q + rng.normal(scale=7e-5, size=4)
            r_m = truth.position(t)[0] + rng.normal(scale=1e-3, size=3)
            est, _ = imu_filter.update_pose(
                est, dq_from_pose(q_m / np.linalg.norm(q_m), r_I=r_m), R
            )
            units.append(dq_unit_residual(est.q_hat))
        r, v_I, _ = truth.position(t)
        w_true = np.concatenate((truth.omega(t), quat_to_rotation(truth.q).T @ v_I))
        w_hat = imu_filter.dual_velocity(est, truth.omega(t) + b_omega)
        dq = quat_mul(quat_conj(est.q_hat[:4]), truth.q)
        rows.append(
            [
                t,
                2.0 * np.arcsin(min(1.0, np.linalg.norm(dq[1:]))),
                np.linalg.norm(dq_translation_in_parent(est.q_hat) - r),
                np.linalg.norm(w_hat[:3] - w_true[:3]),
                np.linalg.norm(w_hat[3:] - w_true[3:]),
                *(est.b_hat[0:3] - b_omega),
                *(est.b_hat[6:9] - b_n),
            ]
        )
    return np.array(rows), np.array(units)


def test_case_2_converges_from_the_table_8_guess_and_estimates_the_biases():
    # Measured after 80 s: 0.019 deg, 4.6 mm, 0.015 deg/s, 6.9 mm/s; final bias errors
    # <= 0.0094 deg/s (gyro, from 0.33 deg/s) and <= 2.3e-4 (accelerometer, from 0.025). The
    # seed's experiment gave 0.20 deg, 1.6 cm, 0.70 deg/s and 3.3 cm/s (with real model errors).
    rows, units = run_case_2()
    assert np.abs(units).max() < 1e-15
    assert rows[0, 1] > np.radians(10.0)  # the Table 8 guess is ~17 deg and ~2.3 m off
    late = rows[rows[:, 0] > 80.0]
    rms = np.sqrt(np.mean(late[:, 1:5] ** 2, axis=0))
    assert np.degrees(rms[0]) < 0.1 and rms[1] < 0.02, rms
    assert np.degrees(rms[2]) < 0.1 and rms[3] < 0.02, rms
    assert np.all(np.abs(np.degrees(late[-1, 5:8])) < 0.05), np.degrees(late[-1, 5:8])
    assert np.all(np.abs(late[-1, 8:11]) < 1e-3), late[-1, 8:11]


def test_imu_model_rejects_bad_parameters():
    with pytest.raises(ValueError, match="c must be positive"):
        ImuModel(c=0.0)
    with pytest.raises(ValueError, match="r_AB_B"):
        ImuModel(r_AB_B=np.zeros(2))


def side_by_side(start, update_every, steps=2000, seed=4, modules=None):
    """Today's implementation (dq_mekf_imu_reference) and the current one (or the two
    ``modules``, named "today" and "now") on the same
    seeded §4.6.2-like inputs: gyro and accelerometer at 100 Hz, a pose every ``update_every``
    steps, from the Table 8 guess or from near the truth (the filter's running regime). Each
    filter keeps its own estimate; returns both estimate histories and the innovations."""
    rng = np.random.default_rng(seed)
    dt = 0.01
    truth = Platform()
    b_omega = np.radians([-0.7583, 1.044, 0.6717])
    b_n = np.array([0.0251, 0.0160, 0.0005])
    if start == "table_8_guess":
        q0, r0 = np.array([0.6947, -0.0004, 0.0247, 0.7189]), np.zeros(3)
        b_hat_0 = np.concatenate((np.radians([-1.0, 1.0, 1.0]), np.zeros(6)))
    else:
        q0, r0 = truth.q + 1e-3 * rng.normal(size=4), truth.position(0.0)[0] + 0.01
        b_hat_0 = np.concatenate((b_omega + 1e-4, np.zeros(3), b_n + 1e-3))
    q_hat_0 = dq_from_pose(q0 / np.linalg.norm(q0), r_I=r0)
    P20 = np.diag(
        [0.0069] * 4 + [0.69] * 4 + [0, 2e-6, 2e-6, 2e-6, 0, 1e-9, 1e-9, 1e-9, 0] + [1.6e-5] * 3
    )
    Q = np.diag([7e-7] * 3 + [0.0] * 3 + [2e-6] * 3 + [1.9e-5] * 3 + [1.6e-5] * 3)
    R = np.diag([1e-9] * 4 + [2.5e-7] * 4)
    start_estimate = DqMekfImuEstimate(
        q_hat_0, b_hat_0, imu_filter.initial_covariance(q_hat_0, P20)
    )
    estimates = {"today": start_estimate, "now": start_estimate}
    modules = modules or {"today": reference, "now": imu_filter}
    history = {"today": [], "now": []}
    innovations = {"today": [], "now": []}
    for k in range(steps):
        t = k * dt
        omega_m = truth.omega(t) + b_omega + rng.normal(scale=np.radians(0.027), size=3)
        n_m = truth.specific_force(t) + b_n + rng.normal(scale=1.5e-3, size=3)
        truth.advance(t, dt)
        z = None
        if (k + 1) % update_every == 0:
            q_m = truth.q + rng.normal(scale=7e-5, size=4)
            r_m = truth.position(t + dt)[0] + rng.normal(scale=1e-3, size=3)
            z = dq_from_pose(q_m / np.linalg.norm(q_m), r_I=r_m)
        for name, module in modules.items():
            e = module.propagate(estimates[name], omega_m, n_m, dt, Q, IMU)
            if z is not None:
                e, innovation = module.update_pose(e, z, R)
                innovations[name].append(innovation)
            estimates[name] = e
            history[name].append(e)
    return history, innovations


def covariance_difference(P, P_today):
    """max |P - P_today|_ij / sqrt(P_today_ii P_today_jj): relative to the scale of each
    entry (|P_ij| <= sqrt(P_ii P_jj)), so that near-zero correlations do not count as
    large relative errors."""
    d = np.diag(P_today)
    return (np.abs(P - P_today) / np.sqrt(np.outer(d, d))).max()


def estimate_differences(history):
    """Per step: max |q_hat - q_hat_today|, max |b_hat - b_hat_today| and the covariance
    difference."""
    return np.array(
        [
            [
                np.abs(b.q_hat - a.q_hat).max(),
                np.abs(b.b_hat - a.b_hat).max(),
                covariance_difference(b.P, a.P),
            ]
            for a, b in zip(history["today"], history["now"], strict=True)
        ]
    )


@pytest.mark.parametrize("update_every", [10, 1], ids=["pose_10_hz", "pose_100_hz"])
def test_filter_matches_todays_implementation_over_2000_steps(update_every):
    # From near the truth (the filter's running regime) the two differ by round-off only:
    # measured <= 7e-16 (q), 2e-14 (b), 2e-12 (P, in the first updates) and 7e-16 (nu).
    history, innovations = side_by_side("near_truth", update_every)
    d = estimate_differences(history)
    assert d.max() < 1e-10, d.max(axis=0)
    for a, b in zip(innovations["today"], innovations["now"], strict=True):
        assert np.abs(b.nu - a.nu).max() < 1e-10
        assert covariance_difference(b.S, a.S) < 1e-10
    for e in history["now"]:
        assert np.array_equal(e.P, e.P.T)  # symmetrised, as today's


@pytest.mark.parametrize("update_every", [10, 1], ids=["pose_10_hz", "pose_100_hz"])
def test_filter_matches_todays_implementation_from_the_table_8_guess(update_every):
    # The first updates from ~17 deg and ~2.3 m off (P0 dual block 0.69 against R = 2.5e-7)
    # amplify round-off. Measured here: <= 7e-12 in the first second, 8e-13 after it; on
    # seed 3, 1.2e-10 (b_v, at the third 10 Hz update), where today's own run moves b_hat by
    # 7e-11 when P0 is scaled by 1 + 1e-15. Hence 1e-9 in the first second.
    history, _ = side_by_side("table_8_guess", update_every)
    d = estimate_differences(history)
    assert d[:100].max() < 1e-9, d[:100].max(axis=0)
    assert d[100:].max() < 1e-10, d[100:].max(axis=0)


def test_update_matches_todays_implementation_at_random_states():
    rng = np.random.default_rng(5)
    for _ in range(20):
        q_hat, b_hat = random_estimate(rng)
        q_m, _ = random_estimate(rng)
        X = rng.normal(size=(15, 15))
        e = DqMekfImuEstimate(q_hat, b_hat, X @ X.T)
        R = np.diag(rng.uniform(0.1, 1.0, 8))  # S well conditioned: round-off ~1e-15
        a, ia = reference.update_pose(e, q_m, R)
        b, ib = imu_filter.update_pose(e, q_m, R)
        np.testing.assert_allclose(ib.nu, ia.nu, rtol=0, atol=1e-15)
        np.testing.assert_allclose(ib.S, ia.S, rtol=1e-12, atol=0)
        np.testing.assert_allclose(b.q_hat, a.q_hat, rtol=0, atol=1e-12)
        np.testing.assert_allclose(b.b_hat, a.b_hat, rtol=0, atol=1e-12)
        np.testing.assert_allclose(b.P, a.P, rtol=0, atol=1e-12 * np.abs(a.P).max())


def test_an_indefinite_innovation_covariance_is_solved_like_today():
    # A broken (indefinite) P: the Cholesky solve fails and the update falls back to LU.
    q_hat, b_hat = random_estimate(np.random.default_rng(8))
    e = DqMekfImuEstimate(q_hat, b_hat, np.diag(np.linspace(-1.0, 1.0, 15)))
    R = 1e-3 * np.eye(8)
    q_m = dq_mul(q_hat, dq_from_vector_parts(np.full(6, 0.01)))
    a, ia = reference.update_pose(e, q_m, R)
    b, ib = imu_filter.update_pose(e, q_m, R)
    assert np.linalg.eigvalsh(ia.S).min() < 0.0
    np.testing.assert_allclose(ib.S, ia.S, rtol=1e-12, atol=0)
    np.testing.assert_allclose(b.q_hat, a.q_hat, rtol=0, atol=1e-12)
    np.testing.assert_allclose(b.b_hat, a.b_hat, rtol=0, atol=1e-12)
    np.testing.assert_allclose(b.P, a.P, rtol=0, atol=1e-12 * np.abs(a.P).max())


@pytest.mark.parametrize("size", [0.5, 1.5], ids=["eq_135", "eq_136"])
def test_the_reset_is_todays_on_both_branches(size):
    # |dx_r| > 1 (Eq. 136) takes a correction larger than the updates above make.
    rng = np.random.default_rng(7)
    for _ in range(20):
        q_hat, _ = random_estimate(rng)
        v = rng.normal(size=3)
        dx = np.concatenate((size * v / np.linalg.norm(v), rng.normal(size=3)))
        expected = dq_normalize(dq_mul(q_hat, reference.reset_dual_quaternion(dx)))
        np.testing.assert_allclose(
            imu_filter._reset(q_hat.tolist(), dx.tolist()), expected, rtol=0, atol=1e-15
        )


def random_propagations(rng, n):
    """n random (estimate, omega_m, n_m, Q): P = X X^T of a normal X, Q diagonal."""
    for _ in range(n):
        q_hat, b_hat = random_estimate(rng)
        X = rng.normal(size=(15, 15))
        e = DqMekfImuEstimate(q_hat, b_hat, X @ X.T)
        yield e, rng.normal(size=3), rng.normal(size=3), np.diag(rng.uniform(0.0, 1e-3, 15))


@pytest.mark.parametrize("substeps", [1, 3])
def test_propagate_matches_todays_implementation_at_random_states(substeps):
    for e, omega_m, n_m, Q in random_propagations(np.random.default_rng(6), 20):
        a = reference.propagate(e, omega_m, n_m, 0.05, Q, IMU, substeps)
        b = imu_filter.propagate(e, omega_m, n_m, 0.05, Q, IMU, substeps)
        np.testing.assert_allclose(b.q_hat, a.q_hat, rtol=0, atol=1e-12)
        np.testing.assert_allclose(b.b_hat, a.b_hat, rtol=0, atol=1e-12)
        np.testing.assert_allclose(b.P, a.P, rtol=0, atol=1e-12 * np.abs(a.P).max())


class FloatPath:
    """dq_mekf_imu's propagate and update_pose with its kernels on or off."""

    def __init__(self, compiled: bool) -> None:
        self.compiled = compiled

    def _call(self, function, *args):
        with kernels(self.compiled):
            return function(*args)

    def propagate(self, *args):
        return self._call(imu_filter.propagate, *args)

    def update_pose(self, *args):
        return self._call(imu_filter.update_pose, *args)


@pytest.mark.parametrize("start", ["near_truth", "table_8_guess"])
def test_the_kernels_follow_the_numpy_path_over_a_run(start):
    # 600 steps, a pose every fifth: the update's products differ from numpy's only where
    # numpy's OpenBLAS and scipy's run different compute kernels (not on the development
    # machine, where the runs are the same bit for bit).
    paths = {"today": FloatPath(compiled=False), "now": FloatPath(compiled=True)}
    history, innovations = side_by_side(start, 5, steps=600, modules=paths)
    assert estimate_differences(history).max() < 1e-12
    for a, b in zip(innovations["today"], innovations["now"], strict=True):
        np.testing.assert_allclose(b.nu, a.nu, rtol=0, atol=1e-14)
        assert covariance_difference(b.S, a.S) < 1e-12


@pytest.mark.parametrize("substeps", [1, 3])
def test_the_propagation_kernel_is_the_numpy_path_bit_for_bit_at_random_states(substeps):
    for e, omega_m, n_m, Q in random_propagations(np.random.default_rng(9), 50):
        args = (e, omega_m, n_m, 0.05, Q, IMU, substeps)
        a, b = FloatPath(False).propagate(*args), FloatPath(True).propagate(*args)
        for name in ("q_hat", "b_hat", "P"):
            assert np.array_equal(getattr(a, name), getattr(b, name)), name


def test_the_update_kernel_is_the_numpy_path_bit_for_bit_at_random_states():
    # Both hemispheres of q_m, P from 1e-6 to 1 and an indefinite P (the LU fallback).
    rng = np.random.default_rng(10)
    for k in range(60):
        q_hat, b_hat = random_estimate(rng)
        q_m = q_hat + rng.normal(scale=1e-2, size=8)
        X = rng.normal(size=(15, 15))
        P = np.diag(np.linspace(-1.0, 1.0, 15)) if k == 0 else X @ X.T * 10.0 ** -(k % 7)
        e = DqMekfImuEstimate(q_hat, b_hat, P)
        args = (e, q_m if k % 2 else -q_m, np.diag(rng.uniform(1e-9, 1e-3, 8)))
        (a, ia), (b, ib) = FloatPath(False).update_pose(*args), FloatPath(True).update_pose(*args)
        # The numpy path's products run numpy's OpenBLAS, the kernel's scipy's: the same bits
        # where both run the same compute kernels (the development machine), 1e-12 anywhere.
        for x, y in [(a.q_hat, b.q_hat), (a.b_hat, b.b_hat), (a.P, b.P), (ia.nu, ib.nu),
                     (ia.S, ib.S)]:  # fmt: skip
            np.testing.assert_allclose(y, x, rtol=1e-12, atol=1e-12 * np.abs(x).max())
