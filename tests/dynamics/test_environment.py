"""Orbital environment dual forces, Eqs. (72)-(78), against potentials and point-mass sums."""

import itertools

import numpy as np
import pytest

from dqdrake.algebra import dual_inertia_matrix, quat_to_rotation
from dqdrake.dynamics import (
    J2_EARTH,
    MU_EARTH,
    R_EARTH,
    environment_dual_force,
    gravity_acceleration,
    gravity_dual_force,
    gravity_gradient_dual_force,
    gravity_gradient_torque,
    j2_acceleration,
    j2_dual_force,
)

MASS = 150.0
INERTIA = np.array([[40.0, 1.5, -2.0], [1.5, 55.0, 3.0], [-2.0, 3.0, 60.0]])
M = dual_inertia_matrix(MASS, INERTIA)
Q_BI = np.array([0.8, -0.2, 0.5, 0.26]) / np.linalg.norm([0.8, -0.2, 0.5, 0.26])
R_I = np.array([4200e3, -3900e3, 4100e3])
R_B = quat_to_rotation(Q_BI).T @ R_I  # r^B = R_IB^T r^I


def random_orbit_positions(n, seed):
    rng = np.random.default_rng(seed)
    u = rng.normal(size=(n, 3))
    return (u / np.linalg.norm(u, axis=1, keepdims=True)) * rng.uniform(6700e3, 42000e3, (n, 1))


def gradient(V, r, h):
    return np.array([(V(r + h * e) - V(r - h * e)) / (2.0 * h) for e in np.eye(3)])


def test_constants_are_the_seeds():
    assert MU_EARTH == pytest.approx(398600.4418e9, rel=1e-15)
    assert J2_EARTH == 0.0010826267
    assert R_EARTH == 6378.137e3


@pytest.mark.parametrize("r", random_orbit_positions(4, seed=1))
def test_gravity_acceleration_is_minus_gradient_of_point_mass_potential(r):
    # V = -mu/|r|; central differences with h = 10 m: truncation (h/r)^2 ~ 1e-12, round-off
    # eps |V| / (h |a|) = eps r / h <= 1e-9, relative.
    a_fd = -gradient(lambda p: -MU_EARTH / np.linalg.norm(p), r, h=10.0)
    np.testing.assert_allclose(gravity_acceleration(r), a_fd, rtol=1e-7)


def test_gravity_acceleration_is_frame_independent():
    R = quat_to_rotation(Q_BI)
    np.testing.assert_allclose(gravity_acceleration(R @ R_B), R @ gravity_acceleration(R_B))
    assert np.linalg.norm(gravity_acceleration([R_EARTH, 0.0, 0.0])) == pytest.approx(9.798, 1e-4)


def j2_potential(r):
    """V_J2 = mu/|r| J2 (Re/|r|)^2 P2(z/|r|), the J2 part of V = -mu/r [1 - J2 (Re/r)^2 P2]."""
    n = np.linalg.norm(r)
    return MU_EARTH / n * J2_EARTH * (R_EARTH / n) ** 2 * 0.5 * (3.0 * (r[2] / n) ** 2 - 1.0)


@pytest.mark.parametrize(
    "r",
    [*random_orbit_positions(5, seed=2), np.array([7000e3, 0.0, 0.0]), np.array([0.0, 0, 7e6])],
)
def test_j2_acceleration_is_minus_gradient_of_j2_potential(r):
    # As for point-mass gravity: |a_J2| ~ 3 |V_J2| / r, so round-off eps r / (3 h) <= 3e-10 and
    # truncation (h/r)^2 ~ 1e-12 for h = 10 m, relative to |a_J2|.
    a_fd = -gradient(j2_potential, r, h=10.0)
    a = j2_acceleration(r)
    assert np.linalg.norm(a - a_fd) <= 1e-7 * np.linalg.norm(a)


def test_j2_pulls_harder_at_the_equator_and_pushes_out_at_the_pole():
    scale = 1.5 * MU_EARTH * J2_EARTH * R_EARTH**2 / 7000e3**4
    np.testing.assert_allclose(j2_acceleration([7000e3, 0, 0]), [-scale, 0, 0], rtol=1e-14)
    np.testing.assert_allclose(j2_acceleration([0, 0, 7000e3]), [0, 0, 2 * scale], rtol=1e-14)


