"""The platform references (§6.7.1-§6.7.4): analytic rates against finite differences of the
profiles' own poses, the five phases' geometry, and the §6.6 controller interface."""

import numpy as np
import pytest

import dqdrake.compiled
from dqdrake.algebra import (
    dq_from_pose,
    dq_translation_in_parent,
    euler321_to_quat,
    quat_conj,
    quat_mul,
    quat_to_rotation,
)
from dqdrake.platform.control_interface import (
    allocation_command,
    planar_dual_velocity,
    planar_pose,
)
from dqdrake.platform.reference import (
    EulerSinusoidReference,
    FivePhasePoseReference,
    SteppedAttitude,
    reference_signals,
)

PROFILES = {
    "delayed_sinusoid": EulerSinusoidReference(start=40.0),
    "five_phase": FivePhasePoseReference(),
}


def finite_difference_velocity(profile, t, h=1e-5):
    """w^D_D/I from central differences of q_DI(t): omega^D = 2 vec(q* dq/dt) and
    v^D = R_DI dr^I/dt."""
    q = [reference_signals(profile, t + s)[0] for s in (-h, 0.0, h)]
    dq = (q[2][:4] - q[0][:4]) / (2 * h)
    omega = 2.0 * quat_mul(quat_conj(q[1][:4]), dq)[1:]
    dr = (dq_translation_in_parent(q[2]) - dq_translation_in_parent(q[0])) / (2 * h)
    return np.concatenate((omega, quat_to_rotation(q[1][:4]).T @ dr))


@pytest.mark.parametrize("name", PROFILES)
@pytest.mark.parametrize("t", [5.0, 41.3, 57.0, 99.0, 123.4, 170.0])
def test_dual_velocity_and_acceleration_match_finite_differences(name, t):
    profile = PROFILES[name]
    _, w, w_dot = reference_signals(profile, t)
    np.testing.assert_allclose(w, finite_difference_velocity(profile, t), atol=1e-8)
    h = 1e-4
    numeric = (reference_signals(profile, t + h)[1] - reference_signals(profile, t - h)[1]) / (
        2 * h
    )
    np.testing.assert_allclose(w_dot, numeric, atol=1e-8)


def test_five_phases_follow_the_seed():
    p = FivePhasePoseReference()
    assert p.duration == 180.0
    np.testing.assert_allclose(p.phase_starts(), [20.0, 40.0, 100.0, 160.0])

    def pose(t):
        q, w, _ = reference_signals(p, t)
        return q, dq_translation_in_parent(q), w

    q, r, w = pose(10.0)  # phase 1 holds phase 2's pose
    np.testing.assert_allclose(r, [3.003, 2.151, 0.0])
    np.testing.assert_allclose(q[:4], euler321_to_quat(-np.pi / 2, 0.0, 0.0), atol=1e-15)
    for t in (40.0, 100.0, 160.0):  # the path is continuous across the phase changes
        np.testing.assert_allclose(pose(t - 1e-9)[1], pose(t)[1], atol=1e-8)
    centre = np.array([1.803, 2.151, 0.0])
    for t in (45.0, 70.0, 95.0):  # on the circle, -J_S toward the centre, at 2 pi / 240 rad/s
        q, r, w = pose(t)
        assert np.linalg.norm(r - centre) == pytest.approx(1.2)
        minus_J = -quat_to_rotation(q[:4])[:, 1]
        np.testing.assert_allclose(minus_J, (centre - r) / 1.2, atol=1e-12)
        assert w[2] == pytest.approx(2 * np.pi / 240)
        assert np.linalg.norm(w[3:]) == pytest.approx(1.2 * 2 * np.pi / 240)
    np.testing.assert_allclose(pose(130.0)[1], [1.803, 3.351 - 1.2 * 30 / 60, 0.0])
    np.testing.assert_allclose(pose(175.0)[1], [1.803, 2.151, 0.0])
    np.testing.assert_allclose(pose(175.0)[2], np.zeros(6))


def test_delayed_sinusoid_and_steps():
    profile = EulerSinusoidReference(start=40.0)
    assert profile(39.9)[0] == pytest.approx(np.zeros(3))
    np.testing.assert_allclose(profile(65.0)[0], np.radians([30.0, 0.0, 0.0]), atol=1e-12)
    steps = SteppedAttitude(
        np.zeros(3), (42.0, 68.0), (np.radians([-3, -3, 0]), np.radians([3, 3, 0]))
    )
    np.testing.assert_allclose(steps(50.0)[0], np.radians([-3, -3, 0]))
    np.testing.assert_allclose(steps(70.0)[0], np.zeros(3), atol=1e-15)


def test_the_controller_sees_a_planar_platform():
    rng = np.random.default_rng(3)
    q = euler321_to_quat(*rng.normal(size=3))
    q_SI = dq_from_pose(q, r_I=[1.0, 2.0, -1.006])
    w = rng.normal(size=6)
    q_p, w_p = planar_pose(q_SI), planar_dual_velocity(q_SI, w)
    np.testing.assert_allclose(q_p[:4], q)
    np.testing.assert_allclose(dq_translation_in_parent(q_p), [1.0, 2.0, 0.0], atol=1e-15)
    R_IS = quat_to_rotation(q)
    v_I = R_IS @ w[3:]
    np.testing.assert_allclose(R_IS @ w_p[3:], [v_I[0], v_I[1], 0.0], atol=1e-15)
    np.testing.assert_allclose(w_p[:3], w[:3])


def test_allocation_command_by_configuration():
    q = euler321_to_quat(0.4, 0.1, -0.2)
    f_c = np.array([1.0, -2.0, 3.0, 0.1, 0.2, 0.3])
    f_I = quat_to_rotation(q) @ f_c[:3]
    np.testing.assert_allclose(allocation_command(f_c, q, "5dof", True), [*f_I[:2], 0.1, 0.2, 0.3])
    np.testing.assert_allclose(allocation_command(f_c, q, "3dof", True), [0, 0, 0.1, 0.2, 0.3])
    np.testing.assert_array_equal(allocation_command(f_c, q, "5dof", False), np.zeros(5))


@pytest.mark.parametrize("enabled", [False, True], ids=["numpy", "compiled"])
def test_the_interface_kernels_follow_the_numpy_path(enabled, monkeypatch):
    # Both paths against the numpy path's own expressions (the same bits where numpy's
    # OpenBLAS runs scipy's compute kernels, as on the development machine).
    monkeypatch.setattr(dqdrake.compiled, "ENABLED", enabled)
    rng = np.random.default_rng(15)
    planar = np.diag([1.0, 1.0, 0.0])
    for _ in range(300):
        q = euler321_to_quat(*rng.uniform(-3, 3, 3))
        q_SI, w, f_c = (
            dq_from_pose(q, r_I=rng.normal(size=3)),
            rng.normal(size=6),
            rng.normal(size=6),
        )
        R_IS = quat_to_rotation(q)
        pose = dq_from_pose(q, r_I=planar @ dq_translation_in_parent(q_SI))
        velocity = np.concatenate((w[:3], R_IS.T @ (planar @ (R_IS @ w[3:]))))
        command = np.concatenate(((R_IS @ f_c[:3])[:2], f_c[3:]))
        for got, expected in [(planar_pose(q_SI), pose), (planar_dual_velocity(q_SI, w), velocity),
                              (allocation_command(f_c, q, "5dof", True), command)]:  # fmt: skip
            np.testing.assert_allclose(got, expected, rtol=1e-15, atol=1e-15)
