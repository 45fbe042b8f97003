"""The Kalman steps every filter shares: the compiled noise covariance against its numpy
path, bit for bit, for both layouts of F and several sizes and sub-step counts."""

import numpy as np
import pytest

from dqdrake.estimation.kalman import noise_covariance
from tests.kernel_paths import kernels


@pytest.mark.parametrize("n", [12, 15])
@pytest.mark.parametrize("order", ["C", "F"])
@pytest.mark.parametrize("substeps", [1, 3])
def test_the_noise_covariance_kernel_is_the_numpy_path_bit_for_bit(n, order, substeps):
    rng = np.random.default_rng(n + substeps)
    for _ in range(20):
        F = np.asarray(rng.normal(size=(n, n)), order=order)
        G = rng.normal(size=(n, n))
        GQG = G @ np.diag(rng.uniform(1e-9, 1e-3, n)) @ G.T
        paths = []
        for enabled in (True, False):
            with kernels(enabled):
                paths.append(noise_covariance(F, GQG, 0.01, substeps))
        np.testing.assert_array_equal(*paths)
        np.testing.assert_array_equal(np.signbit(paths[0]), np.signbit(paths[1]))
