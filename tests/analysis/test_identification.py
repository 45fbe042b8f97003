"""Proposition 4's identifiability diagnostic (Eqs. 167-168)."""

import numpy as np

from dqdrake.algebra import (
    DualQuaternion,
    Quaternion,
    dual_inertia_from_vector,
    vectorize_dual_inertia,
)
from dqdrake.analysis.identification import identification_matrix, min_singular_value
from dqdrake.dynamics import cross6, star6, swap6

FREE = {"gravity": False, "j2": False, "gravity_gradient": False}
Q = DualQuaternion.from_pose(Quaternion.from_euler321(0.1, 0.2, 0.3), r_I=[7e6, 1e5, 2e5])


def test_w_times_v_dm_is_the_rigid_body_expression():
    rng = np.random.default_rng(1)
    w, wdot = rng.normal(size=6), rng.normal(size=6)
    v = rng.normal(size=7)
    dM = dual_inertia_from_vector(v)
    expected = cross6(w, star6(dM, swap6(w))) + star6(dM, swap6(wdot))
    np.testing.assert_allclose(
        identification_matrix(Q.as_array(), w, wdot, **FREE) @ v, expected, atol=1e-12
    )
    assert np.allclose(vectorize_dual_inertia(dM), v)


def test_spin_about_one_axis_cannot_identify_the_mass():
    # Constant omega about K with no translation: m never enters W (the seed's Remark on
    # excitation), so the stacked matrix is rank deficient.
    n = 50
    q = np.tile(Q.as_array(), (n, 1))
    w = np.tile([0.0, 0.0, 0.3, 0.0, 0.0, 0.0], (n, 1))
    assert min_singular_value(q, w, np.zeros((n, 6)), **FREE) < 1e-12


def test_rich_motion_identifies_all_seven_entries():
    rng = np.random.default_rng(2)
    n = 50
    q = np.tile(Q.as_array(), (n, 1))
    assert min_singular_value(q, rng.normal(size=(n, 6)), rng.normal(size=(n, 6)), **FREE) > 0.1
