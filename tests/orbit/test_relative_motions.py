"""Relative motions of D in T: the ellipse of §3.3.2 and the three phases of §5.3.1."""

import itertools

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from dqdrake.orbit.elements import MOLNIYA
from dqdrake.orbit.target_reference import ApproachCircumnavigateDock, Ellipse

N = MOLNIYA.mean_motion()


def _integrate_position(motion, r0, t_end):
    """r^T(t) = r0 + integral of v^T, with steps stopping at the phase boundaries."""
    sol = solve_ivp(
        lambda t, r: motion.motion(t, N)[2],
        (0.0, t_end),
        r0,
        method="DOP853",
        rtol=1e-12,
        atol=1e-10,
        dense_output=True,
        max_step=50.0,
    )
    return sol


def test_three_phases_end_at_contact_and_keep_the_circle_radius():
    motion = ApproachCircumnavigateDock()
    t1, t2, t3 = motion.phase_ends(N)
    assert t1 == pytest.approx(400.0)
    assert t2 - t1 == pytest.approx(MOLNIYA.period())
    assert t3 - t2 == pytest.approx(800.0)
    sol = _integrate_position(motion, np.array([0.0, -30.0, 0.0]), t3)
    np.testing.assert_allclose(sol.sol(t1), [0.0, -20.0, 0.0], atol=1e-6)
    for t in np.linspace(t1, t2, 9):
        r = sol.sol(t)
        assert np.linalg.norm(r) == pytest.approx(20.0, abs=1e-5)
        assert r[0] == 0.0
        omega, _, v, _ = motion.motion(min(t, t2 - 1e-9), N)
        np.testing.assert_allclose(v, np.cross(omega, r), atol=1e-6)  # D turns with the circle
    np.testing.assert_allclose(sol.sol(t3), [0.0, 0.0, 0.0], atol=1e-5)
    assert motion.motion(t3 + 1.0, N)[2].tolist() == [0.0, 0.0, 0.0]


def test_circle_goes_over_the_k_t_side_first():
    # omega = [-n, 0, 0] turns -J_T toward +K_T: the chaser never crosses the nadir (-I_T).
    motion = ApproachCircumnavigateDock()
    t1, _, _ = motion.phase_ends(N)
    assert motion.motion(t1, N)[2][2] > 0.0


@pytest.mark.parametrize("motion", [Ellipse(10.0, 20.0), ApproachCircumnavigateDock()])
def test_accelerations_are_derivatives_of_velocities(motion):
    h = 1e-3
    for t in (100.0, 600.0, 20000.0, 37000.0):
        fd = (motion.motion(t + h, N)[2] - motion.motion(t - h, N)[2]) / (2 * h)
        np.testing.assert_allclose(motion.motion(t, N)[3], fd, atol=1e-12)


def test_identification_waves_have_zero_mean_and_return_d_to_t():
    from dqdrake.orbit.target_reference import TriangleWaveIdentification, triangle_wave

    motion = TriangleWaveIdentification(
        v_segment=200.0, v_amplitude=2.0, v_periods=2, omega_segment=100.0, omega_periods=3
    )
    assert motion.duration == 800.0
    t = np.linspace(0.0, 800.0, 160001)[:-1]
    samples = np.array([np.concatenate(motion.motion(tk, N)[::2]) for tk in t])  # omega, v
    dt = t[1] - t[0]
    edges = [0.0, 200.0, 300.0, 400.0, 500.0, 600.0, 700.0, 800.0]
    segments = [samples[(t >= a) & (t < b)] for a, b in itertools.pairwise(edges)]
    # Each segment integrates to zero: no net rotation or displacement of D relative to T.
    for segment in segments:
        np.testing.assert_allclose(segment.sum(axis=0) * dt, 0.0, atol=1e-6)
    # One channel per segment: v_y, then two rounds of omega_y, omega_x, omega_z.
    active = [np.flatnonzero(np.abs(segment).max(0)).tolist() for segment in segments]
    assert active == [[4], [1], [0], [2], [1], [0], [2]]
    # The slope is 4 A periods / segment: 0.08 m/s^2 on v_y, 0.06 rad/s^2 on omega.
    np.testing.assert_allclose(motion.motion(20.0, N)[2:], [[0, 1.6, 0], [0, 0.08, 0]], atol=1e-12)
    np.testing.assert_allclose(motion.motion(205.0, N)[:2], [[0, 0.3, 0], [0, 0.06, 0]], atol=1e-12)
    assert np.all(np.concatenate(motion.motion(800.0, N)) == 0.0)
    assert triangle_wave(25.0, 200.0, 2.0) == (1.0, 0.04)
    assert triangle_wave(100.0, 200.0, 2.0) == (0.0, -0.04)
