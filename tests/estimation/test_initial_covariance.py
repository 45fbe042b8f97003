"""dqdrake.estimation.initial_covariance serves both DQ-MEKFs and refuses other sizes."""

import numpy as np
import pytest

from dqdrake.algebra import dq_from_pose
from dqdrake.estimation import dq_mekf, dq_mekf_imu, initial_covariance

Q_HAT = dq_from_pose(np.array([0.9, 0.1, -0.3, 0.3]) / np.linalg.norm([0.9, 0.1, -0.3, 0.3]),
                     r_I=[1.0, -2.0, 0.5])  # fmt: skip


@pytest.mark.parametrize(("n", "function", "m"), [(16, dq_mekf, 12), (20, dq_mekf_imu, 15)])
def test_dispatches_on_the_size_of_the_full_state(n, function, m):
    d = np.linspace(1e-4, 2e-3, n)
    P = initial_covariance(Q_HAT, d)
    assert P.shape == (m, m)
    np.testing.assert_array_equal(P, function.initial_covariance(Q_HAT, np.diag(d)))
    np.testing.assert_array_equal(P, initial_covariance(Q_HAT, np.diag(d)))


@pytest.mark.parametrize("P", [np.ones(12), np.eye(15), np.ones((16, 4))])
def test_other_sizes_are_refused_with_both_choices_named(P):
    with pytest.raises(ValueError, match=r"16 or 20 entries .* got shape"):
        initial_covariance(Q_HAT, P)


def test_each_filter_refuses_the_other_ones_size():
    with pytest.raises(ValueError, match="P16_tilde must be 16x16"):
        dq_mekf.initial_covariance(Q_HAT, np.eye(20))
    with pytest.raises(ValueError, match="P20_tilde must be 20x20"):
        dq_mekf_imu.initial_covariance(Q_HAT, np.eye(16))
