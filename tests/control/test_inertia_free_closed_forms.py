"""The closed forms of the inertia-free law (Eqs. 158-161) against the dual-quaternion products
they replace (inertia_free_reference, a verbatim copy of the product form), on seeded random
platform and orbit states and along a closed loop.

Tolerance: 1e-12 of the largest entry (at least 1); the forms round differently (platform
states: differences ~1e-16 of it). At orbital speeds and distances the product form sums terms
that cancel exactly, (s_r x v) . v in Eq. (160) and q_d* q_d in vec(q*(q^s - 1^s)), whose
rounding alone reaches 7e-9 of d v(M_hat)/dt and 4e-14 of the pose feedback (measured): there
the scale is the largest such product, K_i |s| |w|^2 and |q_BD,d|^2."""

import dataclasses as dc

import inertia_free_reference as ref
import numpy as np
import pytest
from inertia_free_states import orbit_state, platform_state

from dqdrake.algebra import (
    dq_from_pose,
    dq_normalize,
    dq_translation_in_parent,
    dual_inertia_from_vector,
    euler321_to_quat,
)
from dqdrake.control import inertia_free as new
from dqdrake.dynamics import (
    dual_velocity_derivative,
    error_dual_quaternion,
    pose_derivative,
)
from dqdrake.platform.control_law import make_inertia_free_tracker, platform_law

TOL = 1e-12
N = 2000  # states per test; the gains change every 10


def _close(actual, expected, what, scale=1.0):
    actual, expected = np.asarray(actual, float), np.asarray(expected, float)
    scale = max(scale, float(np.abs(expected).max()))
    error = float(np.abs(actual - expected).max())
    assert error <= TOL * scale, f"{what}: {error:.3g} > {TOL} x {scale:.3g}"


def _spd(rng, size, low, high, diagonal):
    if diagonal:
        return np.diag(rng.uniform(low, high, size))
    A = rng.normal(size=(size, size))
    return rng.uniform(low, high) * np.eye(size) + 0.1 * low * (A @ A.T) / size


def _gains(rng, module, diagonal):
    Ks = [_spd(rng, 3, lo, hi, diagonal) for lo, hi in ((0.05, 1), (0.05, 1), (1, 90), (1, 20))]
    K_i = _spd(rng, 7, 10, 1e4, diagonal)
    K_f, K_tau = _spd(rng, 3, 0.1, 2, diagonal), _spd(rng, 3, 0.1, 2, diagonal)
    return module.InertiaFreeGains(*Ks, K_i, K_f, K_tau)


def _compare(gains_ref, gains_new, model, state):
    q_BI, q_DI, w_BI, w_DI, wdot_DI, v_M, f_d = state
    q_BD, r_I = error_dual_quaternion(q_BI, q_DI), dq_translation_in_parent(q_BI)
    M_hat = dual_inertia_from_vector(v_M)
    args = (q_BD, w_BI, w_DI, wdot_DI, q_BI[:4], r_I)
    m_ref, m_new = ref.EnvironmentModel(*model), new.EnvironmentModel(*model)
    expected = ref.tracking_terms(gains_ref, m_ref, *args)
    terms = new.tracking_terms(gains_new, m_new, *args)
    pose_scale = max(1.0, float(np.abs(q_BD[4:]).max()) ** 2)
    scales = dict.fromkeys(("s", "rate", "pose_feedback"), pose_scale)
    for name in expected._fields:
        _close(getattr(terms, name), getattr(expected, name), name, scales.get(name, 1.0))
    force = ref.dual_force_from_terms(M_hat, f_d, gains_ref, m_ref, expected)
    dv, df = ref.adaptation_rates_from_terms(gains_ref, m_ref, expected)
    dv_scale = np.abs(gains_ref.K_i).max() * np.abs(expected.s).max() * np.abs(w_BI).max() ** 2
    dv_scale = max(1.0, dv_scale, pose_scale)
    _close(new.dual_force_from_terms(M_hat, f_d, gains_new, m_new, terms), force, "force")
    new_dv, new_df = new.adaptation_rates_from_terms(gains_new, m_new, terms)
    _close(new_dv, dv, "dv", dv_scale)
    _close(new_df, df, "df", pose_scale)
    _close(new.inertia_free_dual_force(M_hat, f_d, gains_new, m_new, *args), force, "Eq. 158")
    new_dv, new_df = new.adaptation_rates(gains_new, m_new, *args)
    _close(new_dv, dv, "Eq. 160", dv_scale)
    _close(new_df, df, "Eq. 161", pose_scale)
    _close(new.pose_error_feedback_rate(q_BD, expected.w_BD_B), expected.rate, "rate", pose_scale)
    # The tracker's path: from the poses, with M_hat as v(M_hat).
    floats = new.tracking_floats(gains_new, m_new, q_BI, q_DI, w_BI, w_DI, wdot_DI)
    _close(new.dual_force_from_floats(v_M, f_d, gains_new, m_new, floats), force, "force (v)")
    _close(new.mass_inertia_rate_from_floats(gains_new, m_new, floats), dv, "dv (v)", dv_scale)
    _close(new.disturbance_rate_from_floats(gains_new, floats), df, "df (v)", pose_scale)


