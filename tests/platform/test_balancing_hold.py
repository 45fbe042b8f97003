"""The balancing capture's gyro-bias estimate and hold law, on synthetic holds: the stage still
turns a little while held, and that turn must not pass into the bias."""

import numpy as np
import pytest

from dqdrake.algebra import quat_mul
from dqdrake.platform.balancing.procedure import (
    _AT,
    _SIZE,
    PERIOD,
    BalancingProcedure,
    MassBalancer,
)
from dqdrake.platform.parameters import PlatformParameters
from dqdrake.units import DEG

BIAS = np.radians([0.20, -0.15, 0.05])  # [rad/s]
SIGMA = np.radians(0.05)  # the rate gyros' noise per sample [rad/s]


@pytest.fixture(scope="module")
def balancer():
    return MassBalancer(BalancingProcedure(), PlatformParameters(balance_mass=1.0))


def turn(angle_deg: float, axis) -> np.ndarray:
    """The quaternion of a turn by angle_deg about the unit axis."""
    half = 0.5 * angle_deg * DEG
    return np.concatenate(([np.cos(half)], np.sin(half) * np.asarray(axis, float)))


def held_samples(omega_true, seconds, rng=None, q_0=None):
    """(q_SI, omega_m) per cycle of a stage turning at the constant body rate omega_true from
    q_0 (level by default), the gyros with the bias and, given ``rng``, their noise."""
    q = np.array([1.0, 0.0, 0.0, 0.0]) if q_0 is None else q_0
    dq = turn(
        np.degrees(np.linalg.norm(omega_true) * PERIOD), omega_true / np.linalg.norm(omega_true)
    )
    for _ in range(round(seconds / PERIOD) + 1):
        noise = np.zeros(3) if rng is None else SIGMA * rng.standard_normal(3)
        yield q, omega_true + BIAS + noise
        q = quat_mul(q, dq)


def last_estimate(balancer, samples, q_hold, t_0=0.0):
    """What the hold gives after the last of ``samples``, taken one cycle apart from t_0."""
    x = np.zeros(_SIZE)
    estimate = None
    for k, (q_SI, omega_m) in enumerate(samples):
        estimate = balancer._accumulate_hold(x, t_0 + k * PERIOD, q_SI, omega_m, q_hold)
    return estimate


def test_the_turn_while_held_does_not_pass_into_the_bias(balancer):
    rng = np.random.default_rng(3)
    # 0.15 deg/s across the hold: 0.45 deg in 3 s, the hold's tolerance being 0.3 deg each side.
    omega_true = np.radians([0.12, -0.09, 0.0])
    q_hold = turn(0.225, [0.8, -0.6, 0.0])
    bias, turn_rate, _ = last_estimate(balancer, held_samples(omega_true, 3.0, rng), q_hold)
    # The noise's mean over 300 samples: sigma / sqrt(300) = 0.003 deg/s per axis.
    assert np.max(np.abs(bias - BIAS)) < 4 * SIGMA / np.sqrt(300)
    assert turn_rate == pytest.approx(np.linalg.norm(omega_true), rel=1e-5)
    # The plain mean of the gyros would carry the turn: 0.15 deg/s, 50 standard errors.
    assert np.max(np.abs(bias + omega_true - BIAS)) > 0.1 * DEG


def test_without_noise_the_bias_is_exact_on_a_tilted_hold(balancer):
    """Held 10 deg from level, turning about a tilted axis, with no noise: the bias comes out
    to the rectangle rule's error (1e-9 deg/s here). The turn taken in I instead of the start
    body frame is off by 0.016 deg/s, one sample too many or too few by 0.001-0.004 deg/s."""
    q_hold = turn(10.0, [1.0, 0.0, 0.0])
    omega_true = np.radians([0.05, 0.08, -0.06])
    axis = omega_true / np.linalg.norm(omega_true)
    q_0 = quat_mul(q_hold, turn(-0.2, axis))  # the 0.4 deg turn passes the hold mid-way
    samples = held_samples(omega_true, 4.0, q_0=q_0)
    bias, turn_rate, t_mid = last_estimate(balancer, samples, q_hold, t_0=7.0)
    assert np.max(np.abs(bias - BIAS)) < 1e-5 * DEG
    assert turn_rate == pytest.approx(np.linalg.norm(omega_true), rel=1e-5)
    assert t_mid == pytest.approx(7.0 + 2.0)  # the middle of the 4 s span from t = 7 s


def test_the_span_restarts_when_the_stage_leaves_the_tolerance(balancer):
    rng = np.random.default_rng(4)
    x = np.zeros(_SIZE)
    q_hold = np.array([1.0, 0.0, 0.0, 0.0])
    away = turn(0.5, [1.0, 0.0, 0.0])
    for q_SI, omega_m in held_samples(np.radians([0.01, 0.0, 0.0]), 2.0, rng):
        assert balancer._accumulate_hold(x, 0.0, q_SI, omega_m, q_hold) is None
    assert x[_AT["bias_count"]][0] > 0
    assert balancer._accumulate_hold(x, 0.0, away, BIAS, q_hold) is None
    assert x[_AT["bias_count"]][0] == 0.0
    # Only after bias_s (3 s) held again does an estimate come.
    samples = list(held_samples(np.radians([0.01, 0.0, 0.0]), 3.0, rng))
    estimates = [balancer._accumulate_hold(x, 0.0, q, w, q_hold) for q, w in samples]
    assert all(e is None for e in estimates[:-1]) and estimates[-1] is not None


def test_the_hold_integral_stops_while_the_error_is_limited(balancer):
    x = np.zeros(_SIZE)
    A_s = np.eye(3, 4)
    tilted = turn(10.0, [1.0, 0.0, 0.0])
    level = np.array([1.0, 0.0, 0.0, 0.0])
    balancer._hold(x, tilted, np.zeros(3), level, A_s)
    assert np.all(x[_AT["integral"]] == 0.0)
    near = turn(1.0, [1.0, 0.0, 0.0])
    balancer._hold(x, near, np.zeros(3), level, A_s)
    assert x[_AT["integral"]][0] == pytest.approx(1 * DEG * PERIOD, rel=1e-4)  # 2 sin(phi / 2)


def test_two_holds_give_the_bias_drift_the_release_extrapolates(balancer):
    """The gyros' bias drifts linearly (their model: b + d t): the bias of two holds, each at
    its span's middle, gives d, and the release subtracts b + d (t - t_hold)."""
    x = np.zeros(_SIZE)
    drift = np.radians([0.0012, -0.0023, -0.001])  # the shipped gyros' drift [rad/s^2]
    balancer._new_bias(x, BIAS, 20.0)
    assert np.all(x[_AT["drift"]] == 0.0)  # one hold: no drift yet
    balancer._new_bias(x, BIAS + 45.0 * drift, 65.0)
    np.testing.assert_allclose(x[_AT["drift"]], drift, rtol=1e-12)
    assert x[_AT["bias_time"]][0] == 65.0
    omega = np.radians([0.3, -0.1, 0.2])
    omega_m = omega + BIAS + drift * (85.0 - 20.0)  # bias(t) = BIAS + d (t - 20), at t = 85 s
    np.testing.assert_allclose(balancer._corrected_rate(x, omega_m, 85.0), omega, atol=1e-15)
