"""VSCMG allocation (§6.3): the commands reproduce the requested moment, the modes, the
weighting's response to singularity, wheel-speed equalization, non-operational units, and
the deadzone-compensation pulses."""

import dataclasses as dc

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from dqdrake.config import ConfigError
from dqdrake.platform.allocation.vscmg import (
    Cluster,
    VscmgAllocation,
    allocate,
    deadzone_pulses,
    steering_terms,
    torque_for_two_plus_one,
)
from dqdrake.platform.parameters import PlatformParameters

CLUSTER = Cluster.from_parameters(PlatformParameters())
ALL_FOUR = np.ones(4)


def random_case(rng):
    gamma = rng.uniform(0, 2 * np.pi, 4)
    Omega = rng.uniform(100, 300, 4) * rng.choice([-1, 1], 4)
    omega = rng.normal(scale=0.1, size=3)
    tau = rng.normal(scale=0.05, size=3)
    return gamma, Omega, omega, tau


def produced(case, a, config):
    """C gamma_dot + D Omega_dot with the commands (Eq. 216 with the full 4 columns)."""
    C, D, L_tau = steering_terms(CLUSTER, *case)
    return C @ a.gamma_dot + D @ a.Omega_dot, L_tau


@pytest.mark.parametrize("mode", ["vscmg", "rw", "cmg"])
def test_commands_reproduce_the_requested_moment(mode):
    # CMG mode with alpha_0 = 0 is the exact pseudo-inverse; its robust form is checked below.
    config = VscmgAllocation(operational=ALL_FOUR, mode=mode, alpha_0=0.0)
    rng = np.random.default_rng(0)
    for _ in range(200):
        case = random_case(rng)
        a = allocate(CLUSTER, config, *case)
        if np.linalg.matrix_rank(a.Q) < 3:
            continue
        got, want = produced(case, a, config)
        np.testing.assert_allclose(got, want, atol=1e-9 * max(1.0, np.abs(want).max()))
        if mode == "rw":
            assert np.all(a.gamma_dot == 0.0)
        if mode == "cmg":
            assert np.all(a.Omega_dot == 0.0)


def test_singularity_robust_cmg_steering_trades_torque_error_for_bounded_rates():
    # Away from singularity (alpha = alpha_0 exp(-mu det(C C^T)) small) the moment error is
    # small; at the singular gamma = pi/2 the exact pseudo-inverse's rates blow up, the robust
    # ones stay bounded (Eqs. 227-230).
    config = VscmgAllocation(operational=ALL_FOUR, mode="cmg")
    rng = np.random.default_rng(1)
    for _ in range(50):
        case = random_case(rng)
        a = allocate(CLUSTER, config, *case, t=rng.uniform(0, 10))
        C = steering_terms(CLUSTER, *case)[0]
        got, want = produced(case, a, config)
        alpha = config.alpha_0 * np.exp(-config.mu * np.linalg.det(C @ C.T))
        assert (
            np.linalg.norm(got - want)
            <= 5 * alpha / np.linalg.svd(C)[1][-1] ** 2 * np.linalg.norm(want) + 1e-9
        )
    near = (
        np.full(4, np.pi / 2 - 1e-4),
        np.full(4, 180.0),
        np.zeros(3),
        np.array([0.02, 0.0, 0.0]),
    )
    exact = allocate(CLUSTER, dc.replace(config, alpha_0=0.0), *near)
    robust = allocate(CLUSTER, config, *near, t=1.0)
    assert np.abs(robust.gamma_dot).max() < 0.01 * np.abs(exact.gamma_dot).max()


def test_wheel_accelerations_grow_as_the_gimbals_approach_a_singularity():
    # At gamma = pi/2 every transverse axis is -K_S: C loses rank and sigma_c grows; the
    # VSCMG weighting (Eq. 223) then moves the torque to the wheels.
    config = VscmgAllocation(operational=ALL_FOUR)
    tau = np.array([0.02, -0.01, 0.0])
    results = []
    for delta in (1.0, 0.3, 0.1, 0.03, 0.01):
        gamma = np.full(4, np.pi / 2 - delta)
        a = allocate(CLUSTER, config, gamma, np.full(4, 180.0), np.zeros(3), tau)
        results.append((a.sigma_c, np.linalg.norm(a.Omega_dot)))
    sigma, accel = np.array(results).T
    assert np.all(np.diff(sigma) > 0) and np.all(np.diff(accel) > 0), results