@pytest.mark.parametrize("diagonal", [True, False])
def test_platform_states_agree_with_the_product_form(diagonal):
    rng = np.random.default_rng(19 + diagonal)
    for k in range(N):
        if k % 10 == 0:
            seed = rng.integers(1 << 32)
            gains = [_gains(np.random.default_rng(seed), m, diagonal) for m in (ref, new)]
        model = (False, False, False) if k % 4 else tuple(bool(b) for b in rng.integers(0, 2, 3))
        _compare(*gains, model, platform_state(rng))


@pytest.mark.parametrize("diagonal", [True, False])
def test_orbit_states_agree_with_the_product_form(diagonal):
    rng = np.random.default_rng(23 + diagonal)
    for k in range(N // 2):
        if k % 10 == 0:
            seed = rng.integers(1 << 32)
            gains = [_gains(np.random.default_rng(seed), m, diagonal) for m in (ref, new)]
        model = (True, True, True) if k % 4 else tuple(bool(b) for b in rng.integers(0, 2, 3))
        _compare(*gains, model, orbit_state(rng))


def test_a_closed_loop_agrees_with_the_product_form():
    # The 5-DOF body (true M, 100 Hz control, RK4 over each cycle with the force held) under the
    # closed forms; at every cycle the product form, given the same state and estimates, gives
    # the same force and rates.
    c = dc.replace(platform_law(), K_r=0.74, K_q=0.2, K_v=84.37, K_omega=15.0, K_i=500.0)
    c.check()
    gains_new = make_inertia_free_tracker(c)._gains
    gains_ref = ref.InertiaFreeGains(*(getattr(gains_new, f.name) for f in dc.fields(gains_new)))
    model = (False, False, False)
    M = dual_inertia_from_vector([12.2, -0.09, -0.05, 13.0, -0.42, 16.3, 410.0])
    q_DI = dq_from_pose(euler321_to_quat(-1.49, 0.0, 0.0), r_I=[3.0, 2.15, -1.0])
    q_BI = dq_from_pose(euler321_to_quat(-1.2, 0.02, -0.01), r_I=[2.6, 2.4, -1.0])
    w_BI, w_DI, wdot_DI = np.array([0, 0, 0.02, 0.01, -0.02, 0]), np.zeros(6), np.zeros(6)
    v_M, f_d, h = np.zeros(7), np.zeros(6), 0.01
    for _ in range(1500):
        _compare(gains_ref, gains_new, model, (q_BI, q_DI, w_BI, w_DI, wdot_DI, v_M, f_d))
        floats = new.tracking_floats(gains_new, new.EnvironmentModel(*model), q_BI, q_DI, w_BI,
                                     w_DI, wdot_DI)  # fmt: skip
        f = new.dual_force_from_floats(v_M, f_d, gains_new, new.EnvironmentModel(*model), floats)
        v_M = v_M + h * new.mass_inertia_rate_from_floats(
            gains_new, new.EnvironmentModel(*model), floats
        )

        def rhs(q, w, f=f):
            return pose_derivative(q, w), dual_velocity_derivative(M, f, w)

        k1 = rhs(q_BI, w_BI)
        k2 = rhs(q_BI + h / 2 * k1[0], w_BI + h / 2 * k1[1])
        k3 = rhs(q_BI + h / 2 * k2[0], w_BI + h / 2 * k2[1])
        k4 = rhs(q_BI + h * k3[0], w_BI + h * k3[1])
        q_BI = dq_normalize(q_BI + h / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0]))
        w_BI = w_BI + h / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
    # The loop converged (so the comparison covered transient and steady state).
    assert np.abs(error_dual_quaternion(q_BI, q_DI)[1:4]).max() < 0.05