@pytest.mark.parametrize("seed", range(3))
def test_gravity_gradient_torque_matches_point_mass_sum(seed):
    rng = np.random.default_rng(seed)
    rho = rng.uniform([-0.5, -0.3, -0.2], [0.5, 0.3, 0.2], (300, 3))
    m = rng.uniform(0.1, 1.0, 300)
    rho -= (m @ rho) / m.sum()  # about the centre of mass
    inertia = np.einsum("i,ij,ik->jk", m, rho, rho)
    inertia = np.trace(inertia) * np.eye(3) - inertia
    u = rng.normal(size=3)
    r_B = 7000e3 * u / np.linalg.norm(u)
    a_0 = gravity_acceleration(r_B)  # its torque sums to zero; subtracting it saves round-off
    torque = sum(
        np.cross(rho_i, m_i * (gravity_acceleration(r_B + rho_i) - a_0))
        for rho_i, m_i in zip(rho, m, strict=True)
    )
    # Eq. (74) is the first term of the expansion in |rho|/|r|; the next is smaller by
    # ~ |rho|_max / |r| = 8e-8 (the cloud has no central symmetry): 10x that, relative.
    tol = 10.0 * np.linalg.norm(rho, axis=1).max() / np.linalg.norm(r_B)
    expected = gravity_gradient_torque(r_B, inertia)
    assert np.linalg.norm(torque - expected) <= tol * np.linalg.norm(expected)


def test_gravity_dual_force_is_mass_times_gravity_with_no_torque():
    f = gravity_dual_force(M, R_B)
    np.testing.assert_allclose(f[:3], MASS * gravity_acceleration(R_B), rtol=1e-14)
    np.testing.assert_array_equal(f[3:], 0.0)


def test_gravity_gradient_dual_force_is_a_pure_torque():
    f = gravity_gradient_dual_force(M, R_B)
    np.testing.assert_array_equal(f[:3], 0.0)
    np.testing.assert_allclose(f[3:], gravity_gradient_torque(R_B, INERTIA), rtol=1e-12)


def test_gravity_gradient_vanishes_along_a_principal_axis():
    moments, axes = np.linalg.eigh(INERTIA)
    tau = gravity_gradient_torque(7000e3 * axes[:, 0], INERTIA)
    assert np.linalg.norm(tau) <= 1e-12 * 3 * MU_EARTH / 7000e3**3 * moments[-1]


def test_j2_dual_force_is_mass_times_body_frame_j2_acceleration():
    f = j2_dual_force(M, Q_BI, R_I)
    np.testing.assert_allclose(
        f[:3], MASS * quat_to_rotation(Q_BI).T @ j2_acceleration(R_I), rtol=1e-12
    )
    np.testing.assert_array_equal(f[3:], 0.0)


F_D = np.array([1e-3, -2e-3, 5e-4, 1e-5, 2e-5, -3e-5])


@pytest.mark.parametrize(
    ("gravity", "j2", "gravity_gradient", "f_d"),
    [
        (*switches, f_d)
        for switches in itertools.product([False, True], repeat=3)
        for f_d in (None, F_D)
    ],
)
def test_environment_dual_force_sums_the_switched_on_terms(gravity, j2, gravity_gradient, f_d):
    expected = np.zeros(6)
    if gravity:
        expected[:3] += MASS * gravity_acceleration(R_B)
    if j2:
        expected[:3] += MASS * quat_to_rotation(Q_BI).T @ j2_acceleration(R_I)
    if gravity_gradient:
        expected[3:] += gravity_gradient_torque(R_B, INERTIA)
    if f_d is not None:
        expected += f_d
    f = environment_dual_force(
        M, Q_BI, R_I, gravity=gravity, j2=j2, gravity_gradient=gravity_gradient, f_d=f_d
    )
    np.testing.assert_allclose(f, expected, rtol=1e-12, atol=1e-15)


@pytest.mark.parametrize(
    ("call", "name"),
    [
        (lambda: gravity_acceleration([1.0, 2.0]), "r"),
        (lambda: gravity_acceleration([0.0, 0.0, 0.0]), "r"),
        (lambda: gravity_acceleration([np.nan, 0.0, 7e6]), "r"),
        (lambda: gravity_gradient_torque(np.zeros(3), INERTIA), "r_B"),
        (lambda: gravity_gradient_torque(R_B, np.eye(2)), "inertia"),
        (lambda: j2_acceleration(np.zeros(4)), "r_I"),
        (lambda: gravity_dual_force(M, [0.0, 0.0, 0.0]), "r_B"),
        (lambda: gravity_dual_force(M[:6, :6], R_B), "M"),
        (lambda: gravity_gradient_dual_force(M, R_B[:2]), "r_B"),
        (lambda: j2_dual_force(M, np.zeros(8), R_I), "q_BI"),
        (lambda: j2_dual_force(M, 2.0 * Q_BI, R_I), "q_BI"),
        (lambda: j2_dual_force(M, Q_BI, np.zeros(3)), "r_I"),
        (lambda: environment_dual_force(M, Q_BI, [7e6, 0.0]), "r_I"),
        (lambda: environment_dual_force(M, Q_BI, R_I, f_d=np.zeros(3)), "f_d"),
    ],
)
def test_bad_input_raises_value_error_naming_the_argument(call, name):
    with pytest.raises(ValueError, match=rf"^{name} must"):
        call()