def test_equalization_decays_the_wheel_speed_spread_exponentially():
    config = VscmgAllocation(operational=ALL_FOUR, k2=0.5)
    gamma, Omega = np.array([0.3, 1.0, 2.0, 4.0]), np.array([150.0, 200.0, 170.0, 220.0])
    dt, k2 = 1e-3, config.k2

    def spread(O):
        e = O - O.mean()
        return 0.5 * e @ e

    J0 = spread(Omega)
    for _ in range(2000):  # 2 s with the commands held over each step
        a = allocate(CLUSTER, config, gamma, Omega, np.zeros(3), np.zeros(3))
        gamma, Omega = gamma + dt * a.gamma_dot, Omega + dt * a.Omega_dot
    assert spread(Omega) == pytest.approx(J0 * np.exp(-k2 * 2.0), rel=0.01)


def test_a_non_operational_unit_gets_no_command_and_the_others_still_produce_the_moment():
    config = VscmgAllocation(operational=np.array([1.0, 1.0, 1.0, 0.0]))
    rng = np.random.default_rng(3)
    for _ in range(50):
        case = random_case(rng)
        a = allocate(CLUSTER, config, *case)
        assert a.gamma_dot[3] == 0.0 and a.Omega_dot[3] == 0.0
        got, want = produced(case, a, config)
        np.testing.assert_allclose(got, want, atol=1e-9 * max(1.0, np.abs(want).max()))
    # All four wheels' momentum enters L_tau (§6.3.5) even with one unit off.
    case = random_case(rng)
    _, _, L_all = steering_terms(CLUSTER, *case)
    np.testing.assert_allclose(allocate(CLUSTER, config, *case).L, L_all)


def test_two_plus_one_rule_keeps_only_the_vertical_inertial_torque():
    R_IS = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    tau = torque_for_two_plus_one(np.array([1.0, 2.0, 3.0]), R_IS)
    np.testing.assert_allclose(R_IS @ tau, [0.0, 0.0, 3.0], atol=1e-15)


def test_bad_configuration_is_named():
    with pytest.raises(ConfigError, match=r"actuators\.mode must be one of"):
        VscmgAllocation(mode="magic").check()
    with pytest.raises(ConfigError, match=r"actuators\.operational must be four 0/1 flags"):
        VscmgAllocation(operational=np.zeros(4)).check()


@settings(max_examples=60, deadline=None)
@given(
    commands=st.lists(
        st.lists(st.floats(-0.2, 0.2, allow_nan=False), min_size=4, max_size=4),
        min_size=1,
        max_size=300,
    )
)
def test_deadzone_pulses_execute_the_commanded_angle_outside_the_deadzone(commands):
    rate, period = np.radians(4.0), 0.01
    owed, executed, commanded = np.zeros(4), np.zeros(4), np.zeros(4)
    for gamma_dot in np.asarray(commands):
        issued, owed = deadzone_pulses(gamma_dot, owed, rate, period)
        assert np.all((issued == 0.0) | (np.abs(issued) >= rate))
        executed += issued * period
        commanded += gamma_dot * period
        assert np.all(np.abs(commanded - executed) < rate * period + 1e-15)
        np.testing.assert_allclose(commanded - executed, owed, atol=1e-15)


def test_deadzone_pulses_give_a_slow_command_its_mean_rate():
    rate, period, slow = np.radians(4.0), 0.01, np.radians(1.0)
    owed, issued = np.zeros(1), []
    for _ in range(400):
        out, owed = deadzone_pulses(np.array([slow]), owed, rate, period)
        issued.append(out[0])
    issued = np.array(issued)
    assert set(np.round(np.degrees(issued), 9)) == {0.0, 4.0}
    assert np.mean(issued) == pytest.approx(slow, rel=1e-2)
