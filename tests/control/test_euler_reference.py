"""The Euler-angle reference: omega is the body rate of the attitude it outputs (finite
differences of q_DI(t)), and omega_dot the derivative of omega."""

import numpy as np

from dqdrake.algebra import euler321_to_quat, quat_conj, quat_mul
from dqdrake.platform.euler_reference import EulerAttitudeReference, EulerSinusoid, body_rates


def test_rates_match_finite_differences_of_the_attitude():
    profile = EulerSinusoid(
        amplitude=np.radians([30.0, 10.0, 5.0]), period=np.array([100.0, 70.0, 50.0]),
        phase=np.array([0.0, 0.3, 1.0]),
    )  # fmt: skip
    h = 1e-5
    for t in np.linspace(0.0, 100.0, 23):

        def q(s):
            return euler321_to_quat(*profile.angles(s)[0])

        # omega^D = 2 q* dq/dt (the body-frame rate of q_DI, Eq. 51's real part).
        dq = (q(t + h) - q(t - h)) / (2 * h)
        omega_fd = 2 * quat_mul(quat_conj(q(t)), dq)[1:]
        omega, omega_dot = body_rates(*profile.angles(t))
        np.testing.assert_allclose(omega, omega_fd, atol=1e-9)
        fd = (body_rates(*profile.angles(t + h))[0] - body_rates(*profile.angles(t - h))[0]) / (
            2 * h
        )
        np.testing.assert_allclose(omega_dot, fd, atol=1e-9)


def test_system_outputs_the_seed_profile():
    system = EulerAttitudeReference(EulerSinusoid())
    context = system.CreateDefaultContext()
    context.SetTime(25.0)  # psi = 30 deg (a quarter of its 100 s period), phi = 0
    q = system.GetOutputPort("pose").Eval(context)
    np.testing.assert_allclose(q[:4], euler321_to_quat(np.radians(30.0), 0.0, 0.0), atol=1e-15)
    w = system.GetOutputPort("dual_velocity").Eval(context)
    # psi' = 0 at its peak; phi' = 5 deg * 2 pi / 50 s * cos(pi) about I_D.
    np.testing.assert_allclose(w[:3], [-np.radians(5.0) * 2 * np.pi / 50, 0.0, 0.0], atol=1e-15)
